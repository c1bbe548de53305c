//! [`VecWorld`]: `n` PathWorld instances stepped in one call, each reset in the same step
//! its episode ends (the final observation kept beside the new first one).
//!
//! Two engines, the same rules: on one map, with the paper's position observation
//! and no movers, the struct-of-arrays [`VecPathWorld`] (SIMD collision
//! tests over all instances); otherwise one [`PathWorld`] per instance, in a loop. Either
//! way no Python runs per instance.

use std::path::PathBuf;
use std::sync::Arc;

use numpy::{PyArray1, PyArray2, PyArrayMethods};
use pyo3::prelude::*;
use rand_chacha::ChaCha8Rng;

use rlpath_env::{Env, ObservationConfig, PathWorld, VecPathWorld, VecStep};
use rlpath_map::Point;
use rlpath_train::RunConfig;

use crate::convert;
use crate::errors;
use crate::setup::{self, Source, Starts};
use crate::world::observation_bounds;

enum Engine {
    /// The SIMD engine and its reused outputs.
    Simd(Box<VecPathWorld>, VecStep),
    /// One world per instance.
    Loop(Vec<PathWorld>),
}

/// `n` instances of the configuration's world.
#[pyclass(module = "rlpath._rlpath")]
pub struct VecWorld {
    config: RunConfig,
    source: Source,
    starts: Starts,
    engine: Engine,
    rng: ChaCha8Rng,
    n: usize,
    obs_dim: usize,
    max_action: f64,
    bounds: (Vec<f32>, Vec<f32>),
    /// The last step's actions as `f64` (reused).
    actions: Vec<f64>,
}

/// What a step gives back: next observations (after any reset), rewards, terminated,
/// truncated, final observations (rows of ended episodes; others zero), collided, struck,
/// and for ended episodes their steps and path lengths (else 0).
type VecStepTuple<'py> = (
    Bound<'py, PyArray2<f32>>,
    Bound<'py, PyArray1<f64>>,
    Bound<'py, PyArray1<bool>>,
    Bound<'py, PyArray1<bool>>,
    Bound<'py, PyArray2<f32>>,
    Bound<'py, PyArray1<bool>>,
    Bound<'py, PyArray1<bool>>,
    Bound<'py, PyArray1<u32>>,
    Bound<'py, PyArray1<f64>>,
);

#[pymethods]
impl VecWorld {
    /// `n` instances; the other arguments as for `World`.
    #[new]
    #[pyo3(signature = (n, map=None, sets=Vec::new(), config_file=None, starts="map", seed=None))]
    fn new(
        n: usize,
        map: Option<PathBuf>,
        sets: Vec<String>,
        config_file: Option<PathBuf>,
        starts: &str,
        seed: Option<u64>,
    ) -> PyResult<Self> {
        if n == 0 {
            return Err(errors::config("num_envs: must be at least 1"));
        }
        let (config, starts, source, probe) =
            setup::prepare(map.as_deref(), &sets, config_file.as_deref(), starts)?;
        let first = probe.map().clone();
        let obs_dim = probe.obs_dim();
        let max_action = probe.max_action();
        let (mut low, mut high) = observation_bounds(&probe);
        low.resize(obs_dim, -1.0);
        high.resize(obs_dim, 1.0);
        let simd = matches!(source, Source::Map { .. })
            && config.observation == ObservationConfig::Position
            && first.movers().is_empty();
        let engine = if simd {
            let v = VecPathWorld::new(first, config.env.clone(), n).map_err(errors::config)?;
            Engine::Simd(Box::new(v), VecStep::new(n))
        } else {
            Engine::Loop(vec![probe; n])
        };
        let mut w = Self {
            config,
            source,
            starts,
            engine,
            rng: setup::rng(seed),
            n,
            obs_dim,
            max_action,
            bounds: (low, high),
            actions: Vec::new(),
        };
        w.reset_all()?;
        Ok(w)
    }

