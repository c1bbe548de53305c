//! `rlpath train`: train an agent on a map and save the run.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Context;
use rlpath_experiment::{Resumed, SingleRun, Trained};
use rlpath_report::curves::draw_run_figures;
use rlpath_train::metrics::AnotherWay;
use rlpath_train::{Algo, RunConfig, StopWhen, Summary, TrainError};
use serde_json::json;

use super::output::print_json;
use super::progress::Progress;
use super::UsageError;
use crate::interrupt;

#[derive(Debug, clap::Args)]
pub struct Args {
    /// Algorithm: ddpg, td3, sac, sac-v1, her-ddpg, her-td3, her-sac, her-sac-v1
    /// (sac-v1: the paper's SAC with a value network; sac: twin target critics).
    /// Overrides the configuration's `algo`; one of the two must give it.
    #[arg(long, value_parser = |s: &str| s.parse::<Algo>())]
    pub algo: Option<Algo>,
    /// The map file (TOML, or a MovingAI `.map`). Not with a configuration whose `[maps]`
    /// section trains over many maps (generated families or map files; see
    /// docs/FAMILIES.md and configs/navigator.toml).
    #[arg(long)]
    pub map: Option<PathBuf>,
    /// A run configuration (TOML); see configs/. Defaults in code apply to what it omits.
    #[arg(long)]
    pub config: Option<PathBuf>,
    /// Override one configuration key, after the file: `--set train.batch_size=128`.
    /// Repeatable.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub sets: Vec<String>,
    /// Master seed (same as `--set seed=N`).
    #[arg(long)]
    pub seed: Option<u64>,
    /// Training episodes (same as `--set episodes=N`).
    #[arg(long)]
    pub episodes: Option<usize>,
    /// Directory under which the run directory is made.
    #[arg(long, default_value = "runs")]
    pub out: PathBuf,
    /// Print summary.json on stdout at the end instead of the table (no progress bar).
    #[arg(long)]
    pub json: bool,
    /// No progress bar.
    #[arg(long)]
    pub quiet: bool,
    /// Threads for each gradient update: with 2, independent passes run side by side (the
    /// two critics', the actor's two samples, the two products of each layer's backward
    /// pass, the halves of each Adam step); more than 2 uses 2. Results are the same bit
    /// for bit for any count; default: 2 on a machine of two cores or more, else 1.
    #[arg(long, value_parser = clap::value_parser!(u16).range(1..=256))]
    pub threads: Option<u16>,
    /// Go on with the interrupted (Ctrl-C, SIGTERM, killed, crashed) run in RUN_DIR from
    /// its last checkpoint (`state.bin`: networks, optimiser states, replay buffer,
    /// random streams, episode counter), with its own config.toml and map.toml; the run
    /// then ends exactly as if it had never stopped (same episodes.csv, evals.csv and
    /// summary.json, wall times aside). Records of episodes after the checkpoint are
    /// dropped and trained again. A run that never reached a checkpoint starts over; a
    /// complete one is left as it is. Takes no --algo, --map, --config, --set, --seed,
    /// --episodes or --out.
    #[arg(
        long,
        value_name = "RUN_DIR",
        conflicts_with_all = ["algo", "map", "config", "sets", "seed", "episodes", "out"]
    )]
    pub resume: Option<PathBuf>,
}

fn prepare_new(args: &Args) -> anyhow::Result<SingleRun> {
    let mut sets = args.sets.clone();
    if let Some(s) = args.seed {
        sets.push(format!("seed={s}"));
    }
    if let Some(e) = args.episodes {
        sets.push(format!("episodes={e}"));
    }
    let config = RunConfig::resolve(args.algo, args.config.as_deref(), &sets)?;
    match (config.maps.is_some(), args.map.is_some()) {
        (true, true) => Err(UsageError(
            "--map is not for a configuration with a [maps] section, which trains over \
             many maps (leave out --map, or the section)"
                .into(),
        )
        .into()),
        (false, false) => Err(UsageError(
            "--map is required (unless --resume, or a --config whose [maps] section trains \
             over many maps)"
                .into(),
        )
        .into()),
        _ => Ok(SingleRun::new(config, args.map.as_deref(), &args.out)?),
    }
}

