//! [`MapsConfig`]: the `[maps]` section of a run's configuration, which trains over many
//! maps instead of one.
//!
//! ```toml
//! [maps]                 # one family, its parameters beside it (docs/FAMILIES.md)
//! family = "rooms"
//! width = 30.0
//! pool = 0               # 0: a new map every episode; N: maps 0..N of the train split
//! seed = 0               # the maps' seed (the run's own seed draws the episodes)
//! eval_episodes = 40     # the fixed episodes every evaluation runs
//! ```
//!
//! or several families, drawn with equal probability:
//!
//! ```toml
//! [maps]
//! eval_episodes = 50
//! [[maps.mix]]
//! family = "sparse"
//! [[maps.mix]]
//! family = "maze"
//! width = 30.0
//! ```
//!
//! or map files: `files = ["a.toml", "b.map"]`, or every map file of a directory,
//! `dir = "maps/train"` (paths relative to the working directory), each episode on a map
//! drawn from them with a random start/goal pair at least `min_distance` apart.
//!
//! With any source, `local_fraction = F` (0 by default) makes that fraction of the
//! training episodes *local*: the drawn map with a start anywhere free and a goal in its
//! line of sight at most `local_range` away (3 by default), the goals a policy gets as
//! the local controller under `--subgoals astar`. Evaluations are never local.

use std::path::PathBuf;

use serde::{Deserialize, Serialize};

use rlpath_core::FieldError;

use crate::FamilySpec;

/// The keys of `[maps]` besides a family's own parameters.
const OWN_KEYS: [&str; 10] = [
    "family",
    "mix",
    "files",
    "dir",
    "pool",
    "seed",
    "eval_episodes",
    "min_distance",
    "local_fraction",
    "local_range",
];

/// Where the maps of a run come from.
#[derive(Clone, Debug, PartialEq)]
pub enum MapSource {
    /// Generated maps of these families (one, or a mix drawn with equal probability).
    Families(Vec<FamilySpec>),
    /// These map files (TOML or MovingAI `.map`).
    Files(Vec<PathBuf>),
    /// Every map file (`*.toml`, `*.map`) of this directory, in name order.
    Dir(PathBuf),
}

/// The `[maps]` section. See the [module docs](self).
#[derive(Clone, Debug, PartialEq)]
pub struct MapsConfig {
    pub source: MapSource,
    /// Generated maps: 0 draws a new map for every episode; N draws among maps 0..N of the
    /// train split (a finite training set).
    pub pool: u64,
    /// The seed the maps are generated from (train maps and evaluation maps alike).
    pub seed: u64,
    /// Evaluation episodes: the first `eval_episodes` maps of the validation split (for
    /// families; the families taking turns), or the files' own start and goal (each file
    /// once, up to this many).
    pub eval_episodes: u32,
    /// Map files: the least start-goal distance of the pairs drawn on them (a family's
    /// own `min_distance` is one of its parameters).
    pub min_distance: f64,
    /// The fraction of training episodes that are local (a goal in sight at most
    /// `local_range` from the start); 0 for none.
    pub local_fraction: f64,
    /// How far a local episode's goal may be, in world units.
    pub local_range: f64,
}

impl MapsConfig {
    /// Evaluation episodes by default.
    pub const DEFAULT_EVAL_EPISODES: u32 = 20;
    /// The least start-goal distance on map files by default.
    pub const DEFAULT_MIN_DISTANCE: f64 = 2.0;
    /// How far a local episode's goal may be by default (the subgoals' lookahead).
    pub const DEFAULT_LOCAL_RANGE: f64 = 3.0;

    /// Training on maps of `family`'s defaults.
    pub fn family(spec: FamilySpec) -> Self {
        Self {
            source: MapSource::Families(vec![spec]),
            pool: 0,
            seed: 0,
            eval_episodes: Self::DEFAULT_EVAL_EPISODES,
            min_distance: Self::DEFAULT_MIN_DISTANCE,
            local_fraction: 0.0,
            local_range: Self::DEFAULT_LOCAL_RANGE,
        }
    }

