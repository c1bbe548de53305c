//! rlpath-worlds' integration tests, one binary: generated maps are valid, reachable and
//! reproducible, splits are disjoint, each family has its shape, bad specs are named.

mod common;
mod determinism;
mod distribution;
mod errors;
mod families;
mod movers;
mod validity;
