//! rlpath-replay's integration tests, one binary (one link) for all of them.

mod common;
mod her_env;
mod her_movers;
mod her_nstep;
mod her_priority;
mod her_props;
mod her_sampling;
mod her_shaping;
mod her_symmetry;
mod replay_ring;
