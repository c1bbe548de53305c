//! `rlpath._rlpath`: the native half of the `rlpath` Python package.
//!
//! - [`world::World`]: one PathWorld episode at a time (what `rlpath.PathWorldEnv`, the
//!   gymnasium environment, steps), from a map file or a `[maps]` family;
//! - [`vec::VecWorld`]: many instances stepped in one call, auto-reset in the same step
//!   (what `rlpath.PathWorldVecEnv` and the Stable-Baselines3 adapter step);
//! - [`policy::Policy`]: a trained run's (or the bundled navigator's) actor on batches;
//! - [`train::train`]: rlpath's trainer with the interpreter released, a Python callback
//!   on every record.
//!
//! Every input error is a Python exception naming the argument, file or key
//! ([`errors`]); nothing here panics on input.

use pyo3::prelude::*;

mod convert;
mod errors;
mod policy;
mod setup;
mod train;
mod vec;
mod world;

/// The native module. The Python package (`python/rlpath/`) wraps it.
#[pymodule]
fn _rlpath(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    errors::register(m)?;
    m.add_class::<world::World>()?;
    m.add_class::<vec::VecWorld>()?;
    m.add_class::<policy::Policy>()?;
    m.add_function(wrap_pyfunction!(train::train, m)?)?;
    m.add_function(wrap_pyfunction!(setup::resolve_config, m)?)?;
    m.add_function(wrap_pyfunction!(setup::env_sets, m)?)?;
    Ok(())
}
