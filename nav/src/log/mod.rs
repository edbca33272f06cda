//! The sensor log (its columns: README.md, "Sensor log"), read as a stream: one row at a time,
//! never the whole file. Empty cells are "no reading"; bad rows are rejected
//! with their line number and counted (or end the run under `strict`), and
//! never reach the estimator.
//!
//! A row is bad when a cell does not parse, is not finite or is past its
//! column's plausibility limit ([`Limits`]), when it has fewer or more cells
//! than the header, or when it is out of order:
//!
//! - Time must increase past the last *accepted* row, so a stamp that jumps
//!   back costs its own row only.
//! - A row more than `max_time_step_s` after the last accepted row is
//!   accepted only if the next row follows it by (0, `max_time_step_s`]: a
//!   real dropout is followed by rows at the usual rate, a corrupt stamp
//!   (`1e6` among seconds) by a row back at the old time, which is then
//!   judged instead. The very first row is the outlier when the next is more
//!   than a step ahead of it (a first `0` before Unix times) or behind it.
//!   An unconfirmed jump at the end of the log is rejected. The rule is
//!   `timeline.rs`'s, which the bag reader's IMU stamps share; the reader
//!   holds at most that one parsed row ahead.
//! - `odo_dist` may move by at most `odo_step_m` from the last accepted
//!   reading or from the previous row's reading: a spike costs its own row,
//!   and an odometer reset costs one row instead of the rest of the log.

use crate::limits::{Bound, Limits};
use crate::timeline::{Step, Timeline, Words};
use rows::{HeaderError, Rows};
use std::fmt;
use std::io::Read;

// The row splitter, public only under the `unstable` feature (for the
// fuzz target that holds it against the csv crate).
#[cfg(feature = "unstable")]
pub mod rows;
#[cfg(not(feature = "unstable"))]
mod rows;

mod fast;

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
    /// 1-based byte column of the offending cell in its line, when known.
    pub position: Option<usize>,
    /// What is wrong.
    pub message: String,
}

impl std::error::Error for LogError {}

impl LogError {
    /// `LINE[:COL]: SEVERITY: [column `c`: ]message`, like every other
    /// diagnostic, so editors jump to the cell; the reader's user puts the
    /// file name in front. A skipped row is a `warning` (the run goes on),
    /// the same row under `--strict` an `error`.
    pub fn render(&self, severity: &str) -> String {
        let at = match self.position {
            Some(col) => format!("{}:{col}", self.line),
            None => self.line.to_string(),
        };
        match &self.column {
            Some(c) => format!("{at}: {severity}: column `{c}`: {}", self.message),
            None => format!("{at}: {severity}: {}", self.message),
        }
    }
}

impl fmt::Display for LogError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.render("error"))
    }
}

/// How a refusal of the time order names a row (`timeline.rs`).
const ROW_WORDS: Words = Words {
    item: "row",
    time: "time",
};

const REQUIRED: &[&str] = &["t", "gyro_x", "gyro_y", "gyro_z", "acc_x", "acc_y"];

/// Why [`LogReader::assemble`] refuses a row when every number in it is
/// good by itself.
enum Refusal {
    /// A required column (its index) is empty.
    Empty(usize),
    /// Neither `acc_x` nor `acc_y` has a reading.
    NoAccelerometer,
}

/// The rejections listed one by one; the rest are counted by column.
pub(crate) const LISTED: usize = 20;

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

/// What the last accepted rows left behind for the order checks.
#[derive(Debug, Clone, Copy)]
struct Order {
    time: Timeline,
    last_odo: Option<f64>,
    prev_odo: Option<f64>,
}

