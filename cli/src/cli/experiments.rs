//! `flexnav experiments`: the paper's Section 4 on simulated replicas.

use super::CliError;
use flexnav_nav::experiments::{jobs, render, run as run_all, Config};
use std::io::{IsTerminal, Write};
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

/// A one-line progress bar on stderr, drawn only when stderr is a terminal.
struct Progress {
    done: usize,
    total: usize,
    enabled: bool,
}

impl Progress {
    fn new(total: usize) -> Progress {
        Progress {
            done: 0,
            total,
            enabled: std::io::stderr().is_terminal(),
        }
    }

    fn tick(&mut self, label: &str) {
        self.done += 1;
        if !self.enabled {
            return;
        }
        const WIDTH: usize = 30;
        let filled = WIDTH * self.done / self.total.max(1);
        let mut err = std::io::stderr().lock();
        // Ignored: a progress bar that cannot be drawn is no reason to stop.
        let _ = write!(
            err,
            "\r[{}{}] {}/{} {label:<24}",
            "#".repeat(filled),
            " ".repeat(WIDTH - filled),
            self.done,
            self.total
        );
        let _ = err.flush();
    }

    fn finish(&self) {
        if self.enabled {
            eprintln!();
        }
    }
}