    /// Checks every field (a family's own with its `validate`); keys are named from
    /// `maps.` down.
    pub fn validate(&self) -> Result<(), FieldError> {
        match &self.source {
            MapSource::Families(specs) => {
                if specs.is_empty() {
                    return Err(FieldError::new("mix", "must name at least one family"));
                }
                for (i, s) in specs.iter().enumerate() {
                    s.validate().map_err(|e| {
                        if specs.len() == 1 {
                            e
                        } else {
                            FieldError::new(
                                format!("mix[{i}].{}", e.field.trim_start_matches("maps.")),
                                e.reason.clone(),
                            )
                        }
                    })?;
                }
            }
            MapSource::Files(files) if files.is_empty() => {
                return Err(FieldError::new("files", "must name at least one map file"));
            }
            _ => {}
        }
        if self.eval_episodes == 0 || self.eval_episodes > 100_000 {
            return Err(FieldError::new(
                "eval_episodes",
                format!("must be in 1..=100000, found {}", self.eval_episodes),
            ));
        }
        if !(self.min_distance.is_finite() && self.min_distance >= 0.0) {
            return Err(FieldError::new(
                "min_distance",
                format!(
                    "must be a non-negative number of world units, found {}",
                    self.min_distance
                ),
            ));
        }
        if !(0.0..=1.0).contains(&self.local_fraction) {
            return Err(FieldError::new(
                "local_fraction",
                format!("must be between 0 and 1, found {}", self.local_fraction),
            ));
        }
        if !(self.local_range.is_finite() && self.local_range > 0.0) {
            return Err(FieldError::new(
                "local_range",
                format!(
                    "must be a positive number of world units, found {}",
                    self.local_range
                ),
            ));
        }
        Ok(())
    }
}

fn spec_table(spec: &FamilySpec) -> Result<toml::Table, String> {
    match toml::Value::try_from(spec).map_err(|e| e.to_string())? {
        toml::Value::Table(t) => Ok(t),
        _ => Err("a family spec is not a table".into()),
    }
}

fn spec_from(table: toml::Table, key: &str) -> Result<FamilySpec, String> {
    FamilySpec::deserialize(toml::Value::Table(table))
        .map_err(|e| format!("{key}: {}", e.to_string().trim().replace('\n', "; ")))
}

impl Serialize for MapsConfig {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        use serde::ser::Error;
        let mut t = toml::Table::new();
        match &self.source {
            MapSource::Families(specs) if specs.len() == 1 => {
                t = spec_table(&specs[0]).map_err(S::Error::custom)?;
            }
            MapSource::Families(specs) => {
                let mix = specs
                    .iter()
                    .map(|s| spec_table(s).map(toml::Value::Table))
                    .collect::<Result<Vec<_>, _>>()
                    .map_err(S::Error::custom)?;
                t.insert("mix".into(), toml::Value::Array(mix));
            }
            MapSource::Files(files) => {
                let v = files
                    .iter()
                    .map(|p| toml::Value::String(p.display().to_string()))
                    .collect();
                t.insert("files".into(), toml::Value::Array(v));
            }
            MapSource::Dir(d) => {
                t.insert("dir".into(), toml::Value::String(d.display().to_string()));
            }
        }
        let int = |v: u64| toml::Value::Integer(i64::try_from(v).unwrap_or(i64::MAX));
        t.insert("pool".into(), int(self.pool));
        t.insert("seed".into(), int(self.seed));
        t.insert("eval_episodes".into(), int(u64::from(self.eval_episodes)));
        if !matches!(self.source, MapSource::Families(_)) {
            t.insert("min_distance".into(), toml::Value::Float(self.min_distance));
        }
        // Only when used, so that runs without local episodes keep their config hash.
        if self.local_fraction > 0.0 {
            t.insert(
                "local_fraction".into(),
                toml::Value::Float(self.local_fraction),
            );
            t.insert("local_range".into(), toml::Value::Float(self.local_range));
        }
        t.serialize(s)
    }
}

