//! rlpath-planners' integration tests, one binary (one link) for all of them.

#[path = "../../../../tests/fuzz/harness.rs"]
mod harness;

mod bad_maps;
mod fuzz_map;
mod movingai;
mod proptest_planners;
mod proptest_visibility;
mod shortcut;
