//! The trajectory CSV and the run summary (their columns and fields are in README.md).

use crate::attitude::{angle_difference, attitude_error};
use crate::log::Sample;
use crate::navigator::Estimate;
use crate::number::{Line, LINE};
use crate::track_fit::TrackFit;
use serde::Serialize;
use std::io::Write;

/// The trajectory CSV header.
pub const HEADER: &str = "t,x,y,z,roll,pitch,yaw,terrain_pitch,phi_tau,theta_tau,dist,generation";

/// The columns `--with-truth` adds after [`HEADER`]: the log's truth for
/// the row, in the log's units (m, rad), empty where the row has none.
pub const TRUTH_HEADER: &str = "true_x,true_y,true_z,true_roll,true_pitch,true_yaw";

/// [`HEADER`] with each column's unit as a suffix, for readers that want
/// the header to say it (`flexnav run --header-units`); the plain header
/// stays the default because other tools read those names. The gains are
/// dimensionless and `generation` is a count, so they keep their names.
pub const UNITS_HEADER: &str =
    "t_s,x_m,y_m,z_m,roll_rad,pitch_rad,yaw_rad,terrain_pitch_rad,phi_tau,theta_tau,dist_m,generation";

/// [`TRUTH_HEADER`] with unit suffixes, as [`UNITS_HEADER`].
pub const TRUTH_UNITS_HEADER: &str =
    "true_x_m,true_y_m,true_z_m,true_roll_rad,true_pitch_rad,true_yaw_rad";

/// The trajectory header line (without its newline): with unit suffixes
/// or not, with the truth columns or not.
pub fn header(units: bool, truth: bool) -> String {
    let (main, extra) = if units {
        (UNITS_HEADER, TRUTH_UNITS_HEADER)
    } else {
        (HEADER, TRUTH_HEADER)
    };
    if truth {
        format!("{main},{extra}")
    } else {
        main.to_string()
    }
}

/// The names of a trajectory row's numbers, in [`HEADER`]'s order.
const FIELDS: [&str; 11] = [
    "t",
    "x",
    "y",
    "z",
    "roll",
    "pitch",
    "yaw",
    "terrain_pitch",
    "phi_tau",
    "theta_tau",
    "dist",
];

/// The first trajectory field of `e` that is not a finite number, by its
/// column name, with its value. The reader's limits keep every input finite
/// and plausible, so this should never fire; if it does, the run stops with
/// this instead of writing `NaN` into a trajectory others will read.
pub fn non_finite_field(e: &Estimate) -> Option<(&'static str, f64)> {
    first_non_finite(&row_numbers(e))
}

fn first_non_finite(numbers: &[f64; 11]) -> Option<(&'static str, f64)> {
    // By reference: `FIELDS.into_iter()` copied the eleven names (176
    // bytes) twice a row.
    FIELDS
        .iter()
        .zip(numbers)
        .find(|(_, v)| !v.is_finite())
        .map(|(&name, &v)| (name, v))
}

/// The numbers of `e`'s row, in [`FIELDS`]' order.
fn row_numbers(e: &Estimate) -> [f64; 11] {
    let [x, y, z] = e.position;
    let [r, p, yaw] = e.attitude;
    [
        e.t,
        x,
        y,
        z,
        r,
        p,
        yaw,
        e.terrain_pitch,
        e.phi_tau,
        e.theta_tau,
        e.distance,
    ]
}

/// Writes one trajectory row; a non-finite field is an `InvalidData` error
/// naming it, and nothing is written.
pub fn write_row(out: &mut impl Write, e: &Estimate, generation: u64) -> std::io::Result<()> {
    write_row_with(out, e, generation, None)
}

/// [`write_row`], with the sample's truth after it ([`TRUTH_HEADER`]) when
/// `truth` is given.
pub fn write_row_with(
    out: &mut impl Write,
    e: &Estimate,
    generation: u64,
    truth: Option<&Sample>,
) -> std::io::Result<()> {
    Row::new(e, generation, truth).write(out)
}

/// One trajectory row: the numbers it writes and nothing else, so that
/// handing rows to a writer thread copies a fraction of an estimate and
/// its sample.
#[derive(Debug, Clone, Copy)]
pub struct Row {
    numbers: [f64; 11],
    generation: u64,
    truth: Option<[Option<f64>; 6]>,
}

impl Row {
    /// The row of `e`, with `truth`'s columns when it is given.
    pub fn new(e: &Estimate, generation: u64, truth: Option<&Sample>) -> Row {
        let truth = truth.map(|s| {
            let pos = s.true_pos.map_or([None; 3], |p| p.map(Some));
            let att = s.true_att.map_or([None; 3], |a| a.map(Some));
            [pos[0], pos[1], pos[2], att[0], att[1], att[2]]
        });
        Row {
            numbers: row_numbers(e),
            generation,
            truth,
        }
    }

