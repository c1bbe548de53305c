//! rlpath-train's integration tests, one binary (one link) for all of them.

#[path = "../../../../tests/fuzz/harness.rs"]
mod harness;

mod best_policy;
mod discount;
mod entropy_anneal;
mod fuzz_checkpoint;
mod fuzz_config;
mod fuzz_state;
mod resume;
mod training;
