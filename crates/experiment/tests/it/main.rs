//! rlpath-experiment's integration tests, one binary.

mod generalist;
