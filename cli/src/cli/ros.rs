//! `flexnav run` on a ROS 2 bag (`BAG.mcap`, by extension) or into one
//! (`-o TRAJ.mcap`): the same session and summary as a CSV log, with the
//! bag read through `flexnav_nav::ros` and refused messages reported by
//! topic, number and log time.

use super::run::{self, Args, DEFAULT_IMU_RULES, DEFAULT_RULES};
use super::CliError;
use flexnav_nav::log::{LogReader, Sample};
use flexnav_nav::navigator::Estimate;
use flexnav_nav::navigator::Mode;
use flexnav_nav::robot::Robot;
use flexnav_nav::ros::output::TrajectoryBag;
use flexnav_nav::ros::{BagError, BagReader};
use flexnav_nav::session::Session;
use flexnav_nav::trajectory::Summary;
use std::fs::File;
use std::io::{BufReader, BufWriter, Read};
use std::path::{Path, PathBuf};

/// Whether this run reads or writes a bag.
pub(super) fn wants(args: &Args) -> bool {
    is_mcap(&args.log) || args.output.as_deref().is_some_and(is_mcap)
}

fn is_mcap(p: &Path) -> bool {
    p.extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("mcap"))
}

/// Where the samples come from.
enum Source {
    // Both boxed (one allocation a run): the readers differ in size by
    // more than clippy's large_enum_variant allows.
    Csv(Box<LogReader<Box<dyn Read + Send>>>),
    Bag(Box<BagReader<BufReader<File>>>),
}

impl Source {
    fn open(args: &Args, name: &str, robot: &Robot) -> Result<Source, CliError> {
        if !is_mcap(&args.log) {
            return run::open_log(&args.log, name, robot.limits).map(|r| Source::Csv(Box::new(r)));
        }
        let robot_name = args
            .robot
            .as_ref()
            .map_or("the default robot".to_string(), |p| p.display().to_string());
        let Some(config) = robot.ros.clone() else {
            return Err(CliError::Usage(format!(
                "{robot_name}: error: no [ros] section: a bag needs `[ros] imu_topic` (and `odometry_topic`, `fix_topic`, `imu_mounting`) to say which topic is which; `flexnav inspect {name}` lists them"
            )));
        };
        flexnav_nav::ros::open(&args.log, config, robot.limits)
            .map(|r| Source::Bag(Box::new(r)))
            .map_err(|e| bag_error(name, e))
    }

    fn has_encoders(&self) -> bool {
        match self {
            Source::Csv(r) => r.has_encoders(),
            Source::Bag(r) => r.has_encoders(),
        }
    }
}

impl run::OwnedSamples for Source {
    fn next_owned(&mut self, name: &str, strict: bool) -> Option<Result<Sample, CliError>> {
        match self {
            Source::Csv(r) => r.next_owned(name, strict),
            Source::Bag(r) => Some(r.next_sample(strict)?.map_err(|e| bag_error(name, e))),
        }
    }

    /// Where the last sample came from, for an error about it.
    fn at(&self) -> String {
        match self {
            Source::Csv(r) => r.line().to_string(),
            Source::Bag(r) => format!(" after message {}", r.messages_read()),
        }
    }
}

impl Source {
    fn rejected(&self) -> usize {
        match self {
            Source::Csv(r) => r.rejected,
            Source::Bag(r) => r.rejected,
        }
    }

    /// The refused rows or messages, then the count of the rest.
    fn report(&self, name: &str) {
        let Source::Bag(r) = self else {
            if let Source::Csv(r) = self {
                run::report_rejections(name, r);
            }
            return;
        };
        for rejection in &r.rejections {
            eprintln!("{name}:{rejection}: message skipped");
        }
        if let Some(more) = r.unlisted_summary() {
            eprintln!("{name}: {more}");
        }
        if let Some(why) = &r.truncated {
            eprintln!("{name}: warning: {why}");
        }
    }
}

fn bag_error(name: &str, e: BagError) -> CliError {
    match e {
        BagError::Io(_) => CliError::Usage(format!("{name}: error: {e}")),
        _ => CliError::Invalid(format!("{name}: error: {e}")),
    }
}

/// Where the estimates go.
enum Sink {
    /// A trajectory CSV (or none), as `run` writes it.
    Csv(run::Trajectory),
    Bag(Box<TrajectoryBag<BufWriter<File>>>, PathBuf),
}

