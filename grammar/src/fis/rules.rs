//! One `[Rules]` line, `1 -2 0, 3 0 (0.5) : 1`, as a `.fuzz` rule: an index
//! per input then per output (0 "don't care", negative NOT, a fraction
//! fuzzylite's hedge code), the weight in parentheses, and the connection
//! (1 and, 2 or).

use super::lex::{number, Text};
use super::FisReading;
use crate::ast::{Conclusion, Expr, Hedge, Ident, Number, Proposition, Rule, Variable};
use crate::diagnostic::Diagnostic;

/// fuzzylite's tolerance for comparing codes (`Op::isEq`).
const EPS: f64 = 1e-6;

/// The variables a rule's indices refer to, in order.
pub(super) struct Scope<'a> {
    pub inputs: &'a [Variable],
    pub outputs: &'a [Variable],
    pub reading: FisReading,
}

/// What one index says.
enum Code {
    DontCare,
    Any,
    Term { index: usize, hedges: Vec<Hedge> },
}

/// Reads one rule line.
pub(super) fn rule(
    line: Text<'_>,
    scope: &Scope<'_>,
    warnings: &mut Vec<Diagnostic>,
) -> Result<Rule, Diagnostic> {
    let shape = || {
        Diagnostic::error(line.span, "a rule is written `INPUTS, OUTPUTS (WEIGHT) : CONNECTION`")
            .with_hint("for example `1 2, 3 (1) : 1`: an index per input, an index per output, the weight, 1 for and or 2 for or")
    };
    let (ins, rest) = line.text.split_once(',').ok_or_else(shape)?;
    let (outs_weight, connection) = rest.split_once(':').ok_or_else(shape)?;
    let (outs, weight) = outs_weight.split_once('(').ok_or_else(shape)?;
    let weight = weight.trim_end().strip_suffix(')').ok_or_else(shape)?;
    let (ins, outs) = (line.slice(ins).trim(), line.slice(outs).trim());
    let weight = number(line.slice(weight).trim())?;
    let or = connection_is_or(line.slice(connection).trim())?;
    let props = antecedent(ins, scope, warnings)?;
    let mut conclusions = consequent(outs, scope, warnings)?;
    if scope.reading == FisReading::Fuzzylite {
        accumulate_hedges(&mut conclusions);
    }
    let antecedent = match props.len() {
        1 => props.into_iter().next().map(Expr::Prop).ok_or_else(shape)?,
        _ if or => Expr::Or(props.into_iter().map(Expr::Prop).collect()),
        _ => Expr::And(props.into_iter().map(Expr::Prop).collect()),
    };
    Ok(Rule {
        label: None,
        antecedent,
        conclusions,
        weight: (weight.value != 1.0).then_some(weight),
        span: line.span,
    })
}

fn connection_is_or(t: Text<'_>) -> Result<bool, Diagnostic> {
    let n = number(t)?;
    match n.value {
        1.0 => Ok(false),
        2.0 => Ok(true),
        _ => Err(Diagnostic::error(
            t.span,
            format!("unknown connection `{}` (1 is and, 2 is or)", t.text),
        )),
    }
}

fn tokens<'a>(t: Text<'a>) -> Vec<Text<'a>> {
    t.text.split_whitespace().map(|w| t.slice(w)).collect()
}

fn count_error(t: Text<'_>, what: &str, expected: usize, found: usize) -> Diagnostic {
    Diagnostic::error(
        t.span,
        format!("expected {expected} {what} indices (one per {what}), found {found}"),
    )
}

fn antecedent(
    ins: Text<'_>,
    scope: &Scope<'_>,
    warnings: &mut Vec<Diagnostic>,
) -> Result<Vec<Proposition>, Diagnostic> {
    let words = tokens(ins);
    if words.len() != scope.inputs.len() {
        return Err(count_error(ins, "input", scope.inputs.len(), words.len()));
    }
    let mut props = Vec::new();
    for (w, v) in words.iter().zip(scope.inputs) {
        let term = match code(*w, v, scope.reading, warnings)? {
            Code::DontCare => continue,
            Code::Any => None,
            Code::Term { index, hedges } => Some((index, hedges)),
        };
        let (term, hedges) = match term {
            Some((i, h)) => (Some(ident(&v.terms[i].name.name, w)), h),
            None => (None, Vec::new()),
        };
        props.push(Proposition {
            var: ident(&v.name.name, w),
            hedges,
            term,
            span: w.span,
        });
    }
    if props.is_empty() {
        return Err(Diagnostic::error(
            ins.span,
            "this rule has no condition: every input index is 0",
        )
        .with_hint("neither MATLAB nor fuzzylite evaluates a rule without a condition"));
    }
    Ok(props)
}