    /// Writes the row and its newline (as [`write_row_with`]), in one
    /// `write_all` unless a number needs its exponent written out; a
    /// non-finite field is an `InvalidData` error naming it, and nothing
    /// is written.
    pub fn write(&self, out: &mut impl Write) -> std::io::Result<()> {
        let mut line = Line::new(out);
        self.put(&mut line)?;
        line.finish()
    }

    /// Writes `rows` as [`Row::write`] writes each, through one buffer of
    /// `ROWS_TEXT` bytes: a block of rows zeroes one buffer and makes a
    /// `write_all` per few dozen rows, not one of each per row. A row with
    /// a non-finite number is the error, after the rows before it.
    pub fn write_all(rows: &[Row], out: &mut impl Write) -> std::io::Result<()> {
        let mut text = Line::<_, ROWS_TEXT>::with_room(out);
        for row in rows {
            if let Err(e) = row.put(&mut text) {
                text.finish()?;
                return Err(e);
            }
        }
        text.finish()
    }

    /// Appends the row and its newline to `line`, whole unless a number
    /// needs its exponent written out; nothing of it if a field is not
    /// finite (the error names it).
    fn put<W: Write, const CAP: usize>(&self, line: &mut Line<W, CAP>) -> std::io::Result<()> {
        if let Some((field, v)) = first_non_finite(&self.numbers) {
            return Err(std::io::Error::new(
                std::io::ErrorKind::InvalidData,
                format!(
                    "trajectory row at t = {}: `{field}` is {v}",
                    self.numbers[0]
                ),
            ));
        }
        // A row without exponents takes at most 11 + 1 + 6 numbers of
        // FIELD bytes of checked room: whole within LINE.
        const { assert!(18 * (crate::number::FIELD + 1) <= LINE) };
        line.make_room(LINE)?;
        line.numbers(&self.numbers, b',')?;
        line.bytes(decimal(self.generation, &mut [0u8; 20]))?;
        for v in self.truth.iter().flatten() {
            line.byte(b',')?;
            if let Some(v) = *v {
                line.number(v)?;
            }
        }
        line.byte(b'\n')
    }
}

/// Bytes [`Row::write_all`] holds before it writes them out: some thirty
/// rows (seventeen of the widest kind, with truth).
const ROWS_TEXT: usize = 8 * 1024;

/// `n` in decimal, in the end of `digits`.
fn decimal(mut n: u64, digits: &mut [u8; 20]) -> &[u8] {
    let mut k = digits.len();
    loop {
        k -= 1;
        digits[k] = b'0' + (n % 10) as u8;
        n /= 10;
        if n == 0 {
            return &digits[k..];
        }
    }
}

/// Accumulates the summary while a run goes.
#[derive(Debug, Clone, Default)]
pub struct Summary {
    samples: usize,
    first_t: Option<f64>,
    last: Estimate,
    last_truth: Option<[f64; 3]>,
    first_truth: Option<[f64; 3]>,
    encoders: bool,
    tilt_sq: f64,
    tilt_n: usize,
    heading_sq: f64,
    heading_n: usize,
    heading_offset: Option<f64>,
    /// The estimated track against the true one (a running fit: a long
    /// replay does not keep its track).
    track: TrackFit,
    /// Rows the reader rejected.
    pub rows_rejected: usize,
    /// Successful reloads.
    pub reloads: usize,
    /// How the gyro bias was calibrated (the navigator's account).
    pub calibration: String,
    /// Rule 2 bias re-estimations.
    pub bias_updates: usize,
    /// Encoder readings taken as a reset of the count, not as motion.
    pub odometer_resets: usize,
}

/// The summary as printed.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Report {
    /// Samples processed.
    pub samples: usize,
    /// Time span, s.
    pub duration_s: f64,
    /// Encoder distance, m.
    pub distance_m: f64,
    /// Final position estimate.
    #[serde(rename = "final")]
    pub final_position: Xyz,
    /// Rows the reader rejected.
    pub rows_rejected: usize,
    /// Successful reloads.
    pub reloads: usize,
    /// How the gyro bias was calibrated.
    pub calibration: String,
    /// Rule 2 bias re-estimations.
    pub bias_updates: usize,
    /// Encoder readings taken as a reset of the count, not as motion.
    pub odometer_resets: usize,
    /// Final estimate minus final truth, when the log has truth positions
    /// and encoder distances (without them no position is estimated).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub return_error: Option<Xy>,
    /// hypot(return error) / distance, %.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub error_pct_of_distance: Option<f64>,
    /// RMS inclination error over rows with truth attitude, deg.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub tilt_rmse_deg: Option<f64>,
    /// RMS heading error (the error rotation's turn about the vertical,
    /// its value at the first scored row removed), deg.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub heading_rmse_deg: Option<f64>,
    /// RMS horizontal track error after the best 2-D rigid alignment, m
    /// (with encoder distances, as `return_error`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub track_rmse_m: Option<f64>,
    /// Whether the log had encoder distances (else `distance_m` is no
    /// measurement, and a summary leaves it out).
    #[serde(skip)]
    pub has_encoders: bool,
    /// Whether the truth returns to its start (`None` without truth
    /// positions): else the final error is no return error.
    #[serde(skip)]
    pub returns: Option<bool>,
}

