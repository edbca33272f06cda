//! Motion plans: straight legs with trapezoidal speed, turns in place,
//! pauses, and terrain pitch along a leg. Sampled into smooth truth.

/// One piece of a plan.
#[derive(Debug, Clone, PartialEq)]
pub enum Segment {
    /// Stand still.
    Pause(f64),
    /// Drive straight.
    Straight {
        /// Distance, m (negative: backwards).
        distance: f64,
        /// Peak speed, m/s.
        speed: f64,
        /// Terrain pitch along the leg.
        slopes: Vec<Slope>,
    },
    /// Turn in place.
    Turn {
        /// Angle, rad (positive: counter-clockwise).
        angle: f64,
        /// Peak rate, rad/s.
        rate: f64,
    },
    /// Pitch the platform in place (a balancing Segway rocking).
    Rock {
        /// Duration, s.
        seconds: f64,
        /// Amplitude, rad.
        amplitude: f64,
        /// Frequency, Hz.
        frequency: f64,
    },
}

/// Terrain pitch `angle` from `from` to `to` m along a leg, blended in and
/// out over `blend` m with a raised cosine so the pitch rate stays finite.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Slope {
    /// Start, m along the leg.
    pub from: f64,
    /// End, m along the leg.
    pub to: f64,
    /// Pitch, rad.
    pub angle: f64,
}

const ACCEL_M_S2: f64 = 0.5;
const ANGULAR_ACCEL_RAD_S2: f64 = 1.0;
const BLEND_M: f64 = 0.3;

/// Where a segment puts the robot at time `tau` into it.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Motion {
    /// Distance along the segment, m (signed).
    pub distance: f64,
    /// Forward acceleration, m/s².
    pub accel: f64,
    /// Yaw change since the segment started, rad.
    pub yaw: f64,
    /// Terrain pitch, rad.
    pub terrain_pitch: f64,
    /// Extra platform pitch (rocking), rad.
    pub rock: f64,
}

/// Trapezoidal profile: position and acceleration at `tau` for a move of
/// `total` (>= 0) with peak rate `peak` and acceleration `acc`.
fn trapezoid(total: f64, peak: f64, acc: f64, tau: f64) -> (f64, f64) {
    let ramp_t = peak / acc;
    let (ramp_t, peak) = if acc * ramp_t * ramp_t > total {
        let t = (total / acc).sqrt();
        (t, acc * t)
    } else {
        (ramp_t, peak)
    };
    let cruise = (total - acc * ramp_t * ramp_t) / peak;
    let t = tau.max(0.0);
    if t < ramp_t {
        (0.5 * acc * t * t, acc)
    } else if t < ramp_t + cruise {
        (0.5 * acc * ramp_t * ramp_t + peak * (t - ramp_t), 0.0)
    } else if t < 2.0 * ramp_t + cruise {
        let u = t - ramp_t - cruise;
        (
            0.5 * acc * ramp_t * ramp_t + peak * cruise + peak * u - 0.5 * acc * u * u,
            -acc,
        )
    } else {
        (total, 0.0)
    }
}

fn trapezoid_duration(total: f64, peak: f64, acc: f64) -> f64 {
    let ramp_t = peak / acc;
    if acc * ramp_t * ramp_t > total {
        2.0 * (total / acc).sqrt()
    } else {
        2.0 * ramp_t + (total - acc * ramp_t * ramp_t) / peak
    }
}

impl Segment {
    /// How long the segment takes, s.
    pub fn duration(&self) -> f64 {
        match self {
            Segment::Pause(s) => *s,
            Segment::Straight {
                distance, speed, ..
            } => trapezoid_duration(distance.abs(), *speed, ACCEL_M_S2),
            Segment::Turn { angle, rate } => {
                trapezoid_duration(angle.abs(), *rate, ANGULAR_ACCEL_RAD_S2)
            }
            Segment::Rock { seconds, .. } => *seconds,
        }
    }

    /// The motion `tau` s into the segment.
    pub fn at(&self, tau: f64) -> Motion {
        match self {
            Segment::Pause(_) => Motion::default(),
            Segment::Straight {
                distance,
                speed,
                slopes,
            } => {
                let (d, a) = trapezoid(distance.abs(), *speed, ACCEL_M_S2, tau);
                let sign = distance.signum();
                let along = d * sign;
                Motion {
                    distance: along,
                    accel: a * sign,
                    terrain_pitch: terrain(slopes, along),
                    ..Motion::default()
                }
            }
            Segment::Turn { angle, rate } => {
                let (y, _) = trapezoid(angle.abs(), *rate, ANGULAR_ACCEL_RAD_S2, tau);
                Motion {
                    yaw: y * angle.signum(),
                    ..Motion::default()
                }
            }
            Segment::Rock {
                amplitude,
                frequency,
                ..
            } => {
                // A smooth start and stop: the envelope ramps over the first and last second.
                let d = self.duration();
                let env = (tau.min(d - tau).clamp(0.0, 1.0) * std::f64::consts::FRAC_PI_2)
                    .sin()
                    .powi(2);
                Motion {
                    rock: env * amplitude * (std::f64::consts::TAU * frequency * tau).sin(),
                    ..Motion::default()
                }
            }
        }
    }
}

/// Terrain pitch at `s` m along a leg.
pub fn terrain(slopes: &[Slope], s: f64) -> f64 {
    slopes
        .iter()
        .map(|sl| {
            let rise = smoothstep((s - sl.from) / BLEND_M + 0.5);
            let fall = smoothstep((s - sl.to) / BLEND_M + 0.5);
            sl.angle * (rise - fall)
        })
        .sum()
}

fn smoothstep(u: f64) -> f64 {
    let u = u.clamp(0.0, 1.0);
    0.5 - 0.5 * (std::f64::consts::PI * u).cos()
}