/// A streaming reader of sensor logs.
pub struct LogReader<R: Read> {
    /// The rows as bytes: rows are ASCII almost always, and reading them as
    /// text would check every row's UTF-8 (see [`Self::text_check`]).
    rows: Rows<R>,
    columns: Columns,
    names: Vec<String>,
    limits: Limits,
    order: Order,
    /// A row read ahead to confirm a time jump, not yet order-checked (or,
    /// under `strict`, the error reading it gave).
    pending: Option<Result<(usize, Sample), LogError>>,
    line: usize,
    /// Rows refused so far.
    pub rejected: usize,
    /// The first few refusals, for the report.
    pub rejections: Vec<LogError>,
    /// Refusals past the listed ones, counted by column (`row` for none).
    unlisted: Vec<(String, usize)>,
    /// A plain row's numbers by column, read in one pass (`fast.rs`).
    values: Vec<Option<f64>>,
    /// Whether rows may be read in one pass (always, but for the check
    /// that holds that way against the cell-by-cell one: `check`).
    one_pass: bool,
    /// Rows read in one pass so far (`check` makes sure the way is taken).
    read_in_one_pass: usize,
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
    /// Reads the header with the default [`Limits`].
    pub fn new(input: R) -> Result<Self, LogError> {
        Self::with_limits(input, Limits::default())
    }

    /// Reads the header; a missing required column or a column named twice
    /// is an error naming it. Rows are held to `limits`.
    pub fn with_limits(input: R, limits: Limits) -> Result<Self, LogError> {
        let (rows, header) = Rows::new(input).map_err(|e| {
            let position = match e {
                HeaderError::NotText { position, .. } => Some(position),
                HeaderError::OpenQuote(open) => Some(open.position),
                HeaderError::Io(_) => None,
            };
            LogError {
                position,
                ..header_error(None, e.to_string())
            }
        })?;
        let names: Vec<String> = header.iter().map(|h| h.trim().to_string()).collect();
        check_duplicates(&names)?;
        let columns = columns(&names)?;
        Ok(LogReader {
            rows,
            columns,
            limits,
            order: Order {
                time: Timeline::new(limits.max_time_step_s),
                last_odo: None,
                prev_odo: None,
            },
            pending: None,
            line: 1,
            rejected: 0,
            rejections: Vec::new(),
            unlisted: Vec::new(),
            values: vec![None; names.len()],
            one_pass: true,
            read_in_one_pass: 0,
            names,
        })
    }

    /// Whether the header has a column of this name.
    pub fn has_column(&self, name: &str) -> bool {
        self.names.iter().any(|n| n == name)
    }

    /// Whether the log has encoder distances.
    pub fn has_encoders(&self) -> bool {
        self.columns.odo.is_some()
    }

    /// The line of the sample `next_sample` returned last (1 before any).
    pub fn line(&self) -> usize {
        self.line
    }

    /// The line closing a report of the listed rejections, when there were
    /// more than those: `... and N more rejected rows (by column: t 3, ...)`.
    pub fn unlisted_summary(&self) -> Option<String> {
        more_rejected(
            self.rejected - self.rejections.len(),
            &self.unlisted,
            "rows",
            "column",
        )
    }

    /// Rows rejected for `column` (a refusal of the whole row counts as
    /// `row`), listed or not.
    pub fn rejected_in(&self, column: &str) -> usize {
        let listed = self.rejections.iter();
        let listed = listed.filter(|e| e.column.as_deref().unwrap_or("row") == column);
        let unlisted = self.unlisted.iter().filter(|(c, _)| c == column);
        listed.count() + unlisted.map(|(_, n)| n).sum::<usize>()
    }

    /// Forgets the rows rejected after the first `rejected`: the reader was
    /// read ahead of a navigator that stopped before it reached them. The
    /// listed ones are the first; which columns the unlisted rest were
    /// refused for is not kept by row, so their count stays without it.
    pub(crate) fn forget_rejections_after(&mut self, rejected: usize) {
        if rejected >= self.rejected {
            return;
        }
        self.rejections.truncate(rejected);
        self.unlisted.clear();
        self.rejected = rejected;
    }

    /// The next good row; bad rows are counted and skipped, or returned as
    /// errors when `strict`. `None` at the end of the log.
    pub fn next_sample(&mut self, strict: bool) -> Option<Result<Sample, LogError>> {
        loop {
            let next = match self.pending.take() {
                Some(p) => p,
                None => self.next_parsed(strict)?,
            };
            let (line, s) = match next {
                Ok(p) => p,
                Err(e) => return Some(Err(e)),
            };
            match self.check_order(line, &s, strict) {
                Ok(()) => {
                    self.accept(line, &s);
                    return Some(Ok(s));
                }
                Err(e) if strict => return Some(Err(e)),
                Err(e) => self.reject(e),
            }
        }
    }

