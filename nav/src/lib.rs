//! FLEXnav's navigator: the attitude on SO(3) with fuzzy-gain tilt fusion,
//! the gyro bias (at rest and, from the wheels, while driving), the IR
//! terrain correction and the 3-D position, fed by the streaming sensor-log
//! reader; plus the robot file, the simulator and the paper's experiments.
//! The `flexnav` command line is a separate crate (`cli/`) built on this one.
//!
//! A robot program steps a [`session::Session`] once per sample:
//!
//! ```
//! use flexnav_nav::{navigator::Mode, robot::{Platform, Robot}, session::Session};
//! use flexnav_nav::sim::{self, Noise, Spec};
//! use std::sync::Arc;
//!
//! let rules = concat!(env!("CARGO_MANIFEST_DIR"), "/../rulesets/flexnav.fuzz");
//! let table = flexnav_engine::load::load(std::path::Path::new(rules))?.table;
//! let robot = Robot::default_for(Platform::Segway);
//! let mut session = Session::new(robot, Mode::Flexnav, Some(Arc::new(table)))?;
//! let samples = sim::samples(&Spec::new("carpet", true, Platform::Segway, 1, Noise::Realistic))?;
//! let last = samples.iter().map(|s| session.step(s)).last().expect("samples");
//! // Back at the start of the loop, within a fraction of a percent of 85 m.
//! assert!(last.position[0].hypot(last.position[1]) < 0.5);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
#![deny(missing_docs)]

pub mod attitude;
pub mod calibrate_ir;
pub mod conformance;
pub mod error;
pub mod experiments;
pub mod io_thread;
pub mod ir;
pub mod limits;
pub mod log;
pub mod navigator;
pub mod number;
pub mod read_ahead;
pub mod replay;
pub mod robot;
pub mod ros;
pub mod session;
pub mod sim;
mod timeline;
pub mod track_fit;
pub mod trajectory;
pub mod tune;
pub mod write_behind;
