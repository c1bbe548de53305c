//! [`World`]: one PathWorld, an episode at a time, for `rlpath.PathWorldEnv`.

use std::path::PathBuf;
use std::sync::Arc;

use numpy::{PyArray1, PyArray3, PyArrayMethods, PyReadonlyArray1, PyReadonlyArray2};
use pyo3::prelude::*;
use rand_chacha::ChaCha8Rng;

use rlpath_env::{Env, ErrorKind, GoalEnv, PathWorld, RewardFn};
use rlpath_map::Point;
use rlpath_train::RunConfig;

use crate::convert;
use crate::errors;
use crate::setup::{self, Source, Starts};

/// One PathWorld environment: the configuration's world and observation on a map file
/// or on the maps of a `[maps]` family, its starts and goals drawn by `starts`.
#[pyclass(module = "rlpath._rlpath")]
pub struct World {
    config: RunConfig,
    source: Source,
    starts: Starts,
    world: PathWorld,
    rng: ChaCha8Rng,
    /// Positions at times 0, 1, ... of the current episode (blocked steps repeat one).
    trajectory: Vec<Point>,
    optimal: f64,
    /// Scratch: the agent's whole input, then its goal-free part.
    input: Vec<f32>,
}

/// What a step gives back: the goal-free observation, the achieved and desired goals (world
/// units), reward, terminated, truncated, collided, struck, path length, steps.
type StepTuple<'py> = (
    Bound<'py, PyArray1<f32>>,
    Bound<'py, PyArray1<f64>>,
    Bound<'py, PyArray1<f64>>,
    f64,
    bool,
    bool,
    bool,
    bool,
    f64,
    u32,
);

/// The goal-free observation, the achieved and desired goals.
type ObsTuple<'py> = (
    Bound<'py, PyArray1<f32>>,
    Bound<'py, PyArray1<f64>>,
    Bound<'py, PyArray1<f64>>,
);

impl World {
    fn observation<'py>(&mut self, py: Python<'py>) -> ObsTuple<'py> {
        self.world.write_obs(&mut self.input);
        let n = self.world.observation_dim();
        let p = self.world.position();
        let g = self.world.desired_goal();
        (
            PyArray1::from_slice(py, &self.input[..n]),
            PyArray1::from_slice(py, &[p.x, p.y]),
            PyArray1::from_slice(py, &[g.x, g.y]),
        )
    }

    fn reward_fn(&self) -> RewardFn {
        self.world.reward_fn()
    }
}

#[pymethods]
impl World {
    /// `map`: a map file (TOML or MovingAI `.map`), or `None` with a `[maps]` section in
    /// the configuration; `sets`: `key=value` overrides (values in TOML) over rlpath's
    /// defaults, after `config_file` if given; `starts`: "map", "random" or "train".
    #[new]
    #[pyo3(signature = (map=None, sets=Vec::new(), config_file=None, starts="map", seed=None))]
    fn new(
        map: Option<PathBuf>,
        sets: Vec<String>,
        config_file: Option<PathBuf>,
        starts: &str,
        seed: Option<u64>,
    ) -> PyResult<Self> {
        let (config, starts, source, world) =
            setup::prepare(map.as_deref(), &sets, config_file.as_deref(), starts)?;
        let input = vec![0.0; world.obs_dim()];
        let mut w = Self {
            config,
            source,
            starts,
            world,
            rng: setup::rng(seed),
            trajectory: Vec::new(),
            optimal: f64::NAN,
            input,
        };
        w.start_episode()?;
        Ok(w)
    }

