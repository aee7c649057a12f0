//! Printing a command's outcome: one JSON object with `--json`, a summary otherwise.

use serde_json::{Value, json};

/// What a command produced: its JSON report and a human summary, or an error.
pub struct Report {
    /// The machine-readable result; printed as is with `--json`.
    pub json: Value,
    /// The human-readable summary printed without `--json`.
    pub text: String,
    /// Exit status (0 unless the command found a problem it reports in `json`).
    pub status: i32,
}

/// An error that ends a command: printed as `error: …` on stderr.
pub type CmdResult = Result<Report, String>;

/// Prints the outcome and returns the process exit status.
pub fn finish(as_json: bool, result: CmdResult) -> i32 {
    match result {
        Ok(report) => {
            if as_json {
                println!("{}", report.json);
            } else {
                print!("{}", report.text);
            }
            report.status
        }
        Err(message) => {
            eprintln!("error: {message}");
            if as_json {
                println!("{}", json!({ "ok": false, "error": message }));
            }
            1
        }
    }
}
