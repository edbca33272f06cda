//! Moving the spans of a sub-parsed fragment to where it sits in its file
//! (importers parse one rule or formula at a time).

use crate::ast::{Conclusion, Expr, Formula, Ident, Number, Proposition, Rule};
use crate::span::Span;

/// Where a byte of the parsed fragment sits in the file.
pub(crate) type Map<'a> = &'a dyn Fn(usize) -> usize;

fn span(s: &mut Span, by: Map<'_>) {
    *s = Span::new(by(s.start), by(s.end));
}

fn ident(i: &mut Ident, by: Map<'_>) {
    span(&mut i.span, by);
}

fn number(n: &mut Number, by: Map<'_>) {
    span(&mut n.span, by);
}

/// Moves a rule's spans; `by` maps each byte of the fragment (which need not
/// be a verbatim slice of the file: the FLL reader escapes keyword names).
pub(crate) fn rule_mapped(r: &mut Rule, by: Map<'_>) {
    span(&mut r.span, by);
    if let Some(l) = &mut r.label {
        ident(l, by);
    }
    expr(&mut r.antecedent, by);
    r.conclusions.iter_mut().for_each(|c| conclusion(c, by));
    if let Some(w) = &mut r.weight {
        number(w, by);
    }
}

fn expr(e: &mut Expr, by: Map<'_>) {
    match e {
        Expr::And(ops) | Expr::Or(ops) => ops.iter_mut().for_each(|o| expr(o, by)),
        Expr::Prop(p) => proposition(p, by),
    }
}

fn proposition(p: &mut Proposition, by: Map<'_>) {
    span(&mut p.span, by);
    ident(&mut p.var, by);
    if let Some(t) = &mut p.term {
        ident(t, by);
    }
}

fn conclusion(c: &mut Conclusion, by: Map<'_>) {
    span(&mut c.span, by);
    ident(&mut c.var, by);
    ident(&mut c.term, by);
}

pub(crate) fn formula_mapped(f: &mut Formula, by: Map<'_>) {
    match f {
        Formula::Number(_, s) => span(s, by),
        Formula::Var(v) => ident(v, by),
        Formula::Neg(inner, s) => {
            span(s, by);
            formula_mapped(inner, by);
        }
        Formula::Binary(_, a, b, s) => {
            span(s, by);
            formula_mapped(a, by);
            formula_mapped(b, by);
        }
        Formula::Call(name, args, s) => {
            span(s, by);
            ident(name, by);
            args.iter_mut().for_each(|a| formula_mapped(a, by));
        }
        Formula::Chain(first, rest, s) => {
            span(s, by);
            formula_mapped(first, by);
            rest.iter_mut().for_each(|(_, r)| formula_mapped(r, by));
        }
    }
}
