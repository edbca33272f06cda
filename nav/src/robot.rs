//! Robot configuration (TOML, read with serde; an unknown key is an error
//! naming it): platform, sensor geometry, calibration and stillness settings,
//! latitude and gravity, the ruleset, and the log's plausibility limits.
//! Every numeric key has a valid range (`robot/ranges.rs`); a value outside
//! it is an error naming the file, line and key.

mod ranges;

use crate::error::RobotError;
use crate::limits::Limits;
use flexnav_grammar::text::ReadError;
use serde::Deserialize;
use std::path::{Path, PathBuf};

/// How the platform's pitch relates to the terrain's.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Platform {
    /// A balancing Segway: platform pitch is not terrain pitch.
    Segway,
    /// A rigid four-wheeled robot: terrain pitch equals platform pitch.
    Rigid,
}

/// Where the terrain pitch for position integration comes from (Segway).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Terrain {
    /// Assume flat terrain (until the IR correction is used).
    Flat,
    /// Use the platform pitch (right for rigid robots).
    Platform,
    /// Platform pitch minus the IR platform/terrain pitch (Section 3, Segway).
    Ir,
}

/// The robot.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Robot {
    /// Free-text name.
    #[serde(default)]
    pub name: String,
    /// Platform type.
    pub platform: Platform,
    /// Terrain pitch source; default: IR for a Segway, platform for rigid.
    pub terrain: Option<Terrain>,
    /// Ruleset path, relative to the TOML file.
    pub rules: Option<PathBuf>,
    /// IR sensor geometry (Section 3), m.
    #[serde(default)]
    pub geometry: Geometry,
    /// Calibration and stillness settings.
    #[serde(default)]
    pub calibration: Calibration,
    /// Site and fusion settings.
    #[serde(default)]
    pub site: Site,
    /// How good the gyro and the wheel yaw rate are, for learning the bias
    /// while driving; without it the bias is learned only at rest.
    pub bias: Option<crate::navigator::BiasModel>,
    /// Plausibility limits for the sensor log's columns (`[limits]`).
    #[serde(default)]
    pub limits: Limits,
    /// Which topics of a ROS 2 bag play which part (`[ros]`, see `ros/config.rs`).
    pub ros: Option<crate::ros::RosConfig>,
}

/// Downward IR sensor geometry (Eq. 18-24).
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(default, deny_unknown_fields)]
#[allow(non_snake_case)]
pub struct Geometry {
    /// Height of the centre of rotation (the axle) above the ground, m.
    pub H_CR: f64,
    /// Height of the sensor plane above the ground with the platform level, m
    /// (as the rear sensor reads it).
    pub H_S: f64,
    /// The same height as the front sensor reads it, when it differs
    /// (mounting, or each unit's own zero); `calibrate-ir` solves it. Default: H_S.
    pub H_S_F: Option<f64>,
    /// Horizontal distance from the axle to the rear sensor, m.
    pub R_D: f64,
    /// Horizontal distance from the axle to the front sensor, m.
    pub F_D: f64,
}

impl Geometry {
    /// The front sensor's plane height, m.
    pub fn front_plane_m(&self) -> f64 {
        self.H_S_F.unwrap_or(self.H_S)
    }
}

impl Default for Geometry {
    fn default() -> Self {
        Geometry {
            H_CR: 0.25,
            H_S: 0.30,
            H_S_F: None,
            R_D: 0.35,
            F_D: 0.35,
        }
    }
}

/// Static calibration and Rule 2 stillness.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Calibration {
    /// Seconds of stillness averaged for the gyro bias before the mission.
    pub still_window_s: f64,
    /// Seconds of uninterrupted stillness before Rule 2 re-estimates the bias.
    pub rule2_window_s: f64,
    /// Stillness: largest body rate, deg/s.
    pub still_rate_deg_s: f64,
    /// Stillness: largest |‖f‖ - g|, m/s².
    pub still_accel_m_s2: f64,
    /// Stillness: largest encoder speed, m/s.
    pub still_speed_m_s: f64,
    /// The largest gyro bias the sensor may power up with, deg/s (its
    /// datasheet's zero-rate offset or turn-on bias). Above
    /// `still_rate_deg_s`, stillness before any bias estimate is judged by
    /// how steady the rates are about their own recent mean, which must be
    /// within this; unset (or not above `still_rate_deg_s`), by the raw
    /// rates against `still_rate_deg_s`, which a larger bias never passes.
    pub turn_on_bias_deg_s: Option<f64>,
}

