//! Comparing a model's outputs with a table that fuzzylite computed (FLD:
//! a header of input then output names, then one space-separated row per
//! evaluation). Rows are evaluated in order on one state, as fuzzylite ran
//! them, so `hold` outputs see the row before.

use flexnav_engine::{Scratch, Table};
use std::path::Path;

/// Relative tolerance: |got - expected| <= TOLERANCE * max(1, |expected|).
pub const TOLERANCE: f64 = 1e-6;

/// How a model fared against its table.
#[derive(Debug, Clone, PartialEq)]
pub struct Report {
    /// Rows evaluated.
    pub rows: usize,
    /// Rows whose every output matched.
    pub matched: usize,
    /// Largest relative error among finite outputs.
    pub largest_error: f64,
    /// The first mismatch, described.
    pub first_mismatch: Option<String>,
}

/// Loads a model (any rule format) and compares it with the `.fld` beside it.
pub fn check_model(model: &Path) -> Result<Report, String> {
    let table = flexnav_engine::load::load(model)
        .map_err(|e| e.to_string())?
        .table;
    let fld_path = model.with_extension("fld");
    let fld =
        std::fs::read_to_string(&fld_path).map_err(|e| format!("{}: {e}", fld_path.display()))?;
    compare(&table, &fld)
}

/// Compares a table with FLD text.
pub fn compare(table: &Table, fld: &str) -> Result<Report, String> {
    let mut lines = fld.lines().filter(|l| !l.trim().is_empty());
    let header: Vec<&str> = lines
        .next()
        .ok_or("empty .fld")?
        .split_whitespace()
        .collect();
    let binding = Binding::new(table, &header)?;
    let mut scratch = Scratch::new(table);
    let mut inputs = vec![0.0; table.signature().inputs.len()];
    let mut outputs = vec![0.0; table.signature().outputs.len()];
    let mut report = Report {
        rows: 0,
        matched: 0,
        largest_error: 0.0,
        first_mismatch: None,
    };
    for (n, line) in lines.enumerate() {
        let cells: Vec<f64> = line
            .split_whitespace()
            .map(|c| c.parse().unwrap_or(f64::NAN))
            .collect();
        for &(col, input) in &binding.inputs {
            inputs[input] = cells.get(col).copied().unwrap_or(f64::NAN);
        }
        table
            .eval(&inputs, &mut outputs, &mut scratch)
            .map_err(|e| e.to_string())?;
        report.rows += 1;
        let mut row_ok = true;
        for &(col, output) in &binding.outputs {
            let expected = cells.get(col).copied().unwrap_or(f64::NAN);
            let got = outputs[output];
            let ok = if got == expected {
                true
            } else if expected.is_nan() || got.is_nan() || expected.is_infinite() {
                expected.is_nan() && got.is_nan()
            } else {
                let error = (got - expected).abs() / expected.abs().max(1.0);
                report.largest_error = report.largest_error.max(error);
                error <= TOLERANCE
            };
            if !ok && report.first_mismatch.is_none() {
                report.first_mismatch = Some(format!(
                    "row {} {} = {got}, expected {expected}",
                    n + 1,
                    header[col]
                ));
            }
            row_ok &= ok;
        }
        report.matched += usize::from(row_ok);
    }
    Ok(report)
}

/// Which FLD column feeds which input, and which holds which output.
struct Binding {
    inputs: Vec<(usize, usize)>,
    outputs: Vec<(usize, usize)>,
}

impl Binding {
    fn new(table: &Table, header: &[&str]) -> Result<Binding, String> {
        let sig = table.signature();
        let mut b = Binding {
            inputs: Vec::new(),
            outputs: Vec::new(),
        };
        for (col, name) in header.iter().enumerate() {
            match (sig.input(name), sig.output(name)) {
                (Some(i), _) => b.inputs.push((col, i.index())),
                (None, Some(o)) => b.outputs.push((col, o.index())),
                _ => {
                    return Err(format!(
                        "the .fld column `{name}` is neither an input nor an output"
                    ))
                }
            }
        }
        if b.inputs.len() != sig.inputs.len() {
            return Err("the .fld does not give every input".to_string());
        }
        Ok(b)
    }
}
