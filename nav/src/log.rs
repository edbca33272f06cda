//! The sensor log (DESIGN.md section 5), read as a stream: one row at a time,
//! never the whole file. Empty cells are "no reading"; bad rows are rejected
//! with their line number and counted (or end the run under `strict`), and
//! never reach the estimator.

use std::fmt;
use std::io::Read;

/// One row of the log. `None` is "no reading at this row".
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Sample {
    /// Time, s.
    pub t: f64,
    /// Body angular rates, rad/s (raw: bias not removed).
    pub gyro: [f64; 3],
    /// Specific force, m/s²; `acc_z` may be absent.
    pub acc: [Option<f64>; 3],
    /// Cumulative encoder distance, m.
    pub odo_dist: Option<f64>,
    /// Downward IR ranges, m.
    pub ir_front: Option<f64>,
    /// Downward IR ranges, m.
    pub ir_rear: Option<f64>,
    /// Truth position, nav frame, m.
    pub true_pos: Option<[f64; 3]>,
    /// Truth attitude (roll, pitch, yaw), rad.
    pub true_att: Option<[f64; 3]>,
    /// Truth terrain pitch, rad.
    pub true_terrain_pitch: Option<f64>,
    /// Extra column `wheel_yaw_rate`, rad/s (Husky baseline).
    pub wheel_yaw_rate: Option<f64>,
    /// Extra column `movement` (BROAD's scoring mask).
    pub movement: Option<bool>,
}

/// Why a row (or the whole log) was refused.
#[derive(Debug, Clone, PartialEq)]
pub struct LogError {
    /// 1-based line in the file (the header is line 1).
    pub line: usize,
    /// Column, when one is to blame.
    pub column: Option<String>,
    /// What is wrong.
    pub message: String,
}

impl fmt::Display for LogError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match &self.column {
            Some(c) => write!(f, "line {}: column `{c}`: {}", self.line, self.message),
            None => write!(f, "line {}: {}", self.line, self.message),
        }
    }
}

const REQUIRED: &[&str] = &["t", "gyro_x", "gyro_y", "gyro_z", "acc_x", "acc_y"];

/// Column positions of the schema's fields in this log.
#[derive(Debug, Clone, Default)]
struct Columns {
    t: usize,
    gyro: [usize; 3],
    acc: [Option<usize>; 3],
    odo: Option<usize>,
    ir_front: Option<usize>,
    ir_rear: Option<usize>,
    true_pos: [Option<usize>; 3],
    true_att: [Option<usize>; 3],
    terrain: Option<usize>,
    wheel_yaw_rate: Option<usize>,
    movement: Option<usize>,
}

/// A streaming reader of sensor logs.
pub struct LogReader<R: Read> {
    csv: csv::Reader<R>,
    columns: Columns,
    names: Vec<String>,
    record: csv::StringRecord,
    last_t: Option<f64>,
    /// Rows refused so far.
    pub rejected: usize,
    /// The first few refusals, for the report.
    pub rejections: Vec<LogError>,
}

impl<R: Read> fmt::Debug for LogReader<R> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("LogReader")
            .field("columns", &self.names)
            .field("rejected", &self.rejected)
            .finish()
    }
}

impl<R: Read> LogReader<R> {
    /// Reads the header; a missing required column is an error naming it.
    pub fn new(input: R) -> Result<Self, LogError> {
        let mut csv = csv::ReaderBuilder::new().flexible(true).from_reader(input);
        let header = csv
            .headers()
            .map_err(|e| LogError {
                line: 1,
                column: None,
                message: e.to_string(),
            })?
            .clone();
        let names: Vec<String> = header.iter().map(|h| h.trim().to_string()).collect();
        let find = |n: &str| names.iter().position(|h| h == n);
        let missing: Vec<&str> = REQUIRED
            .iter()
            .copied()
            .filter(|n| find(n).is_none())
            .collect();
        if !missing.is_empty() {
            return Err(LogError {
                line: 1,
                column: None,
                message: format!("missing required column(s) {}", missing.join(", ")),
            });
        }
        let req = |n: &str| find(n).unwrap_or(0);
        let columns = Columns {
            t: req("t"),
            gyro: [req("gyro_x"), req("gyro_y"), req("gyro_z")],
            acc: [find("acc_x"), find("acc_y"), find("acc_z")],
            odo: find("odo_dist"),
            ir_front: find("ir_front"),
            ir_rear: find("ir_rear"),
            true_pos: [find("true_x"), find("true_y"), find("true_z")],
            true_att: [find("true_roll"), find("true_pitch"), find("true_yaw")],
            terrain: find("true_terrain_pitch"),
            wheel_yaw_rate: find("wheel_yaw_rate"),
            movement: find("movement"),
        };
        Ok(LogReader {
            csv,
            columns,
            names,
            // Room for any sane row up front, so reading never grows it per sample.
            record: csv::StringRecord::with_capacity(1024, header.len()),
            last_t: None,
            rejected: 0,
            rejections: Vec::new(),
        })
    }