    /// Starts a new episode in every instance; `seed` reseeds the stream first. Returns the
    /// observations, shape (n, obs_dim).
    #[pyo3(signature = (seed=None))]
    fn reset<'py>(
        &mut self,
        py: Python<'py>,
        seed: Option<u64>,
    ) -> PyResult<Bound<'py, PyArray2<f32>>> {
        if let Some(s) = seed {
            self.rng = setup::rng(Some(s));
        }
        self.reset_all()?;
        let obs = PyArray2::<f32>::zeros(py, [self.n, self.obs_dim], false);
        {
            let mut rw = obs.readwrite();
            let out = rw.as_slice_mut().map_err(errors::run)?;
            self.write_obs(out);
        }
        Ok(obs)
    }

    /// Steps every instance with `actions` (shape (n, 2), float32 or float64, world
    /// units). An instance whose episode ends is reset in the same call.
    fn step<'py>(
        &mut self,
        py: Python<'py>,
        actions: &Bound<'py, PyAny>,
    ) -> PyResult<VecStepTuple<'py>> {
        let mut a = std::mem::take(&mut self.actions);
        let parsed = convert::actions_into(actions, self.n, &mut a);
        let (n, d) = (self.n, self.obs_dim);
        // Zeroed: references to numpy's uninitialised elements would be undefined behaviour.
        let obs = PyArray2::<f32>::zeros(py, [n, d], false);
        let reward = PyArray1::<f64>::zeros(py, n, false);
        let terminated = PyArray1::<bool>::zeros(py, n, false);
        let truncated = PyArray1::<bool>::zeros(py, n, false);
        let collided = PyArray1::<bool>::zeros(py, n, false);
        let final_obs = PyArray2::<f32>::zeros(py, [n, d], false);
        let struck = PyArray1::<bool>::zeros(py, n, false);
        let ep_steps = PyArray1::<u32>::zeros(py, n, false);
        let ep_length = PyArray1::<f64>::zeros(py, n, false);
        {
            let mut o = obs.readwrite();
            let mut fo = final_obs.readwrite();
            let mut r = reward.readwrite();
            let mut te = terminated.readwrite();
            let mut tr = truncated.readwrite();
            let mut co = collided.readwrite();
            let mut st = struck.readwrite();
            let mut es = ep_steps.readwrite();
            let mut el = ep_length.readwrite();
            let out = Outputs {
                obs: o.as_slice_mut().map_err(errors::run)?,
                final_obs: fo.as_slice_mut().map_err(errors::run)?,
                reward: r.as_slice_mut().map_err(errors::run)?,
                terminated: te.as_slice_mut().map_err(errors::run)?,
                truncated: tr.as_slice_mut().map_err(errors::run)?,
                collided: co.as_slice_mut().map_err(errors::run)?,
                struck: st.as_slice_mut().map_err(errors::run)?,
                episode_steps: es.as_slice_mut().map_err(errors::run)?,
                episode_path_length: el.as_slice_mut().map_err(errors::run)?,
            };
            let r = parsed.and_then(|()| self.step_into(&a, out));
            self.actions = a;
            r?;
        }
        Ok((
            obs, reward, terminated, truncated, final_obs, collided, struck, ep_steps, ep_length,
        ))
    }

    /// Every instance's position, shape (n, 2), world units.
    fn positions<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        let arr = PyArray2::<f64>::zeros(py, [self.n, 2], false);
        {
            let mut rw = arr.readwrite();
            if let Ok(out) = rw.as_slice_mut() {
                for (i, o) in out.chunks_exact_mut(2).enumerate() {
                    let p = self.position(i);
                    o[0] = p.x;
                    o[1] = p.y;
                }
            }
        }
        arr
    }

    #[getter]
    fn num_envs(&self) -> usize {
        self.n
    }

    #[getter]
    fn obs_dim(&self) -> usize {
        self.obs_dim
    }

    #[getter]
    fn max_action(&self) -> f64 {
        self.max_action
    }

    /// Bounds of the observation's components.
    #[getter]
    fn observation_bounds(&self) -> (Vec<f32>, Vec<f32>) {
        self.bounds.clone()
    }

    /// "simd" (one map, position observation, no movers) or "loop".
    #[getter]
    fn engine(&self) -> &'static str {
        match self.engine {
            Engine::Simd(..) => "simd",
            Engine::Loop(_) => "loop",
        }
    }

    /// The resolved configuration as TOML.
    #[getter]
    fn config_toml(&self) -> String {
        self.config.to_toml()
    }
}

/// The output rows of one step.
struct Outputs<'a> {
    obs: &'a mut [f32],
    final_obs: &'a mut [f32],
    reward: &'a mut [f64],
    terminated: &'a mut [bool],
    truncated: &'a mut [bool],
    collided: &'a mut [bool],
    struck: &'a mut [bool],
    episode_steps: &'a mut [u32],
    episode_path_length: &'a mut [f64],
}

