//! `flexnav snapshot FILE [--log L.csv ... --robot R.toml] [-o FILE.snap]`
//! records what a ruleset does (its output slices, lint findings and log
//! scores; the format is `flexnav_engine::snapshot`), and `flexnav snapshot
//! --check FILE.snap [--accept]` re-evaluates it: exit 0 when nothing moved
//! beyond the file's tolerance, 1 with a readable diff (or a malformed
//! file), 2 on usage or I/O errors. `--accept` rewrites the file.

use super::inputs::number;
use super::scores::{read_log, replay, scores};
use super::{builtin, lint, CliError};
use flexnav_engine::lint::Firing;
use flexnav_engine::snapshot::{
    self, compare, content_hash, Difference, Finding, LogScores, Snapshot, DEFAULT_STEPS,
    DEFAULT_TOLERANCE,
};
use flexnav_engine::Table;
use flexnav_grammar::{Diagnostic, LineIndex, Severity};
use std::path::{Component, Path, PathBuf};
use std::sync::Arc;

/// `flexnav snapshot`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The rule file (.fuzz, .fll, .fcl); with --check, the .snap file.
    pub file: PathBuf,
    /// Replay these sensor logs and record their scores.
    #[arg(long = "log", value_name = "LOG.csv")]
    pub logs: Vec<PathBuf>,
    /// The robot the logs were recorded on (needed with --log).
    #[arg(long, value_name = "ROBOT.toml")]
    pub robot: Option<PathBuf>,
    /// Where to write the snapshot (default: stdout, paths relative to the
    /// current directory).
    #[arg(short, long = "output", value_name = "FILE.snap")]
    pub output: Option<PathBuf>,
    /// Largest move a later --check lets through [default: 1e-9].
    #[arg(long)]
    pub tolerance: Option<f64>,
    /// Points per axis of every slice [default: 21].
    #[arg(long)]
    pub steps: Option<usize>,
    /// Re-evaluate FILE (a .snap) and report what moved.
    #[arg(long, conflicts_with_all = ["logs", "robot", "output", "tolerance", "steps"])]
    pub check: bool,
    /// Check FILE (a .snap), then rewrite it with what the ruleset does now.
    #[arg(long, conflicts_with_all = ["logs", "robot", "output", "tolerance", "steps"])]
    pub accept: bool,
}

pub fn run(args: &Args) -> Result<u8, CliError> {
    if args.check || args.accept {
        return check(&args.file, args.accept);
    }
    let tolerance = args.tolerance.unwrap_or(DEFAULT_TOLERANCE);
    if !tolerance.is_finite() || tolerance < 0.0 {
        return Err(CliError::Usage(
            "error: --tolerance must be a finite number >= 0".into(),
        ));
    }
    let steps = args.steps.unwrap_or(DEFAULT_STEPS);
    super::inputs::grid_within_limits(steps, 2)?;
    if args.robot.is_none() && !args.logs.is_empty() {
        return Err(CliError::Usage(
            "error: --log needs --robot (the robot the log was recorded on)".into(),
        ));
    }
    let dir = match &args.output {
        Some(out) => out.parent().map(Path::to_path_buf).unwrap_or_default(),
        None => PathBuf::new(),
    };
    // Read from the paths as given (an error names the file the user
    // typed); recorded relative to the snapshot's folder.
    let given = |p: &Path, recorded: String| Source {
        recorded,
        path: p.to_path_buf(),
    };
    let plan = Plan {
        ruleset: given(&args.file, recorded(&dir, &args.file)?),
        robot: match &args.robot {
            Some(r) => Some(given(r, recorded(&dir, r)?)),
            None => None,
        },
        logs: args
            .logs
            .iter()
            .map(|l| Ok(given(l, relative(&dir, l)?)))
            .collect::<Result<_, CliError>>()?,
        tolerance,
        steps,
    };
    let snap = plan.build()?;
    let text = snapshot::write(&snap);
    match &args.output {
        Some(out) => {
            write(out, &text)?;
            eprintln!("{}: {}", out.display(), contents(&snap));
        }
        None => out!("{text}"),
    }
    Ok(0)
}

