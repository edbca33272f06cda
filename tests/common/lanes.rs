//! Rows through the scalar and the batch evaluator, for the tests that hold
//! one to the other's bits (`tests/batch.rs`, `tests/batch_edges.rs`).

use flexnav_engine::{same_bits, BatchScratch, Scratch, Table};

fn dims(table: &Table) -> (usize, usize) {
    (
        table.signature().inputs.len(),
        table.signature().outputs.len(),
    )
}

/// Every row through `eval` on one scratch, in order.
pub fn scalar(table: &Table, inputs: &[f64]) -> Vec<f64> {
    let (n_in, n_out) = dims(table);
    let mut scratch = Scratch::new(table);
    let mut out = vec![0.0; inputs.len() / n_in * n_out];
    for (row, o) in inputs.chunks(n_in).zip(out.chunks_mut(n_out)) {
        table.eval(row, o, &mut scratch).expect("eval");
    }
    out
}

/// Every row through one `eval_batch` call.
pub fn batch(table: &Table, inputs: &[f64]) -> Vec<f64> {
    let (n_in, n_out) = dims(table);
    let mut scratch = BatchScratch::new(table);
    let mut out = vec![0.0; inputs.len() / n_in * n_out];
    table
        .eval_batch(inputs, &mut out, &mut scratch)
        .expect("eval_batch");
    out
}

/// Equal to the bit (any NaN equals any NaN): each lane does the scalar
/// evaluator's arithmetic in its order, so there is no rounding to allow
/// for, and a sum taken in another order shows up here.
pub fn same(a: &[f64], b: &[f64]) -> Result<(), String> {
    if a.len() != b.len() {
        return Err(format!("{} values against {}", a.len(), b.len()));
    }
    for (i, (x, y)) in a.iter().zip(b).enumerate() {
        if !same_bits(*x, *y) {
            return Err(format!("value {i}: scalar {x:e}, batch {y:e}"));
        }
    }
    Ok(())
}

/// Every rule's degree for every row, through `eval` in order.
pub fn scalar_degrees(table: &Table, inputs: &[f64]) -> Vec<f64> {
    let n_in = table.signature().inputs.len();
    let mut scratch = Scratch::new(table);
    let mut out = vec![0.0; table.signature().outputs.len()];
    let mut degrees = Vec::new();
    for row in inputs.chunks(n_in) {
        table.eval(row, &mut out, &mut scratch).expect("eval");
        degrees.extend_from_slice(scratch.rule_degrees());
    }
    degrees
}

/// The same through `eval_batch`, as many rows per call as the scratch
/// keeps degrees for (`BatchScratch::rule_degree`).
pub fn batch_degrees(table: &Table, inputs: &[f64]) -> Vec<f64> {
    let (n_in, n_out) = dims(table);
    let mut scratch = BatchScratch::new(table);
    let chunk = scratch.rows_with_degrees();
    let mut degrees = Vec::new();
    for rows in inputs.chunks(n_in * chunk) {
        let mut out = vec![0.0; rows.len() / n_in * n_out];
        table
            .eval_batch(rows, &mut out, &mut scratch)
            .expect("eval_batch");
        for row in 0..rows.len() / n_in {
            degrees.extend(
                (0..table.rule_count()).map(|r| scratch.rule_degree(r, row).expect("kept")),
            );
        }
    }
    degrees
}

/// Draws in [0, 1) from a fixed seed (xorshift64): the rows the batch
/// tests feed, reproducible without a random-number crate.
pub fn unit_draws(seed: u64) -> impl FnMut() -> f64 {
    let mut state = seed | 1;
    move || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state >> 11) as f64 / (1u64 << 53) as f64
    }
}
