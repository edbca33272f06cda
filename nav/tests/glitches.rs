//! What the navigator does with what a real log can hold and a simulated
//! one does not: an odometer whose count is reset mid-drive, a still start
//! too short for the static calibration, a gyro bias that drifts toward the
//! stillness threshold or powers up far past it, a gyro glitch that throws the attitude far off,
//! and (through the library, which no reader guards) a repeated timestamp.

use flexnav_nav::log::{LogReader, Sample};
use flexnav_nav::navigator::{Calibrated, Estimate, Mode};
use flexnav_nav::robot::{Platform, Robot};
use flexnav_nav::session::Session;
use flexnav_nav::sim::{simulate, Noise, Spec};
use std::sync::Arc;

/// The samples of a simulated rigid-robot drive.
fn drive() -> Vec<Sample> {
    let spec = Spec::new("ramp-laps", true, Platform::Rigid, 5, Noise::Realistic);
    let mut log = Vec::new();
    simulate(&spec, &mut log).expect("simulate");
    let mut reader = LogReader::new(&log[..]).expect("header");
    let mut samples = Vec::new();
    while let Some(s) = reader.next_sample(true) {
        samples.push(s.expect("simulated rows are valid"));
    }
    samples
}

/// Every estimate of a replay in gyro3d mode, and the odometer resets the
/// navigator counted.
fn replay(samples: &[Sample]) -> (Vec<Estimate>, usize) {
    let robot = Robot::default_for(Platform::Rigid);
    let mut session = Session::new(robot, Mode::Gyro3d, None).expect("bind");
    let estimates = samples.iter().map(|s| session.step(s)).collect();
    (estimates, session.navigator().odometer_resets)
}

fn distance_xy(a: &Estimate, b: &Estimate) -> f64 {
    (a.position[0] - b.position[0]).hypot(a.position[1] - b.position[1])
}

#[test]
fn an_odometer_reset_costs_one_sample_of_motion_not_the_distance_so_far() {
    let samples = drive();
    let (plain, resets) = replay(&samples);
    assert_eq!(resets, 0, "a simulated odometer never resets");
    // The count restarts from zero halfway: every later reading is less by
    // the distance driven until then.
    let k = samples.len() / 2;
    let before = samples[k - 1]
        .odo_dist
        .expect("the simulator logs encoders");
    assert!(before > 5.0, "{before} m driven by the reset");
    let mut reset = samples.clone();
    for s in &mut reset[k..] {
        s.odo_dist = s.odo_dist.map(|d| d - before);
    }
    let (after_reset, resets) = replay(&reset);
    assert_eq!(resets, 1);
    // The one increment at the reset is lost: at most the distance the
    // robot covers in a sample, then the tracks run parallel.
    let one_step = samples[k].odo_dist.unwrap() - before;
    let gap = distance_xy(plain.last().unwrap(), after_reset.last().unwrap());
    assert!(
        gap <= one_step.abs() + 1e-9,
        "final positions {gap} m apart, one sample moves {one_step} m"
    );
    let driven = |e: &[Estimate]| e.last().unwrap().distance;
    assert!((driven(&plain) - driven(&after_reset) - one_step.abs()).abs() < 1e-9);
}

#[test]
fn a_repeated_timestamp_changes_nothing() {
    let samples = drive();
    let (plain, _) = replay(&samples);
    let mut repeated = samples.clone();
    // The same stamp again, with other readings: no time passed, so no
    // rate can be integrated (a speed over it would be 0/0).
    let k = samples.len() / 3;
    let mut again = samples[k];
    again.odo_dist = again.odo_dist.map(|d| d + 0.5);
    again.gyro[2] += 1.0;
    repeated.insert(k + 1, again);
    let (estimates, resets) = replay(&repeated);
    assert_eq!(resets, 0);
    assert_eq!(estimates[k + 1], estimates[k]);
    let last = estimates.last().unwrap();
    assert_eq!(last.position, plain.last().unwrap().position);
    assert_eq!(last.attitude, plain.last().unwrap().attitude);
}

