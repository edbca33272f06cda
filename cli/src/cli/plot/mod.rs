//! `flexnav plot ...` and the SVG pictures of `surface --svg` and
//! `diff --svg`, drawn with plotters (rendering is the leaf's business: the
//! engine and the navigator hand over numbers, never pictures).
//!
//! Every picture has axes with ticks, the unit of each variable in its axis
//! label, and a legend or a colour bar. The output file is opened before
//! anything is computed, so an unwritable path costs no work and exits 2;
//! a command that fails after that removes the file it created.

pub mod diff;
pub mod heatmap;
mod mf;
mod rules;
mod run;

use super::CliError;
use plotters::coord::Shift;
use plotters::prelude::*;
use std::io::Write as _;
use std::path::{Path, PathBuf};

/// `flexnav plot`.
#[derive(Debug, clap::Subcommand)]
pub enum Command {
    /// Each variable's terms over its range (MATLAB's plotmf), one panel per variable.
    Mf {
        /// Rule file (.fuzz, .fll or .fcl).
        file: PathBuf,
        /// Only this variable (input or output).
        #[arg(long, value_name = "NAME")]
        var: Option<String>,
        /// Where to write the SVG.
        #[arg(short, long, value_name = "OUT.svg")]
        output: PathBuf,
    },
    /// MATLAB's rule viewer for one input vector: a row per rule, a column
    /// per variable, and the aggregate with the defuzzified value.
    Rules {
        /// Rule file.
        file: PathBuf,
        /// An input value, NAME=VALUE; every input must be set.
        #[arg(long = "set", value_name = "NAME=VALUE")]
        set: Vec<String>,
        /// Where to write the SVG.
        #[arg(short, long, value_name = "OUT.svg")]
        output: PathBuf,
    },
    /// A trajectory from `flexnav run -o`: the x-y track, roll and pitch over
    /// time (beside the log's truth), the two gains, and reloads marked.
    Run {
        /// Trajectory CSV written by `flexnav run`.
        trajectory: PathBuf,
        /// The sensor log it came from, for the truth columns.
        #[arg(long, value_name = "LOG.csv")]
        log: Option<PathBuf>,
        /// Where to write the SVG.
        #[arg(short, long, value_name = "OUT.svg")]
        output: PathBuf,
    },
}

/// Runs a `plot` subcommand.
pub fn run(command: &Command) -> Result<u8, CliError> {
    match command {
        Command::Mf { file, var, output } => {
            super::refuse_overwriting(Some(output), &[file])?;
            let target = Target::create(output)?;
            let svg = mf::draw(file, var.as_deref())?;
            target.finish(&svg)
        }
        Command::Rules { file, set, output } => {
            super::refuse_overwriting(Some(output), &[file])?;
            let target = Target::create(output)?;
            let svg = rules::draw(file, set)?;
            target.finish(&svg)
        }
        Command::Run {
            trajectory,
            log,
            output,
        } => {
            let inputs: Vec<&Path> = std::iter::once(trajectory.as_path())
                .chain(log.as_deref())
                .collect();
            super::refuse_overwriting(Some(output), &inputs)?;
            let target = Target::create(output)?;
            let svg = run::draw(trajectory, log.as_deref())?;
            target.finish(&svg)
        }
    }
}

/// An SVG file opened before the work that fills it.
#[derive(Debug)]
pub struct Target {
    path: PathBuf,
    file: Option<std::fs::File>,
    /// Whether the file is ours to remove should the command fail.
    created: bool,
}

impl Target {
    /// Opens `path` for writing: an unwritable path is a usage error before
    /// any computing. An existing file is only truncated by [`Target::finish`],
    /// so a failed command leaves the old picture as it was.
    pub fn create(path: &Path) -> Result<Target, CliError> {
        let created = !path.exists();
        let file = std::fs::OpenOptions::new()
            .write(true)
            .create(true)
            .truncate(false)
            .open(path)
            .map_err(|e| cannot_write(path, &e))?;
        Ok(Target {
            path: path.to_path_buf(),
            file: Some(file),
            created,
        })
    }

