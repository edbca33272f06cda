//! `Table::eval_batch` gives what `Table::eval` gives, row for row, to the
//! bit (the issue asked for 1e-12 relative): for random engines drawing every shape, norm, hedge, activation
//! and defuzzifier, for every fixture and shipped ruleset, with NaN inputs,
//! values past the ranges and batches that do not fill the last lane group.

use flexnav_engine::{compile_source, BatchScratch, EvalError, Scratch, Table, LANES};
use proptest::prelude::*;

mod common;

use common::lanes::{batch, batch_degrees, same, scalar, scalar_degrees};
use common::random_engine::{engine, Reach};

/// Rows over (and past) every input's range, a few NaN, from a fixed seed.
fn rows(table: &Table, count: usize, seed: u64) -> Vec<f64> {
    let mut next = common::lanes::unit_draws(seed);
    let mut out = Vec::new();
    for _ in 0..count {
        for p in &table.signature().inputs {
            let u = next();
            out.push(if u < 0.02 {
                f64::NAN
            } else {
                p.min + (p.max - p.min) * (1.2 * next() - 0.1)
            });
        }
    }
    out
}

fn check_table(table: &Table, what: &str) {
    // 3 full lane groups and a partial one.
    let inputs = rows(table, 3 * LANES + 5, 0x5EED);
    if let Err(e) = same(&scalar(table, &inputs), &batch(table, &inputs)) {
        panic!("{what}: {e}");
    }
    if let Err(e) = same(
        &scalar_degrees(table, &inputs),
        &batch_degrees(table, &inputs),
    ) {
        panic!("{what}: rule degrees: {e}");
    }
}

#[test]
fn every_fixture_and_ruleset_evaluates_alike_in_batches() {
    let paths = common::files_under(&["tests/fixtures", "rulesets"], &["fuzz", "fll", "fcl"]);
    let mut compared = 0;
    for path in paths {
        let Ok(table) = flexnav_engine::load::load(&path).map(|l| l.table) else {
            continue; // the invalid-file fixtures
        };
        check_table(&table, &path.display().to_string());
        compared += 1;
    }
    assert!(compared >= 15, "only {compared} rule files compared");
}

/// Many overlapping terms, up to three nonzero at a sample. Ten go through
/// the batch's fused centroid (its runs of three terms take the general
/// list); twenty are more than it holds on the stack, so that output goes
/// through the sampled curve instead.
#[test]
fn an_output_with_many_active_terms_evaluates_alike_in_batches() {
    for count in [10, 20] {
        // `count` triangles of half-width `w` centred on 0, 1, ..., named `P0`...
        let triangles = |prefix: &str, w: f64| -> String {
            (0..count)
                .map(|k| {
                    format!(
                        "  {prefix}{k} = triangle({}, {k}, {})\n",
                        k as f64 - w,
                        k as f64 + w
                    )
                })
                .collect()
        };
        let mut src = format!("input a [0, {count}]\n{}", triangles("A", 2.5));
        src += &format!("\noutput y [0, {count}]\n{}", triangles("Y", 1.5));
        src += "  defuzzify centroid(midpoint, 101)\n  no rule fired => 0\n\n";
        for implication in ["min", "product"] {
            let mut file = src.clone();
            file += &format!(
                "rules (and: min, or: max, implication: {implication}, aggregation: max)\n"
            );
            for k in 0..count {
                file += &format!("  if a is A{k} then y is Y{k}\n");
            }
            let table = compile_source(&file).expect("compiles").table;
            check_table(&table, &format!("{count} terms, {implication}"));
        }
    }
}

/// A lane whose rule did not fire, in a group where others did, adds
/// nothing from the term's line: here the line's smallest membership is
/// 1e-300 of its step (a knot next to a sample), where the count of
/// samples below a zero degree rounded to one. The scalar evaluator says
/// "no rule fired" (0.25) for those rows, and so must the batch.
#[test]
fn a_lane_that_fired_nothing_beside_one_that_fired_evaluates_alike() {
    let source = "input a [0, 10]\n  HI = ramp(0, 10)\n\
        output y [-1, 1]\n  T = triangle(-1e-300, 0.5, 1)\n  \
        defuzzify centroid(endpoint, 201)\n  no rule fired => 0.25\n\
        rules (and: min, or: max, implication: min, aggregation: max)\n  \
        if a is HI then y is T\n";
    let table = compile_source(source).expect("compiles").table;
    let inputs: Vec<f64> = (0..LANES).map(|l| [0.0, 5.0][l % 2]).collect();
    let scalar = scalar(&table, &inputs);
    assert_eq!(scalar[0], 0.25);
    if let Err(e) = same(&scalar, &batch(&table, &inputs)) {
        panic!("{e}");
    }
}

