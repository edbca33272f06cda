//! `flexnav plot rules`: MATLAB's rule viewer for one input vector. One row
//! per rule, labelled by its text as written; a column per input with the
//! membership the rule reads there, the input value as a vertical line and
//! the degree marked; a column per output with the implied set (integral
//! outputs) or the rule's vote as a stem as tall as its weight (weighted
//! outputs); a last row with each output's aggregate and its value.

use super::{colour, err, label, linspace, render, short, simplify, span, Area};
use crate::cli::CliError;
use flexnav_engine::view::{Implied, Premise};
use flexnav_engine::{InputId, OutputId, Port, RuleId, Table, Trace};
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use std::path::Path;

const COLUMN_WIDTH: u32 = 180;
const ROW_HEIGHT: u32 = 84;
const HEADER_HEIGHT: u32 = 96;
/// Samples per implied set and premise curve.
const POINTS: usize = 201;

const VALUE: RGBColor = RGBColor(214, 39, 40);
const DEGREE: RGBColor = RGBColor(255, 127, 14);

/// Everything one picture shows, evaluated once.
struct Viewer<'a> {
    table: &'a Table,
    inputs: Vec<f64>,
    trace: Trace,
    implied: Vec<Implied>,
    texts: Vec<String>,
}

/// The SVG of the rule viewer of `file` at the `--set` values.
pub fn draw(file: &Path, sets: &[String]) -> Result<String, CliError> {
    let loaded = super::super::builtin::load_rules(file)?;
    let table = &loaded.table;
    let inputs = super::super::inputs::every_input(table, sets)?;
    let eval_error = |e: flexnav_engine::EvalError| CliError::Usage(format!("error: {e}"));
    let viewer = Viewer {
        table,
        trace: table.trace(&inputs).map_err(eval_error)?,
        implied: table.implied(&inputs, POINTS).map_err(eval_error)?,
        texts: rule_texts(table, &loaded.source),
        inputs,
    };
    let sig = table.signature();
    let cols = sig.inputs.len() + sig.outputs.len();
    let rows = table.rule_count() + 1;
    let size = (
        COLUMN_WIDTH * cols as u32 + 20,
        HEADER_HEIGHT + ROW_HEIGHT * rows as u32,
    );
    render(size, |root| viewer.paint(root))
}

/// Each rule's first line as written (its span may run on over a comment).
fn rule_texts(table: &Table, source: &str) -> Vec<String> {
    (0..table.rule_count())
        .map(|k| {
            let span = table.rule_span(RuleId(k as u32));
            let text = source.get(span.start..span.end).unwrap_or("");
            text.lines().next().unwrap_or("").trim().to_string()
        })
        .collect()
}

