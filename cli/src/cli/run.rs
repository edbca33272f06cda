//! `flexnav run`: replay a sensor log through the navigator; with `--watch`
//! the ruleset is reloaded while it runs.

use super::CliError;
use flexnav_engine::live::{self, LiveTable, Policy, Reload};
use flexnav_nav::limits::Limits;
use flexnav_nav::log::{LogReader, Sample};
use flexnav_nav::navigator::{Binding, Mode};
use flexnav_nav::robot::{Platform, Robot, Terrain};
use flexnav_nav::session::{Session, SwapEvent, SwapReport};
use flexnav_nav::trajectory::{non_finite_field, write_row, Summary, HEADER};
use std::io::{BufWriter, Read, Write};
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::{Duration, Instant};

/// `flexnav run`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The sensor log.
    pub log: PathBuf,
    /// Ruleset (default: the robot's, else rulesets/flexnav.fuzz).
    #[arg(long)]
    pub rules: Option<PathBuf>,
    /// Robot configuration (TOML).
    #[arg(long)]
    pub robot: Option<PathBuf>,
    /// Estimator.
    #[arg(long, default_value = "flexnav", value_parser = ["flexnav", "flat2d", "gyro3d", "accel", "complementary", "wheel"])]
    pub mode: String,
    /// Trajectory CSV (`-` for stdout).
    #[arg(short, long, value_name = "TRAJ.csv")]
    pub output: Option<PathBuf>,
    /// Summary format.
    #[arg(long, default_value = "text", value_parser = ["text", "json"])]
    pub summary: String,
    /// Stop at the first bad row instead of skipping it.
    #[arg(long)]
    pub strict: bool,
    /// Terrain pitch for the position (default: the robot file's; Segway `ir`, rigid `platform`).
    #[arg(long, value_parser = ["flat", "platform", "ir"])]
    pub terrain: Option<String>,
    /// Reload the ruleset whenever its file changes; a bad edit keeps the last good table.
    #[arg(long)]
    pub watch: bool,
    /// Pace the log at its own timestamps (tuning at a desk on a recorded drive).
    #[arg(long)]
    pub realtime: bool,
}

pub const DEFAULT_RULES: &str = "rulesets/flexnav.fuzz";
/// The default for logs without encoders (its acceleration input is `af`).
pub const DEFAULT_IMU_RULES: &str = "rulesets/flexnav-imu.fuzz";

pub fn run(args: &Args) -> Result<u8, CliError> {
    if super::ros::wants(args) {
        return super::ros::run(args);
    }
    let robot = robot(args)?;
    let mode = Mode::parse(&args.mode)
        .ok_or_else(|| CliError::Usage(format!("error: unknown mode `{}`", args.mode)))?;
    if args.watch && mode != Mode::Flexnav {
        return Err(CliError::Usage(
            "error: --watch reloads the rules, which only --mode flexnav uses".into(),
        ));
    }
    let name = if args.log.as_os_str() == "-" {
        "<stdin>".to_string()
    } else {
        args.log.display().to_string()
    };
    let reader = open_log(&args.log, &name, robot.limits)?;
    let has_encoders = reader.has_encoders();
    let rules_path = args.rules.clone().or_else(|| robot.rules.clone()).unwrap_or_else(|| {
        if has_encoders || mode != Mode::Flexnav {
            PathBuf::from(DEFAULT_RULES)
        } else {
            eprintln!("{name}: note: no `odo_dist` column, so the IMU-only ruleset {DEFAULT_IMU_RULES}");
            PathBuf::from(DEFAULT_IMU_RULES)
        }
    });
    let loaded = if mode == Mode::Flexnav {
        let l = flexnav_engine::load::load(&rules_path)?;
        eprint!("{}", l.warnings);
        Some(l)
    } else {
        None
    };
    // `_watch` keeps the watcher alive while the loop runs.
    let (session, _watch) = session(args, robot, mode, loaded, &rules_path, has_encoders)?;
    if session.navigator().needs_encoders() && !reader.has_encoders() {
        return Err(CliError::Invalid(format!(
            "{name}: error: the ruleset reads `ae` (encoder acceleration) but the log has no `odo_dist`; use an IMU-only ruleset such as rulesets/flexnav-imu.fuzz"
        )));
    }
    replay(args, &name, reader, session)
}