impl Default for Calibration {
    fn default() -> Self {
        Calibration {
            still_window_s: 5.0,
            rule2_window_s: 3.0,
            still_rate_deg_s: 0.5,
            still_accel_m_s2: 0.08,
            still_speed_m_s: 0.005,
            turn_on_bias_deg_s: None,
        }
    }
}

/// Site constants and fusion settings.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Site {
    /// Latitude for the Earth-rate compensation, deg (north positive).
    pub latitude_deg: f64,
    /// Local gravity, m/s².
    pub gravity_m_s2: f64,
    /// Heading at the start (nav frame: 0 = facing north), deg, when it is
    /// known. Unknown (the key left out of a robot file, or no `[site]`),
    /// the yaw starts at 0 and only the vertical part of Earth's rotation
    /// is taken off the gyros, as [`crate::attitude::earth_rate_nav`]
    /// explains.
    pub initial_heading_deg: Option<f64>,
    /// The sample rate the ruleset's per-sample gains were tuned for, Hz;
    /// gains are rescaled to keep their time constants at other rates.
    pub gain_rate_hz: f64,
    /// The fixed gain of the `complementary` baseline, per sample at `gain_rate_hz`.
    pub complementary_gain: f64,
}

impl Default for Site {
    fn default() -> Self {
        // Ann Arbor, where the paper's Segway ran; the simulator uses the same.
        Site {
            latitude_deg: 42.29,
            gravity_m_s2: 9.80338,
            initial_heading_deg: None,
            gain_rate_hz: 100.0,
            complementary_gain: 0.01,
        }
    }
}

impl Robot {
    /// Parses TOML text; errors name the file, line and key. Every key out
    /// of its range is reported, one per line.
    pub fn from_toml(text: &str, path: &Path) -> Result<Robot, RobotError> {
        let robot: Robot = toml::from_str(text).map_err(|e| {
            let (line, column) = e.span().map_or((0, 0), |s| line_col(text, s.start));
            let snippet = e.span().map_or(String::new(), |s| {
                let d = flexnav_grammar::Diagnostic::error(
                    flexnav_grammar::Span::new(
                        s.start,
                        s.end.max(s.start + 1).min(text.len().max(s.start)),
                    ),
                    e.message().trim().to_string(),
                );
                let rendered = flexnav_grammar::render(&[d], &path.display().to_string(), text);
                // The rendered head repeats the first line; keep the snippet.
                rendered
                    .split_once('\n')
                    .map_or(String::new(), |(_, rest)| rest.trim_end().to_string())
            });
            RobotError::Syntax {
                path: path.to_path_buf(),
                line,
                column,
                message: e.message().trim().to_string(),
                snippet,
            }
        })?;
        let violations = ranges::violations(&robot, text, path);
        if violations.is_empty() {
            Ok(robot)
        } else {
            Err(RobotError::OutOfRange { violations })
        }
    }

    /// Reads a robot file.
    pub fn load(path: &Path) -> Result<Robot, RobotError> {
        let path_buf = path.to_path_buf();
        let text = flexnav_grammar::text::read(path).map_err(|e| match e {
            ReadError::Io(error) => RobotError::Io {
                path: path_buf,
                error,
            },
            ReadError::NotText(error) => RobotError::NotText {
                path: path_buf,
                error,
            },
        })?;
        let mut robot = Robot::from_toml(&text, path)?;
        if let (Some(rules), Some(dir)) = (&robot.rules, path.parent()) {
            robot.rules = Some(dir.join(rules));
        }
        Ok(robot)
    }

    /// A default robot of the given platform, facing north at the start as
    /// the simulator's robots do.
    pub fn default_for(platform: Platform) -> Robot {
        let mut calibration = Calibration::default();
        if platform == Platform::Segway {
            // A balancing Segway sways (about 2 deg/s at 1.2 Hz) even when
            // parked; averaging over the window cancels the sway.
            calibration.still_rate_deg_s = 3.0;
        }
        Robot {
            name: String::new(),
            platform,
            terrain: None,
            rules: None,
            geometry: Geometry::default(),
            calibration,
            site: Site {
                // The simulator's robots start facing north.
                initial_heading_deg: Some(0.0),
                ..Site::default()
            },
            bias: None,
            limits: Limits::default(),
            ros: None,
        }
    }

    /// The terrain pitch source in effect.
    pub fn terrain(&self) -> Terrain {
        self.terrain.unwrap_or(match self.platform {
            Platform::Segway => Terrain::Ir,
            Platform::Rigid => Terrain::Platform,
        })
    }
}

fn line_col(text: &str, offset: usize) -> (usize, usize) {
    let before = &text[..offset.min(text.len())];
    let line = before.matches('\n').count() + 1;
    let col = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    (line, col)
}