impl Viewer<'_> {
    fn paint(&self, root: &Area) -> Result<(), String> {
        let (header, body) = root.split_vertically(HEADER_HEIGHT);
        self.header(&header)?;
        let rows = body.split_evenly((self.table.rule_count() + 1, 1));
        for (k, row) in rows.iter().enumerate() {
            let (strip, cells) = row.split_vertically(16);
            let last = k == self.table.rule_count();
            let text = match self.texts.get(k) {
                Some(t) if !last => t.clone(),
                _ => "aggregate of all rules, and the defuzzified value".to_string(),
            };
            strip
                .draw_text(
                    &text,
                    &("sans-serif", 12).into_font().color(&BLACK),
                    (12, 2),
                )
                .map_err(err)?;
            self.row(&cells, k, last)?;
        }
        Ok(())
    }

    /// The title, the legend and each column's variable with its value.
    fn header(&self, area: &Area) -> Result<(), String> {
        let sig = self.table.signature();
        let title = format!("rule viewer: {}", self.table.name());
        let font = ("sans-serif", 12).into_font();
        area.draw_text(
            &title,
            &("sans-serif", 15).into_font().color(&BLACK),
            (12, 6),
        )
        .map_err(err)?;
        legend(area, 30)?;
        let names = sig.inputs.iter().zip(&self.inputs).map(|(p, v)| (p, *v));
        let outs = sig
            .outputs
            .iter()
            .zip(&self.trace.outputs)
            .map(|(p, o)| (p, o.value));
        for (c, (port, v)) in names.chain(outs).enumerate() {
            let text = format!("{} = {}", label(&port.name, port.unit.as_deref()), short(v));
            let x = 10 + COLUMN_WIDTH as i32 * c as i32 + 30;
            area.draw_text(&text, &font.color(&BLACK), (x, HEADER_HEIGHT as i32 - 18))
                .map_err(err)?;
        }
        Ok(())
    }

    fn row(&self, area: &Area, k: usize, last: bool) -> Result<(), String> {
        let sig = self.table.signature();
        let (w, _) = area.dim_in_pixel();
        let (cells, _) = area.split_horizontally(COLUMN_WIDTH * (w / COLUMN_WIDTH));
        let cols = sig.inputs.len() + sig.outputs.len();
        let cells = cells.split_evenly((1, cols));
        for (c, cell) in cells.iter().enumerate() {
            let ticks = Ticks {
                x: last,
                y: c == 0 || c == sig.inputs.len(),
            };
            match sig.input_ids().nth(c) {
                Some(i) => self.input_cell(cell, i, (!last).then_some(k), ticks)?,
                None => {
                    let o = OutputId((c - sig.inputs.len()) as u32);
                    self.output_cell(cell, o, (!last).then_some(k), ticks)?
                }
            }
        }
        Ok(())
    }

    /// Input `i` in rule `rule`'s row (`None`: the aggregate row, which
    /// shows only the value).
    fn input_cell(
        &self,
        area: &Area,
        i: InputId,
        rule: Option<usize>,
        ticks: Ticks,
    ) -> Result<(), String> {
        let port = self.table.signature().input_port(i);
        let mut chart = cell_chart(area, port, ticks)?;
        let x = self.inputs[i.index()];
        let premises: Vec<&Premise> = rule
            .map(|r| self.table.rule_premises(RuleId(r as u32)))
            .unwrap_or(&[])
            .iter()
            .filter(|p| p.input == i)
            .collect();
        for p in premises {
            let curve = simplify(
                linspace(port.min, port.max, POINTS)
                    .map(|v| (v, p.degree(self.table, v)))
                    .filter(|q| q.1.is_finite()),
            );
            let fill = colour(0).mix(0.25);
            chart
                .draw_series(AreaSeries::new(curve, 0.0, fill).border_style(colour(0)))
                .map_err(err)?;
            mark_degree(&mut chart, port, x, p.degree(self.table, x))?;
        }
        value_line(&mut chart, port, x)
    }

    /// Output `o` in rule `rule`'s row, or its aggregate (`None`).
    fn output_cell(
        &self,
        area: &Area,
        o: OutputId,
        rule: Option<usize>,
        ticks: Ticks,
    ) -> Result<(), String> {
        let port = self.table.signature().output_port(o);
        let mut chart = cell_chart(area, port, ticks)?;
        let mine = self
            .implied
            .iter()
            .filter(|c| c.output == o && rule.is_none_or(|r| c.rule.0 as usize == r));
        let out = &self.trace.outputs[o.index()];
        if !self.table.is_integral(o) {
            for c in mine {
                stem(&mut chart, port, c.value, c.degree)?;
            }
        } else if rule.is_some() {
            for c in mine {
                let outline = simplify(
                    linspace(port.min, port.max, POINTS)
                        .map(|y| (y, self.table.output_membership(o, c.term, y))),
                );
                let grey = BLACK.mix(0.3);
                chart
                    .draw_series(LineSeries::new(outline, grey))
                    .map_err(err)?;
                let set = simplify(c.set.iter().copied().filter(|q| q.1.is_finite()));
                let series = AreaSeries::new(set, 0.0, colour(2).mix(0.35)).border_style(colour(2));
                chart.draw_series(series).map_err(err)?;
            }
        } else {
            let set = simplify(out.set.iter().copied().filter(|q| q.1.is_finite()));
            let series = AreaSeries::new(set, 0.0, colour(2).mix(0.35)).border_style(colour(2));
            chart.draw_series(series).map_err(err)?;
        }
        match rule {
            None => value_line(&mut chart, port, out.value),
            Some(_) => Ok(()),
        }
    }
}

