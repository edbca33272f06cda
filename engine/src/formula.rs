//! Formula terms (`function(...)`): checked and compiled into a postfix
//! program over a fixed-size stack, so evaluating one never allocates.
//!
//! The function names are fuzzylite's, so imported FLL formulas keep working.

use flexnav_grammar::ast::{BinaryOp, Formula};
use flexnav_grammar::{did_you_mean, format_f64, Diagnostic};

/// Deepest stack a formula may need; deeper ones are rejected by the checker.
pub const MAX_DEPTH: usize = 32;

/// One step of a compiled formula.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum FormulaOp {
    /// Push a constant.
    Const(f64),
    /// Push the variable's own value (`x`).
    X,
    /// Push the current value of variable `n` (inputs, then outputs).
    Value(u32),
    /// Negate the top.
    Neg,
    /// Pop two, push the result.
    Binary(BinaryOp),
    /// Apply a one-argument function to the top.
    Call1(Fn1),
    /// Pop two, push a two-argument function of them.
    Call2(Fn2),
}

/// One-argument functions.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[allow(missing_docs)]
pub enum Fn1 {
    Sin,
    Cos,
    Tan,
    Asin,
    Acos,
    Atan,
    Sinh,
    Cosh,
    Tanh,
    Exp,
    Log,
    Log10,
    Sqrt,
    Abs,
    Floor,
    Ceil,
    Round,
}

/// Two-argument functions; the comparisons give 1 or 0.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[allow(missing_docs)]
pub enum Fn2 {
    Pow,
    Atan2,
    Fmod,
    Min,
    Max,
    Lt,
    Le,
    Gt,
    Ge,
    Eq,
    Neq,
}

const FN1: &[(&str, Fn1)] = &[
    ("sin", Fn1::Sin),
    ("cos", Fn1::Cos),
    ("tan", Fn1::Tan),
    ("asin", Fn1::Asin),
    ("acos", Fn1::Acos),
    ("atan", Fn1::Atan),
    ("sinh", Fn1::Sinh),
    ("cosh", Fn1::Cosh),
    ("tanh", Fn1::Tanh),
    ("exp", Fn1::Exp),
    ("log", Fn1::Log),
    ("log10", Fn1::Log10),
    ("sqrt", Fn1::Sqrt),
    ("fabs", Fn1::Abs),
    ("abs", Fn1::Abs),
    ("floor", Fn1::Floor),
    ("ceil", Fn1::Ceil),
    ("round", Fn1::Round),
];

const FN2: &[(&str, Fn2)] = &[
    ("pow", Fn2::Pow),
    ("atan2", Fn2::Atan2),
    ("fmod", Fn2::Fmod),
    ("min", Fn2::Min),
    ("max", Fn2::Max),
    ("lt", Fn2::Lt),
    ("le", Fn2::Le),
    ("gt", Fn2::Gt),
    ("ge", Fn2::Ge),
    ("eq", Fn2::Eq),
    ("neq", Fn2::Neq),
];

/// Compiles a formula; `lookup` resolves a variable name to its value index.
pub fn compile(
    f: &Formula,
    lookup: &dyn Fn(&str) -> Option<u32>,
    out: &mut Vec<FormulaOp>,
    errors: &mut Vec<Diagnostic>,
) -> usize {
    match f {
        Formula::Number(v, span) => {
            // The grammar has no `inf`, but `1e999` overflows to it; such a
            // constant could only make the formula non-finite.
            if !v.is_finite() {
                errors.push(Diagnostic::error(
                    *span,
                    format!("formula constant {} is not finite", format_f64(*v)),
                ));
            }
            out.push(FormulaOp::Const(*v));
            1
        }
        Formula::Var(v) if v.name == "x" => {
            out.push(FormulaOp::X);
            1
        }
        Formula::Var(v) => {
            match lookup(&v.name) {
                Some(i) => out.push(FormulaOp::Value(i)),
                None => {
                    errors.push(Diagnostic::error(v.span, format!("unknown variable `{}` in formula", v.name)).with_hint("a formula reads `x` (the term's own variable) and the names of declared variables"));
                    out.push(FormulaOp::Const(f64::NAN));
                }
            }
            1
        }
        Formula::Neg(inner, _) => {
            let d = compile(inner, lookup, out, errors);
            out.push(FormulaOp::Neg);
            d
        }
        Formula::Binary(op, a, b, _) => {
            let da = compile(a, lookup, out, errors);
            let db = compile(b, lookup, out, errors);
            out.push(FormulaOp::Binary(*op));
            da.max(db + 1)
        }
        Formula::Call(name, args, span) => compile_call(name, args, *span, lookup, out, errors),
        Formula::Chain(first, rest, _) => {
            // A loop, not a recursion per term: the running value stays on
            // the stack while each operand is computed above it.
            let mut depth = compile(first, lookup, out, errors);
            for (op, rhs) in rest {
                depth = depth.max(compile(rhs, lookup, out, errors) + 1);
                out.push(FormulaOp::Binary(*op));
            }
            depth
        }
    }
}

