//! Replaying recorded samples through a navigator: the loop that `run`,
//! `calibrate-ir` and `experiments` share.

use crate::log::{LogError, LogReader, Sample};
use crate::navigator::{Estimate, Mode, Navigator};
use crate::robot::Robot;
use crate::trajectory::{Report, Summary};
use flexnav_engine::{Scratch, Table};

/// Every good row of a log held in memory (simulated logs); the first bad
/// row is an error.
pub fn read_all(log: &[u8]) -> Result<Vec<Sample>, LogError> {
    let mut reader = LogReader::new(log)?;
    std::iter::from_fn(|| reader.next_sample(true)).collect()
}

/// Runs `samples` through a fresh navigator; `each` sees every sample with
/// its estimate. The table is needed in `flexnav` mode only.
pub fn replay(
    samples: &[Sample],
    robot: Robot,
    mode: Mode,
    table: Option<&Table>,
    mut each: impl FnMut(&Sample, &Estimate),
) -> Result<Report, String> {
    let table = table.filter(|_| mode == Mode::Flexnav);
    let mut nav = Navigator::new(robot, mode, table.map(Table::signature))?;
    let mut scratch = table.map(Scratch::new);
    let mut summary = Summary::default();
    for s in samples {
        let e = nav.step(s, table.zip(scratch.as_mut()));
        summary.add(s, &e);
        each(s, &e);
    }
    summary.note_calibration(&nav);
    Ok(summary.report())
}
