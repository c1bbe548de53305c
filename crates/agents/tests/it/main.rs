//! rlpath-agents' integration tests, one binary (one link) for all of them.

mod act_noise;
mod nn_alloc;
mod policy_average;
mod threads;