impl Sink {
    fn open(args: &Args) -> Result<Sink, CliError> {
        let Some(p) = args.output.as_deref().filter(|p| is_mcap(p)) else {
            return run::Trajectory::open(args).map(Sink::Csv);
        };
        let shown = p.display();
        let file = File::create(p)
            .map_err(|e| CliError::Usage(format!("{shown}: error: cannot write: {e}")))?;
        let bag = TrajectoryBag::new(BufWriter::new(file))
            .map_err(|e| CliError::Usage(format!("{shown}: error: {e}")))?;
        Ok(Sink::Bag(Box::new(bag), p.to_path_buf()))
    }
}

impl run::Rows for Sink {
    fn row(
        &mut self,
        e: &Estimate,
        generation: u64,
        truth: Option<&Sample>,
    ) -> Result<(), CliError> {
        match self {
            Sink::Csv(t) => t.row(e, generation, truth),
            Sink::Bag(bag, p) => bag
                .write(e)
                .map_err(|err| CliError::Usage(format!("{}: error: {err}", p.display()))),
        }
    }

    fn finish(self) -> Result<(), CliError> {
        match self {
            Sink::Csv(t) => t.finish(),
            Sink::Bag(bag, p) => bag
                .finish()
                .map_err(|err| CliError::Usage(format!("{}: error: {err}", p.display()))),
        }
    }
}

/// `flexnav run` when a bag is read or written.
pub(super) fn run(args: &Args) -> Result<u8, CliError> {
    if args.with_truth {
        return Err(CliError::Usage(
            "error: --with-truth writes a CSV log's truth columns; a bag's fixes are not written beside the trajectory".into(),
        ));
    }
    let robot = run::robot(args)?;
    let (mode, name) = run::mode_and_name(args)?;
    let source = Source::open(args, &name, &robot)?;
    let has_encoders = source.has_encoders();
    let rules_path = rules_path(args, &robot, mode, has_encoders, &name);
    let loaded = if mode == Mode::Flexnav {
        Some(super::builtin::load_rules(&rules_path)?)
    } else {
        None
    };
    let identity = run::Identity::new(args, loaded.as_ref(), &rules_path);
    let (session, _watch) = run::session(args, robot, mode, loaded, &rules_path, has_encoders)?;
    if session.navigator().needs_encoders() && !has_encoders {
        return Err(CliError::Invalid(format!(
            "{name}: error: the ruleset reads `ae` (encoder acceleration) but the log has no encoder distance (no `odo_dist`, or no [ros] odometry_topic); use an IMU-only ruleset such as {DEFAULT_IMU_RULES}"
        )));
    }
    replay(args, &name, source, session, &identity)
}

fn rules_path(args: &Args, robot: &Robot, mode: Mode, has_encoders: bool, name: &str) -> PathBuf {
    args.rules.clone().or_else(|| robot.rules.clone()).unwrap_or_else(|| {
        if has_encoders || mode != Mode::Flexnav {
            PathBuf::from(DEFAULT_RULES)
        } else {
            eprintln!("{name}: note: no encoder distance, so the IMU-only ruleset {DEFAULT_IMU_RULES}");
            PathBuf::from(DEFAULT_IMU_RULES)
        }
    })
}

fn replay(
    args: &Args,
    name: &str,
    mut source: Source,
    mut session: Session,
    identity: &run::Identity,
) -> Result<u8, CliError> {
    let mut summary = Summary::default();
    let sink = Sink::open(args)?;
    let mut held = run::Held::new(&mut source);
    let looped = run::sample_loop(args, name, &mut held, sink, &mut session, &mut summary);
    source.report(name);
    looped.map_err(|e| run::partial_output(e, args, &summary))?;
    summary.reloads = session.generation() as usize - 1;
    summary.rows_rejected = source.rejected();
    summary.note_calibration(session.navigator());
    let refused = match &source {
        Source::Csv(r) => run::Refused::rows(r),
        Source::Bag(r) => run::Refused {
            items: "IMU messages",
            count: r.rejected_imu(),
            time: 0,
        },
    };
    run::refuse_untrusted(args, name, &summary, refused)?;
    let to_stderr = args.output.as_deref().is_some_and(|p| p.as_os_str() == "-");
    run::print_summary(&args.summary, name, &summary, identity, to_stderr)
}
