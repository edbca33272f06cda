//! `flexnav diff --svg`: each output's difference surface (new - old) as a
//! heat map with a diverging colour bar, over the two inputs along which it
//! changes most, the other inputs held where the largest change is.

use super::heatmap::{self, Heat, Scale};
use super::{label, linspace, render, short, Area};
use crate::cli::CliError;
use flexnav_engine::diff::OutputDiff;
use flexnav_engine::{Scratch, Signature, Table};

/// Grid points per axis of a difference picture.
const STEPS: usize = 31;
const PANEL: (u32, u32) = (660, 540);

/// Both tables and how to feed them the same point.
struct Pair<'a> {
    old: &'a Table,
    new: &'a Table,
    /// For each of the old table's inputs, its slot in the new table's.
    to_new: Vec<usize>,
    /// Per input of the old table, the united range of both.
    ranges: Vec<(f64, f64)>,
}

/// One output's picture: which two inputs, over which grid, and the values.
struct Picture {
    output: String,
    axes: (usize, usize),
    xs: Vec<f64>,
    ys: Vec<f64>,
    values: Vec<f64>,
    fixed: Vec<f64>,
}

/// The SVG of every compared output's difference surface. `diffs` come from
/// [`flexnav_engine::diff::surfaces`] on the same two tables (so their
/// inputs are the same by name).
pub fn draw(old: &Table, new: &Table, diffs: &[OutputDiff]) -> Result<String, CliError> {
    let pair = Pair::new(old, new);
    if pair.ranges.len() < 2 {
        return Err(CliError::Usage(
            "error: --svg draws a surface over two inputs; these rulesets have one".into(),
        ));
    }
    let pictures: Vec<Picture> = diffs.iter().filter_map(|d| pair.picture(d)).collect();
    let size = (PANEL.0, PANEL.1 * pictures.len().max(1) as u32);
    render(size, |root| {
        let areas = root.split_evenly((pictures.len().max(1), 1));
        for (p, area) in pictures.iter().zip(&areas) {
            draw_picture(area, old.signature(), p)?;
        }
        Ok(())
    })
}

impl<'a> Pair<'a> {
    fn new(old: &'a Table, new: &'a Table) -> Pair<'a> {
        let (so, sn) = (old.signature(), new.signature());
        let to_new: Vec<usize> = so
            .inputs
            .iter()
            .map(|p| sn.input(&p.name).map_or(0, |i| i.index()))
            .collect();
        let ranges = so
            .inputs
            .iter()
            .zip(&to_new)
            .map(|(p, &j)| (p.min.min(sn.inputs[j].min), p.max.max(sn.inputs[j].max)))
            .collect();
        Pair {
            old,
            new,
            to_new,
            ranges,
        }
    }

    /// The picture of `d` over the two inputs along which the change
    /// itself varies most (the spread of new - old on a line through the
    /// point of the largest change): the inputs an edit made matter.
    fn picture(&self, d: &OutputDiff) -> Option<Picture> {
        let o_old = self.old.signature().output(&d.output)?.index();
        let o_new = self.new.signature().output(&d.output)?.index();
        let mut probe = Probe::new(self, (o_old, o_new));
        let fixed: Vec<f64> = d.at.iter().map(|(_, v)| *v).collect();
        let spread = |k: usize, probe: &mut Probe| {
            let (lo, hi) = self.ranges[k];
            let mut point = fixed.clone();
            // The line passes through the largest change itself.
            let line: Vec<f64> = linspace(lo, hi, STEPS)
                .chain(std::iter::once(fixed[k]))
                .map(|v| {
                    point[k] = v;
                    probe.at(&point)
                })
                .collect();
            if line.iter().any(|v| v.is_nan()) {
                return f64::INFINITY;
            }
            let max = line.iter().copied().fold(f64::NEG_INFINITY, f64::max);
            max - line.iter().copied().fold(f64::INFINITY, f64::min)
        };
        let spreads: Vec<f64> = (0..self.ranges.len())
            .map(|k| spread(k, &mut probe))
            .collect();
        let mut order: Vec<usize> = (0..spreads.len()).collect();
        // Stable: on a tie the input declared first wins.
        order.sort_by(|&a, &b| spreads[b].total_cmp(&spreads[a]));
        let (a, b) = (order[0].min(order[1]), order[0].max(order[1]));
        Some(self.grid((a, b), &fixed, &mut probe, &d.output))
    }

    /// new - old over inputs `axes`, the others at `fixed`.
    fn grid(
        &self,
        (a, b): (usize, usize),
        fixed: &[f64],
        probe: &mut Probe,
        output: &str,
    ) -> Picture {
        let xs: Vec<f64> = linspace(self.ranges[a].0, self.ranges[a].1, STEPS).collect();
        let ys: Vec<f64> = linspace(self.ranges[b].0, self.ranges[b].1, STEPS).collect();
        let mut point = fixed.to_vec();
        let mut values = Vec::with_capacity(xs.len() * ys.len());
        for &y in &ys {
            for &x in &xs {
                point[a] = x;
                point[b] = y;
                values.push(probe.at(&point));
            }
        }
        Picture {
            output: output.to_string(),
            axes: (a, b),
            xs,
            ys,
            values,
            fixed: fixed.to_vec(),
        }
    }
}

