//! Checks of rule blocks: operator settings, rules, names in conditions and
//! conclusions, and the order in which chained outputs are computed.

use super::vars::snorm;
use super::{Context, Names};
use crate::model::{BlockModel, ConclusionModel, Condition, RuleModel, VarRef};
use crate::ops::{Activation, Comparison, SNorm, TNorm, ACTIVATION_NAMES, TNORM_NAMES};
use flexnav_grammar::ast::{
    BlockOp, Conclusion, Expr, File, OpArg, OpValue, Proposition, Rule, RuleBlock, VarKind,
};
use flexnav_grammar::{did_you_mean, format_f64, Diagnostic};
use std::collections::{HashMap, HashSet};

/// Blocks in order, and each block's `aggregation:` setting for its outputs.
pub(crate) type Blocks = (Vec<BlockModel>, Vec<Option<SNorm>>);

pub(crate) fn check_blocks(cx: &mut Context, file: &File, names: &Names) -> Blocks {
    // Output terms that earlier rules conclude: what a condition on an output may read.
    let mut concluded: HashSet<(usize, usize)> = HashSet::new();
    let mut labels: HashMap<String, ()> = HashMap::new();
    let mut rule_number = 0;
    let mut models = Vec::new();
    let mut aggregations = Vec::new();
    for block in file.blocks() {
        let (mut model, aggregation, enabled) = check_ops(cx, block);
        if block.rules.is_empty() {
            cx.push(Diagnostic::warning(
                block.span,
                "this rule block has no rules",
            ));
        }
        let general = model.activation == Activation::General;
        let mut this_block = Vec::new();
        for rule in &block.rules {
            rule_number += 1;
            let reader = Reader {
                names,
                file,
                concluded: &concluded,
                general,
            };
            let checked = check_rule(cx, rule, rule_number, &reader, &mut labels);
            let pairs = checked.conclusions.iter().map(|c| (c.output, c.term));
            if !enabled {
                continue;
            }
            if general {
                concluded.extend(pairs);
            } else {
                this_block.extend(pairs);
            }
            model.rules.push(checked);
        }
        concluded.extend(this_block);
        // A disabled block is checked like any other, then left out of the
        // model: it never runs (fuzzylite's `enabled: false`).
        if enabled {
            models.push(model);
            aggregations.push(aggregation);
        }
    }
    (models, aggregations)
}

const BLOCK_KEYS: &[&str] = &[
    "and",
    "or",
    "implication",
    "activation",
    "aggregation",
    "enabled",
];

fn check_ops(cx: &mut Context, block: &RuleBlock) -> (BlockModel, Option<SNorm>, bool) {
    let mut model = BlockModel {
        name: block.name.as_ref().map(|n| n.name.clone()),
        and: TNorm::Minimum,
        or: SNorm::Maximum,
        implication: TNorm::Minimum,
        activation: Activation::General,
        rules: Vec::new(),
    };
    let mut aggregation = None;
    let mut enabled = true;
    let mut seen: HashMap<&str, ()> = HashMap::new();
    for BlockOp { key, value } in &block.ops {
        if seen.insert(key.name.as_str(), ()).is_some() {
            cx.push(Diagnostic::error(
                key.span,
                format!("`{}` is set twice in this block", key.name),
            ));
            continue;
        }
        match key.name.as_str() {
            "and" => model.and = tnorm(cx, value, "conjunction").unwrap_or(model.and),
            "or" => model.or = snorm(cx, value, "disjunction").unwrap_or(model.or),
            "implication" => {
                model.implication = tnorm(cx, value, "implication").unwrap_or(model.implication)
            }
            "activation" => model.activation = activation(cx, value).unwrap_or(model.activation),
            "aggregation" => aggregation = snorm(cx, value, "aggregation"),
            "enabled" => match value.name.name.as_str() {
                "true" => {}
                "false" => enabled = false,
                other => cx.push(Diagnostic::error(
                    value.span,
                    format!("`enabled` is `true` or `false`, found `{other}`"),
                )),
            },
            other => {
                let mut d = Diagnostic::error(key.span, format!("unknown block setting `{other}`"));
                d = match did_you_mean(other, BLOCK_KEYS.iter().copied()) {
                    Some(s) => d.with_hint(format!("did you mean `{s}`?")),
                    None => d.with_hint(format!("expected one of {}", BLOCK_KEYS.join(", "))),
                };
                cx.push(d);
            }
        }
    }
    (model, aggregation, enabled)
}

