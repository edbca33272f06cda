//! Evaluator and defuzzifier behaviour on small hand-checkable models.

mod support;

use flexnav_engine::{Scratch, Table};
use support::{eval, table};

/// One input `a` on [0, 1] with `ON = ramp(0, 1)`, so the rule fires with degree `a`;
/// output `y` on [0, 4] with the given terms, defuzzifier and block settings.
fn one_rule(terms: &str, defuzzify: &str, block: &str, conclusions: &str) -> String {
    format!(
        "input a [0, 1]\n  ON = ramp(0, 1)\n\ninput b [0, 1]\n  ON = ramp(0, 1)\n\noutput y [0, 4]\n{terms}\n  defuzzify {defuzzify}\n  no rule fired => -1\n\nrules ({block})\n{conclusions}\n"
    )
}

#[test]
fn exact_centroid_of_a_full_triangle_is_its_vertex_mean() {
    let src = one_rule(
        "  T = triangle(0.5, 1, 3)",
        "centroid(exact)",
        "aggregation: max",
        "  if a is ON then y is T",
    );
    let y = eval(&table(&src), &[1.0, 0.0])[0];
    assert!((y - (0.5 + 1.0 + 3.0) / 3.0).abs() < 1e-14, "{y}");
}

#[test]
fn clipped_symmetric_set_statistics_by_hand() {
    // triangle(0, 1, 2) clipped at 0.5 is a trapezoid 0.5..1.5 at height 0.5.
    let cases = [
        ("centroid(exact)", 1.0),
        ("bisector(exact)", 1.0),
        ("mean_of_maximum(exact)", 1.0),
        ("smallest_of_maximum(exact)", 0.5),
        ("largest_of_maximum(exact)", 1.5),
    ];
    for (defuzzify, expected) in cases {
        let src = one_rule(
            "  T = triangle(0, 1, 2)",
            defuzzify,
            "aggregation: max",
            "  if a is ON then y is T",
        );
        let y = eval(&table(&src), &[0.5, 0.0])[0];
        assert!((y - expected).abs() < 1e-12, "{defuzzify}: {y}");
    }
}

fn two_terms(defuzzify: &str, block: &str) -> Table {
    let terms = "  L = trapezoid(0, 0.5, 1.5, 2.5)\n  R = triangle(1, 3, 4)";
    table(&one_rule(
        terms,
        defuzzify,
        block,
        "  if a is ON then y is L\n  if b is ON then y is R",
    ))
}

/// Exact integration agrees with a very fine midpoint grid on overlapping,
/// clipped sets, for both implications and both aggregations it supports.
#[test]
fn exact_matches_fine_grid_on_overlapping_sets() {
    for block in [
        "implication: min, aggregation: max",
        "implication: product, aggregation: max",
        "implication: min, aggregation: sum",
        "implication: product, aggregation: sum",
    ] {
        for method in ["centroid", "bisector"] {
            let exact = two_terms(&format!("{method}(exact)"), block);
            let fine = two_terms(&format!("{method}(midpoint, 200000)"), block);
            for (a, b) in [(0.3, 0.8), (0.9, 0.2), (0.6, 0.6), (1.0, 0.05)] {
                let (e, f) = (eval(&exact, &[a, b])[0], eval(&fine, &[a, b])[0]);
                // The grid bisector lands on a sample: allow one cell (4 / 200000).
                let tolerance = if method == "bisector" { 2.5e-5 } else { 1e-6 };
                assert!(
                    (e - f).abs() < tolerance,
                    "{method} {block} at ({a}, {b}): exact {e}, grid {f}"
                );
            }
        }
    }
}

#[test]
fn midpoint_error_shrinks_with_resolution() {
    let exact = eval(
        &two_terms("centroid(exact)", "aggregation: max"),
        &[0.3, 0.8],
    )[0];
    let errors: Vec<f64> = [10, 100, 1000]
        .iter()
        .map(|n| {
            (eval(
                &two_terms(&format!("centroid(midpoint, {n})"), "aggregation: max"),
                &[0.3, 0.8],
            )[0] - exact)
                .abs()
        })
        .collect();
    assert!(errors[0] > errors[1] && errors[1] > errors[2], "{errors:?}");
    let endpoint = eval(
        &two_terms("centroid(endpoint, 100001)", "aggregation: max"),
        &[0.3, 0.8],
    )[0];
    assert!((endpoint - exact).abs() < 1e-6);
}

