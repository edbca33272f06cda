//! `flexnav surface`: one output over two inputs, as CSV (and optionally SVG).

use super::inputs::{apply_sets, number};
use super::plot::heatmap::{self, Heat, Scale};
use super::plot::{label, render, short, Target};
use super::{load, CliError};
use flexnav_engine::{surface, Surface, SurfaceSpec, Table};
use std::fmt::Write as _;
use std::io::Write as _;
use std::path::PathBuf;

pub struct Args {
    pub file: PathBuf,
    pub x: String,
    pub y: String,
    pub output: String,
    pub steps: usize,
    pub set: Vec<String>,
    pub svg: Option<PathBuf>,
}

pub fn run(args: &Args) -> Result<u8, CliError> {
    // An unwritable picture path is refused before any work.
    let target = args.svg.as_deref().map(Target::create).transpose()?;
    let table = load(&args.file)?;
    let sig = table.signature();
    let x = sig
        .input(&args.x)
        .ok_or_else(|| super::inputs::unknown_input(sig, &args.x))?;
    let y = sig
        .input(&args.y)
        .ok_or_else(|| super::inputs::unknown_input(sig, &args.y))?;
    let output = sig
        .output(&args.output)
        .ok_or_else(|| CliError::Usage(format!("error: unknown output `{}`", args.output)))?;
    super::inputs::grid_within_limits(args.steps, 2)?;
    if x == y {
        return Err(CliError::Usage(format!(
            "error: --x and --y are both `{}`; a surface needs two different inputs",
            args.x
        )));
    }
    let mut fixed: Vec<f64> = sig.inputs.iter().map(|p| p.min).collect();
    let given = apply_sets(sig, &args.set, &mut fixed)?;
    for axis in [x, y] {
        if given[axis.index()] {
            return Err(CliError::Usage(format!(
                "error: --set {}: that input is an axis of the surface, so it takes every value along it",
                sig.input_port(axis).name
            )));
        }
    }
    let spec = SurfaceSpec {
        x,
        y,
        output,
        steps: args.steps,
        fixed,
    };
    let s = surface(&table, &spec).map_err(|e| CliError::Usage(format!("error: {e}")))?;
    let mut text = format!("{},{},{}\n", args.x, args.y, args.output);
    for (j, yv) in s.ys.iter().enumerate() {
        for (i, xv) in s.xs.iter().enumerate() {
            let _ = writeln!(
                text,
                "{},{},{}",
                number(*xv),
                number(*yv),
                number(s.values[j * s.xs.len() + i])
            );
        }
    }
    std::io::stdout()
        .write_all(text.as_bytes())
        .map_err(|e| CliError::Usage(format!("<stdout>: error: {e}")))?;
    match target {
        Some(target) => target.finish(&svg(&table, &spec, &s)?),
        None => Ok(0),
    }
}

/// The surface as a heat map over the two inputs, coloured over the
/// output's range, with a colour bar in the output's unit.
fn svg(table: &Table, spec: &SurfaceSpec, s: &Surface) -> Result<String, CliError> {
    let sig = table.signature();
    let (px, py, port) = (
        sig.input_port(spec.x),
        sig.input_port(spec.y),
        sig.output_port(spec.output),
    );
    let fixed: Vec<String> = sig
        .input_ids()
        .filter(|&i| i != spec.x && i != spec.y)
        .map(|i| {
            format!(
                "{}={}",
                sig.input_port(i).name,
                short(spec.fixed[i.index()])
            )
        })
        .collect();
    let title = if fixed.is_empty() {
        port.name.clone()
    } else {
        format!("{} at {}", port.name, fixed.join(", "))
    };
    let heat = Heat {
        title,
        x_label: label(&px.name, px.unit.as_deref()),
        y_label: label(&py.name, py.unit.as_deref()),
        xs: &s.xs,
        ys: &s.ys,
        values: &s.values,
        bar_label: label(&port.name, port.unit.as_deref()),
        scale: Scale::Sequential {
            lo: port.min,
            hi: port.max,
        },
    };
    render((640, 520), |area| heatmap::draw(area, &heat))
}
