//! fuzzylite's FLL -> the `.fuzz` syntax tree.
//!
//! The result is an ordinary [`File`] whose spans point into the FLL text, so
//! the engine's checker reports problems against the FLL file's own lines.
//! Anything FLL says that `.fuzz` cannot is an error naming it; nothing is
//! silently dropped.

use crate::ast::{
    BlockOp, Dialect, Fallback, File, Ident, Item, Number, OpArg, OpValue, Property, RuleBlock,
    ShapeArg, System, TermDecl, VarKind, Variable,
};
use crate::diagnostic::Diagnostic;
use crate::span::Span;

/// fuzzylite term class -> `.fuzz` shape, and its parameter count (None: variadic).
const TERMS: &[(&str, &str, Option<usize>)] = &[
    ("Triangle", "triangle", Some(3)),
    ("Trapezoid", "trapezoid", Some(4)),
    ("Rectangle", "rectangle", Some(2)),
    ("Discrete", "discrete", None),
    ("Bell", "bell", Some(3)),
    ("Cosine", "cosine", Some(2)),
    ("Gaussian", "gaussian", Some(2)),
    ("GaussianProduct", "gaussian_product", Some(4)),
    ("PiShape", "pi", Some(4)),
    ("SigmoidDifference", "sigmoid_difference", Some(4)),
    ("SigmoidProduct", "sigmoid_product", Some(4)),
    ("Spike", "spike", Some(2)),
    ("Binary", "binary", Some(2)),
    ("Concave", "concave", Some(2)),
    ("Ramp", "ramp", Some(2)),
    ("Sigmoid", "sigmoid", Some(2)),
    ("SShape", "s", Some(2)),
    ("ZShape", "z", Some(2)),
    ("Arc", "arc", Some(2)),
    ("SemiEllipse", "semi_ellipse", Some(2)),
    ("Constant", "constant", Some(1)),
    ("Linear", "linear", None),
];

/// fuzzylite t-norm classes.
pub(crate) const TNORMS: &[(&str, &str)] = &[
    ("Minimum", "min"),
    ("AlgebraicProduct", "product"),
    ("BoundedDifference", "bounded_difference"),
    ("DrasticProduct", "drastic"),
    ("EinsteinProduct", "einstein"),
    ("HamacherProduct", "hamacher"),
    ("NilpotentMinimum", "nilpotent"),
];

/// fuzzylite s-norm classes.
pub(crate) const SNORMS: &[(&str, &str)] = &[
    ("Maximum", "max"),
    ("AlgebraicSum", "probabilistic"),
    ("BoundedSum", "bounded_sum"),
    ("NormalizedSum", "normalized_sum"),
    ("DrasticSum", "drastic"),
    ("EinsteinSum", "einstein"),
    ("HamacherSum", "hamacher"),
    ("NilpotentMaximum", "nilpotent"),
    ("UnboundedSum", "sum"),
];

/// fuzzylite defuzzifier classes.
pub(crate) const DEFUZZIFIERS: &[(&str, &str)] = &[
    ("Centroid", "centroid"),
    ("Bisector", "bisector"),
    ("SmallestOfMaximum", "smallest_of_maximum"),
    ("MeanOfMaximum", "mean_of_maximum"),
    ("LargestOfMaximum", "largest_of_maximum"),
    ("WeightedAverage", "weighted_average"),
    ("WeightedSum", "weighted_sum"),
];

/// pyfuzzylite 8's resolution when an FLL names none.
const DEFAULT_RESOLUTION: f64 = 1000.0;

/// One `key: value` line, with where its parts are.
struct Line<'a> {
    indented: bool,
    key: &'a str,
    value: &'a str,
    key_span: Span,
    value_span: Span,
}

/// Imports an FLL text.
pub fn import_fll(source: &str) -> Result<File, Vec<Diagnostic>> {
    let mut cx = Importer {
        file: File {
            dialect: Dialect::Imported,
            ..File::default()
        },
        errors: Vec::new(),
        section: Section::None,
        disabled: Vec::new(),
    };
    let mut offset = 0;
    for raw in source.split_inclusive('\n') {
        if let Some(line) = split_line(raw, offset) {
            cx.line(&line);
        }
        offset += raw.len();
    }
    cx.close_section();
    cx.disable_variables();
    if cx.errors.is_empty() {
        Ok(cx.file)
    } else {
        Err(cx.errors)
    }
}