/// The session, on a live table watched on disk with `--watch`.
pub(super) fn session(
    args: &Args,
    robot: Robot,
    mode: Mode,
    loaded: Option<flexnav_engine::load::Loaded>,
    rules_path: &Path,
    has_encoders: bool,
) -> Result<(Session, Option<live::Watch>), CliError> {
    let bind_err = |e: flexnav_nav::error::BindError| {
        CliError::Invalid(format!("{}: error: {e}", rules_path.display()))
    };
    Ok(match loaded {
        Some(l) if args.watch => {
            let live = Arc::new(LiveTable::new(l.table));
            let session =
                Session::live(robot, live.clone(), refusal_report(rules_path)).map_err(bind_err)?;
            let watch = start_watch(rules_path, l.source, live, has_encoders)?;
            (session, Some(watch))
        }
        l => (
            Session::new(robot, mode, l.map(|l| Arc::new(l.table))).map_err(bind_err)?,
            None,
        ),
    })
}

/// Prints a generation the navigator refused. The watcher's policy binds
/// every table before publishing it, so this should not happen; if it
/// does, it is said, and the old generation keeps running.
fn refusal_report(path: &Path) -> SwapReport {
    let shown = path.display().to_string();
    Box::new(move |event: &SwapEvent| {
        if let SwapEvent::Refused {
            generation,
            keeping,
            error,
        } = event
        {
            eprintln!(
                "{shown}: error: generation {generation} does not fit the navigator: {error}; keeping generation {keeping}"
            );
        }
    })
}

pub(super) fn robot(args: &Args) -> Result<Robot, CliError> {
    let mut robot = match &args.robot {
        Some(p) => Robot::load(p)?,
        None => Robot::default_for(Platform::Segway),
    };
    if let Some(t) = &args.terrain {
        robot.terrain = Some(match t.as_str() {
            "flat" => Terrain::Flat,
            "platform" => Terrain::Platform,
            _ => Terrain::Ir,
        });
    }
    Ok(robot)
}

pub(super) fn open_log(
    path: &Path,
    name: &str,
    limits: Limits,
) -> Result<LogReader<Box<dyn Read>>, CliError> {
    let input: Box<dyn Read> = if path.as_os_str() == "-" {
        Box::new(std::io::BufReader::new(std::io::stdin()))
    } else {
        Box::new(std::io::BufReader::new(std::fs::File::open(path).map_err(
            |e| CliError::Usage(format!("{name}: error: cannot read: {e}")),
        )?))
    };
    LogReader::with_limits(input, limits).map_err(|e| CliError::Invalid(format!("{name}:{e}")))
}

/// Starts the watcher; every attempt prints one line (or the diagnostics) on stderr.
fn start_watch(
    path: &Path,
    source: String,
    live: Arc<LiveTable>,
    has_encoders: bool,
) -> Result<live::Watch, CliError> {
    let shown = path.display().to_string();
    let policy = Policy {
        compile: Box::new(|p: &Path, text: String| {
            flexnav_engine::load::compile_text(p, text)
                .map(|l| l.table)
                .map_err(|e| e.to_string())
        }),
        accept: Box::new(move |sig| {
            let b = Binding::new(sig).map_err(|e| e.to_string())?;
            match b.accel {
                Some(flexnav_nav::navigator::AccelInput::Encoder(_)) if !has_encoders => {
                    Err("the new ruleset reads `ae` but the log has no `odo_dist`".into())
                }
                _ => Ok(()),
            }
        }),
        report: Box::new(move |r: &Reload| match r {
            Reload::Reloaded {
                generation,
                compile_ms,
            } => {
                eprintln!(
                    "reloaded {shown}: generation {generation} (compiled in {compile_ms:.1} ms)"
                )
            }
            Reload::Rejected {
                diagnostics,
                keeping,
            } => {
                eprint!("{}", diagnostics.trim_end_matches('\n'));
                eprintln!("\n{shown}: edit rejected, keeping generation {keeping}");
            }
        }),
    };
    live::watch(path, source, live, policy).map_err(|e| CliError::Usage(e.to_string()))
}