impl VecWorld {
    fn position(&self, i: usize) -> Point {
        match &self.engine {
            Engine::Simd(v, _) => v.position(i),
            Engine::Loop(ws) => ws[i].position(),
        }
    }

    fn write_obs(&self, out: &mut [f32]) {
        match &self.engine {
            Engine::Simd(v, _) => v.write_obs(out),
            Engine::Loop(ws) => {
                for (w, o) in ws.iter().zip(out.chunks_exact_mut(self.obs_dim)) {
                    w.write_obs(o);
                }
            }
        }
    }

    /// A new episode in instance `i`.
    fn reset_one(&mut self, i: usize) -> PyResult<()> {
        let ep = self.source.draw(self.starts, &self.config, &mut self.rng)?;
        match &mut self.engine {
            Engine::Simd(v, _) => {
                v.set_step_limit(i, setup::step_limit(&self.config, ep.optimal));
                v.reset_instance_to(i, ep.start, ep.goal)
            }
            Engine::Loop(ws) => {
                let w = &mut ws[i];
                let r = if Arc::ptr_eq(&ep.map, w.map()) {
                    w.reset_to(ep.start, ep.goal)
                } else {
                    w.set_map(ep.map, ep.start, ep.goal)
                };
                w.set_step_limit(setup::step_limit(&self.config, ep.optimal));
                r
            }
        }
        .map_err(errors::map)
    }

    fn reset_all(&mut self) -> PyResult<()> {
        for i in 0..self.n {
            self.reset_one(i)?;
        }
        Ok(())
    }

    fn step_into(&mut self, actions: &[f64], out: Outputs<'_>) -> PyResult<()> {
        let d = self.obs_dim;
        let mut ended = Vec::new();
        match &mut self.engine {
            Engine::Simd(v, s) => {
                let (w, h) = (v.map().width(), v.map().height());
                v.step(actions, s)
                    .map_err(|e| errors::action(format!("actions: {e}")))?;
                out.reward.copy_from_slice(&s.reward);
                out.terminated.copy_from_slice(&s.terminated);
                out.truncated.copy_from_slice(&s.truncated);
                out.collided.copy_from_slice(&s.collided);
                out.episode_steps.copy_from_slice(&s.episode_steps);
                out.episode_path_length
                    .copy_from_slice(&s.episode_path_length);
                v.write_obs(out.obs);
                for i in 0..self.n {
                    if s.terminated[i] || s.truncated[i] {
                        // The goal columns stay; the position is where the episode ended.
                        let row = &mut out.final_obs[i * d..(i + 1) * d];
                        row.copy_from_slice(&out.obs[i * d..(i + 1) * d]);
                        row[0] = rlpath_env::scale(s.achieved_x[i], w);
                        row[1] = rlpath_env::scale(s.achieved_y[i], h);
                        ended.push(i);
                    }
                }
            }
            Engine::Loop(ws) => {
                // Check every action first, so that a bad one moves no instance.
                if let Some(k) = actions.iter().position(|a| !a.is_finite()) {
                    return Err(errors::action(format!(
                        "actions: instance {}, component {} is {} (actions must be finite)",
                        k / 2,
                        k % 2,
                        actions[k]
                    )));
                }
                for (i, w) in ws.iter_mut().enumerate() {
                    let s = w
                        .step(&actions[2 * i..2 * i + 2])
                        .map_err(|e| errors::action(format!("actions: instance {i}: {e}")))?;
                    out.reward[i] = s.reward;
                    out.terminated[i] = s.terminated;
                    out.truncated[i] = s.truncated;
                    out.collided[i] = s.collided;
                    out.struck[i] = s.struck;
                    if s.done() {
                        out.episode_steps[i] = w.steps();
                        out.episode_path_length[i] = w.path_length();
                        w.write_obs(&mut out.final_obs[i * d..(i + 1) * d]);
                        ended.push(i);
                    }
                }
            }
        }
        let redraw = !(self.starts == Starts::Map && matches!(self.source, Source::Map { .. }));
        for &i in &ended {
            match &mut self.engine {
                // The SIMD engine reset its own instances to their start already.
                Engine::Simd(..) if !redraw => {}
                Engine::Loop(ws) if !redraw => ws[i].reset(),
                _ => self.reset_one(i)?,
            }
        }
        // The SIMD engine wrote the observations already; again after any redraw.
        if matches!(self.engine, Engine::Loop(_)) || (redraw && !ended.is_empty()) {
            self.write_obs(out.obs);
        }
        Ok(())
    }
}