#[test]
fn midpoint_grid_matches_fuzzylite_definition() {
    // fuzzylite: x_i = min + (i + 0.5) dx; centroid = sum(x mu) / sum(mu).
    let t = two_terms("centroid(midpoint, 7)", "aggregation: max");
    let (a, b) = (0.3, 0.8);
    let l = |x: f64| {
        if x < 0.5 {
            x / 0.5
        } else if x <= 1.5 {
            1.0
        } else {
            ((2.5 - x) / 1.0).max(0.0)
        }
    };
    let r = |x: f64| {
        if x < 1.0 {
            0.0
        } else if x <= 3.0 {
            (x - 1.0) / 2.0
        } else {
            (4.0 - x).max(0.0)
        }
    };
    let dx = 4.0 / 7.0;
    let (mut num, mut den) = (0.0, 0.0);
    for i in 0..7 {
        let x = (i as f64 + 0.5) * dx;
        let y = f64::max(f64::min(a, l(x)), f64::min(b, r(x)));
        num += x * y;
        den += y;
    }
    let y = eval(&t, &[a, b])[0];
    assert!((y - num / den).abs() < 1e-14, "{y} vs {}", num / den);
}

#[test]
fn takagi_sugeno_weighted_average_and_sum() {
    let terms = "  C = constant(2)\n  L = linear(1, 2, 0.5)";
    let rules = "  if a is ON then y is C\n  if b is ON then y is L";
    let avg = table(&one_rule(terms, "weighted_average", "and: min", rules));
    let sum = table(&one_rule(terms, "weighted_sum", "and: min", rules));
    let (a, b) = (0.25, 0.5);
    let z_linear = a + 2.0 * b + 0.5;
    let expected_avg = (a * 2.0 + b * z_linear) / (a + b);
    assert!((eval(&avg, &[a, b])[0] - expected_avg).abs() < 1e-14);
    assert!((eval(&sum, &[a, b])[0] - (a * 2.0 + b * z_linear)).abs() < 1e-14);
}

#[test]
fn tsukamoto_uses_the_inverse_of_monotonic_terms() {
    let terms = "  UP = ramp(1, 3)\n  DOWN = ramp(4, 2)";
    let t = table(&one_rule(
        terms,
        "weighted_average",
        "and: min",
        "  if a is ON then y is UP\n  if b is ON then y is DOWN",
    ));
    let (a, b) = (0.5, 0.25);
    let expected = (a * (1.0 + 2.0 * a) + b * (4.0 - 2.0 * b)) / (a + b);
    assert!((eval(&t, &[a, b])[0] - expected).abs() < 1e-14);
}

#[test]
fn fallback_default_hold_and_clamp() {
    let base = "input a [0, 1]\n  ON = ramp(0.5, 1)\n\noutput y [0, 1]\n  T = triangle(0, 1, 1)\n  defuzzify centroid(exact)\n  aggregation max\n";
    let rules = "\nrules\n  if a is ON then y is T\n";
    let with = |extra: &str| table(&format!("{base}{extra}{rules}"));
    assert_eq!(eval(&with("  no rule fired => 0.25\n"), &[0.0]), vec![0.25]);
    assert!(eval(&with(""), &[0.0])[0].is_nan());
    let hold = with("  no rule fired => hold else 0.1\n");
    let mut s = Scratch::new(&hold);
    let mut out = [0.0];
    hold.eval(&[0.0], &mut out, &mut s).expect("eval");
    assert_eq!(out[0], 0.1, "nothing to hold yet");
    hold.eval(&[1.0], &mut out, &mut s).expect("eval");
    let fired = out[0];
    hold.eval(&[0.0], &mut out, &mut s).expect("eval");
    assert_eq!(out[0], fired, "holds the previous value");
    s.reset();
    hold.eval(&[0.0], &mut out, &mut s).expect("eval");
    assert_eq!(out[0], 0.1, "reset forgets it");
    let clamped = table("input a [0, 1]\n  ON = ramp(0, 1)\n\noutput y [0, 1]\n  C = constant(3)\n  defuzzify weighted_average\n  clamp\n\nrules\n  if a is ON then y is C\n");
    assert_eq!(eval(&clamped, &[0.5]), vec![1.0]);
}

#[test]
fn activation_methods_select_rules() {
    let terms = "  C2 = constant(2)\n  C3 = constant(3)";
    let rules = "  if a is ON then y is C2\n  if b is ON then y is C3";
    let highest = table(&one_rule(
        terms,
        "weighted_sum",
        "activation: highest(1)",
        rules,
    ));
    assert_eq!(eval(&highest, &[0.25, 0.5]), vec![1.5]);
    let lowest = table(&one_rule(
        terms,
        "weighted_sum",
        "activation: lowest(1)",
        rules,
    ));
    assert_eq!(eval(&lowest, &[0.25, 0.5]), vec![0.5]);
    let proportional = table(&one_rule(
        terms,
        "weighted_sum",
        "activation: proportional",
        rules,
    ));
    assert!((eval(&proportional, &[0.25, 0.75])[0] - (0.25 * 2.0 + 0.75 * 3.0)).abs() < 1e-15);
    let threshold = table(&one_rule(
        terms,
        "weighted_sum",
        "activation: threshold(>=, 0.4)",
        rules,
    ));
    assert_eq!(eval(&threshold, &[0.25, 0.5]), vec![1.5]);
    let first = table(&one_rule(
        terms,
        "weighted_sum",
        "activation: first(1)",
        rules,
    ));
    assert_eq!(eval(&first, &[0.25, 0.5]), vec![0.5]);
    let last = table(&one_rule(
        terms,
        "weighted_sum",
        "activation: last(1)",
        rules,
    ));
    assert_eq!(eval(&last, &[0.25, 0.5]), vec![1.5]);
}

