//! `flexnav run`: replay a sensor log through the navigator; with `--watch`
//! the ruleset is reloaded while it runs.

use super::{builtin, CliError};
use flexnav_engine::live::{self, LiveTable, Policy, Reload};
use flexnav_nav::limits::Limits;
use flexnav_nav::log::{LogReader, Sample};
use flexnav_nav::navigator::Estimate;
use flexnav_nav::navigator::{Binding, Mode};
use flexnav_nav::read_ahead::{ReadAhead, SampleSource};
use flexnav_nav::robot::{Platform, Robot, Terrain};
use flexnav_nav::session::{Session, SwapEvent, SwapReport};
use flexnav_nav::trajectory::{non_finite_field, Summary};
use std::io::Read;
use std::path::{Path, PathBuf};
use std::sync::Arc;

mod fit;
mod output;
mod pace;
mod summary;

pub(super) use output::Trajectory;
pub(super) use pace::Pacer;
pub(super) use summary::{print_summary, Identity};

/// `flexnav run`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The sensor log.
    pub log: PathBuf,
    /// Ruleset: a file, or a built-in by name (default: the robot's, else
    /// the built-in `flexnav`, or `flexnav-imu` for a log without encoders).
    #[arg(long)]
    pub rules: Option<PathBuf>,
    /// Robot configuration: a TOML file, or a built-in by name (`flexnav list`).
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
    /// Add the log's truth columns (true_x..true_yaw) beside the estimate in
    /// the trajectory CSV (empty where a row has none).
    #[arg(long, requires = "output")]
    pub with_truth: bool,
    /// Write the trajectory header with unit suffixes (t_s, x_m, roll_rad,
    /// ...) instead of the plain column names other tools expect.
    #[arg(long, requires = "output")]
    pub header_units: bool,
}

/// The built-in Table II ruleset.
pub const DEFAULT_RULES: &str = "flexnav";
/// The built-in default for logs without encoders (its acceleration input is `af`).
pub const DEFAULT_IMU_RULES: &str = "flexnav-imu";

pub fn run(args: &Args) -> Result<u8, CliError> {
    super::refuse_overwriting(args.output.as_deref(), &[&args.log])?;
    if super::ros::wants(args) {
        return super::ros::run(args);
    }
    let robot = robot(args)?;
    let (mode, name) = mode_and_name(args)?;
    let reader = open_log(&args.log, &name, robot.limits)?;
    let robot = fit_to_log(args, robot, mode, &name, &reader)?;
    let has_encoders = reader.has_encoders();
    let from_robot = args.rules.is_none() && robot.rules.is_some();
    let rules_path = args.rules.clone().or_else(|| robot.rules.clone()).unwrap_or_else(|| {
        if has_encoders || mode != Mode::Flexnav {
            PathBuf::from(DEFAULT_RULES)
        } else {
            eprintln!("{name}: note: no `odo_dist` column, so the built-in IMU-only ruleset `{DEFAULT_IMU_RULES}`");
            PathBuf::from(DEFAULT_IMU_RULES)
        }
    });
    if args.watch && builtin::is_name(&rules_path) {
        return Err(CliError::Usage(format!(
            "error: --watch reloads a rule file, and `{}` is built in; write it out with `flexnav list --print {0} > {0}.fuzz` and watch that",
            rules_path.display()
        )));
    }
    if mode != Mode::Flexnav {
        if let Some(rules) = &args.rules {
            // As --watch is refused: only the fuzzy mode reads rules, and a
            // user who gave a file should not think it was used.
            eprintln!(
                "{name}: warning: --rules {} is not read: --mode {} takes no rules (only --mode flexnav does)",
                rules.display(),
                mode.name()
            );
        }
    }
    let loaded = if mode == Mode::Flexnav {
        let l = builtin::load_rules(&rules_path).map_err(|e| {
            if from_robot {
                e.with_note(&format!(
                    "the ruleset {} is the `rules` key of {}",
                    rules_path.display(),
                    args.robot.as_deref().unwrap_or(Path::new("?")).display()
                ))
            } else {
                e
            }
        })?;
        Some(l)
    } else {
        None
    };
    // `_watch` keeps the watcher alive while the loop runs.
    let identity = Identity::new(args, loaded.as_ref(), &rules_path);
    let (session, _watch) = session(args, robot, mode, loaded, &rules_path, has_encoders)?;
    if session.navigator().needs_encoders() && !reader.has_encoders() {
        return Err(encoders_missing(&name));
    }
    replay(args, &name, reader, session, &identity)
}

