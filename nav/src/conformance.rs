//! Comparing a model's outputs with a table that fuzzylite computed (FLD:
//! a header of input then output names, then one space-separated row per
//! evaluation). Rows are evaluated in order on one state, as fuzzylite ran
//! them, so `hold` outputs see the row before (`eval_batch` keeps that
//! order, and batches the rows of tables that carry no state).

use crate::error::ConformanceError;
use flexnav_engine::load::{FisReading, Format};
use flexnav_engine::{BatchScratch, Table};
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
/// A `.fis` model is read as fuzzylite reads it, since FLD tables are
/// fuzzylite's.
pub fn check_model(model: &Path) -> Result<Report, ConformanceError> {
    check_model_as(model, FisReading::Fuzzylite)
}

/// [`check_model`], a `.fis` model read in `reading`.
pub fn check_model_as(model: &Path, reading: FisReading) -> Result<Report, ConformanceError> {
    let format = Format::of(model).with_fis_reading(reading);
    let table = flexnav_engine::load::load_as(model, format)?.table;
    let path = model.with_extension("fld");
    let fld =
        std::fs::read_to_string(&path).map_err(|error| ConformanceError::Io { path, error })?;
    compare(&table, &fld)
}

/// Compares a table with FLD text.
pub fn compare(table: &Table, fld: &str) -> Result<Report, ConformanceError> {
    let mut lines = fld.lines().filter(|l| !l.trim().is_empty());
    let header: Vec<&str> = lines
        .next()
        .ok_or(ConformanceError::Empty)?
        .split_whitespace()
        .collect();
    let binding = Binding::new(table, &header)?;
    let rows: Vec<Vec<f64>> = lines
        .enumerate()
        .map(|(n, line)| row_cells(line, n + 2, &header))
        .collect::<Result<_, _>>()?;
    let (n_in, n_out) = (
        table.signature().inputs.len(),
        table.signature().outputs.len(),
    );
    let mut inputs = vec![0.0; rows.len() * n_in];
    for (cells, row) in rows.iter().zip(inputs.chunks_mut(n_in.max(1))) {
        for &(col, input) in &binding.inputs {
            row[input] = cells.get(col).copied().unwrap_or(f64::NAN);
        }
    }
    let mut all_outputs = vec![0.0; rows.len() * n_out];
    table.eval_batch(&inputs, &mut all_outputs, &mut BatchScratch::new(table))?;
    let mut report = Report {
        rows: 0,
        matched: 0,
        largest_error: 0.0,
        first_mismatch: None,
    };
    for (n, cells) in rows.iter().enumerate() {
        let outputs = &all_outputs[n * n_out..(n + 1) * n_out];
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

/// One row's numbers; a cell that is not one is an error naming it (it
/// would otherwise read as NaN and match a NaN output).
fn row_cells(line: &str, line_no: usize, header: &[&str]) -> Result<Vec<f64>, ConformanceError> {
    line.split_whitespace()
        .enumerate()
        .map(|(col, cell)| {
            cell.parse().map_err(|_| ConformanceError::BadCell {
                line: line_no,
                column: header.get(col).unwrap_or(&"?").to_string(),
                cell: cell.to_string(),
            })
        })
        .collect()
}

/// Which FLD column feeds which input, and which holds which output.
struct Binding {
    inputs: Vec<(usize, usize)>,
    outputs: Vec<(usize, usize)>,
}

impl Binding {
    fn new(table: &Table, header: &[&str]) -> Result<Binding, ConformanceError> {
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
                    return Err(ConformanceError::UnknownColumn {
                        name: name.to_string(),
                    })
                }
            }
        }
        if b.inputs.len() != sig.inputs.len() {
            return Err(ConformanceError::MissingInputs);
        }
        Ok(b)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn table() -> Table {
        flexnav_engine::compile_source(
            "system s\ninput x [0, 1]\n  LOW = ramp(1, 0)\noutput y [0, 1]\n  A = triangle(0, 0, 1)\n  defuzzify centroid\nrules (aggregation: max)\n  if x is LOW then y is A\n",
        )
        .expect("compiles")
        .table
    }

    #[test]
    fn a_cell_that_is_not_a_number_is_an_error_naming_it_not_a_nan() {
        let err = compare(&table(), "x y\n0.5 0.3\n0.5 abc\n").unwrap_err();
        assert!(
            matches!(&err, ConformanceError::BadCell { line: 3, column, cell } if column == "y" && cell == "abc"),
            "{err:?}"
        );
        // fuzzylite's own spellings of non-finite values are numbers.
        let report = compare(&table(), "x y\n0.5 nan\n").expect("nan is a number");
        assert_eq!(report.rows, 1);
    }
}
