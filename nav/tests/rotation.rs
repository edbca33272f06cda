//! The attitude core on SO(3) with perfect sensors, far outside the
//! Segway's small-angle world: a tumble at 720 deg/s about an axis that
//! itself turns, through pitch ±90° and roll ±180°.

use flexnav_engine::Table;
use flexnav_nav::attitude::{self, EARTH_RATE_RAD_S};
use flexnav_nav::log::Sample;
use flexnav_nav::navigator::Mode;
use flexnav_nav::robot::{Platform, Robot};
use flexnav_nav::session::Session;
use nalgebra::{UnitQuaternion, Vector3};
use std::path::Path;

const RATE_HZ: f64 = 200.0;
const G: f64 = 9.81;

/// Truth: a spin at 720 deg/s about body x (so body y sweeps through the
/// vertical, pitch ±90°, and body z through the floor, roll ±180°), the
/// spinning body precessing about nav z at 90 deg/s. The body rate is
/// 720 deg/s about x plus 90 deg/s about nav z seen in the body, an axis
/// that turns in the body frame at the spin rate. R(0) = I: level,
/// heading 0, as the navigator starts.
fn truth(t: f64) -> UnitQuaternion<f64> {
    let precession = UnitQuaternion::from_scaled_axis(Vector3::z() * 90f64.to_radians() * t);
    let spin = UnitQuaternion::from_scaled_axis(Vector3::x() * 720f64.to_radians() * t);
    precession * spin
}

/// What perfect sensors read: the body rate over each sample (its
/// rotation vector over dt) plus Earth's rate in the body frame at the
/// start of the sample, and the specific force of a body at rest
/// everywhere but in its attitude.
fn samples(seconds: f64, latitude_deg: f64) -> Vec<Sample> {
    let (s, c) = latitude_deg.to_radians().sin_cos();
    let earth_nav = Vector3::new(0.0, c, s) * EARTH_RATE_RAD_S;
    let dt = 1.0 / RATE_HZ;
    let n = (seconds * RATE_HZ).round() as usize;
    (0..=n)
        .map(|k| {
            let t = k as f64 * dt;
            let q = truth(t);
            let w = if k == 0 {
                Vector3::zeros()
            } else {
                let before = truth(t - dt);
                (before.inverse() * q).scaled_axis() / dt
                    + before.inverse_transform_vector(&earth_nav)
            };
            let f = q.inverse_transform_vector(&(Vector3::z() * G));
            let att = attitude::euler_of_orientation(&q);
            Sample {
                t,
                gyro: [w.x, w.y, w.z],
                acc: [Some(f.x), Some(f.y), Some(f.z)],
                true_att: Some(att),
                ..Sample::default()
            }
        })
        .collect()
}

fn robot() -> Robot {
    let mut robot = Robot::default_for(Platform::Rigid);
    robot.site.gravity_m_s2 = G;
    robot
}

fn imu_rules() -> Table {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../rulesets/flexnav-imu.fuzz");
    flexnav_engine::load::load(&path).expect("ruleset").table
}

/// Runs the samples; returns the worst and the final angle between the
/// estimated and the true orientation, deg.
fn tumble(mode: Mode, table: Option<&Table>) -> (f64, f64) {
    let robot = robot();
    let latitude = robot.site.latitude_deg;
    let mut session =
        Session::new(robot, mode, table.cloned().map(std::sync::Arc::new)).expect("bind");
    let mut worst = 0.0f64;
    let mut last = 0.0;
    for s in samples(3.0, latitude) {
        let e = session.step(&s);
        let nav = session.navigator();
        let truth = truth(s.t);
        last = nav.orientation().angle_to(&truth).to_degrees();
        // The Euler angles read off for the output are the same attitude.
        let back = attitude::orientation(e.attitude);
        assert!(
            back.angle_to(&nav.orientation()) < 1e-8,
            "Euler output at t = {}",
            s.t
        );
        worst = worst.max(last);
    }
    (worst, last)
}

#[test]
fn the_tumble_passes_both_singularities() {
    let att: Vec<_> = samples(3.0, 0.0)
        .iter()
        .filter_map(|s| s.true_att)
        .collect();
    let max_pitch = att.iter().map(|a| a[1].abs()).fold(0.0, f64::max);
    let max_roll = att.iter().map(|a| a[0].abs()).fold(0.0, f64::max);
    assert!(
        max_pitch.to_degrees() > 88.0,
        "max pitch {}",
        max_pitch.to_degrees()
    );
    assert!(
        max_roll.to_degrees() > 179.0,
        "max roll {}",
        max_roll.to_degrees()
    );
}

#[test]
fn a_720_deg_s_tumble_ends_within_a_hundredth_of_a_degree_gyro_only() {
    let (worst, last) = tumble(Mode::Gyro3d, None);
    assert!(last < 0.01, "final error {last} deg");
    assert!(worst < 0.01, "worst error {worst} deg");
}

#[test]
fn a_720_deg_s_tumble_with_the_imu_rules_stays_on_the_truth() {
    // Perfect accelerometers agree with the gyros at every sample, so the
    // fusion must not pull the attitude anywhere, whatever the gains.
    let table = imu_rules();
    let (worst, last) = tumble(Mode::Flexnav, Some(&table));
    assert!(
        last < 0.01 && worst < 0.01,
        "final {last}, worst {worst} deg"
    );
}

#[test]
fn the_complementary_filter_survives_the_tumble() {
    // A fixed gain on perfect accelerometers: no NaN at pitch 90, no jump at
    // roll 180, no drift.
    let (worst, _) = tumble(Mode::Complementary, None);
    assert!(worst < 0.01, "worst {worst} deg");
}
