//! `rlpath gen-maps`: a set of generated maps of one family (rlpath-worlds) as map files.

use std::fmt::Write as _;
use std::fs;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::Context;
use rlpath_core::write_atomic;
use rlpath_worlds::{Family, FamilySpec, Generated, Split};
use serde_json::json;

use super::output::{fmt_num, point_json, print_json};
use super::UsageError;

#[derive(Debug, clap::Args)]
#[command(after_help = "Examples:\n  \
    rlpath gen-maps --family rooms --count 100 --out maps/rooms-train\n  \
    rlpath gen-maps --family rooms --count 20 --split test --out maps/rooms-test\n  \
    rlpath gen-maps --family maze --set maps.corridor_width=1.5 --set maps.width=30 --out maze30\n  \
    rlpath gen-maps --config family.toml --seed 3 --first 100 --count 100 --out shard2\n\n\
    The same spec, split, seed and index always give the same map; train, test and\n\
    validation maps never coincide. Parameters of each family: docs/FAMILIES.md.")]
pub struct Args {
    /// Map family: sparse, clutter, rooms, maze or doors (overrides the --config file's
    /// `family`).
    #[arg(long, value_parser = |s: &str| s.parse::<Family>().map_err(|e| e.to_string()))]
    pub family: Option<Family>,
    /// How many maps.
    #[arg(long, default_value_t = 10, value_parser = clap::value_parser!(u64).range(1..=1_000_000))]
    pub count: u64,
    /// The first map's index: maps FIRST .. FIRST + COUNT (disjoint ranges make shards of
    /// one set).
    #[arg(long, default_value_t = 0)]
    pub first: u64,
    /// Seed of the set.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Which split: train, test or validation (disjoint random streams).
    #[arg(
        long,
        default_value = "train",
        value_parser = |s: &str| s.parse::<Split>().map_err(|e| e.to_string())
    )]
    pub split: Split,
    /// A family spec file (TOML: a [maps] table, or its keys bare; family.toml of an
    /// earlier set works).
    #[arg(long)]
    pub config: Option<PathBuf>,
    /// Override one family parameter, after the file: `--set maps.door_width=[1, 2]`.
    /// Repeatable.
    #[arg(long = "set", value_name = "maps.KEY=VALUE")]
    pub sets: Vec<String>,
    /// The output directory, new or empty: NAME.toml per map, family.toml (the spec
    /// used), index.csv (name, start, goal, lengths). Written only once every map is
    /// generated, and as a whole.
    #[arg(long)]
    pub out: PathBuf,
    /// Print one JSON object (directory, spec, maps) instead of the summary.
    #[arg(long)]
    pub json: bool,
}

/// A map's file: a comment naming where it comes from, then the map.
fn map_file(g: &Generated, index: u64, args: &Args) -> String {
    let m = &g.map;
    format!(
        "# {}: map {index} of split {}, seed {}, of the family in family.toml (rlpath \
         gen-maps).\n# Exact shortest path {:.3}, straight line {:.3}.\n{}",
        m.name(),
        args.split,
        args.seed,
        g.optimal_length,
        m.straight_line_length(),
        m.spec().to_toml()
    )
}

fn family_file(spec: &FamilySpec, args: &Args, last: u64) -> String {
    format!(
        "# The family spec of this map set (rlpath gen-maps): split {}, seed {}, maps {} to {}.\n\
         # The same maps again: rlpath gen-maps --config family.toml --split {} --seed {} \
         --first {} --count {} --out DIR\n{}",
        args.split,
        args.seed,
        args.first,
        last,
        args.split,
        args.seed,
        args.first,
        args.count,
        spec.to_toml()
    )
}

fn index_file(maps: &[Generated], args: &Args) -> String {
    let mut out = String::from(
        "name,file,split,seed,index,start_x,start_y,goal_x,goal_y,obstacles,straight_length,\
         optimal_length\n",
    );
    for (k, g) in maps.iter().enumerate() {
        let m = &g.map;
        let _ = writeln!(
            out,
            "{},{}.toml,{},{},{},{},{},{},{},{},{},{}",
            m.name(),
            m.name(),
            args.split,
            args.seed,
            args.first + k as u64,
            m.start().x,
            m.start().y,
            m.goal().x,
            m.goal().y,
            m.obstacles().len(),
            m.straight_line_length(),
            g.optimal_length
        );
    }
    out
}

/// `out` is missing or an empty directory.
fn check_out(out: &Path) -> anyhow::Result<()> {
    if !out.exists() {
        return Ok(());
    }
    let empty = fs::read_dir(out)
        .with_context(|| format!("--out {} is not a readable directory", out.display()))?
        .next()
        .is_none();
    if empty {
        Ok(())
    } else {
        Err(UsageError(format!(
            "--out {} is not empty: gen-maps writes a whole set into a new (or empty) directory",
            out.display()
        ))
        .into())
    }
}

