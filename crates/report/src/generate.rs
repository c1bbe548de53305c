//! A comparison's report, rebuilt from its results directory alone (`runs/*/`,
//! `planners/*.json` and `compare.json` when present), without training: `table.md` and
//! `table.csv`, the figures (`reward`, `steps`, `success` and `paths_{map}`, each as PNG and
//! SVG) and `report.html`, one self-contained page with all of them. `rlpath compare` ends
//! with [`generate`]; `rlpath report` is [`generate`] alone.
//!
//! Which runs belong to the report: see [`crate::select`]. Incomplete runs are left out
//! with a warning naming them.

use std::path::{Path, PathBuf};

use rlpath_experiment::{
    load_results, planner_rows, table, write_table, LoadedRun, Manifest, PlannerRecord, Row,
};
use rlpath_map::Point;
use rlpath_planners::exact_shortest_path;
use rlpath_train::{saved_run_rollout, SavedRun};

use crate::error::ReportError;
use crate::figures::color;
use crate::figures::episodes::{render_episode_figure, Cell, EpisodeFigure};
use crate::figures::paths::{render_paths, GreedyPath, PlannerPath};
use crate::figures::success::{render_success_figure, SuccessCurve, SuccessFigure};
use crate::html::{self, AnimationFile, FigureFile};
use crate::render::render_animation;
use crate::select::{position, select, Selection};

/// The name of the page in a results directory.
pub const REPORT_HTML: &str = "report.html";

/// What [`generate`] made.
#[derive(Clone, Debug)]
pub struct Report {
    pub rows: Vec<Row>,
    /// Runs the report covers.
    pub runs: usize,
    /// Things left out, and why (also in the page).
    pub warnings: Vec<String>,
    pub figures: Vec<FigureFile>,
    /// The final greedy episodes, step by step (animated SVGs under `animations/`).
    pub animations: Vec<AnimationFile>,
    /// Every file written, the table and the page included.
    pub files: Vec<PathBuf>,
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

    let (figures, animations) = draw_figures(out, &sel, &mut warnings)?;
    for f in &figures {
        files.push(f.png.clone());
        files.push(f.svg.clone());
    }
    files.extend(animations.iter().map(|a| a.svg.clone()));
    let page = html::page(&html::Page {
        out,
        manifest: manifest.as_ref(),
        selection: &sel,
        rows: &rows,
        figures: &figures,
        animations: &animations,
        warnings: &warnings,
    })?;
    let p = out.join(REPORT_HTML);
    rlpath_core::write_atomic(&p, page.as_bytes()).map_err(|source| ReportError::Io {
        path: p.clone(),
        source,
    })?;
    files.push(p);
    Ok(Report {
        rows,
        runs: sel.runs.len(),
        warnings,
        figures,
        animations,
        files,
    })
}

/// Where the animations go, under the results directory.
pub const ANIMATIONS_DIR: &str = "animations";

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
) -> Result<(Vec<FigureFile>, Vec<AnimationFile>), ReportError> {
    let mut figures = Vec::new();
    let mut animations = Vec::new();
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
            let loaded = SavedRun::load(&run.dir, None).and_then(|saved| {
                saved_run_rollout(&saved, run.summary.optimal_path_length).map(|r| (saved, r))
            });
            match loaded {
                Ok((saved, rollout)) => {
                    animations.push(animate(
                        out,
                        m,
                        a,
                        run.summary.seed,
                        &saved,
                        &rollout,
                        algo_color(a),
                    )?);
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
    Ok((figures, animations))
}

/// The greedy episode `rollout` of `algo`'s run (seed `seed`) on `map_name`, step by step,
/// as `animations/{map}-{algo}.svg`.
fn animate(
    out: &Path,
    map_name: &str,
    algo: &str,
    seed: u64,
    saved: &SavedRun,
    rollout: &rlpath_train::Rollout,
    color: plotters::style::RGBColor,
) -> Result<AnimationFile, ReportError> {
    let dir = out.join(ANIMATIONS_DIR);
    std::fs::create_dir_all(&dir).map_err(|source| ReportError::Io {
        path: dir.clone(),
        source,
    })?;
    let svg = dir.join(format!("{}-{}.svg", file_stem(map_name), file_stem(algo)));
    let label = format!("{algo} seed {seed}");
    render_animation(&saved.map, &rollout.trajectory, &label, color, &svg)?;
    Ok(AnimationFile {
        title: format!("{algo} on {map_name}"),
        caption: format!(
            "{label}, final greedy policy: {} in {} steps ({} blocked moves), path {:.2}",
            if rollout.success() {
                "reached the goal"
            } else {
                "failed"
            },
            rollout.steps,
            rollout.collisions,
            rollout.path_length
        ),
        svg,
    })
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
