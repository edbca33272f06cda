//! Checks of variables: ranges, terms and their shapes, output properties.

use super::Context;
use crate::model::{
    BlockModel, Defuzz, IntegralMethod, NoFire, OutputModel, Scheme, TermModel, VarModel,
    WeightedKind,
};
use crate::ops::{SNorm, TNorm, SNORM_NAMES};
use crate::shape::{find_spec, Shape, ShapeKind, SHAPES};
use flexnav_grammar::ast::{
    Fallback, File, OpArg, OpValue, Property, ShapeArg, TermDecl, VarKind, Variable,
};
use flexnav_grammar::{did_you_mean, format_f64, Diagnostic, Span};
use std::collections::HashMap;

/// An output whose aggregation and defuzzifier checks wait for the rule blocks.
#[derive(Debug)]
pub(crate) struct PendingOutput {
    var: VarModel,
    defuzz: Option<(Defuzz, Span)>,
    defuzz_written: bool,
    aggregation: Option<SNorm>,
    no_fire: NoFire,
    clamp: bool,
    name_span: Span,
}

pub(crate) fn check_variables(
    cx: &mut Context,
    file: &File,
) -> (Vec<VarModel>, Vec<PendingOutput>) {
    let n_inputs = file
        .variables()
        .filter(|v| v.kind == VarKind::Input)
        .count();
    // Where each variable's value sits while evaluating: inputs, then outputs.
    let mut values: HashMap<&str, u32> = HashMap::new();
    for (i, v) in file
        .variables()
        .filter(|v| v.kind == VarKind::Input)
        .enumerate()
    {
        values.entry(v.name.name.as_str()).or_insert(i as u32);
    }
    for (i, v) in file
        .variables()
        .filter(|v| v.kind == VarKind::Output)
        .enumerate()
    {
        values
            .entry(v.name.name.as_str())
            .or_insert((n_inputs + i) as u32);
    }
    let mut seen: HashMap<&str, Span> = HashMap::new();
    let (mut inputs, mut outputs) = (Vec::new(), Vec::new());
    for v in file.variables() {
        if seen.contains_key(v.name.name.as_str()) {
            cx.push(duplicate(v.name.span, "variable", &v.name.name));
        } else {
            seen.insert(&v.name.name, v.name.span);
        }
        let var = check_variable(cx, v, n_inputs, &values);
        match v.kind {
            VarKind::Input => {
                reject_output_properties(cx, v);
                inputs.push(var);
            }
            VarKind::Output => outputs.push(check_output_properties(cx, v, var)),
        }
    }
    (inputs, outputs)
}

fn duplicate(span: Span, what: &str, name: &str) -> Diagnostic {
    Diagnostic::error(span, format!("duplicate {what} `{name}`"))
        .with_hint("a declaration of this name comes earlier; rename one of them")
}