/// The refusal of a ruleset that reads `ae` on a log whose header (line 1)
/// has no encoder distance to take it from; `lint`, `diff`, `tune` and
/// `snapshot` refuse such a log in the same words.
pub(super) fn encoders_missing(name: &str) -> CliError {
    CliError::Invalid(format!(
        "{name}:1: error: the ruleset reads `ae` (encoder acceleration) but the log has no `odo_dist` column; use an IMU-only ruleset such as rulesets/flexnav-imu.fuzz"
    ))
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
    let source = loaded.as_ref().map(|l| l.source.clone());
    let bind_err = |e| fit::bind_error(rules_path, source.as_deref(), e);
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
        Some(p) => builtin::load_robot(p)?,
        // The shipped Segway RMP, IR geometry and all: a robot made of
        // defaults would read the IR ranges with a geometry nobody measured.
        // Its ruleset is not implied: the default follows the log (Table II
        // with encoders, the IMU ruleset without).
        None => Robot {
            rules: None,
            ..builtin::load_robot(Path::new("segway-rmp"))?
        },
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

/// The mode asked for (`--watch` needs `flexnav`) and how messages name the log.
pub(super) fn mode_and_name(args: &Args) -> Result<(Mode, String), CliError> {
    let mode = Mode::parse(&args.mode)
        .ok_or_else(|| CliError::Usage(format!("error: unknown mode `{}`", args.mode)))?;
    if args.watch && mode != Mode::Flexnav {
        return Err(CliError::Usage(
            "error: --watch reloads the rules, which only --mode flexnav uses".into(),
        ));
    }
    Ok((mode, crate::cli::shown_input(&args.log)))
}

/// Refuses a mode or terrain the log has no columns for, when the user or
/// the robot file asked for it; the implicit default robot's IR terrain
/// falls back to the platform pitch on a log without IR ranges, with a note.
fn fit_to_log<R: Read>(
    args: &Args,
    mut robot: Robot,
    mode: Mode,
    name: &str,
    reader: &LogReader<R>,
) -> Result<Robot, CliError> {
    if mode == Mode::Wheel && !reader.has_column("wheel_yaw_rate") {
        return Err(CliError::Invalid(format!(
            "{name}: error: --mode wheel integrates the wheels' yaw rate, and the log has no `wheel_yaw_rate` column"
        )));
    }
    if lacks_ir(&robot, reader) {
        let asked = match (&args.terrain, &args.robot) {
            (Some(_), _) => Some("--terrain ir".to_string()),
            (None, Some(p)) => Some(format!("the robot file {}", p.display())),
            (None, None) => None,
        };
        match asked {
            Some(by) => return Err(ir_missing(name, &by, "use --terrain platform (or flat)")),
            None => {
                eprintln!("{name}: note: no IR ranges in the log, so the terrain pitch is the platform's (--terrain platform)");
                robot.terrain = Some(Terrain::Platform);
            }
        }
    }
    Ok(robot)
}

/// Whether `robot` takes its terrain pitch from the IR ranges (its own
/// `terrain`, or a Segway's default) and the log has none: the navigator
/// takes the terrain as flat until an IR sensor first reads, which in such
/// a log is never, so the position it reports is not the one asked for.
pub(super) fn lacks_ir<R: Read>(robot: &Robot, reader: &LogReader<R>) -> bool {
    let ir = robot.terrain.unwrap_or(match robot.platform {
        Platform::Segway => Terrain::Ir,
        Platform::Rigid => Terrain::Platform,
    }) == Terrain::Ir;
    ir && !(reader.has_column("ir_front") || reader.has_column("ir_rear"))
}

/// The refusal of a log that [`lacks_ir`], at its header (line 1): `by`
/// says who asked for the IR terrain pitch, `instead` what to do (`lint`,
/// `diff`, `tune` and `snapshot`, which take no `--terrain`, say their own).
pub(super) fn ir_missing(name: &str, by: &str, instead: &str) -> CliError {
    CliError::Invalid(format!(
        "{name}:1: error: {by} asks for the IR terrain pitch, and the log has no `ir_front` or `ir_rear` column; {instead}"
    ))
}

pub(super) fn open_log(
    path: &Path,
    name: &str,
    limits: Limits,
) -> Result<LogReader<Box<dyn Read + Send>>, CliError> {
    let input: Box<dyn Read + Send> = if path.as_os_str() == "-" {
        Box::new(std::io::BufReader::new(std::io::stdin()))
    } else {
        Box::new(std::io::BufReader::new(crate::cli::open_file(path)?))
    };
    LogReader::with_limits(input, limits).map_err(|e| in_log(name, e))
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
    mut reader: LogReader<Box<dyn Read + Send>>,
    mut session: Session,
    identity: &Identity,
) -> Result<u8, CliError> {
    let mut summary = Summary::default();
    let looped = if reads_ahead(args) {
        let (out, mut ahead) = Trajectory::open_reading(args, reader)?;
        let looped = sample_loop(args, name, &mut ahead, out, &mut session, &mut summary);
        reader = ahead.finish();
        looped
    } else {
        let out = Trajectory::open(args)?;
        let mut held = Held::new(&mut reader);
        sample_loop(args, name, &mut held, out, &mut session, &mut summary)
    };
    report_rejections(name, &reader);
    looped.map_err(|e| partial_output(e, args, &summary))?;
    summary.reloads = session.generation() as usize - 1;
    summary.rows_rejected = reader.rejected;
    summary.note_calibration(session.navigator());
    refuse_untrusted(args, name, &summary, Refused::rows(&reader))?;
    // With the trajectory on stdout the summary goes to stderr, so the pipe
    // carries one clean CSV table.
    let to_stderr = args.output.as_deref().is_some_and(|p| p.as_os_str() == "-");
    print_summary(&args.summary, name, &summary, identity, to_stderr)
}

/// What the reader refused: rows or messages, how many, and how many of
/// them for their time stamp.
pub(super) struct Refused {
    pub(super) items: &'static str,
    pub(super) count: usize,
    pub(super) time: usize,
}

impl Refused {
    /// The rows a CSV log's reader refused.
    pub(super) fn rows<R: Read>(reader: &LogReader<R>) -> Refused {
        Refused {
            items: "rows",
            count: reader.rejected,
            time: reader.rejected_in("t"),
        }
    }
}

/// Refuses a replay whose summary would not describe the log: nothing
/// navigated, or more rows refused than navigated. The reader's rules are
/// made for isolated faults, each costing its own row; when the refusals
/// outnumber the rows kept, the log is not what the reader takes it for
/// (another unit, another format) and the rows kept are a remnant, not the
/// log. A script must not take that summary for the log's: exit 1, no
/// summary, and a hint when the time steps were the cause (`t` in ms).
pub(super) fn refuse_untrusted(
    args: &Args,
    name: &str,
    summary: &Summary,
    refused: Refused,
) -> Result<(), CliError> {
    let navigated = summary.samples();
    let output = args.output.as_deref().filter(|p| p.as_os_str() != "-");
    untrusted(name, navigated, refused, Withheld::Summary).map_err(|e| match output {
        Some(out) if navigated > 0 => e.with_note(&format!(
            "{} holds the trajectory of the {navigated} samples navigated, not of the log",
            out.display()
        )),
        _ => e,
    })
}

/// What a command withholds from a log it finds [`untrusted`], for the
/// refusal's words: `run` has navigated the log and gives no summary;
/// `lint`, `diff`, `tune` and `snapshot` have only read it, and do not
/// replay it (their refusal said "so no summary is given", which they
/// never give).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Withheld {
    /// `run`'s summary.
    Summary,
    /// The scoring commands' replay.
    Replay,
}

