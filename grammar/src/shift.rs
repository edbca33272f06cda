//! Moving the spans of a sub-parsed fragment to where it sits in its file
//! (importers parse one rule or formula at a time).

use crate::ast::{Conclusion, Expr, Formula, Ident, Number, Proposition, Rule};
use crate::span::Span;

fn span(s: &mut Span, by: usize) {
    *s = s.shifted(by);
}

fn ident(i: &mut Ident, by: usize) {
    span(&mut i.span, by);
}

fn number(n: &mut Number, by: usize) {
    span(&mut n.span, by);
}

pub(crate) fn rule(r: &mut Rule, by: usize) {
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

fn expr(e: &mut Expr, by: usize) {
    match e {
        Expr::And(ops) | Expr::Or(ops) => ops.iter_mut().for_each(|o| expr(o, by)),
        Expr::Prop(p) => proposition(p, by),
    }
}

fn proposition(p: &mut Proposition, by: usize) {
    span(&mut p.span, by);
    ident(&mut p.var, by);
    if let Some(t) = &mut p.term {
        ident(t, by);
    }
}

fn conclusion(c: &mut Conclusion, by: usize) {
    span(&mut c.span, by);
    ident(&mut c.var, by);
    ident(&mut c.term, by);
}

pub(crate) fn formula(f: &mut Formula, by: usize) {
    match f {
        Formula::Number(_, s) => span(s, by),
        Formula::Var(v) => ident(v, by),
        Formula::Neg(inner, s) => {
            span(s, by);
            formula(inner, by);
        }
        Formula::Binary(_, a, b, s) => {
            span(s, by);
            formula(a, by);
            formula(b, by);
        }
        Formula::Call(name, args, s) => {
            span(s, by);
            ident(name, by);
            args.iter_mut().for_each(|a| formula(a, by));
        }
        Formula::Chain(first, rest, s) => {
            span(s, by);
            formula(first, by);
            rest.iter_mut().for_each(|(_, r)| formula(r, by));
        }
    }
}
