//! A comparison's report, rebuilt from its results directory alone (`runs/*/`,
//! `planners/*.json` and `compare.json` when present), without training: `table.md` and
//! `table.csv`, the figures (`reward`, `steps`, `success` and `paths_{map}`, each as PNG and
//! SVG) and `report.html`, one self-contained page with all of them. `rlpath compare` ends
//! with [`generate`]; `rlpath report` is [`generate`] alone.
//!
//! Which runs belong to the report: with a manifest, its algorithms x maps x seeds (and
//! planners), in its order; without one, every complete run, algorithms in rlpath's order
//! and maps by name. Incomplete runs are left out with a warning naming them.

pub mod html;
pub mod manifest;

use std::path::{Path, PathBuf};

use rlpath_map::Point;
use rlpath_planners::{exact_shortest_path, PlannerKind};
use rlpath_train::{
    load_results, planner_rows, planner_seeds, saved_run_rollout, table, write_table, Algo,
    LoadedRun, PlannerRecord, Row, SavedRun, TrainError,
};

use crate::figures::color;
use crate::figures::episodes::{render_episode_figure, Cell, EpisodeFigure};
use crate::figures::paths::{render_paths, GreedyPath, PlannerPath};
use crate::figures::success::{render_success_figure, SuccessCurve, SuccessFigure};
use crate::render::RenderError;
use manifest::{Manifest, ManifestError};

/// The name of the page in a results directory.
pub const REPORT_HTML: &str = "report.html";

/// Why no report could be made.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ReportError {
    /// The directory holds no complete run.
    #[error(
        "{}: no runs to report: no complete run directory in {}{}",
        dir.display(),
        dir.join("runs").display(),
        if incomplete.is_empty() { String::new() } else { format!(" ({} incomplete: {})", incomplete.len(), incomplete.join(", ")) }
    )]
    NoRuns {
        dir: PathBuf,
        incomplete: Vec<String>,
    },
    #[error(transparent)]
    Train(#[from] TrainError),
    #[error(transparent)]
    Render(#[from] RenderError),
    #[error(transparent)]
    Manifest(#[from] ManifestError),
    #[error("{}: {source}", path.display())]
    Io {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
}

/// One figure of the report, written as PNG and SVG.
#[derive(Clone, Debug, PartialEq)]
pub struct FigureFile {
    pub title: String,
    pub caption: String,
    pub png: PathBuf,
    pub svg: PathBuf,
}

/// What [`generate`] made.
#[derive(Clone, Debug)]
pub struct Report {
    pub rows: Vec<Row>,
    /// Runs the report covers.
    pub runs: usize,
    /// Things left out, and why (also in the page).
    pub warnings: Vec<String>,
    pub figures: Vec<FigureFile>,
    /// Every file written, the table and the page included.
    pub files: Vec<PathBuf>,
}

/// The experiment's algorithms, maps and selected records, in display order.
pub(crate) struct Selection<'a> {
    pub algos: Vec<String>,
    pub maps: Vec<String>,
    pub runs: Vec<&'a LoadedRun>,
    pub planners: Vec<&'a PlannerRecord>,
}

fn position(list: &[String], item: &str) -> usize {
    list.iter().position(|x| x == item).unwrap_or(usize::MAX)
}

fn select<'a>(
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

/// A file-name-safe form of a map's name.
pub fn file_stem(name: &str) -> String {
    name.chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || "-_.".contains(c) {
                c
            } else {
                '_'
            }
        })
        .collect()
}

