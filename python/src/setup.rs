//! What the environments share: the configuration (`--set` keys, resolved over rlpath's
//! defaults exactly as `rlpath train` resolves them), where episodes come from (one map
//! file, or the maps of a `[maps]` section), and how starts and goals are drawn.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use pyo3::prelude::*;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use rlpath_env::MaxSteps;
use rlpath_map::{Map, Point};
use rlpath_planners::load_validated_map;
use rlpath_train::{Algo, RunConfig};
use rlpath_worlds::{draw_pair, GoalDistance, MapDistribution};

use crate::errors;

/// Candidate pairs a `starts="random"` draw tries.
const PAIR_TRIES: usize = 2_000;
/// The least start-goal distance of `starts="random"` (as `[maps]` on map files).
const RANDOM_MIN_DISTANCE: f64 = 2.0;

/// rlpath's defaults, then the file, then `sets` (`key=value`, the value in TOML), then
/// validated; `algo` from the arguments, the sets or the file, else `her-sac` (the
/// environments need none).
pub fn resolve(
    algo: Option<&str>,
    file: Option<&Path>,
    sets: &[String],
    need_algo: bool,
) -> PyResult<RunConfig> {
    let algo = match algo {
        Some(a) => Some(
            a.parse::<Algo>()
                .map_err(|e| errors::config(format!("algo: {e}")))?,
        ),
        None => None,
    };
    let names_algo = algo.is_some()
        || sets
            .iter()
            .any(|s| s.split('=').next().map(str::trim) == Some("algo"))
        || need_algo;
    let fallback = if names_algo { algo } else { Some(Algo::HerSac) };
    RunConfig::resolve(fallback, file, sets).map_err(errors::config)
}

/// The resolved configuration as TOML (what a run's `config.toml` would hold).
#[pyfunction]
#[pyo3(signature = (sets, config_file=None, algo=None))]
pub fn resolve_config(
    sets: Vec<String>,
    config_file: Option<PathBuf>,
    algo: Option<&str>,
) -> PyResult<String> {
    Ok(resolve(algo, config_file.as_deref(), &sets, false)?.to_toml())
}

/// Where the episodes' starts and goals come from on a map file.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Starts {
    /// The map's own start and goal (the paper's task).
    Map,
    /// A free, reachable pair at least 2 apart, uniformly drawn.
    Random,
    /// The configuration's training distribution (`train.random_start_fraction`, ...).
    Train,
}

impl Starts {
    pub fn parse(s: &str) -> PyResult<Self> {
        match s {
            "map" => Ok(Starts::Map),
            "random" => Ok(Starts::Random),
            "train" => Ok(Starts::Train),
            other => Err(errors::config(format!(
                "starts: expected \"map\", \"random\" or \"train\", found {other:?}"
            ))),
        }
    }
}

/// One episode's map, start, goal and exact shortest length (`NaN` when not needed).
pub struct Episode {
    pub map: Arc<Map>,
    pub start: Point,
    pub goal: Point,
    pub optimal: f64,
}

/// One map file, or a distribution of maps.
pub enum Source {
    Map { map: Arc<Map>, optimal: f64 },
    Maps(Box<MapDistribution>),
}

impl Source {
    /// The map file `map`, or the configuration's `[maps]`; one of the two.
    pub fn new(config: &RunConfig, map: Option<&Path>) -> PyResult<Self> {
        match (&config.maps, map) {
            (Some(_), Some(_)) => Err(errors::config(
                "map: not with a configuration whose [maps] section (or family=) gives the \
                 maps; leave out one of the two",
            )),
            (None, None) => Err(errors::config(
                "map: a map file is required (or family=, or maps.* keys in the config)",
            )),
            (Some(maps), None) => Ok(Source::Maps(Box::new(
                MapDistribution::new(maps).map_err(errors::worlds)?,
            ))),
            (None, Some(path)) => {
                let (map, plan) = load_validated_map(path).map_err(errors::map)?;
                Ok(Source::Map {
                    map: Arc::new(map),
                    optimal: plan.length,
                })
            }
        }
    }