fn check_variable(
    cx: &mut Context,
    v: &Variable,
    n_inputs: usize,
    values: &HashMap<&str, u32>,
) -> VarModel {
    let (min, max) = (v.min.value, v.max.value);
    if !(min.is_finite() && max.is_finite()) {
        cx.push(Diagnostic::error(
            v.range_span,
            format!("the range of `{}` must be finite", v.name.name),
        ));
    } else if !(max - min).is_finite() {
        // Every grid, plot and sampled output divides the width: past
        // f64::MAX it is infinite, and they gave NaN or never ended.
        cx.push(
            Diagnostic::error(
                v.range_span,
                format!(
                    "the range of `{}` is wider than the largest number: max - min is not finite",
                    v.name.name
                ),
            )
            .with_hint("narrow the range (its width must be below 1.8e308)"),
        );
    } else if min >= max {
        let d = Diagnostic::error(
            v.range_span,
            format!(
                "empty range [{}, {}] for `{}`",
                format_f64(min),
                format_f64(max),
                v.name.name
            ),
        );
        if min == max {
            // A point: an input is read as it comes, an output has no
            // width to defuzzify over.
            cx.suspicious(d.with_hint("an output over it defuzzifies to NaN"));
        } else {
            cx.push(d.with_hint("write the range as [min, max] with min < max"));
        }
    }
    if v.terms.is_empty() {
        cx.suspicious(Diagnostic::error(
            v.name.span,
            format!("`{}` has no terms", v.name.name),
        ));
    }
    let mut seen: HashMap<&str, Span> = HashMap::new();
    let mut terms = Vec::new();
    for t in &v.terms {
        if seen.contains_key(t.name.name.as_str()) {
            let d = duplicate(
                t.name.span,
                &format!("term in `{}`", v.name.name),
                &t.name.name,
            );
            if cx.lenient {
                cx.push(
                    Diagnostic::warning(d.span, d.message).with_hint(
                        "rules read this one, the last of the name, as fuzzylite 8 does",
                    ),
                );
            } else {
                cx.push(d);
            }
        } else {
            seen.insert(&t.name.name, t.name.span);
        }
        let shape = check_term(cx, v, t, n_inputs, values);
        terms.push(TermModel {
            name: t.name.name.clone(),
            shape,
        });
    }
    VarModel {
        name: v.name.name.clone(),
        description: v.description.clone(),
        unit: v.unit.as_ref().map(|u| u.text.clone()),
        min,
        max,
        terms,
        clamp: v.kind == VarKind::Input
            && v.properties.iter().any(|p| matches!(p, Property::Clamp(_))),
    }
}

/// Checks one term and builds its shape; on error returns a harmless placeholder.
fn check_term(
    cx: &mut Context,
    v: &Variable,
    t: &TermDecl,
    n_inputs: usize,
    values: &HashMap<&str, u32>,
) -> Shape {
    // Stands in for a broken term so that later checks do not trip over it.
    let (lo, hi) = (v.min.value, v.max.value);
    let placeholder = Shape {
        kind: ShapeKind::Triangle {
            a: lo,
            b: 0.5 * (lo + hi),
            c: hi,
        },
        height: 1.0,
    };
    let height = t.height.as_ref().map_or(1.0, |h| h.value);
    super::finite::height(cx, t);
    if let Some(f) = &t.formula {
        let shape = check_formula(cx, t, f, values, height);
        // Only a formula that compiled (its constants finite) is sampled.
        if let Some(ShapeKind::Function { code, .. }) = shape.as_ref().map(|s| &s.kind) {
            super::finite::formula_values(cx, v, t, code);
        }
        return shape.unwrap_or(placeholder);
    }
    let Some(spec) = find_spec(&t.shape.name) else {
        let mut d = Diagnostic::error(t.shape.span, format!("unknown shape `{}`", t.shape.name));
        if let Some(s) = did_you_mean(&t.shape.name, SHAPES.iter().map(|s| s.name)) {
            d = d.with_hint(format!("did you mean `{s}`?"));
        }
        cx.push(d);
        return placeholder;
    };
    let takagi_sugeno = matches!(spec.name, "constant" | "linear");
    if takagi_sugeno && v.kind == VarKind::Input {
        cx.push(Diagnostic::error(
            t.shape.span,
            format!(
                "`{}` terms are Takagi-Sugeno consequents and only belong to outputs",
                spec.name
            ),
        ));
        return placeholder;
    }
    let Some((numbers, points)) = split_args(cx, t, spec.name) else {
        return placeholder;
    };
    if !arity_ok(
        cx,
        t,
        spec.name,
        spec.params,
        numbers.len(),
        points.len(),
        n_inputs,
    ) {
        return placeholder;
    }
    let Some(kind) = ShapeKind::build(spec.name, &numbers, &points) else {
        cx.push(Diagnostic::error(
            t.args_span,
            format!("cannot build `{}` from these parameters", spec.name),
        ));
        return placeholder;
    };
    if let Some(problem) = parameter_problem(&kind) {
        cx.push(Diagnostic::error(
            t.args_span,
            format!("{problem} in term `{}`", t.name.name),
        ));
        return placeholder;
    }
    let shape = Shape { kind, height };
    if !takagi_sugeno {
        check_in_range(cx, v, t, &shape);
    }
    shape
}

