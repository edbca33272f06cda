//! The lane loops' entry point, compiled once per instruction set and
//! picked at run time: every lane loop below it is `#[inline(always)]`, so
//! each copy is built for its target's vector width.

use super::BatchScratch;
use crate::table::Table;
use multiversion::multiversion;

/// One group of rows (see [`Table::eval_group`]).
#[multiversion(targets("x86_64+avx512f+avx512vl", "x86_64+avx2+fma", "aarch64+neon"))]
pub(super) fn eval_group(
    table: &Table,
    inputs: &[f64],
    count: usize,
    outputs: &mut [f64],
    s: &mut BatchScratch,
) {
    table.eval_group(inputs, count, outputs, s);
}

/// A sampled output's defuzzification over the group (see
/// [`Table::finish_output_lanes`]), compiled and picked as [`eval_group`]
/// is. A function of its own: inlined into the group's evaluation, its
/// sample loops' sums were spilled to the stack by the register allocator
/// of one very large function.
#[multiversion(targets("x86_64+avx512f+avx512vl", "x86_64+avx2+fma", "aarch64+neon"))]
pub(super) fn finish_output(table: &Table, o: usize, s: &mut BatchScratch) {
    table.finish_output_lanes(o, s);
}
