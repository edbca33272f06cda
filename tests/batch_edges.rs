//! The edges of `Table::eval_batch`'s promise to give `Table::eval`'s
//! numbers row for row, to the bit (`same_bits`), beside `tests/batch.rs`:
//! each test is one way the two could part (degenerate shapes, awkward
//! inputs, state carried between rows, scratches shared between tables).
//! Five of them held a real disagreement when an audit wrote them (their
//! doc comments say what it was and where it is fixed); the others held up.

use flexnav_engine::{compile_source, BatchScratch, Scratch, Table, LANES};

mod common;

use common::lanes::{batch, batch_degrees, same, scalar, scalar_degrees};
use common::random_engine::{engine, Reach, ACTIVATIONS};

fn table(src: &str) -> Table {
    common::compile_text(src, "test.fuzz")
}

fn check(table: &Table, inputs: &[f64], what: &str) {
    if let Err(e) = same(&scalar(table, inputs), &batch(table, inputs)) {
        panic!("{what}: {e}");
    }
    if let Err(e) = same(
        &scalar_degrees(table, inputs),
        &batch_degrees(table, inputs),
    ) {
        panic!("{what}: rule degrees: {e}");
    }
}

/// Rows drawn from the ranges, past them, and from the awkward values:
/// NaN, both infinities, both zeros, the ends, even fractions of the range
/// (where breakpoints sit), subnormals, huge values.
fn special_rows(table: &Table, count: usize, seed: u64) -> Vec<f64> {
    let mut next = common::lanes::unit_draws(seed);
    let mut out = Vec::new();
    for _ in 0..count {
        for p in &table.signature().inputs {
            let u = next();
            let k = (next() * 17.0).floor();
            let v = match (u * 16.0) as usize {
                0 => f64::NAN,
                1 => f64::INFINITY,
                2 => f64::NEG_INFINITY,
                3 => -0.0,
                4 => 0.0,
                5 => p.min,
                6 => p.max,
                7..=9 => p.min + (p.max - p.min) * k / 16.0,
                10 => [1e-310, -1e-310, 5e-324, 1e308, -1e308][(k as usize) % 5],
                _ => p.min + (p.max - p.min) * (1.2 * next() - 0.1),
            };
            out.push(v);
        }
    }
    out
}

// ---------------------------------------------------------------------
// Disagreements found, and fixed
// ---------------------------------------------------------------------

/// A trapezoid whose fall is subnormally short (`d - c` below 1/f64::MAX,
/// so the stored slope `1 / (d - c)` is infinite), read at its end
/// `x == d`. It was: the scalar `trapezoid_with` returned 0 there (the
/// `x == d` case), the lane forms computed `(d - x) * fall_slope = 0 * inf
/// = NaN`, the plain minimum dropped the NaN, and the rule fired fully in
/// the batch where it did not fire at all in the scalar. Such a term now
/// keeps its general form when compiled (`shape::slopes_hold`).
#[test]
fn a_trapezoid_with_a_subnormal_fall_is_zero_at_its_end_in_both() {
    let mut failures = Vec::new();
    for term in ["ramp(1e-310, 0)", "triangle(-1, 0, 1e-310)"] {
        let src = format!(
            "input a [-1, 1]\n  R = {term}\n\
             output y [0, 1]\n  HI = triangle(0, 1, 1)\n  \
             defuzzify centroid(midpoint, 50)\n  aggregation max\n  no rule fired => 0.25\n\
             rules\n  if a is R then y is HI\n"
        );
        let table = table(&src);
        assert!(!BatchScratch::new(&table).in_order());
        if let Err(e) = same(&scalar(&table, &[1e-310]), &batch(&table, &[1e-310])) {
            failures.push(format!("{term} at a = 1e-310: {e}"));
        }
    }
    assert!(failures.is_empty(), "{failures:#?}");
}

