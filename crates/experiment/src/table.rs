//! The comparison table (the paper's Table 4 over seeds), with the classical planners in
//! the same table: per algorithm and map, mean ± standard deviation over seeds of the
//! convergence episodes, path length (successful seeds only) and wall time, with "k/n"
//! where a metric is undefined for some seeds; per planner and map, success count, path
//! length, length over the optimum and planning time, a failure's reason in `notes`.
//!
//! [`write_table`] writes `table.md` and `table.csv`; [`TABLE_HEADER`] and [`Row::cells`]
//! give the same cells to other renderers (the HTML report).

use std::path::{Path, PathBuf};

use rlpath_core::write_atomic;
use rlpath_train::Summary;
use serde::Serialize;

use crate::error::ExperimentError;
use crate::planner_runs::PlannerRecord;

/// Mean and sample standard deviation.
fn mean_std(v: &[f64]) -> Option<(f64, f64)> {
    if v.is_empty() {
        return None;
    }
    let n = v.len() as f64;
    let m = v.iter().sum::<f64>() / n;
    let var = if v.len() > 1 {
        v.iter().map(|x| (x - m) * (x - m)).sum::<f64>() / (n - 1.0)
    } else {
        0.0
    };
    Some((m, var.sqrt()))
}

fn median(v: &mut [f64]) -> Option<f64> {
    if v.is_empty() {
        return None;
    }
    v.sort_by(f64::total_cmp);
    let k = v.len();
    Some(if k % 2 == 1 {
        v[k / 2]
    } else {
        0.5 * (v[k / 2 - 1] + v[k / 2])
    })
}

/// What a row compares.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum RowKind {
    /// A learning algorithm, over its training seeds.
    Learned,
    /// A classical planner, over its planning seeds (one for a deterministic planner).
    Planner,
}

/// One row of the comparison table: an algorithm or a planner on a map over its seeds.
/// Cells that do not apply to the row's kind are empty (`None` or `""`).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Row {
    /// The algorithm's or the planner's name.
    pub algo: String,
    pub kind: RowKind,
    pub map: String,
    /// Seeds (training runs, or planning runs).
    pub seeds: usize,
    /// Training episodes of each run.
    pub episodes: Option<usize>,
    /// Seeds with a `solved_at`.
    pub solved: Option<usize>,
    /// Seeds whose final greedy policy (or plan) succeeded.
    pub final_success: usize,
    pub convergence_start: String,
    pub eventual_convergence: String,
    pub median_solved_at: String,
    pub path_length: String,
    pub optimal_path_length: f64,
    pub path_over_optimal: String,
    /// Training wall time, seconds.
    pub wall_seconds: String,
    /// Planning wall time, milliseconds.
    pub planning_ms: String,
    /// Failures and their reasons (planners).
    pub notes: String,
}

/// The table's column titles, matching [`Row::cells`].
pub const TABLE_HEADER: [&str; 14] = [
    "algorithm / planner",
    "map",
    "seeds",
    "training rounds",
    "convergence start",
    "eventual convergence",
    "median solved at",
    "final success",
    "path length",
    "optimal",
    "path / optimal",
    "wall s",
    "planning ms",
    "notes",
];

/// A cell that does not apply.
const NA: &str = "—";

impl Row {
    /// The row's cells as displayed, in [`TABLE_HEADER`]'s order (unescaped text).
    pub fn cells(&self) -> [String; 14] {
        let or_na = |s: &str| {
            if s.is_empty() {
                NA.to_string()
            } else {
                s.to_string()
            }
        };
        [
            match self.kind {
                RowKind::Learned => self.algo.clone(),
                RowKind::Planner => format!("{} (planner)", self.algo),
            },
            self.map.clone(),
            self.seeds.to_string(),
            self.episodes.map_or_else(|| NA.into(), |e| e.to_string()),
            or_na(&self.convergence_start),
            or_na(&self.eventual_convergence),
            or_na(&self.median_solved_at),
            format!("{}/{}", self.final_success, self.seeds),
            or_na(&self.path_length),
            format!("{:.3}", self.optimal_path_length),
            or_na(&self.path_over_optimal),
            or_na(&self.wall_seconds),
            or_na(&self.planning_ms),
            self.notes.clone(),
        ]
    }
}

/// `mean ± std` of the defined values (one value alone when there is one), with "k/n"
/// when some seeds have none.
fn cell(values: &[Option<f64>], digits: usize) -> String {
    let defined: Vec<f64> = values.iter().flatten().copied().collect();
    let n = values.len();
    match mean_std(&defined) {
        None => format!("0/{n} defined"),
        Some((m, s)) => {
            let body = if defined.len() == 1 {
                format!("{m:.digits$}")
            } else {
                format!("{m:.digits$} ± {s:.digits$}")
            };
            if defined.len() == n {
                body
            } else {
                format!("{body} ({}/{n})", defined.len())
            }
        }
    }
}

