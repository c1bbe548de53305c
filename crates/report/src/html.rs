//! `report.html`: one self-contained page (figures embedded as PNG data URIs, styles
//! inline, no scripts, nothing fetched), every text HTML-escaped.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use base64::Engine as _;
use rlpath_experiment::{Machine, Manifest, Row, RowKind, TABLE_HEADER};

use crate::error::ReportError;
use crate::select::Selection;

/// One figure of the report, written as PNG and SVG.
#[derive(Clone, Debug, PartialEq)]
pub struct FigureFile {
    pub title: String,
    pub caption: String,
    pub png: PathBuf,
    pub svg: PathBuf,
}

/// One episode drawn step by step, an animated SVG (which browsers play).
#[derive(Clone, Debug, PartialEq)]
pub struct AnimationFile {
    pub title: String,
    pub caption: String,
    pub svg: PathBuf,
}

/// What the page shows.
pub(crate) struct Page<'a> {
    pub out: &'a Path,
    pub manifest: Option<&'a Manifest>,
    pub selection: &'a Selection<'a>,
    pub rows: &'a [Row],
    pub figures: &'a [FigureFile],
    pub animations: &'a [AnimationFile],
    pub warnings: &'a [String],
}

/// Escaping for text and attribute values (in [`crate::render`], whose animated SVGs use it too).
pub use crate::render::escape;