impl<'de> Deserialize<'de> for MapsConfig {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        use serde::de::Error;
        let mut t = toml::Table::deserialize(d)?;
        let take_u64 = |t: &mut toml::Table, key: &str, default: u64| -> Result<u64, D::Error> {
            match t.remove(key) {
                None => Ok(default),
                Some(toml::Value::Integer(v)) if v >= 0 => Ok(v as u64),
                Some(v) => Err(D::Error::custom(format!(
                    "maps.{key}: expected a non-negative integer, found {v}"
                ))),
            }
        };
        let pool = take_u64(&mut t, "pool", 0)?;
        let seed = take_u64(&mut t, "seed", 0)?;
        let eval = take_u64(
            &mut t,
            "eval_episodes",
            u64::from(Self::DEFAULT_EVAL_EPISODES),
        )?;
        let take_f64 = |t: &mut toml::Table, key: &str, default: f64| -> Result<f64, D::Error> {
            match t.remove(key) {
                None => Ok(default),
                Some(toml::Value::Float(v)) => Ok(v),
                Some(toml::Value::Integer(v)) => Ok(v as f64),
                Some(v) => Err(D::Error::custom(format!(
                    "maps.{key}: expected a number, found {v}"
                ))),
            }
        };
        let local_fraction = take_f64(&mut t, "local_fraction", 0.0)?;
        let local_range = take_f64(&mut t, "local_range", Self::DEFAULT_LOCAL_RANGE)?;
        let eval_episodes = u32::try_from(eval)
            .map_err(|_| D::Error::custom(format!("maps.eval_episodes: {eval} is too many")))?;
        let given: Vec<&str> = ["family", "mix", "files", "dir"]
            .into_iter()
            .filter(|k| t.contains_key(*k))
            .collect();
        if given.len() != 1 {
            return Err(D::Error::custom(format!(
                "maps: give exactly one of `family` (with its parameters), `mix`, `files` or \
                 `dir`; found {}",
                if given.is_empty() {
                    "none".to_string()
                } else {
                    given.join(", ")
                }
            )));
        }
        let source = match given[0] {
            "family" => (
                MapSource::Families(vec![spec_from(t, "maps").map_err(D::Error::custom)?]),
                Self::DEFAULT_MIN_DISTANCE,
            ),
            "mix" => {
                let Some(toml::Value::Array(items)) = t.remove("mix") else {
                    return Err(D::Error::custom("maps.mix: expected an array of tables"));
                };
                if let Some(k) = t.keys().next() {
                    return Err(D::Error::custom(format!(
                        "maps: unknown key `{k}` beside `mix` (a family's parameters go in its \
                         [[maps.mix]] table)"
                    )));
                }
                let mut specs = Vec::with_capacity(items.len());
                for (i, item) in items.into_iter().enumerate() {
                    let toml::Value::Table(table) = item else {
                        return Err(D::Error::custom(format!("maps.mix[{i}]: expected a table")));
                    };
                    specs.push(
                        spec_from(table, &format!("maps.mix[{i}]")).map_err(D::Error::custom)?,
                    );
                }
                (MapSource::Families(specs), Self::DEFAULT_MIN_DISTANCE)
            }
            key => {
                let value = t.remove(key);
                let min_distance = take_f64(&mut t, "min_distance", Self::DEFAULT_MIN_DISTANCE)?;

                if let Some(k) = t.keys().next() {
                    let hint = if OWN_KEYS.contains(&k.as_str()) {
                        ""
                    } else {
                        " (family parameters need `family`)"
                    };
                    return Err(D::Error::custom(format!(
                        "maps: unknown key `{k}` beside `{key}`{hint}"
                    )));
                }
                let path = |v: toml::Value| match v {
                    toml::Value::String(s) => Ok(PathBuf::from(s)),
                    other => Err(D::Error::custom(format!(
                        "maps.{key}: expected a path string, found {other}"
                    ))),
                };
                let source = match (key, value) {
                    ("files", Some(toml::Value::Array(items))) => MapSource::Files(
                        items.into_iter().map(path).collect::<Result<Vec<_>, _>>()?,
                    ),
                    ("dir", Some(v)) => MapSource::Dir(path(v)?),
                    _ => {
                        return Err(D::Error::custom(format!(
                            "maps.{key}: expected {}",
                            if key == "files" {
                                "an array of paths"
                            } else {
                                "a path"
                            }
                        )))
                    }
                };
                (source, min_distance)
            }
        };
        Ok(MapsConfig {
            source: source.0,
            pool,
            seed,
            eval_episodes,
            min_distance: source.1,
            local_fraction,
            local_range,
        })
    }
}
