//! `--realtime` pacing and its status line.

use flexnav_nav::log::Sample;
use flexnav_nav::trajectory::Summary;
use std::time::{Duration, Instant};

/// `--realtime`: holds each sample until its time has come, relative to
/// the first, and on a terminal shows where the replay is (log time,
/// samples, the ruleset generation running) on one status line.
pub(in crate::cli) struct Pacer {
    start: Option<(Instant, f64)>,
    enabled: bool,
    status: indicatif::ProgressBar,
    /// Whether the status line is drawn: decided once (a hidden bar is
    /// asked through a lock, on every sample of a replay).
    shows: bool,
    shown_at: Option<Instant>,
}

impl Pacer {
    pub(in crate::cli) fn new(enabled: bool) -> Pacer {
        use std::io::IsTerminal;
        let shows = enabled && std::io::stderr().is_terminal();
        let status = if shows {
            indicatif::ProgressBar::new_spinner()
        } else {
            indicatif::ProgressBar::hidden()
        };
        Pacer {
            start: None,
            enabled,
            status,
            shows,
            shown_at: None,
        }
    }

    /// Redraws the status line at most ten times a second.
    pub(in crate::cli) fn show(&mut self, s: &Sample, summary: &Summary, generation: u64) {
        if !self.shows {
            return;
        }
        let now = Instant::now();
        if self
            .shown_at
            .is_some_and(|t| now - t < Duration::from_millis(100))
        {
            return;
        }
        self.shown_at = Some(now);
        self.status.set_message(format!(
            "log t {:.1} s  samples {}  generation {generation}",
            s.t,
            summary.samples()
        ));
        self.status.tick();
    }

    pub(in crate::cli) fn wait(&mut self, s: &Sample) {
        if !self.enabled {
            return;
        }
        let (t0, log_t0) = *self.start.get_or_insert((Instant::now(), s.t));
        let due = t0 + Duration::from_secs_f64((s.t - log_t0).max(0.0));
        if let Some(ahead) = due.checked_duration_since(Instant::now()) {
            std::thread::sleep(ahead);
        }
    }
}

impl Drop for Pacer {
    /// The summary follows on a clean line.
    fn drop(&mut self) {
        self.status.finish_and_clear();
    }
}