fn split_line(raw: &str, offset: usize) -> Option<Line<'_>> {
    let text = raw.split('#').next().unwrap_or("").trim_end();
    let trimmed = text.trim_start();
    if trimmed.is_empty() {
        return None;
    }
    let indent = text.len() - trimmed.len();
    let (key, value) = match trimmed.split_once(':') {
        Some((k, v)) => (k.trim(), v.trim()),
        None => (trimmed, ""),
    };
    let key_start = offset + indent;
    let value_start = if value.is_empty() {
        key_start + trimmed.len()
    } else {
        offset + text.rfind(value).unwrap_or(indent)
    };
    Some(Line {
        indented: indent > 0,
        key,
        value,
        key_span: Span::new(key_start, key_start + key.len()),
        value_span: Span::new(value_start, value_start + value.len()),
    })
}

enum Section {
    None,
    Variable(Variable),
    Block(RuleBlock),
}

struct Importer {
    file: File,
    errors: Vec<Diagnostic>,
    section: Section,
    /// Variables with `enabled: false`: name, kind, and the value's span.
    disabled: Vec<(String, VarKind, Span)>,
}

impl Importer {
    fn error(&mut self, span: Span, message: impl Into<String>) {
        self.errors.push(Diagnostic::error(span, message));
    }

    fn close_section(&mut self) {
        match std::mem::replace(&mut self.section, Section::None) {
            Section::Variable(v) => self.file.items.push(Item::Variable(v)),
            Section::Block(b) => self.file.items.push(Item::Rules(b)),
            Section::None => {}
        }
    }

    fn line(&mut self, l: &Line) {
        match (l.indented, l.key) {
            (false, "Engine") => {
                self.close_section();
                self.file.system = Some(System {
                    name: ident(l.value, l.value_span),
                    description: None,
                });
            }
            (false, "InputVariable") | (false, "OutputVariable") => {
                self.close_section();
                let kind = if l.key == "InputVariable" {
                    VarKind::Input
                } else {
                    VarKind::Output
                };
                self.section = Section::Variable(new_variable(kind, l));
            }
            (false, "RuleBlock") => {
                self.close_section();
                let name = (!l.value.is_empty()).then(|| ident(l.value, l.value_span));
                self.section = Section::Block(RuleBlock {
                    name,
                    ops: Vec::new(),
                    rules: Vec::new(),
                    span: l.key_span,
                });
            }
            (_, "description") => self.description(l),
            (_, "enabled") => self.enabled(l),
            _ => self.section_line(l),
        }
    }

    /// A disabled rule block becomes `enabled: false`; a disabled variable
    /// is written out after the whole file is read (`disable_variables`).
    fn enabled(&mut self, l: &Line) {
        match (&mut self.section, l.value) {
            (_, "true") => {}
            (Section::Block(b), "false") => b.ops.push(BlockOp {
                key: ident("enabled", l.key_span),
                value: op_value("false", l.value_span, Vec::new()),
            }),
            (Section::Variable(v), "false") => {
                self.disabled
                    .push((v.name.name.clone(), v.kind, l.value_span))
            }
            _ => self.error(
                l.value_span,
                format!("`enabled: {}` cannot be represented in .fuzz here", l.value),
            ),
        }
    }