/// A point.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Xyz {
    /// East, m.
    pub x: f64,
    /// North, m.
    pub y: f64,
    /// Up, m.
    pub z: f64,
}

/// A horizontal difference.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Xy {
    /// East, m.
    pub x: f64,
    /// North, m.
    pub y: f64,
}

impl Summary {
    /// Adds one sample and its estimate.
    pub fn add(&mut self, s: &Sample, e: &Estimate) {
        self.samples += 1;
        self.first_t.get_or_insert(s.t);
        self.last = *e;
        self.encoders |= s.odo_dist.is_some();
        let scored = s.movement.unwrap_or(true);
        if let Some(p) = s.true_pos {
            self.last_truth = Some(p);
            self.first_truth.get_or_insert(p);
            self.track.add([e.position[0], e.position[1]], [p[0], p[1]]);
        }
        if let (Some(a), true) = (s.true_att, scored) {
            let (tilt, heading) = attitude_error(e.attitude, a);
            self.tilt_sq += tilt * tilt;
            self.tilt_n += 1;
            let offset = *self.heading_offset.get_or_insert(heading);
            let h = angle_difference(heading, offset);
            self.heading_sq += h * h;
            self.heading_n += 1;
        }
    }

    /// Samples added so far.
    pub fn samples(&self) -> usize {
        self.samples
    }

    /// Records how the navigator's gyro bias was obtained, at the end of a run.
    pub fn note_calibration(&mut self, nav: &crate::navigator::Navigator) {
        self.calibration = nav.calibration().to_string();
        self.bias_updates = nav.bias_updates;
        self.odometer_resets = nav.odometer_resets;
    }

    /// The report.
    pub fn report(&self) -> Report {
        let e = &self.last;
        let rms = |sq: f64, n: usize| (n > 0).then(|| (sq / n as f64).sqrt().to_degrees());
        // Without encoder distance the estimator never moves the position
        // off the origin: scoring it would score nothing.
        let positioned = self.encoders;
        let return_error = self.last_truth.filter(|_| positioned).map(|t| Xy {
            x: e.position[0] - t[0],
            y: e.position[1] - t[1],
        });
        Report {
            samples: self.samples,
            duration_s: self.first_t.map_or(0.0, |t0| e.t - t0),
            distance_m: e.distance,
            final_position: Xyz {
                x: e.position[0],
                y: e.position[1],
                z: e.position[2],
            },
            rows_rejected: self.rows_rejected,
            reloads: self.reloads,
            calibration: self.calibration.clone(),
            bias_updates: self.bias_updates,
            odometer_resets: self.odometer_resets,
            error_pct_of_distance: return_error
                .filter(|_| e.distance > 0.0)
                .map(|r| 100.0 * r.x.hypot(r.y) / e.distance),
            return_error,
            tilt_rmse_deg: rms(self.tilt_sq, self.tilt_n),
            heading_rmse_deg: rms(self.heading_sq, self.heading_n),
            track_rmse_m: self.track.rmse_m().filter(|_| positioned),
            has_encoders: self.encoders,
            returns: self.returns(),
        }
    }

    /// Whether the truth ends where it started, so the final error is a
    /// return error (Eq. 31). "Where it started" is within 1 m, or 1 % of
    /// the distance driven on a long drive: an operator parks a robot back
    /// on its start mark to well under a metre, and a drive that ends
    /// farther away was not meant to return.
    fn returns(&self) -> Option<bool> {
        let (a, b) = (self.first_truth?, self.last_truth?);
        let gap_m = (b[0] - a[0]).hypot(b[1] - a[1]);
        Some(gap_m <= 1.0_f64.max(0.01 * self.last.distance))
    }
}

