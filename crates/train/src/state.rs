//! [`TrainState`]: everything the training loop needs to go on from an episode boundary
//! as if it had never stopped (`rlpath train --resume`), saved as `state.bin` in the run
//! directory at every checkpoint.
//!
//! It holds the agent's tensors (networks, target networks, Adam moments and step counts,
//! the temperature, the update counter), the replay buffer's episodes, the five random
//! streams (seed, stream and word position of each), the episode counter, environment
//! steps, the per-step update credit, the update time, the last temperature seen, the
//! wall time so far and every record reported (episodes, update statistics,
//! evaluations), so that a resumed run writes the same `episodes.csv`, `evals.csv` and
//! `summary.json` as one done in one go.
//!
//! The file, all integers little-endian:
//!
//! ```text
//! "RLPSTATE"  u32 format  | CBOR payload (n bytes) | u64 n  u64 FNV-1a-64 of all before  "RLPEND\0\0"
//! ```
//!
//! It is written streamed and atomically (temporary file, `fsync`, rename), so it is never
//! half-written; loading checks, in order, the length, both markers, the payload length,
//! the checksum and the format, then decodes and validates the contents, and each failure
//! is an error that names the file and says which of these went wrong. Nothing in it is
//! trusted: the trainer checks it against the run's configuration and map
//! ([`crate::Trainer::resume`]) before using it.

use std::borrow::Cow;
use std::io::{self, Write};
use std::path::{Path, PathBuf};

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use rlpath_agents::Tensors;
use rlpath_replay::EpisodeStore;

use crate::records::History;
use crate::trainer::Streams;

/// Version of the state file's layout.
pub const STATE_FORMAT: u32 = 1;
/// The state file's name in a run directory.
pub const STATE_FILE: &str = "state.bin";

const MAGIC: &[u8; 8] = b"RLPSTATE";
const END: &[u8; 8] = b"RLPEND\0\0";
/// Magic and format before the payload.
const HEAD: usize = 12;
/// Length, checksum and end marker after it.
const TAIL: usize = 24;

/// A state file that cannot be used, and why.
#[derive(Debug)]
pub struct StateError {
    pub path: PathBuf,
    pub message: String,
}

impl std::fmt::Display for StateError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}: {}", self.path.display(), self.message)
    }
}

impl std::error::Error for StateError {}

/// One ChaCha8 stream: enough to continue it exactly.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct RngState {
    pub seed: [u8; 32],
    pub stream: u64,
    pub word_pos: u128,
}

impl RngState {
    pub fn of(r: &ChaCha8Rng) -> Self {
        Self {
            seed: r.get_seed(),
            stream: r.get_stream(),
            word_pos: r.get_word_pos(),
        }
    }

    pub fn rng(&self) -> ChaCha8Rng {
        let mut r = ChaCha8Rng::from_seed(self.seed);
        r.set_stream(self.stream);
        r.set_word_pos(self.word_pos);
        r
    }
}

/// The five random streams of a run ([`Streams`]).
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct StreamStates {
    pub init: RngState,
    pub act: RngState,
    pub update: RngState,
    pub replay: RngState,
    pub explore: RngState,
}

impl StreamStates {
    pub fn of(s: &Streams) -> Self {
        Self {
            init: RngState::of(&s.init),
            act: RngState::of(&s.act),
            update: RngState::of(&s.update),
            replay: RngState::of(&s.replay),
            explore: RngState::of(&s.explore),
        }
    }

    pub fn streams(&self) -> Streams {
        Streams {
            init: self.init.rng(),
            act: self.act.rng(),
            update: self.update.rng(),
            replay: self.replay.rng(),
            explore: self.explore.rng(),
        }
    }
}

