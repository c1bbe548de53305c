//! `train`: one run of rlpath's trainer, exactly as `rlpath train` makes it (the same run
//! directory, records, checkpoint and figures), with the interpreter released while it
//! trains; a Python callback sees every episode and evaluation record and may stop it.

use std::ops::ControlFlow;
use std::path::PathBuf;

use pyo3::prelude::*;
use pyo3::types::PyBool;

use rlpath_experiment::{Resumed, SingleRun, Trained};
use rlpath_report::curves::draw_run_figures;
use rlpath_train::{Callback, EpisodeRecord, EvalRecord, History, UpdateInfo};

use crate::errors;
use crate::setup;

/// Hands records to the Python callable `callback(kind, record_json)`; a return value of
/// `False` stops the run at the next episode boundary, an exception stops it and is
/// raised when the run has been saved. Ctrl-C (a pending KeyboardInterrupt) stops it too.
struct PyCallback {
    callback: Option<Py<PyAny>>,
    stop: bool,
    error: Option<PyErr>,
}

impl PyCallback {
    fn send(&mut self, kind: &str, record: &impl serde::Serialize) {
        if self.error.is_some() {
            return;
        }
        Python::attach(|py| {
            if let Err(e) = py.check_signals() {
                self.error = Some(e);
                return;
            }
            let Some(cb) = &self.callback else { return };
            let text = match serde_json::to_string(record) {
                Ok(t) => t,
                Err(e) => {
                    self.error = Some(errors::run(format!("a {kind} record: {e}")));
                    return;
                }
            };
            match cb.call1(py, (kind, text)) {
                Ok(r) => {
                    let r = r.bind(py);
                    if r.is_instance_of::<PyBool>() && !r.is_truthy().unwrap_or(true) {
                        self.stop = true;
                    }
                }
                Err(e) => self.error = Some(e),
            }
        });
    }
}

impl Callback for PyCallback {
    fn on_resume(&mut self, history: &History) {
        for e in &history.episodes {
            self.send("resumed_episode", e);
        }
        for e in &history.evals {
            self.send("resumed_eval", e);
        }
    }

    fn on_episode(&mut self, record: &EpisodeRecord, _updates: &UpdateInfo) -> ControlFlow<()> {
        self.send("episode", record);
        if self.stop || self.error.is_some() {
            ControlFlow::Break(())
        } else {
            ControlFlow::Continue(())
        }
    }

    fn on_eval(&mut self, record: &EvalRecord) {
        self.send("eval", record);
    }
}

/// Trains one run; returns its summary (JSON text, as `summary.json`) and directory.
///
/// `resume`: go on with the interrupted run in that directory (with its own configuration
/// and map; the other arguments but `callback`, `threads` and `figures` must be left out).
#[pyfunction]
#[pyo3(signature = (algo=None, map=None, sets=Vec::new(), config_file=None, out=PathBuf::from("runs"), callback=None, threads=None, resume=None, figures=true))]
#[allow(clippy::too_many_arguments)]
pub fn train(
    py: Python<'_>,
    algo: Option<&str>,
    map: Option<PathBuf>,
    sets: Vec<String>,
    config_file: Option<PathBuf>,
    out: PathBuf,
    callback: Option<Py<PyAny>>,
    threads: Option<usize>,
    resume: Option<PathBuf>,
    figures: bool,
) -> PyResult<(String, PathBuf)> {
    if threads == Some(0) {
        return Err(errors::config("threads: must be at least 1"));
    }
    let run = match &resume {
        Some(dir) => {
            if algo.is_some() || map.is_some() || !sets.is_empty() || config_file.is_some() {
                return Err(errors::config(
                    "resume: a resumed run keeps its own algorithm, map and configuration; \
                     leave out algo, map, config and the keys",
                ));
            }
            match SingleRun::resume(dir).map_err(errors::experiment)? {
                Resumed::Complete(s) => {
                    let text = serde_json::to_string(&s).map_err(errors::run)?;
                    return Ok((text, dir.clone()));
                }
                Resumed::Ready(run) => *run,
            }
        }
        None => {
            if algo.is_none()
                && config_file.is_none()
                && !sets.iter().any(|s| s.starts_with("algo"))
            {
                return Err(errors::config(
                    "algo: no algorithm (give algo=, or `algo` in the config file)",
                ));
            }
            let config = setup::resolve(algo, config_file.as_deref(), &sets, true)?;
            SingleRun::new(config, map.as_deref(), &out).map_err(errors::experiment)?
        }
    };
    let threads = threads
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get().min(2)));
    let mut cb = PyCallback {
        callback,
        stop: false,
        error: None,
    };
    let result = py.detach(|| {
        let Trained {
            mut rundir,
            map,
            optimal,
            over_maps,
            outcome,
            ..
        } = run.train(threads, &mut [&mut cb]);
        let dir = rundir.path().to_path_buf();
        let outcome = outcome.map_err(|e| format!("training the run {}: {e}", dir.display()))?;
        if let Some(e) = rundir.take_error() {
            return Err(format!("writing the run directory {}: {e}", dir.display()));
        }
        if figures {
            draw_run_figures(&rundir, &map, &optimal.waypoints, &outcome, over_maps)
                .map_err(|e| format!("drawing the run's figures: {e}"))?;
        }
        let text = serde_json::to_string(&outcome.summary).map_err(|e| e.to_string())?;
        Ok::<_, String>((text, dir))
    });
    if let Some(e) = cb.error.take() {
        return Err(e);
    }
    result.map_err(errors::run)
}
