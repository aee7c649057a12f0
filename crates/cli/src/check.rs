//! `hrlnav check`.

use crate::output::CmdResult;

/// Arguments of `hrlnav check`.
#[derive(clap::Args)]
pub struct Args {}

/// Runs the command.
pub fn run(_args: Args) -> CmdResult {
    Err("not yet implemented".into())
}