impl Report {
    /// The first summary field that is not a finite number (JSON would
    /// print it as `null`, text as `NaN`), with its name.
    pub fn non_finite_field(&self) -> Option<(&'static str, f64)> {
        let f = &self.final_position;
        let r = self.return_error;
        [
            ("duration_s", Some(self.duration_s)),
            ("distance_m", Some(self.distance_m)),
            ("final.x", Some(f.x)),
            ("final.y", Some(f.y)),
            ("final.z", Some(f.z)),
            ("return_error.x", r.map(|r| r.x)),
            ("return_error.y", r.map(|r| r.y)),
            ("error_pct_of_distance", self.error_pct_of_distance),
            ("tilt_rmse_deg", self.tilt_rmse_deg),
            ("heading_rmse_deg", self.heading_rmse_deg),
            ("track_rmse_m", self.track_rmse_m),
        ]
        .into_iter()
        .find_map(|(name, v)| v.filter(|v| !v.is_finite()).map(|v| (name, v)))
    }

    /// Human-readable lines, in m and deg throughout; only what the log
    /// supports (no distance without encoders, no return error on a drive
    /// that does not return, no track error without truth positions).
    pub fn text(&self) -> String {
        let mut out = format!(
            "samples {}  duration {:.2} s  rejected rows {}  reloads {}\n",
            self.samples, self.duration_s, self.rows_rejected, self.reloads
        );
        if self.has_encoders {
            out.push_str(&format!("distance {:.3} m (encoders)\n", self.distance_m));
        }
        let f = &self.final_position;
        out.push_str(&format!(
            "final position x {:.4} m  y {:.4} m  z {:.4} m\n",
            f.x, f.y, f.z
        ));
        out.push_str(&format!(
            "gyro bias: {}; Rule 2 updates {}\n",
            self.calibration, self.bias_updates
        ));
        if self.odometer_resets > 0 {
            out.push_str(&format!(
                "odometer resets {} (each counted on from its new reading, not as motion)\n",
                self.odometer_resets
            ));
        }
        if let Some(r) = self.return_error {
            let what = if self.returns == Some(true) {
                "return error"
            } else {
                "final position error (the drive does not return to its start)"
            };
            out.push_str(&format!("{what} x {:.4} m  y {:.4} m", r.x, r.y));
            match self.error_pct_of_distance.filter(|_| self.has_encoders) {
                Some(p) if self.returns == Some(true) => {
                    out.push_str(&format!("  ({p:.3} % of distance)\n"))
                }
                _ => out.push('\n'),
            }
        }
        if let Some(t) = self.tilt_rmse_deg {
            out.push_str(&format!("tilt RMS error {t:.3} deg\n"));
        }
        if let Some(h) = self.heading_rmse_deg {
            out.push_str(&format!("heading RMS error {h:.3} deg\n"));
        }
        if let Some(a) = self.track_rmse_m {
            out.push_str(&format!("track error after 2-D alignment {a:.3} m RMS\n"));
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The writer's test rows, with wide truth numbers (1e30 m is written
    /// out digit by digit) on the rows that have truth.
    fn rows(n: usize) -> Vec<Row> {
        crate::write_behind::tests::estimates(n)
            .into_iter()
            .enumerate()
            .map(|(i, (e, s))| {
                let s = s.map(|s| Sample {
                    true_pos: Some([s.t, -s.t, 1e30 * s.t]),
                    true_att: (i % 4 == 0).then_some([0.1, -0.2, s.t]),
                    ..s
                });
                Row::new(&e, 1 + i as u64 / 50, s.as_ref())
            })
            .collect()
    }

    fn one_by_one(rows: &[Row]) -> (Vec<u8>, Option<String>) {
        let mut text = Vec::new();
        let error = rows.iter().find_map(|r| r.write(&mut text).err());
        (text, error.map(|e| e.to_string()))
    }

    #[test]
    fn a_block_of_rows_is_the_rows_written_one_by_one() {
        // Enough rows to go out in several parts, with long truth numbers.
        let rows = rows(300);
        let mut block = Vec::new();
        Row::write_all(&rows, &mut block).expect("written");
        assert!(block.len() > 3 * ROWS_TEXT, "{}", block.len());
        assert_eq!(block, one_by_one(&rows).0);
    }

    #[test]
    fn a_row_that_is_not_finite_stops_the_block_after_the_rows_before_it() {
        let mut rows = rows(100);
        rows[60].numbers[2] = f64::NAN;
        let mut block = Vec::new();
        let error = Row::write_all(&rows, &mut block).expect_err("a NaN");
        let (text, expected) = one_by_one(&rows[..61]);
        assert_eq!(Some(error.to_string()), expected);
        assert!(error.to_string().contains("`y` is NaN"), "{error}");
        assert_eq!(block, text);
        assert_eq!(block.iter().filter(|&&b| b == b'\n').count(), 60);
    }
}
