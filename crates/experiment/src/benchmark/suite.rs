//! [`Suite`]s: the episodes a benchmark runs, from a directory of map files, a map
//! family's split, or a MovingAI scenario file.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use rand::seq::index::sample;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use rlpath_map::movingai::{load_scenarios, GridMapOptions};
use rlpath_map::{load_map, Map, Point};
use rlpath_planners::{exact_shortest_path, validate_reachable};
use rlpath_worlds::{draw_pair, map_files_in, Family, FamilySpec, Split};

use crate::error::ExperimentError;

/// One episode of a benchmark.
#[derive(Clone, Debug)]
pub struct BenchEpisode {
    /// What the episode is reported under: the family, the scenario's map, the directory.
    pub group: String,
    pub map: Arc<Map>,
    pub start: Point,
    pub goal: Point,
    /// The exact shortest path's length from `start` to `goal`.
    pub optimal_length: f64,
    /// A MovingAI row's published optimum (8-connected grid length).
    pub published_length: Option<f64>,
}

/// A benchmark's episodes.
#[derive(Clone, Debug)]
pub struct Suite {
    /// What the suite was given as (`rooms:test`, a directory, a scenario file).
    pub name: String,
    pub episodes: Vec<BenchEpisode>,
}

impl Suite {
    /// The suite with ` {suffix}` after its name and every episode's group (`sparse
    /// speed 0.5`).
    pub fn suffixed(mut self, suffix: &str) -> Self {
        self.name = format!("{} {suffix}", self.name);
        for e in &mut self.episodes {
            e.group = format!("{} {suffix}", e.group);
        }
        self
    }
}

/// What a suite is read from.
#[derive(Clone, Debug, PartialEq)]
pub enum SuiteSpec {
    /// Every map file of a directory, each with its own start and goal.
    Dir(PathBuf),
    /// Maps `0..count` of a family's split under `seed`.
    Family {
        spec: Box<FamilySpec>,
        split: Split,
        count: usize,
        seed: u64,
    },
    /// One map file (TOML or MovingAI `.map`): its own start and goal, then `count - 1`
    /// random free, reachable pairs drawn by `seed` at least [`PAIR_MIN_DISTANCE`] apart.
    Pairs {
        path: PathBuf,
        count: usize,
        seed: u64,
    },
    /// Rows of a MovingAI scenario file (its map beside it): all, or `limit` drawn by
    /// `seed`.
    Scenarios {
        path: PathBuf,
        limit: Option<usize>,
        seed: u64,
    },
}

/// The least start-goal distance of the random pairs of a one-map suite.
pub const PAIR_MIN_DISTANCE: f64 = 5.0;

/// The options a suite argument is read with.
#[derive(Clone, Copy, Debug)]
pub struct SuiteOptions {
    pub split: Split,
    /// Maps of a family suite, episodes of a one-map suite.
    pub count: usize,
    /// Rows of a scenario suite, or maps of a directory (all when `None`).
    pub limit: Option<usize>,
    pub seed: u64,
}

impl SuiteSpec {
    /// Reads a `--suite` argument: a family name (`rooms`, with its defaults), a family
    /// spec file (`*.toml` with `family = ...`, or a `[maps]` table), a map file (TOML
    /// with a `start`, or a MovingAI `.map`), a MovingAI `.scen` file, or a directory of
    /// map files.
    ///
    /// # Errors
    /// A usage error naming the argument when it is none of them.
    pub fn parse(arg: &str, o: SuiteOptions) -> Result<Self, ExperimentError> {
        let path = Path::new(arg);
        if path.extension().and_then(|e| e.to_str()) == Some("scen") {
            return Ok(SuiteSpec::Scenarios {
                path: path.to_path_buf(),
                limit: o.limit,
                seed: o.seed,
            });
        }
        if path.is_dir() {
            return Ok(SuiteSpec::Dir(path.to_path_buf()));
        }
        if path.is_file() && is_map_file(path) {
            return Ok(SuiteSpec::Pairs {
                path: path.to_path_buf(),
                count: o.count,
                seed: o.seed,
            });
        }
        let spec = if path.is_file() {
            FamilySpec::from_file(path)
                .map_err(|e| ExperimentError::Usage(format!("--suite {arg}: {e}")))?
        } else if let Ok(family) = arg.parse::<Family>() {
            FamilySpec::new(family)
        } else {
            return Err(ExperimentError::Usage(format!(
                "--suite {arg}: not a family name ({}), a family spec file, a MovingAI .scen \
                 file or a directory of map files",
                Family::ALL
                    .iter()
                    .map(|f| f.name())
                    .collect::<Vec<_>>()
                    .join(", ")
            )));
        };
        Ok(SuiteSpec::Family {
            spec: Box::new(spec),
            split: o.split,
            count: o.count,
            seed: o.seed,
        })
    }

    /// This family suite with `count` movers a map and every mover at `speed` (each when
    /// given; a family without movers gets the default `[maps.movers]` ranges for the
    /// rest); `None` for the other suites. The static maps and pairs stay those of any
    /// other setting (the movers are drawn after them), and at one count the courses stay
    /// those of any other speed (the speed is drawn last, from a range of one value).
    pub fn with_movers(&self, count: Option<u32>, speed: Option<f64>) -> Option<SuiteSpec> {
        let SuiteSpec::Family {
            spec,
            split,
            count: maps,
            seed,
        } = self
        else {
            return None;
        };
        let mut spec = spec.clone();
        // A family's own movers (crossing's) unless the spec gives its own.
        let mut movers = spec
            .movers
            .clone()
            .or_else(|| spec.resolved().movers)
            .unwrap_or_default();
        if let Some(s) = speed {
            movers.speed = [s, s];
        }
        if let Some(n) = count {
            movers.count = [n, n];
        }
        spec.movers = Some(movers);
        Some(SuiteSpec::Family {
            spec,
            split: *split,
            count: *maps,
            seed: *seed,
        })
    }

