//! Reading and writing the project's files so that hostile or failing file systems
//! cannot corrupt an output or hang a run.
//!
//! * [`write`] / [`write_with`]: every output file goes through one uniquely named
//!   temporary file in the target's directory (created private, mode 0600), synced and
//!   renamed over the target. A reader never sees half a file; a failed write leaves the
//!   previous file intact and removes its temporary; concurrent writers of one path each
//!   leave a complete file (the last rename wins).
//! * [`check_output`]: the same path checks a write would hit, done before any long work,
//!   so that a command does not train for an hour and then find its directory missing.
//! * [`read`] / [`read_string`]: a bounded read of a regular file. A FIFO, device, socket
//!   or directory is refused at once (reading one could block forever or never end), and a
//!   file larger than the caller's limit is refused with the limit named.
//!
//! On `wasm32` (the page) there is no file system: every call returns [`FileError::Io`].

use std::path::{Path, PathBuf};
use thiserror::Error;

/// One mebibyte, for stating limits.
pub const MIB: u64 = 1 << 20;

/// Why a file could not be read or written. Every variant names the path.
#[derive(Debug, Error, Clone, PartialEq, Eq)]
pub enum FileError {
    /// The operating system refused an operation.
    #[error("{path}: {message}")]
    Io {
        /// The file.
        path: String,
        /// The operating system's message.
        message: String,
    },
    /// An input is a FIFO, device, socket or directory.
    #[error("{path}: not a regular file ({kind}); give a regular file")]
    NotRegular {
        /// The file.
        path: String,
        /// What it is instead: "a directory", "a FIFO" …
        kind: &'static str,
    },
    /// An input is larger than its kind allows.
    #[error("{path}: {size} bytes, more than the {limit}-byte limit for {what}")]
    TooLarge {
        /// The file.
        path: String,
        /// Its size (or the bytes read before giving up).
        size: u64,
        /// The limit.
        limit: u64,
        /// The kind of file ("a maze file" …).
        what: &'static str,
    },
    /// An output path that cannot be written.
    #[error("{path}: cannot write here: {reason}")]
    BadOutput {
        /// The file.
        path: String,
        /// Why not.
        reason: String,
    },
}

impl FileError {
    /// The file the error is about.
    pub fn path(&self) -> &str {
        match self {
            FileError::Io { path, .. }
            | FileError::NotRegular { path, .. }
            | FileError::TooLarge { path, .. }
            | FileError::BadOutput { path, .. } => path,
        }
    }

    /// The message without the leading `path: `, for callers that name the file
    /// themselves.
    pub fn reason(&self) -> String {
        let full = self.to_string();
        full.strip_prefix(self.path())
            .and_then(|r| r.strip_prefix(": "))
            .map_or(full.clone(), str::to_string)
    }
}

fn shown(path: &Path) -> String {
    path.display().to_string()
}

fn io(path: &Path, e: &std::io::Error) -> FileError {
    FileError::Io {
        path: shown(path),
        message: e.to_string(),
    }
}

/// What a non-regular file is, for messages.
fn kind_of(meta: &std::fs::Metadata) -> &'static str {
    let t = meta.file_type();
    if t.is_dir() {
        return "a directory";
    }
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        if t.is_fifo() {
            return "a FIFO";
        }
        if t.is_char_device() {
            return "a character device";
        }
        if t.is_block_device() {
            return "a block device";
        }
        if t.is_socket() {
            return "a socket";
        }
    }
    "not a regular file"
}

/// The directory a file is written in: its parent, or `.` for a bare name.
fn parent_dir(path: &Path) -> &Path {
    match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    }
}

/// Checks that `path` can be written by [`write`]: it names a file (not a directory or
/// a device), its directory exists, and a temporary file can be created there. Call
/// this for every output before the work that produces it.
pub fn check_output(path: &Path) -> Result<(), FileError> {
    let bad = |reason: String| FileError::BadOutput {
        path: shown(path),
        reason,
    };
    if path.file_name().is_none() {
        return Err(bad("the path names no file".into()));
    }
    match std::fs::metadata(path) {
        Ok(meta) if !meta.is_file() => {
            return Err(bad(format!(
                "it is {}; outputs are written by renaming a complete file over their path",
                kind_of(&meta)
            )));
        }
        _ => {}
    }
    let dir = parent_dir(path);
    match std::fs::metadata(dir) {
        Ok(meta) if meta.is_dir() => {}
        Ok(_) => return Err(bad(format!("{} is not a directory", dir.display()))),
        Err(_) => {
            return Err(bad(format!(
                "the directory {} does not exist",
                dir.display()
            )));
        }
    }
    imp::probe(dir).map_err(|e| bad(e.to_string()))
}

/// Writes `bytes` to `path` atomically (see the crate docs).
pub fn write(path: &Path, bytes: &[u8]) -> Result<(), FileError> {
    write_with(path, |w| w.write_all(bytes))
}

/// Writes what `fill` writes to `path` atomically: `fill` writes into the temporary file;
/// if it or anything after it fails, the temporary is removed and `path` is untouched.
pub fn write_with(
    path: &Path,
    fill: impl FnOnce(&mut dyn std::io::Write) -> std::io::Result<()>,
) -> Result<(), FileError> {
    check_output(path)?;
    imp::write_with(path, fill).map_err(|e| io(path, &e))
}

