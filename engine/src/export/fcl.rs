//! Model -> IEC 61131-7 FCL, with jFuzzyLogic's shape keywords where the
//! standard has none.

use super::{condition, unsupported, ExportError, ExportOptions, Words};
use crate::model::{BlockModel, Defuzz, IntegralMethod, Model, OutputModel, Scheme, VarModel};
use crate::ops::{Activation, SNorm, TNorm};
use crate::shape::{Shape, ShapeKind};
use flexnav_grammar::ast::Hedge;
use flexnav_grammar::format_f64;
use std::fmt::Write;

fn fcl_hedge(h: Hedge) -> &'static str {
    match h {
        Hedge::Not => "NOT",
        // Refused before a rule is written; see `check_hedges`.
        _ => "",
    }
}

const WORDS: Words = Words {
    is: "IS",
    and: "AND",
    or: "OR",
    any: "",
    hedge: fcl_hedge,
};

fn n(v: f64) -> String {
    format_f64(v)
}

/// Writes a model as FCL.
pub fn to_fcl(model: &Model, options: ExportOptions) -> Result<String, ExportError> {
    let mut out = String::new();
    let name = if model.name.is_empty() {
        "engine"
    } else {
        &model.name
    };
    let _ = writeln!(out, "FUNCTION_BLOCK {name}");
    let _ = writeln!(out, "VAR_INPUT");
    for v in &model.inputs {
        let _ = writeln!(out, "  {} : REAL;", v.name);
    }
    let _ = writeln!(out, "END_VAR\nVAR_OUTPUT");
    for o in &model.outputs {
        let _ = writeln!(out, "  {} : REAL;", o.var.name);
    }
    let _ = writeln!(out, "END_VAR");
    for v in &model.inputs {
        fuzzify(&mut out, v)?;
    }
    for o in &model.outputs {
        defuzzify(&mut out, o, options)?;
    }
    // Rule numbers run on across blocks: labels are unique in a file.
    let mut first_rule = 1;
    for (i, b) in model.blocks.iter().enumerate() {
        block(&mut out, model, b, i, first_rule)?;
        first_rule += b.rules.len();
    }
    let _ = writeln!(out, "END_FUNCTION_BLOCK");
    Ok(out)
}

fn terms(out: &mut String, v: &VarModel) -> Result<(), ExportError> {
    let _ = writeln!(out, "  RANGE := ({} .. {});", n(v.min), n(v.max));
    for t in &v.terms {
        let _ = writeln!(
            out,
            "  TERM {} := {};",
            t.name,
            term(&t.shape, &v.name, &t.name)?
        );
    }
    Ok(())
}

fn fuzzify(out: &mut String, v: &VarModel) -> Result<(), ExportError> {
    let _ = writeln!(out, "FUZZIFY {}", v.name);
    terms(out, v)?;
    if v.clamp {
        let _ = writeln!(out, "  LOCK : RANGE;");
    }
    let _ = writeln!(out, "END_FUZZIFY");
    Ok(())
}

fn defuzzify(out: &mut String, o: &OutputModel, options: ExportOptions) -> Result<(), ExportError> {
    let _ = writeln!(out, "DEFUZZIFY {}", o.var.name);
    terms(out, &o.var)?;
    let method = match o.defuzz {
        Defuzz::WeightedAverage(_) => "COGS",
        Defuzz::WeightedSum(_) => {
            return Err(unsupported(format!(
                "output `{}`: FCL has no weighted sum",
                o.var.name
            )))
        }
        Defuzz::Integral { method, .. } => match method {
            IntegralMethod::Centroid => "COG",
            IntegralMethod::Bisector => "COA",
            IntegralMethod::SmallestOfMaximum => "LM",
            IntegralMethod::LargestOfMaximum => "RM",
            IntegralMethod::MeanOfMaximum => "MM",
        },
    };
    let _ = writeln!(out, "  METHOD : {method};");
    if let Some(n) = resolution(o, options)? {
        let _ = writeln!(out, "  RESOLUTION := {n};");
    }
    let _ = writeln!(out, "  DEFAULT := {};", default(o));
    // Without ACCU the reader assumes MAX; NONE counts every activation apart.
    match o.aggregation {
        Some(a) => {
            let _ = writeln!(out, "  ACCU : {};", accu(a, &o.var.name)?);
        }
        None => {
            let _ = writeln!(out, "  ACCU : NONE;");
        }
    }
    if o.clamp {
        let _ = writeln!(out, "  LOCK : RANGE;");
    }
    let _ = writeln!(out, "END_DEFUZZIFY");
    Ok(())
}

/// `DEFAULT`: without it the standard's fallback is 0, so NaN is written
/// out; `V | NC` is `hold else V`.
fn default(o: &OutputModel) -> String {
    let value = if o.no_fire.value.is_nan() {
        "NAN".to_string()
    } else {
        n(o.no_fire.value)
    };
    match (o.no_fire.hold, o.no_fire.value.is_nan()) {
        (true, true) => "NC".to_string(),
        (true, false) => format!("{value} | NC"),
        (false, _) => value,
    }
}

