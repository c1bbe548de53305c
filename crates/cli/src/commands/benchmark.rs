//! `rlpath benchmark`: a policy and classical planners on the same episodes, with
//! success, collision and time-out rates, SPL, path over optimal and time per decision;
//! with `--out`, its files and figures.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Context;
use rlpath_experiment::benchmark::{
    choose_examples, run_benchmark_with_examples, summarise, table_markdown, write_benchmark,
    Method, SuiteOptions, SuiteSpec,
};
use rlpath_experiment::{Control, Navigator, Subgoals};
use rlpath_planners::{PlannerKind, ReactiveKind};
use rlpath_report::figures::benchmark::page::write_benchmark_page;
use rlpath_report::figures::benchmark::write_benchmark_figures;
use rlpath_worlds::Split;

use super::navigate::{policy_dir, positive_length};
use super::output::print_json;
use super::progress::Bar;
use super::UsageError;
use rlpath_train::files::Which;

#[derive(Debug, clap::Args)]
#[command(after_help = "Examples:\n  \
    rlpath benchmark --suite rooms --suite maze --count 200 --planners exact,apf\n  \
    rlpath benchmark --suite ../shared/benchmarks/movingai/room-32-32-4-random-1.scen --limit 100\n  \
    rlpath benchmark --suite bench/maps --policy runs/RUN --subgoals none,exact --shield also --json\n  \
    rlpath benchmark --suite sparse --count 100 --mover-speeds 0.25,0.5,0.75,1.0 \\\n      \
    --planners apf-live,astar-replan,orca,exact-follow --out bench-movers")]
pub struct Args {
    /// What to run on (repeatable): a family name (sparse, clutter, rooms, maze, doors, crossing:
    /// its defaults), a family spec file (TOML), a MovingAI `.scen` file (its `.map`
    /// beside it), a directory of map files (each with its start and goal), or one map
    /// file (TOML or `.map`: its own start and goal, then random pairs up to --count).
    #[arg(long, required = true)]
    pub suite: Vec<String>,
    /// The policy: a run or policy directory (default: the bundled navigator). With
    /// `--policy none`, planners only.
    #[arg(long, value_name = "DIR")]
    pub policy: Option<PathBuf>,
    /// With a run directory as --policy: its best evaluated policy (`best.safetensors`)
    /// instead of its last checkpoint.
    #[arg(long)]
    pub best: bool,
    /// How the policy is told where to go, comma-separated, one method each: `none` (the
    /// goal itself), `exact` (carrots on the exact shortest path), `astar` (carrots on a
    /// grid A* path), `replan` (carrots on the exact path of the current snapshot, the
    /// movers' boxes over the step as obstacles, planned again every step), `sensed`
    /// (carrots on an A* path through what the robot's own scans have shown, unseen
    /// space taken as free: the map not known in advance); e.g. `none,exact`.
    #[arg(long, default_value = "none")]
    pub subgoals: String,
    /// With subgoals: how far ahead on the path the policy's goal (the carrot) may be,
    /// in world units (default: 1.25 for exact and astar, 1 for replan and sensed).
    #[arg(long, value_parser = positive_length)]
    pub lookahead: Option<f64>,
    /// `also`: also run each policy method with the shield (a move that would be blocked
    /// is replaced by a free one of the policy's own exploring actions, or shortened;
    /// among movers, also one that leaves no way of keeping clear of them for five more
    /// steps);
    /// `only`: with the shield only; `none` (default): without.
    #[arg(long, default_value = "none", value_parser = ["none", "also", "only"])]
    pub shield: String,
    /// Take each greedy decision from the policy as it is, instead of the mean of its
    /// decisions in the eight quarter-turned and mirrored images of what it sees (the
    /// default for the transferable `ego` observation: more accurate moves, about 10
    /// microseconds more a decision; BENCHMARKS.md, "The navigator's decision averaged over
    /// the square's symmetries").
    #[arg(long)]
    pub no_symmetry: bool,
    /// Classical planners on the same episodes, comma-separated: exact, astar, rrt-star,
    /// prm, apf (default: exact,astar,apf; `none` for none); and the baselines among
    /// moving obstacles, stepped in the environment like the policy: apf-live (the
    /// potential field with the movers repelling where they are), astar-replan (A* on the
    /// current snapshot every step), orca (ORCA velocity obstacles along the exact path),
    /// exact-follow (the exact path at full speed, blind to the movers).
    #[arg(long, default_value = "exact,astar,apf")]
    pub planners: String,
    /// Family suites: run each once per mover speed (comma-separated, world units per
    /// step, e.g. 0.25,0.5,0.75,1.0), every mover at that speed (a family without movers
    /// gets the default `[maps.movers]`); groups are named `{family} speed {s}`, and
    /// `--out` adds the figure metrics_by_speed.
    #[arg(long, value_name = "SPEEDS", value_delimiter = ',')]
    pub mover_speeds: Vec<f64>,
    /// Family suites: run each once per number of movers a map (comma-separated, e.g.
    /// 1,2,4; with --mover-speeds, every count at every speed); groups are named
    /// `{family} movers {count}`, and `--out` adds the figure metrics_by_count.
    #[arg(long, value_name = "COUNTS", value_delimiter = ',')]
    pub mover_counts: Vec<u32>,
    /// Family suites: the split to draw maps from.
    #[arg(long, default_value = "test", value_parser = |s: &str| s.parse::<Split>().map_err(|e| e.to_string()))]
    pub split: Split,
    /// Family suites: how many maps; one-map suites: how many episodes.
    #[arg(long, default_value_t = 200, value_parser = at_least_one)]
    pub count: usize,
    /// Scenario suites: rows drawn (by --seed) from each file; all when not given.
    #[arg(long, value_parser = at_least_one)]
    pub limit: Option<usize>,
    /// Seed of the family maps, the scenario rows drawn and the sampling planners.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Directory for episodes.csv, the tables (table.csv, table.md, table.json) and the
    /// figures (success_by_group, spl_by_group, success_by_length, example_paths; .png
    /// and .svg).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Print the table as JSON on stdout (no progress bar).
    #[arg(long)]
    pub json: bool,
    /// No progress bar.
    #[arg(long)]
    pub quiet: bool,
}