/// A term's numbers and `(x, y)` points.
type ShapeArgs = (Vec<f64>, Vec<(f64, f64)>);

/// Compiles a `function(...)` term against the file's variable names.
fn check_formula(
    cx: &mut Context,
    t: &TermDecl,
    f: &flexnav_grammar::ast::Formula,
    values: &HashMap<&str, u32>,
    height: f64,
) -> Option<Shape> {
    let mut code = Vec::new();
    let mut errors = Vec::new();
    let depth =
        crate::formula::compile(f, &|name| values.get(name).copied(), &mut code, &mut errors);
    let failed = !errors.is_empty();
    cx.diagnostics.extend(errors);
    if depth > crate::formula::MAX_DEPTH {
        cx.push(Diagnostic::error(
            t.args_span,
            format!(
                "formula of term `{}` nests too deeply (more than {} levels)",
                t.name.name,
                crate::formula::MAX_DEPTH
            ),
        ));
        return None;
    }
    if failed {
        return None;
    }
    let source = flexnav_grammar::format_formula(f);
    Some(Shape {
        kind: ShapeKind::Function { code, source },
        height,
    })
}

fn split_args(cx: &mut Context, t: &TermDecl, shape: &str) -> Option<ShapeArgs> {
    let mut numbers = Vec::new();
    let mut points = Vec::new();
    for arg in &t.args {
        match arg {
            ShapeArg::Number(n) if shape != "discrete" => numbers.push(n.value),
            ShapeArg::Point(x, y, _) if shape == "discrete" => points.push((x.value, y.value)),
            other => {
                let expected = if shape == "discrete" {
                    "points `(x, y)`"
                } else {
                    "plain numbers"
                };
                cx.push(Diagnostic::error(
                    other.span(),
                    format!("`{shape}` takes {expected}"),
                ));
                return None;
            }
        }
    }
    let all = || {
        numbers
            .iter()
            .chain(points.iter().flat_map(|(x, y)| [x, y]))
    };
    // Shoulders may reach infinity (fuzzylite allows it for these three).
    let infinity_ok = matches!(shape, "trapezoid" | "triangle" | "binary");
    let finite = all().all(|v| v.is_finite() || (infinity_ok && !v.is_nan()));
    if !finite {
        cx.push(Diagnostic::error(
            t.args_span,
            format!("`{shape}` parameters must be finite"),
        ));
        return None;
    }
    Some((numbers, points))
}

fn arity_ok(
    cx: &mut Context,
    t: &TermDecl,
    shape: &str,
    params: &[&str],
    numbers: usize,
    points: usize,
    n_inputs: usize,
) -> bool {
    let (ok, expected) = match shape {
        "discrete" => (points >= 2, "at least two points `(x, y)`".to_string()),
        "linear" => (
            numbers == n_inputs + 1,
            format!(
                "{} coefficients (one per input, in declaration order, then the constant)",
                n_inputs + 1
            ),
        ),
        _ => (
            numbers == params.len(),
            format!("{} parameters ({})", params.len(), params.join(", ")),
        ),
    };
    if !ok {
        let found = if shape == "discrete" { points } else { numbers };
        cx.push(
            Diagnostic::error(
                t.args_span,
                format!("`{shape}` takes {expected}, found {found}"),
            )
            .with_hint(format!("term `{}`", t.name.name)),
        );
    }
    ok
}

