//! What the navigator reports: the modes it runs in, its estimate after
//! each sample, and how its gyro bias was calibrated.

use crate::attitude::Euler;
use crate::ir::IrPitch;

/// Which estimator runs (all on the same code path).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Mode {
    /// Eq. 3: heading from ωz alone, tilt assumed zero.
    Flat2d,
    /// Eq. 1-2 with gyros only.
    Gyro3d,
    /// Tilt from the accelerometers alone, heading by Eq. 1 with that tilt.
    Accel,
    /// One fixed blending gain.
    Complementary,
    /// The fuzzy expert rules choose the gains.
    Flexnav,
    /// Wheel odometry alone: heading from the `wheel_yaw_rate` column, flat.
    Wheel,
}

impl Mode {
    /// Parses a `--mode` value.
    pub fn parse(s: &str) -> Option<Mode> {
        Some(match s {
            "flat2d" => Mode::Flat2d,
            "gyro3d" => Mode::Gyro3d,
            "accel" => Mode::Accel,
            "complementary" => Mode::Complementary,
            "flexnav" => Mode::Flexnav,
            "wheel" => Mode::Wheel,
            _ => return None,
        })
    }

    /// The `--mode` name.
    pub fn name(self) -> &'static str {
        match self {
            Mode::Flat2d => "flat2d",
            Mode::Gyro3d => "gyro3d",
            Mode::Accel => "accel",
            Mode::Complementary => "complementary",
            Mode::Flexnav => "flexnav",
            Mode::Wheel => "wheel",
        }
    }
}

/// The navigator's estimate after one sample.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Estimate {
    /// Time, s.
    pub t: f64,
    /// Position, nav frame, m.
    pub position: [f64; 3],
    /// Roll, pitch, yaw, rad.
    pub attitude: Euler,
    /// Terrain pitch used for the position, rad.
    pub terrain_pitch: f64,
    /// Roll gain applied this sample.
    pub phi_tau: f64,
    /// Pitch gain applied this sample.
    pub theta_tau: f64,
    /// Encoder distance so far, m (absolute increments).
    pub distance: f64,
    /// This sample's IR platform/terrain pitch estimates (Section 3).
    pub ir: IrPitch,
}

/// What happened to the static calibration before the mission.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Calibrated {
    /// Still collecting.
    Pending,
    /// Done over this many seconds.
    Done(f64),
    /// The robot moved before the window was full; the bias starts at zero
    /// and waits for Rule 2's first still stretch.
    SkippedMoving,
    /// Skipped at the start, then taken from the first still stretch, which
    /// ended at `at_s` after lasting `over_s` seconds.
    Late {
        /// Log time of the calibration, s.
        at_s: f64,
        /// Length of the still stretch, s.
        over_s: f64,
    },
}

impl std::fmt::Display for Calibrated {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Calibrated::Pending => write!(f, "still collecting (the log ended first)"),
            Calibrated::Done(s) => write!(f, "static, over {s:.2} s before the mission"),
            Calibrated::SkippedMoving => {
                write!(f, "none: moving at the start and never still long enough")
            }
            Calibrated::Late { at_s, over_s } => write!(
                f,
                "moving at the start; bias from the first still stretch ({over_s:.2} s, at t = {at_s:.2} s)"
            ),
        }
    }
}
