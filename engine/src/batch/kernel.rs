//! The lane loops' entry point.

use super::BatchScratch;
use crate::table::Table;

/// One group of rows (see [`Table::eval_group`]).
pub(super) fn eval_group(
    table: &Table,
    inputs: &[f64],
    count: usize,
    outputs: &mut [f64],
    s: &mut BatchScratch,
) {
    table.eval_group(inputs, count, outputs, s);
}