/// `--check`: rebuild what the file names and compare.
fn check(path: &Path, accept: bool) -> Result<u8, CliError> {
    let name = path.display().to_string();
    let text = super::read_text(path)?;
    let old = snapshot::parse(&text).map_err(|e| {
        CliError::Invalid(format!(
            "{name}:{}: error: expected {}, found {}",
            e.line, e.expected, e.found
        ))
    })?;
    let dir = path.parent().map(Path::to_path_buf).unwrap_or_default();
    let plan = Plan {
        ruleset: Source::resolved(&dir, &old.ruleset),
        robot: old.robot.as_ref().map(|r| Source::resolved(&dir, r)),
        logs: old
            .logs
            .iter()
            .map(|l| Source {
                recorded: l.path.clone(),
                path: dir.join(&l.path),
            })
            .collect(),
        tolerance: old.tolerance,
        steps: old.steps,
    };
    let new = plan.build()?;
    let differences = compare(&old, &new);
    if old.hash != new.hash {
        outln!(
            "{name}: the text of {} changed (fnv1a64 {:016x} -> {:016x})",
            old.ruleset,
            old.hash,
            new.hash
        );
    }
    if differences.is_empty() {
        outln!(
            "{name}: nothing moved beyond the tolerance {}",
            number(old.tolerance)
        );
    } else {
        outln!(
            "{name}: {} change{} beyond the tolerance {}:",
            differences.len(),
            if differences.len() == 1 { "" } else { "s" },
            number(old.tolerance)
        );
        for d in &differences {
            outln!("  {}", describe(d));
        }
    }
    if accept {
        write(path, &snapshot::write(&new))?;
        outln!("{name}: accepted ({})", contents(&new));
        return Ok(0);
    }
    Ok(u8::from(!differences.is_empty()))
}

/// What a snapshot is built from: its files and the grid and tolerance
/// settings.
struct Plan {
    ruleset: Source,
    robot: Option<Source>,
    logs: Vec<Source>,
    tolerance: f64,
    steps: usize,
}

/// A file a snapshot is built from: as the snapshot records it (relative
/// to its folder, or a built-in's name) and where it is read from now.
struct Source {
    recorded: String,
    path: PathBuf,
}

impl Source {
    /// A file as a snapshot in `dir` recorded it ([`recorded`]).
    fn resolved(dir: &Path, recorded: &str) -> Source {
        let path = if builtin::is_name(Path::new(recorded)) {
            PathBuf::from(recorded)
        } else {
            dir.join(recorded)
        };
        Source {
            recorded: recorded.to_string(),
            path,
        }
    }
}

impl Plan {
    fn build(&self) -> Result<Snapshot, CliError> {
        let (path, text) = builtin::rule_text(&self.ruleset.path)?;
        let name = path.display().to_string();
        let (table, mut diagnostics) = lint::findings(&path, &text, None)
            .map_err(|d| CliError::Invalid(flexnav_grammar::render(&d, &name, &text)))?;
        let slices = snapshot::slices(&table, self.steps)
            .map_err(|e| CliError::Invalid(format!("{name}: error: {e}")))?;
        let logs = self.logs(&Arc::new(table), &mut diagnostics)?;
        diagnostics.sort_by_key(|d| d.span.start);
        Ok(Snapshot {
            ruleset: self.ruleset.recorded.clone(),
            hash: content_hash(text.as_bytes()),
            robot: self.robot.as_ref().map(|r| r.recorded.clone()),
            tolerance: self.tolerance,
            steps: self.steps,
            logs,
            findings: findings(&diagnostics, &text),
            slices,
        })
    }

    /// Each log's scores; the rules a log never fires join `diagnostics`.
    fn logs(
        &self,
        table: &Arc<Table>,
        diagnostics: &mut Vec<Diagnostic>,
    ) -> Result<Vec<LogScores>, CliError> {
        let Some(robot) = &self.robot else {
            return Ok(Vec::new());
        };
        let file = &robot.path;
        let robot = builtin::load_robot(file)?;
        let mut out = Vec::new();
        for Source { recorded, path } in &self.logs {
            let log = read_log(path, &robot, file)?;
            let mut firing = Firing::new(table);
            let report = replay(&log, &robot, table, |session| {
                if let Some(inputs) = session.table_inputs() {
                    firing.add(inputs);
                }
            })?;
            // Named as recorded, so a check from elsewhere finds the same text.
            diagnostics.extend(firing.never_fired(&format!("log {recorded}")));
            out.push(LogScores {
                path: recorded.clone(),
                scores: scores(&report),
            });
        }
        Ok(out)
    }
}