fn compile_call(
    name: &flexnav_grammar::ast::Ident,
    args: &[Formula],
    span: flexnav_grammar::Span,
    lookup: &dyn Fn(&str) -> Option<u32>,
    out: &mut Vec<FormulaOp>,
    errors: &mut Vec<Diagnostic>,
) -> usize {
    let f1 = FN1.iter().find(|(n, _)| *n == name.name).map(|(_, f)| *f);
    let f2 = FN2.iter().find(|(n, _)| *n == name.name).map(|(_, f)| *f);
    let arity = if f1.is_some() {
        1
    } else if f2.is_some() {
        2
    } else {
        0
    };
    if arity == 0 {
        let names = FN1
            .iter()
            .map(|(n, _)| *n)
            .chain(FN2.iter().map(|(n, _)| *n));
        let mut d = Diagnostic::error(name.span, format!("unknown function `{}`", name.name));
        if let Some(s) = did_you_mean(&name.name, names) {
            d = d.with_hint(format!("did you mean `{s}`?"));
        }
        errors.push(d);
        out.push(FormulaOp::Const(f64::NAN));
        return 1;
    }
    if args.len() != arity {
        errors.push(Diagnostic::error(
            span,
            format!(
                "`{}` takes {arity} argument(s), found {}",
                name.name,
                args.len()
            ),
        ));
        out.push(FormulaOp::Const(f64::NAN));
        return 1;
    }
    let mut depth = 0;
    for (i, a) in args.iter().enumerate() {
        depth = depth.max(compile(a, lookup, out, errors) + i);
    }
    out.push(match (f1, f2) {
        (Some(f), _) => FormulaOp::Call1(f),
        (_, Some(f)) => FormulaOp::Call2(f),
        _ => FormulaOp::Const(f64::NAN),
    });
    depth
}

/// Evaluates a compiled formula at `x` with the current variable values.
/// A variable index beyond `values` reads NaN (no values while sampling at compile time).
pub fn eval(code: &[FormulaOp], x: f64, values: &[f64]) -> f64 {
    let mut stack = [0.0f64; MAX_DEPTH];
    let mut top = 0usize;
    for op in code {
        match *op {
            FormulaOp::Const(v) => push(&mut stack, &mut top, v),
            FormulaOp::X => push(&mut stack, &mut top, x),
            FormulaOp::Value(i) => push(
                &mut stack,
                &mut top,
                values.get(i as usize).copied().unwrap_or(f64::NAN),
            ),
            FormulaOp::Neg => apply1(&mut stack, top, |a| -a),
            FormulaOp::Call1(f) => apply1(&mut stack, top, |a| call1(f, a)),
            FormulaOp::Binary(op) => apply2(&mut stack, &mut top, |a, b| binary(op, a, b)),
            FormulaOp::Call2(f) => apply2(&mut stack, &mut top, |a, b| call2(f, a, b)),
        }
    }
    if top == 0 {
        f64::NAN
    } else {
        stack[top - 1]
    }
}

fn push(stack: &mut [f64; MAX_DEPTH], top: &mut usize, v: f64) {
    if *top < MAX_DEPTH {
        stack[*top] = v;
        *top += 1;
    }
}

fn apply1(stack: &mut [f64; MAX_DEPTH], top: usize, f: impl Fn(f64) -> f64) {
    if top > 0 {
        stack[top - 1] = f(stack[top - 1]);
    }
}

fn apply2(stack: &mut [f64; MAX_DEPTH], top: &mut usize, f: impl Fn(f64, f64) -> f64) {
    if *top >= 2 {
        stack[*top - 2] = f(stack[*top - 2], stack[*top - 1]);
        *top -= 1;
    }
}

fn binary(op: BinaryOp, a: f64, b: f64) -> f64 {
    match op {
        BinaryOp::Add => a + b,
        BinaryOp::Sub => a - b,
        BinaryOp::Mul => a * b,
        BinaryOp::Div => a / b,
        BinaryOp::Mod => remainder(a, b),
        BinaryOp::Pow => a.powf(b),
    }
}