/// Groups items by a key, in first-seen order.
fn groups<T, K: PartialEq + Clone>(items: &[T], key: impl Fn(&T) -> K) -> Vec<(K, Vec<&T>)> {
    let mut out: Vec<(K, Vec<&T>)> = Vec::new();
    for it in items {
        let k = key(it);
        match out.iter_mut().find(|(g, _)| *g == k) {
            Some((_, v)) => v.push(it),
            None => out.push((k, vec![it])),
        }
    }
    out
}

/// The table's rows from finished summaries, grouped by (algo, map) in first-seen order.
pub fn table(summaries: &[Summary]) -> Vec<Row> {
    groups(summaries, |s| (s.algo.clone(), s.map.clone()))
        .into_iter()
        .map(|((algo, map), g)| {
            let f = |x: Option<usize>| x.map(|v| v as f64);
            let solved: Vec<Option<f64>> = g.iter().map(|s| f(s.solved_at)).collect();
            let mut solved_vals: Vec<f64> = solved.iter().flatten().copied().collect();
            let ok = g.iter().filter(|s| s.final_success).count();
            Row {
                kind: RowKind::Learned,
                seeds: g.len(),
                episodes: Some(g.first().map_or(0, |s| s.episodes)),
                solved: Some(solved_vals.len()),
                final_success: ok,
                convergence_start: cell(
                    &g.iter().map(|s| f(s.convergence_start)).collect::<Vec<_>>(),
                    0,
                ),
                eventual_convergence: cell(
                    &g.iter()
                        .map(|s| f(s.eventual_convergence))
                        .collect::<Vec<_>>(),
                    0,
                ),
                median_solved_at: median(&mut solved_vals).map_or_else(
                    || format!("0/{} solved", g.len()),
                    |m| {
                        format!(
                            "{m:.0} ({}/{} solved)",
                            solved.iter().flatten().count(),
                            g.len()
                        )
                    },
                ),
                path_length: cell(
                    &g.iter()
                        .map(|s| s.final_success.then_some(s.final_path_length))
                        .collect::<Vec<_>>(),
                    3,
                ),
                optimal_path_length: g.first().map_or(f64::NAN, |s| s.optimal_path_length),
                path_over_optimal: cell(
                    &g.iter()
                        .map(|s| s.path_length_over_optimal)
                        .collect::<Vec<_>>(),
                    4,
                ),
                wall_seconds: cell(
                    &g.iter().map(|s| Some(s.wall_seconds)).collect::<Vec<_>>(),
                    1,
                ),
                planning_ms: String::new(),
                notes: String::new(),
                algo,
                map,
            }
        })
        .collect()
}

/// The planners' rows, grouped by (planner, map) in first-seen order: success count, path
/// length and length over the optimum over the successful seeds, planning time over all,
/// and every failure's reason (the first in full, the others counted).
pub fn planner_rows(records: &[PlannerRecord]) -> Vec<Row> {
    groups(records, |r| (r.planner.clone(), r.map.clone()))
        .into_iter()
        .map(|((planner, map), g)| {
            let ok = g.iter().filter(|r| r.success).count();
            let failed: Vec<&&PlannerRecord> = g.iter().filter(|r| !r.success).collect();
            let notes = match failed.first() {
                None => String::new(),
                Some(first) => {
                    let why = first.failure.as_deref().unwrap_or("failed");
                    let seed = if first.seeded {
                        format!(" (seed {})", first.seed)
                    } else {
                        String::new()
                    };
                    let more = if failed.len() > 1 {
                        format!("; {} more failures", failed.len() - 1)
                    } else {
                        String::new()
                    };
                    format!("{}/{} failed{seed}: {why}{more}", failed.len(), g.len())
                }
            };
            Row {
                kind: RowKind::Planner,
                seeds: g.len(),
                episodes: None,
                solved: None,
                final_success: ok,
                convergence_start: String::new(),
                eventual_convergence: String::new(),
                median_solved_at: String::new(),
                path_length: cell(&g.iter().map(|r| r.length).collect::<Vec<_>>(), 3),
                optimal_path_length: g.first().map_or(f64::NAN, |r| r.optimal_length),
                path_over_optimal: cell(
                    &g.iter().map(|r| r.length_over_optimal).collect::<Vec<_>>(),
                    4,
                ),
                wall_seconds: String::new(),
                planning_ms: cell(
                    &g.iter().map(|r| Some(r.planning_ms)).collect::<Vec<_>>(),
                    3,
                ),
                notes,
                algo: planner,
                map,
            }
        })
        .collect()
}

