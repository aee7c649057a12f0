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

#[cfg(unix)]
#[test]
fn written_files_are_private() {
    use std::os::unix::fs::PermissionsExt;
    let d = dir();
    let p = d.path().join("q.table");
    write(&p, b"x").expect("write");
    let mode = std::fs::metadata(&p).expect("meta").permissions().mode();
    assert_eq!(mode & 0o077, 0, "mode {mode:o}");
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
