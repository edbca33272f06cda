//! `flexnav eval FILE --grid N [-o OUT.fld]`: fuzzylite's FLD table over the
//! grid fuzzylite's conformance tables use, so this engine can be diffed
//! against fuzzylite directly.

use super::CliError;
use flexnav_engine::load::FisReading;
use flexnav_engine::{Scratch, Table};
use std::io::Write;
use std::path::Path;

/// Decimals per value, as in the shared FLL suite's tables.
const DECIMALS: usize = 9;

pub fn run(
    file: &Path,
    points: usize,
    output: Option<&Path>,
    reading: FisReading,
) -> Result<u8, CliError> {
    let loaded = super::builtin::load_rules_as(file, reading)?;
    let table = &loaded.table;
    let inputs = table.signature().inputs.len();
    if inputs == 0 {
        return Err(CliError::Invalid(format!(
            "{}: error: the model has no inputs to make a grid of",
            file.display()
        )));
    }
    let per = per_input(points, inputs).ok_or_else(|| too_few(points, inputs))?;
    let sink: Box<dyn Write> =
        match output {
            Some(p) => Box::new(std::fs::File::create(p).map_err(|e| {
                CliError::Usage(format!("{}: error: cannot write: {e}", p.display()))
            })?),
            None => Box::new(std::io::stdout().lock()),
        };
    let name = output.map_or("<stdout>".to_string(), |p| p.display().to_string());
    let mut out = std::io::BufWriter::new(sink);
    write_table(table, per, &mut out)
        .and_then(|()| out.flush())
        .map_err(|e| super::write_error(&name, e))?;
    Ok(0)
}

/// floor(points^(1/inputs)) values per input, computed in integers so
/// that 1024 over 2 inputs is exactly 32; `None` below two (a grid needs
/// both range ends of every input: `--grid 0` wrote 2^inputs points, more
/// than it asked for, as if it were 16).
pub(crate) fn per_input(points: usize, inputs: usize) -> Option<usize> {
    let fits = |p: usize| {
        (0..inputs)
            .try_fold(1usize, |acc, _| acc.checked_mul(p))
            .is_some_and(|n| n <= points)
    };
    let mut p = (points as f64).powf(1.0 / inputs as f64).floor() as usize;
    while p > 1 && !fits(p) {
        p -= 1;
    }
    while p.checked_add(1).is_some_and(fits) {
        p += 1;
    }
    (p >= 2).then_some(p)
}

/// What `--grid` must be for `inputs` inputs.
fn too_few(points: usize, inputs: usize) -> CliError {
    let least = 1usize
        .checked_shl(inputs as u32)
        .map_or("2^inputs".to_string(), |n| n.to_string());
    CliError::Usage(format!(
        "error: --grid {points} gives fewer than 2 values per input over {inputs} input(s): N must be at least {least} (2^{inputs}), for floor(N^(1/{inputs})) values per input, both range ends included"
    ))
}

/// The header, then one row per grid point in row-major order (the last
/// input varying fastest), evaluated in order on one state as fuzzylite does.
fn write_table(table: &Table, per: usize, out: &mut impl Write) -> std::io::Result<()> {
    let sig = table.signature();
    let names: Vec<&str> = sig
        .inputs
        .iter()
        .chain(&sig.outputs)
        .map(|p| p.name.as_str())
        .collect();
    writeln!(out, "{}", names.join(" "))?;
    let mut scratch = Scratch::new(table);
    let mut inputs = vec![0.0; sig.inputs.len()];
    let mut outputs = vec![0.0; sig.outputs.len()];
    let mut index = vec![0usize; sig.inputs.len()];
    let rows = per.pow(sig.inputs.len() as u32);
    for _ in 0..rows {
        for ((x, port), &i) in inputs.iter_mut().zip(&sig.inputs).zip(&index) {
            *x = port.at(i as f64 / (per - 1) as f64);
        }
        table
            .eval(&inputs, &mut outputs, &mut scratch)
            .map_err(|e| std::io::Error::other(e.to_string()))?;
        let cells: Vec<String> = inputs.iter().chain(&outputs).map(|v| cell(*v)).collect();
        writeln!(out, "{}", cells.join(" "))?;
        for i in index.iter_mut().rev() {
            *i += 1;
            if *i < per {
                break;
            }
            *i = 0;
        }
    }
    Ok(())
}

fn cell(v: f64) -> String {
    if v.is_nan() {
        "nan".to_string()
    } else {
        format!("{v:.DECIMALS$}")
    }
}

#[cfg(test)]
mod tests {
    use super::per_input;

    #[test]
    fn points_per_input_is_the_integer_root() {
        assert_eq!(per_input(1024, 1), Some(1024));
        assert_eq!(per_input(1024, 2), Some(32));
        assert_eq!(per_input(1024, 3), Some(10));
        assert_eq!(per_input(1000, 3), Some(10));
        assert_eq!(per_input(999, 3), Some(9));
        assert_eq!(per_input(4, 2), Some(2));
    }

    #[test]
    fn fewer_than_two_values_per_input_is_no_grid() {
        assert_eq!(per_input(3, 2), None);
        assert_eq!(per_input(1, 1), None);
        assert_eq!(per_input(0, 1), None);
        assert_eq!(per_input(15, 4), None);
        assert_eq!(per_input(16, 4), Some(2));
        assert_eq!(per_input(usize::MAX, 1), Some(usize::MAX));
    }
}