/// A formula term that is infinite at one sample (`1 / |x - 5|` at 5). A
/// row in which it did not fire must not see `0 * inf`, which is NaN (and
/// is not covered up by a later term's `max`: SPIKE comes last).
#[test]
fn an_infinite_output_membership_evaluates_alike_in_batches() {
    let src = "input a [0, 10]\n  LO = ramp(10, 0)\n  HI = ramp(0, 10)\n\n\
        output y [0, 10]\n  FLAT = rectangle(0, 10)\n  SPIKE = function(1 / abs(x - 5))\n  \
        defuzzify centroid(endpoint, 101)\n  no rule fired => 0\n\n\
        rules (and: min, or: max, implication: product, aggregation: max)\n  \
        if a is HI then y is SPIKE\n  if a is LO then y is FLAT\n";
    let table = compile_source(src).expect("compiles").table;
    // Every other row at a = 0, where HI does not fire and the output is
    // FLAT's centroid; in the rows between, it fires.
    let inputs: Vec<f64> = (0..LANES)
        .map(|l| if l % 2 == 0 { 0.0 } else { 5.0 })
        .collect();
    let (scalar, batch) = (scalar(&table, &inputs), batch(&table, &inputs));
    assert!(
        scalar.iter().step_by(2).all(|y| (y - 5.0).abs() < 1e-9),
        "{scalar:?}"
    );
    same(&scalar, &batch).expect("batch equals scalar");
    check_table(&table, "1 / |x - 5|");
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]
    #[test]
    fn random_engines_evaluate_alike_in_batches(seed in prop::collection::vec(any::<u32>(), 8)) {
        let src = engine(&seed, Reach::Everything);
        let compiled = compile_source(&src);
        prop_assume!(compiled.is_ok());
        let table = compiled.unwrap().table;
        let inputs = rows(&table, 4 * LANES + 3, u64::from(seed[0]));
        let (a, b) = (scalar(&table, &inputs), batch(&table, &inputs));
        prop_assert!(same(&a, &b).is_ok(), "{}\n{src}", same(&a, &b).unwrap_err());
        let (a, b) = (scalar_degrees(&table, &inputs), batch_degrees(&table, &inputs));
        prop_assert!(same(&a, &b).is_ok(), "rule degrees: {}\n{src}", same(&a, &b).unwrap_err());
    }
}

#[test]
fn the_random_engines_mostly_compile_and_reach_the_lane_path() {
    // Guards the property test against a generator that only makes files
    // the checker refuses, or tables that all take the in-order path.
    let (mut compiled, mut lanes) = (0, 0);
    for k in 0..200u32 {
        let seed: Vec<u32> = (0..8)
            .map(|i| k.wrapping_mul(7919) ^ (i * 104729))
            .collect();
        if let Ok(c) = compile_source(&engine(&seed, Reach::Everything)) {
            compiled += 1;
            lanes += usize::from(!BatchScratch::new(&c.table).in_order());
        }
    }
    assert!(compiled >= 100, "{compiled} of 200 random engines compiled");
    assert!(lanes >= 40, "{lanes} of {compiled} took the lane path");
}

#[test]
fn hold_outputs_see_the_rows_before_them_in_a_batch() {
    let src = "input a [0, 1]\n  LO = ramp(0.5, 0)\noutput y [0, 1]\n  O = triangle(0, 0.5, 1)\n  \
               defuzzify centroid(midpoint, 100)\n  aggregation max\n  no rule fired => hold else 0.9\n\
               rules\n  if a is LO then y is O\n";
    let table = compile_source(src).expect("compiles").table;
    assert!(BatchScratch::new(&table).in_order());
    // Row 2 fires no rule: it holds row 1's value; row 0 fires none either
    // and has nothing to hold.
    let inputs = [0.9, 0.1, 0.8];
    let out = batch(&table, &inputs);
    assert_eq!(out[0], 0.9);
    assert!(out[1] != 0.9);
    assert_eq!(out[2], out[1]);
    assert_eq!(scalar(&table, &inputs), out);
}

