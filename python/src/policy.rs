//! [`Policy`]: the actor of a run (or policy) directory, or of the bundled navigator, on
//! batches of rlpath's inputs.

use std::path::{Path, PathBuf};
use std::sync::Mutex;

use numpy::{PyArray1, PyArrayMethods};
use pyo3::prelude::*;

use rlpath_agents::{Agent, AgentRng};
use rlpath_train::files::Which;
use rlpath_train::{RunConfig, SavedRun, Streams};

use crate::convert;
use crate::errors;

/// The files of `policies/navigator` and `policies/navigator-movers`, built into the module
/// so that an installed package carries its navigators.
const MOVERS_FILES: [(&str, &[u8]); 4] = [
    (
        "config.toml",
        include_bytes!("../../policies/navigator-movers/config.toml"),
    ),
    (
        "map.toml",
        include_bytes!("../../policies/navigator-movers/map.toml"),
    ),
    (
        "checkpoint.json",
        include_bytes!("../../policies/navigator-movers/checkpoint.json"),
    ),
    (
        "checkpoint.safetensors",
        include_bytes!("../../policies/navigator-movers/checkpoint.safetensors"),
    ),
];
const NAVIGATOR_FILES: [(&str, &[u8]); 4] = [
    (
        "config.toml",
        include_bytes!("../../policies/navigator/config.toml"),
    ),
    (
        "map.toml",
        include_bytes!("../../policies/navigator/map.toml"),
    ),
    (
        "checkpoint.json",
        include_bytes!("../../policies/navigator/checkpoint.json"),
    ),
    (
        "checkpoint.safetensors",
        include_bytes!("../../policies/navigator/checkpoint.safetensors"),
    ),
];

/// A trained actor. `act` maps inputs (what the environment's `agent_input()` gives, or
/// the observation of a `goal_conditioned=False` environment) to actions in world units.
#[pyclass(module = "rlpath._rlpath")]
pub struct Policy {
    agent: Mutex<Box<dyn Agent>>,
    rng: Mutex<AgentRng>,
    config: RunConfig,
    dir: Option<PathBuf>,
    obs_dim: usize,
}

impl Policy {
    fn from_dir(dir: &Path, shown: Option<PathBuf>, which: Which) -> PyResult<Self> {
        let saved = SavedRun::load_which(dir, None, which).map_err(errors::run)?;
        let agent = saved.agent().map_err(errors::run)?;
        let rng = Streams::new(saved.config.seed).act;
        Ok(Self {
            obs_dim: agent.obs_dim(),
            agent: Mutex::new(agent),
            rng: Mutex::new(rng),
            config: saved.config,
            dir: shown,
        })
    }
}

#[pymethods]
impl Policy {
    /// The policy of a run directory (`rlpath train`'s) or a policy directory; with
    /// `best`, the run's best evaluated policy (`best.safetensors`).
    #[staticmethod]
    #[pyo3(signature = (dir, best=false))]
    fn load(dir: PathBuf, best: bool) -> PyResult<Self> {
        let which = if best { Which::Best } else { Which::Last };
        Self::from_dir(&dir, Some(dir.clone()), which)
    }

    /// A bundled navigator: "static" (policies/navigator, trained over map families with
    /// the transferable `ego` observation) or "movers" (policies/navigator-movers, trained
    /// among moving obstacles).
    #[staticmethod]
    #[pyo3(signature = (name="static"))]
    fn navigator(name: &str) -> PyResult<Self> {
        let files = match name {
            "static" => NAVIGATOR_FILES,
            "movers" => MOVERS_FILES,
            other => {
                return Err(errors::config(format!(
                    "navigator: expected \"static\" or \"movers\", found {other:?}"
                )))
            }
        };
        let tmp = tempfile::tempdir().map_err(errors::run)?;
        for (name, bytes) in files {
            std::fs::write(tmp.path().join(name), bytes).map_err(errors::run)?;
        }
        Self::from_dir(tmp.path(), None, Which::Last)
    }

    /// Actions for `obs`, shape (obs_dim,) or (n, obs_dim): the greedy policy, or with
    /// `explore` a sample of the policy's own exploration (seeded by the run's seed, or
    /// by `seed`). Returns shape (2,) or (n, 2), float32, world units.
    #[pyo3(signature = (obs, explore=false, seed=None))]
    fn act<'py>(
        &self,
        py: Python<'py>,
        obs: &Bound<'py, PyAny>,
        explore: bool,
        seed: Option<u64>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let (x, n, single) = convert::observations(obs, self.obs_dim)?;
        let m = self.config.env.max_action as f32;
        let mut out = vec![0.0f32; 2 * n];
        {
            let mut agent = self
                .agent
                .lock()
                .map_err(|_| errors::run("policy: poisoned"))?;
            let mut rng = self
                .rng
                .lock()
                .map_err(|_| errors::run("policy: poisoned"))?;
            if let Some(s) = seed {
                *rng = Streams::new(s).act;
            }
            for (row, a) in x.chunks_exact(self.obs_dim).zip(out.chunks_exact_mut(2)) {
                agent.act(row, explore, &mut rng, a);
                for v in a.iter_mut() {
                    *v *= m;
                }
            }
        }
        if single {
            Ok(PyArray1::from_vec(py, out).into_any())
        } else {
            Ok(PyArray1::from_vec(py, out).reshape([n, 2])?.into_any())
        }
    }

    /// Length of the input the policy takes.
    #[getter]
    fn obs_dim(&self) -> usize {
        self.obs_dim
    }

    #[getter]
    fn algo(&self) -> &'static str {
        self.config.algo.name()
    }

    /// Largest action component (world units), from the run's configuration.
    #[getter]
    fn max_action(&self) -> f64 {
        self.config.env.max_action
    }

    /// Whether the inputs carry over to maps it was not trained on (the `ego` observation).
    #[getter]
    fn transferable(&self) -> bool {
        self.config.observation.is_transferable()
    }

    /// The run's configuration as TOML.
    #[getter]
    fn config_toml(&self) -> String {
        self.config.to_toml()
    }

    /// The directory it was loaded from (`None` for the bundled navigator).
    #[getter]
    fn dir(&self) -> Option<PathBuf> {
        self.dir.clone()
    }

    /// The network tensors whose names start with `prefix` (by default the actor's:
    /// "actor."), as float32 arrays of their shapes, in the checkpoint's order: what
    /// another framework loads (see python/examples/torch_actor.py). A run with
    /// `sac.policy_average` below 1 acts greedily with "actor_average.".
    #[pyo3(signature = (prefix="actor."))]
    fn tensors<'py>(
        &self,
        py: Python<'py>,
        prefix: &str,
    ) -> PyResult<Vec<(String, Bound<'py, PyAny>)>> {
        let agent = self
            .agent
            .lock()
            .map_err(|_| errors::run("policy: poisoned"))?;
        let mut out = Vec::new();
        for t in agent.tensors() {
            if !t.name.starts_with(prefix) {
                continue;
            }
            let arr = PyArray1::from_vec(py, t.data).reshape(t.shape.as_slice())?;
            out.push((t.name, arr.into_any()));
        }
        Ok(out)
    }
}
