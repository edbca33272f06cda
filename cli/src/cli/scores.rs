//! Logs replayed under a ruleset: the scores `flexnav diff --log` compares
//! and `flexnav snapshot` records, and the table inputs `flexnav lint --log`
//! watches. One reader and one replay, so every command scores a log alike.

use super::CliError;
use flexnav_engine::Table;
use flexnav_nav::log::{LogReader, Sample};
use flexnav_nav::navigator::{AccelInput, Binding, Mode};
use flexnav_nav::replay::replay_watched;
use flexnav_nav::robot::Robot;
use flexnav_nav::session::Session;
use flexnav_nav::trajectory::Report;
use std::path::Path;
use std::sync::Arc;

/// A log's good rows, parsed once with the robot's plausibility limits.
pub struct Log {
    /// The path as given, for messages.
    pub name: String,
    /// The accepted samples.
    pub samples: Vec<Sample>,
    /// Rows the reader rejected.
    pub rejected: usize,
    /// Whether it has encoder distances (`odo_dist`).
    pub has_encoders: bool,
}

/// Reads a whole log; an unreadable file is an I/O error, a bad header or
/// a log `flexnav run` would not summarize (no usable row, more refused
/// than kept, no IR ranges for a robot whose terrain pitch is read from
/// them) a data error naming the file. Bad rows are reported and skipped,
/// as `flexnav run` does, so every command scores a log on the same
/// samples, and only a log `run` would summarize. `robot_file` is where
/// `robot` came from, for the refusal.
pub fn read_log(path: &Path, robot: &Robot, robot_file: &Path) -> Result<Log, CliError> {
    let name = path.display().to_string();
    let file = crate::cli::open_file(path)?;
    let mut reader = LogReader::with_limits(std::io::BufReader::new(file), robot.limits)
        .map_err(|e| CliError::Invalid(format!("{name}:{e}")))?;
    if super::run::lacks_ir(robot, &reader) {
        let by = format!("the robot file {}", robot_file.display());
        let instead = "give a robot file with terrain = \"platform\" (or \"flat\")";
        return Err(super::run::ir_missing(&name, &by, instead));
    }
    let samples: Vec<_> = std::iter::from_fn(|| reader.next_sample(false))
        .filter_map(Result::ok)
        .collect();
    super::run::report_rejections(&name, &reader);
    let refused = super::run::Refused::rows(&reader);
    super::run::untrusted(&name, samples.len(), refused, super::run::Withheld::Replay)?;
    Ok(Log {
        name,
        samples,
        rejected: reader.rejected,
        has_encoders: reader.has_encoders(),
    })
}

/// Refuses a log without what `table` reads from it, in `run`'s words: a
/// ruleset reading `ae` was replayed on a log without `odo_dist` in
/// silence, and scored on an `ae` no encoder measured.
pub fn fits(log: &Log, table: &Table) -> Result<(), CliError> {
    let reads_ae = Binding::new(table.signature())
        .is_ok_and(|b| matches!(b.accel, Some(AccelInput::Encoder(_))));
    if reads_ae && !log.has_encoders {
        return Err(super::run::encoders_missing(&log.name));
    }
    Ok(())
}

/// Replays `log` in `flexnav` mode under `table` (a log that does not
/// [`fits`] it is refused); `each` sees the session after every sample.
pub fn replay(
    log: &Log,
    robot: &Robot,
    table: &Arc<Table>,
    each: impl FnMut(&Session),
) -> Result<Report, CliError> {
    fits(log, table)?;
    let mut each = each;
    replay_watched(
        &log.samples,
        robot.clone(),
        Mode::Flexnav,
        Some(table),
        |_, _, session| each(session),
    )
    .map_err(|e| CliError::Invalid(format!("{}: error: {e}", log.name)))
}

/// The summary scores a log supports, by name.
pub type Pick = fn(&Report) -> Option<f64>;

/// Every score, in the order they are printed.
pub const SCORES: [(&str, Pick); 4] = [
    ("tilt_rmse_deg", |r| r.tilt_rmse_deg),
    ("heading_rmse_deg", |r| r.heading_rmse_deg),
    ("track_rmse_m", |r| r.track_rmse_m),
    // As in `run`'s summary: only a drive with encoders whose truth returns.
    ("error_pct_of_distance", |r| {
        r.error_pct_of_distance
            .filter(|_| r.has_encoders && r.returns == Some(true))
    }),
];

/// The scores `report` has (a log without truth has none), by name.
pub fn scores(report: &Report) -> Vec<(String, f64)> {
    SCORES
        .iter()
        .filter_map(|(name, pick)| pick(report).map(|v| (name.to_string(), v)))
        .collect()
}

/// The robot `--log` needs and where it came from, or a usage error saying so.
pub fn robot_for_logs<'a>(
    robot: Option<&'a Path>,
    logs: &[impl AsRef<Path>],
) -> Result<Option<(Robot, &'a Path)>, CliError> {
    match (robot, logs.is_empty()) {
        (Some(p), _) => Ok(Some((super::builtin::load_robot(p)?, p))),
        (None, true) => Ok(None),
        (None, false) => Err(CliError::Usage(
            "error: --log needs --robot (the robot the log was recorded on)".into(),
        )),
    }
}
