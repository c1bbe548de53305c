//! rlpath-core: the small pieces every rlpath layer may use, so that no layer has to reach
//! into another for them.
//!
//! - [`write_atomic`] / [`write_atomic_with`]: temp file, `fsync`, rename, for every result
//!   file rlpath writes; [`is_atomic_temp`] names what a killed writer left behind.
//! - [`hash`]: the run-file hash, 64-bit FNV-1a ([`Fnv1a`], [`fnv1a64`], [`HashingWriter`]).
//! - [`Tensor`] / [`TensorMap`]: named tensors (name, shape, row-major `f32` values), what
//!   agents save and load; [`first_non_finite`].
//! - [`Batch`]: the minibatch replay buffers fill and agents learn from; [`BatchError`].
//! - [`FieldError`]: the error of every configuration section's `validate`.
//! - [`exact`]: fixed-length arrays read from files with exactly their length;
//!   [`line_of`]: the line of a byte offset, for errors.

pub mod atomic;
pub mod batch;
pub mod exact;
pub mod field;
pub mod hash;
pub mod tensor;
pub mod text;

pub use atomic::{is_atomic_temp, write_atomic, write_atomic_with};
pub use batch::{Batch, BatchError};
pub use field::FieldError;
pub use hash::{fnv1a64, fnv1a64_hex, Fnv1a, HashingWriter};
pub use tensor::{first_non_finite, Tensor, TensorMap};
pub use text::line_of;