/// Example episodes in the figure of paths, at most.
const EXAMPLES: usize = 6;

fn methods(args: &Args) -> anyhow::Result<(Vec<Method>, bool)> {
    let with_policy = args.policy.as_deref() != Some(std::path::Path::new("none"));
    let mut m = Vec::new();
    if with_policy {
        let mut subgoals = Vec::new();
        for name in args.subgoals.split(',').map(str::trim) {
            let s = Subgoals::parse(name, args.lookahead)
                .map_err(|e| UsageError(format!("--subgoals: {e}")))?;
            if !subgoals.contains(&s) {
                subgoals.push(s);
            }
        }
        let shields: &[bool] = match args.shield.as_str() {
            "also" => &[false, true],
            "only" => &[true],
            _ => &[false],
        };
        for &shield in shields {
            for &s in &subgoals {
                m.push(Method::Policy(Control::new(s, shield)));
            }
        }
    }
    if args.planners != "none" {
        for name in args
            .planners
            .split(',')
            .map(str::trim)
            .filter(|s| !s.is_empty())
        {
            if let Ok(kind) = name.parse::<PlannerKind>() {
                m.push(Method::Planner(kind));
            } else if let Ok(kind) = name.parse::<ReactiveKind>() {
                m.push(Method::Reactive(kind));
            } else {
                return Err(UsageError(format!(
                    "--planners: unknown planner or baseline {name:?}; expected one of {}, {}",
                    PlannerKind::ALL.map(|k| k.name()).join(", "),
                    ReactiveKind::ALL.map(|k| k.name()).join(", ")
                ))
                .into());
            }
        }
    }
    if m.is_empty() {
        return Err(UsageError("nothing to run: no policy and no planner".into()).into());
    }
    Ok((m, with_policy))
}