/// What is wrong with a shape's parameters, if anything.
fn parameter_problem(kind: &ShapeKind) -> Option<String> {
    use ShapeKind as S;
    let ordered = |v: &[f64]| v.windows(2).all(|w| w[0] <= w[1]);
    match kind {
        S::Triangle { a, b, c } if !(ordered(&[*a, *b, *c]) && a < c) => Some("triangle points out of order (need a <= b <= c, a < c)".into()),
        S::Trapezoid { a, b, c, d } if !(ordered(&[*a, *b, *c, *d]) && a < d) => Some("trapezoid points out of order (need a <= b <= c <= d, a < d)".into()),
        S::PiShape { bottom_left, top_left, top_right, bottom_right }
            if !ordered(&[*bottom_left, *top_left, *top_right, *bottom_right]) || bottom_left >= bottom_right =>
        {
            Some("pi points out of order (need bottom_left <= top_left <= top_right <= bottom_right)".into())
        }
        S::Ramp { start, end } | S::SShape { start, end } | S::ZShape { start, end } if start == end => Some("start and end are equal".into()),
        S::Rectangle { start, end } | S::SemiEllipse { start, end } if start >= end => Some("start must be below end".into()),
        S::Gaussian { sd, .. } if *sd <= 0.0 => Some("standard deviation must be positive".into()),
        S::GaussianProduct { sd_a, sd_b, .. } if *sd_a <= 0.0 || *sd_b <= 0.0 => Some("standard deviations must be positive".into()),
        S::Bell { width, .. } if *width == 0.0 => Some("width must not be zero".into()),
        S::Cosine { width, .. } | S::Spike { width, .. } if *width <= 0.0 => Some("width must be positive".into()),
        S::Concave { inflection, end } if inflection == end => Some("inflection and end are equal".into()),
        S::Binary { start, direction } if start == direction => Some("direction must differ from start".into()),
        S::Discrete { xs, ys } if !ordered(xs) => Some("discrete points must be sorted by x".into()).filter(|_| !ys.is_empty()),
        S::Discrete { ys, .. } if ys.iter().any(|y| !(0.0..=1.0).contains(y)) => Some("discrete memberships must be in [0, 1]".into()),
        _ => None,
    }
}

/// A term must reach full membership inside its variable's range, and must
/// not be zero across the whole range: either is a misplaced breakpoint.
fn check_in_range(cx: &mut Context, v: &Variable, t: &TermDecl, shape: &Shape) {
    let (min, max) = (v.min.value, v.max.value);
    if min.partial_cmp(&max) != Some(std::cmp::Ordering::Less) {
        return;
    }
    let range = format!("[{}, {}]", format_f64(min), format_f64(max));
    if let Some((lo, hi)) = shape.kind.core() {
        if hi < min || lo > max {
            cx.suspicious(
                Diagnostic::error(
                    t.args_span,
                    format!(
                        "term `{}` peaks outside the range {range} of `{}`",
                        t.name.name, v.name.name
                    ),
                )
                .with_hint("move its breakpoints inside the range, or widen the range"),
            );
            return;
        }
    }
    let all_zero = super::range_points(min, max).all(|x| shape.kind.membership(x, &[]) == 0.0);
    if all_zero {
        cx.suspicious(Diagnostic::error(
            t.args_span,
            format!(
                "term `{}` is zero over the whole range {range} of `{}`",
                t.name.name, v.name.name
            ),
        ));
    }
}

fn reject_output_properties(cx: &mut Context, v: &Variable) {
    for p in &v.properties {
        let (span, what) = match p {
            Property::Defuzzify(o) => (o.span, "defuzzify"),
            Property::Aggregation(o) => (o.span, "aggregation"),
            Property::NoFire { span, .. } => (*span, "no rule fired"),
            // An input may be clamped to its range (fuzzylite's lock-range).
            Property::Clamp(_) => continue,
        };
        cx.push(Diagnostic::error(
            span,
            format!(
                "`{what}` only applies to outputs, and `{}` is an input",
                v.name.name
            ),
        ));
    }
}

