//! Benchmarks of policies and planners on the same episodes: what `rlpath benchmark`
//! runs.
//!
//! A [`Suite`] is a list of [`BenchEpisode`]s (a map, a start, a goal and the exact
//! shortest path's length), read from a directory of map files, generated from a map
//! family's split, or taken from a MovingAI scenario file ([`suite`]). Every method runs
//! every episode; [`summarise`] folds the results per method and group (the family, the
//! scenario's map, the directory) into the measures of the navigation literature:
//!
//! - success rate: reached the goal with no blocked move (PATHWORLD.md's success; a
//!   planner succeeds when it returns a valid path);
//! - collision rate: episodes with a blocked move; time-out rate: episodes that did not
//!   reach the goal in their step limit (a planner that returns no path times out);
//! - SPL (Anderson et al. 2018): the mean of `S_i L_i / max(L_i, P_i)`, `L_i` the exact
//!   shortest length to the goal region, `P_i` the length of the path taken up to the
//!   goal region, the same for every method: a planner's polyline is cut where it first
//!   enters the region, a stepped method's (the policy's, a baseline's) last step where
//!   it enters it ([`stepped_length_to_region`]); the step's rest, inside the region,
//!   is not counted, as the rest of a planner's polyline is not;
//! - mean path over optimal on the successes (`P_i / L_i`, both to the goal region);
//! - time per decision: a policy's mean time per step (observation and network), a
//!   planner's time for its whole plan (its one decision).
//!
//! [`run_benchmark_with_examples`] also keeps a few episodes ([`choose_examples`]) with
//! every method's path ([`Example`]), for the figures; `episodes.csv` holds no paths.

mod lengths;
pub mod output;
pub mod reactive;
pub mod suite;

use std::time::Instant;

use rlpath_map::{Map, Point};
use rlpath_planners::{exact_shortest_path, GridAstar, PlannerKind, ReactiveKind};
use rlpath_train::metrics::{optimal_to_region, spl_term};
use serde::{Deserialize, Serialize};

use crate::error::ExperimentError;
use crate::navigate::{Control, Navigator};

pub use lengths::{length_to_region, stepped_length_to_region};
pub use output::{table_markdown, write_benchmark};
pub use suite::{BenchEpisode, Suite, SuiteOptions, SuiteSpec};

/// A method of a benchmark.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Method {
    /// The loaded policy, with or without A* subgoals and the shield.
    Policy(Control),
    /// A classical planner.
    Planner(PlannerKind),
    /// A baseline controller stepped in the environment (movers seen or not).
    Reactive(ReactiveKind),
}

impl Method {
    /// The method's name in tables: `navigator`, `navigator+astar`, `navigator+shield`,
    /// `navigator+astar+shield`, or the planner's.
    pub fn name(&self) -> String {
        match self {
            Method::Policy(c) => c.method_name(),
            Method::Planner(k) => k.name().into(),
            Method::Reactive(k) => k.name().into(),
        }
    }
}

/// One method on one episode.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct EpisodeResult {
    pub method: String,
    pub group: String,
    pub map: String,
    /// The episode's index in the suite.
    pub index: usize,
    pub start_x: f64,
    pub start_y: f64,
    pub goal_x: f64,
    pub goal_y: f64,
    pub success: bool,
    /// A blocked move, or a mover's strike.
    pub collided: bool,
    /// A mover struck the robot (which ended the episode).
    #[serde(default)]
    pub struck: bool,
    /// The episode ran out of steps (or a planner found no path).
    pub timed_out: bool,
    /// The path taken: a stepped method's to where it stopped, a planner's polyline whole
    /// (to the goal).
    pub path_length: f64,
    /// The path taken up to where it enters the goal region (`path_length` when it never
    /// does): what SPL and the path ratio measure, for every method alike.
    #[serde(default)]
    pub path_to_region: f64,
    /// The exact shortest path's length to the goal.
    pub optimal_length: f64,
    /// The exact shortest length to the goal region.
    pub optimal_to_region: f64,
    /// The published optimum, for MovingAI scenario rows (8-connected grid length).
    pub published_length: Option<f64>,
    pub spl: f64,
    pub steps: u32,
    /// Seconds per decision (see the [module docs](self)).
    pub seconds_per_decision: f64,
}

/// The measures of one method on one group of episodes (or on all: group `all`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct MethodSummary {
    pub method: String,
    pub group: String,
    pub episodes: usize,
    pub success_rate: f64,
    pub collision_rate: f64,
    /// Episodes a mover ended by striking the robot (part of `collision_rate`).
    #[serde(default)]
    pub strike_rate: f64,
    pub timeout_rate: f64,
    pub spl: f64,
    /// Mean path length over the exact optimum (both to the goal region), on the successes
    /// (`None` without any).
    pub mean_path_ratio: Option<f64>,
    /// Mean seconds per decision.
    pub seconds_per_decision: f64,
}

