//! `report.html` of `rlpath benchmark --out`: one self-contained page (no scripts, nothing
//! fetched) with the table, the figures (PNG data URIs) and the example episodes step by
//! step (animated SVGs that browsers play, also written beside it as
//! `animations/example-{i}-{method}.svg`), movers included.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use base64::Engine as _;
use rlpath_experiment::benchmark::Example;

use crate::figures::color;
use crate::render::{escape, render_animation};
use crate::ReportError;

/// The page's file name.
pub const BENCHMARK_PAGE: &str = "report.html";
/// Where the animations go, under the output directory.
pub const ANIMATIONS_DIR: &str = "animations";
/// Example episodes animated, at most (each for every method that steps).
pub const ANIMATED_EXAMPLES: usize = 4;

const STYLE: &str = "body { font-family: 'DejaVu Sans', Verdana, sans-serif; margin: 2em auto; \
max-width: 1400px; padding: 0 1.5em; color: #222; } table { border-collapse: collapse; \
font-size: 0.8em; } th, td { border: 1px solid #ccc; padding: 0.2em 0.4em; } th { background: \
#f2f2f2; } td.num { text-align: right; } figure { margin: 1.2em 0; } img { max-width: 100%; \
border: 1px solid #ddd; } .anims { display: flex; flex-wrap: wrap; gap: 1em; } .anims figure \
{ width: 420px; margin: 0; } figcaption { font-size: 0.85em; color: #444; }";

fn io(path: &Path) -> impl FnOnce(std::io::Error) -> ReportError + '_ {
    move |source| ReportError::Io {
        path: path.to_path_buf(),
        source,
    }
}

fn data_uri(path: &Path, mime: &str) -> Result<String, ReportError> {
    let bytes = std::fs::read(path).map_err(io(path))?;
    let data = base64::engine::general_purpose::STANDARD.encode(bytes);
    Ok(format!("data:{mime};base64,{data}"))
}

/// The markdown table (`table.md`'s text) as HTML, every cell escaped.
fn table_html(markdown: &str) -> String {
    let mut s = String::from("<table>\n");
    for (i, line) in markdown.lines().enumerate() {
        if i == 1 || !line.starts_with('|') {
            continue; // the |---| rule
        }
        let cells: Vec<&str> = line.trim_matches('|').split('|').map(str::trim).collect();
        let tag = if i == 0 { "th" } else { "td" };
        s.push_str("<tr>");
        for (j, c) in cells.iter().enumerate() {
            let class = if i > 0 && j >= 2 {
                " class=\"num\""
            } else {
                ""
            };
            let _ = write!(s, "<{tag}{class}>{}</{tag}>", escape(c));
        }
        s.push_str("</tr>\n");
    }
    s.push_str("</table>\n");
    s
}

/// Writes `report.html` (and the animations) into `out`; `figures` are the PNG and SVG
/// files the benchmark drew (the PNGs are embedded). Returns the page's path.
///
/// # Errors
/// A figure that cannot be read, an animation or the page that cannot be written.
pub fn write_benchmark_page(
    out: &Path,
    title: &str,
    table_markdown: &str,
    figures: &[PathBuf],
    examples: &[Example],
) -> Result<PathBuf, ReportError> {
    let mut body = format!(
        "<h1>{}</h1>\n<h2>Per method and group</h2>\n{}",
        escape(title),
        table_html(table_markdown)
    );
    body.push_str("<h2>Figures</h2>\n");
    for f in figures
        .iter()
        .filter(|p| p.extension().is_some_and(|e| e == "png"))
    {
        let name = f
            .file_stem()
            .map_or_else(String::new, |n| n.to_string_lossy().into_owned());
        let _ = writeln!(
            body,
            "<figure><img alt=\"{n}\" src=\"{}\"><figcaption>{n} (also .svg)</figcaption></figure>",
            data_uri(f, "image/png")?,
            n = escape(&name)
        );
    }
    let animated: Vec<&Example> = examples.iter().take(ANIMATED_EXAMPLES).collect();
    if !animated.is_empty() {
        let dir = out.join(ANIMATIONS_DIR);
        std::fs::create_dir_all(&dir).map_err(io(&dir))?;
        body.push_str(
            "<h2>Example episodes, step by step</h2>\n<p>Each method's episode as it ran in \
             the environment (a frame per step; the movers, in orange, where they were at that \
             step). Planners that return a path in one decision are not animated.</p>\n",
        );
        for x in animated {
            let _ = write!(
                body,
                "<h3>{} (episode {}, exact shortest path {:.2})</h3>\n<div class=\"anims\">\n",
                escape(x.episode.map.name()),
                x.index,
                x.episode.optimal_length
            );
            for (k, p) in x.paths.iter().enumerate().filter(|(_, p)| p.policy) {
                if p.waypoints.is_empty() {
                    continue;
                }
                let file = dir.join(format!(
                    "example-{}-{}.svg",
                    x.index,
                    p.method.replace(['+', '/', ' '], "_")
                ));
                let map = x
                    .episode
                    .map
                    .with_start_goal(x.episode.start, x.episode.goal)
                    .map_err(|e| ReportError::from(rlpath_experiment::ExperimentError::from(e)))?;
                render_animation(&map, &p.waypoints, &p.method, color(k), &file)?;
                let _ =
                    writeln!(
                    body,
                    "<figure><img alt=\"{m}\" src=\"{}\"><figcaption>{m}: {}</figcaption></figure>",
                    data_uri(&file, "image/svg+xml")?,
                    if p.success { "reached the goal" } else { "failed" },
                    m = escape(&p.method)
                );
            }
            body.push_str("</div>\n");
        }
    }
    let page = format!(
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>{}</title>\n\
         <style>{STYLE}</style>\n</head>\n<body>\n{body}</body>\n</html>\n",
        escape(title)
    );
    let path = out.join(BENCHMARK_PAGE);
    rlpath_core::write_atomic(&path, page.as_bytes()).map_err(io(&path))?;
    Ok(path)
}
