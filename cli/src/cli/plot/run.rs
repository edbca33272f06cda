//! `flexnav plot run`: a trajectory CSV from `flexnav run -o` in four
//! panels: the x-y track (equal scales) beside the log's truth track, roll
//! and pitch over time beside the log's truth attitude, the two gains over
//! time, and a marker wherever the table's generation changed (a reload).

use super::{colour, err, render, span, Area};
use crate::cli::CliError;
use flexnav_nav::log::LogReader;
use flexnav_nav::trajectory::HEADER;
use plotters::prelude::*;
use std::path::Path;

/// Points drawn per series at most: a long log is thinned evenly, which a
/// picture this size cannot show anyway, and the file stays small.
const MAX_POINTS: usize = 1500;
const RELOAD: RGBColor = RGBColor(148, 103, 189);

/// The trajectory's columns the picture reads, in display units.
#[derive(Debug, Default)]
struct Trajectory {
    t_s: Vec<f64>,
    x_m: Vec<f64>,
    y_m: Vec<f64>,
    roll_deg: Vec<f64>,
    pitch_deg: Vec<f64>,
    phi_tau: Vec<f64>,
    theta_tau: Vec<f64>,
    generation: Vec<f64>,
}

/// The log's truth, where it has some.
#[derive(Debug, Default)]
struct Truth {
    track_m: Vec<(f64, f64)>,
    roll_deg: Vec<(f64, f64)>,
    pitch_deg: Vec<(f64, f64)>,
}

/// Per field, the header names it may have and the factor to display
/// units (`flexnav run` writes angles in rad; a header with unit suffixes
/// is read too).
const FIELDS: [(&str, &[(&str, f64)]); 8] = [
    ("t", &[("t", 1.0), ("t_s", 1.0)]),
    ("x", &[("x", 1.0), ("x_m", 1.0)]),
    ("y", &[("y", 1.0), ("y_m", 1.0)]),
    (
        "roll",
        &[
            ("roll", RAD_TO_DEG),
            ("roll_rad", RAD_TO_DEG),
            ("roll_deg", 1.0),
        ],
    ),
    (
        "pitch",
        &[
            ("pitch", RAD_TO_DEG),
            ("pitch_rad", RAD_TO_DEG),
            ("pitch_deg", 1.0),
        ],
    ),
    ("phi_tau", &[("phi_tau", 1.0)]),
    ("theta_tau", &[("theta_tau", 1.0)]),
    ("generation", &[("generation", 1.0)]),
];
const RAD_TO_DEG: f64 = 180.0 / std::f64::consts::PI;

/// The SVG of `trajectory`, with the truth of `log` when given.
pub fn draw(trajectory: &Path, log: Option<&Path>) -> Result<String, CliError> {
    let traj = read_trajectory(trajectory)?;
    let truth = log.map(read_truth).transpose()?.unwrap_or_default();
    render((1100, 820), |root| {
        let areas = root.split_evenly((2, 2));
        track_panel(&areas[0], &traj, &truth)?;
        let t = &traj.t_s;
        let reloads = reload_times(&traj);
        let roll = Series::new("roll (estimate)", t, &traj.roll_deg, 0);
        let pitch = Series::new("pitch (estimate)", t, &traj.pitch_deg, 0);
        let truth_roll = Series::from_points("roll (log truth)", &truth.roll_deg, 3);
        let truth_pitch = Series::from_points("pitch (log truth)", &truth.pitch_deg, 3);
        time_panel(
            &areas[1],
            "roll",
            "roll [deg]",
            &[roll, truth_roll],
            &reloads,
        )?;
        time_panel(
            &areas[2],
            "pitch",
            "pitch [deg]",
            &[pitch, truth_pitch],
            &reloads,
        )?;
        let gains = [
            Series::new("phi_tau (roll gain)", t, &traj.phi_tau, 1),
            Series::new("theta_tau (pitch gain)", t, &traj.theta_tau, 2),
        ];
        time_panel(&areas[3], "blending gains", "gain [1]", &gains, &reloads)
    })
}

fn read_trajectory(path: &Path) -> Result<Trajectory, CliError> {
    let name = path.display().to_string();
    let file = crate::cli::open_file(path)?;
    let mut csv = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .from_reader(std::io::BufReader::new(file));
    let header = csv
        .headers()
        .map_err(|e| CliError::Invalid(format!("{name}:1: error: {e}")))?
        .clone();
    let columns = bind(&header, &name)?;
    let mut traj = Trajectory::default();
    for record in csv.records() {
        let record = record.map_err(|e| {
            let line = e.position().map_or(0, |p| p.line());
            CliError::Invalid(format!("{name}:{line}: error: {e}"))
        })?;
        let line = record.position().map_or(0, |p| p.line());
        let mut row = [0.0; FIELDS.len()];
        for (k, &(col, scale)) in columns.iter().enumerate() {
            row[k] = cell(&record, col, &name, line, FIELDS[k].0)? * scale;
        }
        traj.push(row);
    }
    if traj.t_s.is_empty() {
        return Err(CliError::Invalid(format!(
            "{name}:2: error: the trajectory has a header and no rows"
        )));
    }
    Ok(traj)
}