/// Evaluates one output of both tables at a point.
struct Probe<'p, 'a> {
    pair: &'p Pair<'a>,
    outputs: (usize, usize),
    scratch: (Scratch, Scratch),
    in_new: Vec<f64>,
    out: (Vec<f64>, Vec<f64>),
}

impl<'p, 'a> Probe<'p, 'a> {
    fn new(pair: &'p Pair<'a>, outputs: (usize, usize)) -> Self {
        let (so, sn) = (pair.old.signature(), pair.new.signature());
        Probe {
            pair,
            outputs,
            scratch: (Scratch::new(pair.old), Scratch::new(pair.new)),
            in_new: vec![0.0; sn.inputs.len()],
            out: (vec![0.0; so.outputs.len()], vec![0.0; sn.outputs.len()]),
        }
    }

    /// new - old at `point` (the old table's input order); 0 where both
    /// are NaN, NaN where one is. Each point starts from a fresh state, as
    /// `flexnav surface` does.
    fn at(&mut self, point: &[f64]) -> f64 {
        for (k, &j) in self.pair.to_new.iter().enumerate() {
            self.in_new[j] = point[k];
        }
        self.scratch.0.reset();
        self.scratch.1.reset();
        let ok_old = self
            .pair
            .old
            .eval(point, &mut self.out.0, &mut self.scratch.0)
            .is_ok();
        let ok_new = self
            .pair
            .new
            .eval(&self.in_new, &mut self.out.1, &mut self.scratch.1)
            .is_ok();
        let (u, v) = (self.out.0[self.outputs.0], self.out.1[self.outputs.1]);
        match (ok_old && ok_new, u.is_nan(), v.is_nan()) {
            (true, true, true) => 0.0,
            (true, false, false) => v - u,
            _ => f64::NAN,
        }
    }
}

fn draw_picture(area: &Area, sig: &Signature, p: &Picture) -> Result<(), String> {
    let (px, py) = (&sig.inputs[p.axes.0], &sig.inputs[p.axes.1]);
    let limit = p
        .values
        .iter()
        .filter(|v| v.is_finite())
        .fold(0.0, |m: f64, v| m.max(v.abs()));
    let held: Vec<String> = sig
        .inputs
        .iter()
        .enumerate()
        .filter(|(k, _)| *k != p.axes.0 && *k != p.axes.1)
        .map(|(k, port)| format!("{}={}", port.name, short(p.fixed[k])))
        .collect();
    let mut title = format!("{}: new - old", p.output);
    if !held.is_empty() {
        title.push_str(&format!(" at {}", held.join(", ")));
    }
    if limit == 0.0 {
        title.push_str(" (no change)");
    }
    if p.values.iter().any(|v| v.is_nan()) {
        title.push_str(" (grey: NaN on one side)");
    }
    let unit = sig
        .output(&p.output)
        .and_then(|o| sig.output_port(o).unit.clone());
    let heat = Heat {
        title,
        x_label: label(&px.name, px.unit.as_deref()),
        y_label: label(&py.name, py.unit.as_deref()),
        xs: &p.xs,
        ys: &p.ys,
        values: &p.values,
        bar_label: label(&format!("change of {}", p.output), unit.as_deref()),
        scale: Scale::Diverging { limit },
    };
    heatmap::draw(area, &heat)
}