    fn accept(&mut self, line: usize, s: &Sample) {
        self.line = line;
        self.order.time.accept(s.t);
        if s.odo_dist.is_some() {
            self.order.last_odo = s.odo_dist;
        }
    }

    /// The next row that parses, before the order checks; rows that do not
    /// parse are rejected here (or returned, when `strict`).
    fn next_parsed(&mut self, strict: bool) -> Option<Result<(usize, Sample), LogError>> {
        loop {
            let parsed = match self.rows.next_row() {
                Ok(false) => return None,
                Ok(true) => {
                    let line = self.rows.line();
                    if let Some(s) = self.one_pass_sample() {
                        self.read_in_one_pass += 1;
                        return Some(Ok((line, s)));
                    }
                    self.rows.split();
                    self.quote_check(line)
                        .and_then(|()| self.text_check(line))
                        .and_then(|()| self.parse(line).map(|s| (line, s)))
                }
                Err(e) => Err(LogError {
                    line: self.rows.next_line_number(),
                    column: None,
                    position: None,
                    message: e.to_string(),
                }),
            };
            match parsed {
                Ok(p) => return Some(Ok(p)),
                Err(e) if strict => return Some(Err(e)),
                Err(e) => self.reject(e),
            }
        }
    }

    fn reject(&mut self, e: LogError) {
        self.rejected += 1;
        if self.rejections.len() < LISTED {
            self.rejections.push(e);
            return;
        }
        let column = e.column.as_deref().unwrap_or("row");
        match self.unlisted.iter_mut().find(|(c, _)| c == column) {
            Some((_, n)) => *n += 1,
            None => self.unlisted.push((column.to_string(), 1)),
        }
    }

    /// Time and odometer order against the accepted rows (module docs).
    fn check_order(&mut self, line: usize, s: &Sample, strict: bool) -> Result<(), LogError> {
        match self.order.time.step(s.t) {
            Step::Back(last) => {
                let message = format!("time {} does not increase (last accepted row: {last})", s.t);
                return Err(time_error(line, message));
            }
            Step::Within => return self.check_odo(line, s),
            Step::Judge => {}
        }
        // The first row, or a jump: the next row decides. A strict error
        // there is kept for the next call, after this row's verdict.
        self.pending = self.next_parsed(strict);
        let next = match &self.pending {
            Some(Ok((next_line, next))) => Some((*next_line, next.t)),
            _ => None,
        };
        if let Err(fault) = self.order.time.verdict(s.t, next.map(|(_, t)| t)) {
            let at = format_args!("line {}", next.map_or(0, |(l, _)| l));
            return Err(time_error(line, fault.message(ROW_WORDS, &at)));
        }
        self.check_odo(line, s)
    }

    fn check_odo(&mut self, line: usize, s: &Sample) -> Result<(), LogError> {
        let Some(v) = s.odo_dist else { return Ok(()) };
        let step = self.limits.odo_step_m;
        let near = |r: Option<f64>| r.is_some_and(|r| (v - r).abs() <= step);
        let last = self.order.last_odo;
        let ok = last.is_none() || near(last) || near(self.order.prev_odo);
        self.order.prev_odo = Some(v);
        if ok {
            return Ok(());
        }
        Err(LogError {
            line,
            column: Some("odo_dist".into()),
            position: None,
            message: format!(
                "{v} m jumps more than odo_step_m = {step} m from the last accepted reading ({} m)",
                last.unwrap_or(0.0)
            ),
        })
    }

    /// The current row as a sample, if it is a plain row of numbers within
    /// their limits: read in one pass (`fast.rs`), without splitting it or
    /// wording anything. `None` sends the row the cell-by-cell way, which
    /// reads it to the same sample or words why not.
    fn one_pass_sample(&mut self) -> Option<Sample> {
        let text = self.rows.plain_text().filter(|_| self.one_pass)?;
        if !fast::numbers(text, &mut self.values) {
            return None;
        }
        let values = &self.values;
        let number = |col: Option<usize>, bound: Bound| match col.and_then(|c| values[c]) {
            None => Ok(None),
            Some(v) if v.is_finite() && bound.admits(v) => Ok(Some(v)),
            Some(_) => Err(()),
        };
        self.assemble(number, |_| ()).ok()
    }

