//! FLEXnav: the navigator and the `flexnav` command line.
//!
//! For now this crate holds the rule-file loader shared by every command;
//! the navigator itself (gyro integration, tilt fusion, IR terrain
//! correction) builds on the compiled [`flexnav_engine::Table`].
#![deny(missing_docs)]

pub mod attitude;
pub mod calibrate_ir;
pub mod conformance;
pub mod experiments;
pub mod ir;
pub mod limits;
pub mod log;
pub mod navigator;
pub mod replay;
pub mod robot;
pub mod rulefile;
pub mod session;
pub mod sim;
pub mod trajectory;