fn check_output_properties(cx: &mut Context, v: &Variable, var: VarModel) -> PendingOutput {
    let mut out = PendingOutput {
        var,
        defuzz: None,
        defuzz_written: false,
        aggregation: None,
        no_fire: NoFire {
            hold: false,
            value: f64::NAN,
        },
        clamp: false,
        name_span: v.name.span,
    };
    let mut seen: HashMap<&str, ()> = HashMap::new();
    for p in &v.properties {
        let (key, span) = match p {
            Property::Defuzzify(o) => ("defuzzify", o.span),
            Property::Aggregation(o) => ("aggregation", o.span),
            Property::NoFire { span, .. } => ("no rule fired", *span),
            Property::Clamp(s) => ("clamp", *s),
        };
        if seen.insert(key, ()).is_some() {
            cx.push(Diagnostic::error(
                span,
                format!("`{key}` is given twice for `{}`", v.name.name),
            ));
            continue;
        }
        match p {
            Property::Defuzzify(o) => {
                out.defuzz_written = true;
                out.defuzz = check_defuzzify(cx, o).map(|d| (d, o.span));
            }
            Property::Aggregation(o) => out.aggregation = snorm(cx, o, "aggregation"),
            Property::NoFire {
                first,
                second,
                span,
            } => out.no_fire = check_no_fire(cx, first, second.as_ref(), *span),
            Property::Clamp(_) => out.clamp = true,
        }
    }
    out
}

/// Resolves an s-norm name.
pub(crate) fn snorm(cx: &mut Context, o: &OpValue, what: &str) -> Option<SNorm> {
    let found = SNORM_NAMES
        .iter()
        .find(|(n, _)| *n == o.name.name)
        .map(|(_, s)| *s);
    if found.is_none() {
        let mut d = Diagnostic::error(o.name.span, format!("unknown {what} `{}`", o.name.name));
        if let Some(s) = did_you_mean(&o.name.name, SNORM_NAMES.iter().map(|(n, _)| *n)) {
            d = d.with_hint(format!("did you mean `{s}`?"));
        } else {
            let all: Vec<&str> = SNORM_NAMES.iter().map(|(n, _)| *n).collect();
            d = d.with_hint(format!("expected one of {}", all.join(", ")));
        }
        cx.push(d);
    }
    if found.is_some() && !o.args.is_empty() {
        cx.push(Diagnostic::error(
            o.span,
            format!("`{}` takes no arguments", o.name.name),
        ));
    }
    found
}

const DEFUZZIFIERS: &[&str] = &[
    "centroid",
    "bisector",
    "smallest_of_maximum",
    "mean_of_maximum",
    "largest_of_maximum",
    "som",
    "mom",
    "lom",
    "weighted_average",
    "weighted_sum",
];

/// fuzzylite's default resolution, used when a file names none.
use crate::model::RESOLUTIONS;

const DEFAULT_RESOLUTION: usize = 1000;

fn check_defuzzify(cx: &mut Context, o: &OpValue) -> Option<Defuzz> {
    let method = match o.name.name.as_str() {
        "centroid" => IntegralMethod::Centroid,
        "bisector" => IntegralMethod::Bisector,
        "smallest_of_maximum" | "som" => IntegralMethod::SmallestOfMaximum,
        "mean_of_maximum" | "mom" => IntegralMethod::MeanOfMaximum,
        "largest_of_maximum" | "lom" => IntegralMethod::LargestOfMaximum,
        "weighted_average" | "weighted_sum" => return check_weighted(cx, o),
        other => {
            let mut d = Diagnostic::error(o.name.span, format!("unknown defuzzifier `{other}`"));
            d = match did_you_mean(other, DEFUZZIFIERS.iter().copied()) {
                Some(s) => d.with_hint(format!("did you mean `{s}`?")),
                None => d.with_hint(format!("expected one of {}", DEFUZZIFIERS.join(", "))),
            };
            cx.push(d);
            return None;
        }
    };
    let scheme = check_scheme(cx, o)?;
    Some(Defuzz::Integral { method, scheme })
}