    /// Writes the picture; the command succeeded.
    pub fn finish(mut self, svg: &str) -> Result<u8, CliError> {
        let mut file = self.file.take().expect("a target is finished once");
        file.set_len(0)
            .and_then(|()| file.write_all(svg.as_bytes()))
            .and_then(|()| file.flush())
            .map_err(|e| cannot_write(&self.path, &e))?;
        self.created = false;
        Ok(0)
    }
}

impl Drop for Target {
    /// A command that failed leaves no empty picture behind.
    fn drop(&mut self) {
        if self.created {
            drop(self.file.take());
            let _ = std::fs::remove_file(&self.path);
        }
    }
}

fn cannot_write(path: &Path, e: &std::io::Error) -> CliError {
    CliError::Usage(format!("{}: error: cannot write: {e}", path.display()))
}

/// The drawing area an SVG picture is drawn on.
pub type Area<'a> = DrawingArea<SVGBackend<'a>, Shift>;

/// Draws a `width` x `height` picture with `paint` and returns its SVG text.
pub fn render(
    (width, height): (u32, u32),
    paint: impl FnOnce(&Area) -> Result<(), String>,
) -> Result<String, CliError> {
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (width, height)).into_drawing_area();
        root.fill(&WHITE).map_err(plot_error)?;
        paint(&root).map_err(|e| CliError::Usage(format!("error: drawing the picture: {e}")))?;
        root.present().map_err(plot_error)?;
    }
    Ok(svg)
}

fn plot_error(e: impl std::fmt::Display) -> CliError {
    CliError::Usage(format!("error: drawing the picture: {e}"))
}

/// A plotters error as text (they carry the backend's error type).
pub fn err(e: impl std::fmt::Display) -> String {
    e.to_string()
}

/// `name [unit]`, or the name alone when the variable has no unit.
pub fn label(name: &str, unit: Option<&str>) -> String {
    match unit {
        Some(u) if !u.is_empty() => format!("{name} [{u}]"),
        _ => name.to_string(),
    }
}

/// A series colour, distinct for the first ten and stable from run to run.
pub fn colour(i: usize) -> RGBColor {
    const TABLEAU: [(u8, u8, u8); 10] = [
        (31, 119, 180),
        (255, 127, 14),
        (44, 160, 44),
        (214, 39, 40),
        (148, 103, 189),
        (140, 86, 75),
        (227, 119, 194),
        (127, 127, 127),
        (188, 189, 34),
        (23, 190, 207),
    ];
    let (r, g, b) = TABLEAU[i % TABLEAU.len()];
    RGBColor(r, g, b)
}

/// `n` evenly spaced points from `lo` to `hi`, ends included.
pub fn linspace(lo: f64, hi: f64, n: usize) -> impl Iterator<Item = f64> {
    let n = n.max(2);
    (0..n).map(move |i| lo + (hi - lo) * i as f64 / (n - 1) as f64)
}

/// A plotting range that is never empty (plotters needs lo < hi).
pub fn span(lo: f64, hi: f64) -> std::ops::Range<f64> {
    if lo.is_finite() && hi.is_finite() && hi > lo {
        lo..hi
    } else if lo.is_finite() {
        let pad = lo.abs().max(1.0) * 0.5;
        lo - pad..lo + pad
    } else {
        0.0..1.0
    }
}

/// `points` without the inner points of flat runs (equal y on both sides):
/// the same picture with far fewer coordinates in the file.
pub fn simplify(points: impl IntoIterator<Item = (f64, f64)>) -> Vec<(f64, f64)> {
    let points: Vec<(f64, f64)> = points.into_iter().collect();
    let n = points.len();
    (0..n)
        .filter(|&i| {
            i == 0 || i + 1 == n || {
                let (a, b, c) = (points[i - 1].1, points[i].1, points[i + 1].1);
                a != b || b != c
            }
        })
        .map(|i| points[i])
        .collect()
}

/// A value for reading in a picture: four significant digits.
pub fn short(v: f64) -> String {
    if v.is_finite() && v != 0.0 {
        super::inputs::number(format!("{v:.3e}").parse().unwrap_or(v))
    } else {
        super::inputs::number(v)
    }
}
