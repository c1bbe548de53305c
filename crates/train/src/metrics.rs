//! Convergence metrics of PATHWORLD.md ("What is measured"), computed from the per-episode
//! and per-evaluation records alone, so reports can recompute them from run directories.
//!
//! Episodes are numbered from 1, as in `episodes.csv`.

/// Window of the moving average of returns.
pub const MOVING_AVERAGE_WINDOW: usize = 20;
/// Episodes averaged for the start level `s`.
pub const START_EPISODES: usize = 20;
/// Episodes averaged for the final level `f`.
pub const FINAL_EPISODES: usize = 100;

/// Trailing moving average: `m[i]` is the mean of `values[i+1-window ..= i]`, over fewer
/// values while fewer than `window` exist.
pub fn moving_average(values: &[f64], window: usize) -> Vec<f64> {
    let window = window.max(1);
    let mut out = Vec::with_capacity(values.len());
    let mut sum = 0.0;
    for (i, v) in values.iter().enumerate() {
        sum += v;
        if i >= window {
            sum -= values[i - window];
        }
        out.push(sum / (i + 1).min(window) as f64);
    }
    out
}

fn mean(v: &[f64]) -> f64 {
    v.iter().sum::<f64>() / v.len() as f64
}

/// The two episodes the paper's Table 4 reports, from a return-per-episode curve.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Convergence {
    /// First episode where the moving average rises above `s + 0.1 (f - s)`.
    pub convergence_start: Option<usize>,
    /// First episode from which the moving average stays within `0.05 |f - s|` of `f`.
    pub eventual_convergence: Option<usize>,
    /// Mean return of the first 20 episodes.
    pub start_level: f64,
    /// Mean return of the last 100 episodes.
    pub final_level: f64,
}

/// Convergence of a return curve (`returns[0]` is episode 1).
///
/// Both episodes are `None` when the curve is empty or does not rise (`f <= s`): a run
/// that did not improve has not converged in the paper's sense.
pub fn convergence(returns: &[f64]) -> Convergence {
    if returns.is_empty() {
        return Convergence {
            convergence_start: None,
            eventual_convergence: None,
            start_level: f64::NAN,
            final_level: f64::NAN,
        };
    }
    let n = returns.len();
    let s = mean(&returns[..START_EPISODES.min(n)]);
    let f = mean(&returns[n - FINAL_EPISODES.min(n)..]);
    let m = moving_average(returns, MOVING_AVERAGE_WINDOW);
    if f <= s || f.is_nan() || s.is_nan() {
        return Convergence {
            convergence_start: None,
            eventual_convergence: None,
            start_level: s,
            final_level: f,
        };
    }
    let rise = s + 0.1 * (f - s);
    let convergence_start = m.iter().position(|&v| v > rise).map(|i| i + 1);
    let band = 0.05 * (f - s).abs();
    let eventual_convergence = match m.iter().rposition(|&v| (v - f).abs() > band) {
        None => Some(1),
        Some(i) if i + 1 < n => Some(i + 2),
        Some(_) => None,
    };
    Convergence {
        convergence_start,
        eventual_convergence,
        start_level: s,
        final_level: f,
    }
}

/// The first evaluation episode from which every later evaluation succeeds; `None` when
/// the last evaluation failed or there were none. `evals` are `(episode, success)` in
/// episode order.
pub fn solved_at(evals: &[(usize, bool)]) -> Option<usize> {
    let last_failure = evals.iter().rposition(|&(_, ok)| !ok);
    match last_failure {
        None => evals.first().map(|&(e, _)| e),
        Some(i) => evals.get(i + 1).map(|&(e, _)| e),
    }
}

/// One episode's term of SPL, success weighted by path length (Anderson et al. 2018):
/// `S L / max(L, P)`, with `L` the exact shortest path's length (to the goal region) and
/// `P` the length of the path taken; 0 for a failure. SPL is the mean of these terms.
pub fn spl_term(success: bool, optimal: f64, path: f64) -> f64 {
    if !success {
        return 0.0;
    }
    let denominator = optimal.max(path);
    if denominator > 0.0 {
        optimal / denominator
    } else {
        1.0
    }
}

