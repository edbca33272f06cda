//! Section 3: the platform/terrain pitch β from downward IR range sensors,
//! and the terrain pitch Θ it gives.
//!
//! Sign convention (ours, fixed once): β is the platform's pitch relative to
//! the terrain under it, nose up positive like θ, so the terrain pitch is
//! Θ = θ − β. The paper's Eq. 18-24 count β nose down (its Eq. 18 has the
//! rear sensor rising with β); with that sign flipped they read:
//!
//! - Eq. 23: H = H_CR (1 − cos β) + H_S cos β, the sensor plane's height
//!   under the axle (the paper writes θ; on the flat ground of its
//!   calibration the two coincide, and on a slope the plane swings about the
//!   axle relative to the ground under it, which is β); each sensor has its
//!   own H_S (H_S for the rear, `H_S_F` for the front), which absorbs each
//!   unit's zero error when `calibrate-ir` solves them;
//! - Eq. 18 (rear): R_IR cos β + R_D sin β = H;
//! - Eq. 20 (front): F_IR cos β − F_D sin β = H;
//! - Eq. 22 (both): tan β = (F_IR − R_IR − (H_S_F − H_S)) / (R_D + F_D),
//!   with R_D and F_D both positive distances; it needs neither H_CR nor the
//!   true zero of the ranges, so a common offset (grass tips, deep carpet)
//!   cancels. (Subtracting the two equations gives it exactly.)

use crate::robot::Geometry;

/// The shortest range a GP2D12-class sensor reports unambiguously, m
/// (below it the output voltage falls again).
pub const MIN_RANGE_M: f64 = 0.10;
/// The longest range it reports, m.
pub const MAX_RANGE_M: f64 = 0.80;
/// When the single-sensor estimates differ by more than this, one sensor
/// sees a change of inclination before the wheels reach it (a ramp's edge).
pub const DISAGREEMENT_RAD: f64 = 0.035;

/// Eq. 23: height of the sensor plane's point under the axle, m, for a
/// sensor whose level plane height is `h_s`.
pub fn plane_height(g: &Geometry, h_s: f64, beta: f64) -> f64 {
    g.H_CR * (1.0 - beta.cos()) + h_s * beta.cos()
}

/// Solves `r cos β + d sin β = H(β)` for the root near zero. Eq. 23 is
/// H(β) = H_CR − (H_CR − H_S) cos β, so moving its cosine term to the left
/// leaves (r + H_CR − H_S) cos β + d sin β = H_CR: one harmonic equation,
/// β = δ ∓ acos(H_CR / hypot(r', d)) with δ = atan2(d, r'), the sign of δ
/// picking the root. Closed form, no iteration. `None` when the geometry
/// has no solution.
fn solve(g: &Geometry, h_s: f64, r: f64, d: f64) -> Option<f64> {
    let r_shifted = r + g.H_CR - h_s;
    let (delta, norm) = (d.atan2(r_shifted), r_shifted.hypot(d));
    let c = g.H_CR / norm;
    let side = if delta < 0.0 { -1.0 } else { 1.0 };
    (c.abs() <= 1.0).then(|| delta - side * c.acos())
}

/// Eq. 18-19 with Eq. 23: β from the rear range alone. `None` when the
/// range is outside the sensor's span or the geometry has no solution.
pub fn beta_rear(g: &Geometry, rear_m: f64) -> Option<f64> {
    valid(rear_m)
        .then(|| solve(g, g.H_S, rear_m, g.R_D))
        .flatten()
}

/// Eq. 20-21 with Eq. 23: β from the front range alone.
pub fn beta_front(g: &Geometry, front_m: f64) -> Option<f64> {
    valid(front_m)
        .then(|| solve(g, g.front_plane_m(), front_m, -g.F_D))
        .flatten()
}

/// Eq. 22: β from both ranges.
pub fn beta_both(g: &Geometry, rear_m: f64, front_m: f64) -> Option<f64> {
    let zero_difference = g.front_plane_m() - g.H_S;
    (valid(rear_m) && valid(front_m))
        .then(|| ((front_m - rear_m - zero_difference) / (g.R_D + g.F_D)).atan())
}

fn valid(range_m: f64) -> bool {
    (MIN_RANGE_M..=MAX_RANGE_M).contains(&range_m)
}

/// The three estimates of one sample.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct IrPitch {
    /// β_R, rad.
    pub rear: Option<f64>,
    /// β_F, rad.
    pub front: Option<f64>,
    /// β_RF, rad.
    pub both: Option<f64>,
}

impl IrPitch {
    /// All three estimates from the two ranges (either may be absent).
    pub fn new(g: &Geometry, rear_m: Option<f64>, front_m: Option<f64>) -> IrPitch {
        IrPitch {
            rear: rear_m.and_then(|r| beta_rear(g, r)),
            front: front_m.and_then(|f| beta_front(g, f)),
            both: rear_m.zip(front_m).and_then(|(r, f)| beta_both(g, r, f)),
        }
    }