    /// The current row as a sample, read cell by cell, or the first thing
    /// wrong with it.
    fn parse(&self, line: usize) -> Result<Sample, LogError> {
        self.check_cell_count(line)?;
        let refuse = |why: Refusal| match why {
            Refusal::Empty(col) => LogError {
                line,
                column: Some(self.names[col].clone()),
                position: None,
                message: "empty, but this column is required".into(),
            },
            Refusal::NoAccelerometer => LogError {
                line,
                column: Some("acc_x/acc_y".into()),
                position: None,
                message: "no accelerometer reading".into(),
            },
        };
        self.assemble(|col, bound| self.optional(line, col, bound), refuse)
    }

    /// A sample from the row's numbers, each read by `number` (column,
    /// limit) in the schema's order; the first refusal, from `number` or
    /// `refuse`, ends it. The one-pass and the cell-by-cell readings share
    /// this, so both hold a row to the same rules in the same order.
    fn assemble<E>(
        &self,
        number: impl Fn(Option<usize>, Bound) -> Result<Option<f64>, E>,
        refuse: impl Fn(Refusal) -> E,
    ) -> Result<Sample, E> {
        let c = &self.columns;
        let l = &self.limits;
        let bound = |max_abs: f64, key: &'static str| Bound { max_abs, key };
        let required =
            |col: usize, b: Bound| number(Some(col), b)?.ok_or_else(|| refuse(Refusal::Empty(col)));
        let triple = |cols: [Option<usize>; 3], b: Bound| -> Result<Option<[f64; 3]>, E> {
            let v = [
                number(cols[0], b)?,
                number(cols[1], b)?,
                number(cols[2], b)?,
            ];
            Ok(match v {
                [Some(a), Some(b), Some(c)] => Some([a, b, c]),
                [Some(a), Some(b), None] => Some([a, b, f64::NAN]),
                _ => None,
            })
        };
        let (gyro, acc) = (
            bound(l.gyro_rad_s, "gyro_rad_s"),
            bound(l.acc_m_s2, "acc_m_s2"),
        );
        let mut s = Sample {
            t: required(c.t, bound(l.time_s, "time_s"))?,
            ..Sample::default()
        };
        for k in 0..3 {
            s.gyro[k] = required(c.gyro[k], gyro)?;
            s.acc[k] = number(c.acc[k], acc)?;
        }
        if s.acc[0].is_none() || s.acc[1].is_none() {
            return Err(refuse(Refusal::NoAccelerometer));
        }
        // A log with `acc_z` measures it every row: without it this row's
        // gravity direction would be made up from g, and trusted.
        if let (Some(col), None) = (c.acc[2], s.acc[2]) {
            return Err(refuse(Refusal::Empty(col)));
        }
        let ir = bound(l.ir_range_m, "ir_range_m");
        s.odo_dist = number(c.odo, bound(l.odo_dist_m, "odo_dist_m"))?;
        s.ir_front = number(c.ir_front, ir)?;
        s.ir_rear = number(c.ir_rear, ir)?;
        s.true_pos = triple(c.true_pos, bound(l.true_position_m, "true_position_m"))?;
        s.true_att = triple(c.true_att, bound(l.true_angle_rad, "true_angle_rad"))?;
        let terrain = bound(l.true_terrain_pitch_rad, "true_terrain_pitch_rad");
        s.true_terrain_pitch = number(c.terrain, terrain)?;
        let wheel = bound(l.wheel_yaw_rate_rad_s, "wheel_yaw_rate_rad_s");
        s.wheel_yaw_rate = number(c.wheel_yaw_rate, wheel)?;
        let any = bound(f64::MAX, "");
        s.movement = number(c.movement, any)?.map(|v| v != 0.0);
        Ok(s)
    }

