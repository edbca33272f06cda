//! Tuning a ruleset's breakpoints to recorded logs: CMA-ES over the
//! coordinates of [`Tunable`], each candidate checked, compiled and replayed
//! through every training log, its score the objective summed over them.
//!
//! CMA-ES (from the `cmaes` crate) because the objective is a replay: no
//! gradient, noisy in the small (a breakpoint moving past a sample's input
//! changes the score in a step), and a few dozen coordinates at most,
//! which is where CMA-ES is the standard derivative-free choice. The
//! candidates of one generation replay in parallel (rayon, inside the
//! crate); with a seed the run is deterministic, since every candidate's
//! score is a pure function of its coordinates.

use crate::error::BindError;
use crate::log::Sample;
use crate::navigator::Mode;
use crate::replay::replay;
use crate::robot::Robot;
use crate::trajectory::Report;
use cmaes::{CMAESOptions, DVector};
use flexnav_engine::tunable::Tunable;
use flexnav_engine::{compile_file, Table};
use flexnav_grammar::ast::File;
use flexnav_grammar::Diagnostic;
use std::fmt;
use std::sync::atomic::{AtomicU64, AtomicUsize, Ordering};
use std::sync::Arc;
use std::time::{Duration, Instant};

/// What a replay is scored by (lower is better).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Objective {
    /// RMS inclination error against the log's truth attitude, deg.
    Tilt,
    /// RMS horizontal track error after the best rigid alignment, m.
    Track,
    /// Distance between the final estimate and the final truth position, m.
    Return,
}

impl Objective {
    /// The objective's score of one replay, when the log supports it.
    pub fn score(self, report: &Report) -> Option<f64> {
        match self {
            Objective::Tilt => report.tilt_rmse_deg,
            Objective::Track => report.track_rmse_m,
            // A return error only where the truth returns to its start.
            Objective::Return => report
                .return_error
                .filter(|_| report.returns == Some(true))
                .map(|e| e.x.hypot(e.y)),
        }
    }

    /// The score's unit.
    pub fn unit(self) -> &'static str {
        match self {
            Objective::Tilt => "deg",
            Objective::Track | Objective::Return => "m",
        }
    }

    /// The truth the log needs for this objective.
    fn needs(self) -> &'static str {
        match self {
            Objective::Tilt => "truth attitude (true_roll, true_pitch)",
            Objective::Track => "truth positions (true_x, true_y)",
            Objective::Return => "truth positions (true_x, true_y) that return to their start",
        }
    }
}

impl fmt::Display for Objective {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Objective::Tilt => "tilt",
            Objective::Track => "track",
            Objective::Return => "return",
        })
    }
}

/// A log read once, replayed many times.
#[derive(Debug, Clone)]
pub struct TuneLog {
    /// How messages name it (its path).
    pub name: String,
    /// Its good rows.
    pub samples: Vec<Sample>,
}

/// Why a tuning run cannot start.
#[derive(Debug, thiserror::Error)]
pub enum TuneError {
    /// The ruleset as written does not compile.
    #[error("the rule file does not compile")]
    Compile(Vec<Diagnostic>),
    /// The ruleset does not fit the navigator.
    #[error(transparent)]
    Bind(#[from] BindError),
    /// A log cannot be scored by the objective.
    #[error("{log}: no {objective} score: the log has no {needs}")]
    NoScore {
        /// The log.
        log: String,
        /// The objective.
        objective: Objective,
        /// What the objective needs from the log.
        needs: &'static str,
    },
    /// No training log.
    #[error("no training log")]
    NoLogs,
    /// The search cannot start with these options (a zero step, say).
    #[error("the search cannot start: {0}")]
    Search(String),
}

/// How long and where to search.
#[derive(Debug, Clone, Copy)]
pub struct Options {
    /// Replays to spend (one replay is one candidate on one log).
    pub budget_replays: usize,
    /// Seed of the search.
    pub seed: u64,
    /// Initial step, as a fraction of each variable's range.
    pub step: f64,
}

impl Default for Options {
    fn default() -> Options {
        Options {
            budget_replays: 2000,
            seed: 1,
            // A tenth of the range: a breakpoint an expert placed is rarely
            // off by more, and CMA-ES widens the step if it is.
            step: 0.1,
        }
    }
}

/// After each generation: replays so far and the best training score.
#[derive(Debug, Clone, Copy)]
pub struct Progress {
    /// Replays spent.
    pub replays: usize,
    /// The best summed training score so far.
    pub best: f64,
}

/// The result of a tuning run.
#[derive(Debug, Clone)]
pub struct Outcome {
    /// The best values found (the file's own when nothing beat it).
    pub values: Vec<f64>,
    /// Their summed training score.
    pub best: f64,
    /// The summed training score of the file as written.
    pub initial: f64,
    /// Replays spent.
    pub replays: usize,
    /// Time spent replaying, summed over threads.
    pub replay_time: Duration,
}

/// The search problem: a file, which of its numbers move, and the logs.
#[derive(Debug)]
pub struct Problem<'a> {
    /// The parsed rule file.
    pub file: &'a File,
    /// Its tunable parameters.
    pub tunable: &'a Tunable,
    /// The robot the logs were recorded on.
    pub robot: &'a Robot,
    /// The objective.
    pub objective: Objective,
    /// The training logs.
    pub logs: &'a [TuneLog],
}