    /// Whether the log has encoder distances.
    pub fn has_encoders(&self) -> bool {
        self.columns.odo.is_some()
    }

    /// The next good row; bad rows are counted and skipped, or returned as
    /// errors when `strict`. `None` at the end of the log.
    pub fn next_sample(&mut self, strict: bool) -> Option<Result<Sample, LogError>> {
        loop {
            let line = self.csv.position().line() as usize;
            match self.csv.read_record(&mut self.record) {
                Ok(false) => return None,
                Ok(true) => {}
                Err(e) => {
                    let err = LogError {
                        line,
                        column: None,
                        message: e.to_string(),
                    };
                    if strict {
                        return Some(Err(err));
                    }
                    self.reject(err);
                    continue;
                }
            }
            let line = self.record.position().map_or(line, |p| p.line() as usize);
            match self.parse(line) {
                Ok(s) => {
                    self.last_t = Some(s.t);
                    return Some(Ok(s));
                }
                Err(e) if strict => return Some(Err(e)),
                Err(e) => self.reject(e),
            }
        }
    }

    fn reject(&mut self, e: LogError) {
        self.rejected += 1;
        if self.rejections.len() < 20 {
            self.rejections.push(e);
        }
    }

    fn parse(&self, line: usize) -> Result<Sample, LogError> {
        if self.record.len() < self.names.len() {
            return Err(LogError {
                line,
                column: None,
                message: format!(
                    "{} cells, the header has {} (truncated line?)",
                    self.record.len(),
                    self.names.len()
                ),
            });
        }
        let c = &self.columns;
        let t = self.required(line, c.t)?;
        if let Some(last) = self.last_t {
            if t <= last {
                return Err(LogError {
                    line,
                    column: Some("t".into()),
                    message: format!("time {t} does not increase (previous row: {last})"),
                });
            }
        }
        let mut s = Sample {
            t,
            ..Sample::default()
        };
        for k in 0..3 {
            s.gyro[k] = self.required(line, c.gyro[k])?;
            s.acc[k] = self.optional(line, c.acc[k])?;
        }
        if s.acc[0].is_none() || s.acc[1].is_none() {
            return Err(LogError {
                line,
                column: Some("acc_x/acc_y".into()),
                message: "no accelerometer reading".into(),
            });
        }
        s.odo_dist = self.optional(line, c.odo)?;
        s.ir_front = self.optional(line, c.ir_front)?;
        s.ir_rear = self.optional(line, c.ir_rear)?;
        s.true_pos = self.triple(line, c.true_pos)?;
        s.true_att = self.triple(line, c.true_att)?;
        s.true_terrain_pitch = self.optional(line, c.terrain)?;
        s.wheel_yaw_rate = self.optional(line, c.wheel_yaw_rate)?;
        s.movement = self.optional(line, c.movement)?.map(|v| v != 0.0);
        Ok(s)
    }

    fn cell(&self, col: usize) -> &str {
        // Trimmed here, not by the csv reader: its trimming copies every record.
        self.record.get(col).unwrap_or("").trim()
    }

    fn required(&self, line: usize, col: usize) -> Result<f64, LogError> {
        self.optional(line, Some(col))?.ok_or_else(|| LogError {
            line,
            column: Some(self.names[col].clone()),
            message: "empty, but this column is required".into(),
        })
    }

    fn optional(&self, line: usize, col: Option<usize>) -> Result<Option<f64>, LogError> {
        let Some(col) = col else { return Ok(None) };
        let text = self.cell(col);
        if text.is_empty() {
            return Ok(None);
        }
        let bad = |message: String| LogError {
            line,
            column: Some(self.names[col].clone()),
            message,
        };
        let v: f64 = text
            .parse()
            .map_err(|_| bad(format!("`{text}` is not a number")))?;
        if !v.is_finite() {
            return Err(bad(format!("`{text}` is not finite")));
        }
        Ok(Some(v))
    }

    fn triple(&self, line: usize, cols: [Option<usize>; 3]) -> Result<Option<[f64; 3]>, LogError> {
        let v = [
            self.optional(line, cols[0])?,
            self.optional(line, cols[1])?,
            self.optional(line, cols[2])?,
        ];
        Ok(match v {
            [Some(a), Some(b), Some(c)] => Some([a, b, c]),
            [Some(a), Some(b), None] => Some([a, b, f64::NAN]),
            _ => None,
        })
    }
}
