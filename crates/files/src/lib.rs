//! Reading and writing the project's files so that hostile or failing file systems
//! cannot corrupt an output or hang a run.
//!
//! * [`write()`] / [`write_with`]: every output file goes through one uniquely named
//!   temporary file in the target's directory (`.NAME.XXXXXX.tmp`), synced and renamed
//!   over the target. A reader never sees half a file; a failed write leaves the previous
//!   file intact and removes its temporary; concurrent writers of one path each leave a
//!   complete file (the last rename wins).
//! * [`Batch`]: the outputs of one command, all or nothing. Every output is written to
//!   its temporary and synced first; only when all of them succeeded are they renamed
//!   over their targets. If one fails, none replaces its target.
//! * Modes: a new file gets the usual mode for a new file, `0666` less the umask, as
//!   `cp` or a shell redirection would give it (results are meant to be shared); a file
//!   that is replaced keeps its mode, so a file its owner made private stays private.
//! * [`remove_temporaries_on_signals`]: a run stopped by SIGINT, SIGTERM or SIGHUP
//!   removes the temporaries it is writing and exits with 128 + the signal number; the
//!   previous files stay as they were. SIGKILL cannot be caught by any process: killed
//!   that way while a [`Batch`] is being written, a run leaves that batch's temporaries
//!   (never a partial target). The window is small because commands render their outputs
//!   in memory and write them only at the end: it lasts as long as writing and syncing
//!   those bytes, not the work that produced them. [`temporaries_in`] finds leftovers.
//! * [`check_output`]: the same path checks a write would hit, done before any long work,
//!   so that a command does not train for an hour and then find its directory missing.
//! * [`create_dir`]: an output folder (an option that names a folder of figures), created
//!   with its parents when missing; a file in its place is refused by name.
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

/// What kind of file `meta` is, for messages.
fn kind_of(meta: &std::fs::Metadata) -> &'static str {
    let t = meta.file_type();
    if t.is_file() {
        return "a regular file";
    }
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

/// Checks that `path` can be written by [`write()`]: it names a file (not a directory or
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

/// Creates the output folder `dir` and its parents when missing. A path that exists and
/// is not a folder is refused by name (an option that takes a folder of figures given a
/// file name would otherwise fail with the bare "File exists" of mkdir).
pub fn create_dir(dir: &Path) -> Result<(), FileError> {
    match std::fs::metadata(dir) {
        Ok(meta) if meta.is_dir() => Ok(()),
        Ok(meta) => Err(FileError::BadOutput {
            path: shown(dir),
            reason: format!("it is {}, and a folder is wanted here", kind_of(&meta)),
        }),
        Err(_) => std::fs::create_dir_all(dir).map_err(|e| io(dir, &e)),
    }
}

/// Writes `bytes` to `path` atomically (see the crate docs): a [`Batch`] of one.
pub fn write(path: &Path, bytes: &[u8]) -> Result<(), FileError> {
    write_with(path, |w| w.write_all(bytes))
}

/// Writes what `fill` writes to `path` atomically: `fill` writes into the temporary file;
/// if it or anything after it fails, the temporary is removed and `path` is untouched.
pub fn write_with(
    path: &Path,
    fill: impl FnOnce(&mut dyn std::io::Write) -> std::io::Result<()>,
) -> Result<(), FileError> {
    let mut batch = Batch::new();
    batch.add_with(path, fill)?;
    batch.commit()
}

/// The outputs of one command, written all or nothing.
///
/// [`Batch::add`] writes one output to its own temporary file beside its target and
/// syncs it; [`Batch::commit`] renames every temporary over its target, only once all of
/// them were written. A batch dropped without a commit (an output failed, the command
/// returned an error) removes its temporaries and leaves every target as it was.
///
/// The renames themselves are separate system calls: each target is checked again just
/// before the first rename so that a target that became a directory meanwhile stops the
/// batch before anything is replaced; a rename failing after that (the file system
/// failing between two renames) leaves the outputs renamed so far, and the error names
/// the one that failed.
#[derive(Default)]
pub struct Batch {
    staged: Vec<imp::Staged>,
}

impl Batch {
    /// An empty batch.
    pub fn new() -> Batch {
        Batch::default()
    }

    /// Writes `bytes` as the next content of `path` (not yet visible there).
    pub fn add(&mut self, path: &Path, bytes: &[u8]) -> Result<(), FileError> {
        self.add_with(path, |w| w.write_all(bytes))
    }

