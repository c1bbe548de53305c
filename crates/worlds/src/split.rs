//! [`Split`] and the random stream of one map: disjoint by construction between splits.
//!
//! Map `index` of split `split` under seed `seed` is drawn from one ChaCha8 generator:
//!
//! - key (32 bytes): `seed` (8 bytes, little-endian), the 64-bit FNV-1a hash of the
//!   family's name (8 bytes, little-endian), then the 16 bytes `rlpath-worlds-v1`;
//! - stream: `index * 3 + split.offset()` with train 0, test 1, validation 2.
//!
//! Two different (split, index) give two different stream ids, so under one seed no two
//! maps, and in particular no train and test map, ever draw from the same stream; the
//! same (family, split, seed, index) always draws the same numbers (no clock, no hash
//! map iteration order).

use std::fmt;
use std::str::FromStr;

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use crate::error::WorldsError;
use crate::spec::Family;

/// Streams per map index: one per split.
pub const STREAMS_PER_INDEX: u64 = 3;
/// The largest map index (its stream ids still fit in 64 bits).
pub const MAX_INDEX: u64 = (u64::MAX - (STREAMS_PER_INDEX - 1)) / STREAMS_PER_INDEX;

/// Which of the disjoint sets of maps a map belongs to.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Split {
    /// Maps to train on.
    Train,
    /// Held-out maps for the final evaluation.
    Test,
    /// Held-out maps for evaluations during training (model selection).
    Validation,
}

impl Split {
    pub const ALL: [Split; 3] = [Split::Train, Split::Test, Split::Validation];

    /// The name used in map names and on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Split::Train => "train",
            Split::Test => "test",
            Split::Validation => "validation",
        }
    }

    /// This split's stream offset: train 0, test 1, validation 2.
    pub fn offset(self) -> u64 {
        match self {
            Split::Train => 0,
            Split::Test => 1,
            Split::Validation => 2,
        }
    }
}

impl fmt::Display for Split {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Split {
    type Err = WorldsError;

    fn from_str(s: &str) -> Result<Self, WorldsError> {
        Split::ALL
            .into_iter()
            .find(|x| x.name() == s.trim())
            .ok_or_else(|| WorldsError::UnknownName {
                what: "split",
                found: s.to_string(),
                expected: "train, test, validation",
            })
    }
}

/// The stream id of map `index` of `split`: `index * 3 + split.offset()`.
///
/// # Errors
/// [`WorldsError::IndexTooLarge`] beyond [`MAX_INDEX`].
pub fn stream_id(split: Split, index: u64) -> Result<u64, WorldsError> {
    if index > MAX_INDEX {
        return Err(WorldsError::IndexTooLarge {
            index,
            max: MAX_INDEX,
        });
    }
    Ok(index * STREAMS_PER_INDEX + split.offset())
}

/// The generator map `index` of `split` of `family` under `seed` is drawn from.
///
/// # Errors
/// [`WorldsError::IndexTooLarge`] beyond [`MAX_INDEX`].
pub fn map_rng(
    family: Family,
    split: Split,
    seed: u64,
    index: u64,
) -> Result<ChaCha8Rng, WorldsError> {
    let stream = stream_id(split, index)?;
    let mut key = [0u8; 32];
    key[..8].copy_from_slice(&seed.to_le_bytes());
    key[8..16].copy_from_slice(&rlpath_core::fnv1a64(family.name().as_bytes()).to_le_bytes());
    key[16..].copy_from_slice(b"rlpath-worlds-v1");
    let mut rng = ChaCha8Rng::from_seed(key);
    rng.set_stream(stream);
    Ok(rng)
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::Rng;
    use std::collections::BTreeSet;

    #[test]
    fn stream_ids_never_repeat_across_splits_and_indices() {
        let mut seen = BTreeSet::new();
        for index in 0..2000 {
            for split in Split::ALL {
                assert!(seen.insert(stream_id(split, index).unwrap()));
            }
        }
        assert!(stream_id(Split::Validation, MAX_INDEX).is_ok());
        assert!(matches!(
            stream_id(Split::Train, MAX_INDEX + 1),
            Err(WorldsError::IndexTooLarge { .. })
        ));
    }

    #[test]
    fn generators_are_reproducible_and_differ_by_split_seed_and_family() {
        let draw = |f, s, seed, i| -> Vec<u64> {
            let mut r = map_rng(f, s, seed, i).unwrap();
            (0..4).map(|_| r.random()).collect()
        };
        let a = draw(Family::Rooms, Split::Train, 7, 3);
        assert_eq!(a, draw(Family::Rooms, Split::Train, 7, 3));
        assert_ne!(a, draw(Family::Rooms, Split::Test, 7, 3));
        assert_ne!(a, draw(Family::Rooms, Split::Train, 8, 3));
        assert_ne!(a, draw(Family::Maze, Split::Train, 7, 3));
        assert_ne!(a, draw(Family::Rooms, Split::Train, 7, 4));
    }

    #[test]
    fn split_names_parse() {
        for s in Split::ALL {
            assert_eq!(s.name().parse::<Split>().unwrap(), s);
        }
        assert!("dev".parse::<Split>().is_err());
    }
}
