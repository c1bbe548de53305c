//! [`Navigator`]: a trained policy run on any map, from any start to any goal, alone or as
//! the local controller under a global plan (`--subgoals exact` or `astar`, or `sensed`
//! on what its scans have shown), with or without the shield (`--shield`).
//!
//! A policy is a run directory, or a policy directory laid out as one (`config.toml`,
//! `map.toml`, `checkpoint.safetensors`): the bundled navigator under `policies/` is one.
//! An episode uses the policy's step and reward settings and its observation; its step
//! limit follows the map when the policy was trained with `max_steps = "auto"`.
//!
//! With subgoals, the policy is not given the goal but a *carrot* on a path to it planned
//! with more clearance than the robot needs ([`SUBGOAL_MARGINS`]: the widest that finds a
//! way; under the shield, at first, the widest whose path keeps the way of the path at
//! the robot's own clearance, within [`SUBGOAL_DETOUR`] of its length): the farthest point
//! of the path within `lookahead` of the robot and in its line of sight, at or after the
//! robot's progress along the path, and the goal itself once that is in reach. The path
//! is the exact shortest one (`exact`: the visibility graph) or a grid A* one (`astar`).
//! The policy's step is cut to the carrot when it would pass it ([`clip_to_carrot`]: the
//! policy aims only to within the goal's tolerance). The episode still ends at the real
//! goal.
//!
//! Each greedy decision is the mean of the policy's decisions in the eight quarter-turned
//! and mirrored images of its input, turned back ([`symmetric`]; off with
//! [`Navigator::set_symmetric`]): the policy was trained on all eight images, and the
//! mean is exactly equivariant where the network is so only roughly.
//!
//! With `sensed` the map is not known in advance: the path is planned on the robot's own
//! occupancy grid, built from a range scan at every step, with unseen space taken as
//! free, and planned again as the scans close it ([`sensed`]).
//!
//! With the *shield* ([`Control::shield`]), a move the policy chooses that would be
//! blocked, or met by a mover during the step (the movers' courses are part of the map,
//! as the baselines among them know them too), is not made: the policy's own exploring actions are drawn instead, up to
//! [`SHIELD_SAMPLES`] of them, and the first free one is taken; when none is free, the
//! chosen move slides along the obstacle (its x or its y part alone), or else is
//! shortened to the free part of it; among movers, before that, the free move of 16
//! directions (full or half length, or staying) nearest the chosen one's end. Among
//! movers "free" also means safe for the steps after: every move above is kept only if
//! the robot can still keep clear of every mover for [`SHIELD_HORIZON`] (5) more steps
//! ([`lookahead`]); only when no move is safe is the nearest merely free one taken. The map is known (the readings come from it), so
//! this is a check of the move, a safety layer under a learned controller (Alshiekh et
//! al. 2018, "Safe reinforcement learning via shielding"); without it, a deterministic
//! policy whose move is blocked sees the same inputs again and repeats the blocked move
//! until the step limit. The shield also breaks standstills: when the last
//! `STALL_STEPS` (8) positions all lie within `STALL_RADIUS` (1) of the one before them,
//! the policy acts with its exploring (sampled) actions until it moves on, where a greedy
//! policy would dither in front of a narrow door for ever, and the subgoal path (if any)
//! is planned again from where the robot stands, at most once per `STALL_STEPS` steps
//! (with the widest margin that finds a way, however long: a gap the margins close,
//! which the first plan may have taken, is not taken again).

use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::Instant;

use rlpath_agents::Agent;
use rlpath_env::{Env, GoalEnv, PathWorld};
use rlpath_map::{Map, Point};
use rlpath_train::files::Which;
use rlpath_train::{RunConfig, SavedRun, Streams};

use crate::error::ExperimentError;

mod grid_line;
mod lookahead;
mod sensed;
mod subgoals;
mod symmetric;

