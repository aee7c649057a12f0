//! The write and read rules against real files in a temporary directory.

use super::*;

fn dir() -> tempfile::TempDir {
    tempfile::tempdir().expect("temporary directory")
}

#[test]
fn a_write_replaces_the_file_and_leaves_no_temporary() {
    let d = dir();
    let p = d.path().join("out.json");
    write(&p, b"first").expect("write");
    write(&p, b"second, longer").expect("write");
    assert_eq!(std::fs::read(&p).expect("read"), b"second, longer");
    assert_eq!(temporaries_in(d.path()), Vec::<PathBuf>::new());
}

/// The process's umask, from `/proc/self/status` (reading it with umask(2) would set it
/// for every thread of the test binary meanwhile).
#[cfg(target_os = "linux")]
fn umask() -> u32 {
    let status = std::fs::read_to_string("/proc/self/status").expect("/proc/self/status");
    let line = status
        .lines()
        .find_map(|l| l.strip_prefix("Umask:"))
        .expect("an Umask line");
    u32::from_str_radix(line.trim(), 8).expect("octal")
}

#[cfg(target_os = "linux")]
#[test]
fn new_files_get_the_usual_mode_and_replaced_files_keep_theirs() {
    use std::os::unix::fs::PermissionsExt;
    let mode = |p: &Path| std::fs::metadata(p).expect("meta").permissions().mode() & 0o7777;
    let d = dir();
    let p = d.path().join("q.table");
    write(&p, b"x").expect("write");
    assert_eq!(mode(&p), 0o666 & !umask(), "a new file");
    for kept in [0o600, 0o644, 0o640] {
        std::fs::set_permissions(&p, std::fs::Permissions::from_mode(kept)).expect("chmod");
        write(&p, b"y").expect("write");
        assert_eq!(mode(&p), kept, "a replaced file");
    }
}

#[test]
fn a_batch_with_one_failing_output_replaces_none_of_its_targets() {
    let d = dir();
    let (a, b) = (d.path().join("q.table"), d.path().join("plot.svg"));
    write(&a, b"old table").expect("write");
    write(&b, b"old plot").expect("write");
    let mut batch = Batch::new();
    batch.add(&a, b"new table").expect("staged");
    batch.add(&b, b"new plot").expect("staged");
    // Written and synced, not yet visible.
    assert_eq!(std::fs::read(&a).expect("read"), b"old table");
    assert_eq!(temporaries_in(d.path()).len(), 2);
    let err = batch
        .add(&d.path().join("missing/memory.json"), b"x")
        .expect_err("a missing directory");
    assert!(err.to_string().contains("does not exist"), "{err}");
    drop(batch);
    assert_eq!(std::fs::read(&a).expect("read"), b"old table");
    assert_eq!(std::fs::read(&b).expect("read"), b"old plot");
    assert_eq!(temporaries_in(d.path()), Vec::<PathBuf>::new());
}

#[test]
fn a_batch_whose_target_became_a_directory_renames_nothing() {
    let d = dir();
    let (a, b) = (d.path().join("a.json"), d.path().join("b.json"));
    write(&a, b"old").expect("write");
    let mut batch = Batch::new();
    batch.add(&a, b"new").expect("staged");
    batch.add(&b, b"new").expect("staged");
    std::fs::create_dir(&b).expect("mkdir");
    let err = batch.commit().expect_err("refused");
    assert!(err.to_string().contains("a directory"), "{err}");
    assert_eq!(std::fs::read(&a).expect("read"), b"old");
    assert_eq!(temporaries_in(d.path()), Vec::<PathBuf>::new());
}

#[test]
fn a_committed_batch_replaces_every_target() {
    let d = dir();
    let paths: Vec<PathBuf> = (0..3).map(|i| d.path().join(format!("out{i}"))).collect();
    let mut batch = Batch::new();
    for (i, p) in paths.iter().enumerate() {
        batch
            .add(p, format!("content {i}").as_bytes())
            .expect("staged");
    }
    assert_eq!(batch.len(), 3);
    batch.commit().expect("commit");
    for (i, p) in paths.iter().enumerate() {
        assert_eq!(
            std::fs::read_to_string(p).expect("read"),
            format!("content {i}")
        );
    }
    assert_eq!(temporaries_in(d.path()), Vec::<PathBuf>::new());
}

