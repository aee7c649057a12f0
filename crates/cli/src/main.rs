//! `hrlnav`: the native command line. It parses arguments, calls the core crates and
//! prints; it holds no physics, reward or learning logic of its own.
//!
//! Every command returns one JSON value; with `--json` that value is printed on stdout
//! as exactly one object, otherwise a human-readable summary is printed.

mod bench;
mod check;
mod compare_flat;
mod dynamic;
mod generate;
mod gridworld;
mod hl_svg;
mod limits;
#[cfg(feature = "localise")]
mod localise;
mod output;
mod reproduce;
mod skills;
mod svg;
mod tour;
mod train;
mod unseen;

use clap::{Parser, Subcommand};

/// Hierarchical RL navigation of a simulated E-puck (see README.md).
#[derive(Parser)]
#[command(name = "hrlnav", version, about)]
struct Cli {
    /// Print exactly one JSON object on stdout instead of a human summary.
    #[arg(long, global = true)]
    json: bool,
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Run the §2.1.3 GridWorld Q-learning experiment (or its 27-configuration sweep).
    Gridworld(gridworld::Args),
    /// Validate maze files and print their topology.
    Check(check::Args),
    /// Write a random valid maze (T-junctions, corners, dead ends, a goal, four starts).
    Generate(generate::Args),
    /// Drive the robot with random actions and measure simulator speed.
    Bench(bench::Args),
    /// Learn the high level towards one goal (§4.2) and judge it against the oracle.
    Train(train::Args),
    /// Multi-goal tour (§4.3): train with Alg. 6, drive a route of goals.
    Tour(tour::Args),
    /// Blocked-path adaptation (§4.4): block a corridor, adapt, reopen, rediscover.
    Dynamic(dynamic::Args),
    /// The high level on random mazes nobody tuned it on, judged against the oracle.
    Unseen(unseen::Args),
    /// The hierarchical learner against a flat (cell, heading) Q-learner: the cost of
    /// reaching a greedy policy within 5 % of the optimum from every start (§5.2).
    CompareFlat(compare_flat::Args),
    /// `compare-flat` over mazes of growing size: the table and a log-log plot.
    Growth(compare_flat::GrowthArgs),
    /// Low-level skills (ch. 3): train, evaluate, compare learners.
    Skills(Box<skills::Args>),
    /// Regenerate the thesis's figures and tables this project reproduces into one report.
    Reproduce(reproduce::Args),
    /// Appendix B: localise a Khepera IV from its range readings (collect, train, eval).
    #[cfg(feature = "localise")]
    Localise(localise::Args),
    /// Appendix B: localise a Khepera IV (not in this build: `cargo build --release -p cli
    /// --features localise`; the deep-learning crate is left out by default).
    #[cfg(not(feature = "localise"))]
    Localise {
        /// The arguments the full build would take.
        #[arg(trailing_var_arg = true, allow_hyphen_values = true, hide = true)]
        args: Vec<String>,
    },
}

fn main() {
    let cli = Cli::parse();
    // A run stopped by Ctrl-C, `kill` or a closed terminal removes the temporaries of the
    // outputs it is writing and exits 128 + the signal; its previous outputs stay.
    if let Err(e) = files::remove_temporaries_on_signals() {
        output::print_error(&e.to_string());
    }
    let json = cli.json;
    // The command's outputs are written only now, all or nothing, and only if it
    // succeeded (`output::write_file`).
    let result = run(cli.command).and_then(|report| output::commit_outputs().map(|()| report));
    std::process::exit(output::finish(json, result));
}

/// Runs one command.
fn run(command: Command) -> output::CmdResult {
    match command {
        Command::Gridworld(args) => gridworld::run(args),
        Command::Check(args) => check::run(args),
        Command::Generate(args) => generate::run(args),
        Command::Bench(args) => bench::run(args),
        Command::Train(args) => train::run(args),
        Command::Tour(args) => tour::run(args),
        Command::Dynamic(args) => dynamic::run(args),
        Command::Unseen(args) => unseen::run(args),
        Command::CompareFlat(args) => compare_flat::run(args),
        Command::Growth(args) => compare_flat::growth(args),
        Command::Skills(args) => skills::run(*args),
        Command::Reproduce(args) => reproduce::run(args),
        #[cfg(feature = "localise")]
        Command::Localise(args) => localise::run(args),
        #[cfg(not(feature = "localise"))]
        Command::Localise { .. } => Err("this hrlnav was built without `hrlnav localise` (it brings the deep-learning crate \
             candle into the build); rebuild it with `cargo build --release -p cli --features localise`"
            .to_string()),
    }
}

#[cfg(test)]
mod tests;