use lookahead::{escapable, moves, step_free};
pub use lookahead::{SHIELD_BUDGET, SHIELD_HORIZON};
use sensed::SensedPlan;
pub use sensed::{
    SensedGrid, JOIN_DISTANCE, MAX_SENSED_CELLS, NEAR_COST, SCAN_RAYS, SENSED_MARGIN, SENSED_RANGE,
    SENSED_RESOLUTION, STRAY_DISTANCE,
};
pub use subgoals::{
    clip_to_carrot, Subgoals, CARROT_STEP_FLOOR, SUBGOAL_DETOUR, SUBGOAL_MARGIN, SUBGOAL_MARGINS,
};
use subgoals::{replan_carrot, subgoal_path, Carrot};
use symmetric::Symmetric;

/// How a policy is run: what it is told of the goal, and whether the shield checks its
/// moves (see the [module docs](self)).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Control {
    pub subgoals: Subgoals,
    pub shield: bool,
}

impl Control {
    /// The policy alone: the goal itself, no shield.
    pub const PLAIN: Control = Control {
        subgoals: Subgoals::None,
        shield: false,
    };

    pub fn new(subgoals: Subgoals, shield: bool) -> Self {
        Self { subgoals, shield }
    }

    /// The method's name in tables: `navigator`, then `+astar` with subgoals and
    /// `+shield` with the shield.
    pub fn method_name(&self) -> String {
        let mut name = String::from("navigator");
        if self.subgoals != Subgoals::None {
            name.push('+');
            name.push_str(self.subgoals.name());
        }
        if self.shield {
            name.push_str("+shield");
        }
        name
    }
}

/// One navigation episode.
#[derive(Clone, Debug, PartialEq)]
pub struct NavEpisode {
    /// Reached the goal with no blocked move (PATHWORLD.md's success).
    pub success: bool,
    pub reached: bool,
    /// A mover struck the robot (the episode's end; counted in `collisions` too).
    pub struck: bool,
    /// Blocked moves.
    pub collisions: u32,
    pub steps: u32,
    /// The step limit of the episode.
    pub step_limit: u32,
    /// Moves the shield changed (0 without it).
    pub shielded: u32,
    pub path_length: f64,
    /// Every position, from the start.
    pub waypoints: Vec<Point>,
    /// The position at every time, from the start: one per step, blocked ones included
    /// (what an animation shows, in step with the movers).
    pub trajectory: Vec<Point>,
    /// Seconds spent deciding (observation and network; the subgoal search excluded).
    pub decision_seconds: f64,
    /// Seconds of the subgoal search (0 without subgoals).
    pub planning_seconds: f64,
    /// Under `--subgoals sensed`, what the robot's scans showed blocked by the end.
    pub sensed: Option<SensedGrid>,
}

impl NavEpisode {
    /// Decisions per second over the episode.
    pub fn decisions_per_second(&self) -> f64 {
        if self.decision_seconds > 0.0 {
            f64::from(self.steps) / self.decision_seconds
        } else {
            0.0
        }
    }
}

/// A trained policy, ready to navigate. See the [module docs](self).
pub struct Navigator {
    dir: PathBuf,
    config: RunConfig,
    agent: Box<dyn Agent>,
    rng: rlpath_agents::AgentRng,
    /// Greedy decisions averaged over the square's eight symmetries (see [`symmetric`]).
    symmetric: bool,
}

/// A standstill under the shield: this many steps ...
const STALL_STEPS: usize = 8;
/// ... all within this distance of where they started.
const STALL_RADIUS: f64 = 1.0;

/// How many of the policy's exploring actions the shield tries for a free move.
pub const SHIELD_SAMPLES: usize = 16;
/// Directions the shield tries among movers when no exploring action is free.
pub const SHIELD_DIRECTIONS: usize = 16;

impl Navigator {
    /// Loads the policy of a run or policy directory.
    ///
    /// # Errors
    /// A missing or damaged `config.toml`, `map.toml` or checkpoint, named.
    pub fn load(dir: &Path) -> Result<Self, ExperimentError> {
        Self::load_which(dir, Which::Last)
    }