/// A ramp whose rise is subnormally short, and a second input beside it.
const SUBNORMAL_RISE: &str = "input a [-1, 1]\n  T = ramp(0, 1e-310)\n\
    input b [0, 1]\n  B = triangle(0, 0.5, 1)\n\
    output y [0, 1]\n  HI = triangle(0, 1, 1)\n  LO = triangle(0, 0, 1)\n  \
    defuzzify centroid(midpoint, 50)\n  aggregation max\n  no rule fired => 0.25\n\
    rules\n  if a is T then y is HI\n  if b is B then y is LO\n";

/// A trapezoid that was NaN at a finite input: `ramp(0, 1e-310)` at
/// `x = 0` was `(x - a) * (1 / (b - a)) = 0 * inf` in both evaluators, and
/// they chose their minimum differently: the scalar the plain one (which
/// drops the NaN) whenever no input of the row is NaN, the batch the
/// NaN-aware one whenever some input of the lane group is not finite and
/// some membership is then not finite. Here the row's other input is
/// infinite. With the term in its general form (`0 / 1e-310 = 0`) no
/// trapezoid of a finite input is NaN, which both fast paths assume.
#[test]
fn a_subnormal_rise_beside_an_infinite_input_evaluates_alike() {
    let table = table(SUBNORMAL_RISE);
    assert!(!BatchScratch::new(&table).in_order());
    check(&table, &[0.0, f64::INFINITY], "a = 0, b = inf");
}

/// The same, the row alone finite, another row of its lane group NaN: the
/// batch's answer for a row depended on the rows beside it.
#[test]
fn a_subnormal_rise_beside_a_nan_row_evaluates_alike() {
    let table = table(SUBNORMAL_RISE);
    // Alone, the row agrees (the whole group is finite: both take the
    // plain minimum).
    check(&table, &[0.0, 0.0], "a = 0, b = 0 alone");
    check(
        &table,
        &[0.0, 0.0, 0.5, f64::NAN],
        "a = 0, b = 0 beside b = NaN",
    );
}

/// A batch scratch passed to a table of the same sizes keeps its scalar
/// scratch (`lane`), and with it the previous outputs that `hold` reads.
/// The scalar evaluator's scratch records every evaluation's outputs
/// (`finish_output`); the batch's lane path recorded none. So after a
/// stateless table's batch, a holding table's first row that fires nothing
/// held the stateless table's last output in the scalar, and nothing (its
/// fallback) in the batch. `eval_batch` now leaves the last row's outputs
/// as the previous ones.
#[test]
fn a_batch_scratch_passes_its_last_outputs_on_to_a_holding_table_of_the_same_sizes() {
    let src = |no_fire: &str| {
        format!(
            "input a [0, 1]\n  LO = ramp(0.5, 0)\noutput y [0, 1]\n  O = triangle(0, 0.5, 1)\n  \
             defuzzify centroid(midpoint, 100)\n  aggregation max\n  no rule fired => {no_fire}\n\
             rules\n  if a is LO then y is O\n"
        )
    };
    let plain = table(&src("0.9"));
    let holding = table(&src("hold else 0.9"));
    // Row by row with one scalar scratch, first the plain table's row, then
    // the holding table's.
    let mut one = Scratch::new(&plain);
    let (mut a, mut b) = ([0.0], [0.0]);
    plain.eval(&[0.1], &mut a, &mut one).expect("eval");
    holding.eval(&[0.9], &mut b, &mut one).expect("eval");
    // The same through one batch scratch.
    let mut many = BatchScratch::new(&plain);
    let (mut c, mut d) = ([0.0], [0.0]);
    plain
        .eval_batch(&[0.1], &mut c, &mut many)
        .expect("eval_batch");
    holding
        .eval_batch(&[0.9], &mut d, &mut many)
        .expect("eval_batch");
    same(&a, &c).expect("the plain table's row");
    same(&b, &d).expect("the holding table's row, after the plain table's");
}

// ---------------------------------------------------------------------
// Suspicions that held up
// ---------------------------------------------------------------------