    /// The policy for β_IR:
    /// - both sensors in range and agreeing (within `DISAGREEMENT_RAD`):
    ///   β_RF, the paper's most accurate (0.5° against 0.6° and 1.1°), and
    ///   immune to a common range offset;
    /// - both in range but disagreeing: one of them is over a change of
    ///   inclination the wheels have not reached; β changes slowly, so take
    ///   the single-sensor estimate closer to the previous β_IR;
    /// - one sensor in range: its own estimate;
    /// - neither: `None` (the caller holds its last value).
    pub fn choose(&self, previous: f64) -> Option<f64> {
        match (self.rear, self.front, self.both) {
            (Some(r), Some(f), Some(b)) if (r - f).abs() <= DISAGREEMENT_RAD => Some(b),
            (Some(r), Some(f), _) => Some(if (r - previous).abs() <= (f - previous).abs() {
                r
            } else {
                f
            }),
            (Some(r), None, _) => Some(r),
            (None, Some(f), _) => Some(f),
            (None, None, _) => None,
        }
    }
}

/// Ranges a perfect sensor reads over flat ground at platform/terrain pitch
/// β: the inverse of Eq. 18 and 20 (for tests and the calibration check).
pub fn ranges_on_flat(g: &Geometry, beta: f64) -> (f64, f64) {
    let rear = (plane_height(g, g.H_S, beta) - g.R_D * beta.sin()) / beta.cos();
    let front = (plane_height(g, g.front_plane_m(), beta) + g.F_D * beta.sin()) / beta.cos();
    (rear, front)
}

#[cfg(test)]
mod tests {
    use super::*;

    const G: Geometry = Geometry {
        H_CR: 0.24,
        H_S: 0.20,
        H_S_F: None,
        R_D: 0.32,
        F_D: 0.30,
    };

    #[test]
    fn level_platform_reads_the_plane_height() {
        assert_eq!(plane_height(&G, G.H_S, 0.0), 0.20);
        assert_eq!(beta_rear(&G, 0.20), Some(0.0));
        assert!(beta_front(&G, 0.20).unwrap().abs() < 1e-15);
        assert_eq!(beta_both(&G, 0.2, 0.2), Some(0.0));
    }

    #[test]
    fn hand_solved_nose_up_five_degrees() {
        // β = 5°: H = 0.24 (1 - 0.996195) + 0.20 * 0.996195 = 0.2001522 m;
        // rear = (H - 0.32 sin 5°) / cos 5° = (0.2001522 - 0.0278900) / 0.996195
        //      = 0.1729205 m; front = (H + 0.30 sin 5°) / cos 5° = 0.2271634 m.
        let (rear, front) = ranges_on_flat(&G, 5f64.to_radians());
        assert!((rear - 0.1729205).abs() < 1e-6, "{rear}");
        assert!((front - 0.2271634).abs() < 1e-6, "{front}");
        for beta in [
            beta_rear(&G, rear),
            beta_front(&G, front),
            beta_both(&G, rear, front),
        ] {
            assert!((beta.unwrap().to_degrees() - 5.0).abs() < 1e-9, "{beta:?}");
        }
    }

    #[test]
    fn every_estimate_inverts_the_flat_ground_ranges() {
        for deg in [-12.0, -6.0, -1.0, 0.5, 3.0, 9.0, 15.0] {
            let beta = f64::to_radians(deg);
            let (r, f) = ranges_on_flat(&G, beta);
            let p = IrPitch::new(&G, Some(r), Some(f));
            for b in [p.rear, p.front, p.both] {
                assert!((b.unwrap() - beta).abs() < 1e-12, "{deg}: {p:?}");
            }
        }
    }

    #[test]
    fn unequal_sensor_zeros_are_taken_into_account() {
        let g = Geometry {
            H_S_F: Some(0.207),
            ..G
        };
        for deg in [-8.0f64, 0.0, 4.0, 11.0] {
            let beta = deg.to_radians();
            let (r, f) = ranges_on_flat(&g, beta);
            let p = IrPitch::new(&g, Some(r), Some(f));
            for b in [p.rear, p.front, p.both] {
                assert!((b.unwrap() - beta).abs() < 1e-12, "{deg}: {p:?}");
            }
        }
    }

    #[test]
    fn a_common_range_offset_cancels_in_eq22_only() {
        let beta = 4f64.to_radians();
        let (r, f) = ranges_on_flat(&G, beta);
        let p = IrPitch::new(&G, Some(r - 0.02), Some(f - 0.02));
        assert!((p.both.unwrap() - beta).abs() < 1e-12);
        assert!((p.rear.unwrap() - beta).abs() > 0.01);
    }

    #[test]
    fn out_of_range_readings_are_not_used() {
        assert_eq!(beta_rear(&G, 0.05), None);
        assert_eq!(beta_front(&G, 0.95), None);
        let p = IrPitch::new(&G, Some(0.05), Some(0.2));
        assert_eq!((p.rear, p.both), (None, None));
        assert_eq!(p.choose(0.0), p.front);
        assert_eq!(IrPitch::new(&G, None, None).choose(0.1), None);
    }

    #[test]
    fn disagreeing_sensors_fall_back_to_the_one_nearer_the_last_pitch() {
        let p = IrPitch {
            rear: Some(0.01),
            front: Some(0.12),
            both: Some(0.06),
        };
        assert_eq!(p.choose(0.0), Some(0.01));
        assert_eq!(p.choose(0.1), Some(0.12));
        let agree = IrPitch {
            rear: Some(0.01),
            front: Some(0.02),
            both: Some(0.015),
        };
        assert_eq!(agree.choose(0.5), Some(0.015));
    }
}
