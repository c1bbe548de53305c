//! [`VecPathWorld`]: many PathWorld instances on one map, stepped together.
//!
//! State is kept as a struct of arrays and the collision test runs obstacle by obstacle
//! over a chunk of instances, so the inner loop is branch-free and vectorises. Each
//! instance follows exactly the rules of [`PathWorld`](crate::PathWorld) (the same
//! collision and reward functions are called), which a test checks step for step.
//! Finished instances are reset at once (auto-reset); their last position and episode
//! statistics are reported in [`VecStep`].

use std::sync::Arc;

use rlpath_map::{or_hits_any, Map, Point, Rect};

use crate::config::{ActionClip, EnvConfig};
use crate::error::{Error, ErrorKind};
use crate::obs::scale;
use crate::reward::RewardFn;
use crate::world::{check_free, reward_fn};

/// Per-instance outputs of one [`VecPathWorld::step`], preallocated and reused.
#[derive(Clone, Debug, Default)]
pub struct VecStep {
    pub reward: Vec<f64>,
    pub terminated: Vec<bool>,
    pub truncated: Vec<bool>,
    pub collided: Vec<bool>,
    /// Position after the step, before any auto-reset (the achieved goal).
    pub achieved_x: Vec<f64>,
    pub achieved_y: Vec<f64>,
    /// For instances whose episode ended in this step: its length in steps (else 0).
    pub episode_steps: Vec<u32>,
    /// For instances whose episode ended in this step: its path length (else 0).
    pub episode_path_length: Vec<f64>,
}

impl VecStep {
    /// Outputs for `n` instances.
    pub fn new(n: usize) -> Self {
        Self {
            reward: vec![0.0; n],
            terminated: vec![false; n],
            truncated: vec![false; n],
            collided: vec![false; n],
            achieved_x: vec![0.0; n],
            achieved_y: vec![0.0; n],
            episode_steps: vec![0; n],
            episode_path_length: vec![0.0; n],
        }
    }
}

/// `n` PathWorld instances on one map with per-instance start and goal.
#[derive(Clone, Debug)]
pub struct VecPathWorld {
    map: Arc<Map>,
    config: EnvConfig,
    reward: RewardFn,
    start_x: Vec<f64>,
    start_y: Vec<f64>,
    goal_x: Vec<f64>,
    goal_y: Vec<f64>,
    x: Vec<f64>,
    y: Vec<f64>,
    steps: Vec<u32>,
    /// Each instance's step limit ([`VecPathWorld::set_step_limit`]).
    limits: Vec<u32>,
    path_length: Vec<f64>,
    // scratch
    ax: Vec<f64>,
    ay: Vec<f64>,
    qx: Vec<f64>,
    qy: Vec<f64>,
    blocked: Vec<bool>,
}

impl VecPathWorld {
    /// `n` instances, all starting at the map's start with the map's goal.
    pub fn new(map: Arc<Map>, config: EnvConfig, n: usize) -> Result<Self, Error> {
        config.validate()?;
        if n == 0 {
            return Err(Error::config("num_envs", "must be at least 1"));
        }
        if !map.movers().is_empty() {
            return Err(Error::new(ErrorKind::MoversUnsupported {
                map: map.name().to_string(),
                count: map.movers().len(),
            }));
        }
        let (s, g) = (map.start(), map.goal());
        let limit = config.max_steps.initial();
        Ok(Self {
            reward: reward_fn(&config, &map),
            map,
            config,
            start_x: vec![s.x; n],
            start_y: vec![s.y; n],
            goal_x: vec![g.x; n],
            goal_y: vec![g.y; n],
            x: vec![s.x; n],
            y: vec![s.y; n],
            steps: vec![0; n],
            limits: vec![limit; n],
            path_length: vec![0.0; n],
            ax: vec![0.0; n],
            ay: vec![0.0; n],
            qx: vec![0.0; n],
            qy: vec![0.0; n],
            blocked: vec![false; n],
        })
    }

    /// Number of instances.
    pub fn len(&self) -> usize {
        self.x.len()
    }

    /// Never true: a `VecPathWorld` has at least one instance.
    pub fn is_empty(&self) -> bool {
        self.x.is_empty()
    }

    pub fn map(&self) -> &Arc<Map> {
        &self.map
    }

    /// Sets instance `i`'s step limit from its next episode on (what `max_steps = "auto"`
    /// gives for its start and goal; at first every instance has the configured number,
    /// or `auto`'s minimum), as [`PathWorld::set_step_limit`](crate::PathWorld::set_step_limit).
    ///
    /// # Panics
    /// If `i >= self.len()`.
    pub fn set_step_limit(&mut self, i: usize, limit: u32) {
        self.limits[i] = limit.max(1);
    }