/// The child half of [`a_signal_removes_the_temporaries_in_flight`]: stages a batch
/// over an existing file, says so on stdout, and waits to be signalled.
#[cfg(unix)]
#[test]
fn signal_child() {
    let Ok(dir) = std::env::var("FILES_SIGNAL_CHILD_DIR") else {
        return;
    };
    remove_temporaries_on_signals().expect("handler");
    let dir = PathBuf::from(dir);
    let mut batch = Batch::new();
    batch.add(&dir.join("q.table"), b"new").expect("staged");
    batch.add(&dir.join("plot.svg"), b"new").expect("staged");
    println!("staged");
    std::thread::sleep(std::time::Duration::from_secs(60));
    batch.commit().expect("commit");
}

#[cfg(unix)]
#[test]
fn a_signal_removes_the_temporaries_in_flight() {
    use std::io::BufRead;
    for signal in [libc::SIGINT, libc::SIGTERM, libc::SIGHUP] {
        let d = dir();
        write(&d.path().join("q.table"), b"old").expect("write");
        let mut child = std::process::Command::new(std::env::current_exe().expect("exe"))
            .args([
                "--exact",
                "tests::signal_child",
                "--nocapture",
                "--test-threads=1",
            ])
            .env("FILES_SIGNAL_CHILD_DIR", d.path())
            .stdout(std::process::Stdio::piped())
            .spawn()
            .expect("child");
        let mut out = std::io::BufReader::new(child.stdout.take().expect("stdout"));
        let mut line = String::new();
        while !line.contains("staged") {
            line.clear();
            assert!(out.read_line(&mut line).expect("read") > 0, "child ended");
        }
        assert_eq!(temporaries_in(d.path()).len(), 2, "the batch is in flight");
        let sent = std::process::Command::new("kill")
            .args([format!("-{signal}"), child.id().to_string()])
            .status()
            .expect("kill runs");
        assert!(sent.success());
        let status = child.wait().expect("wait");
        assert_eq!(status.code(), Some(128 + signal), "signal {signal}");
        assert_eq!(temporaries_in(d.path()), Vec::<PathBuf>::new());
        assert_eq!(
            std::fs::read(d.path().join("q.table")).expect("read"),
            b"old"
        );
        assert!(!d.path().join("plot.svg").exists());
    }
}

#[test]
fn a_write_failing_halfway_keeps_the_previous_file_and_removes_its_temporary() {
    let d = dir();
    let p = d.path().join("plot.svg");
    write(&p, b"<svg>valid</svg>").expect("write");
    // What a full disk does: some bytes go out, then ENOSPC.
    let err = write_with(&p, |w| {
        w.write_all(&[b'x'; 100_000])?;
        Err(std::io::Error::from_raw_os_error(28))
    })
    .expect_err("the write fails");
    assert!(
        err.to_string().starts_with(&p.display().to_string()),
        "{err}"
    );
    assert_eq!(std::fs::read(&p).expect("read"), b"<svg>valid</svg>");
    assert_eq!(temporaries_in(d.path()), Vec::<PathBuf>::new());
}

#[test]
fn concurrent_writers_each_leave_a_complete_file() {
    let d = dir();
    let p = d.path().join("memory.json");
    // Each writer's content is its id repeated, of a different length per writer, so a
    // mixed or cut file is detected.
    let content = |id: usize| vec![b'a' + id as u8; 50_000 + 7_919 * id];
    let complete = |bytes: &[u8]| (0..8).any(|id| bytes == content(id).as_slice());
    std::thread::scope(|s| {
        for id in 0..8 {
            let p = &p;
            s.spawn(move || {
                for _ in 0..20 {
                    write(p, &content(id)).expect("write");
                }
            });
        }
        s.spawn(|| {
            for _ in 0..200 {
                if let Ok(bytes) = std::fs::read(&p) {
                    assert!(complete(&bytes), "a reader saw {} bytes", bytes.len());
                }
            }
        });
    });
    assert!(complete(&std::fs::read(&p).expect("read")));
    assert_eq!(temporaries_in(d.path()), Vec::<PathBuf>::new());
}

