//! Comparing a model's outputs with a table that fuzzylite computed (FLD:
//! a header of input then output names, then one space-separated row per
//! evaluation). Rows are evaluated in order on one state, as fuzzylite ran
//! them, so `hold` outputs see the row before (`eval_batch` keeps that
//! order, and batches the rows of tables that carry no state).

use crate::error::ConformanceError;
use flexnav_engine::load::{FisReading, Format};
use flexnav_engine::{same_bits, BatchScratch, Scratch, Table};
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
    /// The first row where the scalar evaluator's outputs differ in any bit
    /// from the batch evaluator's (which the comparison uses), described:
    /// the two must agree to the bit on every row.
    pub paths_differ: Option<String>,
}

impl Report {
    /// Every row matched fuzzylite's, and both evaluators agree.
    pub fn passed(&self) -> bool {
        self.matched == self.rows && self.paths_differ.is_none()
    }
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
    let fld = std::fs::read_to_string(&path).map_err(|error| ConformanceError::Io {
        path: path.clone(),
        error,
    })?;
    compare(&table, &fld, &path)
}

/// Compares a table with FLD text read from `path` (which errors name).
pub fn compare(table: &Table, fld: &str, path: &Path) -> Result<Report, ConformanceError> {
    let mut lines = fld
        .lines()
        .enumerate()
        .map(|(n, line)| (n + 1, line))
        .filter(|(_, l)| !l.trim().is_empty());
    let header: Vec<&str> = lines
        .next()
        .ok_or(ConformanceError::Empty)?
        .1
        .split_whitespace()
        .collect();
    let binding = Binding::new(table, &header)?;
    let rows: Vec<Vec<f64>> = lines
        .map(|(n, line)| row_cells(line, n, &header, path))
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
        paths_differ: scalar_difference(table, &inputs, &all_outputs, &header, &binding),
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

/// The same rows through the scalar evaluator, in order on one scratch as
/// the batch ran them: the first row whose outputs differ from `batch`'s
/// in any bit (a NaN equals any NaN), described.
fn scalar_difference(
    table: &Table,
    inputs: &[f64],
    batch: &[f64],
    header: &[&str],
    binding: &Binding,
) -> Option<String> {
    let (n_in, n_out) = (
        table.signature().inputs.len(),
        table.signature().outputs.len(),
    );
    let mut scratch = Scratch::new(table);
    let mut out = vec![0.0; n_out];
    let rows = batch.len().checked_div(n_out).unwrap_or(0);
    for r in 0..rows {
        let row = &inputs[r * n_in..(r + 1) * n_in];
        if let Err(e) = table.eval(row, &mut out, &mut scratch) {
            return Some(format!(
                "row {}: the scalar evaluator refused it: {e}",
                r + 1
            ));
        }
        let want = &batch[r * n_out..(r + 1) * n_out];
        for (o, (&got, &want)) in out.iter().zip(want).enumerate() {
            if !same_bits(got, want) {
                let name = binding
                    .outputs
                    .iter()
                    .find(|&&(_, output)| output == o)
                    .map_or("?", |&(col, _)| header[col]);
                return Some(format!(
                    "row {} {name}: scalar {got:e}, batch {want:e}",
                    r + 1
                ));
            }
        }
    }
    None
}

/// One row's numbers, one per header column; a cell that is not a number,
/// or a row of another width, is an error naming it (a missing cell would
/// otherwise read as NaN and match a NaN output).
fn row_cells(
    line: &str,
    line_no: usize,
    header: &[&str],
    path: &Path,
) -> Result<Vec<f64>, ConformanceError> {
    let cells: Vec<f64> = line
        .split_whitespace()
        .enumerate()
        .map(|(col, cell)| {
            cell.parse().map_err(|_| ConformanceError::BadCell {
                path: path.to_path_buf(),
                line: line_no,
                column: header.get(col).unwrap_or(&"?").to_string(),
                cell: cell.to_string(),
            })
        })
        .collect::<Result<_, _>>()?;
    if cells.len() != header.len() {
        return Err(ConformanceError::RowWidth {
            path: path.to_path_buf(),
            line: line_no,
            cells: cells.len(),
            header: header.len(),
        });
    }
    Ok(cells)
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
        let err = compare(&table(), "x y\n0.5 0.3\n\n0.5 abc\n", fld_path()).unwrap_err();
        assert!(
            matches!(&err, ConformanceError::BadCell { line: 4, column, cell, .. } if column == "y" && cell == "abc"),
            "{err:?}"
        );
        assert_eq!(
            err.to_string(),
            "t.fld:4: error: column `y`: `abc` is not a number"
        );
        // fuzzylite's own spellings of non-finite values are numbers.
        let report = compare(&table(), "x y\n0.5 nan\n", fld_path()).expect("nan is a number");
        assert_eq!(report.rows, 1);
    }

    fn fld_path() -> &'static Path {
        Path::new("t.fld")
    }

    /// A row short of a cell was read with NaN for it, and matched a NaN
    /// output (found by the bad-input campaign, F20).
    #[test]
    fn a_row_of_another_width_is_an_error_naming_its_line() {
        for (row, cells) in [("0.5", 1), ("0.5 0.3 0.1", 3)] {
            let fld_text = format!("x y\n0.5 0.3\n{row}\n");
            let err = compare(&table(), &fld_text, fld_path()).unwrap_err();
            assert_eq!(
                err.to_string(),
                format!("t.fld:3: error: {cells} cells, the header has 2")
            );
        }
    }

    #[test]
    fn the_scalar_evaluator_is_held_to_the_batch_ones_bits() {
        let table = table();
        let inputs: Vec<f64> = (0..70).map(|i| f64::from(i) / 69.0).collect();
        let mut batch = vec![0.0; inputs.len()];
        table
            .eval_batch(&inputs, &mut batch, &mut BatchScratch::new(&table))
            .expect("sized");
        let header = ["x", "y"];
        let binding = Binding::new(&table, &header).expect("binds");
        assert_eq!(
            scalar_difference(&table, &inputs, &batch, &header, &binding),
            None
        );
        // One bit off in row 41 is found, and named.
        batch[40] = f64::from_bits(batch[40].to_bits() ^ 1);
        let found = scalar_difference(&table, &inputs, &batch, &header, &binding);
        assert!(
            found
                .as_deref()
                .is_some_and(|d| d.starts_with("row 41 y: scalar")),
            "{found:?}"
        );
        // A fuzzylite table run through `compare` reports it clean.
        let fld: String = std::iter::once("x y".to_string())
            .chain(inputs.iter().zip(&batch).map(|(x, y)| format!("{x} {y}")))
            .collect::<Vec<_>>()
            .join("\n");
        let report = compare(&table, &fld, fld_path()).expect("compares");
        assert!(
            report.paths_differ.is_none() && report.rows == 70,
            "{report:?}"
        );
    }
}