/// The table as Markdown (`table.md`).
pub fn table_markdown(rows: &[Row]) -> String {
    let esc = |s: &str| s.replace('|', "\\|").replace('\n', " ");
    let line = |cells: &[String]| {
        let mut l = String::from("|");
        for c in cells {
            l += " ";
            l += &esc(c);
            l += " |";
        }
        l.push('\n');
        l
    };
    let header: Vec<String> = TABLE_HEADER.iter().map(|s| s.to_string()).collect();
    let mut md = line(&header);
    md += &format!("|{}\n", "---|".repeat(TABLE_HEADER.len()));
    for r in rows {
        md += &line(&r.cells());
    }
    md
}

/// `table.md` and `table.csv` into `out`.
pub fn write_table(out: &Path, rows: &[Row]) -> Result<(), ExperimentError> {
    let io = |path: PathBuf| move |source| ExperimentError::Io { path, source };
    let p = out.join("table.md");
    write_atomic(&p, table_markdown(rows).as_bytes()).map_err(io(p.clone()))?;
    let p = out.join("table.csv");
    let csv_err = |e: csv::Error| ExperimentError::Io {
        path: out.join("table.csv"),
        source: std::io::Error::other(e.to_string()),
    };
    let mut w = csv::Writer::from_writer(Vec::new());
    for r in rows {
        w.serialize(r).map_err(csv_err)?;
    }
    let bytes = w.into_inner().map_err(|e| csv_err(e.into_error().into()))?;
    write_atomic(&p, &bytes).map_err(io(p.clone()))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn record(planner: &str, seed: u64, length: Option<f64>, ms: f64) -> PlannerRecord {
        PlannerRecord {
            planner: planner.into(),
            planner_id: planner.into(),
            map: "m".into(),
            map_hash: "0".into(),
            seed,
            seeded: planner == "prm",
            resolution: 0.1,
            success: length.is_some(),
            length,
            optimal_length: 10.0,
            length_over_optimal: length.map(|l| l / 10.0),
            planning_ms: ms,
            expanded: None,
            waypoints: Vec::new(),
            failure_kind: length.is_none().then(|| "stuck".into()),
            failure: length
                .is_none()
                .then(|| "APF stuck in a local minimum at (1.000, 2.000) after 9 steps".into()),
            rlpath_version: "0".into(),
        }
    }

    #[test]
    fn planner_rows_count_successes_and_name_failures() {
        let recs = [
            record("prm", 0, Some(11.0), 2.0),
            record("prm", 1, Some(13.0), 4.0),
            record("apf", 0, None, 0.5),
        ];
        let rows = planner_rows(&recs);
        assert_eq!(rows.len(), 2);
        let prm = &rows[0];
        assert_eq!((prm.seeds, prm.final_success), (2, 2));
        assert_eq!(prm.path_length, "12.000 ± 1.414");
        assert_eq!(prm.path_over_optimal, "1.2000 ± 0.1414");
        assert_eq!(prm.planning_ms, "3.000 ± 1.414");
        assert!(prm.notes.is_empty());
        let apf = &rows[1];
        assert_eq!((apf.seeds, apf.final_success), (1, 0));
        assert_eq!(apf.path_length, "0/1 defined");
        assert!(
            apf.notes.starts_with("1/1 failed: APF stuck"),
            "{}",
            apf.notes
        );
        let md = table_markdown(&rows);
        assert!(md.contains("| apf (planner) | m | 1 | — |"), "{md}");
        assert!(md.contains("| 0/1 |"), "{md}");
    }

    #[test]
    fn one_value_has_no_spread_and_missing_values_are_counted() {
        assert_eq!(cell(&[Some(2.0)], 3), "2.000");
        assert_eq!(cell(&[Some(2.0), None], 1), "2.0 (1/2)");
        assert_eq!(cell(&[Some(1.0), Some(3.0)], 1), "2.0 ± 1.4");
        assert_eq!(cell(&[None, None], 1), "0/2 defined");
    }

    #[test]
    fn markdown_escapes_pipes_and_has_one_header_cell_per_column() {
        let mut rows = planner_rows(&[record("apf", 0, None, 1.0)]);
        rows[0].notes = "a | b".into();
        let md = table_markdown(&rows);
        assert!(md.contains("a \\| b"));
        let sep = md.lines().nth(1).unwrap();
        assert_eq!(sep.matches("---|").count(), TABLE_HEADER.len());
    }
}