#[track_caller]
fn check_output_refuses(path: &Path, says: &str) {
    let err = check_output(path).expect_err("refused");
    let text = err.to_string();
    assert!(text.contains(says), "{text}");
    assert!(text.starts_with(&path.display().to_string()), "{text}");
}

#[test]
fn outputs_are_checked_before_work() {
    let d = dir();
    check_output(&d.path().join("new.table")).expect("a new file in an existing directory");
    check_output_refuses(&d.path().join("missing/x.svg"), "does not exist");
    check_output_refuses(d.path(), "a directory");
    let file = d.path().join("plain");
    std::fs::write(&file, b"").expect("write");
    check_output_refuses(&file.join("x.svg"), "is not a directory");
    #[cfg(unix)]
    check_output_refuses(Path::new("/dev/null"), "a character device");
    assert_eq!(temporaries_in(d.path()), Vec::<PathBuf>::new());
}

#[test]
fn a_write_into_a_missing_directory_fails_without_creating_it() {
    let d = dir();
    let p = d.path().join("missing/x.svg");
    assert!(write(&p, b"x").is_err());
    assert!(!d.path().join("missing").exists());
}

#[test]
fn reads_are_bounded_and_name_the_limit() {
    let d = dir();
    let p = d.path().join("big.json");
    std::fs::write(&p, vec![b' '; 1001]).expect("write");
    assert_eq!(
        read(&p, 1001, "a maze file").expect("at the limit").len(),
        1001
    );
    let err = read(&p, 1000, "a maze file").expect_err("over the limit");
    assert_eq!(
        err.to_string(),
        format!(
            "{}: 1001 bytes, more than the 1000-byte limit for a maze file",
            p.display()
        )
    );
}

#[cfg(unix)]
#[test]
fn devices_and_directories_are_refused_at_once() {
    let err = read(Path::new("/dev/zero"), 1 << 20, "a table file").expect_err("refused");
    assert!(err.to_string().contains("a character device"), "{err}");
    let d = dir();
    let err = read(d.path(), 1 << 20, "a table file").expect_err("refused");
    assert!(err.to_string().contains("a directory"), "{err}");
}

#[cfg(unix)]
#[test]
fn a_fifo_is_refused_without_blocking() {
    let d = dir();
    let fifo = d.path().join("maze.json");
    let made = std::process::Command::new("mkfifo")
        .arg(&fifo)
        .status()
        .expect("mkfifo runs");
    assert!(made.success());
    // Nobody ever writes to the FIFO: a read that opened it would block forever.
    let err = read(&fifo, 1 << 20, "a maze file").expect_err("refused");
    assert!(err.to_string().contains("a FIFO"), "{err}");
    let err = check_output(&fifo).expect_err("refused as an output too");
    assert!(err.to_string().contains("a FIFO"), "{err}");
}

#[test]
fn text_reads_refuse_invalid_utf8_with_the_offset() {
    let d = dir();
    let p = d.path().join("grid.json");
    std::fs::write(&p, b"{\"a\xff").expect("write");
    let err = read_string(&p, 100, "a grid file").expect_err("refused");
    assert!(err.to_string().contains("offset 3"), "{err}");
}

#[test]
fn an_output_folder_is_created_and_a_file_in_its_place_is_refused_by_name() {
    let d = dir();
    let nested = d.path().join("a").join("b");
    create_dir(&nested).expect("a new folder");
    assert!(nested.is_dir());
    // Already there: fine.
    create_dir(&nested).expect("an existing folder");
    let file = d.path().join("fig.svg");
    std::fs::write(&file, b"<svg/>").expect("a file");
    let e = create_dir(&file)
        .expect_err("a file is no folder")
        .to_string();
    assert!(e.starts_with(&file.display().to_string()), "{e}");
    assert!(e.contains("a regular file") && e.contains("folder"), "{e}");
    assert_eq!(std::fs::read(&file).expect("the file"), b"<svg/>");
}
