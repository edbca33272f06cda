//! Snapshot tests of the output surfaces of every shipped ruleset.
//!
//! For each output, every pair of inputs its rules read is swept over a
//! 25 x 25 grid (range ends included) with the other inputs held at their
//! range minimum (for Table II: a robot that is not rotating and not
//! accelerating). Values are printed to about 7 significant digits of the
//! output range, so moving any breakpoint changes the snapshot.

mod common;

use flexnav_engine::{surface, InputId, OutputId, SurfaceSpec, Table};
use std::fmt::Write;

const STEPS: usize = 25;

fn render_surfaces(table: &Table) -> String {
    let sig = table.signature();
    let mut out = String::new();
    for (o, port) in sig.output_ids().zip(&sig.outputs) {
        let read = table.inputs_read_by(o);
        let decimals = (6 - (port.max - port.min).log10().floor() as i32).max(0) as usize;
        if read.len() < 2 {
            // One input (or only chained outputs): a curve over each input instead.
            let along = if read.is_empty() {
                sig.input_ids().collect()
            } else {
                read.clone()
            };
            for x in along {
                out.push_str(&render_curve(table, o, x, decimals));
            }
            continue;
        }
        for (a, &x) in read.iter().enumerate() {
            for &y in &read[a + 1..] {
                let fixed: Vec<f64> = sig.inputs.iter().map(|p| p.min).collect();
                let spec = SurfaceSpec {
                    x,
                    y,
                    output: o,
                    steps: STEPS,
                    fixed: fixed.clone(),
                };
                let s = surface(table, &spec).expect("surface");
                let others: Vec<String> = sig
                    .input_ids()
                    .zip(&sig.inputs)
                    .filter(|(i, _)| *i != x && *i != y)
                    .map(|(_, p)| format!("{}={}", p.name, p.min))
                    .collect();
                let _ = writeln!(
                    out,
                    "## {} over {} (columns, {}..{}) x {} (rows, {}..{}); {}",
                    port.name,
                    sig.input_port(x).name,
                    s.xs[0],
                    s.xs[STEPS - 1],
                    sig.input_port(y).name,
                    s.ys[0],
                    s.ys[STEPS - 1],
                    if others.is_empty() {
                        "no other inputs".to_string()
                    } else {
                        others.join(", ")
                    }
                );
                for (j, row) in s.values.chunks(STEPS).enumerate() {
                    let cells: Vec<String> =
                        row.iter().map(|v| format!("{v:.decimals$}")).collect();
                    let _ = writeln!(out, "{:>10.4} | {}", s.ys[j], cells.join(" "));
                }
                out.push('\n');
            }
        }
    }
    out
}

/// One output along one input (others at their minimum), 101 points.
fn render_curve(table: &Table, output: OutputId, x: InputId, decimals: usize) -> String {
    let sig = table.signature();
    let mut inputs: Vec<f64> = sig.inputs.iter().map(|p| p.min).collect();
    let mut outputs = vec![0.0; sig.outputs.len()];
    let (lo, hi) = (sig.input_port(x).min, sig.input_port(x).max);
    let mut out = format!(
        "## {} along {} ({lo}..{hi}), others at their minimum\n",
        sig.output_port(output).name,
        sig.input_port(x).name
    );
    for i in 0..=100 {
        inputs[x.index()] = lo + (hi - lo) * i as f64 / 100.0;
        let mut scratch = flexnav_engine::Scratch::new(table);
        table
            .eval(&inputs, &mut outputs, &mut scratch)
            .expect("eval");
        let _ = writeln!(
            out,
            "{:>10.4} | {:.decimals$}",
            inputs[x.index()],
            outputs[output.index()]
        );
    }
    out.push('\n');
    out
}

#[test]
fn shipped_ruleset_surfaces() {
    insta::glob!("../rulesets", "**/*.fuzz", |path| {
        let table = common::compile_path(path);
        insta::assert_snapshot!(render_surfaces(&table));
    });
}
