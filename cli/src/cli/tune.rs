//! `flexnav tune RULES --robot R --log A [--validate C] -o OUT.fuzz`: moves
//! the breakpoints of chosen terms to minimise a score over recorded logs,
//! and writes the rule file with only those numbers changed. The scores
//! before and after are printed per log, training and validation apart: a
//! training score alone proves nothing, so the validation one is what to
//! report.

use super::CliError;
use flexnav_engine::compile_source;
use flexnav_engine::tunable::{TermRef, Tunable};
use flexnav_engine::Table;
use flexnav_nav::robot::Robot;
use flexnav_nav::tune::{score, tune, Objective, Options, Outcome, Problem, Progress, TuneLog};
use indicatif::{ProgressBar, ProgressStyle};
use rayon::prelude::*;
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// `flexnav tune`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The ruleset to tune (.fuzz).
    pub rules: PathBuf,
    /// The robot the logs were recorded on.
    #[arg(long)]
    pub robot: PathBuf,
    /// A training log (repeat for several); the score is summed over them.
    #[arg(long = "log", value_name = "LOG.csv", required = true)]
    pub logs: Vec<PathBuf>,
    /// A validation log, scored before and after but never searched on.
    #[arg(long = "validate", value_name = "LOG.csv")]
    pub validate: Vec<PathBuf>,
    /// What to minimise: tilt RMS (deg), track RMS (m) or return error (m).
    #[arg(long, default_value = "tilt", value_parser = ["tilt", "track", "return"])]
    pub objective: String,
    /// Terms to tune, VAR.TERM,... (default: every input term with breakpoints).
    #[arg(long, value_delimiter = ',', value_name = "VAR.TERM,...")]
    pub terms: Vec<String>,
    /// Replays to spend (one candidate on one training log is one replay).
    #[arg(long, default_value_t = 2000)]
    pub budget: usize,
    /// Seed of the search: the same seed gives the same result.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Where to write the tuned ruleset (`-` for stdout; the report then goes to stderr).
    #[arg(short, long, value_name = "OUT.fuzz")]
    pub output: PathBuf,
}

pub fn run(args: &Args) -> Result<u8, CliError> {
    let objective = match args.objective.as_str() {
        "track" => Objective::Track,
        "return" => Objective::Return,
        _ => Objective::Tilt,
    };
    if args.budget == 0 {
        return Err(CliError::Usage("error: --budget must be at least 1".into()));
    }
    check_writable(&args.output)?;
    let (source, file) = read_rules(&args.rules)?;
    let terms = args
        .terms
        .iter()
        .map(|t| {
            TermRef::parse(t)
                .ok_or_else(|| CliError::Usage(format!("error: --terms: `{t}` is not VAR.TERM")))
        })
        .collect::<Result<Vec<_>, _>>()?;
    let tunable = Tunable::new(&file, &terms)
        .map_err(|e| CliError::Usage(format!("{}: error: {e}", args.rules.display())))?;
    let robot = super::builtin::load_robot(&args.robot)?;
    let before = table_of(&source, &args.rules)?;
    let train = read_logs(&args.logs, (&robot, &args.robot), &before)?;
    let validate = read_logs(&args.validate, (&robot, &args.robot), &before)?;
    let before_train = scores(&before, &robot, &train, objective)?;
    let before_validate = scores(&before, &robot, &validate, objective)?;

    let problem = Problem {
        file: &file,
        tunable: &tunable,
        robot: &robot,
        objective,
        logs: &train,
    };
    let options = Options {
        budget_replays: args.budget,
        seed: args.seed,
        ..Options::default()
    };
    let bar = progress_bar(args.budget, objective);
    let outcome = tune(&problem, options, |p: Progress| {
        bar.set_position(p.replays as u64);
        bar.set_message(format!("best {:.4} {}", p.best, objective.unit()));
    })
    .map_err(|e| CliError::Invalid(format!("error: {e}")))?;
    bar.finish_and_clear();

    let tuned_text = tunable.splice(&source, &outcome.values);
    // Scored from the text as written, so the figures are the file's.
    let after = table_of(&tuned_text, &args.output)?;
    let after_train = scores(&after, &robot, &train, objective)?;
    let after_validate = scores(&after, &robot, &validate, objective)?;
    write_output(&args.output, &tuned_text)?;

    let to_stderr = args.output.as_os_str() == "-";
    let mut report = String::new();
    describe(&mut report, &tunable, &outcome, objective);
    table(
        &mut report,
        "training",
        &train,
        &before_train,
        &after_train,
        objective,
    );
    table(
        &mut report,
        "validation",
        &validate,
        &before_validate,
        &after_validate,
        objective,
    );
    if to_stderr {
        eprint!("{report}");
    } else {
        out!("{report}");
    }
    Ok(0)
}