/// Which tick labels a cell shows (the grid would be unreadable with all).
#[derive(Debug, Clone, Copy)]
struct Ticks {
    x: bool,
    y: bool,
}

type Cell<'a, 'b> = ChartContext<'a, SVGBackend<'b>, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

fn cell_chart<'a, 'b>(
    area: &'a Area<'b>,
    port: &Port,
    ticks: Ticks,
) -> Result<Cell<'a, 'b>, String> {
    let mut chart = ChartBuilder::on(area)
        .margin(3)
        .x_label_area_size(if ticks.x { 28 } else { 6 })
        .y_label_area_size(if ticks.y { 28 } else { 6 })
        .build_cartesian_2d(span(port.min, port.max), 0.0..1.08)
        .map_err(err)?;
    let mut mesh = chart.configure_mesh();
    mesh.disable_mesh()
        .x_labels(3)
        .y_labels(2)
        .label_style(("sans-serif", 9));
    // Inner cells keep their axes but no tick labels: the bottom row
    // and the first input and output columns carry them.
    if !ticks.x {
        mesh.x_labels(0);
    }
    if !ticks.y {
        mesh.y_labels(0);
    }
    mesh.draw().map_err(err)?;
    Ok(chart)
}

/// `v` moved into the range, for drawing (the header shows the true value).
fn inside(port: &Port, v: f64) -> f64 {
    let r = span(port.min, port.max);
    v.clamp(r.start, r.end)
}

/// The input or defuzzified value as a red vertical line.
fn value_line(chart: &mut Cell, port: &Port, v: f64) -> Result<(), String> {
    if !v.is_finite() {
        return Ok(());
    }
    let x = inside(port, v);
    let line = PathElement::new(vec![(x, 0.0), (x, 1.08)], VALUE.stroke_width(2));
    chart.draw_series(std::iter::once(line)).map_err(err)?;
    Ok(())
}

/// The degree a premise has at the input value: a dot and its number.
fn mark_degree(chart: &mut Cell, port: &Port, x: f64, degree: f64) -> Result<(), String> {
    if !degree.is_finite() {
        return Ok(());
    }
    let x = inside(port, x);
    let dot = Circle::new((x, degree), 4, DEGREE.filled());
    let text = Text::new(
        format!("{:.2}", degree),
        (port.min + 0.55 * (port.max - port.min), 1.05),
        ("sans-serif", 10).into_font().color(&DEGREE),
    );
    chart.draw_series(std::iter::once(dot)).map_err(err)?;
    chart.draw_series(std::iter::once(text)).map_err(err)?;
    Ok(())
}

/// A weighted conclusion: a stem at its value, as tall as its weight.
fn stem(chart: &mut Cell, port: &Port, value: f64, weight: f64) -> Result<(), String> {
    if !value.is_finite() || !weight.is_finite() {
        return Ok(());
    }
    let x = inside(port, value);
    let line = PathElement::new(vec![(x, 0.0), (x, weight)], colour(2).stroke_width(2));
    let top = Circle::new((x, weight), 3, colour(2).filled());
    chart.draw_series(std::iter::once(line)).map_err(err)?;
    chart.draw_series(std::iter::once(top)).map_err(err)?;
    Ok(())
}

/// What the marks mean, drawn as swatches with text.
fn legend(area: &Area, y: i32) -> Result<(), String> {
    let font = ("sans-serif", 11).into_font();
    let items: [(RGBColor, &str); 4] = [
        (colour(0), "membership of the term the rule reads"),
        (DEGREE, "its degree at the input value"),
        (
            colour(2),
            "implied output set / weighted vote (stem: value, height: weight)",
        ),
        (VALUE, "input value; last row: defuzzified value"),
    ];
    for (k, (c, text)) in items.iter().enumerate() {
        let (x, y) = (12 + 420 * (k as i32 % 2), y + 18 * (k as i32 / 2));
        area.draw(&Rectangle::new([(x, y), (x + 14, y + 10)], c.filled()))
            .map_err(err)?;
        area.draw_text(text, &font.color(&BLACK), (x + 20, y))
            .map_err(err)?;
    }
    Ok(())
}