fn tnorm(cx: &mut Context, o: &OpValue, what: &str) -> Option<TNorm> {
    let found = TNORM_NAMES
        .iter()
        .find(|(n, _)| *n == o.name.name)
        .map(|(_, t)| *t);
    if found.is_none() {
        let mut d = Diagnostic::error(o.name.span, format!("unknown {what} `{}`", o.name.name));
        d = match did_you_mean(&o.name.name, TNORM_NAMES.iter().map(|(n, _)| *n)) {
            Some(s) => d.with_hint(format!("did you mean `{s}`?")),
            None => d.with_hint(format!(
                "expected one of {}",
                TNORM_NAMES
                    .iter()
                    .map(|(n, _)| *n)
                    .collect::<Vec<_>>()
                    .join(", ")
            )),
        };
        cx.push(d);
    } else if !o.args.is_empty() {
        cx.push(Diagnostic::error(
            o.span,
            format!("`{}` takes no arguments", o.name.name),
        ));
    }
    found
}

fn activation(cx: &mut Context, o: &OpValue) -> Option<Activation> {
    let count = |a: Option<&OpArg>| match a {
        None => Some(1),
        Some(OpArg::Number(n)) if n.value >= 1.0 && n.value.fract() == 0.0 => {
            Some(n.value as usize)
        }
        _ => None,
    };
    let threshold = |a: Option<&OpArg>| match a {
        None => Some(0.0),
        Some(OpArg::Number(n)) if (0.0..=1.0).contains(&n.value) => Some(n.value),
        _ => None,
    };
    let args = &o.args;
    let result = match (o.name.name.as_str(), args.len()) {
        ("general", 0) => Some(Activation::General),
        ("proportional", 0) => Some(Activation::Proportional),
        ("first", 0..=2) => count(args.first())
            .zip(threshold(args.get(1)))
            .map(|(count, threshold)| Activation::First { count, threshold }),
        ("last", 0..=2) => count(args.first())
            .zip(threshold(args.get(1)))
            .map(|(count, threshold)| Activation::Last { count, threshold }),
        ("highest", 0..=1) => count(args.first()).map(Activation::Highest),
        ("lowest", 0..=1) => count(args.first()).map(Activation::Lowest),
        ("threshold", 2) => match (&args[0], &args[1]) {
            (OpArg::Comparator(c, _), OpArg::Number(n)) => {
                Comparison::parse(c).map(|c| Activation::Threshold(c, n.value))
            }
            _ => None,
        },
        (name, _) if !ACTIVATION_NAMES.contains(&name) => {
            let mut d = Diagnostic::error(o.name.span, format!("unknown activation `{name}`"));
            d = match did_you_mean(name, ACTIVATION_NAMES.iter().copied()) {
                Some(s) => d.with_hint(format!("did you mean `{s}`?")),
                None => d.with_hint(format!("expected one of {}", ACTIVATION_NAMES.join(", "))),
            };
            cx.push(d);
            return None;
        }
        _ => None,
    };
    if result.is_none() {
        cx.push(Diagnostic::error(o.span, format!("bad settings for activation `{}`", o.name.name)).with_hint(
            "write general, proportional, first(N, THRESHOLD), last(N, THRESHOLD), highest(N), lowest(N) or threshold(>=, VALUE)",
        ));
    }
    result
}

/// What a rule may read: inputs, and output terms that earlier rules conclude.
struct Reader<'a> {
    names: &'a Names<'a>,
    file: &'a File,
    concluded: &'a HashSet<(usize, usize)>,
    general: bool,
}

fn check_rule(
    cx: &mut Context,
    rule: &Rule,
    number: usize,
    reader: &Reader,
    labels: &mut HashMap<String, ()>,
) -> RuleModel {
    let label = match &rule.label {
        Some(l) => {
            if labels.insert(l.name.clone(), ()).is_some() {
                cx.push(Diagnostic::error(
                    l.span,
                    format!("duplicate rule label `{}`", l.name),
                ));
            }
            l.name.clone()
        }
        None => format!("#{number}"),
    };
    let weight = rule.weight.as_ref().map_or(1.0, |w| {
        if !(0.0..=1.0).contains(&w.value) {
            cx.push(Diagnostic::error(
                w.span,
                format!("rule weight {} is outside [0, 1]", format_f64(w.value)),
            ));
        }
        w.value
    });
    let antecedent = check_expr(cx, &rule.antecedent, reader);
    let conclusions = rule
        .conclusions
        .iter()
        .filter_map(|c| check_conclusion(cx, c, reader))
        .collect();
    RuleModel {
        label,
        antecedent,
        conclusions,
        weight,
        span: rule.span,
    }
}