pub fn run(args: Args) -> anyhow::Result<ExitCode> {
    let (methods, with_policy) = methods(&args)?;
    let options = SuiteOptions {
        split: args.split,
        count: args.count,
        limit: args.limit,
        seed: args.seed,
    };
    let mut policy = if with_policy {
        let dir = policy_dir(args.policy.as_deref())?;
        let which = if args.best { Which::Best } else { Which::Last };
        let mut nav = Navigator::load_which(&dir, which)
            .with_context(|| format!("loading the policy {}", dir.display()))?;
        nav.set_symmetric(!args.no_symmetry);
        Some(nav)
    } else {
        None
    };
    if let Some(bad) = args
        .mover_speeds
        .iter()
        .find(|s| !(s.is_finite() && **s >= 0.0))
    {
        return Err(UsageError(format!(
            "--mover-speeds: {bad} is not a speed (a non-negative number of world units per step)"
        ))
        .into());
    }
    let mut suites = Vec::new();
    // Each (count, speed) asked for; `None` leaves the family's own range.
    let counts: Vec<Option<u32>> = if args.mover_counts.is_empty() {
        vec![None]
    } else {
        args.mover_counts.iter().copied().map(Some).collect()
    };
    let speeds: Vec<Option<f64>> = if args.mover_speeds.is_empty() {
        vec![None]
    } else {
        args.mover_speeds.iter().copied().map(Some).collect()
    };
    for s in &args.suite {
        let spec = SuiteSpec::parse(s, options)?;
        if args.mover_speeds.is_empty() && args.mover_counts.is_empty() {
            suites.push(spec.load().with_context(|| format!("--suite {s}"))?);
            continue;
        }
        for &count in &counts {
            for &speed in &speeds {
                let at = spec.with_movers(count, speed).ok_or_else(|| {
                    UsageError(format!(
                        "--mover-speeds, --mover-counts: --suite {s} is not a family suite \
                         (they apply to generated maps)"
                    ))
                })?;
                let suffix = [
                    count.map(|n| format!("movers {n}")),
                    speed.map(|v| format!("speed {v}")),
                ]
                .into_iter()
                .flatten()
                .collect::<Vec<_>>()
                .join(" ");
                suites.push(
                    at.load()
                        .with_context(|| format!("--suite {s} with {suffix}"))?
                        .suffixed(&suffix),
                );
            }
        }
    }
    // The figures' example episodes (only drawn with --out).
    let keep = if args.out.is_some() {
        choose_examples(&suites, EXAMPLES)
    } else {
        vec![Vec::new(); suites.len()]
    };
    let (mut results, mut examples) = (Vec::new(), Vec::new());
    for (suite, keep) in suites.iter().zip(&keep) {
        let total = (suite.episodes.len() * methods.len()) as u64;
        let bar = Bar::new(
            total,
            &format!("benchmark {}", suite.name),
            args.json || args.quiet,
        );
        let (r, x) =
            run_benchmark_with_examples(suite, &methods, policy.as_mut(), args.seed, keep, |_| {
                bar.inc()
            })?;
        bar.finish();
        results.extend(r);
        examples.extend(x);
    }
    let summaries = summarise(&results);
    let mut figures = Vec::new();
    let mut page_path = None;
    if let Some(out) = &args.out {
        write_benchmark(out, &results, &summaries)
            .with_context(|| format!("writing the benchmark to {}", out.display()))?;
        figures = write_benchmark_figures(out, &results, &examples)
            .with_context(|| format!("drawing the benchmark's figures in {}", out.display()))?;
        let title = format!("rlpath benchmark: {}", args.suite.join(", "));
        let page = write_benchmark_page(
            out,
            &title,
            &table_markdown(&summaries),
            &figures,
            &examples,
        )
        .with_context(|| format!("writing the benchmark's page in {}", out.display()))?;
        page_path = Some(page);
    }
    if args.json {
        print_json(&serde_json::to_value(&summaries)?);
    } else {
        print!("{}", table_markdown(&summaries));
        if let Some(out) = &args.out {
            println!("\nepisodes and tables in {}", out.display());
            if let Some(p) = &page_path {
                println!(
                    "the page (table, figures, example episodes step by step): {}",
                    p.display()
                );
            }
            let png: Vec<_> = figures
                .iter()
                .filter(|p| p.extension().is_some_and(|e| e == "png"))
                .collect();
            if !png.is_empty() {
                println!("figures (each also as .svg):");
                for p in png {
                    println!("  {}", p.display());
                }
            }
        }
    }
    Ok(ExitCode::SUCCESS)
}

/// A count of at least one: a benchmark of no episodes would print an empty table.
fn at_least_one(s: &str) -> Result<usize, String> {
    match s.parse::<usize>() {
        Ok(n) if n >= 1 => Ok(n),
        _ => Err(format!(
            "expected a whole number of at least 1, found `{s}`"
        )),
    }
}
