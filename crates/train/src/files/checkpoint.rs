//! `checkpoint.safetensors`: the agent's tensors, with the run's [`RunIdentity`] in the
//! file's metadata (entry `rlpath`, under the file's checksum, the one trusted) and in the
//! sidecar `checkpoint.json` (for people and tools; read only for a file without the
//! entry). `best.safetensors` and `best.json` are the same for the run's best evaluated
//! policy ([`crate::BestPolicy`]), the identity's episode and updates those of its
//! evaluation.

use std::collections::BTreeMap;
use std::path::Path;

use rlpath_core::{first_non_finite, write_atomic, Tensor, TensorMap};

use super::safetensors::{load_tensors_verified, save_tensors};
use super::{io, read_text};
use crate::error::TrainError;
use crate::identity::{check_finite, RunFile, RunIdentity};

/// The checkpoint's name in a run directory.
pub const CHECKPOINT_FILE: &str = "checkpoint.safetensors";
/// Its sidecar, the identity as pretty JSON.
pub const CHECKPOINT_SIDECAR: &str = "checkpoint.json";
/// The metadata entry of the checkpoint that holds the identity.
pub const IDENTITY_KEY: &str = "rlpath";
/// The best evaluated policy's checkpoint in a run directory.
pub const BEST_FILE: &str = "best.safetensors";
/// Its sidecar.
pub const BEST_SIDECAR: &str = "best.json";

/// Which of a run directory's two checkpoints.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Which {
    /// `checkpoint.safetensors`: the agent at the run's last checkpoint.
    #[default]
    Last,
    /// `best.safetensors`: the best evaluated policy.
    Best,
}

impl Which {
    /// The file and its sidecar.
    pub fn files(self) -> (&'static str, &'static str) {
        match self {
            Which::Last => (CHECKPOINT_FILE, CHECKPOINT_SIDECAR),
            Which::Best => (BEST_FILE, BEST_SIDECAR),
        }
    }
}

/// Saves `tensors` with `identity` as the checkpoint of the run directory `dir`
/// (atomically; both files). A tensor that is not finite is refused and the last good
/// checkpoint kept.
pub fn save_checkpoint(
    dir: &Path,
    identity: &RunIdentity,
    tensors: &[Tensor],
) -> Result<(), TrainError> {
    save_as(dir, Which::Last, identity, tensors)
}

/// As [`save_checkpoint`], into the checkpoint `which` names.
pub fn save_as(
    dir: &Path,
    which: Which,
    identity: &RunIdentity,
    tensors: &[Tensor],
) -> Result<(), TrainError> {
    let (file, sidecar) = which.files();
    let p = dir.join(file);
    if let Some(name) = first_non_finite(tensors) {
        return Err(TrainError::Checkpoint {
            path: p,
            message: format!(
                "tensor `{name}` is not finite: the checkpoint is not saved, the last good one \
                 is kept"
            ),
        });
    }
    let mut meta = BTreeMap::new();
    meta.insert(
        IDENTITY_KEY.to_string(),
        serde_json::to_string(identity).unwrap_or_default(),
    );
    save_tensors(&p, tensors, &meta).map_err(|e| TrainError::Checkpoint {
        path: p.clone(),
        message: e.reason(),
    })?;
    let side = dir.join(sidecar);
    let text = serde_json::to_string_pretty(identity).unwrap_or_default();
    write_atomic(&side, text.as_bytes()).map_err(io(&side))
}

/// Reads the checkpoint of the run directory `dir`: its identity and its tensors, verified
/// (checksum, every value finite). What run it belongs to is for the caller to check
/// ([`RunIdentity::check`]).
pub fn load_checkpoint(dir: &Path) -> Result<(RunIdentity, TensorMap), TrainError> {
    load_from(dir, Which::Last)
}

/// As [`load_checkpoint`], from the checkpoint `which` names.
pub fn load_from(dir: &Path, which: Which) -> Result<(RunIdentity, TensorMap), TrainError> {
    let (file, sidecar) = which.files();
    let ck = dir.join(file);
    let bad = |message: String| TrainError::Checkpoint {
        path: ck.clone(),
        message,
    };
    let (tensors, meta) = load_tensors_verified(&ck).map_err(|e| bad(e.reason()))?;
    let all: Vec<Tensor> = tensors.into_tensors();
    check_finite(RunFile::Checkpoint, &all).map_err(bad)?;
    // The metadata is under the checksum; the sidecar only for files without it.
    let identity: RunIdentity = match meta.get(IDENTITY_KEY) {
        Some(text) => serde_json::from_str(text)
            .map_err(|e| bad(format!("its `rlpath` metadata is not an identity: {e}")))?,
        None => {
            let side = dir.join(sidecar);
            serde_json::from_str(&read_text(&side)?).map_err(|e| TrainError::Checkpoint {
                path: side.clone(),
                message: format!("not a checkpoint sidecar: {e}"),
            })?
        }
    };
    Ok((identity, all.into_iter().collect()))
}