    /// Fewer cells is a truncated line; more is a decimal comma or an
    /// unquoted comma, which shifts every later column: both are refused.
    fn check_cell_count(&self, line: usize) -> Result<(), LogError> {
        let (cells, header) = (self.rows.cell_count(), self.names.len());
        let why = match cells.cmp(&header) {
            std::cmp::Ordering::Equal => return Ok(()),
            std::cmp::Ordering::Less => "truncated line?",
            std::cmp::Ordering::Greater => {
                "a decimal comma or an unquoted comma would shift every later column"
            }
        };
        Err(LogError {
            line,
            column: None,
            position: None,
            message: format!("{cells} cells, the header has {header} ({why})"),
        })
    }

    /// Where cell `col` starts in its line, 1-based (exact for unquoted
    /// cells, which sensor logs are).
    fn position(&self, col: usize) -> Option<usize> {
        self.rows.position(col)
    }

    /// A line that ends inside a quoted cell is refused where the quote
    /// opened (`rows.rs`: a log's cells hold no line breaks, so it is a
    /// damaged cell), and the next line is read as a row again.
    fn quote_check(&self, line: usize) -> Result<(), LogError> {
        match self.rows.open_quote() {
            None => Ok(()),
            Some(open) => Err(LogError {
                line,
                column: self.names.get(open.cell).cloned(),
                position: Some(open.position),
                message: rows::OPEN_QUOTE.into(),
            }),
        }
    }

    /// A row is text: one whose bytes are not UTF-8 is refused whole, naming
    /// the first such cell. ASCII rows pass at the cost of one scan.
    fn text_check(&self, line: usize) -> Result<(), LogError> {
        if self.rows.text().is_ascii() {
            return Ok(());
        }
        let cells = (0..self.rows.cell_count()).filter_map(|i| Some((i, self.rows.cell(i)?)));
        for (col, cell) in cells {
            if let Err(e) = std::str::from_utf8(cell) {
                return Err(LogError {
                    line,
                    column: self.names.get(col).cloned(),
                    position: self.position(col).map(|p| p + e.valid_up_to()),
                    message: format!(
                        "`{}` is not UTF-8 text",
                        String::from_utf8_lossy(cell).trim()
                    ),
                });
            }
        }
        Ok(())
    }

    /// Cell `col` without the whitespace `str::trim` removes (trimmed here:
    /// the splitter keeps cells as they are, as the csv crate does). The
    /// row passed [`Self::text_check`], so a non-ASCII cell is UTF-8.
    fn cell(&self, col: usize) -> &[u8] {
        let cell = self.rows.cell(col).unwrap_or(b"");
        // A number starts and ends with an ASCII byte that is not
        // whitespace, and then neither trim takes anything off: one look
        // at each end instead of a scan.
        let solid = |b: Option<&u8>| b.is_some_and(|b| b.is_ascii_graphic());
        if solid(cell.first()) && solid(cell.last()) {
            return cell;
        }
        if cell.is_ascii() {
            return trim_ascii(cell);
        }
        std::str::from_utf8(cell).map_or(cell, |text| text.trim().as_bytes())
    }

    fn optional(
        &self,
        line: usize,
        col: Option<usize>,
        bound: Bound,
    ) -> Result<Option<f64>, LogError> {
        let Some(col) = col else { return Ok(None) };
        let cell = self.cell(col);
        if cell.is_empty() {
            return Ok(None);
        }
        // The cell's text is made for a refusal only (it is UTF-8:
        // `text_check`), and `why` follows it.
        let bad = |why: String| LogError {
            line,
            column: Some(self.names[col].clone()),
            position: self.position(col),
            message: format!("`{}` {why}", String::from_utf8_lossy(cell)),
        };
        let v =
            crate::number::parse_f64_bytes(cell).ok_or_else(|| bad("is not a number".into()))?;
        if !v.is_finite() {
            return Err(bad("is not finite".into()));
        }
        if !bound.admits(v) {
            return Err(bad(format!(
                "is past the plausible limit ±{} ([limits] {})",
                bound.max_abs, bound.key
            )));
        }
        Ok(Some(v))
    }
}

/// `str::trim` on ASCII text: the bytes `u8::is_ascii_whitespace` names and
/// the vertical tab, which `char::is_whitespace` (and so `str::trim`)
/// counts as whitespace and `is_ascii_whitespace` does not.
fn trim_ascii(cell: &[u8]) -> &[u8] {
    let space = |b: &u8| b.is_ascii_whitespace() || *b == 0x0b;
    let start = cell.iter().position(|b| !space(b)).unwrap_or(cell.len());
    let end = cell
        .iter()
        .rposition(|b| !space(b))
        .map_or(start, |e| e + 1);
    &cell[start..end]
}

