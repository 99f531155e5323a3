//! Checkpoint files: read without trusting the file, written atomically.
//!
//! [`load`] opens only a regular file (a device such as `/dev/zero` or a pipe with no
//! writer is refused before it is read), reads the header first, checks the magic and
//! the payload length against the file's size, and only then reads exactly the
//! payload, into memory reserved fallibly. [`write_atomic`] writes a locked temporary
//! file beside the target, flushes it, renames it over the target and flushes the
//! folder, so that a crash leaves the previous file or the new one, never a mixture.
//! A symbolic link is followed (its target is replaced, the link stays); anything but
//! a regular file at the target is refused. Temporary files of writers that died are
//! removed by the next write.

use std::fs::{self, File};
use std::io::{self, ErrorKind, Read, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};
use std::vec::Vec;

use super::{HEADER, WHAT, check_header, check_length, decode_body};
use crate::{Error, Network};

/// Why [`load`] failed: the file could not be read, or its content is refused.
#[derive(Debug)]
pub enum LoadError {
    /// Opening or reading failed, or the path is not a regular file.
    Io(io::Error),
    /// The bytes are not a usable checkpoint (see [`super::decode`]).
    Invalid(Error),
}

impl core::fmt::Display for LoadError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            LoadError::Io(e) => write!(f, "{e}"),
            LoadError::Invalid(e) => write!(f, "{e}"),
        }
    }
}

impl std::error::Error for LoadError {}

impl From<io::Error> for LoadError {
    fn from(e: io::Error) -> Self {
        LoadError::Io(e)
    }
}

impl From<Error> for LoadError {
    fn from(e: Error) -> Self {
        LoadError::Invalid(e)
    }
}

fn not_regular() -> io::Error {
    io::Error::new(
        ErrorKind::InvalidInput,
        "not a regular file (a directory, device or pipe)",
    )
}

/// Reads and decodes the checkpoint at `path` (see the module docs for the order of
/// the checks); never reads more than the header promises and the file holds.
pub fn load(path: &Path) -> Result<Network, LoadError> {
    if !fs::metadata(path)?.is_file() {
        return Err(not_regular().into());
    }
    let mut file = File::open(path)?;
    let size = file.metadata()?.len(); // the file opened, should the path have changed
    if !file.metadata()?.is_file() {
        return Err(not_regular().into());
    }
    let mut header = [0u8; HEADER];
    let got = read_up_to(&mut file, &mut header)?;
    let (version, len, crc) = check_header(&header[..got])?;
    check_length(len, size - HEADER as u64)?;
    let n = usize::try_from(len).map_err(|_| Error::TooLarge { what: WHAT })?;
    let mut body = Vec::new();
    crate::memory::reserve(&mut body, n, WHAT)?;
    body.resize(n, 0);
    let got = read_up_to(&mut file, &mut body)?;
    let more = read_up_to(&mut file, &mut [0u8; 1])?;
    check_length(len, got as u64 + more as u64)?; // the file changed while being read
    Ok(decode_body(&body, version, crc)?)
}

/// Fills `buf` as far as the file goes; the number of bytes read.
fn read_up_to(file: &mut File, buf: &mut [u8]) -> io::Result<usize> {
    let mut got = 0;
    while got < buf.len() {
        match file.read(&mut buf[got..]) {
            Ok(0) => break,
            Ok(n) => got += n,
            Err(e) if e.kind() == ErrorKind::Interrupted => {}
            Err(e) => return Err(e),
        }
    }
    Ok(got)
}

/// The file a write to `path` replaces: `path`, or the file its symbolic links lead
/// to. Anything but a regular file (or nothing) there is refused.
fn target(path: &Path) -> io::Result<PathBuf> {
    let mut p = path.to_path_buf();
    for _ in 0..40 {
        match fs::symlink_metadata(&p) {
            Ok(m) if m.file_type().is_symlink() => {
                let to = fs::read_link(&p)?;
                p = match p.parent() {
                    Some(dir) if to.is_relative() => dir.join(to),
                    _ => to,
                };
            }
            Ok(m) if m.is_file() => return Ok(p),
            Ok(_) => return Err(not_regular()),
            Err(e) if e.kind() == ErrorKind::NotFound => return Ok(p),
            Err(e) => return Err(e),
        }
    }
    Err(io::Error::new(
        ErrorKind::InvalidInput,
        "too many levels of symbolic links",
    ))
}

/// Distinguishes the temporary files of several writers in one process.
static WRITES: AtomicU64 = AtomicU64::new(0);

/// Write `bytes` to `path` atomically (module docs): a crash mid-save leaves the
/// previous file intact, and a symbolic link at `path` keeps pointing at the new file.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> io::Result<()> {
    let path = target(path)?;
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .ok_or_else(|| io::Error::new(ErrorKind::InvalidInput, "no file name"))?;
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let prefix = format!(".{name}.tmp-");
    let unique = WRITES.fetch_add(1, Ordering::Relaxed);
    let tmp = dir.join(format!("{prefix}{}-{unique}", std::process::id()));
    let result = (|| {
        let mut f = File::options().write(true).create_new(true).open(&tmp)?;
        // Held until the file is closed: a writer's file is never taken for a dead one's.
        let _ = f.try_lock();
        if let Ok(m) = fs::metadata(&path) {
            f.set_permissions(m.permissions())?; // the replaced file's mode
        }
        f.write_all(bytes)?;
        f.sync_all()?;
        fs::rename(&tmp, &path)?;
        sync_dir(&dir)
    })();
    if result.is_err() {
        let _ = fs::remove_file(&tmp);
    }
    remove_stale(&dir, &prefix);
    result
}

/// Flushes the folder's entry of a renamed file to disk (POSIX needs this for the
/// rename itself to survive a crash).
#[cfg(unix)]
fn sync_dir(dir: &Path) -> io::Result<()> {
    File::open(dir)?.sync_all()
}

#[cfg(not(unix))]
fn sync_dir(_: &Path) -> io::Result<()> {
    Ok(())
}

/// Removes the temporary files `prefix*` in `dir` that no writer holds any more: their
/// lock is free and (on Linux) the process named in them is gone.
fn remove_stale(dir: &Path, prefix: &str) {
    let Ok(entries) = fs::read_dir(dir) else {
        return;
    };
    for entry in entries.flatten() {
        let name = entry.file_name();
        let Some(rest) = name.to_str().and_then(|n| n.strip_prefix(prefix)) else {
            continue;
        };
        let pid = rest.split('-').next().and_then(|p| p.parse::<u32>().ok());
        if pid.is_some_and(alive) {
            continue;
        }
        let Ok(f) = File::open(entry.path()) else {
            continue;
        };
        if f.try_lock().is_ok() {
            let _ = fs::remove_file(entry.path());
        }
    }
}

/// Whether process `pid` exists (Linux: `/proc`); elsewhere only the lock decides.
fn alive(pid: u32) -> bool {
    if pid == std::process::id() {
        return true; // another thread's write, or one that failed and cleaned up
    }
    cfg!(target_os = "linux") && Path::new(&format!("/proc/{pid}")).exists()
}
