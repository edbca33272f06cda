//! `flexnav experiments`: the paper's Section 4 on simulated replicas.

use super::CliError;
use flexnav_nav::experiments::{jobs, render, run as run_all, Config};
use std::io::IsTerminal;
use std::path::Path;

pub fn run(runs: usize, seed: u64, json: bool) -> Result<u8, CliError> {
    if runs == 0 {
        return Err(CliError::Usage("error: --runs must be at least 1".into()));
    }
    let table = super::load(Path::new(super::run::DEFAULT_RULES))?;
    let config = Config { runs, seed };
    let total = jobs(&config);
    let mut bar = Progress::new(total);
    let rows = run_all(&config, &table, |label| bar.tick(label))
        .map_err(|e| CliError::Invalid(format!("error: {e}")))?;
    bar.finish();
    if json {
        let text = serde_json::to_string_pretty(&rows)
            .map_err(|e| CliError::Usage(format!("error: {e}")))?;
        outln!("{text}");
    } else {
        out!("{}", render(&rows));
    }
    Ok(0)
}

/// A progress bar on stderr, drawn only when stderr is a terminal (pipes
/// and CI logs get the table alone).
pub(super) struct Progress {
    bar: indicatif::ProgressBar,
}

impl Progress {
    pub(super) fn new(total: usize) -> Progress {
        let bar = if std::io::stderr().is_terminal() {
            let bar = indicatif::ProgressBar::new(total as u64);
            let style =
                indicatif::ProgressStyle::with_template("[{bar:30}] {pos}/{len} {msg} ({eta})")
                    .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar());
            bar.set_style(style);
            bar
        } else {
            indicatif::ProgressBar::hidden()
        };
        Progress { bar }
    }

    pub(super) fn tick(&mut self, label: &str) {
        self.bar.set_message(label.to_string());
        self.bar.inc(1);
    }

    pub(super) fn finish(&self) {
        self.bar.finish_and_clear();
    }
}
