//! Constants must be numbers: a non-finite fallback or height (`inf`, or
//! `1e999` which reads as infinity) would only ever produce non-finite
//! outputs, so it is refused where it is written. Formula constants are
//! refused where formulas are compiled (`crate::formula::compile`), the one
//! walk over a formula's tree.

use super::Context;
use flexnav_grammar::ast::{Fallback, Number, TermDecl, Variable};
use flexnav_grammar::{format_f64, Diagnostic};

/// A term's height scales its membership; 0 would make a term that never
/// fires, and above 1 is not a membership.
pub(super) fn height(cx: &mut Context, t: &TermDecl) {
    let Some(h) = &t.height else { return };
    if !(h.value > 0.0 && h.value <= 1.0) {
        cx.push(
            Diagnostic::error(
                h.span,
                format!(
                    "height {} of term `{}` is outside (0, 1]",
                    format_f64(h.value),
                    t.name.name
                ),
            )
            .with_hint("a height is a membership degree above 0; drop a term that never fires"),
        );
    }
}

/// `no rule fired => VALUE` must name a finite value (`nan` says NaN outright).
pub(super) fn fallback(cx: &mut Context, f: &Fallback) {
    if let Fallback::Value(n) = f {
        not_finite(cx, n, "the `no rule fired` value");
    }
}

fn not_finite(cx: &mut Context, n: &Number, what: &str) {
    if !n.value.is_finite() {
        cx.push(
            Diagnostic::error(
                n.span,
                format!("{what} must be finite, found {}", format_f64(n.value)),
            )
            .with_hint("write a finite number (`nan` and `hold` say \"no value\")"),
        );
    }
}

/// A formula in `x` alone that is NaN or infinite at every sampled point of
/// its variable's range is a term with no membership anywhere. Formulas that
/// read other variables depend on their values and are left to evaluation.
pub(super) fn formula_values(
    cx: &mut Context,
    v: &Variable,
    t: &TermDecl,
    code: &[crate::formula::FormulaOp],
) {
    let (min, max) = (v.min.value, v.max.value);
    if crate::formula::reads_variables(code) || !(min.is_finite() && max.is_finite()) {
        return;
    }
    let finite_somewhere =
        super::range_points(min, max).any(|x| crate::formula::eval(code, x, &[]).is_finite());
    if !finite_somewhere {
        cx.push(
            Diagnostic::error(
                t.args_span,
                format!(
                    "formula of term `{}` is not finite anywhere in the range [{}, {}] of `{}`",
                    t.name.name,
                    format_f64(min),
                    format_f64(max),
                    v.name.name
                ),
            )
            .with_hint(format!(
                "it is NaN or infinite at all {} sampled points",
                super::RANGE_SAMPLES + 1
            )),
        );
    }
}
