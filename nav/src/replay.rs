//! Replaying recorded samples through a navigator: the loop that
//! `calibrate-ir` and `experiments` share, over a [`Session`].

use crate::error::BindError;
use crate::log::{LogError, LogReader, Sample};
use crate::navigator::{Estimate, Mode};
use crate::robot::Robot;
use crate::session::Session;
use crate::trajectory::{Report, Summary};
use flexnav_engine::Table;
use std::sync::Arc;

/// Every good row of a log held in memory (simulated logs); the first bad
/// row is an error.
pub fn read_all(log: &[u8]) -> Result<Vec<Sample>, LogError> {
    let mut reader = LogReader::new(log)?;
    std::iter::from_fn(|| reader.next_sample(true)).collect()
}

/// Runs `samples` through a fresh navigator; `each` sees every sample with
/// its estimate. The table is needed in `flexnav` mode only; the session
/// shares it (many replays of one table copy nothing).
pub fn replay(
    samples: &[Sample],
    robot: Robot,
    mode: Mode,
    table: Option<&Arc<Table>>,
    mut each: impl FnMut(&Sample, &Estimate),
) -> Result<Report, BindError> {
    replay_watched(samples, robot, mode, table, |s, e, _| each(s, e))
}

/// [`replay`], with `each` also seeing the session after every step, for
/// callers that watch the rules at work (e.g. [`Session::table_inputs`]).
pub fn replay_watched(
    samples: &[Sample],
    robot: Robot,
    mode: Mode,
    table: Option<&Arc<Table>>,
    mut each: impl FnMut(&Sample, &Estimate, &Session),
) -> Result<Report, BindError> {
    let table = table.filter(|_| mode == Mode::Flexnav);
    let mut session = Session::new(robot, mode, table.cloned())?;
    let mut summary = Summary::default();
    for s in samples {
        let e = session.step(s);
        summary.add(s, &e);
        each(s, &e, &session);
    }
    summary.note_calibration(session.navigator());
    Ok(summary.report())
}
