//! NaN input: every membership of NaN is NaN, norms keep it, and a rule whose
//! antecedent is NaN does not fire (fuzzylite turns a NaN activation degree
//! into 0). Before, `f64::min` dropped the NaN and such rules fired fully.

use flexnav_engine::ops::{SNorm, TNorm, SNORM_NAMES, TNORM_NAMES};
mod support;

use flexnav_engine::Table;
use support::table;

/// One term of every shape kind, all valid on [0, 10].
const SHAPES: &[&str] = &[
    "triangle(2, 5, 8)",
    "trapezoid(1, 3, 6, 9)",
    "ramp(2, 8)",
    "ramp(8, 2)",
    "rectangle(2, 8)",
    "gaussian(5, 1)",
    "gaussian_product(4, 1, 6, 1)",
    "bell(5, 2, 3)",
    "sigmoid(5, 2)",
    "sigmoid_difference(2, 3, 3, 8)",
    "sigmoid_product(2, 3, -3, 8)",
    "pi(1, 3, 6, 9)",
    "s(2, 8)",
    "z(2, 8)",
    "cosine(5, 4)",
    "spike(5, 2)",
    "concave(2, 8)",
    "binary(5, 10)",
    "discrete((0, 0), (5, 1), (10, 0))",
    "semi_ellipse(2, 8)",
    "arc(2, 8)",
    "function(x / 10)",
];

/// `y`, the one output.
fn eval(t: &Table, inputs: &[f64]) -> f64 {
    support::eval(t, inputs)[0]
}

/// `u` carries the shape under test; `v` fires `LO` with degree `v`.
fn model(shape: &str, and: &str, rules: &str) -> String {
    format!(
        "input u [0, 10]\n  T = {shape}\n\ninput v [0, 1]\n  ON = ramp(0, 1)\n\n\
         output y [0, 1]\n  LO = triangle(0, 0, 0.5)\n  HI = triangle(0.5, 1, 1)\n\
         defuzzify centroid(midpoint, 200)\n  no rule fired => -1\n\n\
         rules (and: {and}, or: max, implication: min, aggregation: max)\n{rules}\n"
    )
}

#[test]
fn nan_input_fires_no_rule_on_any_shape_or_negation() {
    for shape in SHAPES {
        for and in ["min", "product"] {
            let rules = "  if u is T then y is HI\n  if u is not T then y is HI\n  \
                         if u is very T and v is ON then y is HI\n";
            let t = table(&model(shape, and, rules));
            let y = eval(&t, &[f64::NAN, 1.0]);
            assert_eq!(y, -1.0, "{shape} (and: {and}) fired on NaN: y = {y}");
        }
    }
}

#[test]
fn rules_without_the_nan_input_still_fire() {
    for shape in SHAPES {
        let rules = "  if u is not T then y is HI\n  if v is ON then y is LO\n";
        let t = table(&model(shape, "min", rules));
        let only_lo = table(&model(shape, "min", "  if v is ON then y is LO\n"));
        let (y, expected) = (eval(&t, &[f64::NAN, 0.7]), eval(&only_lo, &[f64::NAN, 0.7]));
        assert!(expected < 0.5, "{shape}: LO alone gives {expected}");
        assert_eq!(y, expected, "{shape}: HI fired on NaN");
    }
}

#[test]
fn a_disjunction_with_a_nan_operand_does_not_fire() {
    // numpy's maximum keeps the NaN, so fuzzylite does not fire this rule.
    let rules = "  if u is T or v is ON then y is HI\n";
    for shape in SHAPES {
        let t = table(&model(shape, "min", rules));
        assert_eq!(eval(&t, &[f64::NAN, 1.0]), -1.0, "{shape}");
        assert!(eval(&t, &[5.0, 1.0]) > 0.5, "{shape} must fire on numbers");
    }
}

/// As pyfuzzylite's numpy formulas: NaN, except the norms that pick a
/// branch by a comparison, which fails for NaN (drastic and nilpotent take
/// their constant branch: 0 as t-norms, 1 as s-norms).
#[test]
fn every_norm_keeps_a_nan_operand_but_drastic_and_nilpotent() {
    for (name, t) in TNORM_NAMES {
        for (a, b) in [(f64::NAN, 1.0), (1.0, f64::NAN), (f64::NAN, 0.0)] {
            let v = TNorm::apply(*t, a, b);
            match t {
                TNorm::Drastic | TNorm::Nilpotent => assert_eq!(v, 0.0, "t-norm {name}({a}, {b})"),
                _ => assert!(v.is_nan(), "t-norm {name}({a}, {b})"),
            }
        }
    }
    for (name, s) in SNORM_NAMES {
        for (a, b) in [(f64::NAN, 1.0), (0.0, f64::NAN), (f64::NAN, 0.0)] {
            let v = SNorm::apply(*s, a, b);
            match s {
                SNorm::Drastic | SNorm::Nilpotent => assert_eq!(v, 1.0, "s-norm {name}({a}, {b})"),
                _ => assert!(v.is_nan(), "s-norm {name}({a}, {b})"),
            }
        }
    }
}

#[test]
fn every_membership_of_nan_is_nan() {
    for shape in SHAPES {
        let src = model(shape, "min", "  if u is T then y is HI\n");
        let file = flexnav_grammar::parse(&src).expect("parses");
        let checked = flexnav_engine::check(&file);
        let model = checked.model.expect("checks");
        let term = &model.inputs[0].terms[0];
        assert!(
            term.shape.membership(f64::NAN, &[f64::NAN, 0.0]).is_nan(),
            "{shape}"
        );
    }
}