    /// fuzzylite's disabled variables (pyfuzzylite 8.0.6), written out in
    /// `.fuzz`: a condition on a disabled variable is 0 whatever its hedges
    /// (`any` too), a conclusion on a disabled output records nothing, and
    /// a disabled output is never defuzzified, so its value stays NaN.
    ///
    /// A disabled input gets a term of its own, `function(0)` (0 even at
    /// NaN), which each condition on it reads without hedges. A disabled
    /// output loses every conclusion on it and always gives NaN; a rule
    /// left without conclusions is dropped where that changes nothing (a
    /// general activation); what cannot be written so is refused at its
    /// line.
    fn disable_variables(&mut self) {
        let disabled = std::mem::take(&mut self.disabled);
        for (name, kind, span) in &disabled {
            let Some(v) = self.file.items.iter_mut().find_map(|i| match i {
                Item::Variable(v) if v.name.name == *name && v.kind == *kind => Some(v),
                _ => None,
            }) else {
                continue;
            };
            match kind {
                VarKind::Input => {
                    let mut zero = "disabled".to_string();
                    while v.terms.iter().any(|t| t.name.name == zero) {
                        zero.push('_');
                    }
                    let start = span.start;
                    let map = |p: usize| start + p.min(span.end - span.start);
                    let formula = match crate::parser::parse_formula_mapped("0", &map) {
                        Ok(f) => f,
                        Err(d) => {
                            self.errors.push(d);
                            continue;
                        }
                    };
                    v.terms.push(TermDecl {
                        name: ident(&zero, *span),
                        shape: ident("function", *span),
                        args: Vec::new(),
                        args_span: *span,
                        formula: Some(formula),
                        height: None,
                        span: *span,
                    });
                    for item in &mut self.file.items {
                        if let Item::Rules(b) = item {
                            for rule in &mut b.rules {
                                visit_propositions(&mut rule.antecedent, &mut |p| {
                                    if p.var.name == *name {
                                        p.hedges.clear();
                                        p.term = Some(ident(&zero, p.span));
                                    }
                                });
                            }
                        }
                    }
                }
                VarKind::Output => {
                    v.properties
                        .retain(|p| !matches!(p, Property::NoFire { .. }));
                    v.properties.push(Property::NoFire {
                        first: Fallback::Nan(*span),
                        second: None,
                        span: *span,
                    });
                    let mut errors = Vec::new();
                    for item in &mut self.file.items {
                        let Item::Rules(b) = item else { continue };
                        let general = b.ops.iter().all(|op| {
                            op.key.name != "activation" || op.value.name.name == "general"
                        });
                        b.rules.retain_mut(|rule| {
                            visit_propositions(&mut rule.antecedent, &mut |p| {
                                if p.var.name == *name {
                                    errors.push(Diagnostic::error(
                                        p.span,
                                        format!("a condition on the disabled output `{name}` is not supported (fuzzylite reads it as 0; write `enabled: true` or remove the condition)"),
                                    ));
                                }
                            });
                            let before = rule.conclusions.len();
                            rule.conclusions.retain(|c| c.var.name != *name);
                            if !rule.conclusions.is_empty() || before == 0 {
                                return true;
                            }
                            if !general {
                                errors.push(Diagnostic::error(
                                    rule.span,
                                    format!("this rule concludes only the disabled output `{name}`, but its block's activation counts it among the rules: not supported (write `enabled: true`, or use the General activation)"),
                                ));
                            }
                            false
                        });
                    }
                    self.errors.extend(errors);
                }
            }
        }
    }

    fn description(&mut self, l: &Line) {
        let text = Some(l.value.replace('"', "'"));
        match &mut self.section {
            Section::Variable(v) => v.description = text,
            Section::None => {
                if let Some(s) = &mut self.file.system {
                    s.description = text;
                }
            }
            // A rule block's description has no place in .fuzz; it explains, it does not change results.
            Section::Block(_) => {}
        }
    }

    fn section_line(&mut self, l: &Line) {
        let mut section = std::mem::replace(&mut self.section, Section::None);
        match &mut section {
            Section::Variable(v) => self.variable_line(v, l),
            Section::Block(b) => self.block_line(b, l),
            Section::None => self.error(
                l.key_span,
                format!("unexpected `{}` outside a variable or rule block", l.key),
            ),
        }
        self.section = section;
    }

    fn variable_line(&mut self, v: &mut Variable, l: &Line) {
        match l.key {
            "range" => match numbers(l.value, l.value_span).as_slice() {
                [Some(lo), Some(hi)] => {
                    v.min = lo.clone();
                    v.max = hi.clone();
                    v.range_span = l.value_span;
                }
                _ => self.error(l.value_span, "`range` takes two numbers"),
            },
            "lock-range" => {
                if l.value == "true" {
                    v.properties.push(Property::Clamp(l.key_span));
                }
            }
            "term" => {
                if let Some(t) = self.term(l) {
                    v.terms.push(t);
                }
            }
            "aggregation" if v.kind == VarKind::Output => {
                if l.value != "none" {
                    if let Some(name) = self.class(l, SNORMS, "aggregation") {
                        v.properties.push(Property::Aggregation(op_value(
                            name,
                            l.value_span,
                            Vec::new(),
                        )));
                    }
                }
            }
            "defuzzifier" if v.kind == VarKind::Output => self.defuzzifier(v, l),
            "default" if v.kind == VarKind::Output => self.default(v, l),
            "lock-previous" if v.kind == VarKind::Output => {
                if l.value == "true" {
                    set_hold(v, l.value_span);
                }
            }
            other => self.error(
                l.key_span,
                format!("unknown FLL property `{other}` for a variable"),
            ),
        }
    }