/// Writes `files` into `out` as a whole: into a new directory beside it, renamed to
/// `out` at the end; on an error nothing is left.
fn write_set(out: &Path, files: &[(String, String)]) -> anyhow::Result<()> {
    check_out(out)?;
    let parent = match out.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    fs::create_dir_all(&parent)
        .with_context(|| format!("cannot create the directory {}", parent.display()))?;
    let name = out
        .file_name()
        .map_or_else(|| "maps".into(), |n| n.to_string_lossy().into_owned());
    let tmp = parent.join(format!(".{name}.gen-maps.{}.tmp", std::process::id()));
    fs::create_dir(&tmp).with_context(|| format!("cannot create {}", tmp.display()))?;
    let result = (|| -> anyhow::Result<()> {
        for (file, text) in files {
            let path = tmp.join(file);
            write_atomic(&path, text.as_bytes())
                .with_context(|| format!("cannot write {}", path.display()))?;
        }
        if out.exists() {
            // Empty (checked above): replaced by the new directory.
            fs::remove_dir(out).with_context(|| format!("cannot replace {}", out.display()))?;
        }
        fs::rename(&tmp, out)
            .with_context(|| format!("cannot rename {} to {}", tmp.display(), out.display()))
    })();
    if result.is_err() {
        let _ = fs::remove_dir_all(&tmp);
    }
    result
}

pub fn run(args: Args) -> anyhow::Result<ExitCode> {
    let spec = FamilySpec::resolve(args.family, args.config.as_deref(), &args.sets)
        .map_err(|e| anyhow::Error::from(UsageError(e.to_string())))?;
    let end = args
        .first
        .checked_add(args.count)
        .ok_or_else(|| UsageError(format!("--first {} + --count overflows", args.first)))?;
    // Before generating: a full --out fails at once.
    check_out(&args.out)?;
    let mut maps = Vec::with_capacity(args.count as usize);
    for i in args.first..end {
        let g = spec
            .generate(args.split, args.seed, i)
            .with_context(|| format!("generating map {i} of {}", spec.family))?;
        maps.push(g);
    }
    let mut files: Vec<(String, String)> = maps
        .iter()
        .zip(args.first..)
        .map(|(g, i)| (format!("{}.toml", g.map.name()), map_file(g, i, &args)))
        .collect();
    files.push(("family.toml".into(), family_file(&spec, &args, end - 1)));
    files.push(("index.csv".into(), index_file(&maps, &args)));
    write_set(&args.out, &files)?;
    if args.json {
        print_json(&json!({
            "out": args.out.display().to_string(),
            "family": spec.family.name(),
            "split": args.split.name(),
            "seed": args.seed,
            "first": args.first,
            "count": args.count,
            "maps": maps.iter().map(|g| json!({
                "name": g.map.name(),
                "file": format!("{}.toml", g.map.name()),
                "start": point_json(g.map.start()),
                "goal": point_json(g.map.goal()),
                "obstacles": g.map.obstacles().len(),
                "straight_length": g.map.straight_line_length(),
                "optimal_length": g.optimal_length,
            })).collect::<Vec<_>>(),
        }));
        return Ok(ExitCode::SUCCESS);
    }
    print_summary(&maps, &spec, &args);
    Ok(ExitCode::SUCCESS)
}

fn print_summary(maps: &[Generated], spec: &FamilySpec, args: &Args) {
    let n = maps.len() as f64;
    let obstacles: Vec<usize> = maps.iter().map(|g| g.map.obstacles().len()).collect();
    let ratios: Vec<f64> = maps
        .iter()
        .map(|g| g.optimal_length / g.map.straight_line_length())
        .collect();
    let min_of = |v: &[f64]| v.iter().copied().fold(f64::INFINITY, f64::min);
    let max_of = |v: &[f64]| v.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    println!(
        "wrote {} {} maps ({} x {}, split {}, seed {}, maps {} to {}) to {}",
        maps.len(),
        spec.family,
        fmt_num(spec.width),
        fmt_num(spec.height),
        args.split,
        args.seed,
        args.first,
        args.first + args.count - 1,
        args.out.display()
    );
    println!(
        "  obstacles       {:.1} on average ({} to {})",
        obstacles.iter().sum::<usize>() as f64 / n,
        obstacles.iter().min().unwrap_or(&0),
        obstacles.iter().max().unwrap_or(&0)
    );
    println!(
        "  optimal path    {:.2} x the straight line on average ({:.2} to {:.2})",
        ratios.iter().sum::<f64>() / n,
        min_of(&ratios),
        max_of(&ratios)
    );
    println!("  also            family.toml (the spec), index.csv (one row a map)");
}