fn read_rules(path: &Path) -> Result<(String, flexnav_grammar::ast::File), CliError> {
    let (shown, source) = super::builtin::rule_text(path)?;
    if shown.extension().and_then(|e| e.to_str()) != Some("fuzz") {
        return Err(CliError::Usage(format!(
            "{}: error: tune edits .fuzz files (convert with `flexnav import` first)",
            path.display()
        )));
    }
    let file = flexnav_grammar::parse(&source).map_err(|d| {
        CliError::Invalid(flexnav_grammar::render(
            &d,
            &shown.display().to_string(),
            &source,
        ))
    })?;
    Ok((source, file))
}

fn table_of(source: &str, path: &Path) -> Result<Arc<Table>, CliError> {
    compile_source(source)
        .map(|c| Arc::new(c.table))
        .map_err(|d| {
            CliError::Invalid(flexnav_grammar::render(
                &d,
                &path.display().to_string(),
                source,
            ))
        })
}

/// Every log read once (bad rows reported and skipped, as `run` does),
/// each refused where `run` would refuse it under `table` (the candidates
/// change only numbers, so what `table` reads they all read).
fn read_logs(
    paths: &[PathBuf],
    (robot, file): (&Robot, &Path),
    table: &Table,
) -> Result<Vec<TuneLog>, CliError> {
    paths
        .iter()
        .map(|path| {
            let log = super::scores::read_log(path, robot, file)?;
            super::scores::fits(&log, table)?;
            Ok(TuneLog {
                name: log.name,
                samples: log.samples,
            })
        })
        .collect()
}

/// One score per log, replayed in parallel.
fn scores(
    table: &Arc<Table>,
    robot: &Robot,
    logs: &[TuneLog],
    objective: Objective,
) -> Result<Vec<f64>, CliError> {
    logs.par_iter()
        .map(|log| score(table, robot, log, objective))
        .collect::<Result<Vec<_>, _>>()
        .map_err(|e| CliError::Invalid(format!("error: {e}")))
}

/// Refused before any work: a missing directory or a directory as the file.
fn check_writable(path: &Path) -> Result<(), CliError> {
    if path.as_os_str() == "-" {
        return Ok(());
    }
    let parent = path.parent().filter(|p| !p.as_os_str().is_empty());
    let bad = path.is_dir() || parent.is_some_and(|p| !p.is_dir());
    if bad {
        return Err(CliError::Usage(format!(
            "{}: error: cannot write there (not a file in an existing directory)",
            path.display()
        )));
    }
    Ok(())
}

fn write_output(path: &Path, text: &str) -> Result<(), CliError> {
    if path.as_os_str() == "-" {
        out!("{text}");
        return Ok(());
    }
    std::fs::write(path, text)
        .map_err(|e| CliError::Usage(format!("{}: error: cannot write: {e}", path.display())))
}

/// A bar on a terminal only: pipes and CI logs get the report alone.
fn progress_bar(budget: usize, objective: Objective) -> ProgressBar {
    if !std::io::stderr().is_terminal() {
        return ProgressBar::hidden();
    }
    let bar = ProgressBar::new(budget as u64);
    let style = ProgressStyle::with_template("tune [{bar:30}] {pos}/{len} replays {msg} ({eta})")
        .unwrap_or_else(|_| ProgressStyle::default_bar());
    bar.set_style(style);
    bar.set_message(format!("objective {objective}"));
    bar
}

fn describe(out: &mut String, tunable: &Tunable, outcome: &Outcome, objective: Objective) {
    use std::fmt::Write as _;
    let per_replay_ms = outcome.replay_time.as_secs_f64() * 1e3 / outcome.replays.max(1) as f64;
    let _ = writeln!(
        out,
        "tuned {} parameters of {} terms by {objective} ({}): {} replays, {per_replay_ms:.2} ms per replay (one thread)",
        tunable.dimension(),
        tunable.terms().count(),
        objective.unit(),
        outcome.replays,
    );
    for skipped in tunable.skipped() {
        let _ = writeln!(out, "  not tuned: {skipped}");
    }
    for (name, was, now) in tunable.describe(&outcome.values) {
        if was == now {
            let _ = writeln!(out, "  {name}: {was} (unchanged)");
        } else {
            let _ = writeln!(out, "  {name}: {was} -> {now}");
        }
    }
}

fn table(
    out: &mut String,
    set: &str,
    logs: &[TuneLog],
    before: &[f64],
    after: &[f64],
    objective: Objective,
) {
    use std::fmt::Write as _;
    if logs.is_empty() {
        let _ = writeln!(
            out,
            "{set}: no logs (pass --validate to score logs the search did not see)"
        );
        return;
    }
    let unit = objective.unit();
    let _ = writeln!(out, "{set} {objective} ({unit}): before -> after");
    for ((log, b), a) in logs.iter().zip(before).zip(after) {
        let _ = writeln!(out, "  {}: {b:.4} -> {a:.4} ({:+.4})", log.name, a - b);
    }
    let (sb, sa): (f64, f64) = (before.iter().sum(), after.iter().sum());
    let n = logs.len() as f64;
    let _ = writeln!(
        out,
        "  mean: {:.4} -> {:.4} ({:+.1} %)",
        sb / n,
        sa / n,
        100.0 * (sa - sb) / sb.abs().max(f64::MIN_POSITIVE)
    );
}