fn consequent(
    outs: Text<'_>,
    scope: &Scope<'_>,
    warnings: &mut Vec<Diagnostic>,
) -> Result<Vec<Conclusion>, Diagnostic> {
    let words = tokens(outs);
    if words.len() != scope.outputs.len() {
        return Err(count_error(
            outs,
            "output",
            scope.outputs.len(),
            words.len(),
        ));
    }
    let mut conclusions = Vec::new();
    for (w, v) in words.iter().zip(scope.outputs) {
        let (index, hedges) = match code(*w, v, scope.reading, warnings)? {
            Code::DontCare => continue,
            Code::Any => {
                return Err(Diagnostic::error(
                    w.span,
                    "`any` (code 0.99) cannot be concluded",
                ))
            }
            Code::Term { index, hedges } => (index, hedges),
        };
        if hedges.contains(&Hedge::Not) && scope.reading == FisReading::Matlab {
            return Err(Diagnostic::error(
                w.span,
                format!(
                    "a negative output index is MATLAB's NOT of `{}`'s membership function, which .fuzz cannot conclude",
                    v.name.name
                ),
            )
            .with_hint("fuzzylite reads it as `not` on the rule's degree (--fis-reading fuzzylite)"));
        }
        conclusions.push(Conclusion {
            var: ident(&v.name.name, w),
            hedges,
            term: ident(&v.terms[index].name.name, w),
            span: w.span,
        });
    }
    if conclusions.is_empty() {
        return Err(Diagnostic::error(
            outs.span,
            "this rule concludes nothing: every output index is 0",
        ));
    }
    Ok(conclusions)
}

/// Decodes one index: sign NOT, whole part the term (1-based), fraction
/// fuzzylite's hedge code.
fn code(
    w: Text<'_>,
    v: &Variable,
    reading: FisReading,
    warnings: &mut Vec<Diagnostic>,
) -> Result<Code, Diagnostic> {
    let n: Number = number(w)?;
    if !n.value.is_finite() {
        return Err(Diagnostic::error(
            w.span,
            format!("`{}` is not an index", w.text),
        ));
    }
    if n.value.abs() < EPS {
        return Ok(Code::DontCare);
    }
    let whole = n.value.abs().floor();
    let fraction = n.value.abs() - whole;
    let mut hedges = Vec::new();
    if n.value < 0.0 {
        hedges.push(Hedge::Not);
    }
    let near = |x: f64| (fraction - x).abs() < EPS;
    let any = near(0.99);
    match () {
        _ if near(0.0) => {}
        _ if near(0.01) => hedges.push(Hedge::Seldom),
        _ if near(0.05) => hedges.push(Hedge::Somewhat),
        _ if near(0.2) => hedges.push(Hedge::Very),
        _ if near(0.3) => hedges.push(Hedge::Extremely),
        _ if near(0.4) => hedges.extend([Hedge::Very, Hedge::Very]),
        _ if any => {}
        _ => {
            return Err(Diagnostic::error(
                w.span,
                format!("`{}` is not a term index", w.text),
            )
            .with_hint("an index is a whole number; fuzzylite's hedge codes add .01 seldom, .05 somewhat, .2 very, .3 extremely, .4 very very, and 0.99 is any"))
        }
    }
    if !near(0.0) && reading == FisReading::Matlab {
        warnings.push(Diagnostic::warning(
            w.span,
            format!(
                "`{}` carries fuzzylite's hedge code; MATLAB indices are whole numbers",
                w.text
            ),
        ));
    }
    if any {
        return if whole == 0.0 && n.value > 0.0 {
            Ok(Code::Any)
        } else {
            Err(Diagnostic::error(
                w.span,
                format!("`{}`: fuzzylite's `any` is written 0.99", w.text),
            ))
        };
    }
    let count = v.terms.len();
    if whole < 1.0 || whole > count as f64 {
        return Err(Diagnostic::error(
            w.span,
            format!(
                "index {} is out of range: `{}` has {count} membership function{}",
                w.text,
                v.name.name,
                if count == 1 { "" } else { "s" }
            ),
        ));
    }
    Ok(Code::Term {
        index: whole as usize - 1,
        hedges,
    })
}

/// fuzzylite reads a FIS rule as text, `then a is very X and b is Y`, and
/// applies conclusion hedges to one running degree, so each conclusion
/// also carries the hedges of those before it; `.fuzz` hedges apply to
/// their own conclusion, so they are written out in full.
fn accumulate_hedges(conclusions: &mut [Conclusion]) {
    let mut before: Vec<Hedge> = Vec::new();
    for c in conclusions {
        let own = c.hedges.clone();
        c.hedges.extend(before.iter().copied());
        let mut next = own;
        next.extend(before);
        before = next;
    }
}

fn ident(name: &str, at: &Text<'_>) -> Ident {
    Ident {
        name: name.to_string(),
        span: at.span,
    }
}