    /// Reads or generates the suite's episodes, with each one's exact shortest path.
    ///
    /// # Errors
    /// A map or scenario file that cannot be read, a goal that is unreachable, a family
    /// whose maps cannot be generated.
    pub fn load(&self) -> Result<Suite, ExperimentError> {
        match self {
            SuiteSpec::Dir(dir) => {
                let group = dir
                    .file_name()
                    .map_or_else(|| dir.display().to_string(), |n| n.to_string_lossy().into());
                let files = map_files_in(dir).map_err(|e| ExperimentError::Usage(e.to_string()))?;
                let mut episodes = Vec::with_capacity(files.len());
                for f in files {
                    let map = load_map(&f)?;
                    let plan = validate_reachable(&map)?;
                    episodes.push(BenchEpisode {
                        group: group.clone(),
                        start: map.start(),
                        goal: map.goal(),
                        map: Arc::new(map),
                        optimal_length: plan.length,
                        published_length: None,
                    });
                }
                Ok(Suite {
                    name: dir.display().to_string(),
                    episodes,
                })
            }
            SuiteSpec::Family {
                spec,
                split,
                count,
                seed,
            } => {
                let group = spec.family.name().to_string();
                let mut episodes = Vec::with_capacity(*count);
                for i in 0..*count as u64 {
                    let g = spec
                        .generate(*split, *seed, i)
                        .map_err(|e| ExperimentError::Usage(e.to_string()))?;
                    episodes.push(BenchEpisode {
                        group: group.clone(),
                        start: g.map.start(),
                        goal: g.map.goal(),
                        map: Arc::new(g.map),
                        optimal_length: g.optimal_length,
                        published_length: None,
                    });
                }
                Ok(Suite {
                    name: format!("{group}:{split}"),
                    episodes,
                })
            }
            SuiteSpec::Scenarios { path, limit, seed } => load_scenario_suite(path, *limit, *seed),
            SuiteSpec::Pairs { path, count, seed } => load_pairs_suite(path, *count, *seed),
        }
    }
}

/// A MovingAI `.map`, or a TOML file that is a map (it has a `start`) rather than a
/// family spec.
fn is_map_file(path: &Path) -> bool {
    match path.extension().and_then(|e| e.to_str()) {
        Some(e) if e.eq_ignore_ascii_case("map") => true,
        Some("toml") => std::fs::read_to_string(path)
            .ok()
            .and_then(|t| t.parse::<toml::Table>().ok())
            .is_some_and(|t| t.contains_key("start")),
        _ => false,
    }
}

fn load_pairs_suite(path: &Path, count: usize, seed: u64) -> Result<Suite, ExperimentError> {
    let map = Arc::new(load_map(path)?);
    let own = validate_reachable(&map)?;
    let group = map.name().to_string();
    let mut episodes = vec![BenchEpisode {
        group: group.clone(),
        map: map.clone(),
        start: map.start(),
        goal: map.goal(),
        optimal_length: own.length,
        published_length: None,
    }];
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    while episodes.len() < count {
        let (start, goal, optimal_length) = draw_pair(&map, PAIR_MIN_DISTANCE, &mut rng, 10_000)
            .map_err(|e| ExperimentError::Usage(format!("{}: {e}", path.display())))?;
        episodes.push(BenchEpisode {
            group: group.clone(),
            map: map.clone(),
            start,
            goal,
            optimal_length,
            published_length: None,
        });
    }
    Ok(Suite {
        name: path.display().to_string(),
        episodes,
    })
}

fn load_scenario_suite(
    path: &Path,
    limit: Option<usize>,
    seed: u64,
) -> Result<Suite, ExperimentError> {
    let (file, grid) = load_scenarios(path)?;
    let base = grid.to_map(&GridMapOptions::default())?;
    let group = grid.name().to_string();
    let rows = &file.scenarios;
    let picked: Vec<usize> = match limit {
        Some(n) if n < rows.len() => {
            let mut rng = ChaCha8Rng::seed_from_u64(seed);
            let mut idx = sample(&mut rng, rows.len(), n).into_vec();
            idx.sort_unstable();
            idx
        }
        _ => (0..rows.len()).collect(),
    };
    let mut episodes = Vec::with_capacity(picked.len());
    for i in picked {
        let row = &rows[i];
        let (start, goal) = (grid.centre(row.start), grid.centre(row.goal));
        let map = base
            .with_start_goal(start, goal)
            .map_err(|e| e.or_file(Some(path)))?;
        let plan = exact_shortest_path(&map).map_err(|_| {
            ExperimentError::Usage(format!(
                "{}, line {}: the goal is unreachable for a robot of radius {} (the grid \
                 path squeezes through a gap it does not fit)",
                path.display(),
                row.line,
                map.robot_radius()
            ))
        })?;
        episodes.push(BenchEpisode {
            group: group.clone(),
            start,
            goal,
            map: Arc::new(map),
            optimal_length: plan.length,
            published_length: Some(row.optimal_length),
        });
    }
    Ok(Suite {
        name: path.display().to_string(),
        episodes,
    })
}
