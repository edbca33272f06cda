//! One implication per integrated output: the table cuts an output's sets
//! with a single t-norm, so blocks that disagree on it are refused instead
//! of being evaluated with the last block's for every rule.

mod support;

use support::{eval, table};

fn two_blocks(first: &str, second: &str, defuzzify: &str) -> String {
    format!(
        "input x [0, 1]\n  LOW = ramp(1, 0)\n  HIGH = ramp(0, 1)\n\n\
         output y [0, 1]\n  A = triangle(0, 0, 1)\n  B = triangle(0, 1, 1)\n  \
         defuzzify {defuzzify}\n  aggregation max\n\n\
         rules one (implication: {first})\n  if x is LOW then y is A\n\
         rules two (implication: {second})\n  if x is HIGH then y is B\n"
    )
}

#[test]
fn blocks_disagreeing_on_an_integrated_outputs_implication_are_refused() {
    let src = two_blocks("min", "product", "centroid(midpoint, 100)");
    let errors = flexnav_engine::compile_source(&src).expect_err("must be refused");
    let text = flexnav_grammar::render(&errors, "t.fuzz", &src);
    assert!(
        text.contains(
            "t.fuzz:5:8: error: the blocks writing `y` disagree on its implication (`min` and `product`)"
        ),
        "{text}"
    );
}

#[test]
fn blocks_agreeing_on_the_implication_evaluate_as_one_block() {
    let split = table(&two_blocks("product", "product", "centroid(midpoint, 100)"));
    let joined = table(
        "input x [0, 1]\n  LOW = ramp(1, 0)\n  HIGH = ramp(0, 1)\n\n\
         output y [0, 1]\n  A = triangle(0, 0, 1)\n  B = triangle(0, 1, 1)\n  \
         defuzzify centroid(midpoint, 100)\n  aggregation max\n\n\
         rules (implication: product)\n  if x is LOW then y is A\n  if x is HIGH then y is B\n",
    );
    for x in [0.0, 0.3, 0.7, 1.0] {
        assert_eq!(eval(&split, &[x]), eval(&joined, &[x]), "x = {x}");
    }
}

#[test]
fn weighted_outputs_ignore_the_implication() {
    let src = "input x [0, 1]\n  LOW = ramp(1, 0)\n  HIGH = ramp(0, 1)\n\n\
               output y [0, 1]\n  A = constant(0)\n  B = constant(1)\n  defuzzify weighted_average\n\n\
               rules one (implication: min)\n  if x is LOW then y is A\n\
               rules two (implication: product)\n  if x is HIGH then y is B\n";
    let y = eval(&table(src), &[0.25])[0];
    assert!((y - 0.25).abs() < 1e-15, "{y}");
}