const OUT_Y: &str = "output y [0, 1]\n  LO = triangle(0, 0, 1)\n  HI = triangle(0, 1, 1)\n  \
                     defuzzify centroid(midpoint, 50)\n  aggregation max\n  no rule fired => 0\n";

/// Input-term formulas: reading the first and the second output (in
/// order), reading another input and the own input by name (side by
/// side), NaN-producing and infinite formulas.
#[test]
fn input_term_formulas_of_every_kind() {
    let formulas = [
        ("6 + y", true),
        ("x * 0 + z", true),
        ("x / 10 + z / 2", true),
        ("b * b", false),
        ("a / 10", false),
        ("x / 10 + b", false),
        ("1 / (x - 5)", false),
        ("sqrt(x - 5)", false),
        ("log(x)", false),
        ("-x", false),
        ("min(x, 0) * 0", false),
    ];
    for (f, in_order) in formulas {
        let src = format!(
            "input a [0, 10]\n  F = function({f})\n  LO = ramp(10, 0)\n\n\
             input b [-1, 1]\n  ANY = triangle(-1, 0, 1)\n\n{OUT_Y}\n\
             output z [0, 1]\n  LO = triangle(0, 0, 1)\n  HI = triangle(0, 1, 1)\n  \
             defuzzify centroid(midpoint, 50)\n  aggregation max\n  no rule fired => 0.5\n\n\
             rules\n  if a is F and b is ANY then y is HI\n  if a is LO then y is LO\n  \
             if a is not F then z is HI\n  if a is very F or b is ANY then z is LO\n"
        );
        let table = table(&src);
        assert_eq!(BatchScratch::new(&table).in_order(), in_order, "{f}");
        for seed in 1..4 {
            check(&table, &special_rows(&table, 3 * LANES + 5, seed), f);
        }
    }
}

/// Weighted outputs whose terms are formulas: reading `x` only (side by
/// side), an input, the own output, an output before and after (in order),
/// linear terms; Tsukamoto terms.
#[test]
fn weighted_output_terms_of_every_kind() {
    let terms = [
        "function(x * 2)",
        "function(1 / x)",
        "function(a + x)",
        "function(y + 1)",
        "function(z + 1)",
        "function(w + 1)",
        "linear(0.5, -0.25, 0.1)",
        "constant(0.3)",
    ];
    for t in terms {
        for defuzz in ["weighted_average", "weighted_sum"] {
            let src = format!(
                "input a [0, 1]\n  LO = ramp(1, 0)\n  HI = ramp(0, 1)\n\
                 input b [0, 1]\n  MID = triangle(0, 0.5, 1)\n\
                 output w [0, 1]\n  C = constant(0.4)\n  T = {t}\n  \
                 defuzzify {defuzz}\n  no rule fired => 0.1\n\
                 output y [0, 1]\n  C = constant(0.2)\n  T = {t}\n  \
                 defuzzify {defuzz}\n  no rule fired => nan\n\
                 output z [0, 1]\n  C = constant(0.7)\n  T = {t}\n  \
                 defuzzify {defuzz}\n  no rule fired => 0.6\n  clamp\n\
                 rules\n  if a is LO then y is C\n  if a is HI and b is MID then y is T\n  \
                 if b is MID then z is T\n  if a is HI then w is T\n  if a is LO then w is C\n  \
                 if b is not MID then z is C\n"
            );
            let table = table(&src);
            for seed in 1..4 {
                check(&table, &special_rows(&table, 3 * LANES + 5, seed), t);
            }
        }
    }
    let tsukamoto = "input a [0, 1]\n  LO = ramp(1, 0)\n  HI = ramp(0, 1)\n\
                     output y [0, 1]\n  DOWN = ramp(1, 0)\n  UP = s(0, 1)\n  C = concave(0.3, 0.8)\n  \
                     defuzzify weighted_average\n  no rule fired => 0.5\n\
                     rules\n  if a is LO then y is DOWN\n  if a is HI then y is UP\n  \
                     if a is very HI then y is C\n";
    let table = table(tsukamoto);
    check(&table, &special_rows(&table, 3 * LANES + 5, 9), "tsukamoto");
}