/// The sample loop over a [`Session`], which reads the live table once per
/// sample (so each sample sees exactly one generation) and gives a new
/// generation its own binding and scratch while the navigator's state
/// carries on. The rejected rows are reported however the loop ends.
fn replay(
    args: &Args,
    name: &str,
    mut reader: LogReader<Box<dyn Read>>,
    mut session: Session,
) -> Result<u8, CliError> {
    let mut summary = Summary::default();
    let looped = sample_loop(args, name, &mut reader, &mut session, &mut summary);
    report_rejections(name, &reader);
    looped?;
    summary.reloads = session.generation() as usize - 1;
    summary.rows_rejected = reader.rejected;
    summary.note_calibration(session.navigator());
    print_summary(&args.summary, name, &summary)
}

/// Every sample through the session (and the trajectory).
fn sample_loop(
    args: &Args,
    name: &str,
    reader: &mut LogReader<Box<dyn Read>>,
    session: &mut Session,
    summary: &mut Summary,
) -> Result<(), CliError> {
    let mut out = open_output(args.output.as_deref())?;
    if let Some(o) = out.as_mut() {
        writeln!(o, "{HEADER}").map_err(write_err)?;
    }
    let mut pace = Pacer::new(args.realtime);
    while let Some(sample) = reader.next_sample(args.strict) {
        let sample = sample.map_err(|e| CliError::Invalid(format!("{name}:{e}")))?;
        pace.wait(&sample);
        let estimate = session.step(&sample);
        if let Some((field, v)) = non_finite_field(&estimate) {
            return Err(CliError::Invalid(format!(
                "{name}:line {}: error: the estimate's `{field}` is {v} at t = {}; stopping rather than writing a non-finite trajectory",
                reader.line(),
                sample.t
            )));
        }
        summary.add(&sample, &estimate);
        if let Some(o) = out.as_mut() {
            write_row(o, &estimate, session.generation()).map_err(write_err)?;
            // Live use: a row is flushed as soon as it exists (a robot's
            // stream may pause for any length of time after it). At 100 Hz
            // that is 100 small writes a second.
            if args.watch || args.realtime {
                o.flush().map_err(write_err)?;
            }
        }
    }
    if let Some(o) = out.as_mut() {
        o.flush().map_err(write_err)?;
    }
    Ok(())
}

/// The listed rejections, one line each, then the count of the rest.
pub(super) fn report_rejections<R: Read>(name: &str, reader: &LogReader<R>) {
    for r in &reader.rejections {
        eprintln!("{name}:{r}: row skipped");
    }
    if let Some(more) = reader.unlisted_summary() {
        eprintln!("{name}: {more}");
    }
}

pub(super) fn print_summary(format: &str, name: &str, summary: &Summary) -> Result<u8, CliError> {
    let report = summary.report();
    if let Some((field, v)) = report.non_finite_field() {
        return Err(CliError::Invalid(format!(
            "{name}: error: the summary's `{field}` is {v}; refusing to print a non-finite summary"
        )));
    }
    if format == "json" {
        let json =
            serde_json::to_string(&report).map_err(|e| CliError::Usage(format!("error: {e}")))?;
        outln!("{json}");
    } else {
        out!("{}", report.text());
    }
    Ok(0)
}

/// `--realtime`: holds each sample until its time has come, relative to the first.
pub(super) struct Pacer {
    start: Option<(Instant, f64)>,
    enabled: bool,
}

impl Pacer {
    pub(super) fn new(enabled: bool) -> Pacer {
        Pacer {
            start: None,
            enabled,
        }
    }

    pub(super) fn wait(&mut self, s: &Sample) {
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

pub(super) fn write_err(e: std::io::Error) -> CliError {
    if e.kind() == std::io::ErrorKind::BrokenPipe {
        std::process::exit(0);
    }
    CliError::Usage(format!("<trajectory>: error: {e}"))
}

pub(super) fn open_output(path: Option<&Path>) -> Result<Option<Box<dyn Write>>, CliError> {
    Ok(match path {
        None => None,
        Some(p) if p.as_os_str() == "-" => Some(Box::new(BufWriter::new(std::io::stdout()))),
        Some(p) => Some(Box::new(BufWriter::new(std::fs::File::create(p).map_err(
            |e| CliError::Usage(format!("{}: error: cannot write: {e}", p.display())),
        )?))),
    })
}
