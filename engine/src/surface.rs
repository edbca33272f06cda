//! Output surfaces: one output over a grid of two inputs, the others fixed.
//! Used by `flexnav surface` and by the snapshot tests that pin rule changes.

use crate::batch::BatchScratch;
use crate::eval::{EvalError, Scratch};
use crate::table::{InputId, OutputId, Table};

/// Which surface to compute.
#[derive(Debug, Clone, PartialEq)]
pub struct SurfaceSpec {
    /// The input varied along x.
    pub x: InputId,
    /// The input varied along y.
    pub y: InputId,
    /// The output.
    pub output: OutputId,
    /// Grid points per axis, range ends included (at least 2).
    pub steps: usize,
    /// Values of every input; those of `x` and `y` are overwritten.
    pub fixed: Vec<f64>,
}

/// A computed surface.
#[derive(Debug, Clone, PartialEq)]
pub struct Surface {
    /// x grid.
    pub xs: Vec<f64>,
    /// y grid.
    pub ys: Vec<f64>,
    /// `values[j * xs.len() + i]` is the output at `(xs[i], ys[j])`.
    pub values: Vec<f64>,
}

fn axis(min: f64, max: f64, steps: usize) -> Vec<f64> {
    let steps = steps.max(2);
    (0..steps)
        .map(|i| min + (max - min) * i as f64 / (steps - 1) as f64)
        .collect()
}

/// Evaluates `spec` on `table`. Each point starts from a fresh state, so
/// `hold` outputs do not leak between grid points.
pub fn surface(table: &Table, spec: &SurfaceSpec) -> Result<Surface, EvalError> {
    let sig = table.signature();
    let (px, py) = (sig.input_port(spec.x), sig.input_port(spec.y));
    let xs = axis(px.min, px.max, spec.steps);
    let ys = axis(py.min, py.max, spec.steps);
    let mut batch = BatchScratch::new(table);
    if !batch.in_order() {
        // No state between points: every point is as fresh as after a reset.
        let (n_in, n_out) = (sig.inputs.len(), sig.outputs.len());
        let mut rows = Vec::with_capacity(xs.len() * ys.len() * n_in);
        for &y in &ys {
            for &x in &xs {
                let start = rows.len();
                rows.extend_from_slice(&spec.fixed);
                rows[start + spec.x.index()] = x;
                rows[start + spec.y.index()] = y;
            }
        }
        let mut outputs = vec![0.0; xs.len() * ys.len() * n_out];
        table.eval_batch(&rows, &mut outputs, &mut batch)?;
        let values = outputs
            .chunks(n_out)
            .map(|o| o[spec.output.index()])
            .collect();
        return Ok(Surface { xs, ys, values });
    }
    let mut scratch = Scratch::new(table);
    let mut inputs = spec.fixed.clone();
    let mut outputs = vec![0.0; sig.outputs.len()];
    let mut values = Vec::with_capacity(xs.len() * ys.len());
    for &y in &ys {
        for &x in &xs {
            inputs[spec.x.index()] = x;
            inputs[spec.y.index()] = y;
            scratch.reset();
            table.eval(&inputs, &mut outputs, &mut scratch)?;
            values.push(outputs[spec.output.index()]);
        }
    }
    Ok(Surface { xs, ys, values })
}
