//! `--fis-reading matlab|fuzzylite`: how the commands that load a `.fis`
//! file evaluate it (see `flexnav_grammar::FisReading`).

use flexnav_engine::load::FisReading;

/// The values `--fis-reading` takes.
pub const READINGS: [&str; 2] = ["matlab", "fuzzylite"];

/// The reading clap has already restricted to [`READINGS`].
pub fn reading(name: &str) -> FisReading {
    if name == "fuzzylite" {
        FisReading::Fuzzylite
    } else {
        FisReading::Matlab
    }
}
