//! `state.bin`: a [`TrainState`] on disk, saved at every checkpoint, what
//! `rlpath train --resume` goes on from.
//!
//! The file, all integers little-endian:
//!
//! ```text
//! "RLPSTATE"  u32 format  u32 m  identity (m bytes of JSON)  | CBOR payload (n bytes) |
//!     u64 n  u64 FNV-1a-64 of all before  "RLPEND\0\0"
//! ```
//!
//! The identity is the same [`RunIdentity`] JSON as `checkpoint.safetensors` carries in its
//! metadata. The file is written streamed and atomically (temporary file, `fsync`,
//! rename), so it is never half-written; loading checks, in order, the length, both
//! markers, the checksum, the format, the identity's and the payload's lengths, then reads
//! the identity and decodes the contents, and each failure is an error that names the file
//! and says which of these went wrong. Nothing in it is trusted: the trainer checks the identity and the
//! contents against the run before using them ([`crate::Trainer::resume`]).

use std::io::{self, Write};
use std::path::{Path, PathBuf};

use rlpath_core::{fnv1a64, write_atomic_with, HashingWriter};

use crate::error::TrainError;
use crate::identity::RunIdentity;
use crate::state::TrainState;

/// Version of the state file's layout: 2 adds the identity header (format 1 files, from
/// before it, are refused with a message saying so).
pub const STATE_FORMAT: u32 = 2;
/// The state file's name in a run directory.
pub const STATE_FILE: &str = "state.bin";

const MAGIC: &[u8; 8] = b"RLPSTATE";
const END: &[u8; 8] = b"RLPEND\0\0";
/// Magic and format before the identity.
const HEAD: usize = 12;
/// Length, checksum and end marker after the payload.
const TAIL: usize = 24;
/// The largest identity header read (a real one is a few hundred bytes).
const MAX_IDENTITY: usize = 1 << 20;

/// A state file that cannot be used, and why.
#[derive(Debug, thiserror::Error)]
#[error("{}: {message}", path.display())]
pub struct StateError {
    pub path: PathBuf,
    pub message: String,
}

impl From<StateError> for TrainError {
    fn from(e: StateError) -> Self {
        TrainError::State {
            path: e.path,
            message: e.message,
        }
    }
}

impl TrainState<'_> {
    /// Writes the state to `path` atomically, streamed (the replay buffer is never copied
    /// in memory).
    pub fn save(&self, path: &Path) -> Result<(), StateError> {
        let identity = serde_json::to_vec(&self.identity).map_err(|e| StateError {
            path: path.to_path_buf(),
            message: format!("cannot write the training state's identity: {e}"),
        })?;
        write_atomic_with(path, |w| {
            let mut s = HashingWriter::new(w);
            s.write_all(MAGIC)?;
            s.write_all(&STATE_FORMAT.to_le_bytes())?;
            let m = u32::try_from(identity.len()).map_err(io::Error::other)?;
            s.write_all(&m.to_le_bytes())?;
            s.write_all(&identity)?;
            let start = s.len();
            ciborium::into_writer(self, &mut s).map_err(|e| io::Error::other(e.to_string()))?;
            let n = s.len() - start;
            s.write_all(&n.to_le_bytes())?;
            let sum = s.hash();
            s.inner().write_all(&sum.to_le_bytes())?;
            s.inner().write_all(END)
        })
        .map_err(|e| StateError {
            path: path.to_path_buf(),
            message: format!("cannot write the training state: {e}"),
        })
    }
}

impl TrainState<'static> {
    /// Reads a state file (see the module docs for what is checked).
    pub fn load(path: &Path) -> Result<Self, StateError> {
        let bytes = std::fs::read(path).map_err(|e| StateError {
            path: path.to_path_buf(),
            message: format!("cannot read the training state: {e}"),
        })?;
        Self::from_bytes(&bytes).map_err(|message| StateError {
            path: path.to_path_buf(),
            message,
        })
    }

    /// Reads `path` when it exists.
    pub fn load_if_exists(path: &Path) -> Result<Option<Self>, StateError> {
        if path.exists() {
            Self::load(path).map(Some)
        } else {
            Ok(None)
        }
    }

    /// Decodes the bytes of a state file; the error says what is wrong with them.
    pub fn from_bytes(bytes: &[u8]) -> Result<Self, String> {
        let len = bytes.len();
        if len < HEAD + TAIL {
            return Err(format!(
                "not a training state: {len} bytes is shorter than any state file (truncated?)"
            ));
        }
        if &bytes[..8] != MAGIC {
            return Err("not a training state (no RLPSTATE marker at its start)".into());
        }
        if &bytes[len - 8..] != END {
            return Err(format!(
                "training state of {len} bytes has no end marker: truncated or corrupted"
            ));
        }
        let word = |at: usize| {
            let mut b = [0u8; 8];
            b.copy_from_slice(&bytes[at..at + 8]);
            u64::from_le_bytes(b)
        };
        let stored = word(len - 16);
        let computed = fnv1a64(&bytes[..len - 16]);
        if computed != stored {
            return Err(format!(
                "checksum mismatch (stored {stored:016x}, computed {computed:016x}): the \
                 training state is corrupted"
            ));
        }
        let quad = |at: usize| {
            let mut b = [0u8; 4];
            b.copy_from_slice(&bytes[at..at + 4]);
            u32::from_le_bytes(b)
        };
        let format = quad(8);
        if format != STATE_FORMAT {
            return Err(format!(
                "training state format {format} is not the supported {STATE_FORMAT}{}",
                if format == 1 {
                    " (written by an rlpath from before the identity header: train the run \
                     again)"
                } else {
                    ""
                }
            ));
        }
        let m = quad(HEAD) as usize;
        let body = HEAD + 4;
        if m > MAX_IDENTITY || body + m > len - TAIL {
            return Err(format!(
                "training state says its identity is {m} bytes, more than the file holds: \
                 corrupted"
            ));
        }
        let payload = word(len - TAIL);
        let expected = (len - TAIL - body - m) as u64;
        if payload != expected {
            return Err(format!(
                "training state says its contents are {payload} bytes, the file holds \
                 {expected}: truncated, extended or corrupted"
            ));
        }
        let identity: RunIdentity = serde_json::from_slice(&bytes[body..body + m])
            .map_err(|e| format!("malformed training state: its identity: {e}"))?;
        let mut state: TrainState<'static> = ciborium::from_reader(&bytes[body + m..len - TAIL])
            .map_err(|e| format!("malformed training state: {e}"))?;
        state.identity = identity;
        Ok(state)
    }
}