/// The path one method took on an example episode.
#[derive(Clone, Debug, PartialEq)]
pub struct MethodPath {
    pub method: String,
    /// A method stepped in the environment (the policy, with or without subgoals, or a
    /// baseline among movers), not a planner's one-decision path.
    pub policy: bool,
    pub success: bool,
    /// A policy's or baseline's position at every step from the start (blocked steps
    /// repeat one); a planner's polyline (empty when it found no valid path).
    pub waypoints: Vec<Point>,
}

/// An episode kept with every method's path (for figures; not written to
/// `episodes.csv`).
#[derive(Clone, Debug)]
pub struct Example {
    /// The episode's index in its suite.
    pub index: usize,
    pub episode: BenchEpisode,
    /// The exact shortest path, start to goal (empty if none was found).
    pub exact: Vec<Point>,
    /// One per method, in the order of the methods.
    pub paths: Vec<MethodPath>,
}

/// Which episodes of `suites` to keep as examples, at most `max` in all: for each suite
/// the indices of its chosen episodes. Every group gets its first episodes, as many as
/// `max` shares out among the groups (at least one each while any are left).
pub fn choose_examples(suites: &[Suite], max: usize) -> Vec<Vec<usize>> {
    let mut groups: Vec<&str> = Vec::new();
    for ep in suites.iter().flat_map(|s| &s.episodes) {
        if !groups.contains(&ep.group.as_str()) {
            groups.push(&ep.group);
        }
    }
    let per_group = (max / groups.len().max(1)).max(1);
    let mut taken = vec![0usize; groups.len()];
    let mut total = 0;
    suites
        .iter()
        .map(|s| {
            let mut keep = Vec::new();
            for (i, ep) in s.episodes.iter().enumerate() {
                let g = groups.iter().position(|g| *g == ep.group).unwrap_or(0);
                if total < max && taken[g] < per_group {
                    taken[g] += 1;
                    total += 1;
                    keep.push(i);
                }
            }
            keep
        })
        .collect()
}

/// Runs `methods` on every episode of `suite`; `policy` is needed for the policy methods.
/// `on_episode` is called after each (method, episode), for progress.
///
/// # Errors
/// A policy method without a policy; an episode the policy cannot run (a start or goal
/// that is not free).
pub fn run_benchmark(
    suite: &Suite,
    methods: &[Method],
    policy: Option<&mut Navigator>,
    seed: u64,
    on_episode: impl FnMut(&EpisodeResult),
) -> Result<Vec<EpisodeResult>, ExperimentError> {
    run_benchmark_with_examples(suite, methods, policy, seed, &[], on_episode).map(|(r, _)| r)
}

/// [`run_benchmark`], keeping the episodes of `suite` at the indices `examples` (see
/// [`choose_examples`]) with every method's path, in the order of `examples`.
///
/// # Errors
/// As [`run_benchmark`].
pub fn run_benchmark_with_examples(
    suite: &Suite,
    methods: &[Method],
    mut policy: Option<&mut Navigator>,
    seed: u64,
    examples: &[usize],
    mut on_episode: impl FnMut(&EpisodeResult),
) -> Result<(Vec<EpisodeResult>, Vec<Example>), ExperimentError> {
    let mut kept: Vec<Example> = examples
        .iter()
        .filter_map(|&index| {
            let episode = suite.episodes.get(index)?.clone();
            let exact = episode
                .map
                .with_start_goal(episode.start, episode.goal)
                .ok()
                .and_then(|m| exact_shortest_path(&m).ok())
                .map(|p| p.waypoints)
                .unwrap_or_default();
            Some(Example {
                index,
                episode,
                exact,
                paths: Vec::with_capacity(methods.len()),
            })
        })
        .collect();
    let mut out = Vec::with_capacity(suite.episodes.len() * methods.len());
    for method in methods {
        for (index, ep) in suite.episodes.iter().enumerate() {
            let (r, waypoints) = match method {
                Method::Policy(control) => {
                    let nav = policy.as_deref_mut().ok_or_else(|| {
                        ExperimentError::Usage("a policy method needs --policy".into())
                    })?;
                    run_policy(nav, ep, index, *control, &method.name())?
                }
                Method::Planner(kind) => run_one_planner(ep, index, *kind, seed)?,
                Method::Reactive(kind) => {
                    let env = policy
                        .as_deref()
                        .map_or_else(reactive::default_env, |n| n.config().env.clone());
                    reactive::run_reactive(ep, index, *kind, &env)?
                }
            };
            on_episode(&r);
            for x in kept.iter_mut().filter(|x| x.index == index) {
                x.paths.push(MethodPath {
                    method: r.method.clone(),
                    policy: !matches!(method, Method::Planner(_)),
                    success: r.success,
                    waypoints: waypoints.clone(),
                });
            }
            out.push(r);
        }
    }
    Ok((out, kept))
}

