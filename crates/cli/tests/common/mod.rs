//! Helpers shared by the CLI integration tests that train.

#![allow(dead_code)] // each test binary uses its own subset

use std::path::{Path, PathBuf};

use assert_cmd::Command;

/// The repository's root.
pub fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// The 10 x 10 obstacle-free test map.
pub fn open_map() -> PathBuf {
    root().join("tests/maps/open10.toml")
}

/// The `rlpath` binary.
pub fn rlpath() -> Command {
    Command::cargo_bin("rlpath").expect("binary built")
}

/// `--set` pairs for a run that takes a fraction of a second: tiny networks, early updates.
pub const TINY: [&str; 14] = [
    "--set",
    "train.minimal_episodes=2",
    "--set",
    "train.n_train=4",
    "--set",
    "train.batch_size=16",
    "--set",
    "sac.hidden=[16, 16]",
    "--set",
    "td3.hidden=[16, 16]",
    "--set",
    "env.max_steps=20",
    "--set",
    "train.eval_every=3",
];
