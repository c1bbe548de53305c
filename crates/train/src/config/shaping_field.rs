//! How `train.shaping` is written: `"none"` (no shaping, the paper's task) or a table
//! (`{ potential = "geodesic", weight = 1.0 }`, [`Shaping`]).
//!
//! Off is written out as `"none"` rather than left out, because an absent key means
//! rlpath's default (which shapes) in a `--config` file: a run's `config.toml` then reruns
//! it exactly when given as `--config`. Runs written before the default changed have no
//! key for off; [`RunConfig::from_toml`](super::RunConfig::from_toml) reads them so, and
//! [`RunConfig::hash`](super::RunConfig::hash) leaves the `"none"` out, so their hashes
//! (what `--resume` and `compare` check run files against) are unchanged.

use std::fmt;

use serde::de::{self, MapAccess, Visitor};
use serde::{Deserialize, Deserializer, Serialize, Serializer};

use rlpath_worlds::Shaping;

/// The word for no shaping.
pub const OFF: &str = "none";

pub fn serialize<S: Serializer>(value: &Option<Shaping>, s: S) -> Result<S::Ok, S::Error> {
    match value {
        None => s.serialize_str(OFF),
        Some(shaping) => shaping.serialize(s),
    }
}

pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Option<Shaping>, D::Error> {
    struct Field;
    impl<'de> Visitor<'de> for Field {
        type Value = Option<Shaping>;

        fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
            write!(
                f,
                "\"{OFF}\" or a table such as {{ potential = \"geodesic\", weight = 1.0 }}"
            )
        }

        fn visit_str<E: de::Error>(self, v: &str) -> Result<Self::Value, E> {
            if v == OFF {
                Ok(None)
            } else {
                Err(E::invalid_value(de::Unexpected::Str(v), &self))
            }
        }

        fn visit_map<A: MapAccess<'de>>(self, map: A) -> Result<Self::Value, A::Error> {
            Shaping::deserialize(de::value::MapAccessDeserializer::new(map)).map(Some)
        }
    }
    d.deserialize_any(Field)
}