pub(crate) fn base(ep: &BenchEpisode, index: usize, method: &str) -> EpisodeResult {
    EpisodeResult {
        method: method.to_string(),
        group: ep.group.clone(),
        map: ep.map.name().to_string(),
        index,
        start_x: ep.start.x,
        start_y: ep.start.y,
        goal_x: ep.goal.x,
        goal_y: ep.goal.y,
        success: false,
        collided: false,
        struck: false,
        timed_out: false,
        path_length: 0.0,
        path_to_region: 0.0,
        optimal_length: ep.optimal_length,
        optimal_to_region: region_optimum(&ep.map, ep.goal, ep.optimal_length),
        published_length: ep.published_length,
        spl: 0.0,
        steps: 0,
        seconds_per_decision: 0.0,
    }
}

/// The exact shortest length to the region around `goal` (which may not be the map's).
fn region_optimum(map: &Map, goal: Point, optimal: f64) -> f64 {
    if goal == map.goal() {
        optimal_to_region(map, optimal)
    } else {
        match map.with_start_goal(map.start(), goal) {
            Ok(m) => optimal_to_region(&m, optimal),
            Err(_) => optimal,
        }
    }
}

fn run_policy(
    nav: &mut Navigator,
    ep: &BenchEpisode,
    index: usize,
    control: Control,
    name: &str,
) -> Result<(EpisodeResult, Vec<Point>), ExperimentError> {
    let e = nav.run(&ep.map, ep.start, ep.goal, ep.optimal_length, control)?;
    let mut r = base(ep, index, name);
    r.success = e.success;
    r.collided = e.collisions > 0;
    r.struck = e.struck;
    r.timed_out = !e.reached && !e.struck;
    r.path_length = e.path_length;
    r.path_to_region = stepped_length_to_region(
        e.path_length,
        &e.trajectory,
        ep.goal,
        ep.map.goal_tolerance(),
        e.reached,
    );
    r.steps = e.steps;
    r.spl = spl_term(e.success, r.optimal_to_region, r.path_to_region);
    r.seconds_per_decision = if e.steps > 0 {
        e.decision_seconds / f64::from(e.steps)
    } else {
        0.0
    };
    Ok((r, e.trajectory))
}

fn run_one_planner(
    ep: &BenchEpisode,
    index: usize,
    kind: PlannerKind,
    seed: u64,
) -> Result<(EpisodeResult, Vec<Point>), ExperimentError> {
    let map = ep.map.with_start_goal(ep.start, ep.goal)?;
    let planner = kind.build(GridAstar::DEFAULT_RESOLUTION, seed);
    let t0 = Instant::now();
    let plan = planner.plan(&map);
    let seconds = t0.elapsed().as_secs_f64();
    let mut r = base(ep, index, kind.name());
    r.seconds_per_decision = seconds;
    r.steps = 1;
    let waypoints = match plan {
        Ok(p) if p.is_valid_on(&map) => {
            r.success = true;
            r.path_length = p.length;
            r.path_to_region = length_to_region(&p.waypoints, ep.goal, map.goal_tolerance());
            r.spl = spl_term(true, r.optimal_to_region, r.path_to_region);
            p.waypoints
        }
        Ok(_) => {
            r.collided = true;
            Vec::new()
        }
        Err(_) => {
            r.timed_out = true;
            Vec::new()
        }
    };
    Ok((r, waypoints))
}

/// The measures per (method, group), then per method over all groups (group `all`), in
/// the order the methods and groups first appear.
pub fn summarise(results: &[EpisodeResult]) -> Vec<MethodSummary> {
    let mut keys: Vec<(String, String)> = Vec::new();
    for r in results {
        for g in [r.group.clone(), "all".to_string()] {
            let k = (r.method.clone(), g);
            if !keys.contains(&k) {
                keys.push(k);
            }
        }
    }
    let groups: Vec<&String> = {
        let mut g: Vec<&String> = Vec::new();
        for r in results {
            if !g.contains(&&r.group) {
                g.push(&r.group);
            }
        }
        g
    };
    // With one group, `all` is the same numbers: leave it out.
    if groups.len() == 1 {
        keys.retain(|(_, g)| g != "all");
    }
    keys.sort_by_key(|(m, g)| {
        let mi = results.iter().position(|r| &r.method == m).unwrap_or(0);
        let gi = groups.iter().position(|x| *x == g).unwrap_or(usize::MAX);
        (mi, gi)
    });
    keys.into_iter()
        .map(|(method, group)| {
            let rs: Vec<&EpisodeResult> = results
                .iter()
                .filter(|r| r.method == method && (group == "all" || r.group == group))
                .collect();
            summary_of(&method, &group, &rs)
        })
        .collect()
}