    /// Writes what `fill` writes as the next content of `path` (not yet visible there).
    /// On an error the batch stays usable; committing it then writes the other outputs,
    /// so a command that wants all or nothing returns the error and drops the batch.
    pub fn add_with(
        &mut self,
        path: &Path,
        fill: impl FnOnce(&mut dyn std::io::Write) -> std::io::Result<()>,
    ) -> Result<(), FileError> {
        check_output(path)?;
        let staged = imp::stage(path, fill).map_err(|e| io(path, &e))?;
        self.staged.push(staged);
        Ok(())
    }

    /// How many outputs the batch holds.
    pub fn len(&self) -> usize {
        self.staged.len()
    }

    /// Whether the batch holds no output.
    pub fn is_empty(&self) -> bool {
        self.staged.is_empty()
    }

    /// Renames every output over its target (see the type's docs).
    pub fn commit(self) -> Result<(), FileError> {
        for s in &self.staged {
            let target = imp::target(s);
            if let Ok(meta) = std::fs::metadata(target)
                && !meta.is_file()
            {
                return Err(FileError::BadOutput {
                    path: shown(target),
                    reason: format!("it is {}", kind_of(&meta)),
                });
            }
        }
        imp::commit(self.staged).map_err(|(path, e)| io(&path, &e))
    }
}

