//! [`MapDistribution`]: the episodes of a run over many maps, built from a [`MapsConfig`].
//!
//! Each training episode is [`MapDistribution::draw`]n from the run's own random stream:
//! a family (of a mix, with equal probability), a map of its train split (a new one each
//! time, or one of the first `pool`), with the start/goal pair generated with it; or a
//! map file, with a random free, reachable pair at least `min_distance` apart; with
//! `local_fraction`, that fraction of them then gets a local pair instead (a goal in sight
//! of the start, at most `local_range` away: [`crate::draw_local_pair`]). Every
//! evaluation runs the same fixed episodes ([`MapDistribution::eval_set`]): maps of the
//! validation split, or the files' own start and goal.

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use rand::Rng;

use rlpath_map::{load_map, Map, Point};
use rlpath_planners::validate_reachable;

use crate::error::WorldsError;
use crate::maps_config::{MapSource, MapsConfig};
use crate::{draw_local_pair, draw_pair, FamilySpec, Split};

/// How many candidate pairs a draw on a map file tries.
const PAIR_TRIES: usize = 2_000;

/// One episode's world: a map, a start and a goal on it, and the exact shortest path's
/// length from the start to the goal.
#[derive(Clone, Debug)]
pub struct EpisodeSpec {
    pub map: Arc<Map>,
    pub start: Point,
    pub goal: Point,
    pub optimal_length: f64,
}

/// Where a run's episodes come from. See the [module docs](self).
#[derive(Clone, Debug)]
pub struct MapDistribution {
    config: MapsConfig,
    /// The loaded map files with their own pair's exact length (empty for families).
    files: Vec<(Arc<Map>, f64)>,
    /// Generated pool maps, by (family, index), so that a pool is generated once.
    cache: HashMap<(usize, u64), EpisodeSpec>,
    eval: Vec<EpisodeSpec>,
}

/// The map files of `dir`: `*.toml` and `*.map`, in name order.
pub fn map_files_in(dir: &Path) -> Result<Vec<PathBuf>, WorldsError> {
    let entries = std::fs::read_dir(dir).map_err(|e| WorldsError::Io {
        path: dir.to_path_buf(),
        message: e.to_string(),
    })?;
    let mut files = Vec::new();
    for entry in entries {
        let p = entry
            .map_err(|e| WorldsError::Io {
                path: dir.to_path_buf(),
                message: e.to_string(),
            })?
            .path();
        let ext = p.extension().and_then(|e| e.to_str());
        if p.is_file() && matches!(ext, Some("toml" | "map")) && !is_family_file(&p) {
            files.push(p);
        }
    }
    files.sort();
    if files.is_empty() {
        return Err(WorldsError::Io {
            path: dir.to_path_buf(),
            message: "holds no map file (*.toml, *.map)".into(),
        });
    }
    Ok(files)
}

/// `family.toml`, which `rlpath gen-maps` writes beside its maps, is not a map.
fn is_family_file(p: &Path) -> bool {
    p.file_name().and_then(|n| n.to_str()) == Some("family.toml")
}

impl MapDistribution {
    /// Loads the files (or generates the evaluation maps) of `config`.
    ///
    /// # Errors
    /// A map file that cannot be read or whose goal is unreachable; a family whose maps
    /// cannot be generated; maps of different goal tolerances (the relabelled reward has
    /// one).
    pub fn new(config: &MapsConfig) -> Result<Self, WorldsError> {
        config
            .validate()
            .map_err(|e| WorldsError::Invalid(prefixed(e)))?;
        let paths = match &config.source {
            MapSource::Families(_) => Vec::new(),
            MapSource::Files(files) => files.clone(),
            MapSource::Dir(dir) => map_files_in(dir)?,
        };
        let mut files = Vec::with_capacity(paths.len());
        for p in &paths {
            let map = load_map(p)?;
            let plan = validate_reachable(&map)?;
            files.push((Arc::new(map), plan.length));
        }
        let mut dist = Self {
            config: config.clone(),
            files,
            cache: HashMap::new(),
            eval: Vec::new(),
        };
        dist.eval = dist.build_eval_set()?;
        dist.check_uniform()?;
        Ok(dist)
    }

    pub fn config(&self) -> &MapsConfig {
        &self.config
    }

    /// The fixed episodes of every evaluation.
    pub fn eval_set(&self) -> &[EpisodeSpec] {
        &self.eval
    }

    /// A short description for summaries and directory names: the family (`rooms`, or
    /// `sparse+maze`), or the files' directory or first file's stem.
    pub fn name(&self) -> String {
        match &self.config.source {
            MapSource::Families(specs) => specs
                .iter()
                .map(|s| s.family.name())
                .collect::<Vec<_>>()
                .join("+"),
            MapSource::Dir(d) => d
                .file_name()
                .map_or_else(|| "maps".into(), |n| n.to_string_lossy().into_owned()),
            MapSource::Files(f) if f.len() == 1 => self.files[0].0.name().to_string(),
            MapSource::Files(f) => format!("{}-maps", f.len()),
        }
    }

