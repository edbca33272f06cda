//! Model -> MATLAB FIS (`.fis`), for one of the two readings of a FIS file
//! (see `flexnav_grammar::FisReading`): for MATLAB's, only what `evalfis`
//! computes the same way (its membership types, 101-point sampling, the
//! range midpoint when no rule fires); for fuzzylite's, also fuzzylite's
//! membership types, hedge codes and output keys, as its FIS importer reads
//! them. What the target cannot say is an error naming the construct (and,
//! for a rule, where it is).

mod rules;
mod terms;

use crate::model::{BlockModel, Defuzz, IntegralMethod, Model, OutputModel, Scheme, VarModel};
use crate::ops::{Activation, SNorm, TNorm};
use flexnav_grammar::{format_f64, FisReading, Span, FUZZYLITE_RESOLUTION, MATLAB_POINTS};
use std::fmt::{self, Write};

/// Why a model could not be written as a `.fis`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct FisExportError {
    /// What could not be represented.
    pub message: String,
    /// Where, when it is one rule (a span into the model's source).
    pub span: Option<Span>,
}

impl fmt::Display for FisExportError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.message)
    }
}

impl std::error::Error for FisExportError {}

fn refuse(message: impl Into<String>) -> FisExportError {
    FisExportError {
        message: message.into(),
        span: None,
    }
}

/// Writes a model as a `.fis` file that `reading` evaluates as this engine does.
pub fn to_fis(model: &Model, reading: FisReading) -> Result<String, FisExportError> {
    let block = one_block(model)?;
    let kind = system_type(model, reading)?;
    let mut rule_lines = Vec::new();
    for b in &model.blocks {
        for r in &b.rules {
            rule_lines.push(rules::rule(model, r, reading)?);
        }
    }
    let mut out = String::new();
    system(&mut out, model, block, kind, reading, rule_lines.len())?;
    for (i, v) in model.inputs.iter().enumerate() {
        variable(&mut out, "Input", i, v, reading)?;
        out.push('\n');
    }
    for (i, o) in model.outputs.iter().enumerate() {
        variable(&mut out, "Output", i, &o.var, reading)?;
        output_keys(&mut out, o, reading)?;
    }
    out.push_str("[Rules]\n");
    for line in rule_lines {
        let _ = writeln!(out, "{line}");
    }
    Ok(out)
}

/// A `.fis` has one set of operators: blocks must agree on them (their
/// rules are then written in order as one list).
fn one_block(model: &Model) -> Result<&BlockModel, FisExportError> {
    let Some(first) = model.blocks.first() else {
        return Err(refuse("the model has no rule block"));
    };
    let name = |b: &BlockModel, i: usize| b.name.clone().unwrap_or(format!("#{}", i + 1));
    for (i, b) in model.blocks.iter().enumerate() {
        if b.activation != Activation::General {
            return Err(refuse(format!(
                "rule block `{}` has an activation other than general, which a .fis cannot say",
                name(b, i)
            )));
        }
        if (b.and, b.or, b.implication) != (first.and, first.or, first.implication) {
            return Err(refuse(format!(
                "rule blocks `{}` and `{}` use different operators; a .fis has one AndMethod, OrMethod and ImpMethod",
                name(first, 0),
                name(b, i)
            )));
        }
    }
    Ok(first)
}

