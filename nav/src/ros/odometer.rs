//! Wheel odometry at the IMU's stamps: the controller's forward speed,
//! integrated to a cumulative distance, and its yaw rate.
//!
//! Between two odometry stamps the speed is taken to change linearly, so
//! the distance at an IMU stamp is that line's exact integral (the
//! trapezoid at the readings themselves) and the yaw rate is interpolated
//! on the same line. An IMU stamp before the first reading, after the last
//! one, or inside an interval longer than `gap_s` gets no reading: a gap,
//! which the navigator treats as an empty `odo_dist` cell (the distance
//! arrives with the next reading), not a zero.

use std::collections::VecDeque;

/// One odometry message, integrated.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Reading {
    t: f64,
    dist_m: f64,
    speed_m_s: f64,
    yaw_rate_rad_s: f64,
}

/// The readings still needed to interpolate at queued IMU stamps.
#[derive(Debug, Clone)]
pub(super) struct Odometer {
    readings: VecDeque<Reading>,
    gap_s: f64,
}

/// An odometry reading at an IMU stamp.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct AtStamp {
    pub dist_m: f64,
    pub yaw_rate_rad_s: f64,
}

impl Odometer {
    pub fn new(gap_s: f64) -> Odometer {
        Odometer {
            readings: VecDeque::new(),
            gap_s,
        }
    }

    /// The distance a reading at `t` would reach (its integration step
    /// from the last reading, m), for the plausibility check before `push`.
    pub fn step_to(&self, t: f64, speed_m_s: f64) -> f64 {
        self.readings
            .back()
            .map_or(0.0, |r| 0.5 * (r.speed_m_s + speed_m_s) * (t - r.t))
    }

    /// Whether a reading at `t` comes after a gap (more than `gap_s` since
    /// the last one): its step then spans time the odometer has no reading
    /// for, and is no per-message jump to check.
    pub fn after_gap(&self, t: f64) -> bool {
        self.readings.back().is_some_and(|r| t - r.t > self.gap_s)
    }

    /// Adds a reading; its stamp is after the last one (the caller checks).
    pub fn push(&mut self, t: f64, speed_m_s: f64, yaw_rate_rad_s: f64) {
        let dist_m = self.readings.back().map_or(0.0, |r| r.dist_m) + self.step_to(t, speed_m_s);
        self.readings.push_back(Reading {
            t,
            dist_m,
            speed_m_s,
            yaw_rate_rad_s,
        });
    }

    /// The reading at `t`, when two readings at most `gap_s` apart bracket it.
    pub fn at(&self, t: f64) -> Option<AtStamp> {
        let after = self.readings.iter().position(|r| r.t >= t)?;
        let b = self.readings[after];
        if b.t == t {
            return Some(AtStamp {
                dist_m: b.dist_m,
                yaw_rate_rad_s: b.yaw_rate_rad_s,
            });
        }
        let a = self.readings.get(after.checked_sub(1)?)?;
        let span = b.t - a.t;
        if span > self.gap_s {
            return None;
        }
        let tau = t - a.t;
        let accel = (b.speed_m_s - a.speed_m_s) / span;
        Some(AtStamp {
            dist_m: a.dist_m + a.speed_m_s * tau + 0.5 * accel * tau * tau,
            yaw_rate_rad_s: a.yaw_rate_rad_s + (b.yaw_rate_rad_s - a.yaw_rate_rad_s) * tau / span,
        })
    }

    /// Forgets readings no stamp from `t` on needs (all but the last one
    /// at or before `t`).
    pub fn prune(&mut self, t: f64) {
        while self.readings.len() > 1 && self.readings[1].t <= t {
            self.readings.pop_front();
        }
    }
}