/// Rebuilds the table, the figures and the page of the results directory `out`.
///
/// # Errors
/// [`ReportError::NoRuns`] when `out` has no complete run; otherwise a file that could
/// not be read or written, named in the error.
pub fn generate(out: &Path) -> Result<Report, ReportError> {
    let results = load_results(out)?;
    let manifest = Manifest::load(out)?;
    let mut warnings = Vec::new();
    for (dir, why) in &results.incomplete {
        warnings.push(format!("skipped {}: {why}", dir.display()));
    }
    for (file, why) in &results.bad_planner_files {
        warnings.push(format!("skipped {}: {why}", file.display()));
    }
    let sel = select(
        &results.runs,
        &results.planners,
        manifest.as_ref(),
        &mut warnings,
    );
    if sel.runs.is_empty() {
        return Err(ReportError::NoRuns {
            dir: out.to_path_buf(),
            incomplete: results
                .incomplete
                .iter()
                .map(|(d, _)| d.display().to_string())
                .collect(),
        });
    }
    let summaries: Vec<_> = sel.runs.iter().map(|r| r.summary.clone()).collect();
    let mut rows = table(&summaries);
    let planner_records: Vec<PlannerRecord> = sel.planners.iter().map(|r| (*r).clone()).collect();
    rows.extend(planner_rows(&planner_records));
    write_table(out, &rows)?;
    let mut files = vec![out.join("table.md"), out.join("table.csv")];

    let figures = draw_figures(out, &sel, &mut warnings)?;
    for f in &figures {
        files.push(f.png.clone());
        files.push(f.svg.clone());
    }
    let page = html::page(&html::Page {
        out,
        manifest: manifest.as_ref(),
        selection: &sel,
        rows: &rows,
        figures: &figures,
        warnings: &warnings,
    })?;
    let p = out.join(REPORT_HTML);
    rlpath_map::write_atomic(&p, page.as_bytes()).map_err(|source| ReportError::Io {
        path: p.clone(),
        source,
    })?;
    files.push(p);
    Ok(Report {
        rows,
        runs: sel.runs.len(),
        warnings,
        figures,
        files,
    })
}

fn both(out: &Path, stem: &str) -> (PathBuf, PathBuf) {
    (
        out.join(format!("{stem}.png")),
        out.join(format!("{stem}.svg")),
    )
}