/// Mamdani when every output is integrated, Sugeno when every output is a
/// weighted average or sum of Takagi-Sugeno terms.
fn system_type(model: &Model, reading: FisReading) -> Result<&'static str, FisExportError> {
    let weighted = |o: &&OutputModel| !matches!(o.defuzz, Defuzz::Integral { .. });
    let (sugeno, mamdani): (Vec<&OutputModel>, Vec<&OutputModel>) =
        model.outputs.iter().partition(weighted);
    match (mamdani.first(), sugeno.first()) {
        (Some(m), Some(s)) => Err(refuse(format!(
            "output `{}` is integrated and `{}` weighted; a .fis system is either Mamdani or Sugeno",
            m.var.name, s.var.name
        ))),
        (_, Some(_)) => {
            if reading == FisReading::Matlab {
                for o in &sugeno {
                    if let Some(t) = o.var.terms.iter().find(|t| !t.shape.kind.is_takagi_sugeno()) {
                        return Err(refuse(format!(
                            "term `{}` of `{}` is `{}`; MATLAB's Sugeno outputs take constant or linear terms (Tsukamoto is fuzzylite's)",
                            t.name, o.var.name, t.shape.kind.name()
                        )));
                    }
                }
            }
            Ok("sugeno")
        }
        _ => Ok("mamdani"),
    }
}

fn quoted(name: &str, what: &str) -> Result<String, FisExportError> {
    if name.contains('\'') || name.contains('\n') {
        return Err(refuse(format!(
            "{what} `{name}` has a quote or line break, which a .fis name cannot hold"
        )));
    }
    Ok(format!("'{name}'"))
}

fn system(
    out: &mut String,
    model: &Model,
    block: &BlockModel,
    kind: &str,
    reading: FisReading,
    rules: usize,
) -> Result<(), FisExportError> {
    let name = if model.name.is_empty() {
        "engine"
    } else {
        &model.name
    };
    let first = model.outputs.first();
    for o in &model.outputs {
        weighted_aggregation(model, o, reading)?;
    }
    let aggregation = match first.and_then(|o| o.aggregation) {
        Some(s) => snorm(s, "aggregation", reading)?,
        // Only weighted outputs have none; MATLAB ignores the name then, and
        // fuzzylite's max of one activation is that activation.
        None if reading == FisReading::Matlab => "sum",
        None => "max",
    };
    let defuzz = first.map_or(Ok("centroid"), |o| defuzzifier(o, reading))?;
    for o in &model.outputs {
        if o.aggregation != first.and_then(|f| f.aggregation) {
            return Err(refuse(format!(
                "outputs `{}` and `{}` aggregate differently; a .fis has one AggMethod",
                model.outputs[0].var.name, o.var.name
            )));
        }
        if defuzzifier(o, reading)? != defuzz {
            return Err(refuse(format!(
                "outputs `{}` and `{}` defuzzify differently; a .fis has one DefuzzMethod",
                model.outputs[0].var.name, o.var.name
            )));
        }
    }
    let _ = writeln!(
        out,
        "[System]\nName={}\nType='{kind}'\nVersion=2.0",
        quoted(name, "system")?
    );
    let _ = writeln!(
        out,
        "NumInputs={}\nNumOutputs={}\nNumRules={rules}",
        model.inputs.len(),
        model.outputs.len()
    );
    let _ = writeln!(out, "AndMethod='{}'", tnorm(block.and, "and", reading)?);
    let _ = writeln!(out, "OrMethod='{}'", snorm(block.or, "or", reading)?);
    let _ = writeln!(
        out,
        "ImpMethod='{}'",
        tnorm(block.implication, "implication", reading)?
    );
    let _ = writeln!(out, "AggMethod='{aggregation}'\nDefuzzMethod='{defuzz}'\n");
    Ok(())
}

