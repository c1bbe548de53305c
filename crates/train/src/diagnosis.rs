//! [`Diagnosis`]: why a run on one map ended without reaching its goal, and what to try.
//!
//! A user training on their own map expects it to converge, or to be told why not. When the
//! final greedy episode fails, the summary says where it ended and how far that is from the
//! goal along the exact shortest path, how often it was blocked, whether training
//! episodes ever reached the goal, whether the shortest path fits in the step limit, and
//! the narrowest passage that path goes through ([`Map::passage_width`]); then the
//! configuration changes that address what it found, most likely first.

use rlpath_agents::Discount;
use rlpath_env::MaxSteps;
use rlpath_map::{Map, Point};
use rlpath_worlds::GoalDistance;
use serde::{Deserialize, Serialize};

use crate::config::RunConfig;
use crate::learner::configured_discount;

/// Training episodes counted as the end of the run for [`Diagnosis::recent_reached`].
pub const RECENT_EPISODES: usize = 100;

/// A passage of the exact shortest path: where it bends and the free width there (for
/// the robot's centre).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Passage {
    pub at: [f64; 2],
    pub width: f64,
}

impl Passage {
    /// The narrowest passage of the exact shortest path from `map`'s start to the goal of
    /// `field` ([`Map::narrowest_passage`]; `None` for a path without such a bend).
    pub fn of_shortest_path(map: &Map, field: &GoalDistance<'_>) -> Option<Self> {
        field
            .path_from(map.start())
            .and_then(|path| map.narrowest_passage(&path))
            .map(|(at, width)| Self {
                at: at.to_array(),
                width,
            })
    }
}

/// Why the final greedy episode on one map failed (`summary.json`'s `diagnosis`). See the
/// [module docs](self).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Diagnosis {
    /// Where the final greedy episode ended.
    pub end: [f64; 2],
    /// The exact shortest distance from `end` to the goal (`None`: walled off), and the
    /// share of the shortest path from the start that this leaves behind.
    pub remaining: Option<f64>,
    pub progress: Option<f64>,
    /// The final greedy episode reached the goal (with blocked moves, so it still failed).
    pub reached: bool,
    /// Steps the final greedy episode took, and how many of them were blocked.
    pub steps: u32,
    pub blocked: u32,
    /// Its last accepted moves stayed within two steps' length of `end`: the policy stands
    /// still there (or pushes into an obstacle).
    pub stalled: bool,
    /// Training episodes that reached the goal, of all of them, and of the last
    /// [`RECENT_EPISODES`].
    pub training_reached: usize,
    pub training_episodes: usize,
    pub recent_reached: usize,
    /// Steps of the largest move (`env.max_action`) the exact shortest path needs, and the
    /// step limit of the episodes.
    pub optimal_steps: f64,
    pub step_limit: u32,
    /// The narrowest passage the exact shortest path goes through, where it has bends.
    pub narrowest_passage: Option<Passage>,
    /// What to try, most likely first: each a line naming the configuration keys.
    pub hints: Vec<String>,
}

/// What [`Diagnosis::new`] reads of the final greedy episode.
pub struct GreedyEpisode<'a> {
    /// Its positions after each accepted move, from the start.
    pub waypoints: &'a [Point],
    pub reached: bool,
    pub steps: u32,
    /// Blocked moves.
    pub collisions: u32,
}

/// Accepted moves at the end of an episode looked at for [`Diagnosis::stalled`].
const STALL_MOVES: usize = 10;

impl Diagnosis {
    /// The diagnosis of `greedy`, the failed final greedy episode of a run of `config` on
    /// `map`, whose training episodes reached the goal where `training` says so, its
    /// episodes limited to `step_limit` steps.
    pub fn new(
        config: &RunConfig,
        map: &Map,
        greedy: &GreedyEpisode,
        training: &[bool],
        step_limit: u32,
    ) -> Self {
        let field = GoalDistance::new(map, map.goal());
        let end = greedy.waypoints.last().copied().unwrap_or(map.start());
        let remaining = Some(field.distance(end)).filter(|d| d.is_finite());
        let max_action = config.env.max_action;
        let tail = &greedy.waypoints[greedy.waypoints.len().saturating_sub(STALL_MOVES)..];
        let stalled = !greedy.reached && tail.iter().all(|p| p.dist(end) <= 2.0 * max_action);
        let reached = |eps: &[bool]| eps.iter().filter(|&&r| r).count();
        let episodes = training;
        let recent = &episodes[episodes.len().saturating_sub(RECENT_EPISODES)..];
        let optimal = field.distance(map.start());
        let narrowest_passage = Passage::of_shortest_path(map, &field);
        let mut d = Self {
            end: end.to_array(),
            remaining,
            progress: remaining
                .filter(|_| optimal > 0.0 && optimal.is_finite())
                .map(|r| (1.0 - r / optimal).clamp(0.0, 1.0)),
            reached: greedy.reached,
            steps: greedy.steps,
            blocked: greedy.collisions,
            stalled,
            training_reached: reached(episodes),
            training_episodes: episodes.len(),
            recent_reached: reached(recent),
            optimal_steps: optimal / max_action,
            step_limit,
            narrowest_passage,
            hints: Vec::new(),
        };
        d.hints = d.hints_for(config);
        d
    }