fn findings(diagnostics: &[Diagnostic], text: &str) -> Vec<Finding> {
    let index = LineIndex::new(text);
    diagnostics
        .iter()
        .map(|d| {
            let (line, col) = index.line_col(text, d.span.start);
            let level = match d.severity {
                Severity::Error => "error",
                Severity::Warning => "warning",
            };
            Finding {
                at: format!("{line}:{col}"),
                text: format!("{level}: {}", d.message),
            }
        })
        .collect()
}

fn contents(s: &Snapshot) -> String {
    let count = |n: usize, what: &str| format!("{n} {what}{}", if n == 1 { "" } else { "s" });
    format!(
        "{}, {}, {}",
        count(s.slices.len(), "slice"),
        count(s.findings.len(), "finding"),
        count(s.logs.len(), "log")
    )
}

fn write(path: &Path, text: &str) -> Result<(), CliError> {
    std::fs::write(path, text)
        .map_err(|e| CliError::Usage(format!("{}: error: cannot write: {e}", path.display())))
}

/// One difference as a line of the diff.
fn describe(d: &Difference) -> String {
    let opt = |v: Option<f64>| v.map_or("none".to_string(), number);
    match d {
        Difference::Surface {
            slice,
            at,
            old,
            new,
            moved,
            points,
            ..
        } => {
            let at: Vec<String> = at
                .iter()
                .map(|(n, v)| format!("{n}={}", number(*v)))
                .collect();
            format!(
                "{slice}: {moved} of {points} points moved; most at {}: old {}, new {} ({})",
                at.join(", "),
                number(*old),
                number(*new),
                signed(new - old)
            )
        }
        Difference::Grid { slice, why } => format!("{slice}: not compared: {why}"),
        Difference::Score {
            log,
            score,
            old,
            new,
        } => match (old, new) {
            (Some(a), Some(b)) => format!(
                "log {log}: {score} moved: old {}, new {} ({})",
                number(*a),
                number(*b),
                signed(b - a)
            ),
            _ => format!("log {log}: {score}: old {}, new {}", opt(*old), opt(*new)),
        },
        Difference::Finding { appeared, finding } => format!(
            "finding {}: {} {}",
            if *appeared { "appeared" } else { "went" },
            finding.at,
            finding.text
        ),
    }
}

/// A change with its sign, six significant digits (read, not parsed back).
fn signed(v: f64) -> String {
    let short = if v.is_finite() && v != 0.0 {
        number(format!("{v:.5e}").parse().unwrap_or(v))
    } else {
        number(v)
    };
    if v > 0.0 {
        format!("+{short}")
    } else {
        short
    }
}

/// What a snapshot in `dir` records for a rule file or robot: a built-in
/// by its name, as given, and a file relative to `dir`, with `./` before
/// a bare file name, which would read back as a built-in.
fn recorded(dir: &Path, given: &Path) -> Result<String, CliError> {
    if builtin::is_name(given) {
        return Ok(given.to_string_lossy().into_owned());
    }
    let path = relative(dir, given)?;
    Ok(if builtin::is_name(Path::new(&path)) {
        format!("./{path}")
    } else {
        path
    })
}

/// `to` relative to the folder `dir` (both taken from the current
/// directory), with `/` between parts: what the snapshot records.
fn relative(dir: &Path, to: &Path) -> Result<String, CliError> {
    let absolute = |p: &Path| {
        let p = if p.as_os_str().is_empty() {
            Path::new(".")
        } else {
            p
        };
        std::path::absolute(p)
            .map(|p| normal(&p))
            .map_err(|e| CliError::Usage(format!("{}: error: {e}", p.display())))
    };
    let (from, to) = (absolute(dir)?, absolute(to)?);
    let common = from.iter().zip(&to).take_while(|(a, b)| a == b).count();
    let mut parts: Vec<String> = vec!["..".into(); from.len() - common];
    parts.extend(to[common..].iter().cloned());
    Ok(parts.join("/"))
}

/// A path's parts with `.` dropped and `..` applied (lexically).
fn normal(p: &Path) -> Vec<String> {
    let mut parts: Vec<String> = Vec::new();
    for c in p.components() {
        match c {
            Component::CurDir => {}
            Component::ParentDir => {
                parts.pop();
            }
            Component::RootDir => parts.push(String::new()),
            other => parts.push(other.as_os_str().to_string_lossy().into_owned()),
        }
    }
    parts
}
