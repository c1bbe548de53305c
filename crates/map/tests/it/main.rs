//! rlpath-map's integration tests, one binary (one link) for all of them.

#[path = "../../../../tests/fuzz/harness.rs"]
mod harness;

mod fuzz_movingai;
mod movers;
mod movingai;
mod segment_batch;