    /// The next training episode, drawn with `rng`.
    ///
    /// # Errors
    /// A family's generation failing (the parameter named), or no pair placeable on a
    /// map file.
    pub fn draw<R: Rng + ?Sized>(&mut self, rng: &mut R) -> Result<EpisodeSpec, WorldsError> {
        let ep = self.draw_map(rng)?;
        let f = self.config.local_fraction;
        // No draw at all without local episodes: such runs keep their streams.
        if f > 0.0 && rng.random::<f64>() < f {
            if let Some((start, goal, optimal_length)) =
                draw_local_pair(&ep.map, self.config.local_range, rng, PAIR_TRIES)
            {
                return Ok(EpisodeSpec {
                    start,
                    goal,
                    optimal_length,
                    ..ep
                });
            }
        }
        Ok(ep)
    }

    /// A map with its own (or a drawn) start/goal pair; see [`MapDistribution::draw`].
    fn draw_map<R: Rng + ?Sized>(&mut self, rng: &mut R) -> Result<EpisodeSpec, WorldsError> {
        if let MapSource::Families(specs) = &self.config.source {
            let f = if specs.len() == 1 {
                0
            } else {
                rng.random_range(0..specs.len())
            };
            let pool = self.config.pool;
            let index = if pool == 0 {
                rng.random::<u64>() >> 16
            } else {
                rng.random_range(0..pool)
            };
            if pool > 0 {
                if let Some(ep) = self.cache.get(&(f, index)) {
                    return Ok(ep.clone());
                }
            }
            let ep = generate(&specs[f], Split::Train, self.config.seed, index)?;
            if pool > 0 {
                self.cache.insert((f, index), ep.clone());
            }
            return Ok(ep);
        }
        let i = rng.random_range(0..self.files.len());
        let map = self.files[i].0.clone();
        let (start, goal, optimal_length) =
            draw_pair(&map, self.config.min_distance, rng, PAIR_TRIES)?;
        Ok(EpisodeSpec {
            map,
            start,
            goal,
            optimal_length,
        })
    }

    fn build_eval_set(&self) -> Result<Vec<EpisodeSpec>, WorldsError> {
        let n = self.config.eval_episodes as usize;
        if let MapSource::Families(specs) = &self.config.source {
            // The tables in turn; a table listed again (to draw its family more often)
            // takes the next maps of the same spec, not the same ones again: its j-th
            // copy of c uses indices j, j + c, j + 2c, ...
            let copies = |j: usize| specs.iter().filter(|s| **s == specs[j]).count();
            let rank = |j: usize| specs[..j].iter().filter(|s| **s == specs[j]).count();
            return (0..n)
                .map(|i| {
                    let j = i % specs.len();
                    let index = (i / specs.len()) * copies(j) + rank(j);
                    generate(&specs[j], Split::Validation, self.config.seed, index as u64)
                })
                .collect();
        }
        Ok(self
            .files
            .iter()
            .take(n)
            .map(|(map, optimal)| EpisodeSpec {
                map: map.clone(),
                start: map.start(),
                goal: map.goal(),
                optimal_length: *optimal,
            })
            .collect())
    }

    /// One goal tolerance for all maps (the relabelled reward has one).
    fn check_uniform(&self) -> Result<(), WorldsError> {
        // Generated maps: each family spec's tolerance; map files: each file's.
        let tolerances: Vec<(String, f64)> = match &self.config.source {
            MapSource::Families(specs) => specs
                .iter()
                .map(|s| (format!("of family {}", s.family.name()), s.goal_tolerance))
                .collect(),
            _ => self
                .files
                .iter()
                .map(|(m, _)| (m.name().to_string(), m.goal_tolerance()))
                .collect(),
        };
        if let Some((first, t0)) = tolerances.first() {
            if let Some((other, t)) = tolerances.iter().find(|(_, t)| t != t0) {
                return Err(WorldsError::Mixed(format!(
                    "maps {first} and {other} have goal tolerances {t0} and {t}: a run over \
                     many maps needs one (its relabelled reward has one)"
                )));
            }
        }
        Ok(())
    }

    /// Whether every map of the distribution has the same size (the position observations
    /// scale by it, so they need one size; the `ego` one does not).
    pub fn one_size(&self) -> Option<(f64, f64)> {
        let sizes: Vec<(f64, f64)> = match &self.config.source {
            MapSource::Families(specs) => specs.iter().map(|s| (s.width, s.height)).collect(),
            _ => self
                .files
                .iter()
                .map(|(m, _)| (m.width(), m.height()))
                .collect(),
        };
        let first = *sizes.first()?;
        sizes.iter().all(|s| *s == first).then_some(first)
    }
}

fn generate(
    spec: &FamilySpec,
    split: Split,
    seed: u64,
    index: u64,
) -> Result<EpisodeSpec, WorldsError> {
    let g = spec.generate(split, seed, index)?;
    let (start, goal) = (g.map.start(), g.map.goal());
    Ok(EpisodeSpec {
        map: Arc::new(g.map),
        start,
        goal,
        optimal_length: g.optimal_length,
    })
}

/// A `[maps]` field error named from `maps.` down.
fn prefixed(e: rlpath_core::FieldError) -> rlpath_core::FieldError {
    if e.field.starts_with("maps.") {
        e
    } else {
        rlpath_core::FieldError::new(format!("maps.{}", e.field), e.reason)
    }
}
