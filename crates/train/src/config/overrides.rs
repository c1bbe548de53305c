//! The TOML override engine behind `--set section.key=value`: each override is a dotted
//! key and a value in TOML syntax (or a bare string), set into the configuration's TOML
//! document; the document is then read back as a [`RunConfig`].

use super::error::ConfigError;
use super::RunConfig;

/// Sets the dotted `key` in a TOML document, making sections as needed.
fn insert(doc: &mut toml::Value, key: &str, value: toml::Value) -> Result<(), ConfigError> {
    let parts: Vec<&str> = key.split('.').collect();
    if parts.iter().any(|p| p.is_empty()) {
        return Err(ConfigError::invalid(key, "empty key part"));
    }
    let mut node = doc;
    for (i, part) in parts.iter().enumerate() {
        let Some(table) = node.as_table_mut() else {
            return Err(ConfigError::invalid(
                key,
                format!("`{}` is not a section", parts[..i].join(".")),
            ));
        };
        if i + 1 == parts.len() {
            // A new `kind` of a tagged section (`observation.kind`) starts the section
            // afresh: the old kind's fields (`frequencies`, `rays`) do not belong to it.
            if *part == "kind" && table.get("kind").is_some_and(|k| *k != value) {
                table.clear();
            }
            table.insert((*part).to_string(), value);
            return Ok(());
        }
        node = table
            .entry((*part).to_string())
            .or_insert_with(|| toml::Value::Table(toml::Table::new()));
    }
    Ok(())
}

/// The key of a `key=value` override, if it has the form.
pub(crate) fn set_key(set: &str) -> Option<&str> {
    set.split_once('=').map(|(k, _)| k.trim())
}

impl RunConfig {
    /// Applies one `key=value` override.
    pub fn with_set(&self, set: &str) -> Result<Self, ConfigError> {
        self.with_sets(&[set.to_string()])
    }

    /// Applies `key=value` overrides in order. They are checked together, so that keys
    /// that only make sense as a group (`observation.kind=range_sensors` then
    /// `observation.rays=8`) can be given one by one; an error names the first override
    /// after which the configuration stayed invalid.
    pub fn with_sets(&self, sets: &[String]) -> Result<Self, ConfigError> {
        let mut doc =
            toml::Value::try_from(self).map_err(|e| ConfigError::invalid("", e.to_string()))?;
        let mut first_bad: Option<(String, String, toml::de::Error)> = None;
        for set in sets {
            let Some((key, raw)) = set.split_once('=') else {
                return Err(ConfigError::invalid(
                    set,
                    "expected `key=value`, e.g. `train.batch_size=128`",
                ));
            };
            let (key, raw) = (key.trim(), raw.trim());
            let value = toml::from_str::<toml::Table>(&format!("v = {raw}"))
                .ok()
                .and_then(|mut t| t.remove("v"))
                .unwrap_or_else(|| toml::Value::String(raw.to_string()));
            insert(&mut doc, key, value)?;
            match doc.clone().try_into::<RunConfig>() {
                Ok(_) => first_bad = None,
                Err(e) => {
                    if first_bad.is_none() {
                        first_bad = Some((key.to_string(), raw.to_string(), e));
                    }
                }
            }
        }
        match first_bad {
            None => doc
                .try_into()
                .map_err(|e: toml::de::Error| ConfigError::invalid("", e.message())),
            Some((key, raw, e)) => {
                let msg = e.message().trim().replace('\n', "; ");
                let msg = if msg.starts_with("unknown field") {
                    format!("unknown config key: {msg}")
                } else {
                    format!("bad value `{raw}`: {msg}")
                };
                Err(ConfigError::invalid(&key, msg))
            }
        }
    }
}