    /// A `term:` line without a type (or without anything): said at the
    /// name, or at `term` when there is none.
    fn untyped_term(&mut self, l: &Line, name: &str, name_span: Span) {
        let form = "FLL writes `term: NAME TYPE PARAMETERS...`, e.g. `term: low Triangle 0 0.5 1`";
        if name.is_empty() {
            self.error(
                l.key_span,
                format!("a term needs a name and a type: {form}"),
            );
        } else {
            self.error(name_span, format!("term `{name}` has no type: {form}"));
        }
    }

    fn term(&mut self, l: &Line) -> Option<TermDecl> {
        let name_at = next_word(l.value, 0);
        let class_at = next_word(l.value, name_at.end);
        let (name, class) = (&l.value[name_at.clone()], &l.value[class_at.clone()]);
        let rest = l.value[class_at.end..].trim();
        let span = |r: std::ops::Range<usize>| {
            Span::new(l.value_span.start + r.start, l.value_span.start + r.end)
        };
        let (name_span, class_span) = (span(name_at), span(class_at));
        let rest_span = Span::new(l.value_span.end - rest.len(), l.value_span.end);
        if class.is_empty() {
            // The type's span would lie past the line's end (the error was
            // shown on the next line, naming the type ``).
            self.untyped_term(l, name, name_span);
            return None;
        }
        if class == "Function" {
            if let Some((at, what)) = pyfuzzylite_only(rest) {
                let start = rest_span.start + at;
                self.error(
                    Span::new(start, start + what.0.len()),
                    format!(
                        "pyfuzzylite's formula syntax `{}` ({}) is not supported in a Function term; {}",
                        what.0, what.1, what.2
                    ),
                );
                return None;
            }
            // Names that are `.fuzz` keywords (`input`) are escaped, as in rules.
            let (text, inserted) = escape_keywords(rest);
            let offset = rest_span.start;
            let map = |p: usize| offset + unescaped(&inserted, p);
            return match crate::parser::parse_formula_mapped(&text, &map) {
                Ok(f) => Some(TermDecl {
                    name: ident(name, name_span),
                    shape: ident("function", class_span),
                    args: Vec::new(),
                    args_span: rest_span,
                    formula: Some(f),
                    height: None,
                    span: l.key_span,
                }),
                Err(d) => {
                    self.errors.push(d);
                    None
                }
            };
        }
        let Some(&(_, shape, arity)) = TERMS.iter().find(|(c, _, _)| *c == class) else {
            self.error(class_span, format!("unknown FLL term type `{class}`"));
            return None;
        };
        let values: Vec<Number> = match numbers(rest, rest_span)
            .into_iter()
            .collect::<Option<Vec<_>>>()
        {
            Some(v) => v,
            None => {
                self.error(rest_span, format!("`{class}` parameters must be numbers"));
                return None;
            }
        };
        let (args, height) = split_height(shape, arity, values);
        Some(TermDecl {
            name: ident(name, name_span),
            shape: ident(shape, class_span),
            args,
            args_span: rest_span,
            formula: None,
            height,
            span: l.key_span,
        })
    }