    /// The configuration changes that address what was found, most likely first.
    fn hints_for(&self, config: &RunConfig) -> Vec<String> {
        let mut hints = Vec::new();
        let auto_steps = config.env.max_steps == MaxSteps::Auto;
        if !auto_steps && self.optimal_steps > 0.5 * f64::from(self.step_limit) {
            hints.push(format!(
                "env.max_steps = \"auto\" (the step limit follows the map): the shortest path \
                 needs {:.0} of the {} steps an episode may take",
                self.optimal_steps.ceil(),
                self.step_limit
            ));
        }
        if let (section, Discount::Fixed(g)) = configured_discount(config) {
            let horizon = 1.0 / (1.0 - g);
            let steps = self.optimal_steps.ceil();
            if g < 1.0 && horizon < Discount::AUTO_HORIZONS * steps {
                let key = format!("{section}.gamma");
                hints.push(format!(
                    "{key} = \"auto\" (the discount follows the map): {key} = {g} looks about \
                     {horizon:.0} steps ahead, and the shortest path takes {steps:.0}, so the \
                     goal's reward fades before it reaches the start"
                ));
            }
        }
        if config.train.shaping.is_none() {
            let why = if self.training_reached == 0 {
                "no training episode reached the goal, so exploration never found it; "
            } else {
                ""
            };
            hints.push(format!(
                "train.shaping = {{ potential = \"geodesic\" }}: {why}it rewards progress \
                 along the exact shortest path (potential-based, so the optimal policy stays \
                 the same)"
            ));
        }
        if self.training_reached == 0 && config.train.start_curriculum().is_none() {
            hints.push(
                "train.curriculum = { along = \"path\" }: episodes start near the goal on the \
                 shortest path and move out as the policy succeeds"
                    .into(),
            );
        }
        if let Some(p) = self.narrowest_passage {
            if p.width < config.env.max_action {
                hints.push(format!(
                    "the shortest path goes through a passage {:.2} wide (free for the robot's \
                     centre) at ({:.2}, {:.2}), narrower than one step (env.max_action = {}): \
                     the policy must aim its steps through it, which takes many episodes",
                    p.width, p.at[0], p.at[1], config.env.max_action
                ));
                if config.env.r_collision < config.env.r_step {
                    hints.push(format!(
                        "env.r_collision = {} (what any step costs): a move blocked by the \
                         passage's walls then costs no more than a step, so exploring it costs \
                         less (in this world a blocked move never helps: the optimal policy \
                         stays the same)",
                        config.env.r_step
                    ));
                }
            }
        }
        hints.push(format!(
            "more episodes (episodes = {})",
            2 * self.training_episodes.max(1)
        ));
        hints
    }

    /// The diagnosis in a few lines of plain text, without the hints.
    pub fn findings(&self) -> Vec<String> {
        let mut lines = Vec::new();
        let where_ = format!("({:.2}, {:.2})", self.end[0], self.end[1]);
        let how = if self.stalled && self.blocked > 0 {
            format!(", stuck there after {} blocked moves", self.blocked)
        } else if self.stalled {
            ", standing still there".to_string()
        } else if self.blocked > 0 {
            format!(", {} of its moves blocked", self.blocked)
        } else {
            String::new()
        };
        if self.reached {
            lines.push(format!(
                "the greedy policy reached the goal, but after {} blocked moves (an \
                 evaluation succeeds only without any)",
                self.blocked
            ));
        } else {
            match (self.remaining, self.progress) {
                (Some(r), Some(p)) => lines.push(format!(
                    "the greedy policy ended at {where_}, {r:.2} from the goal along the shortest \
                 path ({:.0} % of the way){how}",
                    100.0 * p
                )),
                _ => lines.push(format!("the greedy policy ended at {where_}{how}")),
            }
        }
        lines.push(format!(
            "training episodes reached the goal {} times in {} ({} in the last {}), from \
             all their starts (the map's, random and near-goal ones)",
            self.training_reached,
            self.training_episodes,
            self.recent_reached,
            RECENT_EPISODES.min(self.training_episodes)
        ));
        lines
    }
}
