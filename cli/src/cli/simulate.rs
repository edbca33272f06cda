//! `flexnav simulate`: a seeded sensor log with ground truth.

use super::CliError;
use flexnav_nav::error::SimError;
use flexnav_nav::robot::Platform;
use flexnav_nav::sim::{simulate, GyroGrade, Noise, Spec};
use std::io::Write;
use std::path::Path;

pub fn run(
    scenario: &str,
    direction: &str,
    platform: &str,
    gyro: &str,
    seed: u64,
    ideal: bool,
    output: Option<&Path>,
) -> Result<u8, CliError> {
    let mut spec = Spec::new(
        scenario,
        direction == "ccw",
        if platform == "rigid" {
            Platform::Rigid
        } else {
            Platform::Segway
        },
        seed,
        if ideal { Noise::None } else { Noise::Realistic },
    );
    if gyro == "mems" {
        spec.gyro = GyroGrade::Mems;
    }
    let result = match output {
        Some(p) => {
            let file = std::fs::File::create(p).map_err(|e| {
                CliError::Usage(format!("{}: error: cannot write: {e}", p.display()))
            })?;
            let mut w = std::io::BufWriter::new(file);
            simulate(&spec, &mut w).and_then(|n| Ok(w.flush().map(|()| n)?))
        }
        None => {
            let mut w = std::io::BufWriter::new(std::io::stdout().lock());
            simulate(&spec, &mut w).and_then(|n| Ok(w.flush().map(|()| n)?))
        }
    };
    match result {
        Ok(_) => Ok(0),
        // A reader that stopped early (`| head`) is not an error.
        Err(SimError::Io(e)) if e.kind() == std::io::ErrorKind::BrokenPipe => Ok(0),
        Err(e @ SimError::UnknownScenario { .. }) => Err(CliError::Usage(format!("error: {e}"))),
        Err(e) => Err(CliError::Usage(format!(
            "{}: error: {e}",
            output.map_or("<stdout>".to_string(), |p| p.display().to_string())
        ))),
    }
}
