//! rlpath-env's integration tests, one binary (one link) for all of them.

mod movers;
mod proptest_env;
mod visits;
