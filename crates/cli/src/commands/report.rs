//! `rlpath report RESULTS_DIR`: rebuild a comparison's table, figures and report.html from
//! its run directories, without training.

use std::path::PathBuf;
use std::process::ExitCode;

use rlpath_report::{generate, REPORT_HTML};
use rlpath_train::DirLock;
use serde_json::json;

use super::output::print_json;

#[derive(Debug, clap::Args)]
pub struct Args {
    /// A results directory written by `rlpath compare` (its runs/, planners/ and
    /// compare.json).
    pub results_dir: PathBuf,
    /// Print the table rows and the files written as one JSON object on stdout.
    #[arg(long)]
    pub json: bool,
}

pub fn run(args: Args) -> anyhow::Result<ExitCode> {
    // Not while a comparison writes the same directory.
    let _lock = if args.results_dir.is_dir() {
        Some(DirLock::acquire(&args.results_dir)?)
    } else {
        None
    };
    let report = generate(&args.results_dir)?;
    for w in &report.warnings {
        eprintln!("warning: {w}");
    }
    if args.json {
        print_json(&json!({
            "out": args.results_dir.display().to_string(),
            "runs": report.runs,
            "rows": report.rows,
            "warnings": report.warnings,
            "files": report.files.iter().map(|f| f.display().to_string()).collect::<Vec<_>>(),
        }));
    } else {
        print!(
            "{}",
            std::fs::read_to_string(args.results_dir.join("table.md"))?
        );
        println!(
            "wrote {} ({} runs; table.md, table.csv, {} figures as PNG and SVG)",
            args.results_dir.join(REPORT_HTML).display(),
            report.runs,
            report.figures.len()
        );
    }
    Ok(ExitCode::SUCCESS)
}
