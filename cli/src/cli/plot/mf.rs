//! `flexnav plot mf`: each variable's terms over its range (MATLAB's
//! plotmf), one panel per variable, one coloured line per term.

use super::{colour, err, label, linspace, render, simplify, span, Area};
use crate::cli::{load, CliError};
use flexnav_engine::view::TermForm;
use flexnav_engine::{Port, Table};
use plotters::prelude::*;
use std::path::Path;

/// Samples per term curve: enough for a kink to look like one.
const CURVE_POINTS: usize = 301;
const PANEL: (u32, u32) = (520, 280);

/// One panel's content: the variable and its terms as curves or stems.
struct Panel<'a> {
    kind: &'static str,
    port: &'a Port,
    terms: Vec<(String, Form)>,
}

enum Form {
    Curve(Vec<(f64, f64)>),
    Stem(f64),
    /// A Takagi-Sugeno linear term, named in the legend only.
    Linear,
}

/// The SVG of `file`'s variables (or of `var` alone).
pub fn draw(file: &Path, var: Option<&str>) -> Result<String, CliError> {
    let table = load(file)?;
    let panels: Vec<Panel> = panels(&table)
        .into_iter()
        .filter(|p| var.is_none_or(|v| p.port.name == v))
        .collect();
    if panels.is_empty() {
        let names: Vec<&str> = panels_names(&table);
        return Err(CliError::Usage(format!(
            "error: unknown variable `{}`; variables are {}",
            var.unwrap_or(""),
            names.join(", ")
        )));
    }
    let cols = panels.len().min(2);
    let rows = panels.len().div_ceil(cols);
    let size = (PANEL.0 * cols as u32, PANEL.1 * rows as u32);
    render(size, |root| {
        let areas = root.split_evenly((rows, cols));
        for (panel, area) in panels.iter().zip(&areas) {
            draw_panel(area, panel)?;
        }
        Ok(())
    })
}

fn panels_names(table: &Table) -> Vec<&str> {
    let sig = table.signature();
    sig.inputs
        .iter()
        .chain(&sig.outputs)
        .map(|p| p.name.as_str())
        .collect()
}

fn panels(table: &Table) -> Vec<Panel<'_>> {
    let sig = table.signature();
    let inputs = sig.input_ids().map(|i| {
        let port = sig.input_port(i);
        let terms = table
            .input_terms(i)
            .into_iter()
            .enumerate()
            .map(|(t, name)| {
                let curve = simplify(
                    linspace(port.min, port.max, CURVE_POINTS)
                        .map(|x| (x, table.input_membership(i, t, x))),
                );
                (name.to_string(), Form::Curve(curve))
            })
            .collect();
        Panel {
            kind: "input",
            port,
            terms,
        }
    });
    let outputs = sig.output_ids().map(|o| {
        let port = sig.output_port(o);
        let terms = table
            .output_terms(o)
            .iter()
            .enumerate()
            .map(|(t, name)| {
                let form = match table.output_term_form(o, t) {
                    TermForm::Constant(v) => Form::Stem(v),
                    TermForm::Linear => Form::Linear,
                    TermForm::Curve => Form::Curve(simplify(
                        linspace(port.min, port.max, CURVE_POINTS)
                            .map(|y| (y, table.output_membership(o, t, y))),
                    )),
                };
                (name.clone(), form)
            })
            .collect();
        Panel {
            kind: "output",
            port,
            terms,
        }
    });
    inputs.chain(outputs).collect()
}

fn draw_panel(area: &Area, panel: &Panel) -> Result<(), String> {
    let port = panel.port;
    let top = panel
        .terms
        .iter()
        .filter_map(|(_, f)| match f {
            Form::Curve(c) => c
                .iter()
                .map(|p| p.1)
                .filter(|v| v.is_finite())
                .reduce(f64::max),
            _ => None,
        })
        .fold(1.0, f64::max);
    let mut chart = ChartBuilder::on(area)
        .caption(format!("{} {}", panel.kind, port.name), ("sans-serif", 15))
        .margin(10)
        .x_label_area_size(36)
        .y_label_area_size(44)
        .build_cartesian_2d(span(port.min, port.max), 0.0..top * 1.05)
        .map_err(err)?;
    chart
        .configure_mesh()
        .x_desc(label(&port.name, port.unit.as_deref()))
        .y_desc("membership")
        .max_light_lines(0)
        .label_style(("sans-serif", 11))
        .draw()
        .map_err(err)?;
    for (k, (name, form)) in panel.terms.iter().enumerate() {
        let style = colour(k).stroke_width(2);
        let drawn = match form {
            Form::Curve(c) => {
                let finite = c.iter().copied().filter(|p| p.1.is_finite());
                chart.draw_series(LineSeries::new(finite, style))
            }
            Form::Stem(v) => chart.draw_series(std::iter::once(PathElement::new(
                vec![(*v, 0.0), (*v, 1.0)],
                style,
            ))),
            Form::Linear => chart.draw_series(std::iter::empty::<PathElement<(f64, f64)>>()),
        }
        .map_err(err)?;
        let text = match form {
            Form::Linear => format!("{name} (linear in the inputs)"),
            _ => name.clone(),
        };
        drawn
            .label(text)
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], style));
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperRight)
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .label_font(("sans-serif", 11))
        .draw()
        .map_err(err)
}