/// `... and N more rejected WHAT (by BY: a 3, b 1)`, or nothing when every
/// rejection was listed: the closing line of a rejection report, for the CSV
/// reader and the bag reader alike.
pub(crate) fn more_rejected(
    more: usize,
    unlisted: &[(String, usize)],
    what: &str,
    by: &str,
) -> Option<String> {
    if more == 0 {
        return None;
    }
    if unlisted.is_empty() {
        return Some(format!("... and {more} more rejected {what}"));
    }
    let counts: Vec<String> = unlisted.iter().map(|(c, n)| format!("{c} {n}")).collect();
    Some(format!(
        "... and {more} more rejected {what} (by {by}: {})",
        counts.join(", ")
    ))
}

fn time_error(line: usize, message: String) -> LogError {
    LogError {
        line,
        column: Some("t".into()),
        position: None,
        message,
    }
}

fn header_error(column: Option<String>, message: String) -> LogError {
    LogError {
        line: 1,
        column,
        position: None,
        message,
    }
}

/// Two columns of one name would leave one of them silently unread.
fn check_duplicates(names: &[String]) -> Result<(), LogError> {
    let mut twice = Vec::new();
    let mut first = None;
    for (j, name) in names.iter().enumerate().filter(|(_, n)| !n.is_empty()) {
        if let Some(i) = names[..j].iter().position(|n| n == name) {
            first.get_or_insert_with(|| name.clone());
            twice.push(format!(
                "`{name}` is both column {} and column {}",
                i + 1,
                j + 1
            ));
        }
    }
    match first {
        None => Ok(()),
        Some(name) => Err(header_error(
            Some(name),
            format!("duplicate column: {}", twice.join("; ")),
        )),
    }
}

fn columns(names: &[String]) -> Result<Columns, LogError> {
    let find = |n: &str| names.iter().position(|h| h == n);
    let missing: Vec<&str> = REQUIRED
        .iter()
        .copied()
        .filter(|n| find(n).is_none())
        .collect();
    if !missing.is_empty() {
        return Err(header_error(
            None,
            format!("missing required column(s) {}", missing.join(", ")),
        ));
    }
    let req = |n: &str| find(n).unwrap_or(0);
    Ok(Columns {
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
    })
}

/// The one-pass reading held against the cell-by-cell one: for this
/// module's tests and the `log_reader` fuzz target.
#[cfg(any(test, feature = "unstable"))]
pub mod check {
    use super::LogReader;

    /// Everything the reader of `text` gives, read in one pass where it can
    /// (or, with `one_pass` false, cell by cell): each sample or refusal
    /// with its line, then the count and list of rejected rows; and how
    /// many rows were read in one pass. `None` when the header is refused.
    pub fn everything(text: &[u8], one_pass: bool, strict: bool) -> Option<(String, usize)> {
        let mut reader = LogReader::new(text).ok()?;
        reader.one_pass = one_pass;
        let mut out = String::new();
        while let Some(item) = reader.next_sample(strict) {
            let stop = strict && item.is_err();
            out += &format!("{}: {item:?}\n", reader.line());
            if stop {
                break;
            }
        }
        let out = out + &format!("{} rejected: {:?}", reader.rejected, reader.rejections);
        Some((out, reader.read_in_one_pass))
    }