impl Withheld {
    /// What the samples kept were, what became of a log without any, and
    /// what is not done with a remnant.
    fn words(self) -> [&'static str; 3] {
        match self {
            Withheld::Summary => [
                "navigated",
                "nothing was navigated",
                "the result is not the log's, so no summary is given",
            ],
            Withheld::Replay => [
                "kept",
                "there is nothing to replay",
                "the rows kept are not the log, so it is not replayed",
            ],
        }
    }
}

/// [`refuse_untrusted`]'s judgement of a log of which `navigated` samples
/// were kept, shared with `lint`, `diff`, `tune` and `snapshot`, which
/// score a log only where `run` would summarize it.
pub(super) fn untrusted(
    name: &str,
    navigated: usize,
    refused: Refused,
    withheld: Withheld,
) -> Result<(), CliError> {
    let [kept, nothing, remnant] = withheld.words();
    if navigated == 0 {
        return Err(CliError::Invalid(format!(
            "{name}: error: the log has a header and no usable {}; {nothing}",
            refused.items
        )));
    }
    if refused.count <= navigated {
        return Ok(());
    }
    let Refused { items, count, time } = refused;
    let mut message = format!(
        "{name}: error: {count} {items} were refused and {navigated} {kept}: with more refused than kept, {remnant}"
    );
    if 2 * time > count {
        message += &format!(
            "; {time} of them for their time: `t` must be in seconds (a log in milliseconds steps past [limits] max_time_step_s at every row)"
        );
    }
    Err(CliError::Invalid(message))
}

