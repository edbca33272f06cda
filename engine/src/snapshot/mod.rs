//! A ruleset's behaviour as a text file for version control: the output
//! surfaces on a documented grid, the lint findings, each log's scores and
//! the tolerance they are held to. `flexnav snapshot` writes one, and
//! `flexnav snapshot --check` re-evaluates it, so an expert who edits rules
//! without recompiling gets what `cargo insta` gives a programmer: a
//! reviewed record of what the rules do and a readable diff when it moves.
//!
//! This module is data only (build, [`write()`], [`parse`], [`compare()`]); the
//! CLI reads the files and replays the logs.
//!
//! # The grid
//!
//! Per output, per pair of inputs `(x, y)` (declaration order, `x` first),
//! one slice: [`DEFAULT_STEPS`] = 21 points per axis, range ends included
//! (every 5 % of the range), every other input at its range minimum. Why
//! this grid:
//!
//! - It is exactly what `flexnav surface FILE --x X --y Y --output O` prints
//!   with its defaults (21 steps, other inputs at their minimum; it is the
//!   same [`crate::surface()`] call), so the slice a check names can be drawn
//!   with one command.
//! - Its size grows with the square of the input count, not exponentially:
//!   Table II (four inputs, two outputs) is 12 slices of 441 points, about
//!   250 rows; the whole input space at even 5 points per input would be
//!   625 points per output and still miss everything between 0 and 15 deg/s
//!   of `omega_t`, where Table II's terms all sit.
//! - The range minimum, not the midpoint, as the fixed value: the
//!   navigator's inputs are magnitudes from 0 (rotation rate, acceleration
//!   changes, gravity gap), and 0 is the quiet state where the gain rules
//!   engage; at the midpoints of Table II or the IMU rules every slice is
//!   flat "trust the gyro" and would hide any edit.
//!
//! What it cannot see: interactions of three or more inputs away from the
//! minimum, and features narrower than 5 % of a range between grid points
//! (`--steps` makes the grid finer). `flexnav diff` covers the whole input
//! space when a change needs it. A table with one input gets one sweep per
//! output (`y` absent).
//!
//! # The file
//!
//! UTF-8 text, one record per line, words separated by spaces; blank lines
//! and lines starting with `#` are ignored. Numbers are written shortest
//! first (they parse back to the same `f64`; `nan`, `inf`, `-inf`). Paths
//! run to the end of their line and are relative to the snapshot's folder;
//! a bare name (no `/`, no extension) is the CLI's built-in ruleset or
//! robot of that name, as everywhere a rule file or robot is expected, so
//! the CLI writes a file of such a name as `./NAME`.
//! In this order:
//!
//! ```text
//! flexnav-snapshot 1                       format version
//! ruleset fnv1a64:HEX PATH                 the rule file and its bytes' FNV-1a hash
//! robot PATH                               (optional) the robot the logs were recorded on
//! tolerance 1e-9                           largest move that is no change
//! steps 21                                 points per axis of every slice
//! log PATH                                 per log (any number), then its scores:
//! score NAME VALUE                           e.g. score tilt_rmse_deg 0.4216
//! finding LINE:COL SEVERITY: MESSAGE       per lint finding (any number)
//! slice OUTPUT X [Y]                       per slice, then:
//! fixed NAME=VALUE ...                       the other inputs
//! x VALUE ...                                the x axis
//! y VALUE: OUTPUT_VALUE ...                  per y, the output along x (2-D)
//! sweep OUTPUT_VALUE ...                     or the output along x (1-D)
//! end                                      (so a cut-off file is an error)
//! ```
//!
//! Findings are compared by their text, not their position, so inserting a
//! comment above a rule does not count as a change.

mod compare;
mod format;

pub use compare::{compare, Difference};
pub use format::{parse, write, ParseError};

use crate::{surface, EvalError, InputId, OutputId, SurfaceSpec, Table};

/// The format version this module writes and reads.
pub const FORMAT_VERSION: u32 = 1;

/// The default tolerance: far below any change an expert makes, far above
/// the last-bit noise of a different CPU or compiler summing in another order.
pub const DEFAULT_TOLERANCE: f64 = 1e-9;

/// Points per axis of a slice by default (see the module docs).
pub const DEFAULT_STEPS: usize = 21;

