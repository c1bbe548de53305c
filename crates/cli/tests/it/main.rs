//! The command line's integration tests, one binary (one link) for all of them: each runs
//! the `rlpath` binary as a user would.

mod architecture;
mod cli;
mod common;
mod compare_cli;
mod gen_maps_cli;
mod interrupt_cli;
mod movingai_cli;
mod navigator_cli;
mod reliability_cli;
mod train_cli;
