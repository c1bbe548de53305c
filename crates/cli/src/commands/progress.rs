//! The training progress bar (indicatif): episode, recent return, success of recent
//! evaluations, updates per second. Drawn on stderr, and only when it is a terminal.

use std::collections::VecDeque;
use std::ops::ControlFlow;

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use rlpath_train::{Callback, EpisodeRecord, EvalRecord, History, RunStart, Summary, UpdateInfo};

/// A [`Callback`] that draws one progress bar for a run.
pub struct Progress {
    bar: ProgressBar,
    returns: VecDeque<f64>,
    evals: VecDeque<bool>,
}

impl Progress {
    /// A bar, hidden when `hidden` (for `--json` or `--quiet`).
    pub fn new(hidden: bool) -> Self {
        let target = if hidden {
            ProgressDrawTarget::hidden()
        } else {
            ProgressDrawTarget::stderr()
        };
        let bar = ProgressBar::with_draw_target(Some(0), target);
        let style = ProgressStyle::with_template(
            "{prefix} [{elapsed_precise}] {wide_bar} {pos}/{len} episodes  {msg}",
        )
        .unwrap_or_else(|_| ProgressStyle::default_bar());
        bar.set_style(style);
        Self {
            bar,
            returns: VecDeque::new(),
            evals: VecDeque::new(),
        }
    }
}

impl Callback for Progress {
    fn on_start(&mut self, start: &RunStart<'_>) {
        self.bar.set_length(start.episodes as u64);
        self.bar
            .set_prefix(format!("{} {} seed {}", start.algo, start.map, start.seed));
    }

    fn on_resume(&mut self, history: &History) {
        let from = history.episodes.len().saturating_sub(20);
        self.returns = history.episodes[from..].iter().map(|e| e.ret).collect();
        let from = history.evals.len().saturating_sub(10);
        self.evals = history.evals[from..].iter().map(|e| e.success).collect();
        self.bar.set_position(history.episodes.len() as u64);
        self.bar.reset_eta();
    }

    fn on_episode(&mut self, r: &EpisodeRecord, u: &UpdateInfo) -> ControlFlow<()> {
        self.returns.push_back(r.ret);
        if self.returns.len() > 20 {
            self.returns.pop_front();
        }
        let mean = self.returns.iter().sum::<f64>() / self.returns.len() as f64;
        let success = if self.evals.is_empty() {
            "-".to_string()
        } else {
            let ok = self.evals.iter().filter(|&&s| s).count();
            format!("{ok}/{}", self.evals.len())
        };
        self.bar.set_position(r.episode as u64);
        self.bar.set_message(format!(
            "return(20) {mean:7.1}  eval ok {success}  {:.0} upd/s",
            u.updates_per_second
        ));
        ControlFlow::Continue(())
    }

    fn on_eval(&mut self, r: &EvalRecord) {
        self.evals.push_back(r.success);
        if self.evals.len() > 10 {
            self.evals.pop_front();
        }
    }

    fn on_end(&mut self, _summary: &Summary) {
        self.bar.finish_and_clear();
    }
}

/// A plain counting bar on stderr (hidden when asked, or when stderr is no terminal).
pub struct Bar(ProgressBar);

impl Bar {
    /// A bar of `len` steps labelled `prefix`.
    pub fn new(len: u64, prefix: &str, hidden: bool) -> Self {
        let target = if hidden {
            ProgressDrawTarget::hidden()
        } else {
            ProgressDrawTarget::stderr()
        };
        let bar = ProgressBar::with_draw_target(Some(len), target);
        let style =
            ProgressStyle::with_template("{prefix} [{elapsed_precise}] {wide_bar} {pos}/{len}")
                .unwrap_or_else(|_| ProgressStyle::default_bar());
        bar.set_style(style);
        bar.set_prefix(prefix.to_string());
        Self(bar)
    }

    pub fn inc(&self) {
        self.0.inc(1);
    }

    pub fn finish(&self) {
        self.0.finish_and_clear();
    }
}
