//! What the door probes (`doorfails`, `lapfails`) share: their command line
//! `MAZE TABLES_DIR forward|left|right [N]` and the `DRIVER=NAME` environment variable.

use maze::{Exit, Maze};
use skills::{DriverConfig, Skills};

/// A probe's inputs.
pub struct Args {
    pub maze: Maze,
    pub skills: Skills,
    pub exit: Exit,
    /// Trials or laps, `default_n` unless given.
    pub n: usize,
    /// The driver `DRIVER` names (`skills::Driving`), the default's unless given.
    pub driver: DriverConfig,
}

/// Prints `probe: e` and exits with status 1.
pub fn fail(probe: &str, e: &dyn std::fmt::Display) -> ! {
    eprintln!("{probe}: {e}");
    std::process::exit(1)
}

/// Reads the command line and `DRIVER`; a usage error exits with status 2, a bad file or
/// name with status 1, each with a message naming it.
pub fn args(probe: &str, default_n: usize) -> Args {
    let args: Vec<String> = std::env::args().collect();
    if args.len() < 4 {
        eprintln!("usage: {probe} MAZE TABLES_DIR forward|left|right [N]");
        std::process::exit(2);
    }
    let maze = Maze::load(std::path::Path::new(&args[1])).unwrap_or_else(|e| fail(probe, &e));
    let skills = Skills::load(std::path::Path::new(&args[2])).unwrap_or_else(|e| fail(probe, &e));
    let exit = match args[3].as_str() {
        "forward" => Exit::Forward,
        "left" => Exit::Left,
        "right" => Exit::Right,
        other => fail(probe, &format!("{other}: expected forward, left or right")),
    };
    let n = match args.get(4) {
        None => default_n,
        Some(s) => s
            .parse()
            .unwrap_or_else(|_| fail(probe, &format!("{s}: not a count"))),
    };
    let driver = match std::env::var("DRIVER") {
        Ok(name) => skills::Driving::parse(&name)
            .unwrap_or_else(|| fail(probe, &format!("DRIVER={name}: not a driver name")))
            .config(),
        Err(_) => DriverConfig::default(),
    };
    Args {
        maze,
        skills,
        exit,
        n,
        driver,
    }
}
