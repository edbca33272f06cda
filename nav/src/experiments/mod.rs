//! `flexnav experiments`: Section 4 rerun on simulated replicas, every row
//! beside the paper's figure.
//!
//! Every run is simulated from its own seed (`seed + i`), replayed through
//! each method, and scored: the return error averaged as Eq. 31 for the
//! loops, the terrain-pitch error E(β) on the incline for the ramp tests.
//! The IR geometry is first calibrated (Section 3.2) on a simulated
//! pitch-in-place run, as the robot would be before its missions.

mod paper;
mod table;

pub use table::render;

use crate::calibrate_ir;
use crate::error::{BindError, ExperimentError, SimError};
use crate::log::Sample;
use crate::navigator::Mode;
use crate::replay::replay;
use crate::robot::{Platform, Robot, Terrain};
use crate::sim::{Noise, Spec};
use flexnav_engine::Table;
use rayon::prelude::*;
use serde::Serialize;
use std::sync::{Arc, Mutex};

/// The figures of one row.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(untagged)]
pub enum Figures {
    /// Eq. 31 return errors.
    Position {
        /// Mean |x| return error, mm.
        x_e_mm: f64,
        /// Mean |y| return error, mm.
        y_e_mm: f64,
        /// hypot(X_e, Y_e) / distance, %.
        pct_of_distance: f64,
    },
    /// Terrain-pitch error.
    Ramp {
        /// Mean |Θ estimate − Θ true| on the incline, deg.
        error_deg: f64,
    },
}

/// One row of the table.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Row {
    /// carpet, asphalt, grass, ramp-3, ramp-6, ramp-9, ramp-laps.
    pub experiment: &'static str,
    /// cw, ccw, or none for the ramp tests.
    pub direction: Option<&'static str>,
    /// flat2d, gyro3d, complementary, flexnav, flexnav_ir; rear, front, both.
    pub method: &'static str,
    /// Runs averaged.
    pub runs: usize,
    /// Ours.
    #[serde(flatten)]
    pub figures: Figures,
    /// The paper's, where it gives one.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub paper: Option<Figures>,
}

/// What to run.
#[derive(Debug, Clone, Copy)]
pub struct Config {
    /// Runs per experiment and direction.
    pub runs: usize,
    /// First seed.
    pub seed: u64,
}

const LOOPS: [&str; 4] = ["carpet", "asphalt", "grass", "ramp-laps"];
const RAMPS: [&str; 3] = ["ramp-3", "ramp-6", "ramp-9"];
const POSITION_METHODS: [&str; 5] = ["flat2d", "gyro3d", "complementary", "flexnav", "flexnav_ir"];

/// How many simulated runs `run` performs (for a progress bar).
pub fn jobs(c: &Config) -> usize {
    1 + c.runs * (LOOPS.len() * 2 + RAMPS.len())
}

/// Runs everything; `progress` is called after each simulated run with a
/// label. The runs go on all cores (rayon); their results are summed in
/// the order of a sequential run, so the figures do not depend on the
/// number of threads.
pub fn run(
    c: &Config,
    table: &Table,
    mut progress: impl FnMut(&str) + Send,
) -> Result<Vec<Row>, ExperimentError> {
    let table = &Arc::new(table.clone());
    let robot = calibrated_robot(c.seed, table)?;
    progress("calibrate-ir");
    let progress = Mutex::new(progress);
    let tick = |label: String| {
        if let Ok(mut p) = progress.lock() {
            p(&label);
        }
    };
    let loops: Vec<(&str, bool, usize)> = LOOPS
        .iter()
        .flat_map(|&e| [true, false].map(|ccw| (e, ccw)))
        .flat_map(|(e, ccw)| (0..c.runs).map(move |i| (e, ccw, i)))
        .collect();
    let loop_results = loops
        .par_iter()
        .map(|&(experiment, ccw, i)| {
            let result = loop_run(experiment, ccw, c.seed + i as u64, &robot, table);
            let dir = if ccw { "ccw" } else { "cw" };
            tick(format!("{experiment} {dir} run {}", i + 1));
            result
        })
        .collect::<Result<Vec<_>, _>>()?;
    let ramps: Vec<(&str, usize)> = RAMPS
        .iter()
        .flat_map(|&e| (0..c.runs).map(move |i| (e, i)))
        .collect();
    let ramp_results = ramps
        .par_iter()
        .map(|&(experiment, i)| {
            let samples = simulated(experiment, false, c.seed + i as u64)?;
            let e = ramp_errors(&samples, &robot, table)?;
            tick(format!("{experiment} run {}", i + 1));
            Ok::<_, ExperimentError>(e)
        })
        .collect::<Result<Vec<_>, _>>()?;
    let mut rows = loop_rows(c, &loop_results);
    rows.extend(ramp_rows(c, &ramp_results));
    Ok(rows)
}

/// One simulated loop replayed by every position method: each method's
/// |return error| (x, y) and its share of the mean encoder distance.
fn loop_run(
    experiment: &str,
    ccw: bool,
    seed: u64,
    robot: &Robot,
    table: &Arc<Table>,
) -> Result<LoopRun, ExperimentError> {
    let samples = simulated(experiment, ccw, seed)?;
    let mut errors = Vec::with_capacity(POSITION_METHODS.len());
    let mut distance = Vec::with_capacity(POSITION_METHODS.len());
    for method in POSITION_METHODS {
        let report = replay(
            &samples,
            with_terrain(robot, method),
            mode(method),
            Some(table),
            |_, _| {},
        )?;
        let e = report.return_error.ok_or(ExperimentError::NoTruth)?;
        errors.push((e.x.abs(), e.y.abs()));
        distance.push(report.distance_m / POSITION_METHODS.len() as f64);
    }
    Ok((errors, distance))
}