fn summary_of(method: &str, group: &str, rs: &[&EpisodeResult]) -> MethodSummary {
    let n = rs.len().max(1) as f64;
    let rate = |f: &dyn Fn(&EpisodeResult) -> bool| rs.iter().filter(|r| f(r)).count() as f64 / n;
    let ratios: Vec<f64> = rs
        .iter()
        .filter(|r| r.success && r.optimal_to_region > 0.0)
        .map(|r| r.path_to_region / r.optimal_to_region)
        .collect();
    MethodSummary {
        method: method.to_string(),
        group: group.to_string(),
        episodes: rs.len(),
        success_rate: rate(&|r| r.success),
        collision_rate: rate(&|r| r.collided),
        strike_rate: rate(&|r| r.struck),
        timeout_rate: rate(&|r| r.timed_out),
        spl: rs.iter().map(|r| r.spl).sum::<f64>() / n,
        mean_path_ratio: (!ratios.is_empty())
            .then(|| ratios.iter().sum::<f64>() / ratios.len() as f64),
        seconds_per_decision: rs.iter().map(|r| r.seconds_per_decision).sum::<f64>() / n,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn result(method: &str, group: &str, success: bool, collided: bool, spl: f64) -> EpisodeResult {
        EpisodeResult {
            method: method.into(),
            group: group.into(),
            map: "m".into(),
            index: 0,
            start_x: 0.0,
            start_y: 0.0,
            goal_x: 1.0,
            goal_y: 1.0,
            success,
            collided,
            struck: false,
            timed_out: !success && !collided,
            path_length: 12.0,
            path_to_region: 12.0,
            optimal_length: 10.0,
            optimal_to_region: 10.0,
            published_length: None,
            spl,
            steps: 10,
            seconds_per_decision: 1e-5,
        }
    }

    #[test]
    fn examples_share_out_among_the_groups_in_order() {
        let map = std::sync::Arc::new(
            rlpath_map::load_map(concat!(env!("CARGO_MANIFEST_DIR"), "/../../maps/map1.toml"))
                .unwrap(),
        );
        let ep = |group: &str| BenchEpisode {
            group: group.into(),
            map: map.clone(),
            start: map.start(),
            goal: map.goal(),
            optimal_length: 1.0,
            published_length: None,
        };
        let suite = |groups: &[&str]| Suite {
            name: "s".into(),
            episodes: groups.iter().map(|g| ep(g)).collect(),
        };
        let suites = [
            suite(&["a", "a", "a", "a"]),
            suite(&["b", "c", "b", "c", "b"]),
        ];
        // Three groups, six examples: two each.
        assert_eq!(choose_examples(&suites, 6), [vec![0, 1], vec![0, 1, 2, 3]]);
        // More groups than examples: the first of the first groups.
        assert_eq!(choose_examples(&suites, 2), [vec![0], vec![0]]);
        assert_eq!(choose_examples(&[], 6), Vec::<Vec<usize>>::new());
    }

    #[test]
    fn summaries_per_method_and_group_with_all() {
        let rs = vec![
            result("navigator", "rooms", true, false, 0.8),
            result("navigator", "rooms", false, true, 0.0),
            result("navigator", "maze", false, false, 0.0),
            result("exact", "rooms", true, false, 1.0),
        ];
        let s = summarise(&rs);
        let names: Vec<(String, String)> = s
            .iter()
            .map(|m| (m.method.clone(), m.group.clone()))
            .collect();
        assert_eq!(
            names,
            [
                ("navigator", "rooms"),
                ("navigator", "maze"),
                ("navigator", "all"),
                ("exact", "rooms"),
                ("exact", "all")
            ]
            .map(|(a, b)| (a.to_string(), b.to_string()))
        );
        let rooms = &s[0];
        assert_eq!(rooms.episodes, 2);
        assert_eq!(
            (rooms.success_rate, rooms.collision_rate, rooms.timeout_rate),
            (0.5, 0.5, 0.0)
        );
        assert!((rooms.spl - 0.4).abs() < 1e-12);
        assert_eq!(rooms.mean_path_ratio, Some(1.2));
        let all = &s[2];
        assert_eq!(all.episodes, 3);
        assert!((all.timeout_rate - 1.0 / 3.0).abs() < 1e-12);
        assert_eq!(s[1].mean_path_ratio, None);
    }
}