/// FCL names no integration scheme: the importer reads COG & co. as exact
/// integration over piecewise-linear terms and as 1000 midpoint samples
/// otherwise. `RESOLUTION` (an extension of this project's FCL reader)
/// says any other midpoint resolution; endpoint sampling has no spelling.
fn resolution(o: &OutputModel, options: ExportOptions) -> Result<Option<usize>, ExportError> {
    let Defuzz::Integral { scheme, .. } = o.defuzz else {
        return Ok(None);
    };
    // Every term has been written by now (the shapes FCL cannot say were
    // refused), so a piecewise-linear term comes back as one.
    let read_back_exact = o
        .var
        .terms
        .iter()
        .all(|t| t.shape.kind.is_piecewise_linear());
    let wanted = match (scheme, options.resolution) {
        (Scheme::Midpoint(r), _) => r,
        (Scheme::Exact, _) if read_back_exact => return Ok(None),
        (Scheme::Exact | Scheme::Endpoint(_), Some(r)) => r,
        (Scheme::Exact | Scheme::Endpoint(_), None) => {
            return Err(unsupported(format!(
                "output `{}`: FCL integrates exactly or by the midpoint rule, so `{}` cannot be written; pass --resolution N to write it as midpoint sampling",
                o.var.name,
                crate::describe_defuzz(o.defuzz)
            )))
        }
    };
    let default = (!read_back_exact).then_some(1000);
    Ok((default != Some(wanted)).then_some(wanted))
}

fn term(s: &Shape, var: &str, name: &str) -> Result<String, ExportError> {
    use ShapeKind as S;
    if s.height != 1.0 {
        return Err(unsupported(format!(
            "term `{name}` of `{var}` has a height, which FCL cannot say"
        )));
    }
    if let Some(corners) = s
        .kind
        .as_trapezoid()
        .filter(|p| p.iter().any(|v| v.is_infinite()))
    {
        return shoulder(&s.kind, corners, var, name);
    }
    Ok(match &s.kind {
        S::Triangle { a, b, c } => format!("TRIAN {} {} {}", n(*a), n(*b), n(*c)),
        S::Trapezoid { a, b, c, d } => format!("TRAPE {} {} {} {}", n(*a), n(*b), n(*c), n(*d)),
        // FCL point lists run in ascending x, so a falling ramp starts at its end.
        S::Ramp { start, end } if start > end => points(&[(*end, 1.0), (*start, 0.0)]),
        S::Ramp { start, end } => points(&[(*start, 0.0), (*end, 1.0)]),
        S::Discrete { xs, ys } => points(
            &xs.iter()
                .copied()
                .zip(ys.iter().copied())
                .collect::<Vec<_>>(),
        ),
        S::Gaussian { mean, sd } => format!("GAUSS {} {}", n(*mean), n(*sd)),
        S::GaussianProduct {
            mean_a,
            sd_a,
            mean_b,
            sd_b,
        } => format!(
            "GAUSS2 {} {} {} {}",
            n(*mean_a),
            n(*sd_a),
            n(*mean_b),
            n(*sd_b)
        ),
        S::SigmoidDifference {
            left,
            rising,
            falling,
            right,
        } => format!(
            "DSIGM {} {} {} {}",
            n(*rising),
            n(*left),
            n(*falling),
            n(*right)
        ),
        S::Bell {
            center,
            width,
            slope,
        } => format!("GBELL {} {} {}", n(*width), n(*slope), n(*center)),
        S::Sigmoid { inflection, slope } => format!("SIGM {} {}", n(*slope), n(*inflection)),
        // jFuzzyLogic's COSINE takes the half width and the centre.
        S::Cosine { center, width } => format!("COSINE {} {}", n(0.5 * *width), n(*center)),
        S::Constant { value } => n(*value),
        other => {
            return Err(unsupported(format!(
                "term `{name}` of `{var}` is `{}`, which FCL cannot say",
                other.name()
            )))
        }
    })
}

/// An FCL point list, in ascending x.
fn points(p: &[(f64, f64)]) -> String {
    p.iter()
        .map(|(x, y)| format!("({}, {})", n(*x), n(*y)))
        .collect::<Vec<_>>()
        .join(" ")
}

