//! Section 3.2: self-calibration of the IR geometry from a pitch-in-place
//! run on flat ground, where the platform pitch θ seen by the navigator and
//! the platform/terrain pitch β coincide.
//!
//! With β = θ, Eq. 18/20 and Eq. 23 are linear in the unknowns (our signs,
//! see `ir.rs`):
//!
//! - rear (Eq. 25): H_CR (1 − cos θ) + H_S cos θ − R_D sin θ = R_IR cos θ
//! - front:         H_CR (1 − cos θ) + H_S_F cos θ + F_D sin θ = F_IR cos θ
//!
//! Stacking every sample of both sensors gives one over-determined system
//! A x = b in x = (H_CR, H_S, R_D, H_S_F, F_D) (Eq. 26-29, with the paper's
//! "same procedure" for the front sharing the axle height), solved by least
//! squares through the SVD (Eq. 30 for n ≫ 3). Each sensor keeps its own
//! plane height: that absorbs each unit's zero error, which would otherwise
//! show up as a constant β_RF offset and a climbing z on flat ground. H_CR is seen only through 1 − cos θ,
//! which is tiny for small pitch, so the excitation decides whether the
//! problem is solvable; the standard errors say how well.

use crate::error::CalibrationError;
use crate::robot::Geometry;
use nalgebra::{DMatrix, DVector};

/// One sample of a calibration run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Observation {
    /// Platform pitch from the navigator, rad.
    pub pitch_rad: f64,
    /// Rear range, m, if in span.
    pub rear_m: Option<f64>,
    /// Front range, m, if in span.
    pub front_m: Option<f64>,
}

/// The solved geometry and how much to trust it.
#[derive(Debug, Clone, PartialEq)]
pub struct IrCalibration {
    /// The geometry: solved values, and the prior's where a sensor never read.
    pub geometry: Geometry,
    /// Standard errors of (H_CR, H_S, R_D, H_S_F, F_D), m; `None` where not solved.
    pub std_error_m: [Option<f64>; 5],
    /// Rows used from the rear and front sensors.
    pub rows: [usize; 2],
    /// RMS residual of the rear and front equations, m.
    pub residual_rms_m: [Option<f64>; 2],
    /// Ratio of the largest to the smallest singular value of A.
    pub condition: f64,
    /// Pitch span of the rows used, deg.
    pub pitch_span_deg: f64,
}

/// A sample's contribution: the navigator's pitch with whatever ranges it
/// has, or `None` when neither IR sensor read.
pub fn observation(s: &crate::log::Sample, e: &crate::navigator::Estimate) -> Option<Observation> {
    (s.ir_rear.is_some() || s.ir_front.is_some()).then_some(Observation {
        pitch_rad: e.attitude[1],
        rear_m: s.ir_rear,
        front_m: s.ir_front,
    })
}

/// Below this pitch span the run cannot separate H_CR from H_S.
pub const MIN_PITCH_SPAN_DEG: f64 = 6.0;
/// A standard error above this means the solution is noise, m.
pub const MAX_STD_ERROR_M: f64 = 0.01;

/// Solves the geometry, or says why the run cannot.
pub fn solve(
    observations: &[Observation],
    prior: &Geometry,
) -> Result<IrCalibration, CalibrationError> {
    let rear: Vec<(f64, f64)> = pick(observations, |o| o.rear_m);
    let front: Vec<(f64, f64)> = pick(observations, |o| o.front_m);
    let span = enough_to_solve(&rear, &front)?;
    let layout = Layout::of(&rear, &front);
    let (a, b) = layout.system(&rear, &front);
    let fit = least_squares(&a, &b)?;
    let (geometry, std_error_m) = layout.geometry(&fit, prior);
    let rms = |from: usize, len: usize| {
        (len > 0).then(|| (fit.residual.rows(from, len).norm_squared() / len as f64).sqrt())
    };
    let worst = std_error_m.iter().flatten().fold(0.0f64, |m, &e| m.max(e));
    if worst > MAX_STD_ERROR_M {
        return Err(CalibrationError::Undetermined {
            std_error_mm: worst * 1e3,
            condition: fit.condition,
        });
    }
    Ok(IrCalibration {
        geometry,
        std_error_m,
        rows: [rear.len(), front.len()],
        residual_rms_m: [rms(0, rear.len()), rms(rear.len(), front.len())],
        condition: fit.condition,
        pitch_span_deg: span,
    })
}

