//! Hand-written dense networks: [`Mlp`] with explicit forward and backward passes, [`Adam`]
//! and [`polyak`] averaging.
//!
//! Everything is generic over [`Scalar`] (`f32` for training, `f64` for the
//! finite-difference gradient checks), single-threaded, and allocation-free in the hot path:
//! [`MlpWork`] holds every buffer a forward and backward pass needs. Matrix products run on
//! small hand-written AVX-512/AVX2 kernels for narrow shapes and on the `gemm` crate
//! (`Parallelism::None`) for the rest; see `kernels.rs` for which is used where and why.
//!
//! Layouts follow PyTorch: a batch is `[batch, features]` row-major, a weight `[out, in]`;
//! [`crate::tensors`] names them as `nn.Sequential` does, so a checkpoint opens there too.
//!
//! ```
//! use rlpath_agents::nn::{Activation, Adam, AdamConfig, Mlp, MlpSpec, MlpWork};
//! use rand::SeedableRng;
//!
//! let spec = MlpSpec::new([3, 16, 1], Activation::Relu, Activation::Identity);
//! let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(0);
//! let mut net: Mlp = Mlp::new(spec.clone(), &mut rng);
//! let mut work = MlpWork::new(&spec, 4);
//! let mut adam = Adam::new(AdamConfig::default(), net.num_params());
//! let mut grads = vec![0.0f32; net.num_params()];
//!
//! let x = [0.1f32, 0.2, 0.3, -0.5, 0.0, 0.5];                  // batch 2 x in 3
//! let y = net.forward(&x, 2, &mut work).to_vec();              // [2, 1]
//! let target = [1.0f32, -1.0];
//! let grad_out: Vec<f32> = y.iter().zip(&target).map(|(p, t)| p - t).collect(); // d(MSE/2)
//! grads.fill(0.0);
//! net.backward(&mut work, &grad_out, Some(&mut grads), None);
//! adam.step(net.params_mut(), &grads);
//! ```

mod adam;
mod error;
pub(crate) mod kernels;
mod layer_ops;
mod mlp;
mod polyak;
mod scalar;
mod spec;

#[cfg(test)]
mod gradcheck;

pub use adam::{Adam, AdamConfig};
pub use error::{NnError, NnErrorKind};
#[doc(hidden)]
pub use kernels::alloc_audit;
pub use mlp::{Mlp, MlpWork};
pub use polyak::polyak;
pub use scalar::Scalar;
pub use spec::{Activation, MlpSpec};