fn draw_figures(
    out: &Path,
    sel: &Selection<'_>,
    warnings: &mut Vec<String>,
) -> Result<Vec<FigureFile>, ReportError> {
    let mut figures = Vec::new();
    let seeds_of = |algo: &str, map: &str| -> Vec<&LoadedRun> {
        sel.runs
            .iter()
            .copied()
            .filter(|r| r.summary.algo == algo && r.summary.map == map)
            .collect()
    };
    let algo_color = |a: &str| color(position(&sel.algos, a));
    for (stem, title, y_desc, value) in [
        ("reward", "Reward per episode", "return", 0),
        ("steps", "Steps per episode", "steps", 1),
    ] {
        let mut cells = Vec::new();
        for a in &sel.algos {
            for m in &sel.maps {
                let runs = seeds_of(a, m);
                if runs.is_empty() {
                    continue;
                }
                cells.push(Cell {
                    algo: a.clone(),
                    map: m.clone(),
                    color: algo_color(a),
                    series: runs
                        .iter()
                        .map(|r| {
                            r.episodes
                                .iter()
                                .map(|e| {
                                    if value == 0 {
                                        e.ret
                                    } else {
                                        f64::from(e.steps)
                                    }
                                })
                                .collect()
                        })
                        .collect(),
                });
            }
        }
        let fig = EpisodeFigure {
            title: title.to_string(),
            y_desc: y_desc.to_string(),
            algos: sel.algos.clone(),
            maps: sel.maps.clone(),
            cells,
            y_floor: (value == 1).then_some(0.0),
        };
        let (png, svg) = both(out, stem);
        render_episode_figure(&fig, &png)?;
        render_episode_figure(&fig, &svg)?;
        figures.push(FigureFile {
            title: title.to_string(),
            caption: format!(
                "{} per training episode of each algorithm (panel) on each map: the band \
                 spans the minimum to the maximum over seeds, the thin line is the mean over \
                 seeds and the thick line its 20-episode moving average.",
                if value == 0 { "Return" } else { "Steps" }
            ),
            png,
            svg,
        });
    }

    let mut curves = Vec::new();
    for a in &sel.algos {
        for m in &sel.maps {
            let evals: Vec<Vec<(usize, bool)>> = seeds_of(a, m)
                .iter()
                .map(|r| r.evals.iter().map(|e| (e.episode, e.success)).collect())
                .collect();
            if !evals.is_empty() {
                curves.push(SuccessCurve::from_seeds(a, m, &evals));
            }
        }
    }
    let fig = SuccessFigure {
        title: "Greedy evaluation success over training".into(),
        algos: sel
            .algos
            .iter()
            .map(|a| (a.clone(), algo_color(a)))
            .collect(),
        maps: sel.maps.clone(),
        curves,
    };
    let (png, svg) = both(out, "success");
    render_success_figure(&fig, &png)?;
    render_success_figure(&fig, &svg)?;
    figures.push(FigureFile {
        title: fig.title.clone(),
        caption: "At each greedy evaluation, the fraction of seeds whose deterministic policy \
                  reached the goal without collision."
            .into(),
        png,
        svg,
    });

    for m in &sel.maps {
        let mut map = None;
        let mut paths = Vec::new();
        for a in &sel.algos {
            let runs = seeds_of(a, m);
            // The first seed that succeeded, else the first seed.
            let Some(run) = runs
                .iter()
                .find(|r| r.summary.final_success)
                .or(runs.first())
            else {
                continue;
            };
            let loaded = SavedRun::load(&run.dir, None)
                .and_then(|saved| saved_run_rollout(&saved).map(|r| (saved, r)));
            match loaded {
                Ok((saved, rollout)) => {
                    paths.push(GreedyPath {
                        algo: a.clone(),
                        seed: run.summary.seed,
                        success: rollout.success(),
                        color: algo_color(a),
                        points: rollout.waypoints,
                    });
                    map.get_or_insert(saved.map);
                }
                Err(e) => warnings.push(format!(
                    "no greedy path of {} in the paths figure: {e}",
                    run.dir.display()
                )),
            }
        }
        let Some(map) = map else { continue };
        let exact = exact_shortest_path(&map).ok().map(|p| p.waypoints);
        // Each classical planner's path from its first seed that found one (the exact
        // planner's is the grey reference already), coloured after the algorithms.
        let mut planned: Vec<PlannerPath> = Vec::new();
        let inside = |&[x, y]: &[f64; 2]| {
            (0.0..=map.width()).contains(&x) && (0.0..=map.height()).contains(&y)
        };
        for r in sel.planners.iter().filter(|r| r.map == *m && r.success) {
            if r.planner == "exact" || planned.iter().any(|p| p.planner == r.planner) {
                continue;
            }
            if !r.waypoints.iter().all(inside) {
                warnings.push(format!(
                    "no {} path on {m} in the paths figure: its record (seed {}) has a \
                     waypoint outside the map",
                    r.planner, r.seed
                ));
                continue;
            }
            planned.push(PlannerPath {
                planner: r.planner.clone(),
                seed: r.seeded.then_some(r.seed),
                color: color(sel.algos.len() + planned.len()),
                points: r.waypoints.iter().map(|&[x, y]| Point::new(x, y)).collect(),
            });
        }
        let (png, svg) = both(out, &format!("paths_{}", file_stem(m)));
        render_paths(&map, &paths, &planned, exact.as_deref(), &png)?;
        render_paths(&map, &paths, &planned, exact.as_deref(), &svg)?;
        figures.push(FigureFile {
            title: format!("Final greedy paths on {m}"),
            caption: format!(
                "The final greedy policy of each algorithm on {m}, from the first seed that \
                 succeeded (else seed 0), named in the legend with the path's length; the \
                 paths of the classical planners dashed (from the first seed that found \
                 one); the exact shortest path dashed in grey."
            ),
            png,
            svg,
        });
    }
    Ok(figures)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn map_names_become_safe_file_names() {
        assert_eq!(file_stem("map1"), "map1");
        assert_eq!(file_stem("my map/2"), "my_map_2");
    }

    #[test]
    fn a_directory_without_runs_is_an_error_naming_it() {
        let dir = tempfile::tempdir().unwrap();
        let e = generate(dir.path()).unwrap_err();
        assert!(matches!(e, ReportError::NoRuns { .. }));
        assert!(e.to_string().contains(&dir.path().display().to_string()));
    }
}
