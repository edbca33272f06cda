//! The nesting limit from the engine's side: a file just under it goes through
//! check, compile and eval (on `cargo test`'s 2 MiB threads) to the same value
//! as its shallow twin, a 10^5-long flat one too, and a hand-built tree past
//! the limit is refused by the checker before any pass recurses into it.

mod support;

use flexnav_grammar::ast::{Formula, Item};
use flexnav_grammar::{Span, MAX_NESTING};

/// A ruleset whose `a` has a formula term `F` and whose rule reads `condition`.
fn ruleset(formula: &str, condition: &str) -> String {
    format!(
        "input a [0, 1]
  LOW = triangle(0, 0, 1)
  F = function({formula})
output y [0, 1]
  S = triangle(0, 0, 1)
  B = triangle(0, 1, 1)
  defuzzify centroid(midpoint, 200)
  aggregation max
rules
  if {condition} then y is S
  if a is F then y is B
"
    )
}

/// `y` at `a`.
fn eval(source: &str, a: f64) -> f64 {
    support::eval(&support::table(source), &[a])[0]
}

/// `-(-( ... x ... ))` with `pairs` pairs: `x` again, `2 * pairs` levels deep.
fn negated(pairs: usize) -> String {
    format!("{}x{}", "-(".repeat(pairs * 2), ")".repeat(pairs * 2))
}

#[test]
fn a_file_just_under_the_limit_evaluates_like_its_shallow_twin() {
    // `function(` opens one level; the rest may be used by the formula.
    let levels = MAX_NESTING - 1;
    let pairs = levels / 4;
    let parens = MAX_NESTING - 1;
    let deep = ruleset(
        &format!(
            "{}{}{}",
            "sin(".repeat(levels - 4 * pairs),
            negated(pairs),
            ")".repeat(levels - 4 * pairs)
        ),
        &format!("{}a is LOW{}", "(".repeat(parens), ")".repeat(parens)),
    );
    let twin = ruleset(
        &format!(
            "{}x{}",
            "sin(".repeat(levels - 4 * pairs),
            ")".repeat(levels - 4 * pairs)
        ),
        "a is LOW",
    );
    for a in [0.1, 0.45, 0.8] {
        let (d, t) = (eval(&deep, a), eval(&twin, a));
        assert!(d.is_finite());
        assert_eq!(d.to_bits(), t.to_bits(), "a = {a}");
    }
}

#[test]
fn a_long_flat_file_evaluates_like_its_short_twin() {
    const LONG: usize = 100_000;
    // x + x + ... + x - (LONG - 1) * x is x; the or of one proposition with itself is it.
    let long = ruleset(
        &format!("{} - {} * x", vec!["x"; LONG].join(" + "), LONG - 1),
        &vec!["a is LOW"; LONG].join(" or "),
    );
    let short = ruleset("x", "a is LOW");
    for a in [0.25, 0.5] {
        let (l, s) = (eval(&long, a), eval(&short, a));
        assert!((l - s).abs() < 1e-9, "a = {a}: {l} vs {s}");
    }
}

#[test]
fn the_checker_refuses_a_hand_built_tree_past_the_limit() {
    let source = ruleset("x", "a is LOW");
    let mut file = flexnav_grammar::parse(&source).expect("parses");
    let mut deep = Formula::Var(flexnav_grammar::ast::Ident {
        name: "x".into(),
        span: Span::default(),
    });
    for _ in 0..=MAX_NESTING {
        deep = Formula::Neg(Box::new(deep), Span::new(40, 41));
    }
    match &mut file.items[0] {
        Item::Variable(v) => v.terms[1].formula = Some(deep),
        Item::Rules(_) => unreachable!("the first item is `a`"),
    }
    let checked = flexnav_engine::check(&file);
    assert!(checked.model.is_none());
    assert_eq!(checked.diagnostics.len(), 1, "{:?}", checked.diagnostics);
    assert!(checked.diagnostics[0]
        .message
        .contains(&format!("limit is {MAX_NESTING}")));
}
