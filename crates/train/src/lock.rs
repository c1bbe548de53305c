//! [`DirLock`]: one writer per directory. `rlpath train` holds one on its run directory,
//! `rlpath compare` on its results directory and on each run directory it trains, so that
//! a second process pointed at the same directory refuses at once, with the first one's
//! process id, instead of interleaving its writes.
//!
//! The lock is an advisory `flock` on `{dir}/rlpath.lock` (std's `File::try_lock`), which
//! the operating system releases when its holder exits, however it exits: a lock file left
//! by a killed process is stale and is simply taken over, so no stale-lock cleanup is ever
//! needed. The file holds the holder's process id, for the message.

use std::fs::{File, OpenOptions, TryLockError};
use std::io::{Read, Seek, SeekFrom, Write};
use std::path::{Path, PathBuf};

use crate::error::TrainError;

/// The lock file's name.
pub const LOCK_FILE: &str = "rlpath.lock";

/// A held lock on a directory, released when dropped.
#[derive(Debug)]
pub struct DirLock {
    dir: PathBuf,
    _file: File,
}

impl DirLock {
    /// Takes the lock on `dir` (which must exist), or fails at once when another process
    /// (or another handle in this one) holds it.
    ///
    /// # Errors
    /// [`TrainError::Locked`] naming the directory and the holder's process id;
    /// [`TrainError::Io`] when the lock file cannot be made.
    pub fn acquire(dir: &Path) -> Result<Self, TrainError> {
        let path = dir.join(LOCK_FILE);
        let io = |source| TrainError::Io {
            path: path.clone(),
            source,
        };
        let mut file = OpenOptions::new()
            .read(true)
            .write(true)
            .create(true)
            .truncate(false)
            .open(&path)
            .map_err(io)?;
        match file.try_lock() {
            Ok(()) => {}
            Err(TryLockError::WouldBlock) => {
                let mut text = String::new();
                let _ = file.read_to_string(&mut text);
                return Err(TrainError::Locked {
                    dir: dir.to_path_buf(),
                    holder: text.trim().parse().ok(),
                });
            }
            Err(TryLockError::Error(e)) => return Err(io(e)),
        }
        file.set_len(0).map_err(io)?;
        file.seek(SeekFrom::Start(0)).map_err(io)?;
        writeln!(file, "{}", std::process::id()).map_err(io)?;
        Ok(Self {
            dir: dir.to_path_buf(),
            _file: file,
        })
    }

    /// The locked directory.
    pub fn dir(&self) -> &Path {
        &self.dir
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_second_lock_on_the_same_directory_is_refused_until_the_first_is_dropped() {
        let dir = tempfile::tempdir().expect("tempdir");
        let first = DirLock::acquire(dir.path()).expect("first");
        let e = DirLock::acquire(dir.path()).expect_err("second");
        let text = e.to_string();
        assert!(
            text.contains(&dir.path().display().to_string())
                && text.contains(&format!("pid {}", std::process::id())),
            "{text}"
        );
        drop(first);
        // The file is still there (stale), and is taken over.
        assert!(dir.path().join(LOCK_FILE).is_file());
        DirLock::acquire(dir.path()).expect("after release");
    }

    #[test]
    fn a_missing_directory_is_an_io_error_naming_it() {
        let dir = tempfile::tempdir().expect("tempdir");
        let e = DirLock::acquire(&dir.path().join("nope")).expect_err("missing");
        assert!(matches!(e, TrainError::Io { .. }), "{e}");
        assert!(e.to_string().contains("nope"), "{e}");
    }
}
