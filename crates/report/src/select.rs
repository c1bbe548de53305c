//! Which runs and planner records a report covers, and in what order: with a manifest,
//! its algorithms x maps x seeds (and planners), in its order; without one, every complete
//! run, algorithms in rlpath's order and maps by name. What the manifest names but the
//! directory lacks is a warning.

use rlpath_experiment::{planner_seeds, LoadedRun, Manifest, PlannerRecord};
use rlpath_planners::PlannerKind;
use rlpath_train::Algo;

/// The experiment's algorithms, maps and selected records, in display order.
pub struct Selection<'a> {
    pub algos: Vec<String>,
    pub maps: Vec<String>,
    pub runs: Vec<&'a LoadedRun>,
    pub planners: Vec<&'a PlannerRecord>,
}

/// Where `item` is in `list` (`usize::MAX` when it is not).
pub(crate) fn position(list: &[String], item: &str) -> usize {
    list.iter().position(|x| x == item).unwrap_or(usize::MAX)
}

pub(crate) fn select<'a>(
    runs: &'a [LoadedRun],
    planners: &'a [PlannerRecord],
    manifest: Option<&Manifest>,
    warnings: &mut Vec<String>,
) -> Selection<'a> {
    let (algos, maps, mut runs, mut planners) = match manifest {
        Some(m) => {
            let maps: Vec<String> = m.maps.iter().map(|x| x.name.clone()).collect();
            let kept: Vec<&LoadedRun> = runs
                .iter()
                .filter(|r| {
                    let s = &r.summary;
                    m.algos.contains(&s.algo) && maps.contains(&s.map) && s.seed < m.seeds
                })
                .collect();
            if kept.len() < runs.len() {
                warnings.push(format!(
                    "{} complete run(s) under runs/ are not part of compare.json's experiment \
                     and are left out",
                    runs.len() - kept.len()
                ));
            }
            let kinds: Vec<PlannerKind> =
                m.planners.iter().filter_map(|p| p.parse().ok()).collect();
            let plans: Vec<&PlannerRecord> = planners
                .iter()
                .filter(|r| {
                    maps.contains(&r.map)
                        && kinds.iter().any(|k| {
                            k.name() == r.planner && planner_seeds(*k, m.seeds).contains(&r.seed)
                        })
                })
                .collect();
            missing_from_experiment(m, &kept, &plans, warnings);
            (m.algos.clone(), maps, kept, plans)
        }
        None => {
            let mut algos: Vec<String> = Vec::new();
            let mut maps: Vec<String> = Vec::new();
            for r in runs {
                if !algos.contains(&r.summary.algo) {
                    algos.push(r.summary.algo.clone());
                }
                if !maps.contains(&r.summary.map) {
                    maps.push(r.summary.map.clone());
                }
            }
            let rank = |a: &String| {
                a.parse::<Algo>()
                    .ok()
                    .and_then(|x| Algo::ALL.iter().position(|y| *y == x))
                    .unwrap_or(usize::MAX)
            };
            algos.sort_by(|a, b| rank(a).cmp(&rank(b)).then(a.cmp(b)));
            maps.sort();
            (
                algos,
                maps,
                runs.iter().collect(),
                planners.iter().collect(),
            )
        }
    };
    runs.sort_by_key(|r| {
        let s = &r.summary;
        (position(&algos, &s.algo), position(&maps, &s.map), s.seed)
    });
    let order: Vec<String> = match manifest {
        Some(m) => m.planners.clone(),
        None => PlannerKind::ALL
            .iter()
            .map(|k| k.name().to_string())
            .collect(),
    };
    let prank = |p: &str| position(&order, p);
    planners.sort_by_key(|r| (prank(&r.planner), position(&maps, &r.map), r.seed));
    Selection {
        algos,
        maps,
        runs,
        planners,
    }
}

/// Warns of the manifest's runs and planning runs that have no complete record.
fn missing_from_experiment(
    m: &Manifest,
    runs: &[&LoadedRun],
    plans: &[&PlannerRecord],
    warnings: &mut Vec<String>,
) {
    let mut missing = Vec::new();
    for a in &m.algos {
        for map in &m.maps {
            for seed in 0..m.seeds {
                let found = runs.iter().any(|r| {
                    let s = &r.summary;
                    &s.algo == a && s.map == map.name && s.seed == seed
                });
                if !found {
                    missing.push(format!("{}__{a}__{seed}", map.name));
                }
            }
        }
    }
    if !missing.is_empty() {
        warnings.push(format!(
            "{} of compare.json's runs have no complete run directory (rerun the comparison \
             to finish them): {}",
            missing.len(),
            missing.join(", ")
        ));
    }
    let mut missing = Vec::new();
    for kind in m
        .planners
        .iter()
        .filter_map(|p| p.parse::<PlannerKind>().ok())
    {
        for map in &m.maps {
            for seed in planner_seeds(kind, m.seeds) {
                let found = plans
                    .iter()
                    .any(|r| r.planner == kind.name() && r.map == map.name && r.seed == seed);
                if !found {
                    missing.push(format!("{}__{kind}__{seed}", map.name));
                }
            }
        }
    }
    if !missing.is_empty() {
        warnings.push(format!(
            "{} of compare.json's planning runs have no record: {}",
            missing.len(),
            missing.join(", ")
        ));
    }
}