    /// As [`Navigator::load`], from the checkpoint `which` names: `Which::Best` is a run's
    /// best evaluated policy (`best.safetensors`; over many maps, the highest SPL of its
    /// evaluation episodes).
    ///
    /// # Errors
    /// Those of [`Navigator::load`]; for `Which::Best`, a directory without the file.
    pub fn load_which(dir: &Path, which: Which) -> Result<Self, ExperimentError> {
        let saved = SavedRun::load_which(dir, None, which)?;
        let agent = saved.agent()?;
        let rng = Streams::new(saved.config.seed).act;
        Ok(Self {
            dir: dir.to_path_buf(),
            config: saved.config,
            agent,
            rng,
            symmetric: true,
        })
    }

    /// Whether greedy decisions are averaged over the square's eight symmetries (the
    /// default; [`symmetric`]): where the observation can be turned (the transferable
    /// `ego` one). Off, each decision is the policy's own, as
    /// `rlpath eval` and Python's `Policy.act` give it.
    pub fn set_symmetric(&mut self, on: bool) {
        self.symmetric = on;
    }

    /// Whether this policy's greedy decisions are averaged over the symmetries: set
    /// ([`Navigator::set_symmetric`]) and possible for its observation.
    pub fn is_symmetric(&self) -> bool {
        self.symmetric && self.config.observation.check_dihedral().is_ok()
    }

    pub fn dir(&self) -> &Path {
        &self.dir
    }

    pub fn config(&self) -> &RunConfig {
        &self.config
    }

    /// Whether the policy's inputs carry over to maps it was not trained on (the `ego`
    /// observation); a position observation only means something on maps of its size.
    pub fn is_transferable(&self) -> bool {
        self.config.observation.is_transferable()
    }

