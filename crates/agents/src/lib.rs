//! rlpath-agents: the learners.
//!
//! - [`nn`]: hand-written dense networks over `gemm` ([`nn::Mlp`], [`nn::Adam`],
//!   [`nn::polyak`]), finite-difference checked.
//! - [`Sac`] with [`SacForm::Paper`] (value network, the HER-SAC paper's equations) and
//!   [`SacForm::Modern`] (twin target critics); [`Td3`], with DDPG as [`Td3Config::ddpg`].
//! - [`Agent`]: the interface the trainer drives; [`UpdateStats`], [`AgentError`].
//! - [`Discount`]: `gamma`, a number or `"auto"` (a horizon that follows the map).
//! - [`noise`]: coloured (temporally correlated) exploration noise, [`noise::ColoredNoise`].
//! - [`squash`]: the tanh-squashed Gaussian head; [`Critics`]: one or two Q networks;
//!   [`losses`]: the losses and the Bellman target.
//! - [`tensors`]: how networks and optimiser states become named
//!   [`Tensor`](rlpath_core::Tensor)s (PyTorch's names) and come back from a
//!   [`TensorMap`](rlpath_core::TensorMap).
//!
//! Agents know nothing of maps, environments, replay buffers or files: they learn from a
//! [`Batch`](rlpath_core::Batch) and hand out tensors.

// Numeric loops index several same-length buffers in lockstep; iterator chains over five
// zipped slices would read worse.
#![allow(clippy::needless_range_loop)]

pub mod agent;
pub mod critics;
pub mod discount;
mod helper;
pub mod losses;
pub mod net;
pub mod nn;
pub mod noise;
pub mod sac;
mod sac_config;
pub mod squash;
pub mod td3;
pub mod tensors;

pub use agent::{Agent, AgentError, AgentRng, UpdateStats};
pub use critics::Critics;
pub use discount::Discount;
pub use sac::{EntropyAnneal, Sac, SacConfig, SacForm};
pub use td3::{Td3, Td3Config};