/// Per method of one loop run: |return error| (x, y), and its share of the
/// mean distance (added up in order by `loop_rows`).
type LoopRun = (Vec<(f64, f64)>, Vec<f64>);

/// The loop rows, from the runs in `run`'s order (experiment, direction, run).
fn loop_rows(c: &Config, results: &[LoopRun]) -> Vec<Row> {
    let mut rows = Vec::new();
    let mut runs = results.chunks(c.runs);
    for experiment in LOOPS {
        for ccw in [true, false] {
            let dir = if ccw { "ccw" } else { "cw" };
            let chunk = runs.next().unwrap_or_default();
            let mut errors = vec![Vec::new(); POSITION_METHODS.len()];
            let mut distance = 0.0;
            for (run_errors, shares) in chunk {
                for (m, (e, d)) in run_errors.iter().zip(shares).enumerate() {
                    errors[m].push(*e);
                    distance += d;
                }
            }
            let distance = distance / c.runs as f64;
            for (m, method) in POSITION_METHODS.iter().enumerate() {
                rows.push(Row {
                    experiment,
                    direction: Some(dir),
                    method,
                    runs: c.runs,
                    figures: eq31(&errors[m], distance),
                    paper: paper::position(experiment, ccw, method),
                });
            }
        }
    }
    rows
}

/// The ramp rows, from the runs in `run`'s order (experiment, run).
fn ramp_rows(c: &Config, results: &[[f64; 3]]) -> Vec<Row> {
    let mut rows = Vec::new();
    for (experiment, chunk) in RAMPS.into_iter().zip(results.chunks(c.runs)) {
        let mut sums = [0.0; 3];
        for e in chunk {
            for k in 0..3 {
                sums[k] += e[k] / c.runs as f64;
            }
        }
        for (k, method) in ["rear", "front", "both"].into_iter().enumerate() {
            rows.push(Row {
                experiment,
                direction: None,
                method,
                runs: c.runs,
                figures: Figures::Ramp { error_deg: sums[k] },
                paper: paper::ramp(method),
            });
        }
    }
    rows
}

fn simulated(scenario: &str, ccw: bool, seed: u64) -> Result<Vec<Sample>, SimError> {
    let spec = Spec::new(scenario, ccw, Platform::Segway, seed, Noise::Realistic);
    crate::sim::samples(&spec)
}

/// The Segway with its IR geometry solved from a pitch-in-place run.
fn calibrated_robot(seed: u64, table: &Arc<Table>) -> Result<Robot, ExperimentError> {
    let mut robot = Robot::default_for(Platform::Segway);
    let samples = simulated("pitch-in-place", false, seed)?;
    let mut obs = Vec::new();
    replay(
        &samples,
        robot.clone(),
        Mode::Flexnav,
        Some(table),
        |s, e| obs.extend(calibrate_ir::observation(s, e)),
    )?;
    robot.geometry = calibrate_ir::solve(&obs, &robot.geometry)?.geometry;
    Ok(robot)
}

fn mode(method: &str) -> Mode {
    match method {
        "flat2d" => Mode::Flat2d,
        "gyro3d" => Mode::Gyro3d,
        "complementary" => Mode::Complementary,
        _ => Mode::Flexnav,
    }
}

/// FLEXnav without IR treats the terrain as flat; with IR it uses β.
/// The baselines, like the paper's, know nothing of the IR sensors either.
fn with_terrain(robot: &Robot, method: &str) -> Robot {
    let mut r = robot.clone();
    r.terrain = Some(if method == "flexnav_ir" {
        Terrain::Ir
    } else {
        Terrain::Flat
    });
    r
}

/// Eq. 31 over the runs, and hypot(X_e, Y_e) / distance.
fn eq31(errors: &[(f64, f64)], distance_m: f64) -> Figures {
    let n = errors.len().max(1) as f64;
    let x = errors.iter().map(|e| e.0).sum::<f64>() / n;
    let y = errors.iter().map(|e| e.1).sum::<f64>() / n;
    Figures::Position {
        x_e_mm: x * 1e3,
        y_e_mm: y * 1e3,
        pct_of_distance: 100.0 * x.hypot(y) / distance_m,
    }
}

/// E(β_R), E(β_F), E(β_RF) of one ramp run, deg: the mean |θ − β − Θ| over
/// the samples on the incline (true terrain pitch above half the ramp's),
/// with θ from FLEXnav. A sample where that sensor is out of range holds
/// its last estimate.
fn ramp_errors(
    samples: &[Sample],
    robot: &Robot,
    table: &Arc<Table>,
) -> Result<[f64; 3], BindError> {
    let peak = samples
        .iter()
        .filter_map(|s| s.true_terrain_pitch)
        .fold(0.0f64, |m, p| m.max(p.abs()));
    let (mut last, mut sums, mut n) = ([0.0f64; 3], [0.0; 3], 0usize);
    replay(
        samples,
        robot.clone(),
        Mode::Flexnav,
        Some(table),
        |s, e| {
            for (k, b) in [e.ir.rear, e.ir.front, e.ir.both].into_iter().enumerate() {
                if let Some(b) = b {
                    last[k] = b;
                }
            }
            match s.true_terrain_pitch {
                Some(truth) if truth.abs() > 0.5 * peak => {
                    for k in 0..3 {
                        sums[k] += (e.attitude[1] - last[k] - truth).abs();
                    }
                    n += 1;
                }
                _ => {}
            }
        },
    )?;
    Ok(sums.map(|s| (s / n.max(1) as f64).to_degrees()))
}
