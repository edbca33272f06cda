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

    /// The picture of `d` over the pair of inputs with the largest change.
    fn picture(&self, d: &OutputDiff) -> Option<Picture> {
        let o_old = self.old.signature().output(&d.output)?;
        let o_new = self.new.signature().output(&d.output)?;
        let fixed: Vec<f64> = d.at.iter().map(|(_, v)| *v).collect();
        let n = self.ranges.len();
        let pairs = (0..n).flat_map(|a| (a + 1..n).map(move |b| (a, b)));
        let mut best: Option<(f64, Picture)> = None;
        for axes in pairs {
            let p = self.grid(axes, &fixed, (o_old.index(), o_new.index()), &d.output);
            let largest = p
                .values
                .iter()
                .map(|v| if v.is_nan() { f64::INFINITY } else { v.abs() })
                .fold(0.0, f64::max);
            if best.as_ref().is_none_or(|(b, _)| largest > *b) {
                best = Some((largest, p));
            }
        }
        best.map(|(_, p)| p)
    }

    /// new - old over inputs `axes`, the others at `fixed`; NaN where only
    /// one side is NaN. Each point starts from a fresh state, as
    /// `flexnav surface` does.
    fn grid(
        &self,
        (a, b): (usize, usize),
        fixed: &[f64],
        (o_old, o_new): (usize, usize),
        output: &str,
    ) -> Picture {
        let xs: Vec<f64> = linspace(self.ranges[a].0, self.ranges[a].1, STEPS).collect();
        let ys: Vec<f64> = linspace(self.ranges[b].0, self.ranges[b].1, STEPS).collect();
        let (mut s_old, mut s_new) = (Scratch::new(self.old), Scratch::new(self.new));
        let mut in_old = fixed.to_vec();
        let mut in_new = vec![0.0; self.new.signature().inputs.len()];
        let mut out_old = vec![0.0; self.old.signature().outputs.len()];
        let mut out_new = vec![0.0; self.new.signature().outputs.len()];
        let mut values = Vec::with_capacity(xs.len() * ys.len());
        for &y in &ys {
            for &x in &xs {
                in_old[a] = x;
                in_old[b] = y;
                for (k, &j) in self.to_new.iter().enumerate() {
                    in_new[j] = in_old[k];
                }
                s_old.reset();
                s_new.reset();
                let ok_old = self.old.eval(&in_old, &mut out_old, &mut s_old).is_ok();
                let ok_new = self.new.eval(&in_new, &mut out_new, &mut s_new).is_ok();
                values.push(match (ok_old && ok_new, out_old[o_old], out_new[o_new]) {
                    (true, u, v) if u.is_nan() && v.is_nan() => 0.0,
                    (true, u, v) => v - u,
                    (false, _, _) => f64::NAN,
                });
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
