//! Behaviour of the shipped Table II ruleset, and what the R2 misprint changes.

mod common;

use flexnav_engine::{Scratch, Table};

fn eval(table: &Table, omega_t: f64, dax: f64, day: f64, ae: f64) -> (f64, f64) {
    let sig = table.signature();
    let mut inputs = vec![0.0; 4];
    for (name, v) in [("omega_t", omega_t), ("dax", dax), ("day", day), ("ae", ae)] {
        inputs[sig.input(name).expect("input").index()] = v;
    }
    let mut out = vec![0.0; 2];
    table
        .eval(&inputs, &mut out, &mut Scratch::new(table))
        .expect("eval");
    (
        out[sig.output("phi_tau").expect("phi").index()],
        out[sig.output("theta_tau").expect("theta").index()],
    )
}

fn printed() -> Table {
    common::compile_text(&common::flexnav_source(), "flexnav.fuzz")
}

fn corrected() -> Table {
    let source = common::flexnav_source();
    let r2 = "R2: if dax is HIGH then theta_tau is GYRO";
    assert!(source.contains(r2), "R2 as printed is in the ruleset");
    common::compile_text(
        &source.replace(r2, "R2: if dax is HIGH then phi_tau is GYRO"),
        "corrected",
    )
}

#[test]
fn quiet_robot_trusts_accelerometers_and_turning_robot_trusts_gyros() {
    let t = printed();
    let (phi_quiet, theta_quiet) = eval(&t, 0.0, 0.0, 0.0, 0.0);
    let (phi_turn, theta_turn) = eval(&t, 30.0, 0.0, 0.0, 0.0);
    let (phi_accel, theta_accel) = eval(&t, 0.0, 0.0, 0.0, 1.0);
    let max = t.signature().outputs[0].max;
    assert!(
        phi_quiet > 0.5 * max && theta_quiet > 0.5 * max,
        "{phi_quiet} {theta_quiet}"
    );
    assert!(
        phi_turn < 0.05 * max && theta_turn < 0.05 * max,
        "{phi_turn} {theta_turn}"
    );
    assert!(
        phi_accel < 0.05 * max && theta_accel < 0.05 * max,
        "{phi_accel} {theta_accel}"
    );
}

/// Rotation never earns more accelerometer trust than standing still, and
/// past MED's support (20 deg/s) only R1 speaks: the gyro alone.
/// (The gain is not monotonic in between: R1 and R11 overlap on MED.)
#[test]
fn rotation_never_raises_the_gain_above_still() {
    let t = printed();
    let (still_phi, still_theta) = eval(&t, 0.0, 0.0, 0.0, 0.0);
    let (fast_phi, fast_theta) = eval(&t, 25.0, 0.0, 0.0, 0.0);
    for step in 0..=120 {
        let omega = step as f64 * 0.5;
        let (phi, theta) = eval(&t, omega, 0.0, 0.0, 0.0);
        assert!(
            phi <= still_phi && theta <= still_theta,
            "omega_t = {omega}: {phi} {theta}"
        );
        if omega >= 20.0 {
            assert_eq!((phi, theta), (fast_phi, fast_theta), "omega_t = {omega}");
        }
    }
}

/// R2 as printed makes a jolt along x (dax HIGH) pull the pitch gain toward
/// GYRO and leaves roll without any rule; the corrected rule protects roll
/// and leaves pitch alone.
#[test]
fn r2_misprint_changes_pitch_gain() {
    let (p, c) = (printed(), corrected());
    let jolt = |t: &Table| eval(t, 0.0, 0.4, 0.0, 0.0);
    let quiet = |t: &Table| eval(t, 0.0, 0.0, 0.0, 0.0);
    let (phi_p, theta_p) = jolt(&p);
    let (phi_c, theta_c) = jolt(&c);
    // As printed: no roll rule fires, so phi_tau takes its fallback, and the
    // pitch gain is dragged below its quiet value.
    assert_eq!(phi_p, p.signature().outputs[0].default);
    assert!(theta_p < quiet(&p).1, "{theta_p}");
    // Corrected: roll goes to the gyro (a small positive gain, below BOTH's
    // support), pitch keeps the quiet accelerometer gain.
    assert!(phi_c > 0.0 && phi_c < 0.002, "{phi_c}");
    assert_eq!(theta_c, quiet(&c).1);
    assert!(theta_c > theta_p);
}
