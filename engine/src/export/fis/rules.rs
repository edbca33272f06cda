//! A rule as a FIS rule line: an index per input and per output, the
//! weight, the connection. A FIS rule is a flat `and` or `or` of inputs,
//! each input at most once; hedges other than `not` exist only as
//! fuzzylite's codes.

use super::FisExportError;
use crate::model::{ConclusionModel, Condition, Model, RuleModel, VarRef};
use flexnav_grammar::ast::Hedge;
use flexnav_grammar::{format_f64, FisReading};

/// One rule line, or why it cannot be one (with the rule's span).
pub(super) fn rule(
    model: &Model,
    r: &RuleModel,
    reading: FisReading,
) -> Result<String, FisExportError> {
    line(model, r, reading).map_err(|why| FisExportError {
        message: format!("rule `{}`: {why}", r.label),
        span: Some(r.span),
    })
}

fn line(model: &Model, r: &RuleModel, reading: FisReading) -> Result<String, String> {
    let (props, or) = match &r.antecedent {
        Condition::And(ops) => (ops.as_slice(), false),
        Condition::Or(ops) => (ops.as_slice(), true),
        one @ Condition::Prop { .. } => (std::slice::from_ref(one), false),
    };
    let mut inputs = vec![None; model.inputs.len()];
    for p in props {
        let Condition::Prop { var, term, hedges } = p else {
            return Err("its condition nests `and` inside `or` (or the reverse), which a .fis rule cannot say".into());
        };
        let VarRef::Input(i) = *var else {
            return Err(
                "its condition reads an output (a chained rule), which a .fis rule cannot say"
                    .into(),
            );
        };
        if inputs[i].is_some() {
            return Err(format!(
                "its condition names `{}` twice; a .fis rule has one index per input",
                model.inputs[i].name
            ));
        }
        inputs[i] = Some(proposition(*term, hedges, or, reading)?);
    }
    if inputs.iter().all(|c| c.as_deref().is_none_or(|c| c == "0")) {
        return Err(
            "its condition says nothing a .fis rule can hold (every input would be 0)".into(),
        );
    }
    let outputs = conclusions(model, &r.conclusions, reading)?;
    let ins: Vec<String> = inputs
        .into_iter()
        .map(|c| c.unwrap_or("0".into()))
        .collect();
    Ok(format!(
        "{}, {} ({}) : {}",
        ins.join(" "),
        outputs.join(" "),
        format_f64(r.weight),
        if or { 2 } else { 1 }
    ))
}

/// An input's index: negative for `not`, fuzzylite's hedge codes after the
/// point, `any` as 0 (MATLAB: only where "don't care" means the same, in an
/// `and`) or fuzzylite's 0.99.
fn proposition(
    term: Option<usize>,
    hedges: &[Hedge],
    or: bool,
    reading: FisReading,
) -> Result<String, String> {
    let Some(t) = term else {
        return match (reading, or) {
            (FisReading::Fuzzylite, _) if hedges.is_empty() => Ok("0.99".into()),
            (FisReading::Matlab, false) if hedges.is_empty() => Ok("0".into()),
            _ => Err("`any` cannot be written here in a .fis rule".into()),
        };
    };
    code(t, hedges, reading)
}

fn code(term: usize, hedges: &[Hedge], reading: FisReading) -> Result<String, String> {
    let (negated, rest) = match hedges {
        [Hedge::Not, rest @ ..] => (true, rest),
        rest => (false, rest),
    };
    let fraction = match rest {
        [] => 0.0,
        _ if reading == FisReading::Matlab => {
            return Err(format!(
                "hedge `{}` has no MATLAB counterpart",
                hedge_words(hedges)
            ))
        }
        [Hedge::Seldom] => 0.01,
        [Hedge::Somewhat] => 0.05,
        [Hedge::Very] => 0.2,
        [Hedge::Extremely] => 0.3,
        [Hedge::Very, Hedge::Very] => 0.4,
        _ => {
            return Err(format!(
                "hedges `{}` have no fuzzylite hedge code",
                hedge_words(hedges)
            ))
        }
    };
    let magnitude = format_f64(term as f64 + 1.0 + fraction);
    Ok(if negated {
        format!("-{magnitude}")
    } else {
        magnitude
    })
}

fn hedge_words(hedges: &[Hedge]) -> String {
    hedges
        .iter()
        .map(|h| h.keyword())
        .collect::<Vec<_>>()
        .join(" ")
}

/// An index per output. MATLAB's negative output index complements the
/// output's set, which is not `.fuzz`'s `not` on the degree, so MATLAB gets
/// no hedges at all; fuzzylite accumulates a rule's conclusion hedges, so
/// each conclusion is written with only the hedges it adds to the one before.
fn conclusions(
    model: &Model,
    list: &[ConclusionModel],
    reading: FisReading,
) -> Result<Vec<String>, String> {
    let mut out = vec!["0".to_string(); model.outputs.len()];
    let mut before: &[Hedge] = &[];
    for c in list {
        let name = &model.outputs[c.output].var.name;
        if out[c.output] != "0" {
            return Err(format!(
                "it concludes `{name}` twice; a .fis rule has one index per output"
            ));
        }
        if reading == FisReading::Matlab && !c.hedges.is_empty() {
            return Err(format!(
                "its conclusion on `{name}` has hedge `{}`, which MATLAB cannot say",
                hedge_words(&c.hedges)
            ));
        }
        let Some(own) = c.hedges.strip_suffix(before) else {
            return Err(
                "its conclusions' hedges do not nest the way fuzzylite accumulates them".into(),
            );
        };
        out[c.output] = code(c.term, own, reading)?;
        before = &c.hedges;
    }
    Ok(out)
}