/// Makes SIGINT, SIGTERM and SIGHUP remove the temporaries of every [`Batch`] still
/// being written and exit the process with 128 + the signal number (130, 143, 129), as a
/// shell reports a process those signals ended. A batch being renamed when the signal
/// comes finishes its renames first, so a signal never leaves half a batch. Call it once
/// at the start of a program that writes files; later calls do nothing. On `wasm32` and
/// on systems without these signals it does nothing.
pub fn remove_temporaries_on_signals() -> Result<(), FileError> {
    imp::remove_temporaries_on_signals().map_err(|e| FileError::Io {
        path: "(signal handler)".into(),
        message: e.to_string(),
    })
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

/// The temporary files [`write()`] leaves in `dir` (none, unless a run was killed while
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
    use std::path::{Path, PathBuf};
    use std::sync::{Mutex, MutexGuard};

    pub enum ReadError {
        Io(std::io::Error),
        NotRegular(&'static str),
    }

    /// The temporaries being written now, for the signal handler. Every temporary is
    /// created and registered under this lock, and a batch's renames run under it, so
    /// the handler (which takes it and never gives it back) sees each temporary that
    /// exists and never interrupts a batch halfway through its renames.
    static IN_FLIGHT: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());

    fn in_flight() -> MutexGuard<'static, Vec<PathBuf>> {
        IN_FLIGHT.lock().unwrap_or_else(|e| e.into_inner())
    }

    fn builder(name: &str) -> tempfile::Builder<'_, '_> {
        let mut b = tempfile::Builder::new();
        b.prefix(name).suffix(".tmp");
        // The mode open(2) is given: the kernel takes the umask off, as for any new
        // file. (tempfile's own default is 0600.)
        #[cfg(unix)]
        {
            use std::os::unix::fs::PermissionsExt;
            b.permissions(std::fs::Permissions::from_mode(0o666));
        }
        b
    }

    /// A temporary created and registered in one step.
    fn create(prefix: &str, dir: &Path) -> std::io::Result<tempfile::NamedTempFile> {
        let mut reg = in_flight();
        let tmp = builder(prefix).tempfile_in(dir)?;
        reg.push(tmp.path().to_path_buf());
        Ok(tmp)
    }

    fn unregister(reg: &mut Vec<PathBuf>, path: &Path) {
        reg.retain(|p| p != path);
    }

    /// One output of a batch: its synced temporary and its target.
    pub struct Staged {
        tmp: Option<tempfile::NamedTempFile>,
        target: PathBuf,
    }

    impl Drop for Staged {
        fn drop(&mut self) {
            if let Some(tmp) = self.tmp.take() {
                let mut reg = in_flight();
                unregister(&mut reg, tmp.path());
                // Dropping the temporary removes it.
                drop(tmp);
            }
        }
    }

    pub fn target(s: &Staged) -> &Path {
        &s.target
    }

    /// Creates (and removes) one temporary file in `dir`: the directory is writable.
    pub fn probe(dir: &Path) -> std::io::Result<()> {
        let tmp = create(".hrlnav-probe.", dir)?;
        let mut reg = in_flight();
        unregister(&mut reg, tmp.path());
        drop(tmp);
        Ok(())
    }

    pub fn stage(
        path: &Path,
        fill: impl FnOnce(&mut dyn Write) -> std::io::Result<()>,
    ) -> std::io::Result<Staged> {
        let dir = super::parent_dir(path);
        let name = path
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default();
        let prefix = format!(".{name}.");
        // Dropping `staged` on any error below removes the temporary file.
        let mut staged = Staged {
            tmp: Some(create(&prefix, dir)?),
            target: path.to_path_buf(),
        };
        let Some(tmp) = staged.tmp.as_mut() else {
            return Err(std::io::Error::other("temporary file missing"));
        };
        // A replaced file keeps its mode (fchmod is not subject to the umask).
        if let Ok(meta) = std::fs::metadata(path)
            && meta.is_file()
        {
            tmp.as_file().set_permissions(meta.permissions())?;
        }
        {
            let mut w = std::io::BufWriter::new(tmp.as_file_mut());
            fill(&mut w)?;
            w.flush()?;
        }
        tmp.as_file().sync_all()?;
        Ok(staged)
    }

    pub fn commit(mut staged: Vec<Staged>) -> Result<(), (PathBuf, std::io::Error)> {
        let mut dirs: Vec<PathBuf> = Vec::new();
        let mut failed = None;
        {
            let mut reg = in_flight();
            for s in &mut staged {
                let Some(tmp) = s.tmp.take() else { continue };
                unregister(&mut reg, tmp.path());
                // On failure the returned file is dropped here, removing the temporary.
                if let Err(e) = tmp.persist(&s.target) {
                    failed = Some((s.target.clone(), e.error));
                    break;
                }
                let dir = super::parent_dir(&s.target).to_path_buf();
                if !dirs.contains(&dir) {
                    dirs.push(dir);
                }
            }
        }
        // The outputs not renamed (after a failure) are dropped here, outside the lock
        // their drop takes, removing their temporaries.
        drop(staged);
        // The renames are made durable by syncing each directory; a file system that
        // cannot sync a directory has still renamed the files.
        for dir in dirs {
            if let Ok(d) = std::fs::File::open(dir) {
                let _ = d.sync_all();
            }
        }
        match failed {
            Some(f) => Err(f),
            None => Ok(()),
        }
    }

    #[cfg(unix)]
    pub fn remove_temporaries_on_signals() -> std::io::Result<()> {
        use signal_hook::consts::{SIGHUP, SIGINT, SIGTERM};
        static INSTALLED: std::sync::OnceLock<()> = std::sync::OnceLock::new();
        if INSTALLED.get().is_some() {
            return Ok(());
        }
        let mut signals = signal_hook::iterator::Signals::new([SIGINT, SIGTERM, SIGHUP])?;
        std::thread::Builder::new()
            .name("files-signals".into())
            .spawn(move || {
                if let Some(signal) = signals.forever().next() {
                    // Taken and never released: no temporary is created, and no batch
                    // renamed, after this point.
                    let reg = in_flight();
                    for p in reg.iter() {
                        let _ = std::fs::remove_file(p);
                    }
                    std::process::exit(128 + signal);
                }
            })?;
        let _ = INSTALLED.set(());
        Ok(())
    }

    #[cfg(not(unix))]
    pub fn remove_temporaries_on_signals() -> std::io::Result<()> {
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
    use std::path::{Path, PathBuf};

    pub enum ReadError {
        Io(std::io::Error),
        #[allow(dead_code)]
        NotRegular(&'static str),
    }

    /// Never built: [`stage`] always fails here.
    pub struct Staged {
        target: PathBuf,
    }

    fn none() -> std::io::Error {
        std::io::Error::new(std::io::ErrorKind::Unsupported, "no file system here")
    }

    pub fn target(s: &Staged) -> &Path {
        &s.target
    }

    pub fn probe(_dir: &Path) -> std::io::Result<()> {
        Err(none())
    }

    pub fn stage(
        _path: &Path,
        _fill: impl FnOnce(&mut dyn std::io::Write) -> std::io::Result<()>,
    ) -> std::io::Result<Staged> {
        Err(none())
    }

    pub fn commit(_staged: Vec<Staged>) -> Result<(), (PathBuf, std::io::Error)> {
        Ok(())
    }

    pub fn remove_temporaries_on_signals() -> std::io::Result<()> {
        Ok(())
    }

    pub fn read_regular(_path: &Path, _limit: u64) -> Result<Vec<u8>, ReadError> {
        Err(ReadError::Io(none()))
    }
}

#[cfg(test)]
mod tests;
