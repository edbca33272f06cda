//! Simulated GP2D12-class downward IR range sensors: the beam cast from the
//! swinging sensor plane onto the real ground profile (so a sensor sees a
//! ramp before the wheels reach it), then the sensor's non-linear voltage,
//! noise, 10-bit conversion, 38 ms update and 10-80 cm span.

use super::path::{terrain, Slope};
use super::rng::Rng;
use crate::ir::{MAX_RANGE_M, MIN_RANGE_M};
use crate::robot::Geometry;

/// The simulated Segway's true sensor geometry. The shipped robot file has
/// round first guesses instead, which `flexnav calibrate-ir` corrects.
pub const SIM_GEOMETRY: Geometry = Geometry {
    H_CR: 0.24,
    H_S: 0.20,
    H_S_F: None,
    R_D: 0.32,
    F_D: 0.30,
};

/// GP2D12 output: V = K / (d + D0) volts, fitted to 2.4 V at 10 cm and 0.4 V at 80 cm.
const K_V_M: f64 = 0.336;
const D0_M: f64 = 0.04;
const NOISE_V: f64 = 0.005;
const ADC_STEP_V: f64 = 5.0 / 1024.0;
/// A new reading every 38 ms; between updates the output holds.
const UPDATE_S: f64 = 0.038;

/// One sensor's state.
#[derive(Debug, Clone)]
pub struct IrSensor {
    /// This unit's sensitivity error (the driver converts with the nominal curve).
    k_error: f64,
    since_update_s: f64,
    held: Option<f64>,
}

impl IrSensor {
    /// A unit with a random sensitivity error of about 1 %.
    pub fn new(rng: &mut Rng) -> IrSensor {
        IrSensor {
            k_error: 1.0 + 0.01 * rng.normal(),
            since_update_s: f64::INFINITY,
            held: None,
        }
    }

    /// The range the robot's driver reports, or `None` (an empty log cell)
    /// outside the sensor's span.
    pub fn read(&mut self, rng: &mut Rng, true_m: f64, dt: f64, ideal: bool) -> Option<f64> {
        if ideal {
            return (MIN_RANGE_M..=MAX_RANGE_M)
                .contains(&true_m)
                .then_some(true_m);
        }
        self.since_update_s += dt;
        if self.since_update_s < UPDATE_S {
            return self.held;
        }
        self.since_update_s = 0.0;
        self.held = (MIN_RANGE_M..=MAX_RANGE_M).contains(&true_m).then(|| {
            let volts = K_V_M * self.k_error / (true_m + D0_M) + NOISE_V * rng.normal();
            let counts = (volts / ADC_STEP_V).round().max(1.0);
            K_V_M / (counts * ADC_STEP_V) - D0_M
        });
        self.held
    }
}

/// Ground height at horizontal offset `to` relative to `from`, m: the
/// integral of tan(terrain pitch) over the horizontal, Simpson's rule on
/// 1 cm panels. The slope plan is indexed by path length; over the few
/// decimetres a beam reaches, taking it as horizontal moves a ramp's edge by
/// under 4 mm.
fn ground_rise(slopes: &[Slope], bump_rad: f64, from: f64, to: f64) -> f64 {
    if slopes.is_empty() {
        return (to - from) * bump_rad.tan();
    }
    let n = (((to - from).abs() / 0.01).ceil() as usize).max(2) & !1usize;
    let h = (to - from) / n as f64;
    let f = |v: f64| (terrain(slopes, v) + bump_rad).tan();
    let mut sum = f(from) + f(to);
    for i in 1..n {
        sum += f(from + i as f64 * h) * if i % 2 == 1 { 4.0 } else { 2.0 };
    }
    sum * h / 3.0
}

/// True slant ranges (rear, front) along each sensor's beam, perpendicular
/// to the platform, for a robot at `u` m along a leg with world platform
/// pitch `pitch`. `offset_m` is what the surface takes off every range
/// (the sensor sees grass tips, not the soil the wheels stand on).
pub fn true_ranges(
    g: &Geometry,
    slopes: &[Slope],
    bump_rad: f64,
    u: f64,
    pitch: f64,
    offset_m: f64,
) -> (f64, f64) {
    let ground = terrain(slopes, u) + bump_rad;
    let (sp, cp) = pitch.sin_cos();
    // Axle above the contact point, along the ground normal; the sensor
    // plane hangs H_CR - H_S below it, square to the platform.
    let axle = [-ground.sin() * g.H_CR, ground.cos() * g.H_CR];
    let drop = g.H_CR - g.H_S;
    let foot = [axle[0] + drop * sp, axle[1] - drop * cp];
    let cast = |along: f64| {
        let origin = [foot[0] + along * cp, foot[1] + along * sp];
        let mut lambda = origin[1] / cp;
        for _ in 0..6 {
            let v = origin[0] + lambda * sp;
            lambda = (origin[1] - ground_rise(slopes, bump_rad, u, u + v)) / cp;
        }
        lambda - offset_m
    };
    (cast(-g.R_D), cast(g.F_D))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ir::ranges_on_flat;

    #[test]
    fn flat_ground_casts_agree_with_the_geometry_equations() {
        for deg in [-8.0f64, 0.0, 3.0, 9.0] {
            let beta = deg.to_radians();
            let cast = true_ranges(&SIM_GEOMETRY, &[], 0.0, 0.0, beta, 0.0);
            let eq = ranges_on_flat(&SIM_GEOMETRY, beta);
            assert!(
                (cast.0 - eq.0).abs() < 1e-12 && (cast.1 - eq.1).abs() < 1e-12,
                "{deg}"
            );
        }
    }

    #[test]
    fn on_a_uniform_slope_the_ranges_depend_on_the_relative_pitch_only() {
        let slope = [Slope {
            from: -50.0,
            to: 50.0,
            angle: 6f64.to_radians(),
        }];
        let beta = 2f64.to_radians();
        let cast = true_ranges(
            &SIM_GEOMETRY,
            &slope,
            0.0,
            0.0,
            6f64.to_radians() + beta,
            0.0,
        );
        let eq = ranges_on_flat(&SIM_GEOMETRY, beta);
        assert!(
            (cast.0 - eq.0).abs() < 1e-6 && (cast.1 - eq.1).abs() < 1e-6,
            "{cast:?} {eq:?}"
        );
    }

    #[test]
    fn the_front_sensor_sees_a_ramp_before_the_wheels() {
        let ramp = [Slope {
            from: 0.3,
            to: 3.0,
            angle: 9f64.to_radians(),
        }];
        let (rear, front) = true_ranges(&SIM_GEOMETRY, &ramp, 0.0, 0.0, 0.0, 0.0);
        assert!((rear - 0.2).abs() < 1e-9, "{rear}");
        assert!(front < 0.2 - 1e-3, "{front}");
    }

    #[test]
    fn the_sensor_model_reports_only_its_span() {
        let mut rng = Rng::new(1);
        let mut ir = IrSensor::new(&mut rng);
        assert_eq!(ir.read(&mut rng, 0.05, 0.01, false), None);
        let mut ir = IrSensor::new(&mut rng);
        let r = ir.read(&mut rng, 0.25, 0.01, false).unwrap();
        assert!((r - 0.25).abs() < 0.01, "{r}");
        assert_eq!(
            ir.read(&mut rng, 0.30, 0.01, false),
            Some(r),
            "held between updates"
        );
    }
}
