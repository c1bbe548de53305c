//! Helpers shared by the CLI integration tests that train.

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

/// The built `rlpath` binary, for tests that spawn it and signal it.
pub fn binary() -> PathBuf {
    assert_cmd::cargo::cargo_bin("rlpath")
}

/// Polls `cond` every 5 ms for up to a minute.
pub fn wait_for(what: &str, mut cond: impl FnMut() -> bool) {
    let t0 = std::time::Instant::now();
    while !cond() {
        assert!(
            t0.elapsed() < std::time::Duration::from_secs(60),
            "timed out waiting for {what}"
        );
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
}