    /// One greedy episode on `map` from `start` to `goal`, whose exact shortest path is
    /// `optimal_length` long (for the step limit of `max_steps = "auto"`). The shield's
    /// draws come from a stream seeded by the policy's seed afresh for each episode, so an
    /// episode does not depend on the ones run before it.
    ///
    /// # Errors
    /// A start or goal that is not free; no path for the subgoals.
    pub fn run(
        &mut self,
        map: &Arc<Map>,
        start: Point,
        goal: Point,
        optimal_length: f64,
        control: Control,
    ) -> Result<NavEpisode, ExperimentError> {
        let mut env = PathWorld::with_observation(
            map.clone(),
            self.config.env.clone(),
            self.config.observation.clone(),
        )
        .map_err(rlpath_train::TrainError::from)?;
        env.reset_to(start, goal)
            .map_err(rlpath_train::TrainError::from)?;
        let step_limit = self
            .config
            .env
            .max_steps
            .limit(optimal_length, env.max_action());
        env.set_step_limit(step_limit);
        let t_plan = Instant::now();
        // The carrot, its lookahead and the grid's resolution (none: exact paths).
        let mut path = match control.subgoals {
            Subgoals::None | Subgoals::Replan { .. } | Subgoals::Sensed { .. } => None,
            Subgoals::Astar {
                resolution,
                lookahead,
            } => Some((
                Carrot::new(subgoal_path(
                    map,
                    start,
                    goal,
                    Some(resolution),
                    control.shield,
                )?),
                lookahead,
                Some(resolution),
            )),
            Subgoals::Exact { lookahead } => Some((
                Carrot::new(subgoal_path(map, start, goal, None, control.shield)?),
                lookahead,
                None,
            )),
        };
        // The robot's own map, for `sensed`: scanning to the policy's range.
        let mut sensed = match control.subgoals {
            Subgoals::Sensed { lookahead } => Some((
                SensedPlan::new(
                    map,
                    self.config.observation.max_range().unwrap_or(SENSED_RANGE),
                ),
                lookahead,
            )),
            _ => None,
        };
        let mut planning_seconds = t_plan.elapsed().as_secs_f64();
        let mut replanned_at = 0usize;
        let (od, n) = (env.observation_dim(), env.obs_dim());
        let mut obs = vec![0.0f32; n];
        let mut a = vec![0.0f32; env.action_dim()];
        let mut action = vec![0.0f64; env.action_dim()];
        let m = env.max_action();
        let mut waypoints = vec![env.position()];
        let mut trajectory = vec![env.position()];
        let mut decision_seconds = 0.0;
        let mut shielded = 0u32;
        let mut symmetric = self.is_symmetric().then(|| Symmetric::new(n));
        self.rng = Streams::new(self.config.seed).act;
        loop {
            // A standstill: the last STALL_STEPS positions all within STALL_RADIUS of
            // the one before them; the policy's exploring actions then, until it leaves,
            // and a new subgoal path from where it stands (once per STALL_STEPS steps).
            let n = waypoints.len();
            let stalled = control.shield
                && n > STALL_STEPS
                && waypoints[n - STALL_STEPS..]
                    .iter()
                    .all(|p| p.dist(waypoints[n - 1 - STALL_STEPS]) < STALL_RADIUS);
            if let Some((carrot, _, resolution)) = path.as_mut() {
                if stalled && n >= replanned_at + STALL_STEPS {
                    let t_plan = Instant::now();
                    if let Ok(p) = subgoal_path(map, env.position(), goal, *resolution, false) {
                        *carrot = Carrot::new(p);
                    }
                    planning_seconds += t_plan.elapsed().as_secs_f64();
                    replanned_at = n;
                }
            }
            // The scan, and the carrot on the sensed map.
            let sensed_target = match sensed.as_mut() {
                Some((plan, lookahead)) => {
                    let t_plan = Instant::now();
                    if stalled && n >= replanned_at + STALL_STEPS {
                        plan.invalidate();
                        replanned_at = n;
                    }
                    plan.sense(map, env.position());
                    let target = plan.carrot(env.position(), goal, *lookahead);
                    planning_seconds += t_plan.elapsed().as_secs_f64();
                    Some(target)
                }
                None => None,
            };
            let t = Instant::now();
            let p = env.position();
            // The carrot on a path planned in advance: the policy's step stops there.
            let stop_at = path
                .as_mut()
                .map(|(carrot, lookahead, _)| carrot.next(map, p, *lookahead));
            // What the policy is told to go to instead of the goal (none: the goal).
            let target = match (sensed_target.or(stop_at), control.subgoals) {
                (Some(target), _) => Some(target),
                (None, Subgoals::Replan { lookahead }) => Some(replan_carrot(
                    map,
                    p,
                    goal,
                    f64::from(env.steps()),
                    lookahead,
                )),
                (None, _) => None,
            };
            match target {
                Some(target) => {
                    env.write_observation(&mut obs[..od]);
                    env.write_goal(p, target, &mut obs[od..]);
                }
                None => env.write_obs(&mut obs),
            }
            match symmetric.as_mut() {
                Some(sym) if !stalled => {
                    sym.act(self.agent.as_mut(), env.observation_builder(), &obs, &mut a);
                }
                _ => self.agent.act(&obs, stalled, &mut self.rng, &mut a),
            }
            for (o, &v) in action.iter_mut().zip(&a) {
                *o = f64::from(v) * m;
            }
            if let Some(carrot) = stop_at {
                clip_to_carrot(&mut action, p, carrot);
            }
            if control.shield && !self.shield_move(&env, &obs, &mut action)? {
                shielded += 1;
            }
            decision_seconds += t.elapsed().as_secs_f64();
            let s = env.step(&action).map_err(rlpath_train::TrainError::from)?;
            if !s.collided {
                waypoints.push(s.achieved);
            }
            trajectory.push(s.achieved);
            if s.done() {
                return Ok(NavEpisode {
                    success: s.reached() && env.collisions() == 0,
                    reached: s.reached(),
                    struck: s.struck,
                    collisions: env.collisions(),
                    steps: env.steps(),
                    step_limit,
                    shielded,
                    path_length: env.path_length(),
                    waypoints,
                    trajectory,
                    decision_seconds,
                    planning_seconds,
                    sensed: sensed.take().map(|(plan, _)| plan.into_grid()),
                });
            }
        }
    }
}

