//! Model -> fuzzylite FLL.

use super::{condition, ends_with, unsupported, ExportError, ExportOptions, Words};
use crate::model::{
    BlockModel, Defuzz, IntegralMethod, Model, OutputModel, RuleModel, Scheme, VarModel,
    WeightedKind,
};
use crate::ops::{Activation, SNorm, TNorm};
use crate::shape::{Shape, ShapeKind};
use flexnav_grammar::ast::Hedge;
use flexnav_grammar::format_f64;
use std::fmt::Write;

const WORDS: Words = Words {
    is: "is",
    and: "and",
    or: "or",
    any: "any",
    hedge: Hedge::keyword,
};

/// Writes a model as FLL.
pub fn to_fll(model: &Model, options: ExportOptions) -> Result<String, ExportError> {
    let mut out = String::new();
    let name = if model.name.is_empty() {
        "engine"
    } else {
        &model.name
    };
    let _ = writeln!(out, "Engine: {name}");
    if let Some(d) = &model.description {
        let _ = writeln!(out, "description: {d}");
    }
    for v in &model.inputs {
        input(&mut out, v)?;
    }
    for o in &model.outputs {
        output(&mut out, o, options)?;
    }
    for (i, b) in model.blocks.iter().enumerate() {
        block(&mut out, model, b, i)?;
    }
    Ok(out)
}

fn n(v: f64) -> String {
    if v.is_nan() {
        "nan".to_string()
    } else {
        format_f64(v)
    }
}

fn header(out: &mut String, kind: &str, v: &VarModel, lock_range: bool) {
    let _ = writeln!(out, "{kind}: {}", v.name);
    if let Some(d) = &v.description {
        let _ = writeln!(out, "  description: {d}");
    }
    let _ = writeln!(out, "  enabled: true");
    let _ = writeln!(out, "  range: {} {}", n(v.min), n(v.max));
    let _ = writeln!(out, "  lock-range: {lock_range}");
}

fn input(out: &mut String, v: &VarModel) -> Result<(), ExportError> {
    header(out, "InputVariable", v, v.clamp);
    for t in &v.terms {
        let _ = writeln!(out, "  term: {} {}", t.name, term(&t.shape, &v.name)?);
    }
    Ok(())
}

fn output(out: &mut String, o: &OutputModel, options: ExportOptions) -> Result<(), ExportError> {
    header(out, "OutputVariable", &o.var, o.clamp);
    let _ = writeln!(
        out,
        "  aggregation: {}",
        o.aggregation.map_or("none", snorm)
    );
    let _ = writeln!(out, "  defuzzifier: {}", defuzzifier(o, options)?);
    let _ = writeln!(out, "  default: {}", n(o.no_fire.value));
    let _ = writeln!(out, "  lock-previous: {}", o.no_fire.hold);
    for t in &o.var.terms {
        let _ = writeln!(out, "  term: {} {}", t.name, term(&t.shape, &o.var.name)?);
    }
    Ok(())
}

fn defuzzifier(o: &OutputModel, options: ExportOptions) -> Result<String, ExportError> {
    let kind = |k: WeightedKind| match k {
        WeightedKind::TakagiSugeno => "TakagiSugeno",
        WeightedKind::Tsukamoto => "Tsukamoto",
    };
    Ok(match o.defuzz {
        Defuzz::WeightedAverage(k) => format!("WeightedAverage {}", kind(k)),
        Defuzz::WeightedSum(k) => format!("WeightedSum {}", kind(k)),
        Defuzz::Integral { method, scheme } => {
            let class = match method {
                IntegralMethod::Centroid => "Centroid",
                IntegralMethod::Bisector => "Bisector",
                IntegralMethod::SmallestOfMaximum => "SmallestOfMaximum",
                IntegralMethod::MeanOfMaximum => "MeanOfMaximum",
                IntegralMethod::LargestOfMaximum => "LargestOfMaximum",
            };
            let resolution = match (scheme, options.resolution) {
                (Scheme::Midpoint(r), _) => r,
                (_, Some(r)) => r,
                (Scheme::Exact, None) | (Scheme::Endpoint(_), None) => {
                    return Err(unsupported(format!(
                        "output `{}`: fuzzylite integrates with the midpoint rule only, so `{}` cannot be written in FLL; pass --resolution N to write it as midpoint sampling",
                        o.var.name,
                        crate::describe_defuzz(o.defuzz)
                    )))
                }
            };
            format!("{class} {resolution}")
        }
    })
}