/// `Ok(None)`: the run is complete already (its summary is printed).
fn prepare_resume(args: &Args, dir: &std::path::Path) -> anyhow::Result<Option<SingleRun>> {
    let resumed =
        SingleRun::resume(dir).with_context(|| format!("cannot resume {}", dir.display()))?;
    let run = match resumed {
        Resumed::Complete(s) => {
            if args.json {
                let mut v = serde_json::to_value(&s)?;
                v["run_dir"] = json!(dir.display().to_string());
                print_json(&v);
            } else {
                println!(
                    "{} is complete already ({} episodes): nothing to resume",
                    dir.display(),
                    s.episodes
                );
            }
            return Ok(None);
        }
        Resumed::Ready(run) => *run,
    };
    if !args.json {
        match &run.state {
            Some(st) => eprintln!(
                "resuming {} after episode {} of {}",
                dir.display(),
                st.episode(),
                run.trainer.config().episodes
            ),
            None => eprintln!(
                "{} has no checkpoint yet: training it again from its first episode",
                dir.display()
            ),
        }
    }
    Ok(Some(run))
}

/// Threads for an update by default: an update splits its work in two (one helper
/// thread); more would idle.
pub fn default_threads() -> usize {
    std::thread::available_parallelism().map_or(1, |n| n.get().min(2))
}

pub fn run(args: Args) -> anyhow::Result<ExitCode> {
    let prepared = match &args.resume {
        None => prepare_new(&args)?,
        Some(dir) => match prepare_resume(&args, dir)? {
            Some(p) => p,
            None => return Ok(ExitCode::SUCCESS),
        },
    };
    let threads = args.threads.map_or_else(default_threads, usize::from);
    interrupt::install().map_err(anyhow::Error::msg)?;
    let mut progress = Progress::new(args.json || args.quiet);
    let mut stop = StopWhen(|| interrupt::requested().is_some());
    let Trained {
        mut rundir,
        map,
        optimal,
        over_maps: trainer_over_maps,
        outcome: result,
        ..
    } = prepared.train(threads, &mut [&mut progress, &mut stop]);
    let outcome = match result {
        Ok(o) => o,
        Err(e @ TrainError::Diverged { .. }) => {
            let kept = match rundir.last_checkpoint() {
                Some(ep) => format!(
                    "the last good checkpoint, after episode {ep}, is kept in {}",
                    rundir.path().display()
                ),
                None => format!(
                    "no checkpoint had been saved yet in {}",
                    rundir.path().display()
                ),
            };
            return Err(anyhow::Error::new(e).context(format!("training diverged; {kept}")));
        }
        Err(e) => {
            return Err(anyhow::Error::new(e)
                .context(format!("training the run {}", rundir.path().display())))
        }
    };
    if let Some(e) = rundir.take_error() {
        return Err(e).context(format!(
            "writing the run directory {}",
            rundir.path().display()
        ));
    }
    let (plot, curves_png) = draw_run_figures(
        &rundir,
        &map,
        &optimal.waypoints,
        &outcome,
        trainer_over_maps,
    )?;
    if args.json {
        let mut v = serde_json::to_value(&outcome.summary)?;
        v["run_dir"] = json!(rundir.path().display().to_string());
        print_json(&v);
    } else {
        print_summary(&outcome.summary, rundir.path());
        println!("  path plot          {}", plot.display());
        println!("  learning curves    {}", curves_png.display());
    }
    if let Some(sig) = interrupt::requested() {
        eprintln!(
            "interrupted by {} after episode {}: {} holds its checkpoint and records, \
             summary.json says complete = false",
            interrupt::signal_name(sig),
            outcome.summary.episodes,
            rundir.path().display()
        );
        return Ok(ExitCode::from(interrupt::exit_code(sig)));
    }
    Ok(ExitCode::SUCCESS)
}

fn opt(v: Option<usize>) -> String {
    v.map_or_else(|| "never".into(), |e| e.to_string())
}

