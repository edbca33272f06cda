//! Section 3 end to end: the IR self-calibration recovers the simulator's
//! geometry, a log without pitch excitation is refused, and the experiments
//! table is pinned at a fixed seed.

use flexnav_engine::Table;
use flexnav_nav::calibrate_ir::{observation, solve, Observation};
use flexnav_nav::experiments::{self, Config, Figures};
use flexnav_nav::navigator::Mode;
use flexnav_nav::replay::replay;
use flexnav_nav::robot::{Geometry, Platform, Robot};
use flexnav_nav::sim::{Noise, Spec, SIM_GEOMETRY};
use std::path::Path;
use std::sync::Arc;

fn table() -> Arc<Table> {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../rulesets/flexnav.fuzz");
    Arc::new(flexnav_engine::load::load(&path).expect("ruleset").table)
}

fn observations(scenario: &str, seed: u64, table: &Arc<Table>) -> Vec<Observation> {
    let spec = Spec::new(scenario, false, Platform::Segway, seed, Noise::Realistic);
    let samples = flexnav_nav::sim::samples(&spec).expect("simulate");
    let robot = Robot::default_for(Platform::Segway);
    let mut obs = Vec::new();
    replay(&samples, robot, Mode::Flexnav, Some(table), |s, e| {
        obs.extend(observation(s, e))
    })
    .expect("replay");
    obs
}

#[test]
fn calibration_recovers_the_simulated_geometry() {
    let table = table();
    // Tolerances: H_CR is seen only through 1 - cos(pitch), so it gets 10 mm;
    // the others 5 mm (the carpet takes 3 mm off every range, and each IR unit
    // has a 1 % sensitivity error the driver does not know about).
    for seed in [1, 2, 3] {
        let c = solve(
            &observations("pitch-in-place", seed, &table),
            &Geometry::default(),
        )
        .expect("a pitch-in-place run calibrates");
        let (g, t) = (c.geometry, SIM_GEOMETRY);
        assert!((g.H_CR - t.H_CR).abs() < 0.010, "seed {seed}: {g:?}");
        let front_plane = g.H_S_F.expect("both sensors read");
        for (got, want) in [
            (g.H_S, t.H_S),
            (front_plane, t.H_S),
            (g.R_D, t.R_D),
            (g.F_D, t.F_D),
        ] {
            assert!((got - want).abs() < 0.005, "seed {seed}: {g:?}");
        }
        assert!(c.residual_rms_m[0].unwrap() < 0.005, "{c:?}");
    }
}

#[test]
fn a_log_without_pitch_excitation_is_refused() {
    let err = solve(
        &observations("ramp-3", 1, &table())[..900],
        &Geometry::default(),
    )
    .expect_err("a still start cannot calibrate");
    assert!(
        err.to_string().contains("not enough pitch excitation"),
        "{err}"
    );
}

#[test]
fn the_experiments_table_at_a_fixed_seed() {
    let rows = experiments::run(&Config { runs: 1, seed: 7 }, &table(), |_| {}).expect("run");
    insta::assert_snapshot!(experiments::render(&rows));
    let json = serde_json::to_value(&rows).expect("json");
    let first = &json[0];
    for key in [
        "experiment",
        "direction",
        "method",
        "runs",
        "x_e_mm",
        "y_e_mm",
        "pct_of_distance",
    ] {
        assert!(first.get(key).is_some(), "{key}: {first}");
    }
    let ramp = rows
        .iter()
        .find(|r| r.experiment == "ramp-9" && r.method == "both")
        .unwrap();
    assert!(matches!(ramp.figures, Figures::Ramp { .. }) && ramp.direction.is_none());
}

#[test]
fn the_ir_terrain_pitch_removes_the_ramp_shortfall() {
    // Noise-free sensors and the true geometry: what is left is the method.
    let spec = Spec::new("ramp-laps", true, Platform::Segway, 1, Noise::None);
    let samples = flexnav_nav::sim::samples(&spec).expect("simulate");
    let mut robot = Robot::default_for(Platform::Segway);
    robot.geometry = SIM_GEOMETRY;
    let table = table();
    let y_error = |terrain| {
        let mut r = robot.clone();
        r.terrain = Some(terrain);
        let report = replay(&samples, r, Mode::Flexnav, Some(&table), |_, _| {}).expect("replay");
        report.return_error.expect("truth").y
    };
    // Flat: each of the 8 ramp flanks (1.5 m at 9 deg) counts 1.5 (1 - cos 9 deg)
    // = 18.5 mm too much northward travel: 148 mm in all.
    let flat = y_error(flexnav_nav::robot::Terrain::Flat);
    assert!((flat - 0.148).abs() < 0.02, "{flat}");
    let ir = y_error(flexnav_nav::robot::Terrain::Ir);
    assert!(ir.abs() < 0.015, "{ir}");
}
