//! A shape as a FIS membership function, `'type',[params]` in MATLAB's
//! parameter order.

use crate::shape::{Shape, ShapeKind};
use flexnav_grammar::{format_f64, FisReading};

/// The membership function, or why the reading cannot say it.
pub(super) fn term(shape: &Shape, reading: FisReading) -> Result<String, String> {
    use ShapeKind as S;
    let fuzzylite = reading == FisReading::Fuzzylite;
    let (class, params): (&str, Vec<f64>) = match &shape.kind {
        S::Triangle { a, b, c } => ("trimf", vec![*a, *b, *c]),
        S::Trapezoid { a, b, c, d } => ("trapmf", vec![*a, *b, *c, *d]),
        S::Gaussian { mean, sd } => ("gaussmf", vec![*sd, *mean]),
        S::GaussianProduct {
            mean_a,
            sd_a,
            mean_b,
            sd_b,
        } => ("gauss2mf", vec![*sd_a, *mean_a, *sd_b, *mean_b]),
        S::Bell {
            center,
            width,
            slope,
        } => ("gbellmf", vec![*width, *slope, *center]),
        S::Sigmoid { inflection, slope } => ("sigmf", vec![*slope, *inflection]),
        S::SigmoidDifference {
            left,
            rising,
            falling,
            right,
        } => ("dsigmf", vec![*rising, *left, *falling, *right]),
        S::SigmoidProduct {
            left,
            rising,
            falling,
            right,
        } => ("psigmf", vec![*rising, *left, *falling, *right]),
        S::PiShape {
            bottom_left,
            top_left,
            top_right,
            bottom_right,
        } => (
            "pimf",
            vec![*bottom_left, *top_left, *top_right, *bottom_right],
        ),
        S::SShape { start, end } => ("smf", vec![*start, *end]),
        S::ZShape { start, end } => ("zmf", vec![*start, *end]),
        S::Ramp { start, end } if fuzzylite => ("rampmf", vec![*start, *end]),
        S::Ramp { start, end } if start < end => ("linsmf", vec![*start, *end]),
        S::Ramp { start, end } => ("linzmf", vec![*end, *start]),
        S::Constant { value } => ("constant", vec![*value]),
        S::Linear {
            coefficients,
            constant,
        } => {
            let mut all = coefficients.clone();
            all.push(*constant);
            ("linear", all)
        }
        S::Rectangle { start, end } if fuzzylite => ("rectmf", vec![*start, *end]),
        S::Concave { inflection, end } if fuzzylite => ("concavemf", vec![*inflection, *end]),
        S::Cosine { center, width } if fuzzylite => ("cosinemf", vec![*center, *width]),
        S::Spike { center, width } if fuzzylite => ("spikemf", vec![*center, *width]),
        S::Binary { start, direction } if fuzzylite => ("binarymf", vec![*start, *direction]),
        S::Discrete { xs, ys } if fuzzylite => (
            "discretemf",
            xs.iter().zip(ys).flat_map(|(x, y)| [*x, *y]).collect(),
        ),
        S::Function { source, .. } if fuzzylite && shape.height == 1.0 => {
            return Ok(format!("'function',[{source}]"));
        }
        other => {
            return Err(format!(
                "`{}` has no {} membership type",
                other.name(),
                if fuzzylite { "fuzzylite FIS" } else { "MATLAB" }
            ))
        }
    };
    let mut params = params;
    if shape.height != 1.0 {
        // fuzzylite reads one number past the parameters as the height.
        if !fuzzylite || shape.kind.is_takagi_sugeno() {
            return Err(format!(
                "its height {} cannot be written in a .fis {}",
                format_f64(shape.height),
                if fuzzylite {
                    "for this term"
                } else {
                    "that MATLAB reads"
                }
            ));
        }
        params.push(shape.height);
    }
    let list: Vec<String> = params.iter().map(|v| format_f64(*v)).collect();
    Ok(format!("'{class}',[{}]", list.join(" ")))
}