    /// Instance `i`'s step limit.
    pub fn step_limit(&self, i: usize) -> u32 {
        self.limits[i]
    }

    /// Position of instance `i`.
    pub fn position(&self, i: usize) -> Point {
        Point::new(self.x[i], self.y[i])
    }

    /// Sets instance `i`'s start and goal (both must be free) and resets it.
    ///
    /// # Panics
    /// If `i >= self.len()`.
    pub fn reset_instance_to(&mut self, i: usize, start: Point, goal: Point) -> Result<(), Error> {
        check_free(&self.map, start, goal)?;
        self.start_x[i] = start.x;
        self.start_y[i] = start.y;
        self.goal_x[i] = goal.x;
        self.goal_y[i] = goal.y;
        self.reset_instance(i);
        Ok(())
    }

    fn reset_instance(&mut self, i: usize) {
        self.x[i] = self.start_x[i];
        self.y[i] = self.start_y[i];
        self.steps[i] = 0;
        self.path_length[i] = 0.0;
    }

    /// Resets every instance to its start.
    pub fn reset(&mut self) {
        for i in 0..self.len() {
            self.reset_instance(i);
        }
    }

    /// Writes every instance's input `(x, y, gx, gy)` (scaled), row-major `[n, 4]`.
    pub fn write_obs(&self, out: &mut [f32]) {
        let (w, h) = (self.map.width(), self.map.height());
        for (i, o) in out.chunks_exact_mut(4).take(self.len()).enumerate() {
            o[0] = scale(self.x[i], w);
            o[1] = scale(self.y[i], h);
            o[2] = scale(self.goal_x[i], w);
            o[3] = scale(self.goal_y[i], h);
        }
    }

    /// Steps every instance with `actions` (row-major `[n, 2]`), writing into `out`
    /// (which must have been made by `VecStep::new(self.len())`). A non-finite action
    /// anywhere is an error and no instance moves.
    pub fn step(&mut self, actions: &[f64], out: &mut VecStep) -> Result<(), Error> {
        let n = self.len();
        if actions.len() != 2 * n {
            return Err(Error::new(ErrorKind::ActionShape {
                expected: 2 * n,
                found: actions.len(),
            }));
        }
        // A full pass without an early exit vectorises; the position only on failure.
        if !actions.iter().fold(true, |ok, a| ok & a.is_finite()) {
            let k = actions.iter().position(|a| !a.is_finite()).unwrap_or(0);
            return Err(Error::new(ErrorKind::NonFiniteAction {
                instance: k / 2,
                component: k % 2,
                value: actions[k],
            }));
        }
        if out.reward.len() != n {
            *out = VecStep::new(n);
        }
        #[cfg(target_arch = "x86_64")]
        {
            if std::arch::is_x86_feature_detected!("avx512f")
                && std::arch::is_x86_feature_detected!("avx512vl")
                && std::arch::is_x86_feature_detected!("avx512bw")
                && std::arch::is_x86_feature_detected!("avx512dq")
            {
                // SAFETY: the target features were detected on this processor.
                unsafe { self.step_avx512(actions, out) };
                return Ok(());
            }
            if std::arch::is_x86_feature_detected!("avx2") {
                // SAFETY: as above.
                unsafe { self.step_avx2(actions, out) };
                return Ok(());
            }
        }
        self.step_kernel(actions, out);
        Ok(())
    }
}

/// `if c { a } else { b }` on the bits, so that a loop of it blends registers instead of
/// gathering from one array or the other.
#[inline(always)]
fn select(c: bool, a: f64, b: f64) -> f64 {
    let m = u64::from(c).wrapping_neg();
    f64::from_bits((a.to_bits() & m) | (b.to_bits() & !m))
}

/// Clipped actions, the targets `q = p + a` and whether each target leaves the world.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn move_targets(
    clip: ActionClip,
    m: f64,
    bounds: Rect,
    actions: &[f64],
    x: &[f64],
    y: &[f64],
    ax: &mut [f64],
    ay: &mut [f64],
    qx: &mut [f64],
    qy: &mut [f64],
    blocked: &mut [bool],
) {
    let n = x.len();
    let (y, ax, ay, qx, qy, blocked) = (
        &y[..n],
        &mut ax[..n],
        &mut ay[..n],
        &mut qx[..n],
        &mut qy[..n],
        &mut blocked[..n],
    );
    for (i, a) in actions.chunks_exact(2).enumerate().take(n) {
        (ax[i], ay[i]) = clip.apply(a[0], a[1], m);
        qx[i] = x[i] + ax[i];
        qy[i] = y[i] + ay[i];
        blocked[i] = !bounds.contains_closed(Point::new(qx[i], qy[i]));
    }
}

