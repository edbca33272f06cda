//! However an IMU is mounted, the navigator's attitude errors are the same:
//! a hand-held motion with noisy sensors, run as recorded and as if the IMU
//! had been turned in its case (on its side, upside down, askew). The
//! inclination and heading errors are those of the error rotation, which a
//! turn of the body frame leaves alone, so any difference is the
//! estimator's: a heading hold tied to body y (whose yaw is undefined on its
//! side) showed up here as several times the heading error.

use flexnav_engine::Table;
use flexnav_nav::attitude::{self, Orientation};
use flexnav_nav::log::Sample;
use flexnav_nav::navigator::Mode;
use flexnav_nav::robot::{Platform, Robot};
use flexnav_nav::session::Session;
use flexnav_nav::sim::Rng;
use flexnav_nav::trajectory::Summary;
use nalgebra::{UnitQuaternion, Vector3};
use std::path::Path;

const RATE_HZ: f64 = 100.0;
const G: f64 = 9.81;
const STILL_S: f64 = 6.0;
const MOVING_S: f64 = 90.0;

/// A hand turning an IMU: after a still start, 3 s turns at 40 deg/s about
/// axes that change from turn to turn, each followed by a 1 s pause, so
/// the attitude wanders through large tilts (past 90° too).
fn truth_rate(t: f64) -> Vector3<f64> {
    if t < STILL_S {
        return Vector3::zeros();
    }
    let k = ((t - STILL_S) / 4.0).floor();
    if (t - STILL_S) - 4.0 * k >= 3.0 {
        return Vector3::zeros();
    }
    let axis = Vector3::new(
        (1.3 * k).sin(),
        (2.1 * k + 1.0).cos(),
        0.6 * (0.7 * k).sin(),
    );
    axis.normalize() * 40f64.to_radians()
}

/// Uniform noise in [-scale, scale] per axis, from the simulator's seeded
/// generator (the same on every run and platform).
fn noise(rng: &mut Rng, scale: f64) -> Vector3<f64> {
    Vector3::from_fn(|_, _| 2.0 * rng.uniform() - 1.0) * scale
}

/// The motion's samples, in the body frame of an IMU turned by `mount`
/// (body' = mount⁻¹ applied to body vectors: the truth attitude becomes
/// R·mount). Gyro noise 0.3 deg/s, a 0.1 deg/s bias and Earth's rate at
/// `latitude_deg`, accelerometer noise 0.1 m/s² and a hand's sway of
/// 0.3 m/s².
fn samples(mount: &Orientation, latitude_deg: f64) -> Vec<Sample> {
    let earth = attitude::earth_rate_nav(latitude_deg.to_radians(), true);
    let dt = 1.0 / RATE_HZ;
    let bias = Vector3::new(0.1, -0.07, 0.05).map(f64::to_radians);
    let mut rng = Rng::new(7);
    let mut q = Orientation::identity();
    let n = ((STILL_S + MOVING_S) * RATE_HZ) as usize;
    (0..n)
        .map(|k| {
            let t = k as f64 * dt;
            let w = truth_rate(t);
            q *= UnitQuaternion::from_scaled_axis(w * dt);
            let sway = Vector3::new((1.7 * t).sin(), (2.3 * t).cos(), 0.0) * 0.3;
            let sway = if t < STILL_S { Vector3::zeros() } else { sway };
            let f = q.inverse_transform_vector(&(Vector3::z() * G + sway));
            let earth_body = q.inverse_transform_vector(&earth);
            let gyro = w + earth_body + bias + noise(&mut rng, 0.3f64.to_radians());
            let acc = f + noise(&mut rng, 0.1);
            let (gyro, acc) = (
                mount.inverse_transform_vector(&gyro),
                mount.inverse_transform_vector(&acc),
            );
            Sample {
                t,
                gyro: [gyro.x, gyro.y, gyro.z],
                acc: [Some(acc.x), Some(acc.y), Some(acc.z)],
                true_att: Some(attitude::euler_of_orientation(&(q * mount))),
                movement: Some(t >= STILL_S),
                ..Sample::default()
            }
        })
        .collect()
}

