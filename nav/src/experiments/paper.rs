//! The published figures of Section 4 (Ojeda, Raju, Borenstein), for the
//! side-by-side table.

use super::Figures;

/// Experiments 1-3 and the ramp laps: FLEXnav's X_e, Y_e (mm) and % of
/// distance. The 2-D runs used FLEXnav without the IR correction; the ramp
/// laps report both.
pub fn position(experiment: &str, ccw: bool, method: &str) -> Option<Figures> {
    let (x, y, pct) = match (experiment, ccw, method) {
        ("carpet", true, "flexnav") => (147.0, 305.0, 0.40),
        ("carpet", false, "flexnav") => (40.0, 223.0, 0.27),
        ("asphalt", true, "flexnav") => (90.0, 888.0, 0.35),
        ("asphalt", false, "flexnav") => (9.0, 440.0, 0.18),
        ("grass", true, "flexnav") => (81.0, 70.0, 0.19),
        ("grass", false, "flexnav") => (76.0, 182.0, 0.36),
        ("ramp-laps", true, "flexnav") => (65.0, 217.0, 0.30),
        ("ramp-laps", false, "flexnav") => (132.0, 285.0, 0.42),
        ("ramp-laps", true, "flexnav_ir") => (82.0, 37.0, 0.12),
        ("ramp-laps", false, "flexnav_ir") => (104.0, 56.0, 0.16),
        _ => return None,
    };
    Some(Figures::Position {
        x_e_mm: x,
        y_e_mm: y,
        pct_of_distance: pct,
    })
}

/// The ramp tests: E(β) in degrees. The paper gives one figure per method
/// over all three inclinations, so it stands beside each of ours.
pub fn ramp(method: &str) -> Option<Figures> {
    let e = match method {
        "rear" => 0.6,
        "front" => 1.1,
        "both" => 0.5,
        _ => return None,
    };
    Some(Figures::Ramp { error_deg: e })
}