/// A replay that stopped early says what its output file holds: the rows
/// of the samples navigated before the stop, not the whole log.
pub(super) fn partial_output(e: CliError, args: &Args, summary: &Summary) -> CliError {
    match args.output.as_deref().filter(|p| p.as_os_str() != "-") {
        Some(out) => e.with_note(&format!(
            "{} holds the trajectory of the {} samples before the stop, not of the whole log",
            out.display(),
            summary.samples()
        )),
        None => e,
    }
}

/// Whether to read the log ([`ReadAhead`]) and write the trajectory
/// ([`flexnav_nav::write_behind::WriteBehind`]) on a second thread: a file replayed as fast as
/// it goes (a path, or stdin redirected from a file), on a machine with a
/// second core. Not stdin from a pipe, which may be a live robot whose
/// samples must not wait for a block to fill, nor `--realtime` or
/// `--watch`, which are live use.
fn reads_ahead(args: &Args) -> bool {
    let file = args.log.as_os_str() != "-" || stdin_is_a_file();
    cores() > 1 && file && !args.realtime && !args.watch
}

/// The cores this process may run on.
fn cores() -> usize {
    std::thread::available_parallelism().map_or(1, |n| n.get())
}

/// Whether stdin is a regular file (`flexnav run - < log.csv`) rather than
/// a pipe or terminal, which may be live. Where `/dev/stdin` cannot be
/// looked at, it counts as live.
fn stdin_is_a_file() -> bool {
    std::fs::metadata("/dev/stdin").is_ok_and(|m| m.is_file())
}

/// Where the shared sample loop takes samples from: a CSV log read here or
/// ahead on its own thread, or a ROS 2 bag (`ros.rs`).
pub(super) trait Samples {
    /// The next sample, lent until the next call (a [`ReadAhead`] lends it
    /// where it lies in its block, so the loop copies no sample); an error
    /// is already rendered with the log's name.
    fn next(&mut self, name: &str, strict: bool) -> Option<Result<&Sample, CliError>>;
    /// Where the last sample came from, after `LOG:` in a diagnostic.
    fn at(&self) -> String;
}