/// Integral outputs with formula terms (sampled when compiled). The
/// checker refuses ones that read other variables ("an integrated output
/// is sampled once"), so only `x` formulas, NaN and infinite ones included.
#[test]
fn integral_output_formula_terms() {
    for f in ["x + a", "x * y"] {
        let src = format!(
            "input a [0, 1]\n  LO = ramp(1, 0)\n\
             output y [0, 1]\n  F = function({f})\n  \
             defuzzify centroid(midpoint, 50)\n  aggregation max\n  no rule fired => 0.3\n\
             rules\n  if a is LO then y is F\n"
        );
        assert!(compile_source(&src).is_err(), "{f}");
    }
    for f in ["x", "1 / (x - 0.5)", "sqrt(x - 0.5)", "-x", "x * 3"] {
        let src = format!(
            "input a [0, 1]\n  LO = ramp(1, 0)\n  HI = ramp(0, 1)\n\
             output y [0, 1]\n  F = function({f})\n  T = triangle(0, 0.5, 1)\n  \
             defuzzify centroid(midpoint, 50)\n  aggregation max\n  no rule fired => 0.3\n\
             rules\n  if a is LO then y is F\n  if a is HI then y is T\n"
        );
        let table = table(&src);
        check(&table, &special_rows(&table, 3 * LANES + 5, 2), f);
    }
}

/// Several blocks writing the same output; a later block conditioning on
/// an output (term degrees so far, `LoadDegree`) under every activation,
/// plain conjunctions or not, for outputs declared before and after.
#[test]
fn chained_blocks_under_every_activation() {
    let activations = ACTIVATIONS;
    let conditions = [
        "y is HI",
        "y is HI and a is MID",
        "y is very HI or a is MID",
        "y is not LO",
        "z is HI",
    ];
    let mut compiled = 0;
    for act in activations {
        for cond in conditions {
            for aggregation in ["max", "sum", "probabilistic"] {
                let src = format!(
                    "input a [0, 1]\n  LO = ramp(1, 0)\n  MID = triangle(0, 0.5, 1)\n  HI = ramp(0, 1)\n\
                     output y [0, 1]\n  LO = triangle(0, 0, 1)\n  HI = triangle(0, 1, 1)\n  \
                     defuzzify centroid(midpoint, 40)\n  aggregation {aggregation}\n  no rule fired => 0.2\n\
                     output z [0, 1]\n  LO = triangle(0, 0, 1)\n  HI = triangle(0, 1, 1)\n  \
                     defuzzify centroid(exact)\n  aggregation max\n  no rule fired => 0.8\n\
                     rules one (activation: {act})\n  if a is LO then y is LO\n  \
                     if a is HI then y is HI\n  if a is MID then z is HI\n\
                     rules two (activation: {act})\n  if {cond} then z is LO\n  \
                     if a is MID then y is very HI\n  if a is LO then z is HI\n\
                     rules three (activation: {act}, and: product)\n  if {cond} then y is LO with 0.5\n"
                );
                let table = table(&src);
                compiled += 1;
                let what = format!("{act}, {cond}, {aggregation}");
                for seed in 1..3 {
                    check(&table, &special_rows(&table, 3 * LANES + 5, seed), &what);
                }
            }
        }
    }
    assert_eq!(compiled, 7 * 5 * 3);
}