fn imu_rules() -> Table {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../rulesets/flexnav-imu.fuzz");
    flexnav_engine::load::load(&path).expect("ruleset").table
}

/// (tilt RMS, heading RMS), deg, of a run in `mode` of the motion seen
/// through `mount`.
fn errors(mode: Mode, mount: &Orientation) -> (f64, f64) {
    let mut robot = Robot::default_for(Platform::Rigid);
    robot.site.gravity_m_s2 = G;
    // The default 0.5 deg/s per axis is within reach of this noise once a
    // mounting mixes the axes (up to 0.52 deg/s on one): the test is of
    // the attitude, not of the rest threshold.
    robot.calibration.still_rate_deg_s = 1.0;
    // At the pole Earth's rate is all vertical, so removing it does not
    // depend on the start heading, which a mounting changes and which the
    // navigator cannot know (it starts at heading 0).
    robot.site.latitude_deg = 90.0;
    let table = (mode == Mode::Flexnav).then(|| std::sync::Arc::new(imu_rules()));
    let latitude_deg = robot.site.latitude_deg;
    let mut session = Session::new(robot, mode, table).expect("bind");
    let mut summary = Summary::default();
    for s in samples(mount, latitude_deg) {
        let e = session.step(&s);
        summary.add(&s, &e);
    }
    let report = summary.report();
    (
        report.tilt_rmse_deg.expect("tilt"),
        report.heading_rmse_deg.expect("heading"),
    )
}

fn mounts() -> [(&'static str, Orientation); 4] {
    let turn = |axis: Vector3<f64>, deg: f64| {
        UnitQuaternion::from_axis_angle(&nalgebra::Unit::new_normalize(axis), deg.to_radians())
    };
    [
        ("on its side (x 90°)", turn(Vector3::x(), 90.0)),
        ("upside down (y 180°)", turn(Vector3::y(), 180.0)),
        (
            "askew ((1,1,0) 45°)",
            turn(Vector3::new(1.0, 1.0, 0.0), 45.0),
        ),
        (
            "askew ((1,2,3) 130°)",
            turn(Vector3::new(1.0, 2.0, 3.0), 130.0),
        ),
    ]
}

/// The motion does go through large tilts: past 60° of pitch and of roll.
#[test]
fn the_motion_tilts_far() {
    let att: Vec<_> = samples(&Orientation::identity(), 0.0)
        .iter()
        .filter_map(|s| s.true_att)
        .collect();
    let most = |i: usize| {
        att.iter()
            .map(|a| a[i].abs().to_degrees())
            .fold(0.0, f64::max)
    };
    assert!(
        most(0) > 60.0 && most(1) > 60.0,
        "roll {} pitch {}",
        most(0),
        most(1)
    );
}

/// The gyros alone set the standard: no fused mode may turn the heading
/// further off than they leave it, on any mounting, and the tilt and
/// heading errors of each mounting are those of the IMU as recorded.
#[test]
fn every_mounting_scores_as_recorded_in_each_fused_mode() {
    let (_, gyro_heading) = errors(Mode::Gyro3d, &Orientation::identity());
    for mode in [
        Mode::Gyro3d,
        Mode::Flexnav,
        Mode::Complementary,
        Mode::Accel,
    ] {
        let (tilt, heading) = errors(mode, &Orientation::identity());
        for (name, mount) in mounts() {
            let (t, h) = errors(mode, &mount);
            // The rules read per-axis cues (|wx|+|wy|+|wz|, Δf_x, Δf_y),
            // which a mounting changes, so the flexnav gains differ a little.
            assert!(
                (t - tilt).abs() < 0.02 + 0.05 * tilt,
                "{mode:?} {name}: tilt {t:.3} against {tilt:.3} deg"
            );
            assert!(
                (h - heading).abs() < 0.05 + 0.2 * heading,
                "{mode:?} {name}: heading {h:.3} against {heading:.3} deg"
            );
            assert!(
                h < 1.5 * gyro_heading,
                "{mode:?} {name}: heading {h:.3} deg, the gyros' {gyro_heading:.3}"
            );
        }
    }
}