/// A weighted output's repeated conclusions of one term: MATLAB counts each
/// rule on its own (no aggregation), fuzzylite always aggregates them by
/// AggMethod. Either is faithful only when no term is concluded twice, or
/// when the model already does what the reading does.
fn weighted_aggregation(
    model: &Model,
    o: &OutputModel,
    reading: FisReading,
) -> Result<(), FisExportError> {
    if matches!(o.defuzz, Defuzz::Integral { .. }) {
        return Ok(());
    }
    let as_reading = match reading {
        FisReading::Matlab => o.aggregation.is_none(),
        FisReading::Fuzzylite => o.aggregation.is_some(),
    };
    let Some(index) = model.outputs.iter().position(|x| std::ptr::eq(x, o)) else {
        return Ok(());
    };
    let mut seen = vec![0usize; o.var.terms.len()];
    for c in model
        .blocks
        .iter()
        .flat_map(|b| &b.rules)
        .flat_map(|r| &r.conclusions)
    {
        if c.output == index {
            seen[c.term] += 1;
        }
    }
    match seen.iter().position(|&n| n > 1) {
        Some(t) if !as_reading => Err(refuse(format!(
            "output `{}`: term `{}` is concluded by several rules, which {} (aggregation {})",
            o.var.name,
            o.var.terms[t].name,
            if reading == FisReading::Matlab {
                "MATLAB counts one by one, never aggregated"
            } else {
                "fuzzylite always aggregates by AggMethod"
            },
            o.aggregation.map_or("none", SNorm::name)
        ))),
        _ => Ok(()),
    }
}

fn tnorm(t: TNorm, what: &str, reading: FisReading) -> Result<&'static str, FisExportError> {
    Ok(match (t, reading) {
        (TNorm::Minimum, _) => "min",
        (TNorm::Product, _) => "prod",
        (TNorm::BoundedDifference, FisReading::Fuzzylite) => "bounded_difference",
        (TNorm::Drastic, FisReading::Fuzzylite) => "drastic_product",
        (TNorm::Einstein, FisReading::Fuzzylite) => "einstein_product",
        (TNorm::Hamacher, FisReading::Fuzzylite) => "hamacher_product",
        (TNorm::Nilpotent, FisReading::Fuzzylite) => "nilpotent_minimum",
        (other, FisReading::Matlab) => {
            return Err(refuse(format!(
                "{what} `{}` is not one of MATLAB's (min, prod)",
                other.name()
            )))
        }
    })
}

/// fuzzylite reads `sum` as the probabilistic sum, so its plain sum has
/// no name there.
fn snorm(s: SNorm, what: &str, reading: FisReading) -> Result<&'static str, FisExportError> {
    Ok(match (s, reading) {
        (SNorm::Maximum, _) => "max",
        (SNorm::Probabilistic, _) => "probor",
        (SNorm::Sum, FisReading::Matlab) => "sum",
        (SNorm::BoundedSum, FisReading::Fuzzylite) => "bounded_sum",
        (SNorm::NormalizedSum, FisReading::Fuzzylite) => "normalized_sum",
        (SNorm::Drastic, FisReading::Fuzzylite) => "drastic_sum",
        (SNorm::Einstein, FisReading::Fuzzylite) => "einstein_sum",
        (SNorm::Hamacher, FisReading::Fuzzylite) => "hamacher_sum",
        (SNorm::Nilpotent, FisReading::Fuzzylite) => "nilpotent_maximum",
        (other, r) => {
            return Err(refuse(format!(
                "{what} `{}` has no name in a .fis that {} reads",
                other.name(),
                if r == FisReading::Matlab {
                    "MATLAB"
                } else {
                    "fuzzylite"
                }
            )))
        }
    })
}