/// Clamped inputs and outputs, `not`, every hedge, NaN and infinite rows,
/// and fallbacks outside the output's range.
#[test]
fn clamps_hedges_and_fallbacks() {
    for fallback in ["nan", "5", "-5", "0.5"] {
        for clamp in ["", "clamp"] {
            let src = format!(
                "input a [0, 1] {clamp}\n  LO = ramp(1, 0)\n  MID = triangle(0, 0.5, 1)\n  HI = ramp(0, 1)\n\
                 input b [0, 1]\n  G = gaussian(0.5, 0.2)\n  S = sigmoid(0.5, 10)\n\
                 output y [0, 1]\n  LO = triangle(0, 0, 1)\n  HI = triangle(0, 1, 1)\n  \
                 defuzzify bisector(endpoint, 33)\n  aggregation max\n  no rule fired => {fallback}\n  {clamp}\n\
                 output z [0, 1]\n  LO = triangle(0, 0, 1)\n  HI = trapezoid(0.2, 0.6, 1, 1)\n  \
                 defuzzify mean_of_maximum(exact)\n  aggregation max\n  no rule fired => {fallback}\n  {clamp}\n\
                 rules\n  if a is not LO and b is not G then y is HI\n  \
                 if a is somewhat MID and b is extremely S then y is very LO\n  \
                 if a is seldom HI or b is not not G then z is somewhat HI\n  \
                 if a is not MID then z is LO\n"
            );
            let table = table(&src);
            let what = format!("fallback {fallback}, {clamp}");
            for seed in 1..4 {
                check(&table, &special_rows(&table, 3 * LANES + 5, seed), &what);
            }
        }
    }
}

/// Scratch reuse between two stateless tables of the same sizes (no state
/// is read): the batch scratch gives each table its own rows' results.
#[test]
fn a_batch_scratch_shared_by_stateless_tables_of_the_same_sizes() {
    let src = |peak: &str| {
        format!(
            "input a [0, 1]\n  LO = ramp(0.5, 0)\noutput y [0, 1]\n  O = triangle(0, {peak}, 1)\n  \
             defuzzify centroid(midpoint, 100)\n  aggregation max\n  no rule fired => 0.9\n\
             rules\n  if a is LO then y is O\n"
        )
    };
    let (first, second) = (table(&src("0.5")), table(&src("0.2")));
    let inputs = special_rows(&first, 2 * LANES + 3, 5);
    let mut shared = BatchScratch::new(&first);
    let mut out = vec![0.0; inputs.len()];
    first.eval_batch(&inputs, &mut out, &mut shared).unwrap();
    same(&scalar(&first, &inputs), &out).expect("first");
    second.eval_batch(&inputs, &mut out, &mut shared).unwrap();
    same(&scalar(&second, &inputs), &out).expect("second");
}

/// Every fixture and shipped ruleset on the awkward rows (infinities,
/// zeros of both signs, breakpoints, subnormals).
#[test]
fn every_fixture_and_ruleset_on_awkward_rows() {
    let paths = common::files_under(
        &["tests/fixtures", "rulesets"],
        &["fuzz", "fll", "fcl", "fis"],
    );
    let mut compared = 0;
    for path in paths {
        let Ok(table) = flexnav_engine::load::load(&path).map(|l| l.table) else {
            continue;
        };
        for seed in 1..4 {
            check(
                &table,
                &special_rows(&table, 3 * LANES + 5, seed),
                &path.display().to_string(),
            );
        }
        compared += 1;
    }
    assert!(compared >= 15, "only {compared} rule files compared");
}

#[test]
fn widened_random_engines_on_awkward_rows() {
    let (mut compiled, mut lanes) = (0, 0);
    for k in 0..1500u32 {
        let seed: Vec<u32> = (0..8)
            .map(|i| k.wrapping_mul(7919) ^ (i * 104729) ^ 0xA5A5)
            .collect();
        let src = engine(&seed, Reach::Widened);
        let Ok(c) = compile_source(&src) else {
            continue;
        };
        compiled += 1;
        let table = c.table;
        lanes += usize::from(!BatchScratch::new(&table).in_order());
        let inputs = special_rows(&table, 3 * LANES + 7, u64::from(k) + 11);
        let (a, b) = (scalar(&table, &inputs), batch(&table, &inputs));
        if let Err(e) = same(&a, &b) {
            panic!("{e}\n{src}");
        }
        let (a, b) = (
            scalar_degrees(&table, &inputs),
            batch_degrees(&table, &inputs),
        );
        if let Err(e) = same(&a, &b) {
            panic!("rule degrees: {e}\n{src}");
        }
    }
    assert!(compiled >= 500, "{compiled} compiled");
    assert!(lanes >= 100, "{lanes} of {compiled} on the lane path");
}

