//! rlpath-report's integration tests, one binary (one link) for all of them.

mod benchmark;
mod render;