fn check_scheme(cx: &mut Context, o: &OpValue) -> Option<Scheme> {
    let bad = |cx: &mut Context, span: Span| {
        cx.push(
            Diagnostic::error(span, format!("bad settings for `{}`", o.name.name)).with_hint(
                "write `(midpoint, N)`, `(endpoint, N)`, `(exact)` or `(N)` (midpoint rule)",
            ),
        );
        None
    };
    let resolution = |cx: &mut Context, n: &flexnav_grammar::ast::Number| {
        let (lo, hi) = (*RESOLUTIONS.start(), *RESOLUTIONS.end());
        let ok = n.value.fract() == 0.0 && (lo as f64..=hi as f64).contains(&n.value);
        if !ok {
            cx.push(Diagnostic::error(
                n.span,
                format!("resolution must be a whole number from {lo} to {hi}"),
            ));
        }
        ok.then_some(n.value as usize)
    };
    match o.args.as_slice() {
        [] => Some(Scheme::Midpoint(DEFAULT_RESOLUTION)),
        [OpArg::Number(n)] => resolution(cx, n).map(Scheme::Midpoint),
        [OpArg::Word(w)] if w.name == "exact" => Some(Scheme::Exact),
        [OpArg::Word(w)] if w.name == "midpoint" => Some(Scheme::Midpoint(DEFAULT_RESOLUTION)),
        [OpArg::Word(w), OpArg::Number(n)] if w.name == "midpoint" => {
            resolution(cx, n).map(Scheme::Midpoint)
        }
        [OpArg::Word(w), OpArg::Number(n)] if w.name == "endpoint" => {
            resolution(cx, n).map(Scheme::Endpoint)
        }
        [OpArg::Word(w), ..] if !matches!(w.name.as_str(), "midpoint" | "endpoint" | "exact") => {
            let mut d =
                Diagnostic::error(w.span, format!("unknown integration scheme `{}`", w.name));
            if let Some(s) = did_you_mean(&w.name, ["midpoint", "endpoint", "exact"]) {
                d = d.with_hint(format!("did you mean `{s}`?"));
            }
            cx.push(d);
            None
        }
        _ => bad(cx, o.span),
    }
}

fn check_weighted(cx: &mut Context, o: &OpValue) -> Option<Defuzz> {
    let kind = match o.args.as_slice() {
        [] => WeightedKind::TakagiSugeno,
        [OpArg::Word(w)] if w.name == "takagi_sugeno" => WeightedKind::TakagiSugeno,
        [OpArg::Word(w)] if w.name == "tsukamoto" => WeightedKind::Tsukamoto,
        _ => {
            cx.push(Diagnostic::error(o.span, format!("bad settings for `{}`", o.name.name)).with_hint("write `(takagi_sugeno)` or `(tsukamoto)`, or nothing to infer it from the terms"));
            return None;
        }
    };
    Some(if o.name.name == "weighted_sum" {
        Defuzz::WeightedSum(kind)
    } else {
        Defuzz::WeightedAverage(kind)
    })
}