/// Score that ranks below every replay: a candidate that does not compile
/// (which [`Tunable::decode`] prevents for the shapes it knows).
const REFUSED: f64 = 1e12;

/// One replay's score.
pub fn score(
    table: &Arc<Table>,
    robot: &Robot,
    log: &TuneLog,
    objective: Objective,
) -> Result<f64, TuneError> {
    let report = replay(
        &log.samples,
        robot.clone(),
        Mode::Flexnav,
        Some(table),
        |_, _| {},
    )?;
    objective.score(&report).ok_or(TuneError::NoScore {
        log: log.name.clone(),
        objective,
        needs: objective.needs(),
    })
}

/// Searches for the values that minimise the objective summed over the
/// logs; `progress` sees every generation.
pub fn tune(
    problem: &Problem<'_>,
    options: Options,
    mut progress: impl FnMut(Progress),
) -> Result<Outcome, TuneError> {
    if problem.logs.is_empty() {
        return Err(TuneError::NoLogs);
    }
    // Nothing better found leaves the file's own numbers, unrounded.
    let written = problem.tunable.written();
    let initial_table = compile_file(problem.file).map_err(TuneError::Compile)?;
    let initial_table = Arc::new(initial_table.table);
    let counters = Counters::default();
    let mut initial = 0.0;
    for log in problem.logs {
        initial += counters.time(1, || {
            score(&initial_table, problem.robot, log, problem.objective)
        })?;
    }
    let n_logs = problem.logs.len();
    let objective = |u: &DVector<f64>| {
        counters
            .time(n_logs, || Ok(problem.evaluate(u.as_slice())))
            .unwrap_or(REFUSED)
    };
    let evals = (options.budget_replays / problem.logs.len()).max(1);
    let mut cmaes = CMAESOptions::new(problem.tunable.initial(), options.step)
        .seed(options.seed)
        .max_function_evals(evals)
        .build(objective)
        .map_err(|e| TuneError::Search(format!("{e:?}")))?;
    let mut best = initial;
    let mut best_values = written;
    loop {
        let done = cmaes.next_parallel();
        if let Some(b) = cmaes.overall_best_individual() {
            if b.value < best {
                best = b.value;
                best_values = problem.tunable.decode(b.point.as_slice()).values;
            }
        }
        progress(Progress {
            replays: counters.replays(),
            best,
        });
        if done.is_some() {
            break;
        }
    }
    Ok(Outcome {
        values: best_values,
        best,
        initial,
        replays: counters.replays(),
        replay_time: counters.elapsed(),
    })
}

impl Problem<'_> {
    /// The summed score of a candidate: its decoded values compiled and
    /// replayed through every log; a proposal outside the bounds scores as
    /// its clamped twin made worse by how far out it lies.
    fn evaluate(&self, u: &[f64]) -> f64 {
        let decoded = self.tunable.decode(u);
        let edited = self.tunable.apply(self.file, &decoded.values);
        let Ok(compiled) = compile_file(&edited) else {
            return REFUSED + decoded.out_of_bounds;
        };
        let table = Arc::new(compiled.table);
        let mut total = 0.0;
        for log in self.logs {
            match score(&table, self.robot, log, self.objective) {
                Ok(s) => total += s,
                Err(_) => return REFUSED + decoded.out_of_bounds,
            }
        }
        total * (1.0 + decoded.out_of_bounds) + decoded.out_of_bounds
    }
}

/// Replays and replay time, counted across the search's threads.
#[derive(Debug, Default)]
struct Counters {
    replays: AtomicUsize,
    nanos: AtomicU64,
}

impl Counters {
    fn time<T>(
        &self,
        replays: usize,
        f: impl FnOnce() -> Result<T, TuneError>,
    ) -> Result<T, TuneError> {
        let start = Instant::now();
        let r = f();
        let ns = u64::try_from(start.elapsed().as_nanos()).unwrap_or(u64::MAX);
        self.nanos.fetch_add(ns, Ordering::Relaxed);
        self.replays.fetch_add(replays, Ordering::Relaxed);
        r
    }

    fn replays(&self) -> usize {
        self.replays.load(Ordering::Relaxed)
    }

    fn elapsed(&self) -> Duration {
        Duration::from_nanos(self.nanos.load(Ordering::Relaxed))
    }
}