/// A term of an input whose formula reads an output sees that output's
/// value from the row before, so the rows go in order, as under `hold`. (A
/// fuzz find, `formula` with `6+y`: the batch evaluated such rows side by
/// side, each lane without the row before it.)
#[test]
fn an_input_term_that_reads_an_output_sees_the_rows_before_it_in_a_batch() {
    let src = "input a [0, 10]\n  F = function(6 + y)\n  LO = ramp(10, 0)\n\n\
               input b [-1, 1]\n  ANY = triangle(-1, 0, 1)\n\n\
               output y [0, 1]\n  LO = triangle(0, 0, 1)\n  HI = triangle(0, 1, 1)\n  \
               defuzzify centroid(midpoint, 50)\n  aggregation max\n  no rule fired => 0\n\n\
               rules\n  if a is F and b is ANY then y is HI\n  if a is LO then y is LO\n";
    let table = compile_source(src).expect("compiles").table;
    assert!(BatchScratch::new(&table).in_order());
    let inputs = rows(&table, 3 * LANES + 5, 7);
    if let Err(e) = same(&scalar(&table, &inputs), &batch(&table, &inputs)) {
        panic!("{e}");
    }
    // A formula that reads only inputs keeps rows apart.
    let apart = compile_source(&src.replace("6 + y", "b * b"))
        .expect("compiles")
        .table;
    assert!(!BatchScratch::new(&apart).in_order());
    let inputs = rows(&apart, 3 * LANES + 5, 7);
    if let Err(e) = same(&scalar(&apart, &inputs), &batch(&apart, &inputs)) {
        panic!("{e}");
    }
}

/// A scratch made for one table and passed with another of the same sizes
/// must not carry the first one's facts over: here the second table holds
/// its output (so its rows go in order) and the first does not.
#[test]
fn a_scratch_from_a_table_of_the_same_sizes_does_not_carry_its_facts_over() {
    let src = |no_fire: &str| {
        format!(
            "input a [0, 1]\n  LO = ramp(0.5, 0)\noutput y [0, 1]\n  O = triangle(0, 0.5, 1)\n  \
             defuzzify centroid(midpoint, 100)\n  aggregation max\n  no rule fired => {no_fire}\n\
             rules\n  if a is LO then y is O\n"
        )
    };
    let plain = compile_source(&src("0.9")).expect("compiles").table;
    let holding = compile_source(&src("hold else 0.9"))
        .expect("compiles")
        .table;
    let mut scratch = BatchScratch::new(&plain);
    let inputs = [0.9, 0.1, 0.8];
    let mut out = [0.0; 3];
    holding
        .eval_batch(&inputs, &mut out, &mut scratch)
        .expect("eval_batch");
    assert_eq!(scalar(&holding, &inputs), out);
    assert!(scratch.in_order());
}

#[test]
fn rows_that_do_not_divide_evenly_are_refused() {
    let table = common::compile_text(&common::flexnav_source(), "flexnav.fuzz");
    let (n_in, n_out) = (
        table.signature().inputs.len(),
        table.signature().outputs.len(),
    );
    let mut scratch = BatchScratch::new(&table);
    let inputs = vec![0.0; 3 * n_in + 1];
    let mut out = vec![0.0; 3 * n_out];
    let err = table
        .eval_batch(&inputs, &mut out, &mut scratch)
        .unwrap_err();
    assert!(matches!(err, EvalError::Rows { .. }));
    assert_eq!(
        err.to_string(),
        format!(
            "{} input values and {} output slots are not the same number of rows of {n_in} inputs and {n_out} outputs",
            3 * n_in + 1,
            3 * n_out
        )
    );
}

/// The same for the scalar evaluator's scratch: a table that differs only
/// in its output's resolution needs a longer sampled curve.
#[test]
fn a_scalar_scratch_from_a_coarser_table_of_the_same_sizes_is_rebuilt() {
    let src = |samples: usize| {
        format!(
            "input a [0, 1]\n  LO = ramp(0.5, 0)\noutput y [0, 1]\n  O = triangle(0, 0.5, 1)\n  \
             defuzzify centroid(midpoint, {samples})\n  aggregation max\n  no rule fired => 0\n\
             rules\n  if a is LO then y is O\n"
        )
    };
    let coarse = compile_source(&src(10)).expect("compiles").table;
    let fine = compile_source(&src(1000)).expect("compiles").table;
    let mut scratch = Scratch::new(&coarse);
    let mut out = [0.0];
    fine.eval(&[0.2], &mut out, &mut scratch).expect("eval");
    assert_eq!(out.to_vec(), scalar(&fine, &[0.2]));
}

/// A table may have inputs and no outputs (a ruleset being written): a
/// batch of its rows evaluates to nothing, as each row does alone, instead
/// of tripping over a row of zero outputs (the fuzzer's find).
#[test]
fn a_table_without_outputs_evaluates_in_batches() {
    let table = common::compile_text("input a [0, 1]\n  X = triangle(0, 0.5, 1)\n", "none.fuzz");
    assert!(table.signature().outputs.is_empty());
    let inputs = rows(&table, 2 * LANES + 3, 7);
    let mut scratch = BatchScratch::new(&table);
    let mut out: Vec<f64> = Vec::new();
    table
        .eval_batch(&inputs, &mut out, &mut scratch)
        .expect("eval_batch");
    let mut one = Scratch::new(&table);
    for row in inputs.chunks(table.signature().inputs.len()) {
        table.eval(row, &mut [], &mut one).expect("eval");
    }
}
