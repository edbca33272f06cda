//! `flexnav surface`: one output over two inputs, as CSV (and optionally SVG).

use super::inputs::{apply_sets, number};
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
    if args.steps < 2 {
        return Err(CliError::Usage("error: --steps must be at least 2".into()));
    }
    let mut fixed: Vec<f64> = sig.inputs.iter().map(|p| p.min).collect();
    apply_sets(sig, &args.set, &mut fixed)?;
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
    if let Some(path) = &args.svg {
        std::fs::write(path, svg(&table, &spec, &s)).map_err(|e| {
            CliError::Usage(format!("{}: error: cannot write: {e}", path.display()))
        })?;
    }
    Ok(0)
}

/// A heat map: one cell per grid point, dark = range minimum, light = maximum.
fn svg(table: &Table, spec: &SurfaceSpec, s: &Surface) -> String {
    let sig = table.signature();
    let port = sig.output_port(spec.output);
    let (n, cell, margin) = (s.xs.len(), 12.0, 60.0);
    let size = n as f64 * cell;
    let mut out = format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w}\" height=\"{w}\" font-family=\"sans-serif\" font-size=\"11\">\n",
        w = size + 2.0 * margin
    );
    for (j, _) in s.ys.iter().enumerate() {
        for (i, _) in s.xs.iter().enumerate() {
            let v = s.values[j * n + i];
            let t = if v.is_nan() {
                0.0
            } else {
                ((v - port.min) / (port.max - port.min)).clamp(0.0, 1.0)
            };
            let shade = (40.0 + 215.0 * t) as u8;
            let fill = if v.is_nan() {
                "#c00".to_string()
            } else {
                format!("rgb({shade},{shade},{})", 255 - shade / 2)
            };
            let _ = writeln!(
                out,
                "<rect x=\"{:.1}\" y=\"{:.1}\" width=\"{cell}\" height=\"{cell}\" fill=\"{fill}\"/>",
                margin + i as f64 * cell,
                margin + size - (j + 1) as f64 * cell
            );
        }
    }
    let _ = writeln!(
        out,
        "<text x=\"{margin}\" y=\"{}\">{} [{} .. {}]</text>",
        margin + size + 20.0,
        sig.input_port(spec.x).name,
        number(s.xs[0]),
        number(s.xs[n - 1])
    );
    let _ = writeln!(
        out,
        "<text x=\"10\" y=\"{}\" transform=\"rotate(-90 10 {})\">{}</text>",
        margin + size / 2.0,
        margin + size / 2.0,
        sig.input_port(spec.y).name
    );
    let _ = writeln!(
        out,
        "<text x=\"{margin}\" y=\"30\">{} (dark {} .. light {}; red: NaN)</text>",
        port.name,
        number(port.min),
        number(port.max)
    );
    out.push_str("</svg>\n");
    out
}