fn check_no_fire(
    cx: &mut Context,
    first: &Fallback,
    second: Option<&Fallback>,
    span: Span,
) -> NoFire {
    super::finite::fallback(cx, first);
    if let Some(f) = second {
        super::finite::fallback(cx, f);
    }
    let value_of = |f: &Fallback| match f {
        Fallback::Value(n) => n.value,
        _ => f64::NAN,
    };
    match (first, second) {
        (Fallback::Hold(_), None) => NoFire {
            hold: true,
            value: f64::NAN,
        },
        (Fallback::Hold(_), Some(Fallback::Hold(s))) => {
            cx.push(Diagnostic::error(
                *s,
                "`hold else hold` has nothing to fall back to",
            ));
            NoFire {
                hold: true,
                value: f64::NAN,
            }
        }
        (Fallback::Hold(_), Some(f)) => NoFire {
            hold: true,
            value: value_of(f),
        },
        (f, None) => NoFire {
            hold: false,
            value: value_of(f),
        },
        (_, Some(_)) => {
            cx.push(
                Diagnostic::error(span, "`else` only follows `hold`")
                    .with_hint("write `no rule fired => hold else VALUE`"),
            );
            NoFire {
                hold: false,
                value: value_of(first),
            }
        }
    }
}

/// Settles each output's aggregation and checks its defuzzifier against its
/// terms and the implication of the blocks that write it.
pub(crate) fn finish_outputs(
    cx: &mut Context,
    pending: Vec<PendingOutput>,
    blocks: &super::rules::Blocks,
) -> Vec<OutputModel> {
    let (blocks, block_aggregation) = blocks;
    pending
        .into_iter()
        .enumerate()
        .map(|(index, p)| finish_output(cx, index, p, blocks, block_aggregation))
        .collect()
}

fn finish_output(
    cx: &mut Context,
    index: usize,
    p: PendingOutput,
    blocks: &[BlockModel],
    block_aggregation: &[Option<SNorm>],
) -> OutputModel {
    let writers: Vec<usize> = blocks
        .iter()
        .enumerate()
        .filter(|(_, b)| {
            b.rules
                .iter()
                .any(|r| r.conclusions.iter().any(|c| c.output == index))
        })
        .map(|(i, _)| i)
        .collect();
    let name = &p.var.name;
    let mut aggregation = p.aggregation;
    if aggregation.is_none() {
        let from_blocks: Vec<SNorm> = writers
            .iter()
            .filter_map(|&b| block_aggregation[b])
            .collect();
        if from_blocks.windows(2).any(|w| w[0] != w[1]) {
            cx.push(
                Diagnostic::error(
                    p.name_span,
                    format!("the blocks writing `{name}` disagree on its aggregation"),
                )
                .with_hint("give the output its own `aggregation` line"),
            );
        }
        aggregation = from_blocks.first().copied();
    }
    let defuzz = match p.defuzz {
        Some((d, span)) => {
            check_defuzz_fits(cx, name, &p.var, d, span, aggregation, &writers, blocks);
            d
        }
        None => {
            if !p.defuzz_written {
                cx.push(
                    Diagnostic::error(p.name_span, format!("output `{name}` has no defuzzifier"))
                        .with_hint("add a line such as `defuzzify centroid(midpoint, 100)`"),
                );
            }
            Defuzz::Integral {
                method: IntegralMethod::Centroid,
                scheme: Scheme::Midpoint(DEFAULT_RESOLUTION),
            }
        }
    };
    let integral = matches!(defuzz, Defuzz::Integral { .. });
    if integral {
        check_one_implication(cx, name, p.name_span, &writers, blocks);
    }
    if integral && aggregation.is_none() {
        cx.push(
            Diagnostic::error(p.name_span, format!("output `{name}` has no aggregation"))
                .with_hint(
                    "add `aggregation max` to the output, or `aggregation: max` to its rule block",
                ),
        );
    }
    OutputModel {
        var: p.var,
        defuzz,
        aggregation,
        no_fire: p.no_fire,
        clamp: p.clamp,
    }
}

/// An integrated output's sets are cut by one implication (the table keeps
/// one per output), so blocks that would cut them differently are refused
/// rather than evaluated with the last block's for all of them.
fn check_one_implication(
    cx: &mut Context,
    name: &str,
    span: Span,
    writers: &[usize],
    blocks: &[BlockModel],
) {
    let mut implications = writers.iter().map(|&b| blocks[b].implication);
    let Some(first) = implications.next() else {
        return;
    };
    if let Some(other) = implications.find(|&t| t != first) {
        cx.push(
            Diagnostic::error(
                span,
                format!(
                    "the blocks writing `{name}` disagree on its implication (`{}` and `{}`)",
                    first.name(),
                    other.name()
                ),
            )
            .with_hint("give every block that concludes this output the same `implication`"),
        );
    }
}