fn check_expr(cx: &mut Context, e: &Expr, reader: &Reader) -> Condition {
    match e {
        Expr::And(ops) => Condition::And(ops.iter().map(|o| check_expr(cx, o, reader)).collect()),
        Expr::Or(ops) => Condition::Or(ops.iter().map(|o| check_expr(cx, o, reader)).collect()),
        Expr::Prop(p) => check_proposition(cx, p, reader),
    }
}

fn unknown_variable(cx: &mut Context, names: &Names, var: &flexnav_grammar::ast::Ident) {
    let mut d = Diagnostic::error(var.span, format!("unknown variable `{}`", var.name));
    if let Some(s) = did_you_mean(&var.name, names.var_names()) {
        d = d.with_hint(format!("did you mean `{s}`?"));
    }
    cx.push(d);
}

fn check_proposition(cx: &mut Context, p: &Proposition, reader: &Reader) -> Condition {
    let placeholder = Condition::And(Vec::new());
    let Some((kind, index)) = reader.names.var(&p.var.name) else {
        unknown_variable(cx, reader.names, &p.var);
        return placeholder;
    };
    let term = match &p.term {
        None => None,
        Some(t) => match resolve_term(cx, reader, &p.var.name, kind, t) {
            Some(i) => Some(i),
            None => return placeholder,
        },
    };
    let var = match kind {
        VarKind::Input => VarRef::Input(index),
        VarKind::Output => {
            if let Some(t) = term {
                check_output_read(cx, p, index, t, reader);
            }
            VarRef::Output(index)
        }
    };
    Condition::Prop {
        var,
        term,
        hedges: p.hedges.clone(),
    }
}

/// A condition on an output reads how strongly the rules before it have
/// concluded that term (fuzzylite's semantics); with nothing before it, it
/// would always read 0.
fn check_output_read(
    cx: &mut Context,
    p: &Proposition,
    output: usize,
    term: usize,
    reader: &Reader,
) {
    if reader.concluded.contains(&(output, term)) {
        return;
    }
    let name = &p.var.name;
    let term_name = p.term.as_ref().map_or("", |t| t.name.as_str());
    let hint = if reader.general {
        format!("a condition on an output reads how strongly earlier rules concluded that term; put a rule that concludes `{name} is {term_name}` before this one")
    } else {
        format!("this block's activation evaluates every condition before any conclusion, so only earlier blocks count; conclude `{name} is {term_name}` in an earlier block")
    };
    cx.push(
        Diagnostic::error(
            p.var.span,
            format!("`{name} is {term_name}` is read before any rule concludes it"),
        )
        .with_hint(hint),
    );
}

fn resolve_term(
    cx: &mut Context,
    reader: &Reader,
    var: &str,
    kind: VarKind,
    term: &flexnav_grammar::ast::Ident,
) -> Option<usize> {
    let terms = reader.names.terms_of(reader.file, var);
    // The last term of the name: two are an error in `.fuzz`, and an
    // imported file means what fuzzylite 8 makes of it (its rules look terms
    // up in a name -> term map, where the last declaration wins).
    if let Some(i) = terms.iter().rposition(|t| *t == term.name) {
        return Some(i);
    }
    let kind = match kind {
        VarKind::Input => "input",
        VarKind::Output => "output",
    };
    let mut d = Diagnostic::error(
        term.span,
        format!("unknown term `{}` for {kind} `{var}`", term.name),
    );
    d = match did_you_mean(&term.name, terms.iter().copied()) {
        Some(s) => d.with_hint(format!("did you mean `{s}`?")),
        None => d.with_hint(format!(
            "`{var}` has {}",
            terms
                .iter()
                .map(|t| format!("`{t}`"))
                .collect::<Vec<_>>()
                .join(", ")
        )),
    };
    cx.push(d);
    None
}

fn check_conclusion(cx: &mut Context, c: &Conclusion, reader: &Reader) -> Option<ConclusionModel> {
    let Some((kind, index)) = reader.names.var(&c.var.name) else {
        unknown_variable(cx, reader.names, &c.var);
        return None;
    };
    if kind == VarKind::Input {
        cx.push(Diagnostic::error(
            c.var.span,
            format!(
                "`{}` is an input; a rule can only conclude about outputs",
                c.var.name
            ),
        ));
        return None;
    }
    let term = resolve_term(cx, reader, &c.var.name, kind, &c.term)?;
    Some(ConclusionModel {
        output: index,
        term,
        hedges: c.hedges.clone(),
    })
}