/// The greedy path after shortcut smoothing ([`rlpath_map::shortcut_path`]), reported
/// beside it as a post-processing: of a `success` on a map without movers only (its cuts
/// are tested against the static obstacles, and among movers a cut could meet one).
pub fn smoothed_path(
    map: &rlpath_map::Map,
    success: bool,
    waypoints: &[rlpath_map::Point],
) -> Option<Vec<rlpath_map::Point>> {
    (success && map.movers().is_empty()).then(|| rlpath_map::shortcut_path(map, waypoints))
}

/// A smoothed path longer than this many times the exact optimum goes round some
/// obstacle on another side than the shortest path does: smoothing pulls a path taut
/// within its way round each obstacle (on the held-out maps of `bench/hard/` such paths
/// came to at most 1.007 x at the median and 1.129 x at most), so what is left is the
/// way itself.
pub const ANOTHER_WAY: f64 = 1.15;

/// Whether a successful path whose smoothed form is `smoothed` long took another way
/// round than the shortest path, of length `optimal` (see [`ANOTHER_WAY`]).
pub fn takes_another_way(smoothed: f64, optimal: f64) -> bool {
    optimal > 0.0 && smoothed > ANOTHER_WAY * optimal
}

/// A successful path that went round another way than the shortest path
/// (`summary.json`'s `another_way`; [`another_way`]).
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AnotherWay {
    /// The smoothed path's length over the exact optimum to the goal (above
    /// [`ANOTHER_WAY`]).
    pub smoothed_over_optimal: f64,
    /// The narrowest passage of the exact shortest path from the map's start, the likely
    /// reason ([`rlpath_map::Map::narrowest_passage`]; none when the path has no bend
    /// between obstacles).
    pub narrowest_passage: Option<crate::diagnosis::Passage>,
}

/// [`AnotherWay`] of a path from `map`'s start whose smoothed form is `smoothed` long, the
/// exact optimum to the goal being `optimal`; `None` when it kept the shortest path's way.
pub fn another_way(map: &rlpath_map::Map, smoothed: f64, optimal: f64) -> Option<AnotherWay> {
    takes_another_way(smoothed, optimal).then(|| {
        let field = rlpath_worlds::GoalDistance::new(map, map.goal());
        AnotherWay {
            smoothed_over_optimal: smoothed / optimal,
            narrowest_passage: crate::diagnosis::Passage::of_shortest_path(map, &field),
        }
    })
}