/// The training loop's state after `episode` episodes. The large parts borrow from the
/// live trainer when saving (`Cow::Borrowed`) and are owned when loaded.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TrainState<'a> {
    /// The algorithm (`her-sac`, ...).
    pub algo: String,
    /// [`crate::RunConfig::hash`] of the configuration it was trained with.
    pub config_hash: String,
    /// Input and action lengths of the agent.
    pub obs_dim: usize,
    pub act_dim: usize,
    /// Training episodes done.
    pub episode: usize,
    pub env_steps: u64,
    /// Fractional updates owed (`per_step` schedule), in `[0, 1)`.
    pub utd_credit: f64,
    /// Seconds spent in updates (for `updates_per_second`).
    pub update_seconds: f64,
    /// The last SAC temperature reported.
    pub alpha: Option<f64>,
    /// Wall time of the run so far.
    pub wall_seconds: f64,
    pub rng: StreamStates,
    /// Every tensor of the agent ([`rlpath_agents::Agent::tensors`]).
    pub agent: Cow<'a, Tensors>,
    /// Every record reported so far.
    pub history: Cow<'a, History>,
    /// The replay buffer's episodes and counters.
    pub replay: Cow<'a, EpisodeStore>,
}

/// 64-bit FNV-1a, fed as the bytes go by.
struct Fnv(u64);

impl Fnv {
    fn new() -> Self {
        Fnv(0xcbf2_9ce4_8422_2325)
    }
    fn write(&mut self, bytes: &[u8]) {
        for &b in bytes {
            self.0 ^= u64::from(b);
            self.0 = self.0.wrapping_mul(0x0100_0000_01b3);
        }
    }
}

/// A writer that counts and checksums what passes through it.
struct Summing<'w> {
    inner: &'w mut dyn Write,
    hash: Fnv,
    len: u64,
}

impl Write for Summing<'_> {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        let n = self.inner.write(buf)?;
        self.hash.write(&buf[..n]);
        self.len += n as u64;
        Ok(n)
    }
    fn flush(&mut self) -> io::Result<()> {
        self.inner.flush()
    }
}

impl TrainState<'_> {
    /// Writes the state to `path` atomically, streamed (the replay buffer is never copied
    /// in memory).
    pub fn save(&self, path: &Path) -> Result<(), StateError> {
        rlpath_map::write_atomic_with(path, |w| {
            let mut s = Summing {
                inner: w,
                hash: Fnv::new(),
                len: 0,
            };
            s.write_all(MAGIC)?;
            s.write_all(&STATE_FORMAT.to_le_bytes())?;
            let start = s.len;
            ciborium::into_writer(self, &mut s).map_err(|e| io::Error::other(e.to_string()))?;
            let n = s.len - start;
            s.write_all(&n.to_le_bytes())?;
            let sum = s.hash.0;
            s.inner.write_all(&sum.to_le_bytes())?;
            s.inner.write_all(END)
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
        let payload = word(len - TAIL);
        let expected = (len - HEAD - TAIL) as u64;
        if payload != expected {
            return Err(format!(
                "training state says its contents are {payload} bytes, the file holds {expected}: \
                 truncated, extended or corrupted"
            ));
        }
        let stored = word(len - 16);
        let mut h = Fnv::new();
        h.write(&bytes[..len - 16]);
        if h.0 != stored {
            return Err(format!(
                "checksum mismatch (stored {stored:016x}, computed {:016x}): the training state \
                 is corrupted",
                h.0
            ));
        }
        let mut f = [0u8; 4];
        f.copy_from_slice(&bytes[8..12]);
        let format = u32::from_le_bytes(f);
        if format != STATE_FORMAT {
            return Err(format!(
                "training state format {format} is not the supported {STATE_FORMAT}"
            ));
        }
        ciborium::from_reader(&bytes[HEAD..len - TAIL])
            .map_err(|e| format!("malformed training state: {e}"))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rng_state_continues_the_stream_exactly() {
        use rand::Rng;
        let mut s = Streams::new(42);
        for _ in 0..37 {
            let _: u64 = s.replay.random();
            let _: f32 = s.act.random();
        }
        let saved = StreamStates::of(&s);
        let mut back = saved.streams();
        for _ in 0..100 {
            assert_eq!(s.replay.random::<u64>(), back.replay.random::<u64>());
            assert_eq!(s.act.random::<u32>(), back.act.random::<u32>());
            assert_eq!(s.explore.random::<u8>(), back.explore.random::<u8>());
        }
    }
}
