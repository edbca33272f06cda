//! The navigator against the simulator's truth: noise-free consistency, the
//! fusion beating its baselines, and pinned summaries at fixed seeds.

use flexnav_engine::Table;
use flexnav_nav::attitude::angle_difference;
use flexnav_nav::log::{LogReader, Sample};
use flexnav_nav::navigator::{Estimate, Mode};
use flexnav_nav::robot::{Platform, Robot};
use flexnav_nav::session::Session;
use flexnav_nav::sim::{simulate, Noise, Spec, SIM_GEOMETRY};
use flexnav_nav::trajectory::{Report, Summary};
use std::path::Path;

fn log(scenario: &str, ccw: bool, platform: Platform, seed: u64, noise: Noise) -> Vec<u8> {
    let spec = Spec::new(scenario, ccw, platform, seed, noise);
    let mut out = Vec::new();
    simulate(&spec, &mut out).expect("simulate");
    out
}

fn ruleset(name: &str) -> Table {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../rulesets")
        .join(name);
    flexnav_engine::load::load(&path)
        .unwrap_or_else(|e| panic!("{name}: {e:?}"))
        .table
}

/// Replays a log; returns every sample with its estimate, and the summary.
fn replay(log: &[u8], robot: Robot, mode: Mode) -> (Vec<(Sample, Estimate)>, Report) {
    let table = (mode == Mode::Flexnav).then(|| std::sync::Arc::new(ruleset("flexnav.fuzz")));
    let mut session = Session::new(robot, mode, table).expect("bind");
    let mut reader = LogReader::new(log).expect("header");
    let mut rows = Vec::new();
    let mut summary = Summary::default();
    while let Some(s) = reader.next_sample(true) {
        let s = s.expect("simulated rows are valid");
        let e = session.step(&s);
        summary.add(&s, &e);
        rows.push((s, e));
    }
    summary.note_calibration(session.navigator());
    (rows, summary.report())
}

fn max_attitude_error(rows: &[(Sample, Estimate)]) -> f64 {
    rows.iter()
        .filter_map(|(s, e)| s.true_att.map(|t| (t, e.attitude)))
        .flat_map(|(t, a)| (0..3).map(move |k| angle_difference(a[k], t[k]).abs()))
        .fold(0.0, f64::max)
}

/// The robot with the simulator's true IR geometry, as `calibrate-ir` finds it.
fn calibrated(platform: Platform) -> Robot {
    let mut robot = Robot::default_for(platform);
    robot.geometry = SIM_GEOMETRY;
    robot
}

/// A robot that never judges itself still: with noise-free gyros the bias is
/// exactly zero, and averaging a balancing Segway's sway would only add one.
fn never_still(platform: Platform) -> Robot {
    let mut robot = calibrated(platform);
    robot.calibration.still_rate_deg_s = 0.0;
    robot
}

#[test]
fn eq1_on_noise_free_rates_reproduces_the_truth_attitude() {
    for (scenario, platform) in [
        ("ramp-laps", Platform::Rigid),
        ("pitch-in-place", Platform::Segway),
        ("grass", Platform::Segway),
    ] {
        let log = log(scenario, true, platform, 3, Noise::None);
        let (rows, _) = replay(&log, never_still(platform), Mode::Gyro3d);
        let err = max_attitude_error(&rows);
        assert!(err < 1e-6, "{scenario}: max attitude error {err:e} rad");
    }
}

#[test]
fn a_noise_free_log_replays_onto_its_truth_path() {
    for (scenario, platform, ccw) in [
        ("ramp-laps", Platform::Rigid, false),
        ("asphalt", Platform::Segway, true),
        ("carpet", Platform::Rigid, false),
    ] {
        let log = log(scenario, ccw, platform, 5, Noise::None);
        let (rows, report) = replay(&log, never_still(platform), Mode::Gyro3d);
        let worst = rows
            .iter()
            .filter_map(|(s, e)| s.true_pos.map(|t| (t, e.position)))
            .map(|(t, p)| (0..3).map(|k| (p[k] - t[k]).powi(2)).sum::<f64>().sqrt())
            .fold(0.0, f64::max);
        let per_100m_mm = worst * 1e3 / (report.distance_m / 100.0);
        assert!(
            per_100m_mm < 1.0,
            "{scenario}: {per_100m_mm} mm per 100 m over {} m",
            report.distance_m
        );
    }
}

