//! `hrlnav` against hostile input and failing outputs (issue 18's F1–F14): closed pipes,
//! full disks, FIFOs, huge counts, NaN hyper-parameters, concurrent writers, outputs in
//! missing directories, foreign tables and names with terminal escapes. Every run uses
//! the corridor-time model or no learning at all, so the file runs in seconds.

#![cfg(unix)]

use std::io::Read as _;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

fn hrlnav() -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_hrlnav"));
    c.current_dir(concat!(env!("CARGO_MANIFEST_DIR"), "/../.."));
    c
}

fn run(args: &[&str]) -> Output {
    hrlnav().args(args).output().expect("hrlnav runs")
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// A fresh directory under the target folder, removed on drop.
struct Scratch(PathBuf);

impl Scratch {
    fn new(name: &str) -> Scratch {
        let dir = std::env::temp_dir().join(format!("hrlnav-robust-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).expect("scratch dir");
        Scratch(dir)
    }
    fn path(&self, name: &str) -> PathBuf {
        self.0.join(name)
    }
    fn s(&self, name: &str) -> String {
        self.path(name).display().to_string()
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// No panic (exit 101) and no panic message.
#[track_caller]
fn no_panic(o: &Output) {
    assert_ne!(o.status.code(), Some(101), "panicked: {}", stderr(o));
    assert!(!stderr(o).contains("panicked"), "{}", stderr(o));
}

const TRAIN_TOPO: [&str; 6] = [
    "train",
    "--maze",
    "mazes/maze1.json",
    "--low-level",
    "topo",
    "--json",
];

#[test]
fn f1_a_full_stdout_is_one_line_and_status_1() {
    for args in [
        &["check", "mazes/maze2.json"][..],
        &["check", "--json", "mazes/maze2.json"][..],
        &["gridworld", "--episodes", "20", "--json"][..],
    ] {
        let devfull = std::fs::OpenOptions::new()
            .write(true)
            .open("/dev/full")
            .expect("/dev/full");
        let o = hrlnav().args(args).stdout(devfull).output().expect("runs");
        no_panic(&o);
        assert_eq!(o.status.code(), Some(1), "{args:?}");
        let err = stderr(&o);
        assert_eq!(err.lines().count(), 1, "{err}");
        assert!(
            err.starts_with("error: cannot write to standard output"),
            "{err}"
        );
    }
}

#[test]
fn f1_a_closed_pipe_ends_quietly_with_the_commands_status() {
    for (args, status) in [
        (&["check", "mazes/maze2.json"][..], 0),
        (
            &["gridworld", "--sweep", "--episodes", "5", "--json"][..],
            0,
        ),
        // A command that found a problem keeps its status 1.
        (&["check", "mazes/maze2.json", "/nonexistent.json"][..], 1),
    ] {
        // The reader is gone before hrlnav writes, as when `head -c1` has exited.
        let (reader, writer) = std::io::pipe().expect("pipe");
        drop(reader);
        let o = hrlnav().args(args).stdout(writer).output().expect("runs");
        no_panic(&o);
        assert_eq!(o.status.code(), Some(status), "{args:?}: {}", stderr(&o));
        assert!(
            !stderr(&o).contains("standard output"),
            "{args:?}: {}",
            stderr(&o)
        );
    }
}

#[test]
fn f2_f3_huge_counts_are_usage_errors_naming_the_flag() {
    let max = u64::MAX.to_string();
    for (args, flag) in [
        (vec!["unseen", "--mazes", &max], "--mazes"),
        (vec!["unseen", "--mazes", "1000000000"], "--mazes"),
        (vec!["gridworld", "--episodes", &max], "--episodes"),
        (vec!["skills", "train", "--restarts", &max], "--restarts"),
        (
            vec!["skills", "train", "--corridor-restarts", "1000000000"],
            "--corridor-restarts",
        ),
        (vec!["skills", "train", "--steps", &max], "--steps"),
        (vec!["skills", "eval", "--per-action", &max], "--per-action"),
        (
            vec!["train", "--maze", "mazes/maze1.json", "--episodes", &max],
            "--episodes",
        ),
        (
            vec![
                "tour",
                "--maze",
                "mazes/city.json",
                "--route",
                "home,gym",
                "--episodes",
                &max,
            ],
            "--episodes",
        ),
        (vec!["bench", "--seconds", "1e30"], "--seconds"),
        (vec!["bench", "--seconds", "NaN"], "--seconds"),
    ] {
        let o = run(&args);
        no_panic(&o);
        let err = stderr(&o);
        // gridworld checks its Config (exit 1); the rest are refused by the parser.
        assert!(matches!(o.status.code(), Some(1 | 2)), "{args:?}: {err}");
        assert!(err.contains(flag), "{args:?}: {err}");
    }
}

#[test]
fn f4_hyper_parameters_out_of_range_are_refused_before_training() {
    for (flag, value, says) in [
        ("--alpha", "NaN", "alpha must be in (0, 1], got NaN"),
        ("--alpha", "2", "alpha must be in (0, 1], got 2"),
        ("--gamma", "-1", "gamma must be in [0, 1], got -1"),
        ("--epsilon", "inf", "epsilon must be in [0, 1], got inf"),
        ("--q-init", "NaN", "q_init must be in"),
    ] {
        let mut args = TRAIN_TOPO.to_vec();
        let arg = format!("{flag}={value}");
        args.push(&arg);
        let o = run(&args);
        no_panic(&o);
        assert_eq!(o.status.code(), Some(1), "{flag} {value}");
        assert!(stderr(&o).contains(says), "{flag} {value}: {}", stderr(&o));
    }
    let o = run(&[
        "skills",
        "train",
        "--alpha",
        "NaN",
        "--out",
        "/nonexistent-dir/x",
    ]);
    no_panic(&o);
    assert_ne!(o.status.code(), Some(0));
}

/// An unknown driver name is refused before any work, naming the flag, the value and the
/// names it takes.
#[test]
fn f4_an_unknown_driver_is_refused_naming_the_choices() {
    for cmd in ["eval", "study"] {
        let mut args = vec!["skills", cmd, "--driver", "fastest"];
        if cmd == "eval" {
            args.extend(["--tables", "web/tables"]);
        }
        let o = run(&args);
        no_panic(&o);
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(1), "{cmd}: {err}");
        assert!(
            err.contains("--driver fastest") && err.contains("no-invert-turnaround"),
            "{cmd}: {err}"
        );
    }
}

#[test]
fn f7_concurrent_writers_each_leave_a_complete_file() {
    let d = Scratch::new("f7");
    let out = d.s("maze.json");
    let children: Vec<_> = (0..8)
        .map(|i| {
            let seed = (i + 1).to_string();
            hrlnav()
                .args(["generate", "--seed", &seed, "--nodes", "8x8", "--out", &out])
                .stdout(Stdio::null())
                .spawn()
                .expect("spawn")
        })
        .collect();
    for mut c in children {
        assert!(c.wait().expect("wait").success());
    }
    let o = run(&["check", &out]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert_eq!(files::temporaries_in(&d.0), Vec::<PathBuf>::new());
}

/// Runs `hrlnav` with its files limited to `kib` KiB (SIGXFSZ ignored, so a write past
/// the limit fails with EFBIG, as a full disk fails with ENOSPC).
fn run_limited(kib: u32, args: &[&str]) -> Output {
    let mut script = format!("trap '' XFSZ; ulimit -f {kib}; exec \"$0\"");
    for i in 1..=args.len() {
        script += &format!(" \"${i}\"");
    }
    Command::new("bash")
        .arg("-c")
        .arg(script)
        .arg(env!("CARGO_BIN_EXE_hrlnav"))
        .args(args)
        .current_dir(concat!(env!("CARGO_MANIFEST_DIR"), "/../.."))
        .output()
        .expect("bash runs")
}

/// The names in `dir`, sorted.
fn listing(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .expect("read dir")
        .map(|e| e.expect("entry").file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

#[test]
fn f8_f9_a_write_failing_on_a_full_disk_keeps_the_previous_file() {
    let d = Scratch::new("f8");
    let out = d.s("maze.json");
    let o = run(&["generate", "--seed", "1", "--out", &out]);
    assert!(o.status.success(), "{}", stderr(&o));
    let before = std::fs::read(&out).expect("written");
    // A 30×30-node maze file is several kilobytes, over a 1 KiB limit.
    let o = run_limited(
        1,
        &["generate", "--seed", "2", "--nodes", "30x30", "--out", &out],
    );
    no_panic(&o);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let err = stderr(&o);
    assert!(err.starts_with(&format!("error: {out}: ")), "{err}");
    assert_eq!(err.lines().count(), 1, "{err}");
    assert_eq!(std::fs::read(&out).expect("still there"), before);
    assert_eq!(listing(&d.0), ["maze.json"]);

    // The GridWorld pictures (5–20 kB each) over a 4 KiB limit: each stays as it was.
    let svg = d.path("svg");
    let args = [
        "gridworld",
        "--episodes",
        "20",
        "--svg",
        svg.to_str().expect("utf-8"),
    ];
    assert!(run(&args).status.success());
    let names = listing(&svg);
    assert!(names.len() >= 3, "{names:?}");
    let old: Vec<Vec<u8>> = names
        .iter()
        .map(|n| std::fs::read(svg.join(n)).expect("svg"))
        .collect();
    let mut seeded = args.to_vec();
    seeded.extend(["--seed", "2"]);
    let o = run_limited(4, &seeded);
    no_panic(&o);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert_eq!(listing(&svg), names);
    for (n, bytes) in names.iter().zip(&old) {
        assert_eq!(
            &std::fs::read(svg.join(n)).expect("svg"),
            bytes,
            "{n} changed"
        );
    }
}

#[test]
fn f10_f11_devices_and_fifos_are_refused_at_once() {
    let d = Scratch::new("f11");
    let fifo = d.path("maze.json");
    assert!(
        Command::new("mkfifo")
            .arg(&fifo)
            .status()
            .expect("mkfifo")
            .success()
    );
    let fifo = fifo.display().to_string();
    for args in [
        vec!["check", fifo.as_str()],
        vec!["check", "/dev/zero"],
        vec!["gridworld", "--grid", fifo.as_str()],
        vec![
            "train",
            "--maze",
            "mazes/maze1.json",
            "--skills",
            d.0.to_str().expect("utf-8"),
        ],
        vec![
            "dynamic",
            "--maze",
            "mazes/maze2.json",
            "--low-level",
            "topo",
            "--block",
            "5,1",
            "--memory",
            "/dev/zero",
        ],
    ] {
        let mut child = hrlnav()
            .args(&args)
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            .spawn()
            .expect("spawn");
        let t0 = Instant::now();
        let status = loop {
            if let Some(s) = child.try_wait().expect("wait") {
                break s;
            }
            if t0.elapsed() > Duration::from_secs(20) {
                let _ = child.kill();
                panic!("{args:?} blocked");
            }
            std::thread::sleep(Duration::from_millis(20));
        };
        let mut err = String::new();
        let _ = child
            .stderr
            .take()
            .expect("stderr")
            .read_to_string(&mut err);
        assert_eq!(status.code(), Some(1), "{args:?}: {err}");
        assert!(
            ["a FIFO", "a character device", "No such file"]
                .iter()
                .any(|w| err.contains(w)),
            "{args:?}: {err}"
        );
    }
    // The skills folder is empty: its tables are missing, named once.
    let o = run(&["train", "--maze", "mazes/maze1.json", "--skills", &d.s("")]);
    let err = stderr(&o);
    assert_eq!(err.matches("forward.table").count(), 1, "{err}");
}

#[test]
fn f12_f14_outputs_are_checked_before_any_work() {
    let d = Scratch::new("f12");
    let memory = d.path("memory.json");
    std::fs::write(&memory, "{\"maze\": \"keep\"}").expect("write");
    let m = memory.display().to_string();
    let args = [
        "dynamic",
        "--maze",
        "mazes/maze2.json",
        "--low-level",
        "topo",
        "--block",
        "5,1",
        "--memory",
        &m,
        "--svg",
        "/nonexistent/x.svg",
    ];
    let o = run(&args);
    no_panic(&o);
    assert_eq!(o.status.code(), Some(1));
    assert!(
        stderr(&o).contains(
            "/nonexistent/x.svg: cannot write here: the directory /nonexistent does not exist"
        ),
        "{}",
        stderr(&o)
    );
    assert_eq!(
        std::fs::read_to_string(&memory).expect("memory"),
        "{\"maze\": \"keep\"}"
    );
    // train --out into a missing directory fails before any work: the output is refused
    // before the low level's tables are read (a missing tables folder would be the error
    // if the work came first).
    let o = run(&[
        "train",
        "--maze",
        "mazes/maze1.json",
        "--low-level",
        "sim",
        "--skills",
        "/nonexistent-tables",
        "--out",
        "/nonexistent/q.table",
    ]);
    assert_eq!(o.status.code(), Some(1));
    assert!(
        stderr(&o).contains("/nonexistent/q.table: cannot write here"),
        "{}",
        stderr(&o)
    );
    assert!(!stderr(&o).contains("nonexistent-tables"), "{}", stderr(&o));
}

#[test]
fn a_file_where_a_folder_of_figures_is_wanted_is_refused_by_name() {
    let d = Scratch::new("svgdir");
    let file = d.path("fig.svg");
    std::fs::write(&file, "<svg/>").expect("write");
    let f = file.display().to_string();
    let mut args = TRAIN_TOPO.to_vec();
    args.extend(["--episodes", "5", "--svg", &f]);
    let o = run(&args);
    no_panic(&o);
    assert_eq!(o.status.code(), Some(1));
    assert!(
        stderr(&o).contains(&format!(
            "{f}: cannot write here: it is a regular file, and a folder is wanted here"
        )),
        "{}",
        stderr(&o)
    );
    assert_eq!(std::fs::read_to_string(&file).expect("file"), "<svg/>");
}

#[test]
fn f13_a_q_table_for_another_goal_is_refused() {
    let d = Scratch::new("f13q");
    let q = d.s("q.table");
    let tour = |train_goal: &str| {
        run(&[
            "tour",
            "--maze",
            "mazes/city.json",
            "--low-level",
            "topo",
            "--route",
            "home,library",
            "--episodes",
            "30",
            "--train-goal",
            train_goal,
            "--q",
            &q,
        ])
    };
    let o = tour("gym");
    assert!(o.status.success(), "{}", stderr(&o));
    let o = tour("home");
    assert_eq!(o.status.code(), Some(1));
    let err = stderr(&o);
    assert!(
        err.contains("trained for goal \"gym\", not \"home\""),
        "{err}"
    );
    assert_eq!(err.matches("q.table").count(), 1, "{err}");
}

#[test]
fn f13_swapped_or_non_finite_skill_tables_are_refused() {
    let d = Scratch::new("f13s");
    for name in ["forward", "left", "right", "turnaround"] {
        std::fs::copy(
            format!("web/tables/{name}.table"),
            d.path(&format!("{name}.table")),
        )
        .map(drop)
        .or_else(|_| {
            std::fs::copy(
                Path::new(env!("CARGO_MANIFEST_DIR"))
                    .join(format!("../../web/tables/{name}.table")),
                d.path(&format!("{name}.table")),
            )
            .map(drop)
        })
        .expect("copy a shipped table");
    }
    std::fs::rename(d.path("left.table"), d.path("tmp")).expect("swap");
    std::fs::rename(d.path("right.table"), d.path("left.table")).expect("swap");
    std::fs::rename(d.path("tmp"), d.path("right.table")).expect("swap");
    let mut args = TRAIN_TOPO.to_vec();
    args[4] = "sim";
    let skills = d.s("");
    args.extend(["--skills", &skills, "--episodes", "1"]);
    let o = run(&args);
    assert_eq!(o.status.code(), Some(1));
    assert!(
        stderr(&o).contains("holds the \"right\" skill, not \"left\""),
        "{}",
        stderr(&o)
    );
}

#[test]
fn f13_names_with_terminal_escapes_are_printed_escaped() {
    let d = Scratch::new("f13n");
    let text = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../mazes/maze1.json"),
    )
    .expect("maze1");
    let v: serde_json::Value = serde_json::from_str(&text).expect("json");
    let mut v = v;
    v["name"] = serde_json::json!("evil\u{1b}[2J\u{7}");
    let p = d.path("evil.json");
    std::fs::write(&p, v.to_string()).expect("write");
    let o = run(&["check", p.to_str().expect("utf-8")]);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(!out.contains('\u{1b}') && !out.contains('\u{7}'), "{out:?}");
    assert!(out.contains("evil\\u{1b}[2J\\u{7}"), "{out}");
}

#[test]
fn f14_exit_codes_are_0_1_2() {
    assert_eq!(run(&["check", "mazes/maze1.json"]).status.code(), Some(0));
    assert_eq!(run(&["check", "/nonexistent.json"]).status.code(), Some(1));
    assert_eq!(run(&["check", "--no-such-flag"]).status.code(), Some(2));
    assert_eq!(run(&["generate", "--nodes", "2x2"]).status.code(), Some(2));
    let o = run(&["generate", "--nodes", "2×3", "--seed", "1"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
}

/// The Q table and the pictures of one `train`: all or none. A picture that cannot be
/// written (its name taken by a directory after the early checks passed) fails the
/// command, and the Q table written before it stays as it was.
#[test]
fn a_failing_output_among_several_replaces_none_of_them() {
    let d = Scratch::new("batch");
    let q = d.s("q.table");
    let svg = d.path("svg");
    let mut args = TRAIN_TOPO.to_vec();
    args.extend(["--episodes", "20", "--out", &q, "--svg"]);
    args.push(svg.to_str().expect("utf-8"));
    let o = run(&args);
    assert!(o.status.success(), "{}", stderr(&o));
    let q_before = std::fs::read(&q).expect("q written");
    let steps_before = std::fs::read(svg.join("steps.svg")).expect("steps.svg written");
    std::fs::remove_file(svg.join("visits.svg")).expect("visits.svg written");
    std::fs::create_dir(svg.join("visits.svg")).expect("mkdir");

    let mut seeded = args.clone();
    seeded.extend(["--seed", "2"]);
    let o = run(&seeded);
    no_panic(&o);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(stderr(&o).contains("visits.svg"), "{}", stderr(&o));
    assert_eq!(
        std::fs::read(&q).expect("q"),
        q_before,
        "the Q table changed"
    );
    assert_eq!(
        std::fs::read(svg.join("steps.svg")).expect("steps.svg"),
        steps_before,
        "steps.svg changed"
    );
    assert_eq!(listing(&d.0), ["q.table", "svg"]);
    assert!(!listing(&svg).iter().any(|n| n.ends_with(".tmp")));
}

/// SIGINT, SIGTERM and SIGHUP end a run with 128 + the signal, leaving the previous
/// output as it was and no temporary beside it.
#[test]
fn a_signalled_run_leaves_the_previous_output_and_no_temporary() {
    let d = Scratch::new("signal");
    let q = d.s("q.table");
    std::fs::write(&q, b"the previous table").expect("write");
    for (signal, name) in [(2, "INT"), (15, "TERM"), (1, "HUP")] {
        // The simulated robot: a training of this size takes minutes, so the signal
        // always comes during the work (the corridor-time model can finish 100 000
        // episodes in half a second).
        let args = [
            "train",
            "--maze",
            "mazes/city.json",
            "--goal",
            "gym",
            "--low-level",
            "sim",
            "--episodes",
            "100000",
            "--out",
            &q,
        ];
        let mut child = hrlnav()
            .args(args)
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            .spawn()
            .expect("hrlnav runs");
        // Long enough to be past start-up and into the training.
        std::thread::sleep(Duration::from_millis(500));
        let sent = Command::new("kill")
            .args([format!("-{name}"), child.id().to_string()])
            .status()
            .expect("kill runs");
        assert!(sent.success());
        let status = child.wait().expect("wait");
        let mut err = String::new();
        if let Some(mut e) = child.stderr.take() {
            let _ = e.read_to_string(&mut err);
        }
        assert_eq!(status.code(), Some(128 + signal), "SIG{name}: {err}");
        assert_eq!(std::fs::read(&q).expect("q"), b"the previous table");
        assert_eq!(listing(&d.0), ["q.table"], "SIG{name}");
    }
}