    /// The first map (the file's, or the first evaluation map of a distribution).
    pub fn first_map(&self) -> PyResult<Arc<Map>> {
        match self {
            Source::Map { map, .. } => Ok(map.clone()),
            Source::Maps(d) => {
                d.eval_set().first().map(|e| e.map.clone()).ok_or_else(|| {
                    errors::config("maps.eval_episodes: the distribution has no map")
                })
            }
        }
    }

    /// The world size every map has, if they share one.
    pub fn one_size(&self) -> Option<(f64, f64)> {
        match self {
            Source::Map { map, .. } => Some((map.width(), map.height())),
            Source::Maps(d) => d.one_size(),
        }
    }

    /// The next episode.
    pub fn draw(
        &mut self,
        starts: Starts,
        config: &RunConfig,
        rng: &mut ChaCha8Rng,
    ) -> PyResult<Episode> {
        match self {
            Source::Maps(d) => {
                let ep = d.draw(rng).map_err(errors::worlds)?;
                Ok(Episode {
                    map: ep.map,
                    start: ep.start,
                    goal: ep.goal,
                    optimal: ep.optimal_length,
                })
            }
            Source::Map { map, optimal } => {
                let (start, goal, optimal) = match starts {
                    Starts::Map => (map.start(), map.goal(), *optimal),
                    Starts::Random => draw_pair(map, RANDOM_MIN_DISTANCE, rng, PAIR_TRIES)
                        .map_err(errors::worlds)?,
                    Starts::Train => {
                        let (s, g) = config.train.starts().sample(map, rng);
                        let optimal = if config.env.max_steps == MaxSteps::Auto {
                            GoalDistance::new(map, g).distance(s)
                        } else {
                            f64::NAN
                        };
                        (s, g, optimal)
                    }
                };
                Ok(Episode {
                    map: map.clone(),
                    start,
                    goal,
                    optimal,
                })
            }
        }
    }
}

/// What both environments start from: the resolved configuration, the starts, the
/// source of episodes and a world on its first map.
pub fn prepare(
    map: Option<&Path>,
    sets: &[String],
    config_file: Option<&Path>,
    starts: &str,
) -> PyResult<(RunConfig, Starts, Source, rlpath_env::PathWorld)> {
    let config = resolve(None, config_file, sets, false)?;
    let starts = Starts::parse(starts)?;
    let source = Source::new(&config, map)?;
    let world = rlpath_env::PathWorld::with_observation(
        source.first_map()?,
        config.env.clone(),
        config.observation.clone(),
    )
    .map_err(errors::config)?;
    Ok((config, starts, source, world))
}

/// The step limit of an episode whose exact shortest path is `optimal` long.
pub fn step_limit(config: &RunConfig, optimal: f64) -> u32 {
    config.env.max_steps.limit(optimal, config.env.max_action)
}

/// The random stream of an environment: `seed`, or one from the operating system.
pub fn rng(seed: Option<u64>) -> ChaCha8Rng {
    match seed {
        Some(s) => ChaCha8Rng::seed_from_u64(s),
        None => ChaCha8Rng::from_os_rng(),
    }
}

/// The `env` and `observation` settings of a run's configuration (`config.toml`'s text)
/// as `key=value` overrides: what an environment needs to show a trained policy what it
/// saw in training.
#[pyfunction]
pub fn env_sets(config_toml: &str) -> PyResult<Vec<String>> {
    let config = RunConfig::from_toml(config_toml, None).map_err(errors::config)?;
    let mut sets = Vec::new();
    for (section, value) in [
        ("env", toml::Value::try_from(&config.env)),
        ("observation", toml::Value::try_from(&config.observation)),
    ] {
        let value = value.map_err(errors::config)?;
        let Some(table) = value.as_table() else {
            continue;
        };
        // `kind` first: a new kind clears the section's other keys.
        if let Some(kind) = table.get("kind") {
            sets.push(format!("{section}.kind={kind}"));
        }
        for (k, v) in table.iter().filter(|(k, _)| k.as_str() != "kind") {
            sets.push(format!("{section}.{k}={v}"));
        }
    }
    Ok(sets)
}