#[test]
fn flexnav_tilt_beats_gyro_only_and_accelerometer_only_on_a_segway() {
    // The paper's longest drive (250 m, 8 minutes, starts and stops at every
    // corner), both directions, three seeds: the mean RMS tilt error. Over
    // one short run a FOG alone can be as good (its drift is small); what the
    // rules buy is bounded error run after run, which the mean shows.
    let mut sums = [0.0; 3];
    let mut runs = 0.0;
    for (ccw, seed) in [
        (true, 1),
        (false, 1),
        (true, 2),
        (false, 2),
        (true, 3),
        (false, 3),
    ] {
        let log = log("asphalt", ccw, Platform::Segway, seed, Noise::Realistic);
        for (k, mode) in [Mode::Flexnav, Mode::Gyro3d, Mode::Accel]
            .into_iter()
            .enumerate()
        {
            let (_, r) = replay(&log, Robot::default_for(Platform::Segway), mode);
            sums[k] += r.tilt_rmse_deg.expect("truth attitude");
        }
        runs += 1.0;
    }
    let [fuzzy, gyro, accel] = sums.map(|s| s / runs);
    assert!(
        fuzzy < 0.8 * gyro && fuzzy < 0.5 * accel,
        "mean tilt RMS: flexnav {fuzzy:.3} deg, gyro3d {gyro:.3}, accel {accel:.3}"
    );
}

#[test]
fn a_log_that_starts_moving_calibrates_at_its_first_still_stretch() {
    // Drop the simulator's still start: the log begins mid-drive, as the
    // Husky recording does.
    let full = log("asphalt", false, Platform::Rigid, 4, Noise::Realistic);
    let text = String::from_utf8(full).expect("utf-8");
    let mut lines = text.lines();
    let header = lines.next().expect("header");
    let moving: Vec<&str> = lines.skip(1000).collect();
    let cut = format!("{header}\n{}\n", moving.join("\n"));
    let (_, report) = replay(
        cut.as_bytes(),
        Robot::default_for(Platform::Rigid),
        Mode::Gyro3d,
    );
    assert!(
        report
            .calibration
            .starts_with("moving at the start; bias from"),
        "{}",
        report.calibration
    );
    // The bias it found is the one the whole log's still start gives.
    let bias = |text: &[u8]| {
        let robot = Robot::default_for(Platform::Rigid);
        let mut session = Session::new(robot, Mode::Gyro3d, None).expect("bind");
        let mut reader = LogReader::new(text).expect("header");
        while let Some(s) = reader.next_sample(true) {
            session.step(&s.expect("simulated rows are valid"));
        }
        session.navigator().bias()
    };
    let (late, early) = (bias(cut.as_bytes()), bias(text.as_bytes()));
    for k in 0..3 {
        let gap_deg_s = (late[k] - early[k]).abs().to_degrees();
        assert!(
            gap_deg_s < 0.01,
            "axis {k}: the late bias is {gap_deg_s} deg/s off"
        );
    }
}

fn rounded(r: &Report) -> String {
    let f = |v: Option<f64>| v.map_or("-".to_string(), |v| format!("{v:.3}"));
    format!(
        "dist {:.2} m  err x {} y {} mm  {} %  tilt {} deg  heading {} deg",
        r.distance_m,
        f(r.return_error.map(|e| e.x * 1e3)),
        f(r.return_error.map(|e| e.y * 1e3)),
        f(r.error_pct_of_distance),
        f(r.tilt_rmse_deg),
        f(r.heading_rmse_deg),
    )
}

#[test]
fn scenario_summaries_at_fixed_seeds() {
    let modes = [
        Mode::Flat2d,
        Mode::Gyro3d,
        Mode::Accel,
        Mode::Complementary,
        Mode::Flexnav,
    ];
    let mut out = String::new();
    for (scenario, ccw) in [("carpet", true), ("grass", false)] {
        let log = log(scenario, ccw, Platform::Segway, 11, Noise::Realistic);
        for mode in modes {
            let (_, r) = replay(&log, calibrated(Platform::Segway), mode);
            out.push_str(&format!(
                "{scenario:7} {:13} {}\n",
                mode.name(),
                rounded(&r)
            ));
        }
    }
    insta::assert_snapshot!(out);
}

#[test]
fn a_noisy_accelerometer_with_a_scale_error_still_calibrates_at_rest() {
    // |f| reads 9.87 m/s^2 (not g) with 0.07 m/s^2 of noise and an outlier
    // in the first samples: the BROAD IMU at rest. Stillness is a steady |f|, not |f| = g.
    let mut text = String::from("t,gyro_x,gyro_y,gyro_z,acc_x,acc_y,acc_z\n");
    for k in 0..2000 {
        let noise = if k <= 1 {
            0.25
        } else {
            0.07 * (k as f64 * 12.9898).sin()
        };
        let t = k as f64 * 0.0035;
        text.push_str(&format!(
            "{t},0.001,-0.002,0.0015,0.08,0.11,{}\n",
            9.87 + noise
        ));
    }
    let samples = flexnav_nav::replay::read_all(text.as_bytes()).expect("valid");
    let mut robot = Robot::default_for(Platform::Rigid);
    robot.calibration.still_accel_m_s2 = 0.06; // as robots/rigid-4wd.toml
    let report = flexnav_nav::replay::replay(&samples, robot, Mode::Gyro3d, None, |_, _| {})
        .expect("replay");
    assert!(
        report.calibration.starts_with("static, over 5.00 s"),
        "{}",
        report.calibration
    );
}