impl Navigator {
    /// The shield's check of `action` (world units) at the robot's place: `true` when its
    /// move is free; otherwise `action` is replaced by a free one (see the
    /// [module docs](self)) and `false` is returned.
    fn shield_move(
        &mut self,
        env: &PathWorld,
        obs: &[f32],
        action: &mut [f64],
    ) -> Result<bool, ExperimentError> {
        let map = env.map();
        let p = env.position();
        let t = f64::from(env.steps());
        let m = env.max_action();
        let movers = !map.movers().is_empty();
        // Free: the step itself meets nothing. Safe: free, and among movers the robot can
        // keep clear of them for SHIELD_HORIZON steps after it.
        // One look-ahead budget for the whole decision (see `lookahead::SHIELD_BUDGET`).
        let budget = std::cell::Cell::new(SHIELD_BUDGET);
        let check =
            |env: &PathWorld, action: &[f64], safe: bool| -> Result<bool, ExperimentError> {
                let q = env
                    .proposed(action)
                    .map_err(rlpath_train::TrainError::from)?;
                if !step_free(map, p, q, t) {
                    return Ok(false);
                }
                if !safe || !movers {
                    return Ok(true);
                }
                let mut left = budget.get();
                let ok = escapable(map, q, t + 1.0, SHIELD_HORIZON, m, &mut left);
                budget.set(left);
                Ok(ok)
            };
        if check(env, action, true)? {
            return Ok(true);
        }
        // PathWorld's actions are 2-D (`Env::action_dim`): no allocation per step.
        let mut a = [0.0f32; 2];
        let mut tried = [0.0f64; 2];
        for _ in 0..SHIELD_SAMPLES {
            self.agent.act(obs, true, &mut self.rng, &mut a);
            for (o, &v) in tried.iter_mut().zip(&a) {
                *o = f64::from(v) * m;
            }
            if check(env, &tried, true)? {
                action.copy_from_slice(&tried);
                return Ok(false);
            }
        }
        // Sliding along the obstacle (all of them are axis-aligned): the move's larger
        // component alone, then the other.
        let mut axes = [[action[0], 0.0], [0.0, action[1]]];
        if action[1].abs() > action[0].abs() {
            axes.swap(0, 1);
        }
        for slide in axes {
            if slide != [0.0, 0.0] && check(env, &slide, true)? {
                action.copy_from_slice(&slide);
                return Ok(false);
            }
        }
        // Among movers: the safe move (staying, or SHIELD_DIRECTIONS directions at full
        // and half length) that ends nearest where the chosen one would have; when none is
        // safe, the nearest free one.
        if movers {
            let want = Point::new(p.x + action[0], p.y + action[1]);
            for safe in [true, false] {
                let mut best: Option<(f64, [f64; 2])> = None;
                for cand in moves(m) {
                    let d = Point::new(p.x + cand[0], p.y + cand[1]).dist(want);
                    if best.is_none_or(|(b, _)| d < b) && check(env, &cand, safe)? {
                        best = Some((d, cand));
                    }
                }
                if let Some((_, cand)) = best {
                    action.copy_from_slice(&cand);
                    return Ok(false);
                }
            }
        }
        let free = |env: &PathWorld, action: &[f64]| check(env, action, false);
        // The free part of the chosen move: the move is free up to some fraction of it
        // and blocked beyond, so halve the interval between the two.
        let (mut lo, mut hi) = (0.0f64, 1.0f64);
        for _ in 0..40 {
            let mid = 0.5 * (lo + hi);
            let part = [action[0] * mid, action[1] * mid];
            if free(env, &part)? {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        for v in action.iter_mut() {
            *v *= lo;
        }
        Ok(false)
    }
}