#[test]
fn a_still_start_shorter_than_the_window_but_as_long_as_rule_2s_calibrates() {
    let samples = drive();
    let robot = Robot::default_for(Platform::Rigid);
    let (window, rule2) = (
        robot.calibration.still_window_s,
        robot.calibration.rule2_window_s,
    );
    // Where the simulated robot starts to move: its encoders first count.
    let moves = samples
        .iter()
        .position(|s| s.odo_dist.is_some_and(|d| d > 0.0))
        .expect("the robot drives");
    let t_move = samples[moves].t;
    assert!(
        t_move >= window,
        "the simulator starts still for {t_move} s"
    );
    // Keep the last (rule2 + window) / 2 seconds of the still start.
    let keep_s = 0.5 * (rule2 + window);
    let short: Vec<Sample> = samples
        .iter()
        .filter(|s| s.t >= t_move - keep_s)
        .copied()
        .collect();
    let mut session = Session::new(robot, Mode::Gyro3d, None).expect("bind");
    for s in &short {
        session.step(s);
    }
    match session.navigator().calibration() {
        Calibrated::Done(over) => assert!(
            over >= rule2 && over < window,
            "calibrated over {over} s of a {keep_s} s still start"
        ),
        other => panic!("a {keep_s} s still start gave {other:?}"),
    }
}

/// Samples of an IMU at rest with gyro bias `bias_deg_s` (about body z),
/// from `t0` for `seconds` at 100 Hz; with `spin_deg_s` added it turns.
fn imu(t0: f64, seconds: f64, bias_deg_s: f64, spin_deg_s: f64) -> Vec<Sample> {
    let n = (seconds * 100.0) as usize;
    (0..n)
        .map(|k| Sample {
            t: t0 + k as f64 * 0.01,
            gyro: [0.0, 0.0, (bias_deg_s + spin_deg_s).to_radians()],
            acc: [Some(0.0), Some(0.0), Some(9.81)],
            ..Sample::default()
        })
        .collect()
}

#[test]
fn rule_2_judges_stillness_on_the_rates_without_the_bias_it_knows() {
    let robot = Robot::default_for(Platform::Rigid);
    let threshold = robot.calibration.still_rate_deg_s;
    // Calibrated at rest with a bias just under the threshold; a turn; at
    // rest again, the bias having drifted past it (a MEMS gyro warming up
    // drifts by tenths of a deg/s). Still is what the gyro measures beyond
    // the bias it is known to have, so Rule 2 re-estimates it.
    let before = 0.9 * threshold;
    let after = before + 0.3 * threshold;
    let mut samples = imu(0.0, 6.0, before, 0.0);
    samples.extend(imu(6.0, 4.0, before, 30.0));
    samples.extend(imu(10.0, 6.0, after, 0.0));
    let mut session = Session::new(robot, Mode::Complementary, None).expect("bind");
    for s in &samples {
        session.step(s);
    }
    let nav = session.navigator();
    assert!(matches!(nav.calibration(), Calibrated::Done(_)));
    assert_eq!(nav.bias_updates, 1, "Rule 2 updates");
    let bias_deg_s = nav.bias()[2].to_degrees();
    // The bias leaves Earth's rate out: at most 15 deg/h, 0.0042 deg/s.
    assert!(
        (bias_deg_s - after).abs() < 0.005,
        "bias {bias_deg_s} deg/s, drifted to {after}"
    );
}

/// How the navigator calibrates `samples`, and the z bias it found, deg/s.
fn calibration_of(robot: Robot, samples: &[Sample]) -> (Calibrated, f64) {
    let mut session = Session::new(robot, Mode::Complementary, None).expect("bind");
    for s in samples {
        session.step(s);
    }
    let nav = session.navigator();
    (nav.calibration(), nav.bias()[2].to_degrees())
}