fn snorm(s: SNorm) -> &'static str {
    match s {
        SNorm::Maximum => "Maximum",
        SNorm::Probabilistic => "AlgebraicSum",
        SNorm::BoundedSum => "BoundedSum",
        SNorm::NormalizedSum => "NormalizedSum",
        SNorm::Drastic => "DrasticSum",
        SNorm::Einstein => "EinsteinSum",
        SNorm::Hamacher => "HamacherSum",
        SNorm::Nilpotent => "NilpotentMaximum",
        SNorm::Sum => "UnboundedSum",
    }
}

fn tnorm(t: TNorm) -> &'static str {
    match t {
        TNorm::Minimum => "Minimum",
        TNorm::Product => "AlgebraicProduct",
        TNorm::BoundedDifference => "BoundedDifference",
        TNorm::Drastic => "DrasticProduct",
        TNorm::Einstein => "EinsteinProduct",
        TNorm::Hamacher => "HamacherProduct",
        TNorm::Nilpotent => "NilpotentMinimum",
    }
}

fn term(s: &Shape, var: &str) -> Result<String, ExportError> {
    use ShapeKind as S;
    let join = |v: &[f64]| v.iter().map(|x| n(*x)).collect::<Vec<_>>().join(" ");
    let (class, mut params) = match &s.kind {
        S::Triangle { a, b, c } => ("Triangle", join(&[*a, *b, *c])),
        S::Trapezoid { a, b, c, d } => ("Trapezoid", join(&[*a, *b, *c, *d])),
        S::Ramp { start, end } => ("Ramp", join(&[*start, *end])),
        S::Rectangle { start, end } => ("Rectangle", join(&[*start, *end])),
        S::Gaussian { mean, sd } => ("Gaussian", join(&[*mean, *sd])),
        S::GaussianProduct {
            mean_a,
            sd_a,
            mean_b,
            sd_b,
        } => ("GaussianProduct", join(&[*mean_a, *sd_a, *mean_b, *sd_b])),
        S::Bell {
            center,
            width,
            slope,
        } => ("Bell", join(&[*center, *width, *slope])),
        S::Sigmoid { inflection, slope } => ("Sigmoid", join(&[*inflection, *slope])),
        S::SigmoidDifference {
            left,
            rising,
            falling,
            right,
        } => (
            "SigmoidDifference",
            join(&[*left, *rising, *falling, *right]),
        ),
        S::SigmoidProduct {
            left,
            rising,
            falling,
            right,
        } => ("SigmoidProduct", join(&[*left, *rising, *falling, *right])),
        S::PiShape {
            bottom_left,
            top_left,
            top_right,
            bottom_right,
        } => (
            "PiShape",
            join(&[*bottom_left, *top_left, *top_right, *bottom_right]),
        ),
        S::SShape { start, end } => ("SShape", join(&[*start, *end])),
        S::ZShape { start, end } => ("ZShape", join(&[*start, *end])),
        S::Cosine { center, width } => ("Cosine", join(&[*center, *width])),
        S::Spike { center, width } => ("Spike", join(&[*center, *width])),
        S::Concave { inflection, end } => ("Concave", join(&[*inflection, *end])),
        S::Binary { start, direction } => ("Binary", join(&[*start, *direction])),
        S::SemiEllipse { start, end } => ("SemiEllipse", join(&[*start, *end])),
        S::Arc { start, end } => ("Arc", join(&[*start, *end])),
        S::Discrete { xs, ys } => {
            let flat: Vec<f64> = xs.iter().zip(ys).flat_map(|(x, y)| [*x, *y]).collect();
            ("Discrete", join(&flat))
        }
        S::Constant { value } => ("Constant", n(*value)),
        S::Linear {
            coefficients,
            constant,
        } => {
            let mut all = coefficients.clone();
            all.push(*constant);
            ("Linear", join(&all))
        }
        S::Function { source, .. } => {
            if s.height != 1.0 {
                return Err(unsupported(format!(
                    "a `function` term of `{var}` has a height, which FLL cannot give a Function"
                )));
            }
            ("Function", source.clone())
        }
    };
    if s.height != 1.0 {
        if matches!(s.kind, S::Constant { .. } | S::Linear { .. }) {
            return Err(unsupported(format!(
                "a `{class}` term of `{var}` has a height, which FLL cannot give it"
            )));
        }
        params.push(' ');
        params.push_str(&n(s.height));
    }
    Ok(format!("{class} {params}"))
}

