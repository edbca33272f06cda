//! `flexnav conformance DIR`: every X.fll evaluated on its X.fld inputs, rows
//! in order with one state (as fuzzylite ran them), every output compared.

use super::CliError;
use flexnav_engine::{Scratch, Table};
use std::path::{Path, PathBuf};

/// Relative tolerance: |got - expected| <= TOLERANCE * max(1, |expected|).
const TOLERANCE: f64 = 1e-6;

pub fn run(dir: &Path) -> Result<u8, CliError> {
    let mut models = Vec::new();
    collect(dir, &mut models)
        .map_err(|e| CliError::Usage(format!("{}: error: {e}", dir.display())))?;
    models.sort();
    if models.is_empty() {
        return Err(CliError::Usage(format!(
            "{}: error: no .fll files with a .fld beside them",
            dir.display()
        )));
    }
    let mut passed = 0;
    for fll in &models {
        let name = fll.strip_prefix(dir).unwrap_or(fll).with_extension("");
        match check_engine(fll) {
            Ok(r) => {
                let ok = r.matched == r.rows;
                passed += usize::from(ok);
                println!(
                    "{} {}: {}/{} rows match, largest error {:.3e}{}",
                    if ok { "ok  " } else { "FAIL" },
                    name.display(),
                    r.matched,
                    r.rows,
                    r.largest_error,
                    r.first_mismatch
                        .map(|m| format!("; first mismatch: {m}"))
                        .unwrap_or_default()
                );
            }
            Err(e) => println!(
                "FAIL {}: {}",
                name.display(),
                e.lines().next().unwrap_or("")
            ),
        }
    }
    println!("{passed}/{} engines match", models.len());
    Ok(if passed == models.len() { 0 } else { 1 })
}

fn collect(dir: &Path, out: &mut Vec<PathBuf>) -> std::io::Result<()> {
    for entry in std::fs::read_dir(dir)? {
        let path = entry?.path();
        if path.is_dir() {
            collect(&path, out)?;
        } else if path.extension().is_some_and(|e| e == "fll")
            && path.with_extension("fld").exists()
        {
            out.push(path);
        }
    }
    Ok(())
}

struct Report {
    rows: usize,
    matched: usize,
    largest_error: f64,
    first_mismatch: Option<String>,
}

fn check_engine(fll: &Path) -> Result<Report, String> {
    let table = flexnav_nav::rulefile::load(fll)
        .map_err(|e| e.to_string())?
        .table;
    let fld_path = fll.with_extension("fld");
    let fld =
        std::fs::read_to_string(&fld_path).map_err(|e| format!("{}: {e}", fld_path.display()))?;
    let mut lines = fld.lines().filter(|l| !l.trim().is_empty());
    let header: Vec<&str> = lines
        .next()
        .ok_or("empty .fld")?
        .split_whitespace()
        .collect();
    let binding = Binding::new(&table, &header)?;
    let mut scratch = Scratch::new(&table);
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
                (Some(i), _) => b.inputs.push((col, i)),
                (None, Some(o)) => b.outputs.push((col, o)),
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