/// The human summary of a run.
pub fn print_summary(s: &Summary, dir: &std::path::Path) {
    println!(
        "{} on {} (seed {}): {}",
        s.algo,
        s.map,
        s.seed,
        if s.complete { "done" } else { "stopped" }
    );
    println!("  run directory      {}", dir.display());
    println!(
        "  episodes           {} ({} env steps, {} updates)",
        s.episodes, s.env_steps, s.updates
    );
    println!(
        "  wall time          {:.1} s ({:.0} updates/s)",
        s.wall_seconds, s.updates_per_second
    );
    println!("  solved at          {}", opt(s.solved_at));
    println!("  convergence start  {}", opt(s.convergence_start));
    println!("  eventual conv.     {}", opt(s.eventual_convergence));
    if let Some(rate) = s.final_success_rate {
        println!(
            "  final policy       {:.1} % of the evaluation episodes succeed, SPL {:.3}; mean \
             path length {:.3} (mean optimal {:.3}{})",
            100.0 * rate,
            s.final_spl.unwrap_or(0.0),
            s.final_path_length,
            s.optimal_path_length,
            s.path_length_over_optimal
                .map_or(String::new(), |r| format!(
                    ", ratio on the successes {r:.4}"
                ))
        );
        return;
    }
    println!(
        "  final policy       {}, path length {:.3} (optimal {:.3} to the goal{}{})",
        if s.final_success {
            "reaches the goal"
        } else {
            "fails"
        },
        s.final_path_length,
        s.optimal_path_length,
        s.optimal_to_goal_region.map_or(String::new(), |o| format!(
            ", {o:.3} to its tolerance circle"
        )),
        s.path_length_over_optimal
            .map_or(String::new(), |r| format!(", ratio {r:.4}"))
    );
    if let Some(d) = &s.diagnosis {
        for (i, line) in d.findings().iter().enumerate() {
            println!("  {:<18} {line}", if i == 0 { "why it fails" } else { "" });
        }
        for (i, hint) in d.hints.iter().enumerate() {
            println!("  {:<18} {hint}", if i == 0 { "try" } else { "" });
        }
    }
    if let Some(cut) = s.final_shortcut_length {
        println!(
            "  shortcut path      {cut:.3} (ratio {:.4}; the final path pulled taut by straight \
             cuts where the map allows, a post-processing)",
            cut / s.optimal_path_length
        );
        if let Some(way) = &s.another_way {
            println!("  another way round  {}", another_way_note(way, "path.png"));
        }
    }
    print_best(s, dir);
}

/// What to tell the user when a successful path went round another way than the
/// shortest path ([`AnotherWay`]: even after shortcut smoothing far above the exact
/// optimum), which no smoothing changes. `figure` names where both paths are drawn; the
/// shortest path's narrowest gap is named when it is narrower than a unit.
pub fn another_way_note(way: &AnotherWay, figure: &str) -> String {
    let narrow = way
        .narrowest_passage
        .filter(|p| p.width < NARROW_PASSAGE)
        .map_or(String::new(), |p| {
            format!(
                "; the shortest path goes through a gap {:.2} wide (free for the robot's \
                 centre) at ({:.2}, {:.2}), which a policy that keeps a margin from the walls \
                 goes round",
                p.width, p.at[0], p.at[1]
            )
        });
    format!(
        "even pulled taut the path is {:.2} x the shortest: it passes some obstacle on the \
         other side ({figure} shows both){narrow}. More updates an episode (--set \
         train.n_train=100), more episodes or another seed may find the shorter way",
        way.smoothed_over_optimal
    )
}

/// A passage narrower than this (world units free for the robot's centre) is named as the
/// likely reason a path went round another way.
const NARROW_PASSAGE: f64 = 1.0;

/// The best evaluated policy's line, when the run has one.
fn print_best(s: &Summary, dir: &std::path::Path) {
    let (Some(episode), Some(length)) = (s.best_episode, s.best_path_length) else {
        return;
    };
    let ratio = s
        .best_path_length_over_optimal
        .map_or(String::new(), |r| format!(", ratio {r:.4}"));
    println!(
        "  best policy        evaluated after episode {episode}: path length {length:.3}{ratio} \
         (best.safetensors; `rlpath eval {} --best`)",
        dir.display()
    );
}

#[cfg(test)]
mod tests {
    use super::another_way_note;
    use rlpath_train::diagnosis::Passage;
    use rlpath_train::metrics::AnotherWay;

    #[test]
    fn the_note_names_a_narrow_gap_of_the_shortest_path() {
        // shapes-3 seed 2 of bench/hard/: 33.1 taut against 22.71.
        let way = AnotherWay {
            smoothed_over_optimal: 33.1 / 22.71,
            narrowest_passage: None,
        };
        let note = another_way_note(&way, "path.png");
        assert!(
            note.starts_with("even pulled taut the path is 1.46 x"),
            "{note}"
        );
        assert!(note.contains("path.png") && note.contains("train.n_train=100"));
        assert!(!note.contains("gap"), "{note}");
        // A narrow gap is named; a wide one is not the reason.
        let gap = |width| AnotherWay {
            narrowest_passage: Some(Passage {
                at: [10.25, 29.5],
                width,
            }),
            ..way.clone()
        };
        let note = another_way_note(&gap(0.5), "path.png");
        assert!(
            note.contains("a gap 0.50 wide") && note.contains("(10.25, 29.50)"),
            "{note}"
        );
        assert!(!another_way_note(&gap(2.5), "p").contains("gap"));
    }
}
