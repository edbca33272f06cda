//! `flexnav diff OLD NEW`: what an edit of a ruleset changed, by name, and
//! how far each output moved over the input space (and, with logs, each
//! log's score under both). Exit 0 when no output moves by more than the
//! tolerance, 1 otherwise: a CI job guards a rule change with it.

use super::inputs::number;
use super::plot::{self, Target};
use super::scores::{read_log, replay, robot_for_logs, SCORES};
use super::{load, CliError};
use flexnav_engine::diff::{
    changes, default_steps, surfaces, Change, OutputDiff, SurfaceDiffError,
};
use flexnav_engine::load::{parse, Format};
use flexnav_engine::Table;
use flexnav_nav::robot::Robot;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// `flexnav diff`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The ruleset before the edit (.fuzz, .fll or .fcl).
    pub old: PathBuf,
    /// The ruleset after it.
    pub new: PathBuf,
    /// Grid points per input, range ends included (default: the densest
    /// grid under a million points, at most 101 per input).
    #[arg(long)]
    pub steps: Option<usize>,
    /// Largest output change that still counts as "no change".
    #[arg(long, default_value_t = 0.0)]
    pub tolerance: f64,
    /// Replay these sensor logs under both rulesets and compare the scores.
    #[arg(long = "log", value_name = "LOG.csv")]
    pub logs: Vec<PathBuf>,
    /// The robot the logs were recorded on (needed with --log).
    #[arg(long)]
    pub robot: Option<PathBuf>,
    /// Also draw each output's difference surface (new - old) as an SVG heat
    /// map, over the two inputs along which it changes most.
    #[arg(long, value_name = "PATH")]
    pub svg: Option<PathBuf>,
}

pub fn run(args: &Args) -> Result<u8, CliError> {
    if args.tolerance.is_nan() || args.tolerance < 0.0 {
        return Err(CliError::Usage(
            "error: --tolerance must be a number >= 0".into(),
        ));
    }
    if args.steps.is_some_and(|s| s < 2) {
        return Err(CliError::Usage("error: --steps must be at least 2".into()));
    }
    let robot = robot_for_logs(args.robot.as_deref(), &args.logs)?;
    // An unwritable picture path is refused before any work.
    let target = args.svg.as_deref().map(Target::create).transpose()?;
    let (old, new) = (load(&args.old)?, load(&args.new)?);
    let edits = changes(&ast(&args.old)?, &ast(&args.new)?);
    print_changes(&edits);
    let steps = args
        .steps
        .unwrap_or_else(|| default_steps(old.signature().inputs.len()));
    let moved = match surfaces(&old, &new, steps) {
        Ok(diffs) => {
            if let Some(target) = target {
                target.finish(&plot::diff::draw(&old, &new, &diffs)?)?;
            }
            print_surfaces(&diffs, args.tolerance)
        }
        Err(e @ SurfaceDiffError::Inputs { .. }) => {
            if let Some(path) = &args.svg {
                eprintln!("{}: warning: no picture drawn: {e}", path.display());
            }
            outln!("outputs: {e}");
            true
        }
    };
    if let Some((robot, file)) = robot {
        let (old, new) = (Arc::new(old), Arc::new(new));
        for log in &args.logs {
            print_scores(log, (&robot, file), &old, &new)?;
        }
    }
    Ok(u8::from(moved))
}

/// The file's syntax tree (it loaded, so it parses).
fn ast(path: &Path) -> Result<flexnav_grammar::ast::File, CliError> {
    let (shown, text) = super::builtin::rule_text(path)?;
    parse(Format::of(&shown), &text).map_err(|d| {
        CliError::Invalid(flexnav_grammar::render(
            &d,
            &shown.display().to_string(),
            &text,
        ))
    })
}

fn print_changes(edits: &[Change]) {
    if edits.is_empty() {
        outln!("changes: none (layout and comments aside)");
        return;
    }
    outln!("changes ({}):", edits.len());
    for c in edits {
        match c {
            Change::Added { what, new } => outln!("  added    {what}: {new}"),
            Change::Removed { what, old } => outln!("  removed  {what}: {old}"),
            Change::Changed { what, old, new } => {
                outln!("  changed  {what}:\n    - {old}\n    + {new}")
            }
        }
    }
}

/// Prints each output's largest and RMS change; whether any passed `tolerance`.
fn print_surfaces(diffs: &[OutputDiff], tolerance: f64) -> bool {
    outln!("outputs (largest |new - old| over the grid, where, and RMS):");
    let mut moved = false;
    for d in diffs {
        let at: Vec<String> =
            d.at.iter()
                .map(|(n, v)| format!("{n}={}", short(*v)))
                .collect();
        let over = d.max_abs > tolerance;
        moved |= over;
        outln!(
            "  {} {}: {} at {} (old {}, new {}); RMS {}",
            if over { "MOVED" } else { "same " },
            d.output,
            short(d.max_abs),
            at.join(", "),
            short(d.values.0),
            short(d.values.1),
            short(d.rms)
        );
    }
    moved
}

fn print_scores(
    log: &Path,
    (robot, file): (&Robot, &Path),
    old: &Arc<Table>,
    new: &Arc<Table>,
) -> Result<(), CliError> {
    let log = read_log(log, robot, file)?;
    let (a, b) = (
        replay(&log, robot, old, |_| {})?,
        replay(&log, robot, new, |_| {})?,
    );
    let name = &log.name;
    outln!("log {name} ({} rows skipped):", log.rejected);
    for (label, pick) in SCORES {
        if let (Some(x), Some(y)) = (pick(&a), pick(&b)) {
            outln!("  {label}: old {x:.4}, new {y:.4} ({:+.4})", y - x);
        }
    }
    Ok(())
}

/// Six significant digits: a diff is read, not parsed back.
fn short(v: f64) -> String {
    if v.is_finite() && v != 0.0 {
        number(format!("{v:.5e}").parse().unwrap_or(v))
    } else {
        number(v)
    }
}
