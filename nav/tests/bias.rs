//! Learning the gyro bias while driving, from the wheels' yaw rate: the
//! mechanism on a constructed log, and the heading of a long simulated
//! drive with a drifting MEMS gyro, with and without the estimator.

use flexnav_nav::attitude::angle_difference;
use flexnav_nav::log::{LogReader, Sample};
use flexnav_nav::navigator::{BiasModel, Mode};
use flexnav_nav::robot::{Platform, Robot};
use flexnav_nav::session::Session;
use flexnav_nav::sim::{simulate, GyroGrade, Noise, Spec};
use std::path::Path;
use std::sync::Arc;

const RATE_HZ: f64 = 100.0;
const G: f64 = 9.81;

fn repo(path: &str) -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..").join(path)
}

/// Trusts the wheels on every sample: the filter alone sets the pace.
const ALWAYS_TRUST: &str = r#"
system learn "constant gains"
input yaw_rate_gap [0, 10] deg/s
  ANY = trapezoid(0, 0, 10, 10)
output phi_tau [0, 0.1] 1
  NONE = constant(0)
  defuzzify weighted_average
output theta_tau [0, 0.1] 1
  NONE = constant(0)
  defuzzify weighted_average
output bias_tau [0, 1] 1
  FULL = constant(1)
  defuzzify weighted_average
rules
  if yaw_rate_gap is ANY then phi_tau is NONE and theta_tau is NONE and bias_tau is FULL
"#;

/// A robot driving straight from its first sample (rates above
/// `still_rate_deg_s`: no static calibration) with a 2 deg/s z bias and
/// wheels that say "straight": the bias it has learnt after a minute.
fn learnt(model: Option<BiasModel>, wheels: bool) -> f64 {
    let table = flexnav_engine::compile_source(ALWAYS_TRUST)
        .expect("compiles")
        .table;
    let mut robot = Robot::default_for(Platform::Rigid);
    robot.site.gravity_m_s2 = G;
    robot.bias = model;
    let mut session = Session::new(robot, Mode::Flexnav, Some(Arc::new(table))).expect("bind");
    let bias_deg_s: f64 = 2.0;
    for k in 0..(60.0 * RATE_HZ) as usize {
        let s = Sample {
            t: k as f64 / RATE_HZ,
            gyro: [0.0, 0.0, bias_deg_s.to_radians()],
            // A small vibration keeps the robot from looking still.
            acc: [Some(0.3 * (k as f64).sin()), Some(0.0), Some(G)],
            wheel_yaw_rate: wheels.then_some(0.0),
            ..Sample::default()
        };
        session.step(&s);
    }
    session.navigator().bias()[2].to_degrees()
}

fn model(initial_deg_s: f64, wheel_deg_s: f64) -> BiasModel {
    BiasModel {
        initial_deg_s,
        calibrated_deg_s: 0.01,
        drift_deg_s_per_sqrt_s: 0.0,
        wheel_deg_s,
        wheel_correlation_s: 10.0,
    }
}

#[test]
fn trusted_wheels_teach_the_bias_of_a_robot_that_never_stood_still() {
    let with = learnt(Some(model(3.0, 0.05)), true);
    assert!((with - 2.0).abs() < 0.01, "learnt {with} deg/s");
}

#[test]
fn without_wheels_or_without_a_bias_model_nothing_is_learnt() {
    assert_eq!(learnt(Some(model(3.0, 0.05)), false), 0.0);
    assert_eq!(learnt(None, true), 0.0);
}

#[test]
fn wheels_no_better_than_the_gyro_move_its_bias_only_part_of_the_way() {
    // Turn-on uncertainty 0.5 deg/s, wheels good to 1 deg/s over 10 s: six
    // independent looks in a minute leave the wheels' 1/√6 ≈ 0.4 deg/s,
    // comparable to the prior, so the estimate stops well short of 2.
    let part = learnt(Some(model(0.5, 1.0)), true);
    assert!(part > 0.5 && part < 1.5, "learnt {part} deg/s");
}

/// The heading error at the end of the simulated ten-minute drive with a
/// MEMS gyro whose bias drifts by 0.1 deg/s after the static calibration,
/// deg, with the shipped robot file and IMU ruleset, and with the same robot
/// without its `[bias]` model.
fn final_heading_error_deg(seed: u64, estimator: bool) -> f64 {
    let mut spec = Spec::new("long-drive", true, Platform::Rigid, seed, Noise::Realistic);
    spec.gyro = GyroGrade::Mems;
    let mut log = Vec::new();
    simulate(&spec, &mut log).expect("simulate");
    let mut robot = Robot::load(&repo("robots/rigid-mems.toml")).expect("robot file");
    assert!(robot.bias.is_some(), "the shipped robot learns the bias");
    if !estimator {
        robot.bias = None;
    }
    let table = flexnav_engine::load::load(&repo("rulesets/flexnav-imu.fuzz"))
        .expect("ruleset")
        .table;
    let mut session = Session::new(robot, Mode::Flexnav, Some(Arc::new(table))).expect("bind");
    let mut reader = LogReader::new(&log[..]).expect("header");
    let mut last = None;
    while let Some(s) = reader.next_sample(true) {
        let s = s.expect("simulated rows are valid");
        let e = session.step(&s);
        last = Some((s.true_att.expect("truth")[2], e.attitude[2]));
    }
    let (truth, estimate) = last.expect("rows");
    angle_difference(estimate, truth).to_degrees().abs()
}

#[test]
fn learning_the_bias_from_the_wheels_holds_the_heading_of_a_drifting_mems_gyro() {
    let mut with_sum = 0.0;
    let mut without_sum = 0.0;
    for seed in 1..=3 {
        let with = final_heading_error_deg(seed, true);
        let without = final_heading_error_deg(seed, false);
        // Without: half the 0.1 deg/s drift over ten minutes, about 30 deg.
        assert!(without > 15.0, "seed {seed}: {without} deg without");
        assert!(with < without, "seed {seed}: {with} vs {without} deg");
        with_sum += with;
        without_sum += without;
    }
    // With: the floor is the wheels' own straight-line error (a diameter
    // mismatch of 0.03 %, 0.03 deg/s), not the gyro's drift.
    assert!(
        with_sum < 0.5 * without_sum,
        "mean {} deg with, {} without",
        with_sum / 3.0,
        without_sum / 3.0
    );
}
