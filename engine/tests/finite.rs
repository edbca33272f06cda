//! Non-finite constants are refused where they are written, and a formula
//! term with no finite value in its range is an error.

use flexnav_engine::check;

/// The rendered errors of a file that must not check.
fn errors(source: &str) -> String {
    let file = flexnav_grammar::parse(source).expect("parses");
    let checked = check(&file);
    assert!(checked.model.is_none(), "accepted:\n{source}");
    flexnav_grammar::render(&checked.diagnostics, "t.fuzz", source)
}

/// `t.fuzz:LINE:COL` of `needle`, the first one after `after`, in `source`:
/// where a diagnostic about it must point.
fn at(source: &str, after: &str, needle: &str) -> String {
    let from = source.find(after).expect("anchor") + after.len();
    let offset = from + source[from..].find(needle).expect("needle");
    let (line, col) = flexnav_grammar::LineIndex::new(source).line_col(source, offset);
    format!("t.fuzz:{line}:{col}")
}

fn model(term: &str, fallback: &str) -> String {
    format!(
        "input u [0, 10]\n  A = {term}\n\noutput y [0, 1]\n  LO = triangle(0, 0, 1)\n  \
         defuzzify centroid(exact)\n  aggregation max\n  no rule fired => {fallback}\n\n\
         rules\n  if u is A then y is LO\n"
    )
}

#[test]
fn infinite_fallback_is_an_error_at_the_value() {
    for v in ["inf", "-inf", "1e999"] {
        let source = model("triangle(0, 5, 10)", v);
        let expected = format!(
            "{}: error: the `no rule fired` value must be finite",
            at(&source, "=> ", v)
        );
        let text = errors(&source);
        assert!(text.contains(&expected), "{expected}\n{text}");
    }
    let source = model("triangle(0, 5, 10)", "hold else inf");
    let expected = format!(
        "{}: error: the `no rule fired` value",
        at(&source, "else ", "inf")
    );
    let text = errors(&source);
    assert!(text.contains(&expected), "{expected}\n{text}");
}

#[test]
fn height_zero_and_above_one_are_errors() {
    for h in ["0", "-0.5", "1.5", "inf"] {
        let source = model(&format!("triangle(0, 5, 10) height {h}"), "0");
        let expected = format!("{}: error: height", at(&source, "height ", h));
        let text = errors(&source);
        assert!(text.contains(&expected), "{expected}\n{text}");
        assert!(text.contains("is outside (0, 1]"), "{h}: {text}");
    }
}

#[test]
fn formula_without_a_finite_value_is_an_error() {
    for f in [
        "function(1 / 0)",
        "function(log(-1 - x))",
        "function(sqrt(-1))",
    ] {
        let source = model(f, "0");
        let expected = format!(
            "{}: error: formula of term `A` is not finite anywhere in the range [0, 10] of `u`",
            at(&source, "A = ", "function")
        );
        let text = errors(&source);
        assert!(text.contains(&expected), "{expected}\n{text}");
    }
}

#[test]
fn formula_with_an_overflowing_constant_is_an_error() {
    let source = model("function(x * 1e999)", "0");
    let expected = format!(
        "{}: error: formula constant inf is not finite",
        at(&source, "A = ", "1e999")
    );
    let text = errors(&source);
    assert!(text.contains(&expected), "{expected}\n{text}");
    // One walk reports it: no second error for the same constant, and the
    // formula that cannot compile is not also sampled over its range.
    assert_eq!(text.matches("error:").count(), 1, "{text}");
}

#[test]
fn formula_finite_somewhere_and_infinite_shape_shoulders_still_check() {
    for term in ["function(1 / (x - 5))", "trapezoid(-inf, -inf, 2, 8)"] {
        let file = flexnav_grammar::parse(&model(term, "0")).expect("parses");
        let checked = check(&file);
        assert!(checked.model.is_some(), "{term}: {:?}", checked.diagnostics);
    }
}