/// The pitch span of the readings, deg, if they are enough readings over
/// enough pitch to separate the heights.
fn enough_to_solve(rear: &[(f64, f64)], front: &[(f64, f64)]) -> Result<f64, CalibrationError> {
    if rear.len() + front.len() < 10 {
        return Err(CalibrationError::TooFewReadings {
            count: rear.len() + front.len(),
        });
    }
    let span = pitch_span_deg(rear.iter().chain(front));
    if span < MIN_PITCH_SPAN_DEG {
        return Err(CalibrationError::TooLittlePitch {
            span_deg: span,
            min_deg: MIN_PITCH_SPAN_DEG,
        });
    }
    Ok(span)
}

/// The unknowns' columns: H_CR, then (plane height, distance) for each
/// sensor that read.
struct Layout {
    has_rear: bool,
    has_front: bool,
    front_col: usize,
    cols: usize,
}

/// A least-squares solution with what its quality is judged by.
struct Fit {
    x: DVector<f64>,
    residual: DVector<f64>,
    /// Standard error of each unknown, m.
    std_error: Vec<f64>,
    condition: f64,
}

impl Layout {
    fn of(rear: &[(f64, f64)], front: &[(f64, f64)]) -> Layout {
        let (has_rear, has_front) = (!rear.is_empty(), !front.is_empty());
        Layout {
            has_rear,
            has_front,
            front_col: if has_rear { 3 } else { 1 },
            cols: 1 + 2 * (has_rear as usize + has_front as usize),
        }
    }

    /// A x = b, a row per reading: range · cos θ = H_CR (1 − cos θ) +
    /// H cos θ ± D sin θ.
    fn system(&self, rear: &[(f64, f64)], front: &[(f64, f64)]) -> (DMatrix<f64>, DVector<f64>) {
        let n = rear.len() + front.len();
        let mut a = DMatrix::zeros(n, self.cols);
        let mut b = DVector::zeros(n);
        for (i, (theta, range, is_front)) in rows(rear, front).enumerate() {
            let (s, c) = theta.sin_cos();
            let col = if is_front { self.front_col } else { 1 };
            a[(i, 0)] = 1.0 - c;
            a[(i, col)] = c;
            a[(i, col + 1)] = if is_front { s } else { -s };
            b[i] = range * c;
        }
        (a, b)
    }

    /// The prior with the solved values in it, and their standard errors.
    fn geometry(&self, fit: &Fit, prior: &Geometry) -> (Geometry, [Option<f64>; 5]) {
        let (x, se) = (&fit.x, &fit.std_error);
        let mut geometry = *prior;
        geometry.H_CR = x[0];
        let mut std_error_m = [Some(se[0]), None, None, None, None];
        if self.has_rear {
            (geometry.H_S, geometry.R_D) = (x[1], x[2]);
            (std_error_m[1], std_error_m[2]) = (Some(se[1]), Some(se[2]));
        }
        if self.has_front {
            let k = self.front_col;
            geometry.H_S_F = Some(x[k]);
            geometry.F_D = x[k + 1];
            (std_error_m[3], std_error_m[4]) = (Some(se[k]), Some(se[k + 1]));
            if !self.has_rear {
                // One sensor: its plane height is the robot's.
                geometry.H_S = x[k];
                geometry.H_S_F = None;
            }
        }
        (geometry, std_error_m)
    }
}

