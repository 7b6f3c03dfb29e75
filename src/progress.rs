//! Progress bars (indicatif) on training and evaluation, hidden when stdout is not a terminal.

use std::io::IsTerminal;

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use spp_benchmark::harness::{Counters, HarnessEvents};
use spp_benchmark::results::EvalRecord;

/// Draws progress bars.
pub struct ProgressEvents {
    visible: bool,
    train: Option<ProgressBar>,
    eval: Option<ProgressBar>,
}

impl ProgressEvents {
    /// Bars unless `quiet` or stdout is not a terminal.
    pub fn new(quiet: bool) -> Self {
        Self { visible: !quiet && std::io::stdout().is_terminal(), train: None, eval: None }
    }

    fn bar(&self, len: u64, template: &str) -> ProgressBar {
        let bar = ProgressBar::with_draw_target(
            Some(len),
            if self.visible { ProgressDrawTarget::stdout() } else { ProgressDrawTarget::hidden() },
        );
        bar.set_style(
            ProgressStyle::with_template(template).expect("valid template").progress_chars("=> "),
        );
        bar
    }
}

impl HarnessEvents for ProgressEvents {
    fn train_started(&mut self, total: u64, done: u64) {
        let bar = self.bar(
            total,
            "train [{bar:30}] {human_pos}/{human_len} steps  {per_sec}  {msg}  ETA {eta}",
        );
        bar.set_position(done);
        self.train = Some(bar);
    }

    fn train_progress(&mut self, totals: &Counters) {
        if let Some(b) = &self.train {
            b.set_position(totals.env_steps);
            b.set_message(format!("resets {}", totals.resets));
        }
    }

    fn eval_started(&mut self, split: &str, episodes: u32) {
        let bar = self.bar(
            u64::from(episodes),
            &format!("  eval {split} [{{bar:20}}] {{pos}}/{{len}} episodes  ETA {{eta}}"),
        );
        self.eval = Some(bar);
    }

    fn eval_progress(&mut self, done: u32) {
        if let Some(b) = &self.eval {
            b.set_position(u64::from(done));
        }
    }

    fn eval_finished(&mut self, _record: &EvalRecord) {
        if let Some(b) = self.eval.take() {
            b.finish_and_clear();
        }
    }

    fn train_finished(&mut self) {
        if let Some(b) = self.train.take() {
            b.finish_and_clear();
        }
    }
}
