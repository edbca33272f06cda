//! `flexnav calibrate-ir`: solve the IR geometry from a pitch-in-place log.

use super::CliError;
use flexnav_nav::calibrate_ir::{observation, solve, IrCalibration};
use flexnav_nav::log::LogReader;
use flexnav_nav::navigator::{Calibrated, Mode};
use flexnav_nav::session::Session;
use std::path::{Path, PathBuf};

/// `flexnav calibrate-ir`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The sensor log, with `ir_rear` and/or `ir_front`.
    pub log: PathBuf,
    /// Robot configuration (TOML); its geometry is the starting guess.
    #[arg(long)]
    pub robot: PathBuf,
    /// Ruleset for the navigator's pitch (default: the robot's).
    #[arg(long)]
    pub rules: Option<PathBuf>,
    /// Write the solved values into the robot file's [geometry], keeping its
    /// comments (--robot must then be a file, not a built-in's name).
    #[arg(long)]
    pub write: bool,
}

pub fn run(args: &Args) -> Result<u8, CliError> {
    refuse_writing_a_built_in(args)?;
    let robot = super::builtin::load_robot(&args.robot)?;
    let rules = args
        .rules
        .clone()
        .or_else(|| robot.rules.clone())
        .unwrap_or_else(|| PathBuf::from(super::run::DEFAULT_RULES));
    let table = super::load(&rules)?;
    let name = args.log.display().to_string();
    let file = crate::cli::open_file(&args.log)?;
    let mut reader = LogReader::with_limits(std::io::BufReader::new(file), robot.limits)
        .map_err(|e| CliError::Invalid(format!("{name}:{e}")))?;
    let prior = robot.geometry;
    let mut session = Session::new(robot, Mode::Flexnav, Some(std::sync::Arc::new(table)))
        .map_err(|e| CliError::Invalid(format!("{}: error: {e}", rules.display())))?;
    let mut observations = Vec::new();
    while let Some(s) = reader.next_sample(false) {
        let s = s.map_err(|e| CliError::Invalid(format!("{name}:{e}")))?;
        let e = session.step(&s);
        // Only once the bias is known: before, the pitch is the raw start.
        if matches!(session.navigator().calibration(), Calibrated::Pending) {
            continue;
        }
        observations.extend(observation(&s, &e));
    }
    super::run::report_rejections(&name, &reader);
    let c = solve(&observations, &prior)
        .map_err(|e| CliError::Invalid(format!("{name}: error: {e}")))?;
    out!("{}", report(&c, &prior));
    if args.write {
        write_back(&args.robot, &c)?;
        eprintln!("wrote [geometry] to {}", args.robot.display());
    }
    Ok(0)
}

/// A built-in robot has no file to write into: `--write` solved, printed,
/// and then wrote into whatever file of that name the current directory
/// held (or failed to find one), after all the work.
fn refuse_writing_a_built_in(args: &Args) -> Result<(), CliError> {
    if !(args.write && super::builtin::is_name(&args.robot)) {
        return Ok(());
    }
    let name = args.robot.display();
    Err(CliError::Usage(format!(
        "error: --write puts the solved geometry into a robot file, and `{name}` is a built-in robot, which has no file; write it out with `flexnav list --print {name} > {name}.toml` and pass --robot ./{name}.toml"
    )))
}

fn report(c: &IrCalibration, prior: &flexnav_nav::robot::Geometry) -> String {
    let g = &c.geometry;
    let mut out = format!(
        "rows: rear {}, front {}; pitch span {:.1} deg; condition {:.0}\n",
        c.rows[0], c.rows[1], c.pitch_span_deg, c.condition
    );
    let lines = [
        ("H_CR", g.H_CR, prior.H_CR, c.std_error_m[0]),
        ("H_S", g.H_S, prior.H_S, c.std_error_m[1]),
        ("R_D", g.R_D, prior.R_D, c.std_error_m[2]),
        (
            "H_S_F",
            g.front_plane_m(),
            prior.front_plane_m(),
            c.std_error_m[3],
        ),
        ("F_D", g.F_D, prior.F_D, c.std_error_m[4]),
    ];
    for (key, value, was, se) in lines {
        match se {
            Some(se) => out.push_str(&format!(
                "{key:5} = {value:.4} m  (+- {:.2} mm; was {was:.4})\n",
                se * 1e3
            )),
            None => out.push_str(&format!(
                "{key:5} = {value:.4} m  (not solved: that sensor never read)\n"
            )),
        }
    }
    for (side, rms) in ["rear", "front"].iter().zip(c.residual_rms_m) {
        if let Some(rms) = rms {
            out.push_str(&format!("residual {side}: {:.2} mm RMS\n", rms * 1e3));
        }
    }
    out
}

/// Rewrites the `[geometry]` values in place, keeping every comment.
fn write_back(path: &Path, c: &IrCalibration) -> Result<(), CliError> {
    let io = |e: std::io::Error| CliError::Usage(format!("{}: error: {e}", path.display()));
    let text = std::fs::read_to_string(path).map_err(io)?;
    let mut doc: toml_edit::DocumentMut = text
        .parse()
        .map_err(|e| CliError::Invalid(format!("{}: error: {e}", path.display())))?;
    if !doc.contains_table("geometry") {
        doc["geometry"] = toml_edit::table();
    }
    let g = &c.geometry;
    for (key, value) in [
        ("H_CR", g.H_CR),
        ("H_S", g.H_S),
        ("R_D", g.R_D),
        ("H_S_F", g.front_plane_m()),
        ("F_D", g.F_D),
    ] {
        let rounded = (value * 1e4).round() / 1e4;
        let decor = doc["geometry"]
            .get(key)
            .and_then(|i| i.as_value())
            .map(|v| v.decor().clone());
        doc["geometry"][key] = toml_edit::value(rounded);
        match (decor, doc["geometry"][key].as_value_mut()) {
            (Some(d), Some(v)) => *v.decor_mut() = d,
            (None, Some(v)) => v
                .decor_mut()
                .set_suffix("   # written by flexnav calibrate-ir, m"),
            _ => {}
        }
    }
    std::fs::write(path, doc.to_string()).map_err(io)
}