impl VecPathWorld {
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx512f,avx512vl,avx512bw,avx512dq")]
    fn step_avx512(&mut self, actions: &[f64], out: &mut VecStep) {
        self.step_kernel(actions, out)
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    fn step_avx2(&mut self, actions: &[f64], out: &mut VecStep) {
        self.step_kernel(actions, out)
    }

    /// One step of every instance; `actions` are finite and `out` has the right size.
    /// Each loop is branch-free so that it vectorises; the arithmetic is exactly that of
    /// `PathWorld::step` (clip, `q = p + a`, swept test, `|a|`, the pure reward).
    #[inline(always)]
    fn step_kernel(&mut self, actions: &[f64], out: &mut VecStep) {
        let n = self.len();
        let m = self.config.max_action;
        let bounds = self.map.bounds();
        {
            let (ax, ay) = (&mut self.ax[..n], &mut self.ay[..n]);
            let (qx, qy) = (&mut self.qx[..n], &mut self.qy[..n]);
            let (x, y) = (&self.x[..n], &self.y[..n]);
            let blocked = &mut self.blocked[..n];
            let actions = &actions[..2 * n];
            // One loop per clipping rule, so that neither tests the rule per instance.
            let mut fill =
                |clip| move_targets(clip, m, bounds, actions, x, y, ax, ay, qx, qy, blocked);
            match self.config.action_clip {
                ActionClip::Box => fill(ActionClip::Box),
                ActionClip::Disk => fill(ActionClip::Disk),
            }
        }
        or_hits_any(
            &self.x[..n],
            &self.y[..n],
            &self.qx[..n],
            &self.qy[..n],
            self.map.grown_obstacles(),
            &mut self.blocked[..n],
        );
        let reward = self.reward;
        // Local slices of one length, so the compiler sees no aliasing and no bounds checks;
        // loops of one element type each, selects instead of branches, so each vectorises.
        let (x, y) = (&mut self.x[..n], &mut self.y[..n]);
        let (sx, sy) = (&self.start_x[..n], &self.start_y[..n]);
        let (qx, qy) = (&self.qx[..n], &self.qy[..n]);
        let (ax, ay) = (&self.ax[..n], &self.ay[..n]);
        let (gx, gy) = (&self.goal_x[..n], &self.goal_y[..n]);
        let (steps, path) = (&mut self.steps[..n], &mut self.path_length[..n]);
        let limits = &self.limits[..n];
        let blocked = &self.blocked[..n];
        let o_reward = &mut out.reward[..n];
        let o_term = &mut out.terminated[..n];
        let o_trunc = &mut out.truncated[..n];
        let o_coll = &mut out.collided[..n];
        let (o_x, o_y) = (&mut out.achieved_x[..n], &mut out.achieved_y[..n]);
        let o_steps = &mut out.episode_steps[..n];
        let o_path = &mut out.episode_path_length[..n];
        o_coll.copy_from_slice(blocked);
        for i in 0..n {
            let collided = blocked[i];
            let (xi, yi, qxi, qyi) = (x[i], y[i], qx[i], qy[i]);
            let moved = Point::new(ax[i], ay[i]).norm();
            let pos = Point::new(select(collided, xi, qxi), select(collided, yi, qyi));
            let goal = Point::new(gx[i], gy[i]);
            o_reward[i] = reward.reward(pos, goal, collided);
            o_term[i] = reward.reached(pos, goal);
            o_x[i] = pos.x;
            o_y[i] = pos.y;
            path[i] += if collided { 0.0 } else { moved };
        }
        for i in 0..n {
            let s = steps[i] + 1;
            let truncated = !o_term[i] & (s >= limits[i]);
            let done = o_term[i] | truncated;
            o_trunc[i] = truncated;
            o_steps[i] = if done { s } else { 0 };
            // An ended episode starts again at its start (auto-reset).
            steps[i] = if done { 0 } else { s };
        }
        for i in 0..n {
            let done = o_term[i] | o_trunc[i];
            let p = path[i];
            o_path[i] = if done { p } else { 0.0 };
            path[i] = if done { 0.0 } else { p };
            x[i] = if done { sx[i] } else { o_x[i] };
            y[i] = if done { sy[i] } else { o_y[i] };
        }
    }
}