/// Per field, its column and factor; a field without a column is refused
/// by name.
fn bind(header: &csv::StringRecord, name: &str) -> Result<Vec<(usize, f64)>, CliError> {
    FIELDS
        .iter()
        .map(|(field, names)| {
            names
                .iter()
                .find_map(|(n, scale)| header.iter().position(|h| h == *n).map(|c| (c, *scale)))
                .ok_or_else(|| {
                    CliError::Invalid(format!(
                        "{name}:1: error: column `{field}` is missing from the header \
                         (a trajectory from `flexnav run -o` has {HEADER})"
                    ))
                })
        })
        .collect()
}

/// Cell `col` of a row as a number; an error names the line, the column
/// (1-based, in characters from the line start) and the field.
fn cell(
    record: &csv::StringRecord,
    col: usize,
    name: &str,
    line: u64,
    field: &str,
) -> Result<f64, CliError> {
    let text = record.get(col).unwrap_or("");
    match text.parse::<f64>() {
        Ok(v) if v.is_finite() => Ok(v),
        _ => {
            let at = 1 + (0..col).map(|c| record[c].len() + 1).sum::<usize>();
            Err(CliError::Invalid(format!(
                "{name}:{line}:{at}: error: column `{field}`: `{text}` is not a finite number"
            )))
        }
    }
}

impl Trajectory {
    fn push(&mut self, [t, x, y, roll, pitch, phi, theta, generation]: [f64; FIELDS.len()]) {
        self.t_s.push(t);
        self.x_m.push(x);
        self.y_m.push(y);
        self.roll_deg.push(roll);
        self.pitch_deg.push(pitch);
        self.phi_tau.push(phi);
        self.theta_tau.push(theta);
        self.generation.push(generation);
    }
}

/// The truth columns of a sensor log, read with the navigator's reader
/// (bad rows are skipped as `flexnav run` skips them).
fn read_truth(path: &Path) -> Result<Truth, CliError> {
    let name = path.display().to_string();
    let file = crate::cli::open_file(path)?;
    let mut reader = LogReader::new(std::io::BufReader::new(file))
        .map_err(|e| CliError::Invalid(format!("{name}:{e}")))?;
    let mut truth = Truth::default();
    while let Some(sample) = reader.next_sample(false) {
        let s = sample.map_err(|e| CliError::Invalid(format!("{name}:{e}")))?;
        if let Some([x, y, _]) = s.true_pos {
            truth.track_m.push((x, y));
        }
        if let Some([roll, pitch, _]) = s.true_att {
            truth.roll_deg.push((s.t, roll * RAD_TO_DEG));
            truth.pitch_deg.push((s.t, pitch * RAD_TO_DEG));
        }
    }
    Ok(truth)
}

/// The times at which the generation differs from the row before.
fn reload_times(traj: &Traj) -> Vec<f64> {
    traj.generation
        .windows(2)
        .zip(&traj.t_s[1..])
        .filter(|(g, _)| g[0] != g[1])
        .map(|(_, &t)| t)
        .collect()
}

type Traj = Trajectory;

/// A named line in one colour.
struct Series {
    name: &'static str,
    points: Vec<(f64, f64)>,
    colour: usize,
}

impl Series {
    fn new(name: &'static str, xs: &[f64], ys: &[f64], colour: usize) -> Series {
        let points: Vec<(f64, f64)> = xs.iter().copied().zip(ys.iter().copied()).collect();
        Series::from_points(name, &points, colour)
    }

    fn from_points(name: &'static str, points: &[(f64, f64)], colour: usize) -> Series {
        Series {
            name,
            points: thin(points),
            colour,
        }
    }
}

/// Every k-th point (and the last), so at most [`MAX_POINTS`] remain.
fn thin(points: &[(f64, f64)]) -> Vec<(f64, f64)> {
    let step = points.len().div_ceil(MAX_POINTS).max(1);
    let mut out: Vec<(f64, f64)> = points.iter().step_by(step).copied().collect();
    if let (Some(&last), Some(&kept)) = (points.last(), out.last()) {
        if last != kept {
            out.push(last);
        }
    }
    out
}

fn bounds(points: impl Iterator<Item = (f64, f64)>) -> ((f64, f64), (f64, f64)) {
    points.fold(
        (
            (f64::INFINITY, f64::NEG_INFINITY),
            (f64::INFINITY, f64::NEG_INFINITY),
        ),
        |((x0, x1), (y0, y1)), (x, y)| ((x0.min(x), x1.max(x)), (y0.min(y), y1.max(y))),
    )
}