/// The DefuzzMethod for an output, which must be sampled as the reading samples.
fn defuzzifier(o: &OutputModel, reading: FisReading) -> Result<&'static str, FisExportError> {
    let (method, scheme) = match o.defuzz {
        Defuzz::WeightedAverage(_) => return Ok("wtaver"),
        Defuzz::WeightedSum(_) => return Ok("wtsum"),
        Defuzz::Integral { method, scheme } => (method, scheme),
    };
    let expected = match reading {
        FisReading::Matlab => Scheme::Endpoint(MATLAB_POINTS),
        FisReading::Fuzzylite => Scheme::Midpoint(FUZZYLITE_RESOLUTION),
    };
    if scheme != expected {
        return Err(refuse(format!(
            "output `{}`: `{}` is not how {} integrates a .fis output (`{}`)",
            o.var.name,
            crate::describe_defuzz(o.defuzz),
            if reading == FisReading::Matlab {
                "MATLAB"
            } else {
                "fuzzylite"
            },
            crate::describe_defuzz(Defuzz::Integral {
                method,
                scheme: expected
            })
        )));
    }
    let (lo, hi) = (o.var.min, o.var.max);
    // MATLAB's som and lom choose by magnitude (see the FIS importer).
    let by_magnitude = reading == FisReading::Matlab;
    Ok(match method {
        IntegralMethod::Centroid => "centroid",
        IntegralMethod::Bisector => "bisector",
        IntegralMethod::MeanOfMaximum => "mom",
        IntegralMethod::SmallestOfMaximum if !by_magnitude || lo >= 0.0 => "som",
        IntegralMethod::LargestOfMaximum if !by_magnitude || lo >= 0.0 => "lom",
        IntegralMethod::SmallestOfMaximum if hi <= 0.0 => "lom",
        IntegralMethod::LargestOfMaximum if hi <= 0.0 => "som",
        _ => {
            return Err(refuse(format!(
                "output `{}`: MATLAB's som and lom choose by magnitude, so `{}` over [{}, {}], which spans 0, has no MATLAB name",
                o.var.name,
                crate::describe_defuzz(o.defuzz),
                format_f64(lo),
                format_f64(hi)
            )))
        }
    })
}

fn variable(
    out: &mut String,
    section: &str,
    index: usize,
    v: &VarModel,
    reading: FisReading,
) -> Result<(), FisExportError> {
    let _ = writeln!(
        out,
        "[{section}{}]\nName={}",
        index + 1,
        quoted(&v.name, "variable")?
    );
    let _ = writeln!(
        out,
        "Range=[{} {}]\nNumMFs={}",
        format_f64(v.min),
        format_f64(v.max),
        v.terms.len()
    );
    for (k, t) in v.terms.iter().enumerate() {
        let mf = terms::term(&t.shape, reading)
            .map_err(|why| refuse(format!("term `{}` of `{}`: {why}", t.name, v.name)))?;
        let _ = writeln!(out, "MF{}={}:{mf}", k + 1, quoted(&t.name, "term")?);
    }
    if v.clamp {
        // Neither MATLAB nor fuzzylite's FIS importer has a key for it.
        return Err(refuse(format!(
            "input `{}` is clamped, which a .fis cannot say",
            v.name
        )));
    }
    Ok(())
}

/// What happens when no rule fires: MATLAB always takes the range's
/// midpoint; fuzzylite writes its `Default`, `LockPrevious`, `LockRange`.
fn output_keys(
    out: &mut String,
    o: &OutputModel,
    reading: FisReading,
) -> Result<(), FisExportError> {
    let mid = 0.5 * (o.var.min + o.var.max);
    match reading {
        FisReading::Matlab => {
            if o.no_fire.hold || o.no_fire.value != mid || o.clamp {
                return Err(refuse(format!(
                    "output `{}`: MATLAB gives the range's midpoint {} when no rule fires and never clamps, so `{}` cannot be said",
                    o.var.name,
                    format_f64(mid),
                    describe_no_fire(o)
                )));
            }
        }
        FisReading::Fuzzylite => {
            if !o.no_fire.value.is_nan() {
                let _ = writeln!(out, "Default={}", format_f64(o.no_fire.value));
            }
            if o.no_fire.hold {
                let _ = writeln!(out, "LockPrevious=1");
            }
            if o.clamp {
                let _ = writeln!(out, "LockRange=1");
            }
        }
    }
    out.push('\n');
    Ok(())
}

fn describe_no_fire(o: &OutputModel) -> String {
    let value = if o.no_fire.value.is_nan() {
        "nan".to_string()
    } else {
        format_f64(o.no_fire.value)
    };
    let mut s = if o.no_fire.hold {
        format!("no rule fired => hold else {value}")
    } else {
        format!("no rule fired => {value}")
    };
    if o.clamp {
        s.push_str(", clamp");
    }
    s
}