    /// Whether both readings of `text` give the same, leniently and
    /// strictly; the first difference otherwise.
    pub fn one_pass_against_cell_by_cell(text: &[u8]) -> Result<(), String> {
        for strict in [false, true] {
            let text_of = |one_pass| everything(text, one_pass, strict).map(|(out, _)| out);
            let (one_pass, by_cell) = (text_of(true), text_of(false));
            if one_pass != by_cell {
                return Err(format!(
                    "strict {strict}:\none pass:\n{one_pass:?}\ncell by cell:\n{by_cell:?}"
                ));
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::check::{everything, one_pass_against_cell_by_cell};

    #[test]
    fn rows_read_in_one_pass_are_the_rows_read_cell_by_cell() {
        let header = "t,gyro_x,gyro_y,gyro_z,acc_x,acc_y,acc_z,odo_dist,ir_front,true_x,true_y,true_z,movement\n";
        let rows = [
            "0.01,0.1,-0.2,0.003,0.5,-0.25,9.81,0,0.2,1,2,3,1",
            "0.02,0.1,-0.2,0.003,0.5,-0.25,,0.01,,1,2,,0",
            "0.03, 0.1,-0.2,0.003,0.5,-0.25,9.81,0.02,0.2,1,2,3,1",
            "0.04,0.1 ,-0.2,0.003,0.5,-0.25,9.81,0.03,0.2,1,2,3,1",
            "0.05,,-0.2,0.003,0.5,-0.25,9.81,0.04,0.2,1,2,3,1",
            "0.06,0.1,-0.2,0.003,,,9.81,0.05,0.2,1,2,3,1",
            "0.07,nan,-0.2,0.003,0.5,-0.25,9.81,0.06,0.2,1,2,3,1",
            "0.08,inf,-0.2,0.003,0.5,-0.25,9.81,0.07,0.2,1,2,3,1",
            "0.09,1e9,-0.2,0.003,0.5,-0.25,9.81,0.08,0.2,1,2,3,1",
            "0.10,0.1,-0.2,0.003,0.5,-0.25,9.81,0.09,0.2,1,2,3",
            "0.11,0.1,-0.2,0.003,0.5,-0.25,9.81,0.10,0.2,1,2,3,1,7",
            "0.12,0.1,-0.2,x,0.5,-0.25,9.81,0.11,0.2,1,2,3,1",
            "0.13,0.1,-0.2,1e-3,0.5,-0.25,9.81,0.12,0.2,1,2,3,1",
            "0.12,0.1,-0.2,0.003,0.5,-0.25,9.81,0.13,0.2,1,2,3,1",
            "0.14,\"0.1\",-0.2,0.003,0.5,-0.25,9.81,0.14,0.2,1,2,3,1",
            "0.145,\"0.1,-0.2,0.003,0.5,-0.25,9.81,0.14,0.2,1,2,3,1",
            "0.15,0.1,-0.2,0.003,0.5,-0.25,9.81,0.15,0.2,1,2,3,1\r",
            "0.16,0.1,-0.2,0.003,0.5,-0.25,9.81,0.16,0.2,1,2,3,\u{a0}1",
            "0.17,+.1,-0.2,0.003,0.5,-0.25,9.81,5.,0.2,1,2,3,1",
            "0.18,0.1,-0.2,0.003,0.5,-0.25,9.81,0.18,-0.2,1,2,3,1",
            "",
            "0.19,0.1,-0.2,0.003,0.5,-0.25,9.81,0.19,0.2,1,2,3,1",
        ];
        let mut text = header.as_bytes().to_vec();
        for row in rows {
            text.extend_from_slice(row.as_bytes());
            text.push(b'\n');
        }
        // A cell that is not UTF-8, and a last line without its newline.
        text.extend_from_slice(b"0.20,0.1,-0.2,\xff,0.5,-0.25,9.81,0.2,0.2,1,2,3,1\n");
        text.extend_from_slice(b"0.21,0.1,-0.2,0.003,0.5,-0.25,9.81,0.21,0.2,1,2,3,1");
        assert_eq!(one_pass_against_cell_by_cell(&text), Ok(()));
        // The log has good rows and refused ones of every kind above, and
        // the plain good ones were read in one pass.
        let (lax, in_one_pass) = everything(&text, true, false).expect("a header");
        assert!(lax.matches(": Ok(").count() >= 8, "{lax}");
        assert!(in_one_pass >= 8, "{in_one_pass} rows read in one pass");
        assert_eq!(everything(&text, false, false).map(|(_, n)| n), Some(0));
        assert!(
            lax.contains("is not finite") && lax.contains("not UTF-8"),
            "{lax}"
        );
        assert!(
            lax.contains("plausible limit") && lax.contains("cells, the header has"),
            "{lax}"
        );
        assert!(lax.contains(super::rows::OPEN_QUOTE), "{lax}");
    }
}