#[test]
fn a_gyro_that_powers_up_far_past_the_rest_threshold_still_calibrates() {
    // At rest with a zero-rate offset of 3 deg/s (a consumer MEMS part's
    // is specified to +-3 to +-5), then a turn.
    let mut robot = Robot::default_for(Platform::Rigid);
    let offset = 3.0;
    assert!(offset > robot.calibration.still_rate_deg_s);
    let mut samples = imu(0.0, 6.0, offset, 0.0);
    samples.extend(imu(6.0, 4.0, offset, 30.0));
    // Judged on the raw rates, the rest is never seen.
    let (calibration, _) = calibration_of(robot.clone(), &samples);
    assert_eq!(calibration, Calibrated::SkippedMoving);
    // With the sensor's bound above the offset, the rest is rates steady
    // about their mean, and the mean is the bias.
    robot.calibration.turn_on_bias_deg_s = Some(5.0);
    let (calibration, bias_deg_s) = calibration_of(robot.clone(), &samples);
    assert!(
        matches!(calibration, Calibrated::Done(_)),
        "{calibration:?}"
    );
    assert!(
        (bias_deg_s - offset).abs() < 0.005,
        "bias {bias_deg_s} deg/s"
    );
    // A mean past the bound is a slow turn, not a bias.
    robot.calibration.turn_on_bias_deg_s = Some(2.0);
    let (calibration, _) = calibration_of(robot, &samples);
    assert_eq!(calibration, Calibrated::SkippedMoving);
}

#[test]
fn motion_about_a_small_mean_is_no_rest_however_wide_the_bias_bound() {
    // Swinging back and forth (+-10 deg/s at 0.5 Hz, mean zero) from the
    // first sample: the mean is well within any bias bound, the rates are
    // not steady about it.
    let mut robot = Robot::default_for(Platform::Rigid);
    robot.calibration.turn_on_bias_deg_s = Some(5.0);
    let mut samples = imu(0.0, 10.0, 0.0, 0.0);
    for s in &mut samples {
        s.gyro[2] = (10.0 * (std::f64::consts::PI * s.t).sin()).to_radians();
    }
    let (calibration, _) = calibration_of(robot, &samples);
    assert_eq!(calibration, Calibrated::SkippedMoving);
}

/// The worst angle between estimated and true gravity, deg, over the
/// samples from `from_s` on.
fn worst_tilt_after(samples: &[Sample], estimates: &[Estimate], from_s: f64) -> f64 {
    let up = |[r, p, _]: [f64; 3]| [-r.sin() * p.cos(), p.sin(), r.cos() * p.cos()];
    samples
        .iter()
        .zip(estimates)
        .filter(|(s, _)| s.t >= from_s)
        .map(|(s, e)| {
            let (a, b) = (up(e.attitude), up(s.true_att.expect("truth")));
            let dot = a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
            dot.clamp(-1.0, 1.0).acos().to_degrees()
        })
        .fold(0.0, f64::max)
}

#[test]
fn the_imu_rules_pull_an_attitude_thrown_far_off_back_to_gravity() {
    // One second of a gyro reading 30 deg/s about body x that the body did
    // not turn (a glitch; a dropout or an unknown bias does the same): the
    // estimate leans 30 degrees, and from then on every sample disagrees
    // with it by that much, as an acceleration would.
    let mut samples = drive();
    let glitch_s = samples[samples.len() / 3].t;
    for s in samples
        .iter_mut()
        .filter(|s| (glitch_s..glitch_s + 1.0).contains(&s.t))
    {
        s.gyro[0] += 30f64.to_radians();
    }
    let source = std::fs::read_to_string(
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../rulesets/flexnav-imu.fuzz"),
    )
    .expect("the shipped IMU rules");
    let run = |source: &str| {
        let mut robot = Robot::default_for(Platform::Rigid);
        // Rule 2 would re-level at the robot's next stop: keep it out, so
        // only the rules can bring the attitude back.
        robot.calibration.rule2_window_s = 1e9;
        let table = flexnav_engine::compile_source(source)
            .expect("compiles")
            .table;
        let mut session = Session::new(robot, Mode::Flexnav, Some(Arc::new(table))).expect("bind");
        let estimates: Vec<Estimate> = samples.iter().map(|s| session.step(s)).collect();
        worst_tilt_after(&samples, &estimates, glitch_s + 30.0)
    };
    let shipped = run(&source);
    assert!(
        shipped < 2.0,
        "30 s after the glitch the tilt is {shipped} deg off"
    );
    // Without the rule on the mean gravity the gyros carry the error on.
    let without: String = source
        .lines()
        .filter(|l| !l.trim_start().starts_with("R5:"))
        .map(|l| format!("{l}\n"))
        .collect();
    assert_ne!(without, source);
    let stuck = run(&without);
    assert!(stuck > 10.0, "without R5 the tilt is {stuck} deg off");
}