/// pyfuzzylite's `%` (numpy's `remainder`, Python's `%`): the remainder
/// with the divisor's sign, `-1 % 3` is 2 (`fmod` keeps the dividend's,
/// -1). A zero remainder takes the divisor's sign too, as numpy's does.
fn remainder(a: f64, b: f64) -> f64 {
    let r = a % b;
    if r == 0.0 {
        0.0f64.copysign(b)
    } else if (r < 0.0) != (b < 0.0) {
        r + b
    } else {
        r
    }
}

/// pyfuzzylite's `min` and `max` are Python's builtins: the first argument
/// unless the second is strictly smaller (larger), so a NaN first argument
/// is kept and a NaN second one dropped.
fn first_unless(a: f64, b: f64, replaces: bool) -> f64 {
    if replaces {
        b
    } else {
        a
    }
}

/// pyfuzzylite's `eq`: equal, or both NaN (`ge`, `le` and `neq` follow it).
fn same(a: f64, b: f64) -> bool {
    a == b || (a.is_nan() && b.is_nan())
}

fn call1(f: Fn1, a: f64) -> f64 {
    match f {
        Fn1::Sin => a.sin(),
        Fn1::Cos => a.cos(),
        Fn1::Tan => a.tan(),
        Fn1::Asin => a.asin(),
        Fn1::Acos => a.acos(),
        Fn1::Atan => a.atan(),
        Fn1::Sinh => a.sinh(),
        Fn1::Cosh => a.cosh(),
        Fn1::Tanh => a.tanh(),
        Fn1::Exp => a.exp(),
        Fn1::Log => a.ln(),
        Fn1::Log10 => a.log10(),
        Fn1::Sqrt => a.sqrt(),
        Fn1::Abs => a.abs(),
        Fn1::Floor => a.floor(),
        Fn1::Ceil => a.ceil(),
        // numpy's round: halves to even (2.5 -> 2).
        Fn1::Round => a.round_ties_even(),
    }
}

fn call2(f: Fn2, a: f64, b: f64) -> f64 {
    let truth = |c: bool| f64::from(u8::from(c));
    match f {
        Fn2::Pow => a.powf(b),
        Fn2::Atan2 => a.atan2(b),
        Fn2::Fmod => a % b,
        Fn2::Min => first_unless(a, b, b < a),
        Fn2::Max => first_unless(a, b, b > a),
        Fn2::Lt => truth(a < b),
        Fn2::Le => truth(a <= b || same(a, b)),
        Fn2::Gt => truth(a > b),
        Fn2::Ge => truth(a >= b || same(a, b)),
        Fn2::Eq => truth(same(a, b)),
        Fn2::Neq => truth(!same(a, b)),
    }
}

/// Whether the formula reads any variable other than `x`.
pub fn reads_variables(code: &[FormulaOp]) -> bool {
    code.iter().any(|op| matches!(op, FormulaOp::Value(_)))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn run(src: &str, x: f64, values: &[f64]) -> f64 {
        let text = format!("input a [0, 1]\n  T = function({src})\n");
        let file = flexnav_grammar::parse(&text).expect("parses");
        let term = match &file.items[0] {
            flexnav_grammar::ast::Item::Variable(v) => v.terms[0].clone(),
            flexnav_grammar::ast::Item::Rules(_) => unreachable!(),
        };
        let mut code = Vec::new();
        let mut errors = Vec::new();
        compile(
            term.formula.as_ref().expect("formula"),
            &|n| (n == "a").then_some(0),
            &mut code,
            &mut errors,
        );
        assert!(errors.is_empty(), "{errors:?}");
        eval(&code, x, values)
    }

    #[test]
    fn precedence_and_functions() {
        assert_eq!(run("1 + 2 * 3", 0.0, &[]), 7.0);
        assert_eq!(run("-x ^ 2", 3.0, &[]), -9.0);
        assert_eq!(run("2 ^ 3 ^ 2", 0.0, &[]), 512.0);
        assert_eq!(run("(1 + 2) * 3 - 4 / 2", 0.0, &[]), 7.0);
        assert_eq!(run("fabs(a - x)", 0.25, &[1.0]), 0.75);
        assert_eq!(run("lt(x, 0.5) * 2 + ge(x, 0.5)", 0.25, &[]), 2.0);
        assert!((run("sin(x) / x", 0.5, &[]) - 0.5f64.sin() / 0.5).abs() < 1e-16);
        assert!(run("sin(x) / x", 0.0, &[]).is_nan());
    }
}