/// A refusal of the log `name`'s reader, `LOG:LINE...` as diagnostics go.
pub(super) fn in_log(name: &str, e: impl std::fmt::Display) -> CliError {
    CliError::Invalid(format!("{name}:{e}"))
}

/// A source that returns its samples by value; [`Held`] lends them to the
/// loop.
pub(super) trait OwnedSamples {
    /// The next sample; an error is already rendered with the log's name.
    fn next_owned(&mut self, name: &str, strict: bool) -> Option<Result<Sample, CliError>>;
    /// Where the last sample came from, after `LOG:` in a diagnostic.
    fn at(&self) -> String;
}

/// An [`OwnedSamples`] source with its last sample kept, to lend.
pub(super) struct Held<'a, S> {
    source: &'a mut S,
    last: Sample,
}

impl<'a, S> Held<'a, S> {
    pub(super) fn new(source: &'a mut S) -> Self {
        Held {
            source,
            last: Sample::default(),
        }
    }
}

impl<S: OwnedSamples> Samples for Held<'_, S> {
    fn next(&mut self, name: &str, strict: bool) -> Option<Result<&Sample, CliError>> {
        match self.source.next_owned(name, strict)? {
            Ok(sample) => {
                self.last = sample;
                Some(Ok(&self.last))
            }
            Err(e) => Some(Err(e)),
        }
    }
    fn at(&self) -> String {
        self.source.at()
    }
}

impl<R: Read> OwnedSamples for LogReader<R> {
    fn next_owned(&mut self, name: &str, strict: bool) -> Option<Result<Sample, CliError>> {
        Some(self.next_sample(strict)?.map_err(|e| in_log(name, e)))
    }
    fn at(&self) -> String {
        self.line().to_string()
    }
}

impl<R: Read> Samples for ReadAhead<R> {
    fn next(&mut self, name: &str, _strict: bool) -> Option<Result<&Sample, CliError>> {
        Some(self.next_in_place()?.as_ref().map_err(|e| in_log(name, e)))
    }
    fn at(&self) -> String {
        SampleSource::line(self).to_string()
    }
}

/// Where the shared sample loop writes trajectory rows: a CSV (`output.rs`)
/// or a trajectory bag (`ros.rs`).
pub(super) trait Rows {
    /// One row; `truth` is the sample when `--with-truth` asks for it.
    fn row(
        &mut self,
        e: &Estimate,
        generation: u64,
        truth: Option<&Sample>,
    ) -> Result<(), CliError>;
    /// Everything written and flushed.
    fn finish(self) -> Result<(), CliError>;
}

/// Every sample through the session into `out`: the one sample loop of
/// `run`, for logs and bags alike.
pub(super) fn sample_loop(
    args: &Args,
    name: &str,
    source: &mut impl Samples,
    mut out: impl Rows,
    session: &mut Session,
    summary: &mut Summary,
) -> Result<(), CliError> {
    let mut pace = Pacer::new(args.realtime);
    while let Some(sample) = source.next(name, args.strict) {
        let sample = sample?;
        pace.wait(sample);
        let estimate = session.step(sample);
        pace.show(sample, summary, session.generation());
        if let Some((field, v)) = non_finite_field(&estimate) {
            let t = sample.t;
            return Err(CliError::Invalid(format!(
                "{name}:{}: error: the estimate's `{field}` is {v} at t = {t}; stopping rather than writing a non-finite trajectory",
                source.at(),
            )));
        }
        summary.add(sample, &estimate);
        out.row(
            &estimate,
            session.generation(),
            args.with_truth.then_some(sample),
        )?;
    }
    out.finish()
}

/// The listed rejections, one line each, then the count of the rest.
pub(super) fn report_rejections<R: Read>(name: &str, reader: &LogReader<R>) {
    for r in &reader.rejections {
        eprintln!("{name}:{}: row skipped", r.render("warning"));
    }
    if let Some(more) = reader.unlisted_summary() {
        eprintln!("{name}: {more}");
    }
}