/// A condition on an output reads how strongly the blocks before it
/// concluded that term (fuzzylite's chained variables), under every
/// activation: a selection that keeps every rule of the cooling block
/// (`highest(2)`, `lowest(2)`, `threshold(>=, 0)`) gives what `general`
/// gives. (It read a membership of the output's value from the evaluation
/// before instead, under any activation but `general`.)
#[test]
fn a_condition_on_an_output_reads_its_degree_under_every_activation() {
    let source = include_str!("../../rulesets/examples/chained_dimmer.fuzz");
    let with = |activation: &str| {
        let src = source.replace(
            "rules cooling (aggregation: max)",
            &format!("rules cooling (activation: {activation}, aggregation: max)"),
        );
        assert_ne!(src, source, "the block header is where it was");
        table(&src)
    };
    let general = with("general");
    for activation in ["highest(2)", "lowest(2)", "threshold(>=, 0)"] {
        let other = with(activation);
        let (mut a, mut b) = (Scratch::new(&general), Scratch::new(&other));
        for k in 0..=40 {
            // Up and down the range, so the evaluation before differs.
            let ambient = [f64::from(k) / 40.0, 1.0 - f64::from(k) / 40.0][k as usize % 2];
            let (mut x, mut y) = ([0.0; 2], [0.0; 2]);
            general.eval(&[ambient], &mut x, &mut a).expect("eval");
            other.eval(&[ambient], &mut y, &mut b).expect("eval");
            assert_eq!(
                x.map(f64::to_bits),
                y.map(f64::to_bits),
                "{activation} at ambient {ambient}: general {x:?}, {activation} {y:?}"
            );
        }
    }
}

#[test]
fn hedges_and_weights_shape_the_degree() {
    let terms = "  C = constant(1)";
    let t = |rule: &str| table(&one_rule(terms, "weighted_sum", "and: min", rule));
    assert_eq!(
        eval(&t("  if a is very ON then y is C"), &[0.5, 0.0]),
        vec![0.25]
    );
    assert_eq!(
        eval(&t("  if a is not very ON then y is C"), &[0.5, 0.0]),
        vec![0.75]
    );
    assert_eq!(
        eval(&t("  if a is somewhat ON then y is C"), &[0.25, 0.0]),
        vec![0.5]
    );
    assert_eq!(
        eval(&t("  if a is ON then y is C with 0.5"), &[0.5, 0.0]),
        vec![0.25]
    );
    assert_eq!(
        eval(&t("  if a is ON or b is ON then y is C"), &[0.5, 0.75]),
        vec![0.75]
    );
    assert_eq!(
        eval(&t("  if a is any and b is ON then y is C"), &[0.0, 0.75]),
        vec![0.75]
    );
    assert_eq!(
        eval(&t("  if a is ON then y is very C"), &[0.5, 0.0]),
        vec![0.25]
    );
}

#[test]
fn tables_are_send_sync_and_deterministic() {
    fn assert_send_sync<T: Send + Sync>() {}
    assert_send_sync::<Table>();
    let t = two_terms("centroid(exact)", "aggregation: max");
    let first = eval(&t, &[0.3, 0.8]);
    let handles: Vec<_> = (0..2)
        .map(|_| {
            let t = t.clone();
            std::thread::spawn(move || eval(&t, &[0.3, 0.8]))
        })
        .collect();
    for h in handles {
        assert_eq!(
            h.join()
                .expect("thread")
                .iter()
                .map(|v| v.to_bits())
                .collect::<Vec<_>>(),
            first.iter().map(|v| v.to_bits()).collect::<Vec<_>>()
        );
    }
}

#[test]
fn trace_reports_rule_degrees_and_the_aggregated_set() {
    let t = two_terms("centroid(exact)", "aggregation: max");
    let trace = t.trace(&[0.3, 0.8]).expect("trace");
    let degrees: Vec<f64> = trace.rules.iter().map(|r| r.degree).collect();
    assert_eq!(degrees, vec![0.3, 0.8]);
    let set = &trace.outputs[0].set;
    assert_eq!(set.len(), 101);
    let peak = set.iter().map(|p| p.1).fold(0.0, f64::max);
    assert_eq!(peak, 0.8);
    assert_eq!(trace.outputs[0].value, eval(&t, &[0.3, 0.8])[0]);
}

#[test]
fn wrong_slice_lengths_are_errors_not_panics() {
    let t = two_terms("centroid(exact)", "aggregation: max");
    let mut out = [0.0];
    assert!(t.eval(&[0.1], &mut out, &mut Scratch::new(&t)).is_err());
    let mut two = [0.0; 2];
    assert!(t
        .eval(&[0.1, 0.2], &mut two, &mut Scratch::new(&t))
        .is_err());
}
