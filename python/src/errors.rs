//! The package's exceptions, all `ValueError`s (bad input), each naming what was wrong:
//! `ConfigError` (a configuration key or value), `MapError` (a map file: file, line,
//! field; an unreachable goal), `ActionError` (an action's shape, dtype or value),
//! `RunError` (a run or policy directory, a checkpoint, training itself).

use pyo3::create_exception;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

create_exception!(
    _rlpath,
    RlpathError,
    PyValueError,
    "Base of rlpath's errors (a ValueError)."
);
create_exception!(
    _rlpath,
    ConfigError,
    RlpathError,
    "A configuration key or value is wrong (the key is named)."
);
create_exception!(
    _rlpath,
    MapError,
    RlpathError,
    "A map file is unusable (file, line and field named), or its goal is unreachable."
);
create_exception!(
    _rlpath,
    ActionError,
    RlpathError,
    "An action of the wrong shape, dtype or value, or a step after the episode ended."
);
create_exception!(
    _rlpath,
    RunError,
    RlpathError,
    "A run or policy directory, its checkpoint, or a training run failed."
);

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("RlpathError", py.get_type::<RlpathError>())?;
    m.add("ConfigError", py.get_type::<ConfigError>())?;
    m.add("MapError", py.get_type::<MapError>())?;
    m.add("ActionError", py.get_type::<ActionError>())?;
    m.add("RunError", py.get_type::<RunError>())?;
    Ok(())
}

pub fn config(e: impl std::fmt::Display) -> PyErr {
    ConfigError::new_err(e.to_string())
}

pub fn map(e: impl std::fmt::Display) -> PyErr {
    MapError::new_err(e.to_string())
}

pub fn action(e: impl std::fmt::Display) -> PyErr {
    ActionError::new_err(e.to_string())
}

pub fn run(e: impl std::fmt::Display) -> PyErr {
    RunError::new_err(e.to_string())
}

/// An [`ExperimentError`](rlpath_experiment::ExperimentError) as the exception of its kind.
pub fn experiment(e: rlpath_experiment::ExperimentError) -> PyErr {
    use rlpath_experiment::ExperimentError as E;
    match &e {
        E::Config(_) | E::Usage(_) => config(&e),
        E::Map(_) => map(&e),
        E::Train(rlpath_train::TrainError::Config(_)) => config(&e),
        E::Train(rlpath_train::TrainError::Map(_)) => map(&e),
        _ => run(&e),
    }
}

/// A worlds error (a `[maps]` section, a map file of a distribution).
pub fn worlds(e: rlpath_worlds::WorldsError) -> PyErr {
    match &e {
        rlpath_worlds::WorldsError::Invalid(_)
        | rlpath_worlds::WorldsError::InvalidAt { .. }
        | rlpath_worlds::WorldsError::Parse { .. } => config(&e),
        _ => map(&e),
    }
}
