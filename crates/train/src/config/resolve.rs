//! Reading a configuration: a file's text, then the defaults < file < `--set` resolution
//! with the algorithm taken from `--algo`, `--set algo=...` or the file.

use std::path::Path;

use super::error::{key_line, line_of, ConfigError};
use super::overrides::set_key;
use super::RunConfig;
use crate::algo::Algo;

/// What a file's text says about the algorithm, and the text read as a configuration
/// (with [`Parsed`]'s facts about it).
fn parse(src: &str, origin: Option<&Path>) -> Result<(RunConfig, Parsed), ConfigError> {
    let located = |e: toml::de::Error| ConfigError {
        file: origin.map(Path::to_path_buf),
        line: e.span().map(|s| line_of(src, s.start)),
        key: None,
        set: None,
        message: e.message().trim().replace('\n', "; "),
    };
    let table: toml::Table = toml::from_str(src).map_err(located)?;
    // Read from the text itself (not from `table`), so that schema errors keep their line;
    // `algo` defaults to a placeholder there, and whether the file gave one is returned.
    let config = toml::from_str(src).map_err(located)?;
    let shaping = table
        .get("train")
        .and_then(toml::Value::as_table)
        .is_some_and(|t| t.contains_key("shaping"));
    Ok((
        config,
        Parsed {
            algo: table.contains_key("algo"),
            shaping,
        },
    ))
}

/// Which keys a configuration's text gives.
struct Parsed {
    /// `algo`.
    algo: bool,
    /// `train.shaping`.
    shaping: bool,
}

impl RunConfig {
    /// Parses a run's configuration file (`config.toml`, which always names its algorithm;
    /// `origin` names the file in errors). Such a file without `train.shaping` was written
    /// before shaping became rlpath's default, when an absent key meant none: it reads so.
    pub fn from_toml(src: &str, origin: Option<&Path>) -> Result<Self, ConfigError> {
        let (mut config, given) = parse(src, origin)?;
        if !given.shaping {
            config.train.shaping = None;
        }
        if given.algo {
            Ok(config)
        } else {
            Err(ConfigError {
                file: origin.map(Path::to_path_buf),
                ..ConfigError::invalid("algo", "missing: the configuration names no algorithm")
            })
        }
    }

    /// Defaults, overridden by `file`, overridden by `sets` (`key=value`, the value in TOML
    /// syntax, or a bare string), then validated. The algorithm is `algo` (`--algo`) when
    /// given, else the last `--set algo=...`, else the file's `algo`; with none of them it
    /// is an error.
    ///
    /// A value that fails validation is traced to where it was given: the last `--set` of
    /// its key (or of its section), else the file, with the key's line when it is there.
    pub fn resolve(
        algo: Option<Algo>,
        file: Option<&Path>,
        sets: &[String],
    ) -> Result<Self, ConfigError> {
        let (config, src, file_algo) = match file {
            None => (RunConfig::new(algo.unwrap_or(Algo::HerSac)), None, false),
            Some(path) => {
                let src = std::fs::read_to_string(path).map_err(|e| ConfigError {
                    file: Some(path.to_path_buf()),
                    line: None,
                    key: None,
                    set: None,
                    message: format!("cannot read the config file: {e}"),
                })?;
                let (config, given) = parse(&src, Some(path))?;
                (config, Some(src), given.algo)
            }
        };
        let set_algo = sets.iter().any(|s| set_key(s) == Some("algo"));
        if algo.is_none() && !set_algo && !file_algo {
            return Err(ConfigError {
                file: None,
                line: None,
                key: None,
                set: None,
                message: "no algorithm: give --algo (or `algo` in the --config file)".into(),
            });
        }
        let mut config = config.with_sets(sets)?;
        if let Some(a) = algo {
            config.algo = a;
        }
        config.validate().map_err(|mut e| {
            let Some(key) = e.key.clone() else { return e };
            let related = |other: &str| {
                other == key
                    || key.starts_with(&format!("{other}."))
                    || other.starts_with(&format!("{key}."))
            };
            let from_set = sets
                .iter()
                .rev()
                .find(|set| set_key(set).is_some_and(related));
            if let Some(set) = from_set {
                e.set = Some(set.clone());
            } else if let (Some(path), Some(src)) = (file, &src) {
                e.file = Some(path.to_path_buf());
                e.line = key_line(src, &key);
            }
            e
        })?;
        Ok(config)
    }
}
