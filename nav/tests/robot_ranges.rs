//! Every numeric robot-file key is range-checked at load time: `nan`, `inf`,
//! negative and zero values are errors naming the file, line and key, and
//! every violation in a file is reported at once.

use flexnav_nav::error::RobotError;
use flexnav_nav::robot::Robot;
use std::path::Path;

/// Values each kind of key must refuse.
const POSITIVE: &[&str] = &["nan", "inf", "-inf", "-0.5", "0.0"];
const NON_NEGATIVE: &[&str] = &["nan", "inf", "-inf", "-0.5"];
const FINITE: &[&str] = &["nan", "inf", "-inf"];

fn cases() -> Vec<(&'static str, &'static str, Vec<&'static str>)> {
    let mut cases = Vec::new();
    for key in ["H_CR", "H_S", "H_S_F", "R_D", "F_D"] {
        cases.push(("geometry", key, POSITIVE.to_vec()));
    }
    for key in ["still_window_s", "rule2_window_s"] {
        cases.push(("calibration", key, POSITIVE.to_vec()));
    }
    for key in [
        "still_rate_deg_s",
        "still_accel_m_s2",
        "still_speed_m_s",
        "turn_on_bias_deg_s",
    ] {
        cases.push(("calibration", key, NON_NEGATIVE.to_vec()));
    }
    cases.push(("site", "latitude_deg", [FINITE, &["90.5", "-91"]].concat()));
    cases.push(("site", "gravity_m_s2", POSITIVE.to_vec()));
    cases.push(("site", "initial_heading_deg", FINITE.to_vec()));
    cases.push(("site", "gain_rate_hz", POSITIVE.to_vec()));
    cases.push((
        "site",
        "complementary_gain",
        [FINITE, &["-0.1", "1.5"]].concat(),
    ));
    let limits = flexnav_nav::limits::Limits::default();
    for (key, _) in limits.entries() {
        cases.push(("limits", key, POSITIVE.to_vec()));
    }
    cases
}

#[test]
fn every_numeric_key_refuses_nan_inf_negative_and_zero_naming_file_line_and_key() {
    for (section, key, bad) in cases() {
        for value in bad {
            let text = format!("platform = \"rigid\"\n\n[{section}]\n{key} = {value}\n");
            let err = Robot::from_toml(&text, Path::new("robots/x.toml"))
                .expect_err(&format!("[{section}] {key} = {value} refused"))
                .to_string();
            let column = key.len() + 4;
            let want =
                format!("robots/x.toml:4:{column}: error: [{section}] {key} = {value}: must be");
            assert!(err.starts_with(&want), "{err}\nwanted {want}");
        }
    }
}

#[test]
fn values_inside_each_range_load() {
    let text = "platform = \"rigid\"\n[calibration]\nstill_rate_deg_s = 0.0\n[site]\nlatitude_deg = -90\ninitial_heading_deg = -270\ncomplementary_gain = 1\n";
    let robot = Robot::from_toml(text, Path::new("b.toml")).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(robot.site.latitude_deg, -90.0);
}

#[test]
fn every_violation_is_reported_not_only_the_first() {
    let text = "platform = \"segway\"\n[geometry]\nH_CR = nan\nR_D = -0.3\n[site]\ngain_rate_hz = 0\n[limits]\ngyro_rad_s = inf\n";
    let err = Robot::from_toml(text, Path::new("bot.toml")).expect_err("refused");
    let RobotError::OutOfRange { violations } = &err else {
        panic!("not a range error: {err:?}");
    };
    assert_eq!(violations.len(), 4, "{err}");
    let err = err.to_string();
    // Each violation is a diagnostic with its line and a caret under the value.
    let lines: Vec<&str> = err.lines().filter(|l| l.starts_with("bot.toml:")).collect();
    assert_eq!(lines.len(), 4, "{err}");
    assert_eq!(err.matches("^^^").count(), 3, "{err}");
    assert!(
        lines[0].starts_with("bot.toml:3:8: error: [geometry] H_CR = nan"),
        "{err}"
    );
    assert!(
        lines[1].starts_with("bot.toml:4:7: error: [geometry] R_D = -0.3"),
        "{err}"
    );
    assert!(
        lines[2].starts_with("bot.toml:6:16: error: [site] gain_rate_hz = 0"),
        "{err}"
    );
    assert!(
        lines[3].starts_with("bot.toml:8:14: error: [limits] gyro_rad_s = inf"),
        "{err}"
    );
}

#[test]
fn the_bias_model_refuses_non_physical_values_naming_the_key() {
    let keys = [
        "initial_deg_s",
        "calibrated_deg_s",
        "drift_deg_s_per_sqrt_s",
        "wheel_deg_s",
        "wheel_correlation_s",
    ];
    for (k, key) in keys.iter().enumerate() {
        // The drift may be zero (a gyro with no in-run drift); nothing may be negative.
        for value in ["nan", "inf", "-1.0"] {
            let mut text = String::from("platform = \"rigid\"\n[bias]\n");
            for (j, other) in keys.iter().enumerate() {
                let v = if j == k { value } else { "0.1" };
                text.push_str(&format!("{other} = {v}\n"));
            }
            let err = Robot::from_toml(&text, Path::new("m.toml"))
                .expect_err(&format!("[bias] {key} = {value} refused"))
                .to_string();
            let want = format!(
                "m.toml:{}:{}: error: [bias] {key} = {value}: must be",
                k + 3,
                key.len() + 4
            );
            assert!(err.starts_with(&want), "{err}\nwanted {want}");
        }
    }
}
