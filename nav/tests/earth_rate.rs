//! Earth's rotation taken off the gyros when the start heading is known,
//! and when it is not. Perfect gyros on a level robot that faces south,
//! stands still for the static calibration, then turns steadily about the
//! vertical; gyros only, so whatever rate is left in shows as tilt.

use flexnav_nav::attitude::{self, EARTH_RATE_RAD_S};
use flexnav_nav::log::Sample;
use flexnav_nav::navigator::Mode;
use flexnav_nav::robot::{Platform, Robot};
use flexnav_nav::session::Session;
use nalgebra::{UnitQuaternion, Vector3};

const RATE_HZ: f64 = 100.0;
const G: f64 = 9.81;
const LATITUDE_DEG: f64 = 42.29;
/// The robot faces south: a north guessed at heading 0 is half a turn off.
const TRUE_HEADING_DEG: f64 = 180.0;
const STILL_S: f64 = 8.0;
const TURNING_S: f64 = 60.0;
/// Above any stillness threshold, so Rule 2 never resets the tilt.
const TURN_RATE_DEG_S: f64 = 6.0;

/// Heading from north over time, rad.
fn heading(t: f64) -> f64 {
    TRUE_HEADING_DEG.to_radians() + TURN_RATE_DEG_S.to_radians() * (t - STILL_S).max(0.0)
}

/// What perfect level gyros and accelerometers read: the turn about the
/// vertical plus Earth's rotation, seen in the body at the true heading.
fn samples() -> Vec<Sample> {
    let (s, c) = LATITUDE_DEG.to_radians().sin_cos();
    let earth_nav = Vector3::new(0.0, c, s) * EARTH_RATE_RAD_S;
    let n = ((STILL_S + TURNING_S) * RATE_HZ).round() as usize;
    (0..=n)
        .map(|k| {
            let t = k as f64 / RATE_HZ;
            let q = UnitQuaternion::from_scaled_axis(Vector3::z() * heading(t));
            let turn = if t > STILL_S {
                TURN_RATE_DEG_S.to_radians()
            } else {
                0.0
            };
            let w = Vector3::z() * turn + q.inverse_transform_vector(&earth_nav);
            Sample {
                t,
                gyro: [w.x, w.y, w.z],
                acc: [Some(0.0), Some(0.0), Some(G)],
                true_att: Some([0.0, 0.0, heading(t)]),
                ..Sample::default()
            }
        })
        .collect()
}

/// The tilt error at the end of the turning (deg), gyros only, for a robot
/// file that gives `initial_heading_deg` or leaves it out.
fn final_tilt_error_deg(initial_heading_deg: Option<f64>) -> f64 {
    let mut robot = Robot::default_for(Platform::Rigid);
    robot.site.gravity_m_s2 = G;
    robot.site.latitude_deg = LATITUDE_DEG;
    robot.site.initial_heading_deg = initial_heading_deg;
    let mut session = Session::new(robot, Mode::Gyro3d, None).expect("bind");
    let mut last = None;
    for s in samples() {
        let e = session.step(&s);
        last = Some((e.attitude, s.true_att.expect("truth")));
    }
    let (estimate, truth) = last.expect("samples");
    attitude::attitude_error(estimate, truth).0.to_degrees()
}

#[test]
fn an_unknown_start_heading_removes_only_the_vertical_earth_rate() {
    let known = final_tilt_error_deg(Some(TRUE_HEADING_DEG));
    let unknown = final_tilt_error_deg(None);
    let guessed_north = final_tilt_error_deg(Some(0.0));
    // The horizontal Earth rate, integrated over the turning: what is left
    // in when it is not removed (the calibration takes the start's share).
    let horizontal_deg =
        (EARTH_RATE_RAD_S * LATITUDE_DEG.to_radians().cos() * TURNING_S).to_degrees();
    assert!(known < 0.01, "known heading: {known} deg");
    assert!(
        unknown < 1.2 * horizontal_deg,
        "unknown heading: {unknown} deg against {horizontal_deg}"
    );
    // Removed along a north half a turn off, it errs by twice itself.
    assert!(
        guessed_north > 1.6 * unknown,
        "guessed north: {guessed_north} deg, unknown: {unknown} deg"
    );
}

#[test]
fn a_robot_file_says_whether_the_start_heading_is_known() {
    let heading = |text: &str| {
        Robot::from_toml(text, std::path::Path::new("robot.toml"))
            .expect("robot file")
            .site
            .initial_heading_deg
    };
    assert_eq!(heading("platform = \"rigid\"\n"), None);
    assert_eq!(
        heading("platform = \"rigid\"\n[site]\nlatitude_deg = 10\n"),
        None
    );
    assert_eq!(
        heading("platform = \"rigid\"\n[site]\ninitial_heading_deg = 90\n"),
        Some(90.0)
    );
    // The built-in robots are the simulator's, which start facing north.
    assert_eq!(
        Robot::default_for(Platform::Rigid).site.initial_heading_deg,
        Some(0.0)
    );
}