/// The x-y track with one metre the same length on both axes.
fn track_panel(area: &Area, traj: &Traj, truth: &Truth) -> Result<(), String> {
    let estimate = Series::new("estimate", &traj.x_m, &traj.y_m, 0);
    let reference = Series::from_points("log truth", &truth.track_m, 3);
    let all = estimate.points.iter().chain(&reference.points).copied();
    let ((x0, x1), (y0, y1)) = bounds(all);
    let area = area.titled("x-y track", ("sans-serif", 15)).map_err(err)?;
    let builder = |xr: std::ops::Range<f64>, yr: std::ops::Range<f64>| {
        ChartBuilder::on(&area)
            .margin(10)
            .x_label_area_size(36)
            .y_label_area_size(50)
            .build_cartesian_2d(xr, yr)
    };
    // Building draws nothing: the first chart only measures the plot area.
    let (w, h) = builder(0.0..1.0, 0.0..1.0)
        .map_err(err)?
        .plotting_area()
        .dim_in_pixel();
    let (xr, yr) = equal_scales((x0, x1), (y0, y1), (w, h));
    let mut chart = builder(xr, yr).map_err(err)?;
    chart
        .configure_mesh()
        .max_light_lines(0)
        .x_desc("x (east) [m]")
        .y_desc("y (north) [m]")
        .label_style(("sans-serif", 11))
        .draw()
        .map_err(err)?;
    // The truth underneath, so the estimate stays visible where they agree.
    draw_series(&mut chart, &[reference, estimate])?;
    legend(&mut chart)
}

/// Ranges around the two spans with the same metres per pixel on both axes.
fn equal_scales(
    (x0, x1): (f64, f64),
    (y0, y1): (f64, f64),
    (w, h): (u32, u32),
) -> (std::ops::Range<f64>, std::ops::Range<f64>) {
    let (xs, ys) = (span(x0, x1), span(y0, y1));
    let per_px = ((xs.end - xs.start) / f64::from(w.max(1)))
        .max((ys.end - ys.start) / f64::from(h.max(1)))
        * 1.05;
    let (cx, cy) = ((xs.start + xs.end) / 2.0, (ys.start + ys.end) / 2.0);
    let (hw, hh) = (per_px * f64::from(w) / 2.0, per_px * f64::from(h) / 2.0);
    (cx - hw..cx + hw, cy - hh..cy + hh)
}

fn time_panel(
    area: &Area,
    title: &str,
    y_label: &str,
    series: &[Series],
    reloads: &[f64],
) -> Result<(), String> {
    let points = series.iter().flat_map(|s| s.points.iter().copied());
    let ((t0, t1), (y0, y1)) = bounds(points);
    let pad = ((y1 - y0) * 0.05).max(1e-9);
    let (yr, tr) = (span(y0 - pad, y1 + pad), span(t0, t1));
    let mut chart = ChartBuilder::on(area)
        .caption(title, ("sans-serif", 15))
        .margin(10)
        .x_label_area_size(36)
        .y_label_area_size(60)
        .build_cartesian_2d(tr, yr.clone())
        .map_err(err)?;
    chart
        .configure_mesh()
        .max_light_lines(0)
        .x_desc("t [s]")
        .y_desc(y_label)
        .label_style(("sans-serif", 11))
        .draw()
        .map_err(err)?;
    draw_series(&mut chart, series)?;
    if !reloads.is_empty() {
        let style = RELOAD.stroke_width(1);
        let marks = reloads
            .iter()
            .map(move |&t| PathElement::new(vec![(t, yr.start), (t, yr.end)], style));
        chart
            .draw_series(marks)
            .map_err(err)?
            .label("reload (new generation)")
            .legend(move |(x, y)| PathElement::new(vec![(x, y - 6), (x, y + 6)], style));
    }
    legend(&mut chart)
}

type Chart<'a, 'b> = ChartContext<
    'a,
    SVGBackend<'b>,
    Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>,
>;

/// Draws each series that has points, with its legend entry.
fn draw_series(chart: &mut Chart, series: &[Series]) -> Result<(), String> {
    for s in series.iter().filter(|s| !s.points.is_empty()) {
        let style = colour(s.colour).stroke_width(2);
        chart
            .draw_series(LineSeries::new(s.points.iter().copied(), style))
            .map_err(err)?
            .label(s.name)
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], style));
    }
    Ok(())
}

fn legend<'a, 'b: 'a>(chart: &mut Chart<'a, 'b>) -> Result<(), String> {
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperRight)
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .label_font(("sans-serif", 11))
        .draw()
        .map_err(err)
}