/// Everything a snapshot records.
#[derive(Debug, Clone, PartialEq)]
pub struct Snapshot {
    /// The rule file, relative to the snapshot's folder.
    pub ruleset: String,
    /// [`content_hash`] of the rule file's bytes: says whether the text
    /// changed even when nothing it computes did.
    pub hash: u64,
    /// The robot file the logs are replayed with.
    pub robot: Option<String>,
    /// Largest difference that still counts as "no change".
    pub tolerance: f64,
    /// Points per axis of every slice.
    pub steps: usize,
    /// Each log's scores.
    pub logs: Vec<LogScores>,
    /// The lint findings.
    pub findings: Vec<Finding>,
    /// The output surfaces.
    pub slices: Vec<Slice>,
}

/// One log and the scores its replay gave.
#[derive(Debug, Clone, PartialEq)]
pub struct LogScores {
    /// The log file, relative to the snapshot's folder.
    pub path: String,
    /// `(score name, value)`, in the order the CLI prints them.
    pub scores: Vec<(String, f64)>,
}

/// One lint finding as recorded.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Finding {
    /// `LINE:COL` in the rule file, for the reader.
    pub at: String,
    /// `SEVERITY: MESSAGE`: what is compared.
    pub text: String,
}

/// One output over a grid of one or two inputs, the others fixed.
#[derive(Debug, Clone, PartialEq)]
pub struct Slice {
    /// The output.
    pub output: String,
    /// The input along x.
    pub x: String,
    /// The input along y (`None`: a table with one input, a sweep).
    pub y: Option<String>,
    /// Every other input and the value it is held at.
    pub fixed: Vec<(String, f64)>,
    /// The x axis.
    pub xs: Vec<f64>,
    /// The y axis (empty for a sweep).
    pub ys: Vec<f64>,
    /// `values[j * xs.len() + i]` at `(xs[i], ys[j])`; a sweep's at `xs[i]`.
    pub values: Vec<f64>,
}

impl Slice {
    /// `phi_tau over (omega_t, dax)`, as a diff names it.
    pub fn label(&self) -> String {
        match &self.y {
            Some(y) => format!("{} over ({}, {})", self.output, self.x, y),
            None => format!("{} over {}", self.output, self.x),
        }
    }

    /// The input point of value `k`: x, y, then the fixed inputs.
    pub fn point(&self, k: usize) -> Vec<(String, f64)> {
        let n = self.xs.len().max(1);
        let mut at = vec![(self.x.clone(), self.xs[k % n])];
        if let Some(y) = &self.y {
            at.push((y.clone(), self.ys[k / n]));
        }
        at.extend(self.fixed.iter().cloned());
        at
    }
}

/// 64-bit FNV-1a of `bytes`: tiny, fixed by its definition (unlike
/// `std`'s hasher, which may change between Rust releases), and enough to
/// tell two versions of a file apart; it is no defence against tampering.
pub fn content_hash(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |h, &b| {
        (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3)
    })
}

/// Every slice of `table` on the grid of the module docs, with `steps`
/// points per axis: per output, per pair of inputs in declaration order.
pub fn slices(table: &Table, steps: usize) -> Result<Vec<Slice>, EvalError> {
    let sig = table.signature();
    let n = sig.inputs.len();
    let minimums: Vec<f64> = sig.inputs.iter().map(|p| p.min).collect();
    let pairs: Vec<(usize, usize)> = match n {
        0 => Vec::new(),
        // One input: x = y, so the surface's rows are the sweep.
        1 => vec![(0, 0)],
        _ => (0..n)
            .flat_map(|i| (i + 1..n).map(move |j| (i, j)))
            .collect(),
    };
    let mut out = Vec::new();
    for o in 0..sig.outputs.len() {
        for &(i, j) in &pairs {
            let spec = SurfaceSpec {
                x: InputId(i as u32),
                y: InputId(j as u32),
                output: OutputId(o as u32),
                steps,
                fixed: minimums.clone(),
            };
            let s = surface(table, &spec)?;
            let fixed = (0..n)
                .filter(|&k| k != i && k != j)
                .map(|k| (sig.inputs[k].name.clone(), minimums[k]))
                .collect();
            let (y, ys, values) = if i == j {
                let w = s.xs.len();
                (None, Vec::new(), (0..w).map(|r| s.values[r * w]).collect())
            } else {
                (Some(sig.inputs[j].name.clone()), s.ys, s.values)
            };
            out.push(Slice {
                output: sig.outputs[o].name.clone(),
                x: sig.inputs[i].name.clone(),
                y,
                fixed,
                xs: s.xs,
                ys,
                values,
            });
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests;