/// Reads a regular file of at most `limit` bytes; `what` names the kind in the error
/// ("a maze file").
pub fn read(path: &Path, limit: u64, what: &'static str) -> Result<Vec<u8>, FileError> {
    let meta = std::fs::metadata(path).map_err(|e| io(path, &e))?;
    if !meta.is_file() {
        return Err(FileError::NotRegular {
            path: shown(path),
            kind: kind_of(&meta),
        });
    }
    let too_large = |size| FileError::TooLarge {
        path: shown(path),
        size,
        limit,
        what,
    };
    if meta.len() > limit {
        return Err(too_large(meta.len()));
    }
    let bytes = imp::read_regular(path, limit).map_err(|e| match e {
        imp::ReadError::Io(e) => io(path, &e),
        imp::ReadError::NotRegular(kind) => FileError::NotRegular {
            path: shown(path),
            kind,
        },
    })?;
    if bytes.len() as u64 > limit {
        return Err(too_large(bytes.len() as u64));
    }
    Ok(bytes)
}

/// [`read`], then UTF-8.
pub fn read_string(path: &Path, limit: u64, what: &'static str) -> Result<String, FileError> {
    let bytes = read(path, limit, what)?;
    String::from_utf8(bytes).map_err(|e| FileError::Io {
        path: shown(path),
        message: format!(
            "not UTF-8 text (invalid byte at offset {})",
            e.utf8_error().valid_up_to()
        ),
    })
}

/// The temporary files [`write`] leaves in `dir` (none, unless a run was killed while
/// writing): names starting with `.` and ending in `.tmp`. For tests and clean-ups.
pub fn temporaries_in(dir: &Path) -> Vec<PathBuf> {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return Vec::new();
    };
    let mut found: Vec<PathBuf> = entries
        .filter_map(|e| e.ok())
        .map(|e| e.path())
        .filter(|p| {
            p.file_name()
                .and_then(|n| n.to_str())
                .is_some_and(|n| n.starts_with('.') && n.ends_with(".tmp"))
        })
        .collect();
    found.sort();
    found
}

#[cfg(not(target_arch = "wasm32"))]
mod imp {
    use std::io::{Read, Write};
    use std::path::Path;

    pub enum ReadError {
        Io(std::io::Error),
        NotRegular(&'static str),
    }

    fn builder(name: &str) -> tempfile::Builder<'_, '_> {
        let mut b = tempfile::Builder::new();
        b.prefix(name).suffix(".tmp");
        b
    }

    /// Creates (and removes) one temporary file in `dir`: the directory is writable.
    pub fn probe(dir: &Path) -> std::io::Result<()> {
        builder(".hrlnav-probe.").tempfile_in(dir).map(drop)
    }

    pub fn write_with(
        path: &Path,
        fill: impl FnOnce(&mut dyn Write) -> std::io::Result<()>,
    ) -> std::io::Result<()> {
        let dir = super::parent_dir(path);
        let name = path
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default();
        let prefix = format!(".{name}.");
        // Dropping `tmp` on any error below removes the temporary file.
        let mut tmp = builder(&prefix).tempfile_in(dir)?;
        {
            let mut w = std::io::BufWriter::new(tmp.as_file_mut());
            fill(&mut w)?;
            w.flush()?;
        }
        tmp.as_file().sync_all()?;
        tmp.persist(path).map_err(|e| e.error)?;
        // The rename itself is made durable by syncing the directory; a file system
        // that cannot sync a directory has still renamed the file.
        if let Ok(d) = std::fs::File::open(dir) {
            let _ = d.sync_all();
        }
        Ok(())
    }

    pub fn read_regular(path: &Path, limit: u64) -> Result<Vec<u8>, ReadError> {
        let mut opts = std::fs::OpenOptions::new();
        opts.read(true);
        // Non-blocking open: a FIFO swapped in after the caller's check does not block
        // the open; the handle's own type is checked next.
        #[cfg(unix)]
        {
            use std::os::unix::fs::OpenOptionsExt;
            opts.custom_flags(libc::O_NONBLOCK);
        }
        let file = opts.open(path).map_err(ReadError::Io)?;
        let meta = file.metadata().map_err(ReadError::Io)?;
        if !meta.is_file() {
            return Err(ReadError::NotRegular(super::kind_of(&meta)));
        }
        let mut bytes = Vec::with_capacity(meta.len().min(limit) as usize);
        file.take(limit.saturating_add(1))
            .read_to_end(&mut bytes)
            .map_err(ReadError::Io)?;
        Ok(bytes)
    }
}

#[cfg(target_arch = "wasm32")]
mod imp {
    use std::path::Path;

    pub enum ReadError {
        Io(std::io::Error),
        #[allow(dead_code)]
        NotRegular(&'static str),
    }

    fn none() -> std::io::Error {
        std::io::Error::new(std::io::ErrorKind::Unsupported, "no file system here")
    }

    pub fn probe(_dir: &Path) -> std::io::Result<()> {
        Err(none())
    }

    pub fn write_with(
        _path: &Path,
        _fill: impl FnOnce(&mut dyn std::io::Write) -> std::io::Result<()>,
    ) -> std::io::Result<()> {
        Err(none())
    }

    pub fn read_regular(_path: &Path, _limit: u64) -> Result<Vec<u8>, ReadError> {
        Err(ReadError::Io(none()))
    }
}

#[cfg(test)]
mod tests;