/// The exact shortest length to the goal *region* of a map whose shortest path to the
/// goal itself is `optimal`: `optimal - tolerance` when the region is free (see
/// [`crate::Summary::optimal_to_goal_region`]), else `optimal`.
pub fn optimal_to_region(map: &rlpath_map::Map, optimal: f64) -> f64 {
    if map.goal_region_is_free() {
        (optimal - map.goal_tolerance()).max(0.0)
    } else {
        optimal
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn another_way_names_the_shortest_paths_narrow_gap() {
        use rlpath_map::{Map, MapSpec, ObstacleSpec};
        // A wall with a gap 0.5 free for the robot's centre along the top border.
        let map = Map::new(MapSpec {
            name: "gap".into(),
            width: 10.0,
            height: 10.0,
            robot_radius: 0.25,
            start: [1.0, 8.0],
            goal: [9.0, 8.0],
            goal_tolerance: 0.5,
            obstacles: vec![ObstacleSpec {
                min: [4.0, 0.0],
                max: [5.0, 9.0],
            }],
            movers: Vec::new(),
        })
        .unwrap();
        let optimal = rlpath_worlds::GoalDistance::new(&map, map.goal()).distance(map.start());
        assert_eq!(another_way(&map, 1.05 * optimal, optimal), None);
        let way = another_way(&map, 1.5 * optimal, optimal).unwrap();
        assert!((way.smoothed_over_optimal - 1.5).abs() < 1e-12);
        let gap = way.narrowest_passage.unwrap();
        assert!((gap.width - 0.5).abs() < 0.05, "{gap:?}");
        assert!((gap.at[1] - 9.25).abs() < 0.05, "{gap:?}");
    }

    #[test]
    fn another_way_round_is_a_taut_path_well_above_the_optimum() {
        assert!(!takes_another_way(21.5, 21.5));
        assert!(!takes_another_way(23.0, 21.5));
        assert!(takes_another_way(33.1, 22.7));
        assert!(!takes_another_way(1.0, 0.0));
    }

    #[test]
    fn spl_on_hand_made_cases() {
        // The optimal path: 1. Twice as long: 1/2. A failure: 0, however short.
        assert_eq!(spl_term(true, 10.0, 10.0), 1.0);
        assert_eq!(spl_term(true, 10.0, 20.0), 0.5);
        assert_eq!(spl_term(false, 10.0, 10.0), 0.0);
        // A path shorter than the "optimum" (it ended at the edge of the goal region while
        // L was measured to the goal) counts 1, never more.
        assert_eq!(spl_term(true, 10.0, 9.5), 1.0);
        assert_eq!(spl_term(true, 0.0, 0.0), 1.0);
        let episodes = [(true, 10.0, 12.5), (false, 8.0, 3.0), (true, 5.0, 5.0)];
        let spl: f64 = episodes
            .iter()
            .map(|&(s, l, p)| spl_term(s, l, p))
            .sum::<f64>()
            / 3.0;
        assert!((spl - (0.8 + 0.0 + 1.0) / 3.0).abs() < 1e-12);
    }

    #[test]
    fn moving_average_uses_fewer_values_at_the_start() {
        assert_eq!(
            moving_average(&[2.0, 4.0, 6.0, 8.0], 2),
            vec![2.0, 3.0, 5.0, 7.0]
        );
    }

    /// A step curve: -100 for 200 episodes, then 0 for the rest.
    fn step_curve(jump: usize, n: usize) -> Vec<f64> {
        (0..n)
            .map(|i| if i < jump { -100.0 } else { 0.0 })
            .collect()
    }

    #[test]
    fn step_curve_converges_where_the_average_crosses() {
        let c = convergence(&step_curve(200, 1000));
        assert_eq!((c.start_level, c.final_level), (-100.0, 0.0));
        // m rises above -90 when more than 10% of the window is 0: 3 of 20 zeros, i.e. at
        // episode 203 (episodes 201..203 are the zeros).
        assert_eq!(c.convergence_start, Some(203));
        // m is within 5 of 0 once at most 1 of 20 values is -100: the window of episode
        // 219 is 200..=219.
        assert_eq!(c.eventual_convergence, Some(219));
    }

    #[test]
    fn a_flat_or_falling_curve_has_not_converged() {
        let c = convergence(&vec![-50.0; 300]);
        assert_eq!((c.convergence_start, c.eventual_convergence), (None, None));
        let falling: Vec<f64> = (0..300).map(|i| -(i as f64)).collect();
        assert_eq!(convergence(&falling).convergence_start, None);
    }

    #[test]
    fn a_late_dip_moves_eventual_convergence_after_it() {
        let mut r = step_curve(100, 1000);
        r[850] = -1000.0; // episode 851, before the last 100
        let c = convergence(&r);
        // The dip stays in the 20-window until episode 870; from 871 on m is within band.
        assert_eq!(c.eventual_convergence, Some(871));
        assert_eq!(c.convergence_start, Some(103));
    }

    #[test]
    fn solved_at_is_the_start_of_the_final_run_of_successes() {
        let evals = [(10, false), (20, true), (30, false), (40, true), (50, true)];
        assert_eq!(solved_at(&evals), Some(40));
        assert_eq!(solved_at(&[(10, true), (20, true)]), Some(10));
        assert_eq!(solved_at(&[(10, true), (20, false)]), None);
        assert_eq!(solved_at(&[]), None);
    }
}
