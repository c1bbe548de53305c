//! [`ConfigError`]: a configuration that cannot be used, by key and by where the key was
//! given.

use std::path::PathBuf;

use rlpath_core::FieldError;

/// A configuration that cannot be used: a usage error (exit status 2 on the command line).
#[derive(Debug, thiserror::Error)]
#[error("{}", describe(.file, .line, .key, .set, .message))]
pub struct ConfigError {
    /// The file, when the problem is in one.
    pub file: Option<PathBuf>,
    /// The line in the file, when known.
    pub line: Option<usize>,
    /// The key (`train.batch_size`), when known.
    pub key: Option<String>,
    /// The `--set key=value` override the problem came from, when it came from one.
    pub set: Option<String>,
    pub message: String,
}

fn describe(
    file: &Option<PathBuf>,
    line: &Option<usize>,
    key: &Option<String>,
    set: &Option<String>,
    message: &str,
) -> String {
    let mut parts = Vec::new();
    if let Some(set) = set {
        parts.push(format!("--set `{set}`"));
    }
    if let Some(p) = file {
        parts.push(p.display().to_string());
    }
    if let Some(l) = line {
        parts.push(format!("line {l}"));
    }
    if let Some(k) = key {
        parts.push(format!("key `{k}`"));
    }
    if parts.is_empty() {
        format!("invalid configuration: {message}")
    } else {
        format!("{}: {message}", parts.join(", "))
    }
}

impl ConfigError {
    /// A bad value of `key`, where it was given not yet known.
    pub fn invalid(key: &str, message: impl Into<String>) -> Self {
        Self {
            file: None,
            line: None,
            key: Some(key.to_string()),
            set: None,
            message: message.into(),
        }
    }

    /// A section's field error, by the field's full key (`observation.rays`, `sac.tau`).
    pub fn field(section: &str, e: FieldError) -> Self {
        Self::invalid(&qualify(section, &e.field), e.reason)
    }
}

/// `section.field`, unless `field` already starts with the section.
fn qualify(section: &str, field: &str) -> String {
    match field.strip_prefix(section) {
        Some(rest) if rest.starts_with('.') => field.to_string(),
        _ => format!("{section}.{field}"),
    }
}

/// The line (from 1) of a TOML text where `key` (`train.batch_size`) is given: as
/// `batch_size = ...` under `[train]`, as a dotted `train.batch_size = ...`, or inside an
/// inline table (`capacity = { episodes = 0 }` for `replay.capacity.episodes`).
pub(crate) fn key_line(src: &str, key: &str) -> Option<usize> {
    let mut section = String::new();
    for (i, line) in src.lines().enumerate() {
        let line = line.split('#').next().unwrap_or("").trim();
        if let Some(header) = line.strip_prefix('[') {
            section = header.trim_end_matches(']').trim().to_string();
            continue;
        }
        let Some((lhs, _)) = line.split_once('=') else {
            continue;
        };
        let lhs: String = lhs
            .chars()
            .filter(|c| !c.is_whitespace() && *c != '"')
            .collect();
        let full = if section.is_empty() {
            lhs
        } else {
            format!("{section}.{lhs}")
        };
        if full == key || key.starts_with(&format!("{full}.")) {
            return Some(i + 1);
        }
    }
    None
}

pub(crate) use rlpath_core::line_of;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fields_are_named_in_full_once() {
        let e = ConfigError::field("observation", FieldError::new("observation.rays", "bad"));
        assert_eq!(e.key.as_deref(), Some("observation.rays"));
        let e = ConfigError::field("env", FieldError::new("max_steps", "must be at least 1"));
        assert_eq!(e.to_string(), "key `env.max_steps`: must be at least 1");
        let e = ConfigError {
            file: Some("c.toml".into()),
            line: Some(3),
            ..ConfigError::invalid("train.batch_size", "must be in 1..=65536, found 0")
        };
        assert_eq!(
            e.to_string(),
            "c.toml, line 3, key `train.batch_size`: must be in 1..=65536, found 0"
        );
    }

    #[test]
    fn key_lines_are_found_in_sections_dotted_keys_and_inline_tables() {
        let src =
            "episodes = 3\n[train]\nbatch_size = 0 # x\n[replay]\ncapacity = { episodes = 0 }\n\
                   [sac]\n\"tau\" = 2\n";
        assert_eq!(key_line(src, "episodes"), Some(1));
        assert_eq!(key_line(src, "train.batch_size"), Some(3));
        assert_eq!(key_line(src, "replay.capacity.episodes"), Some(5));
        assert_eq!(key_line(src, "sac.tau"), Some(7));
        assert_eq!(key_line(src, "sac.gamma"), None);
        assert_eq!(line_of(src, 0), 1);
        assert_eq!(line_of(src, 14), 2);
    }
}