#[allow(clippy::too_many_arguments)]
fn check_defuzz_fits(
    cx: &mut Context,
    name: &str,
    var: &VarModel,
    d: Defuzz,
    span: Span,
    aggregation: Option<SNorm>,
    writers: &[usize],
    blocks: &[BlockModel],
) {
    let ts = var
        .terms
        .iter()
        .filter(|t| t.shape.kind.is_takagi_sugeno())
        .count();
    match d {
        Defuzz::Integral { scheme, .. } => {
            if ts > 0 {
                cx.push(Diagnostic::error(span, format!("`{name}` has constant or linear terms, which need `weighted_average` or `weighted_sum`")));
            }
            if scheme == Scheme::Exact {
                check_exact(cx, name, var, span, aggregation, writers, blocks);
            }
            for t in &var.terms {
                if let ShapeKind::Function { code, .. } = &t.shape.kind {
                    if crate::formula::reads_variables(code) {
                        cx.push(Diagnostic::error(span, format!("term `{}` of `{name}` reads other variables, but an integrated output is sampled once, when the rules are compiled", t.name)).with_hint("let the formula read only `x`, or use a weighted defuzzifier"));
                    }
                }
            }
        }
        Defuzz::WeightedAverage(kind) | Defuzz::WeightedSum(kind) => {
            let fits = |t: &TermModel| match kind {
                WeightedKind::TakagiSugeno => {
                    t.shape.kind.is_takagi_sugeno()
                        || matches!(t.shape.kind, ShapeKind::Function { .. })
                }
                WeightedKind::Tsukamoto => t.shape.kind.is_monotonic(),
            };
            let inferred_tsukamoto = kind == WeightedKind::TakagiSugeno
                && ts == 0
                && var.terms.iter().all(|t| t.shape.kind.is_monotonic());
            if !inferred_tsukamoto {
                for t in var.terms.iter().filter(|t| !fits(t)) {
                    let need = match kind {
                        WeightedKind::TakagiSugeno => "a constant or linear term",
                        WeightedKind::Tsukamoto => {
                            "a monotonic term (ramp, sigmoid, s, z, concave, arc)"
                        }
                    };
                    cx.push(Diagnostic::error(
                        span,
                        format!(
                            "term `{}` of `{name}` is not {need}, as this defuzzifier needs",
                            t.name
                        ),
                    ));
                }
            }
        }
    }
}

fn check_exact(
    cx: &mut Context,
    name: &str,
    var: &VarModel,
    span: Span,
    aggregation: Option<SNorm>,
    writers: &[usize],
    blocks: &[BlockModel],
) {
    if let Some(t) = var
        .terms
        .iter()
        .find(|t| !t.shape.kind.is_piecewise_linear())
    {
        cx.push(
            Diagnostic::error(
                span,
                format!(
                    "exact integration needs piecewise-linear terms, and `{}` of `{name}` is not",
                    t.name
                ),
            )
            .with_hint("use `(midpoint, N)` for smooth shapes"),
        );
    }
    if !matches!(aggregation, None | Some(SNorm::Maximum) | Some(SNorm::Sum)) {
        cx.push(Diagnostic::error(
            span,
            format!("exact integration of `{name}` needs aggregation `max` or `sum`"),
        ));
    }
    for &b in writers {
        if !matches!(blocks[b].implication, TNorm::Minimum | TNorm::Product) {
            cx.push(Diagnostic::error(span, format!("exact integration of `{name}` needs implication `min` or `product` in every block that writes it")));
            break;
        }
    }
}