fn least_squares(a: &DMatrix<f64>, b: &DVector<f64>) -> Result<Fit, CalibrationError> {
    let svd = a.clone().svd(true, true);
    let x = svd
        .solve(b, 1e-12)
        .map_err(|e| CalibrationError::LeastSquares(e.to_string()))?;
    let sv = &svd.singular_values;
    let condition = sv.max() / sv.min();
    let residual = b - a * &x;
    let dof = (a.nrows() as f64 - a.ncols() as f64).max(1.0);
    let sigma2 = residual.norm_squared() / dof;
    let cov = (a.transpose() * a)
        .try_inverse()
        .ok_or(CalibrationError::Singular)?;
    let std_error = (0..a.ncols())
        .map(|k| (sigma2 * cov[(k, k)]).sqrt())
        .collect();
    Ok(Fit {
        x,
        residual,
        std_error,
        condition,
    })
}

fn pick(obs: &[Observation], range: impl Fn(&Observation) -> Option<f64>) -> Vec<(f64, f64)> {
    obs.iter()
        .filter_map(|o| range(o).map(|r| (o.pitch_rad, r)))
        .collect()
}

fn rows<'a>(
    rear: &'a [(f64, f64)],
    front: &'a [(f64, f64)],
) -> impl Iterator<Item = (f64, f64, bool)> + 'a {
    let r = rear.iter().map(|&(t, v)| (t, v, false));
    r.chain(front.iter().map(|&(t, v)| (t, v, true)))
}

fn pitch_span_deg<'a>(rows: impl Iterator<Item = &'a (f64, f64)>) -> f64 {
    let (lo, hi) = rows.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &(t, _)| {
        (lo.min(t), hi.max(t))
    });
    (hi - lo).to_degrees()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ir::ranges_on_flat;

    const TRUE: Geometry = Geometry {
        H_CR: 0.24,
        H_S: 0.20,
        H_S_F: Some(0.205),
        R_D: 0.32,
        F_D: 0.30,
    };

    fn run(amplitude_deg: f64) -> Vec<Observation> {
        (0..2000)
            .map(|k| {
                let theta = amplitude_deg.to_radians() * (k as f64 * 0.01).sin();
                let (r, f) = ranges_on_flat(&TRUE, theta);
                Observation {
                    pitch_rad: theta,
                    rear_m: Some(r),
                    front_m: Some(f),
                }
            })
            .collect()
    }

    #[test]
    fn exact_data_gives_the_exact_geometry() {
        let c = solve(&run(8.0), &Geometry::default()).unwrap();
        let g = c.geometry;
        let front = g.H_S_F.unwrap();
        for (got, want) in [
            (g.H_CR, 0.24),
            (g.H_S, 0.20),
            (g.R_D, 0.32),
            (front, 0.205),
            (g.F_D, 0.30),
        ] {
            assert!((got - want).abs() < 1e-9, "{g:?}");
        }
        assert!(c.residual_rms_m[0].unwrap() < 1e-12);
        assert_eq!(c.rows, [2000, 2000]);
    }

    #[test]
    fn a_still_robot_is_refused_with_the_reason() {
        let err = solve(&run(1.0), &Geometry::default()).unwrap_err();
        assert!(
            matches!(err, CalibrationError::TooLittlePitch { span_deg, .. } if span_deg < MIN_PITCH_SPAN_DEG),
            "{err:?}"
        );
        assert!(
            err.to_string().contains("not enough pitch excitation"),
            "{err}"
        );
        let err = solve(&[], &Geometry::default()).unwrap_err();
        assert_eq!(err, CalibrationError::TooFewReadings { count: 0 });
        assert!(err.to_string().contains("pitch-in-place"), "{err}");
    }

    #[test]
    fn one_sensor_alone_keeps_the_other_distance() {
        let obs: Vec<Observation> = run(8.0)
            .into_iter()
            .map(|o| Observation { front_m: None, ..o })
            .collect();
        let c = solve(&obs, &Geometry::default()).unwrap();
        assert!((c.geometry.R_D - 0.32).abs() < 1e-9);
        assert_eq!(c.geometry.F_D, Geometry::default().F_D);
        assert_eq!((c.std_error_m[3], c.std_error_m[4]), (None, None));
    }
}