    fn class(
        &mut self,
        l: &Line,
        table: &[(&str, &'static str)],
        what: &str,
    ) -> Option<&'static str> {
        let class = l.value.split_whitespace().next().unwrap_or("");
        let found = table.iter().find(|(c, _)| *c == class).map(|(_, n)| *n);
        if found.is_none() {
            self.error(l.value_span, format!("unknown FLL {what} `{class}`"));
        }
        found
    }

    fn defuzzifier(&mut self, v: &mut Variable, l: &Line) {
        if l.value == "none" {
            return;
        }
        let Some(name) = self.class(l, DEFUZZIFIERS, "defuzzifier") else {
            return;
        };
        let param = l.value.split_whitespace().nth(1);
        let param_span = param.map_or(l.value_span, |p| sub_span(l.value_span, l.value, p));
        let args = if name.starts_with("weighted") {
            match param {
                Some("TakagiSugeno") => vec![OpArg::Word(ident("takagi_sugeno", param_span))],
                Some("Tsukamoto") => vec![OpArg::Word(ident("tsukamoto", param_span))],
                None | Some("Automatic") => Vec::new(),
                Some(other) => {
                    self.error(
                        param_span,
                        format!("defuzzifier: unknown type `{other}` (expected TakagiSugeno, Tsukamoto or Automatic)"),
                    );
                    return;
                }
            }
        } else {
            let resolution = match param.map(str::parse::<f64>) {
                None => DEFAULT_RESOLUTION,
                Some(Ok(n)) => n,
                Some(Err(_)) => {
                    self.error(
                        param_span,
                        format!(
                            "defuzzifier: resolution `{}` is not a number (write an integer such as 1000)",
                            param.unwrap_or_default()
                        ),
                    );
                    return;
                }
            };
            vec![
                OpArg::Word(ident("midpoint", l.value_span)),
                OpArg::Number(Number {
                    value: resolution,
                    span: param_span,
                }),
            ]
        };
        v.properties
            .push(Property::Defuzzify(op_value(name, l.value_span, args)));
    }

    fn default(&mut self, v: &mut Variable, l: &Line) {
        let fallback = match l.value.parse::<f64>() {
            Ok(x) if x.is_nan() => Fallback::Nan(l.value_span),
            Ok(x) => Fallback::Value(Number {
                value: x,
                span: l.value_span,
            }),
            Err(_) => {
                self.error(l.value_span, "`default` takes a number or nan");
                return;
            }
        };
        match v
            .properties
            .iter_mut()
            .find(|p| matches!(p, Property::NoFire { .. }))
        {
            Some(Property::NoFire { second, .. }) => *second = Some(fallback),
            _ => v.properties.push(Property::NoFire {
                first: fallback,
                second: None,
                span: l.key_span,
            }),
        }
    }

    fn block_line(&mut self, b: &mut RuleBlock, l: &Line) {
        let key = match l.key {
            "conjunction" => "and",
            "disjunction" => "or",
            "implication" => "implication",
            "activation" => "activation",
            "rule" => {
                let offset = l.value_span.start;
                let (text, inserted) = escape_keywords(l.value);
                let map = |p: usize| offset + unescaped(&inserted, p);
                match crate::parser::parse_rule_mapped(&text, &map) {
                    Ok(rule) => b.rules.push(cumulative_hedges(rule)),
                    Err(d) => self.errors.push(d),
                }
                return;
            }
            other => {
                self.error(
                    l.key_span,
                    format!("unknown FLL property `{other}` for a rule block"),
                );
                return;
            }
        };
        if l.value == "none" {
            return;
        }
        let value = if key == "activation" {
            self.activation(l)
        } else {
            let table = if key == "or" { SNORMS } else { TNORMS };
            self.class(l, table, key)
                .map(|n| op_value(n, l.value_span, Vec::new()))
        };
        if let Some(value) = value {
            b.ops.push(BlockOp {
                key: ident(key, l.key_span),
                value,
            });
        }
    }

    fn activation(&mut self, l: &Line) -> Option<OpValue> {
        let mut words = l.value.split_whitespace();
        let class = words.next().unwrap_or("");
        let args: Vec<&str> = words.collect();
        let name = match class {
            "General" => "general",
            "Proportional" => "proportional",
            "First" => "first",
            "Last" => "last",
            "Highest" => "highest",
            "Lowest" => "lowest",
            "Threshold" => "threshold",
            other => {
                self.error(l.value_span, format!("unknown FLL activation `{other}`"));
                return None;
            }
        };
        let args = args
            .iter()
            .map(|a| match a.parse::<f64>() {
                Ok(v) => OpArg::Number(Number {
                    value: v,
                    span: l.value_span,
                }),
                Err(_) => OpArg::Comparator((*a).to_string(), l.value_span),
            })
            .collect();
        Some(op_value(name, l.value_span, args))
    }
}

/// Words FLL's rules use as their own keywords; every other `.fuzz` keyword
/// in a rule is a name (fuzzylite models call variables `input`, `output`).
const FLL_RULE_WORDS: &[&str] = &[
    "if",
    "then",
    "is",
    "and",
    "or",
    "with",
    "not",
    "very",
    "somewhat",
    "extremely",
    "seldom",
    "any",
];

/// The rule text with each name that is a `.fuzz` keyword written as a raw
/// identifier (`r#input`), and the byte positions (in the original text)
/// where an `r#` went in.
fn escape_keywords(rule: &str) -> (String, Vec<usize>) {
    let mut out = String::with_capacity(rule.len() + 8);
    let mut inserted = Vec::new();
    let bytes = rule.as_bytes();
    let is_word = |b: u8| b.is_ascii_alphanumeric() || b == b'_';
    let mut i = 0;
    while i < bytes.len() {
        if is_word(bytes[i]) {
            let start = i;
            while i < bytes.len() && is_word(bytes[i]) {
                i += 1;
            }
            let word = &rule[start..i];
            let name = !FLL_RULE_WORDS.contains(&word) && crate::parser::KEYWORDS.contains(&word);
            if name {
                out.push_str("r#");
                inserted.push(start);
            }
            out.push_str(word);
        } else {
            let c = rule[i..].chars().next().expect("in bounds");
            out.push(c);
            i += c.len_utf8();
        }
    }
    (out, inserted)
}

/// Where byte `p` of the escaped text was in the original: each `r#`
/// inserted before it moves it two bytes on; a byte of an `r#` itself
/// belongs to the name it introduces.
fn unescaped(inserted: &[usize], p: usize) -> usize {
    let mut shift = 0;
    for &at in inserted {
        let escaped_at = at + shift;
        if p < escaped_at {
            break;
        }
        if p < escaped_at + 2 {
            return at;
        }
        shift += 2;
    }
    p - shift
}

/// fuzzylite applies a rule's conclusion hedges to one running degree, so each
/// conclusion also carries the hedges of the conclusions before it (in
/// `then a is very X and b is Y`, `b` gets `very` too). `.fuzz` hedges apply
/// to their own conclusion only, so the import writes the accumulated hedges
/// out in full.
fn cumulative_hedges(mut rule: crate::ast::Rule) -> crate::ast::Rule {
    let mut before: Vec<crate::ast::Hedge> = Vec::new();
    for c in &mut rule.conclusions {
        let own = c.hedges.clone();
        c.hedges.extend(before.iter().copied());
        // Outermost first: this conclusion's own hedges wrap the earlier ones.
        let mut next = own;
        next.extend(before);
        before = next;
    }
    rule
}

/// The first piece of pyfuzzylite's formula syntax that `.fuzz` formulas
/// do not have (its unary `~`, `.-`, `.+` and `!`, `**`, the words `and`
/// and `or`, the constant `pi`), with its byte offset, what it is and what
/// to write instead. Their precedences are pyfuzzylite's own (`~x ^ 2` is
/// `(-x) ^ 2`, `.-x ^ 2` is `-(x ^ 2)`, `and`/`or` give 1 or 0 with NaN
/// true), so they are refused by name rather than read approximately.
fn pyfuzzylite_only(text: &str) -> Option<(usize, (&'static str, &'static str, &'static str))> {
    const SYMBOLS: &[(&str, &str, &str)] = &[
        ("**", "power", "write `^`"),
        (".-", "unary minus", "write `(0 - x)`"),
        (".+", "unary plus", "leave it out"),
        ("~", "negation", "write `(0 - x)`"),
        ("!", "logical not", "write `eq(x, 0)`"),
    ];
    const WORDS: &[(&str, &str, &str)] = &[
        ("and", "logical and", "write `neq(a, 0) * neq(b, 0)`"),
        ("or", "logical or", "write `max(neq(a, 0), neq(b, 0))`"),
        ("pi", "the constant", "write 3.141592653589793"),
    ];
    let bytes = text.as_bytes();
    for (i, _) in text.char_indices() {
        if let Some(s) = SYMBOLS.iter().find(|(s, ..)| text[i..].starts_with(s)) {
            // `1.-2` is a number then a minus, not pyfuzzylite's `.-`.
            let after_digit = i > 0 && bytes[i - 1].is_ascii_digit();
            if !(s.0.starts_with('.') && after_digit) {
                return Some((i, *s));
            }
        }
        let word_start = i == 0 || !(bytes[i - 1].is_ascii_alphanumeric() || bytes[i - 1] == b'_');
        if word_start {
            let end = text[i..]
                .find(|c: char| !(c.is_ascii_alphanumeric() || c == '_'))
                .map_or(text.len(), |e| i + e);
            if let Some(w) = WORDS.iter().find(|(w, ..)| *w == &text[i..end]) {
                return Some((i, *w));
            }
        }
    }
    None
}

/// Calls `f` on every proposition of an antecedent.
fn visit_propositions(e: &mut crate::ast::Expr, f: &mut impl FnMut(&mut crate::ast::Proposition)) {
    match e {
        crate::ast::Expr::And(ops) | crate::ast::Expr::Or(ops) => {
            ops.iter_mut().for_each(|o| visit_propositions(o, f))
        }
        crate::ast::Expr::Prop(p) => f(p),
    }
}

fn ident(name: &str, span: Span) -> Ident {
    Ident {
        name: name.to_string(),
        span,
    }
}

fn op_value(name: &str, span: Span, args: Vec<OpArg>) -> OpValue {
    OpValue {
        name: ident(name, span),
        args,
        span,
    }
}

/// Where the first word of `text` at or after byte `from` lies (empty at
/// the end when there is none). Words are split at any run of whitespace,
/// as fuzzylite splits them: `term: LOW  Triangle 0 1 2` has two spaces
/// before its type, and a split at single spaces took the empty word
/// between them for the type.
fn next_word(text: &str, from: usize) -> std::ops::Range<usize> {
    let rest = &text[from..];
    let start = from + (rest.len() - rest.trim_start().len());
    let end = text[start..]
        .find(char::is_whitespace)
        .map_or(text.len(), |i| start + i);
    start..end
}

fn sub_span(whole: Span, text: &str, part: &str) -> Span {
    let start = whole.start + text.find(part).unwrap_or(0);
    Span::new(start, start + part.len())
}

fn new_variable(kind: VarKind, l: &Line) -> Variable {
    let zero = Number {
        value: 0.0,
        span: l.value_span,
    };
    Variable {
        kind,
        name: ident(l.value, l.value_span),
        description: None,
        min: zero.clone(),
        max: zero,
        range_span: l.value_span,
        unit: None,
        terms: Vec::new(),
        properties: Vec::new(),
        span: l.key_span,
    }
}

/// Space-separated numbers with their spans (`None` for a word that is not one).
fn numbers(text: &str, span: Span) -> Vec<Option<Number>> {
    let mut out = Vec::new();
    let mut search = 0;
    for word in text.split_whitespace() {
        let at = text[search..].find(word).map_or(search, |i| search + i);
        search = at + word.len();
        let s = Span::new(span.start + at, span.start + at + word.len());
        out.push(
            word.parse::<f64>()
                .ok()
                .map(|value| Number { value, span: s }),
        );
    }
    out
}

/// fuzzylite writes an optional height after a term's parameters.
fn split_height(
    shape: &str,
    arity: Option<usize>,
    mut values: Vec<Number>,
) -> (Vec<ShapeArg>, Option<Number>) {
    let height = match (shape, arity) {
        ("discrete", _) if values.len() % 2 == 1 => values.pop(),
        (_, Some(n)) if values.len() == n + 1 && shape != "constant" => values.pop(),
        _ => None,
    };
    let args = if shape == "discrete" {
        values
            .chunks(2)
            .filter(|c| c.len() == 2)
            .map(|c| {
                ShapeArg::Point(
                    c[0].clone(),
                    c[1].clone(),
                    Span::new(c[0].span.start, c[1].span.end),
                )
            })
            .collect()
    } else {
        values.into_iter().map(ShapeArg::Number).collect()
    };
    (args, height.filter(|h| h.value != 1.0))
}

fn set_hold(v: &mut Variable, span: Span) {
    match v
        .properties
        .iter_mut()
        .find(|p| matches!(p, Property::NoFire { .. }))
    {
        Some(Property::NoFire { first, second, .. }) => {
            let previous = std::mem::replace(first, Fallback::Hold(span));
            *second = Some(previous);
        }
        _ => v.properties.push(Property::NoFire {
            first: Fallback::Hold(span),
            second: None,
            span,
        }),
    }
}