/// Trapezoid slots (triangles, trapezoids, ramps) at awkward parameters
/// and inputs, one lane group of finite rows: rule 0 (a literal, plain
/// minimum) shows the membership with NaN as 1, rule 1 (`or`, a program,
/// in a block of its own so that rule 0's block stays all literals)
/// with NaN as 0, so the rule degrees show each lane's membership and its
/// NaNs. Lists every (term, x) where the batch differs: before
/// `shape::slopes_hold`, 91 pairs, every one the `x == d` subnormal-fall
/// case above.
#[test]
fn trapezoid_terms_at_awkward_points_evaluate_alike() {
    let p = [
        f64::NEG_INFINITY,
        -1.0,
        -1e-310,
        0.0,
        5e-324,
        1e-310,
        1e-300,
        0.5,
        1.0,
        1.0 + f64::EPSILON,
        f64::INFINITY,
    ];
    let xs: Vec<f64> = p
        .iter()
        .copied()
        .chain([-0.0, -2.0, 2.0, 0.25, 0.75, 1e-320, -5e-324, 1e308, -1e308])
        .chain([f64::INFINITY, f64::NEG_INFINITY])
        .collect();
    let fmt = |v: f64| {
        if v.is_infinite() {
            if v > 0.0 {
                "inf".to_string()
            } else {
                "-inf".to_string()
            }
        } else {
            format!("{v:e}")
        }
    };
    let mut terms = Vec::new();
    for (i, &a) in p.iter().enumerate() {
        for (j, &b) in p.iter().enumerate().skip(i) {
            for (k, &c) in p.iter().enumerate().skip(j) {
                terms.push(format!("triangle({}, {}, {})", fmt(a), fmt(b), fmt(c)));
                for &d in &p[k..] {
                    terms.push(format!(
                        "trapezoid({}, {}, {}, {})",
                        fmt(a),
                        fmt(b),
                        fmt(c),
                        fmt(d)
                    ));
                }
            }
            if a.is_finite() && b.is_finite() && a != b {
                terms.push(format!("ramp({}, {})", fmt(a), fmt(b)));
                terms.push(format!("ramp({}, {})", fmt(b), fmt(a)));
            }
        }
    }
    let (mut compiled, mut failures) = (0, Vec::new());
    for term in &terms {
        let src = format!(
            "input a [-2, 2]\n  T = {term}\n\
             output y [0, 1]\n  HI = triangle(0, 1, 1)\n  \
             defuzzify centroid(midpoint, 20)\n  aggregation max\n  no rule fired => 0.25\n\
             rules\n  if a is T then y is HI\nrules\n  if a is T or a is T then y is HI\n"
        );
        let Ok(c) = compile_source(&src) else {
            continue;
        };
        compiled += 1;
        let table = c.table;
        // Each x alone in a group (finite, so both take the plain path),
        // then all of them together (an infinite x makes the group's
        // inputs not finite).
        for x in &xs {
            if x.is_finite() {
                let (a, b) = (scalar_degrees(&table, &[*x]), batch_degrees(&table, &[*x]));
                if same(&a, &b).is_err() {
                    failures.push(format!("{term} at {x:e} alone: scalar {a:?}, batch {b:?}"));
                }
            }
        }
    }
    assert!(
        compiled > 100,
        "{compiled} of {} terms compiled",
        terms.len()
    );
    assert!(
        failures.is_empty(),
        "{} (term, x) pairs differ among {compiled} compiled terms:\n{}",
        failures.len(),
        failures.join("\n")
    );
}