const STYLE: &str = "
body { font-family: 'DejaVu Sans', Verdana, sans-serif; margin: 2em auto; max-width: 1400px;
       padding: 0 1.5em; color: #222; line-height: 1.45; }
h1 { font-size: 1.6em; margin-bottom: 0.2em; }
h2 { font-size: 1.25em; border-bottom: 1px solid #ccc; padding-bottom: 0.2em; margin-top: 2em; }
div.table { overflow-x: auto; }
table { border-collapse: collapse; font-size: 0.78em; margin: 0.8em 0; }
th, td { border: 1px solid #ccc; padding: 0.25em 0.4em; text-align: left; vertical-align: top; }
th { background: #f2f2f2; }
tr.planner td { background: #fafaf4; }
td.num { text-align: right; white-space: nowrap; }
td.name { white-space: nowrap; }
td.notes { min-width: 14em; }
pre { background: #f6f6f6; border: 1px solid #ddd; padding: 0.7em; overflow-x: auto;
      font-size: 0.85em; white-space: pre-wrap; word-break: break-all; }
figure { margin: 1.5em 0; }
figure img { max-width: 100%; border: 1px solid #ddd; }
.anims { display: flex; flex-wrap: wrap; gap: 1em; }
.anims figure { margin: 0; max-width: 32em; }
figcaption { font-size: 0.9em; color: #444; margin-top: 0.3em; }
.warn { color: #8a4b00; }
.muted { color: #666; font-size: 0.9em; }
details { margin: 0.5em 0; }
summary { cursor: pointer; font-weight: bold; }
dl { display: grid; grid-template-columns: max-content auto; gap: 0.2em 1em; }
dt { font-weight: bold; }
dd { margin: 0; }
";

fn io(path: &Path) -> impl FnOnce(std::io::Error) -> ReportError + '_ {
    move |source| ReportError::Io {
        path: path.to_path_buf(),
        source,
    }
}

fn rel(out: &Path, p: &Path) -> String {
    p.strip_prefix(out).unwrap_or(p).display().to_string()
}

fn table_html(rows: &[Row]) -> String {
    let mut h = String::from("<div class=\"table\"><table>\n<thead><tr>");
    for t in TABLE_HEADER {
        let _ = write!(h, "<th>{}</th>", escape(t));
    }
    h += "</tr></thead>\n<tbody>\n";
    for r in rows {
        h += match r.kind {
            RowKind::Learned => "<tr>",
            RowKind::Planner => "<tr class=\"planner\">",
        };
        for (i, c) in r.cells().iter().enumerate() {
            let class = match i {
                0 | 1 => " class=\"name\"",
                13 => " class=\"notes\"",
                _ => " class=\"num\"",
            };
            let _ = write!(h, "<td{class}>{}</td>", escape(c));
        }
        h += "</tr>\n";
    }
    h += "</tbody>\n</table></div>\n";
    h
}

fn dl(items: &[(&str, String)]) -> String {
    let mut h = String::from("<dl>\n");
    for (k, v) in items {
        let _ = writeln!(h, "<dt>{}</dt><dd>{}</dd>", escape(k), escape(v));
    }
    h + "</dl>\n"
}

fn command_section(p: &Page<'_>) -> String {
    let Some(m) = p.manifest else {
        return "<p class=\"warn\">This directory has no compare.json: the command line is not \
                known. Each run's complete configuration is below.</p>\n"
            .into();
    };
    let mut h = format!("<pre>{}</pre>\n", escape(&m.command_line()));
    let maps: Vec<String> = m
        .maps
        .iter()
        .map(|x| {
            format!(
                "{} ({}, optimal {:.3})",
                x.name, x.file, x.optimal_path_length
            )
        })
        .collect();
    let none = || "none".to_string();
    h += &dl(&[
        ("working directory", m.working_directory.clone()),
        ("started (UTC)", m.started.clone()),
        ("preset", m.preset.clone().unwrap_or_else(none)),
        ("algorithms", m.algos.join(", ")),
        ("maps", maps.join("; ")),
        (
            "seeds",
            format!(
                "0 to {} ({} per algorithm and map)",
                m.seeds.saturating_sub(1),
                m.seeds
            ),
        ),
        (
            "episodes",
            m.episodes
                .map_or_else(|| "from the configuration".into(), |e| e.to_string()),
        ),
        (
            "configuration directory",
            m.config_dir
                .clone()
                .unwrap_or_else(|| "none (rlpath's defaults)".into()),
        ),
        (
            "--set overrides",
            if m.sets.is_empty() {
                none()
            } else {
                m.sets.join("  ")
            },
        ),
        (
            "planners",
            if m.planners.is_empty() {
                none()
            } else {
                let astar = m.planners.iter().any(|p| p == "astar");
                format!(
                    "{}{}",
                    m.planners.join(", "),
                    if astar {
                        format!(" (astar resolution {})", m.planner_resolution)
                    } else {
                        String::new()
                    }
                )
            },
        ),
        ("parallel runs", m.jobs.to_string()),
    ]);
    h
}

fn figure_html(f: &FigureFile) -> Result<String, ReportError> {
    let bytes = std::fs::read(&f.png).map_err(io(&f.png))?;
    let data = base64::engine::general_purpose::STANDARD.encode(bytes);
    Ok(format!(
        "<figure>\n<img alt=\"{}\" src=\"data:image/png;base64,{data}\">\n\
         <figcaption><b>{}.</b> {} (also {}.)</figcaption>\n</figure>\n",
        escape(&f.title),
        escape(&f.title),
        escape(&f.caption),
        escape(
            &f.svg
                .file_name()
                .map_or_else(String::new, |n| n.to_string_lossy().into_owned())
        ),
    ))
}

fn animation_html(a: &AnimationFile) -> Result<String, ReportError> {
    let bytes = std::fs::read(&a.svg).map_err(io(&a.svg))?;
    let data = base64::engine::general_purpose::STANDARD.encode(bytes);
    Ok(format!(
        "<figure>\n<img alt=\"{}\" src=\"data:image/svg+xml;base64,{data}\">\n\
         <figcaption><b>{}.</b> {}.</figcaption>\n</figure>\n",
        escape(&a.title),
        escape(&a.title),
        escape(&a.caption),
    ))
}

fn runs_html(p: &Page<'_>) -> String {
    let mut h = String::from(
        "<table>\n<thead><tr><th>algorithm</th><th>map</th><th>seed</th><th>episodes</th>\
         <th>solved at</th><th>convergence start</th><th>eventual convergence</th>\
         <th>final policy</th><th>final path length</th><th>wall s</th><th>directory</th>\
         </tr></thead>\n<tbody>\n",
    );
    let opt = |v: Option<usize>| v.map_or_else(|| "never".into(), |e| e.to_string());
    for r in &p.selection.runs {
        let s = &r.summary;
        let cells = [
            s.algo.clone(),
            s.map.clone(),
            s.seed.to_string(),
            s.episodes.to_string(),
            opt(s.solved_at),
            opt(s.convergence_start),
            opt(s.eventual_convergence),
            if s.final_success {
                "success".into()
            } else {
                "failure".into()
            },
            format!("{:.3}", s.final_path_length),
            format!("{:.1}", s.wall_seconds),
            rel(p.out, &r.dir),
        ];
        h += "<tr>";
        for c in cells {
            let _ = write!(h, "<td>{}</td>", escape(&c));
        }
        h += "</tr>\n";
    }
    h + "</tbody>\n</table>\n"
}

fn planners_html(p: &Page<'_>) -> String {
    if p.selection.planners.is_empty() {
        return String::new();
    }
    let mut h = String::from(
        "<details><summary>Every planning run</summary>\n<table>\n<thead><tr><th>planner</th>\
         <th>map</th><th>seed</th><th>result</th><th>length</th><th>length / optimal</th>\
         <th>planning ms</th></tr></thead>\n<tbody>\n",
    );
    for r in &p.selection.planners {
        let cells = [
            r.planner.clone(),
            r.map.clone(),
            if r.seeded {
                r.seed.to_string()
            } else {
                "— (deterministic)".into()
            },
            if r.success {
                "success".into()
            } else {
                format!("failure: {}", r.failure.as_deref().unwrap_or("unknown"))
            },
            r.length.map_or_else(|| "—".into(), |l| format!("{l:.3}")),
            r.length_over_optimal
                .map_or_else(|| "—".into(), |l| format!("{l:.4}")),
            format!("{:.3}", r.planning_ms),
        ];
        h += "<tr>";
        for c in cells {
            let _ = write!(h, "<td>{}</td>", escape(&c));
        }
        h += "</tr>\n";
    }
    h + "</tbody>\n</table>\n</details>\n"
}

/// Every algorithm's configuration, from its first run; noted when its runs differ in
/// more than the seed.
fn configs_html(p: &Page<'_>) -> Result<String, ReportError> {
    let mut h = String::new();
    let strip = |t: &str| -> String {
        t.lines()
            .filter(|l| !l.trim_start().starts_with("seed ="))
            .collect::<Vec<_>>()
            .join("\n")
    };
    for a in &p.selection.algos {
        let runs: Vec<_> = p
            .selection
            .runs
            .iter()
            .filter(|r| &r.summary.algo == a)
            .collect();
        let Some(first) = runs.first() else { continue };
        let path = first.dir.join("config.toml");
        let text = std::fs::read_to_string(&path).map_err(io(&path))?;
        let mut same = true;
        for r in &runs[1..] {
            let q = r.dir.join("config.toml");
            let t = std::fs::read_to_string(&q).map_err(io(&q))?;
            same &= strip(&t) == strip(&text);
        }
        let note = if same {
            format!("the same in all {} runs but for the seed", runs.len())
        } else {
            "runs differ in more than the seed: see each run's config.toml".into()
        };
        let _ = write!(
            h,
            "<details><summary>{} — {} ({})</summary>\n<pre>{}</pre>\n</details>\n",
            escape(a),
            escape(&rel(p.out, &path)),
            escape(&note),
            escape(&text)
        );
    }
    Ok(h)
}

/// The page.
pub(crate) fn page(p: &Page<'_>) -> Result<String, ReportError> {
    let title = format!(
        "rlpath comparison: {}",
        p.out.file_name().map_or_else(
            || p.out.display().to_string(),
            |n| n.to_string_lossy().into_owned()
        )
    );
    let mut h = format!(
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n\
         <title>{t}</title>\n<style>{STYLE}</style>\n</head>\n<body>\n<h1>{t}</h1>\n",
        t = escape(&title)
    );
    let sel = p.selection;
    let planners: Vec<&str> = {
        let mut v: Vec<&str> = Vec::new();
        for r in &sel.planners {
            if !v.contains(&r.planner.as_str()) {
                v.push(&r.planner);
            }
        }
        v
    };
    let _ = writeln!(
        h,
        "<p>{} runs: {} on {}{}. Results directory <code>{}</code>.</p>",
        sel.runs.len(),
        escape(&sel.algos.join(", ")),
        escape(&sel.maps.join(", ")),
        if planners.is_empty() {
            String::new()
        } else {
            format!("; classical planners {}", escape(&planners.join(", ")))
        },
        escape(&p.out.display().to_string())
    );
    // The episodes' section is there only when some episode was animated.
    let episodes = if p.animations.is_empty() {
        ""
    } else {
        "<a href=\"#episodes\">episodes</a> · "
    };
    h += "<p class=\"muted\">Contents: <a href=\"#results\">results</a> · \
          <a href=\"#figures\">figures</a> · ";
    h += episodes;
    h += "<a href=\"#command\">command</a> · \
          <a href=\"#runs\">runs</a> · <a href=\"#configuration\">configuration</a> · \
          <a href=\"#machine\">machine and version</a></p>\n";
    if !p.warnings.is_empty() {
        h += "<ul class=\"warn\">\n";
        for w in p.warnings {
            let _ = writeln!(h, "<li>{}</li>", escape(w));
        }
        h += "</ul>\n";
    }
    h += "<h2 id=\"results\">Results</h2>\n";
    h += &table_html(p.rows);
    h += "<p class=\"muted\">Mean ± sample standard deviation over seeds; “k/n” where a \
          value is defined for only k of n seeds. Convergence episodes follow the paper's \
          definitions on the 20-episode moving average of return; “solved at” is the first \
          evaluation from which every later one succeeded; path lengths count successful seeds \
          only. Planner rows: success count, path length and length over the optimum of the \
          successful plans, and wall time of planning (deterministic planners run once; \
          sampling planners once per seed); a failure's reason is in “notes”.</p>\n";
    h += &planners_html(p);
    h += "<h2 id=\"figures\">Figures</h2>\n";
    for f in p.figures {
        h += &figure_html(f)?;
    }
    if !p.animations.is_empty() {
        h += "<h2 id=\"episodes\">Episodes, step by step</h2>\n<p class=\"muted\">The final \
              greedy episode of each algorithm on each map (the run of the paths figure), a \
              frame per step, blocked moves included; moving obstacles, in orange, where they \
              were at that step. Also in <code>animations/</code>.</p>\n\
              <div class=\"anims\">\n";
        for a in p.animations {
            h += &animation_html(a)?;
        }
        h += "</div>\n";
    }
    h += "<h2 id=\"command\">Command</h2>\n";
    h += &command_section(p);
    h += "<h2 id=\"runs\">Runs</h2>\n";
    h += &runs_html(p);
    h += "<h2 id=\"configuration\">Configuration</h2>\n";
    h += &configs_html(p)?;
    h += "<h2 id=\"machine\">Machine and version</h2>\n";
    let here = Machine::detect();
    let mut items = Vec::new();
    if let Some(m) = p.manifest {
        items.push(("compared on", m.machine.describe()));
        items.push(("compared with", format!("rlpath {}", m.rlpath_version)));
    }
    items.push(("report made on", here.describe()));
    items.push((
        "report made with",
        format!("rlpath {}", env!("CARGO_PKG_VERSION")),
    ));
    h += &dl(&items);
    h += "</body>\n</html>\n";
    Ok(h)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn escaping_covers_markup_and_quotes() {
        assert_eq!(
            escape(r#"<a href="x">'&'</a>"#),
            "&lt;a href=&quot;x&quot;&gt;&#39;&amp;&#39;&lt;/a&gt;"
        );
    }
}
