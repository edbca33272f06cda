//! A `function` term of an input may read other variables, outputs too: an
//! output's value there is the one from the previous evaluation, since
//! outputs are defuzzified after every block (fuzzylite's order).

mod support;

use flexnav_engine::Scratch;
use support::table;

const SRC: &str = "input a [0, 1]\n  ON = ramp(0, 1)\n\n\
    input b [0, 1]\n  PREVIOUS_Y = function(y)\n  A_TOO = function(a)\n\n\
    output y [0, 1]\n  HALF = constant(0.5)\n  defuzzify weighted_average\n  no rule fired => 0\n\n\
    rules\n  if a is ON then y is HALF\n  if b is PREVIOUS_Y then y is HALF\n";

#[test]
fn an_input_formula_reads_the_outputs_previous_value() {
    let t = table(SRC);
    let mut scratch = Scratch::new(&t);
    let mut y = [0.0];
    // A fresh state has no previous `y`: NaN, so the second rule does not fire.
    t.eval(&[0.0, 0.0], &mut y, &mut scratch).expect("eval");
    assert_eq!(y[0], 0.0);
    assert_eq!(scratch.rule_degrees(), &[0.0, 0.0]);
    t.eval(&[1.0, 0.0], &mut y, &mut scratch).expect("eval");
    assert_eq!(y[0], 0.5);
    // Now `a` is 0, and only `b is PREVIOUS_Y` (degree 0.5, the last `y`) fires.
    t.eval(&[0.0, 0.0], &mut y, &mut scratch).expect("eval");
    assert_eq!(y[0], 0.5);
    assert_eq!(scratch.rule_degrees(), &[0.0, 0.5]);
}

#[test]
fn an_input_formula_reads_another_input() {
    let src = SRC.replace("if b is PREVIOUS_Y", "if b is A_TOO");
    let t = table(&src);
    let mut scratch = Scratch::new(&t);
    let mut y = [0.0];
    t.eval(&[0.25, 0.0], &mut y, &mut scratch).expect("eval");
    assert_eq!(scratch.rule_degrees(), &[0.25, 0.25]);
}