/// A triangle or trapezoid that reaches infinity, as the ramp it equals:
/// FCL has no word for infinity (`inf` was written, and did not read
/// back), and a point list keeps its end values beyond its ends, so two
/// points say one sloped edge with a shoulder out to infinity. Read back as
/// a ramp it compiles to the same trapezoid corners but for the shoulder's
/// unused ones, which evaluates identically. Any other infinite corner (a
/// shoulder on both sides, a vertical edge beside one) has no spelling.
fn shoulder(
    kind: &ShapeKind,
    [a, b, c, d]: [f64; 4],
    var: &str,
    name: &str,
) -> Result<String, ExportError> {
    let finite = |lo: f64, hi: f64| lo.is_finite() && hi.is_finite() && lo < hi;
    if a == f64::NEG_INFINITY && b <= c && finite(c, d) {
        return Ok(points(&[(c, 1.0), (d, 0.0)]));
    }
    if d == f64::INFINITY && b <= c && finite(a, b) {
        return Ok(points(&[(a, 0.0), (b, 1.0)]));
    }
    let corners: Vec<String> = kind.knots().into_iter().map(n).collect();
    Err(unsupported(format!(
        "term `{name}` of `{var}` is `{}({})`: FCL has no word for infinity, and its point lists say a shoulder out to infinity only beside one sloped edge",
        kind.name(),
        corners.join(", ")
    )))
}

fn accu(s: SNorm, var: &str) -> Result<&'static str, ExportError> {
    Ok(match s {
        SNorm::Maximum => "MAX",
        SNorm::BoundedSum => "BSUM",
        SNorm::NormalizedSum => "NSUM",
        SNorm::Probabilistic => "PROBOR",
        SNorm::Sum => "SUM",
        other => {
            return Err(unsupported(format!(
                "output `{var}`: FCL has no `{}` accumulation",
                other.name()
            )))
        }
    })
}

fn tnorm(t: TNorm, what: &str) -> Result<&'static str, ExportError> {
    Ok(match t {
        TNorm::Minimum => "MIN",
        TNorm::Product => "PROD",
        TNorm::BoundedDifference => "BDIF",
        other => return Err(unsupported(format!("FCL has no `{}` {what}", other.name()))),
    })
}

/// IEC 61131-7 activates by MIN or PROD only (so do jFuzzyLogic and this
/// project's reader): any other implication would not read back.
fn implication(t: TNorm) -> Result<&'static str, ExportError> {
    match t {
        TNorm::Minimum => Ok("MIN"),
        TNorm::Product => Ok("PROD"),
        other => Err(unsupported(format!(
            "FCL has no `{}` implication (ACT is MIN or PROD)",
            other.name()
        ))),
    }
}

fn block(
    out: &mut String,
    model: &Model,
    b: &BlockModel,
    index: usize,
    first_rule: usize,
) -> Result<(), ExportError> {
    if b.activation != Activation::General {
        return Err(unsupported(
            "FCL rule blocks have no activation method other than general",
        ));
    }
    let name = b
        .name
        .clone()
        .unwrap_or_else(|| format!("block{}", index + 1));
    let or = match b.or {
        SNorm::Maximum => "MAX",
        SNorm::Probabilistic => "ASUM",
        SNorm::BoundedSum => "BSUM",
        other => {
            return Err(unsupported(format!(
                "FCL has no `{}` disjunction",
                other.name()
            )))
        }
    };
    let _ = writeln!(out, "RULEBLOCK {name}");
    let _ = writeln!(out, "  AND : {};", tnorm(b.and, "conjunction")?);
    let _ = writeln!(out, "  OR : {or};");
    let _ = writeln!(out, "  ACT : {};", implication(b.implication)?);
    for (k, r) in b.rules.iter().enumerate() {
        check_hedges(model, r)?;
        let mut cond = String::new();
        condition(model, &r.antecedent, &WORDS, false, &mut cond);
        let conclusions: Vec<String> = r
            .conclusions
            .iter()
            .map(|c| {
                let o = &model.outputs[c.output].var;
                format!("{} IS {}", o.name, o.terms[c.term].name)
            })
            .collect();
        let with = if r.weight == 1.0 {
            String::new()
        } else {
            format!(" WITH {}", n(r.weight))
        };
        let _ = writeln!(
            out,
            "  RULE {} : IF {cond} THEN {}{with};",
            first_rule + k,
            conclusions.join(", ")
        );
    }
    let _ = writeln!(out, "END_RULEBLOCK");
    Ok(())
}

/// FCL knows `IS NOT` only: no other hedge, no `any`, no conclusion hedges.
fn check_hedges(model: &Model, r: &crate::model::RuleModel) -> Result<(), ExportError> {
    fn walk(c: &crate::model::Condition) -> bool {
        match c {
            crate::model::Condition::And(o) | crate::model::Condition::Or(o) => o.iter().all(walk),
            crate::model::Condition::Prop { term, hedges, .. } => {
                term.is_some() && hedges.iter().all(|h| *h == Hedge::Not) && hedges.len() <= 1
            }
        }
    }
    let _ = model;
    if !walk(&r.antecedent) || r.conclusions.iter().any(|c| !c.hedges.is_empty()) {
        return Err(unsupported(format!(
            "rule `{}` uses hedges or `any`, which FCL cannot say (it has `IS NOT` only)",
            r.label
        )));
    }
    Ok(())
}