    /// Starts an episode (a new map, start and goal as `starts` and the source draw
    /// them); `seed` reseeds the environment's stream first.
    #[pyo3(signature = (seed=None))]
    fn reset<'py>(&mut self, py: Python<'py>, seed: Option<u64>) -> PyResult<ObsTuple<'py>> {
        if let Some(s) = seed {
            self.rng = setup::rng(Some(s));
        }
        self.start_episode()?;
        Ok(self.observation(py))
    }

    /// Starts an episode from `start` towards `goal` (world units) on the current map.
    fn reset_to<'py>(
        &mut self,
        py: Python<'py>,
        start: (f64, f64),
        goal: (f64, f64),
    ) -> PyResult<ObsTuple<'py>> {
        let (s, g) = (Point::new(start.0, start.1), Point::new(goal.0, goal.1));
        self.world.reset_to(s, g).map_err(errors::config)?;
        self.optimal = rlpath_worlds::GoalDistance::new(self.world.map(), g).distance(s);
        let limit = setup::step_limit(&self.config, self.optimal);
        self.world.set_step_limit(limit);
        self.trajectory.clear();
        self.trajectory.push(s);
        Ok(self.observation(py))
    }

    /// One step with `action` (shape (2,), world units, clipped to `max_action`).
    fn step<'py>(
        &mut self,
        py: Python<'py>,
        action: &Bound<'py, PyAny>,
    ) -> PyResult<StepTuple<'py>> {
        let a = convert::action(action)?;
        let s = self.world.step(&a).map_err(|e| match e.kind() {
            ErrorKind::EpisodeOver => errors::action(
                "step: the episode is over (terminated or truncated); call reset() first",
            ),
            _ => errors::action(format!("action: {e}")),
        })?;
        self.trajectory.push(self.world.position());
        let (obs, achieved, desired) = self.observation(py);
        Ok((
            obs,
            achieved,
            desired,
            s.reward,
            s.terminated,
            s.truncated,
            s.collided,
            s.struck,
            self.world.path_length(),
            self.world.steps(),
        ))
    }

    /// The agent's whole input in the current state (what rlpath's networks see: the
    /// goal-free observation, then the goal as the observation shows it).
    fn agent_input<'py>(&mut self, py: Python<'py>) -> Bound<'py, PyArray1<f32>> {
        self.world.write_obs(&mut self.input);
        PyArray1::from_slice(py, &self.input)
    }

    /// `reward(achieved, desired, collided, struck)` on batches: `achieved` and `desired`
    /// of shape (n, 2) in world units, `collided` and `struck` of shape (n,) — the step
    /// reward exactly (a strike costs `r_collision` whatever the goal).
    #[pyo3(signature = (achieved, desired, collided, struck=None))]
    fn compute_reward<'py>(
        &self,
        py: Python<'py>,
        achieved: PyReadonlyArray2<'py, f64>,
        desired: PyReadonlyArray2<'py, f64>,
        collided: PyReadonlyArray1<'py, bool>,
        struck: Option<PyReadonlyArray1<'py, bool>>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let (a, d, c) = (achieved.as_array(), desired.as_array(), collided.as_array());
        let n = a.nrows();
        if a.ncols() != 2 || d.ncols() != 2 || d.nrows() != n || c.len() != n {
            return Err(errors::action(format!(
                "compute_reward: achieved_goal and desired_goal must be (n, 2) and collided \
                 (n,), found {:?}, {:?} and {:?}",
                a.shape(),
                d.shape(),
                c.shape()
            )));
        }
        let s = struck.as_ref().map(|s| s.as_array());
        if s.as_ref().is_some_and(|s| s.len() != n) {
            return Err(errors::action(format!(
                "compute_reward: struck must be ({n},) like collided"
            )));
        }
        let r = self.reward_fn();
        let out: Vec<f64> = (0..n)
            .map(|i| {
                if s.as_ref().is_some_and(|s| s[i]) {
                    r.r_collision
                } else {
                    r.reward(
                        Point::new(a[[i, 0]], a[[i, 1]]),
                        Point::new(d[[i, 0]], d[[i, 1]]),
                        c[i],
                    )
                }
            })
            .collect();
        Ok(PyArray1::from_vec(py, out))
    }

    /// The current frame as an RGB array of shape (height, width, 3): the map, the
    /// episode's path so far, the robot, the movers where they are now.
    fn render_rgb<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray3<u8>>> {
        let color = rlpath_report::figures::color(0);
        let (rgb, (w, h)) = rlpath_report::render::render_frame_rgb(
            self.world.map(),
            &self.trajectory,
            "robot",
            color,
        )
        .map_err(errors::run)?;
        PyArray1::from_vec(py, rgb).reshape([h as usize, w as usize, 3])
    }

    /// Length of the agent's whole input.
    #[getter]
    fn obs_dim(&self) -> usize {
        self.world.obs_dim()
    }

    /// Length of the goal-free observation.
    #[getter]
    fn observation_dim(&self) -> usize {
        self.world.observation_dim()
    }

    /// Largest absolute action component, world units.
    #[getter]
    fn max_action(&self) -> f64 {
        self.world.max_action()
    }

    /// The bounds of the goal-free observation's components (readings' changes lie in
    /// [-2, 2], everything else in [-1, 1]).
    #[getter]
    fn observation_bounds(&self) -> (Vec<f32>, Vec<f32>) {
        observation_bounds(&self.world)
    }

    /// The world size of every map, when they share one (else `None`).
    #[getter]
    fn world_size(&self) -> Option<(f64, f64)> {
        self.source.one_size()
    }

    /// The current map's width and height.
    #[getter]
    fn map_size(&self) -> (f64, f64) {
        (self.world.map().width(), self.world.map().height())
    }

    #[getter]
    fn map_name(&self) -> String {
        self.world.map().name().to_string()
    }

    /// The current map as TOML (what `rlpath check-map` reads).
    fn map_toml(&self) -> String {
        self.world.map().spec().to_toml()
    }

    /// Step limit of the current episode.
    #[getter]
    fn step_limit(&self) -> u32 {
        self.world.step_limit()
    }

    /// The goal tolerance (world units).
    #[getter]
    fn goal_tolerance(&self) -> f64 {
        self.reward_fn().tolerance
    }

    /// The exact shortest path's length from this episode's start to its goal.
    #[getter]
    fn optimal_length(&self) -> f64 {
        self.optimal
    }

    /// (r_goal, r_collision, r_step).
    #[getter]
    fn rewards(&self) -> (f64, f64, f64) {
        let r = self.reward_fn();
        (r.r_goal, r.r_collision, r.r_step)
    }

    /// Positions of the episode so far, one per time step from the start.
    #[getter]
    fn trajectory(&self) -> Vec<(f64, f64)> {
        self.trajectory.iter().map(|p| (p.x, p.y)).collect()
    }

    /// The resolved configuration as TOML.
    #[getter]
    fn config_toml(&self) -> String {
        self.config.to_toml()
    }
}

impl World {
    fn start_episode(&mut self) -> PyResult<()> {
        let ep = self.source.draw(self.starts, &self.config, &mut self.rng)?;
        if Arc::ptr_eq(&ep.map, self.world.map()) {
            self.world.reset_to(ep.start, ep.goal)
        } else {
            self.world.set_map(ep.map, ep.start, ep.goal)
        }
        .map_err(errors::map)?;
        self.optimal = ep.optimal;
        let limit = setup::step_limit(&self.config, ep.optimal);
        self.world.set_step_limit(limit);
        self.trajectory.clear();
        self.trajectory.push(ep.start);
        Ok(())
    }
}

/// The bounds of `world`'s goal-free observation components.
pub fn observation_bounds(world: &PathWorld) -> (Vec<f32>, Vec<f32>) {
    let n = world.observation_dim();
    let (mut low, mut high) = (vec![-1.0f32; n], vec![1.0f32; n]);
    if let Some(changes) = world.observation_builder().changes() {
        for i in changes {
            low[i] = -2.0;
            high[i] = 2.0;
        }
    }
    (low, high)
}
