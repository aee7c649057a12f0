//! Printing a command's outcome: one JSON object with `--json`, a summary otherwise.
//!
//! Nothing here panics on a failing stream. A closed pipe (`hrlnav … | head -c1`) ends
//! the command quietly with its own status, as `ripgrep` does: the reader chose to stop.
//! Any other write error on stdout (a full disk, `> /dev/full`) is one line on stderr
//! and exit status 1. Text from input files (maze and goal names) can hold control
//! characters; the summary and error lines escape them so that a file cannot drive the
//! terminal. JSON strings are escaped by the serializer.
//!
//! Exit status: 0 success, 1 an error (or a problem the report names), 2 a usage error
//! found by the argument parser (clap's convention).

use serde_json::{Value, json};
use std::io::Write;

/// What a command produced: its JSON report and a human summary, or an error.
pub struct Report {
    /// The machine-readable result; printed as is with `--json`.
    pub json: Value,
    /// The human-readable summary printed without `--json`.
    pub text: String,
    /// Exit status (0 unless the command found a problem it reports in `json`).
    pub status: i32,
}

impl Report {
    /// A report whose JSON is `value` serialised (a typed report of the core).
    pub fn new(value: &impl serde::Serialize, text: String) -> Result<Report, String> {
        Ok(Report {
            json: serde_json::to_value(value).map_err(|e| format!("report: {e}"))?,
            text,
            status: 0,
        })
    }
}

/// An error that ends a command: printed as `error: …` on stderr.
pub type CmdResult = Result<Report, String>;

/// Exit status of a command that failed.
pub const EXIT_ERROR: i32 = 1;

/// `text` with every control character but newline and tab written as an escape
/// (`\u{1b}`), so that names read from files print as inert text.
pub fn escape_controls(text: &str, keep_newlines: bool) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        let kept = c == '\t' || (keep_newlines && c == '\n');
        if c.is_control() && !kept {
            out.extend(c.escape_default());
        } else {
            out.push(c);
        }
    }
    out
}

/// The outputs the running command has produced, written only when it succeeds.
static PENDING: std::sync::Mutex<Vec<(std::path::PathBuf, Vec<u8>)>> =
    std::sync::Mutex::new(Vec::new());

fn pending() -> std::sync::MutexGuard<'static, Vec<(std::path::PathBuf, Vec<u8>)>> {
    PENDING.lock().unwrap_or_else(|e| e.into_inner())
}

/// Queues an output file of the running command. Nothing is written yet: when the
/// command returns `Ok`, [`commit_outputs`] writes all its outputs as one
/// `files::Batch` (each to a temporary beside its target, synced, then all renamed);
/// when it fails, none of them is written and every previous file stays. The path is
/// checked now (`files::check_output`) so that a bad one stops the command here. The
/// error names the file once.
pub fn write_file(path: &std::path::Path, bytes: &[u8]) -> Result<(), String> {
    files::check_output(path).map_err(|e| e.to_string())?;
    pending().push((path.to_path_buf(), bytes.to_vec()));
    Ok(())
}

/// Writes the queued outputs all or nothing (see [`write_file`]) and empties the queue.
pub fn commit_outputs() -> Result<(), String> {
    let queued = std::mem::take(&mut *pending());
    let mut batch = files::Batch::new();
    for (path, bytes) in &queued {
        batch.add(path, bytes).map_err(|e| e.to_string())?;
    }
    batch.commit().map_err(|e| e.to_string())
}

/// Checks a command's outputs before its work starts, so that a missing directory is
/// found in a second, not after a training: each file in `files` must be writable
/// (`files::check_output`); each folder in `dirs` is created if missing and must take a
/// file.
pub fn check_outputs(
    files: &[Option<&std::path::Path>],
    dirs: &[Option<&std::path::Path>],
) -> Result<(), String> {
    for path in files.iter().flatten() {
        files::check_output(path).map_err(|e| e.to_string())?;
    }
    for dir in dirs.iter().flatten() {
        files::create_dir(dir).map_err(|e| e.to_string())?;
        files::check_output(&dir.join("probe.svg")).map_err(|e| e.to_string())?;
    }
    Ok(())
}

/// Prints `error: {message}` on stderr as one line; a failing stderr is ignored (there
/// is nowhere left to report it).
pub fn print_error(message: &str) {
    let line = format!("error: {}\n", escape_controls(message, false));
    let _ = std::io::stderr().lock().write_all(line.as_bytes());
}

/// Writes `text` to stdout and flushes it.
fn print_out(text: &str) -> std::io::Result<()> {
    let mut out = std::io::stdout().lock();
    out.write_all(text.as_bytes())?;
    out.flush()
}

/// The status for a failed stdout write: quiet `status` for a closed pipe, else one
/// line and [`EXIT_ERROR`].
fn stdout_failed(e: &std::io::Error, status: i32) -> i32 {
    if e.kind() == std::io::ErrorKind::BrokenPipe {
        return status;
    }
    print_error(&format!("cannot write to standard output: {e}"));
    EXIT_ERROR
}

/// Prints the outcome and returns the process exit status.
pub fn finish(as_json: bool, result: CmdResult) -> i32 {
    match result {
        Ok(report) => {
            let text = if as_json {
                format!("{}\n", report.json)
            } else {
                escape_controls(&report.text, true)
            };
            match print_out(&text) {
                Ok(()) => report.status,
                Err(e) => stdout_failed(&e, report.status),
            }
        }
        Err(message) => {
            print_error(&message);
            if as_json {
                let text = format!("{}\n", json!({ "ok": false, "error": message }));
                if let Err(e) = print_out(&text) {
                    stdout_failed(&e, EXIT_ERROR);
                }
            }
            EXIT_ERROR
        }
    }
}

#[cfg(test)]
mod tests {
    use super::escape_controls;

    #[test]
    fn control_characters_are_escaped_and_text_is_kept() {
        assert_eq!(
            escape_controls("maze \u{1b}[31mred\u{7}\r\nnext\tcol ü", true),
            "maze \\u{1b}[31mred\\u{7}\\r\nnext\tcol ü"
        );
        assert_eq!(escape_controls("a\nb", false), "a\\nb");
    }
}
