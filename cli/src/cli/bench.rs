//! `flexnav bench`: in-process evaluation speed of a rule file.
//!
//! Inputs are drawn uniformly from each input's range by a fixed-seed
//! generator, so runs are comparable; the figure is the median over repeats.
//! With `--batch N` the same vectors also go through `eval_batch`, N rows
//! per call, and the last line is that figure (ns per row).

use super::experiments::Progress;
use super::{load, CliError};
use flexnav_engine::{BatchScratch, Scratch, Table};
use std::hint::black_box;
use std::path::Path;
use std::time::Instant;

const REPEATS: usize = 7;
const VECTORS: usize = 1024;

pub fn run(file: &Path, evals: usize, batch: Option<usize>) -> Result<u8, CliError> {
    if evals == 0 {
        return Err(CliError::Usage("error: --evals must be at least 1".into()));
    }
    let table = load(file)?;
    let vectors = input_vectors(&table);
    // One tick per timed repeat, drawn between repeats (outside the timing),
    // on a terminal only: large --evals take a while.
    let mut progress = Progress::new(REPEATS * if batch.is_some() { 2 } else { 1 });
    scalar(file, &table, &vectors, evals, &mut progress)?;
    if let Some(rows) = batch {
        batched(
            file,
            &table,
            &vectors,
            (evals, rows.clamp(1, VECTORS)),
            &mut progress,
        )?;
    }
    progress.finish();
    Ok(0)
}

fn scalar(
    file: &Path,
    table: &Table,
    vectors: &[f64],
    evals: usize,
    progress: &mut Progress,
) -> Result<(), CliError> {
    let n_in = table.signature().inputs.len();
    let mut outputs = vec![0.0; table.signature().outputs.len()];
    let mut scratch = Scratch::new(table);
    let mut per_eval_ns = Vec::with_capacity(REPEATS);
    for _ in 0..REPEATS {
        let start = Instant::now();
        for k in 0..evals {
            let v = &vectors[(k % VECTORS) * n_in..(k % VECTORS + 1) * n_in];
            table
                .eval(black_box(v), &mut outputs, &mut scratch)
                .map_err(|e| CliError::Usage(format!("error: {e}")))?;
            black_box(&outputs);
        }
        per_eval_ns.push(start.elapsed().as_nanos() as f64 / evals as f64);
        progress.tick("scalar");
    }
    report(file, "", &mut per_eval_ns, evals);
    Ok(())
}

/// `eval_batch` over `rows` of the vectors at a time, cycling through them.
fn batched(
    file: &Path,
    table: &Table,
    vectors: &[f64],
    (evals, rows): (usize, usize),
    progress: &mut Progress,
) -> Result<(), CliError> {
    let (n_in, n_out) = (
        table.signature().inputs.len(),
        table.signature().outputs.len(),
    );
    let calls = evals.div_ceil(rows);
    let mut outputs = vec![0.0; rows * n_out];
    let mut scratch = BatchScratch::new(table);
    let mut per_eval_ns = Vec::with_capacity(REPEATS);
    for _ in 0..REPEATS {
        let start = Instant::now();
        for k in 0..calls {
            let first = (k * rows) % (VECTORS - rows + 1);
            let v = &vectors[first * n_in..(first + rows) * n_in];
            table
                .eval_batch(black_box(v), &mut outputs, &mut scratch)
                .map_err(|e| CliError::Usage(format!("error: {e}")))?;
            black_box(&outputs);
        }
        per_eval_ns.push(start.elapsed().as_nanos() as f64 / (calls * rows) as f64);
        progress.tick("batch");
    }
    let how = format!(" in batches of {rows}");
    report(file, &how, &mut per_eval_ns, calls * rows);
    Ok(())
}

fn report(file: &Path, how: &str, per_eval_ns: &mut [f64], evals: usize) {
    per_eval_ns.sort_by(f64::total_cmp);
    let median = per_eval_ns[REPEATS / 2];
    outln!(
        "{}: {median:.1} ns per evaluation{how} (median of {REPEATS} runs of {evals}; min {:.1}, max {:.1})",
        file.display(),
        per_eval_ns[0],
        per_eval_ns[REPEATS - 1]
    );
}

/// `VECTORS` input vectors spread over the ranges (xorshift, fixed seed).
fn input_vectors(table: &Table) -> Vec<f64> {
    let mut state: u64 = 0x9E37_79B9_7F4A_7C15;
    let mut next = || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state >> 11) as f64 / (1u64 << 53) as f64
    };
    let ports = &table.signature().inputs;
    (0..VECTORS)
        .flat_map(|_| ports.iter().map(|p| p.at(next())).collect::<Vec<_>>())
        .collect()
}