fn block(out: &mut String, model: &Model, b: &BlockModel, index: usize) -> Result<(), ExportError> {
    let name = b
        .name
        .clone()
        .unwrap_or_else(|| format!("block{}", index + 1));
    let _ = writeln!(out, "RuleBlock: {name}");
    let _ = writeln!(out, "  enabled: true");
    let _ = writeln!(out, "  conjunction: {}", tnorm(b.and));
    let _ = writeln!(out, "  disjunction: {}", snorm(b.or));
    let _ = writeln!(out, "  implication: {}", tnorm(b.implication));
    let _ = writeln!(out, "  activation: {}", activation(b.activation));
    for r in &b.rules {
        for text in rules(model, r, b.activation == Activation::General)? {
            let _ = writeln!(out, "  rule: {text}");
        }
    }
    Ok(())
}

fn activation(a: Activation) -> String {
    match a {
        Activation::General => "General".to_string(),
        Activation::Proportional => "Proportional".to_string(),
        Activation::First { count, threshold } => format!("First {count} {}", n(threshold)),
        Activation::Last { count, threshold } => format!("Last {count} {}", n(threshold)),
        Activation::Highest(count) => format!("Highest {count}"),
        Activation::Lowest(count) => format!("Lowest {count}"),
        Activation::Threshold(cmp, value) => format!("Threshold {} {}", cmp.symbol(), n(value)),
    }
}

/// One rule as FLL text. fuzzylite applies conclusion hedges to a running
/// degree, so each conclusion is written with only the hedges it adds to the
/// one before; when a rule's hedges do not nest that way, each conclusion
/// becomes a rule of its own (same condition and weight), which a general
/// block evaluates identically.
fn rules(model: &Model, r: &RuleModel, general: bool) -> Result<Vec<String>, ExportError> {
    let mut antecedent = String::new();
    condition(model, &r.antecedent, &WORDS, false, &mut antecedent);
    let with = if r.weight == 1.0 {
        String::new()
    } else {
        format!(" with {}", n(r.weight))
    };
    let conclusion = |c: &crate::model::ConclusionModel, hedges: &[Hedge]| {
        let o = &model.outputs[c.output].var;
        let hedges: String = hedges.iter().map(|h| format!("{} ", h.keyword())).collect();
        format!("{} is {hedges}{}", o.name, o.terms[c.term].name)
    };
    let nested = r
        .conclusions
        .windows(2)
        .all(|w| ends_with(&w[1].hedges, &w[0].hedges));
    if nested {
        let mut before: &[Hedge] = &[];
        let parts: Vec<String> = r
            .conclusions
            .iter()
            .map(|c| {
                let own = &c.hedges[..c.hedges.len() - before.len()];
                before = &c.hedges;
                conclusion(c, own)
            })
            .collect();
        return Ok(vec![format!(
            "if {antecedent} then {}{with}",
            parts.join(" and ")
        )]);
    }
    if !general {
        return Err(unsupported(format!(
            "rule `{}`: its conclusions carry different hedges, which fuzzylite would accumulate, and splitting it would change what a non-general activation selects",
            r.label
        )));
    }
    Ok(r.conclusions
        .iter()
        .map(|c| format!("if {antecedent} then {}{with}", conclusion(c, &c.hedges)))
        .collect())
}
