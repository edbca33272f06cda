//! `flexnav run`: replay a sensor log through the navigator.

use super::CliError;
use flexnav_engine::Scratch;
use flexnav_nav::log::LogReader;
use flexnav_nav::navigator::{Mode, Navigator};
use flexnav_nav::robot::{Platform, Robot, Terrain};
use flexnav_nav::trajectory::{write_row, Summary, HEADER};
use std::io::{BufWriter, Read, Write};
use std::path::{Path, PathBuf};

pub struct Args {
    pub log: PathBuf,
    pub rules: Option<PathBuf>,
    pub robot: Option<PathBuf>,
    pub mode: String,
    pub output: Option<PathBuf>,
    pub summary: String,
    pub strict: bool,
    pub terrain: Option<String>,
}

pub const DEFAULT_RULES: &str = "rulesets/flexnav.fuzz";

pub fn run(args: &Args) -> Result<u8, CliError> {
    let mut robot = match &args.robot {
        Some(p) => Robot::load(p).map_err(CliError::Usage)?,
        None => Robot::default_for(Platform::Segway),
    };
    if let Some(t) = &args.terrain {
        robot.terrain = Some(match t.as_str() {
            "flat" => Terrain::Flat,
            "platform" => Terrain::Platform,
            _ => Terrain::Ir,
        });
    }
    let mode = Mode::parse(&args.mode)
        .ok_or_else(|| CliError::Usage(format!("error: unknown mode `{}`", args.mode)))?;
    let table = if mode == Mode::Flexnav {
        let path = args
            .rules
            .clone()
            .or_else(|| robot.rules.clone())
            .unwrap_or_else(|| PathBuf::from(DEFAULT_RULES));
        Some(super::load(&path)?)
    } else {
        None
    };
    let mut nav = Navigator::new(robot, mode, table.as_ref().map(|t| t.signature()))
        .map_err(|e| CliError::Invalid(format!("error: {e}")))?;
    let name = if args.log.as_os_str() == "-" {
        "<stdin>".to_string()
    } else {
        args.log.display().to_string()
    };
    let input: Box<dyn Read> = if args.log.as_os_str() == "-" {
        Box::new(std::io::stdin())
    } else {
        Box::new(
            std::fs::File::open(&args.log)
                .map_err(|e| CliError::Usage(format!("{name}: error: cannot read: {e}")))?,
        )
    };
    let mut reader = LogReader::new(std::io::BufReader::new(input))
        .map_err(|e| CliError::Invalid(format!("{name}:{e}")))?;
    if nav.needs_encoders() && !reader.has_encoders() {
        return Err(CliError::Invalid(format!(
            "{name}: error: the ruleset reads `ae` (encoder acceleration) but the log has no `odo_dist`; use an IMU-only ruleset such as rulesets/flexnav-imu.fuzz"
        )));
    }
    let mut out = open_output(args.output.as_deref())?;
    if let Some(o) = out.as_mut() {
        writeln!(o, "{HEADER}").map_err(write_err)?;
    }
    let mut scratch = table.as_ref().map(Scratch::new);
    let mut summary = Summary::default();
    while let Some(sample) = reader.next_sample(args.strict) {
        let sample = sample.map_err(|e| CliError::Invalid(format!("{name}:{e}")))?;
        let rules = table.as_ref().zip(scratch.as_mut());
        let estimate = nav.step(&sample, rules);
        summary.add(&sample, &estimate);
        if let Some(o) = out.as_mut() {
            write_row(o, &estimate, 1).map_err(write_err)?;
        }
    }
    if let Some(o) = out.as_mut() {
        o.flush().map_err(write_err)?;
    }
    for r in &reader.rejections {
        eprintln!("{name}:{r}: row skipped");
    }
    summary.rows_rejected = reader.rejected;
    summary.calibration = nav.calibration().to_string();
    summary.bias_updates = nav.bias_updates;
    let report = summary.report();
    if args.summary == "json" {
        let json =
            serde_json::to_string(&report).map_err(|e| CliError::Usage(format!("error: {e}")))?;
        outln!("{json}");
    } else {
        out!("{}", report.text());
    }
    Ok(0)
}

fn write_err(e: std::io::Error) -> CliError {
    if e.kind() == std::io::ErrorKind::BrokenPipe {
        std::process::exit(0);
    }
    CliError::Usage(format!("<trajectory>: error: {e}"))
}

fn open_output(path: Option<&Path>) -> Result<Option<Box<dyn Write>>, CliError> {
    Ok(match path {
        None => None,
        Some(p) if p.as_os_str() == "-" => Some(Box::new(BufWriter::new(std::io::stdout()))),
        Some(p) => Some(Box::new(BufWriter::new(std::fs::File::create(p).map_err(
            |e| CliError::Usage(format!("{}: error: cannot write: {e}", p.display())),
        )?))),
    })
}
