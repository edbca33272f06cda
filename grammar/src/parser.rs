//! Text -> AST. pest does the recognising; this module lowers its pairs into
//! the typed tree of [`crate::ast`] and turns pest errors into diagnostics.
//!
//! Parsing never panics on any input: the lowering only relies on shapes that
//! the grammar guarantees, and the property tests feed it arbitrary text.

use crate::ast::Rule as Rule_;
use crate::ast::{
    BinaryOp, BlockOp, Conclusion, Expr, Fallback, File, Formula, Hedge, Ident, Item, Number,
    OpArg, OpValue, Property, Proposition, RuleBlock, ShapeArg, System, TermDecl, Unit, VarKind,
    Variable,
};
use crate::diagnostic::Diagnostic;
use crate::span::Span;
use pest::iterators::Pair;
use pest::Parser as _;

mod generated {
    #[derive(pest_derive::Parser)]
    #[grammar = "fuzz.pest"]
    pub(crate) struct FuzzParser;
}
use generated::{FuzzParser, Rule};

/// Parses a whole `.fuzz` source text.
///
/// On a syntax error it keeps going item by item (each `system`, `input`,
/// `output` and `rules` that starts a line) so that every broken item is
/// reported, not only the first.
pub fn parse(source: &str) -> Result<File, Vec<Diagnostic>> {
    // pest recurses once per nesting level, so the depth is checked first.
    let first = match crate::depth::scan(source, 0) {
        Ok(()) => match FuzzParser::parse(Rule::file, source) {
            Ok(mut pairs) => {
                return Ok(pairs.next().map(lower_file).unwrap_or_default());
            }
            Err(e) => syntax_diagnostic(&e, source, 0),
        },
        Err(deep) => deep,
    };
    let mut errors = recover_item_errors(source);
    if errors.is_empty() {
        errors.push(first);
    }
    Err(errors)
}

/// pest's parse of one chunk, after the nesting scan; errors point into the file.
fn parse_chunk(
    entry: Rule,
    chunk: &str,
    offset: usize,
) -> Result<pest::iterators::Pairs<'_, Rule>, Diagnostic> {
    crate::depth::scan(chunk, offset)?;
    FuzzParser::parse(entry, chunk).map_err(|e| syntax_diagnostic(&e, chunk, offset))
}

/// Parses one rule written in `.fuzz`/FLL syntax whose text may have been
/// rewritten before parsing (the FLL reader escapes keyword names): `map` takes a byte of `text` to
/// its place in the file, for the tree's spans and for a syntax error's.
pub(crate) fn parse_rule_mapped(
    text: &str,
    map: crate::shift::Map<'_>,
) -> Result<Rule_, Diagnostic> {
    let moved = |mut d: Diagnostic| {
        d.span = Span::new(map(d.span.start), map(d.span.end));
        d
    };
    let mut pairs = parse_chunk(Rule::rule_only, text, 0).map_err(moved)?;
    let rule = pairs
        .next()
        .and_then(|p| p.into_inner().find(|p| p.as_rule() == Rule::rule));
    let mut rule = rule.map(lower_rule).ok_or_else(|| {
        moved(Diagnostic::error(
            Span::new(0, text.len()),
            "expected a rule",
        ))
    })?;
    crate::shift::rule_mapped(&mut rule, map);
    Ok(rule)
}

/// Parses one formula (the inside of `function(...)`) at byte `offset`.
pub(crate) fn parse_formula_at(text: &str, offset: usize) -> Result<Formula, Diagnostic> {
    parse_formula_mapped(text, &|p| p + offset)
}

/// [`parse_formula_at`] for a formula whose text was rewritten first (the
/// FLL reader escapes keyword names), `map` taking its bytes to the file.
pub(crate) fn parse_formula_mapped(
    text: &str,
    map: crate::shift::Map<'_>,
) -> Result<Formula, Diagnostic> {
    let moved = |mut d: Diagnostic| {
        d.span = Span::new(map(d.span.start), map(d.span.end));
        d
    };
    let mut pairs = parse_chunk(Rule::formula_only, text, 0).map_err(moved)?;
    let f = pairs
        .next()
        .and_then(|p| p.into_inner().find(|p| p.as_rule() == Rule::fexpr));
    let mut f = f.map(lower_fexpr).ok_or_else(|| {
        moved(Diagnostic::error(
            Span::new(0, text.len()),
            "expected a formula",
        ))
    })?;
    crate::shift::formula_mapped(&mut f, map);
    Ok(f)
}

fn recover_item_errors(source: &str) -> Vec<Diagnostic> {
    let starts = item_starts(source);
    let mut errors = Vec::new();
    for (i, &start) in starts.iter().enumerate() {
        let end = starts.get(i + 1).copied().unwrap_or(source.len());
        let chunk = &source[start..end];
        if let Err(d) = parse_chunk(Rule::item_only, chunk, start) {
            errors.push(d);
        }
    }
    if starts.first().is_some_and(|&s| s > 0) {
        let head = &source[..starts[0]];
        if let Err(d) = parse_chunk(Rule::file, head, 0) {
            errors.insert(0, d);
        }
    }
    errors
}

/// Byte offsets of lines whose first word starts a top-level item.
fn item_starts(source: &str) -> Vec<usize> {
    let mut offset = 0;
    let mut starts = Vec::new();
    for line in source.split_inclusive('\n') {
        let word: String = line
            .trim_start()
            .chars()
            .take_while(|c| c.is_ascii_alphanumeric() || *c == '_')
            .collect();
        if matches!(word.as_str(), "system" | "input" | "output" | "rules") {
            starts.push(offset + (line.len() - line.trim_start().len()));
        }
        offset += line.len();
    }
    starts
}

fn syntax_diagnostic(e: &pest::error::Error<Rule>, chunk: &str, offset: usize) -> Diagnostic {
    let pos = match e.location {
        pest::error::InputLocation::Pos(p) => p,
        pest::error::InputLocation::Span((s, _)) => s,
    };
    let found = found_token(chunk, pos);
    let span = Span::new(pos, pos + found.len().max(1)).shifted(offset);
    let expected = match &e.variant {
        pest::error::ErrorVariant::ParsingError { positives, .. } => describe_expected(positives),
        pest::error::ErrorVariant::CustomError { message } => message.clone(),
    };
    let found_text = if found.is_empty() {
        "end of file".to_string()
    } else {
        format!("`{found}`")
    };
    let d = Diagnostic::error(span, format!("expected {expected}, found {found_text}"));
    match hint_for(found) {
        Some(h) => d.with_hint(h),
        None => d,
    }
}

fn found_token(chunk: &str, pos: usize) -> &str {
    let rest = chunk.get(pos..).unwrap_or("");
    let word_len: usize = rest
        .chars()
        .take_while(|c| c.is_alphanumeric() || *c == '_' || *c == '.')
        .map(char::len_utf8)
        .sum();
    let len = if word_len > 0 {
        word_len
    } else {
        rest.chars().next().map_or(0, char::len_utf8)
    };
    rest.get(..len).unwrap_or("").trim_end_matches('\n')
}

/// The keywords `op_key` in `fuzz.pest` takes bare as a block setting's key
/// (`rules (and: min, ...)`); any other keyword there needs its `r#`.
pub(crate) const BARE_KEYS: &[&str] = &["and", "or", "aggregation"];

/// The words the `.fuzz` grammar reserves (`keyword` in `fuzz.pest`): a
/// name must not be one (the importers rename such names).
pub(crate) const KEYWORDS: &[&str] = &[
    "system",
    "input",
    "output",
    "rules",
    "if",
    "then",
    "and",
    "or",
    "is",
    "not",
    "very",
    "somewhat",
    "extremely",
    "seldom",
    "any",
    "with",
    "defuzzify",
    "aggregation",
    "height",
    "clamp",
    "hold",
    "nan",
    "else",
];

fn hint_for(found: &str) -> Option<String> {
    KEYWORDS
        .contains(&found)
        .then(|| format!("`{found}` is a keyword; write `r#{found}` to use it as a name"))
}

fn describe_expected(positives: &[Rule]) -> String {
    let mut names: Vec<&str> = positives.iter().map(|r| rename_rule(*r)).collect();
    names.sort_unstable();
    names.dedup();
    match names.as_slice() {
        [] => "something else".to_string(),
        [one] => (*one).to_string(),
        [init @ .., last] => format!("{} or {last}", init.join(", ")),
    }
}

/// Readable names for grammar rules in error messages.
fn rename_rule(r: Rule) -> &'static str {
    match r {
        Rule::EOI => "end of file",
        Rule::system | Rule::kw_system => "`system`",
        Rule::input_decl | Rule::kw_input => "`input`",
        Rule::output_decl | Rule::kw_output => "`output`",
        Rule::rule_block | Rule::kw_rules => "`rules`",
        Rule::range => "a range `[min, max]`",
        Rule::unit | Rule::bare_unit => "a unit",
        Rule::term_decl => "a term `NAME = shape(...)`",
        Rule::shape => "a shape such as `triangle(a, b, c)`",
        Rule::point => "a point `(x, y)`",
        Rule::height | Rule::kw_height => "`height`",
        Rule::defuzzify | Rule::kw_defuzzify => "`defuzzify`",
        Rule::aggregation | Rule::kw_aggregation => "`aggregation`",
        Rule::no_fire | Rule::kw_no => "`no rule fired`",
        Rule::clamp | Rule::kw_clamp => "`clamp`",
        Rule::fallback => "`hold`, `nan` or a number",
        Rule::block_ops => "operator settings `(and: min, ...)`",
        Rule::block_op | Rule::op_key => "an operator setting `key: value`",
        Rule::op_value => "an operator name",
        Rule::comparator => "a comparison such as `>=`",
        Rule::rule | Rule::kw_if => "a rule `if ... then ...`",
        Rule::label => "a rule label",
        Rule::conclusions | Rule::conclusion => "a conclusion `OUTPUT is TERM`",
        Rule::expr | Rule::conjunction | Rule::proposition => "a condition `VARIABLE is TERM`",
        Rule::hedge => "a hedge",
        Rule::kw_then => "`then`",
        Rule::kw_and => "`and`",
        Rule::kw_or => "`or`",
        Rule::kw_is => "`is`",
        Rule::kw_with => "`with`",
        Rule::kw_any => "`any`",
        Rule::kw_hold => "`hold`",
        Rule::kw_nan => "`nan`",
        Rule::kw_else => "`else`",
        Rule::kw_rule => "`rule`",
        Rule::kw_fired => "`fired`",
        Rule::string | Rule::string_inner => "a quoted description",
        Rule::number | Rule::fnumber => "a number",
        Rule::formula => "a formula `function(...)`",
        Rule::fexpr | Rule::fproduct | Rule::funary | Rule::fpower | Rule::fcall | Rule::fvar => {
            "an expression"
        }
        Rule::fadd_op | Rule::fmul_op => "an operator",
        Rule::ident | Rule::keyword => "a name",
        _ => "a token",
    }
}

fn span_of(pair: &Pair<Rule>) -> Span {
    let s = pair.as_span();
    Span::new(s.start(), s.end())
}

fn ident(pair: Pair<Rule>) -> Ident {
    let text = pair.as_str();
    Ident {
        name: text.strip_prefix("r#").unwrap_or(text).to_string(),
        span: span_of(&pair),
    }
}

fn number(pair: Pair<Rule>) -> Number {
    Number {
        // The grammar only admits text that Rust's f64 parser accepts.
        value: pair.as_str().parse().unwrap_or(f64::NAN),
        span: span_of(&pair),
    }
}

fn string(pair: Pair<Rule>) -> String {
    pair.into_inner()
        .next()
        .map(|p| p.as_str().to_string())
        .unwrap_or_default()
}

fn lower_file(file: Pair<Rule>) -> File {
    let mut out = File::default();
    for pair in file.into_inner() {
        match pair.as_rule() {
            Rule::system => out.system = Some(lower_system(pair)),
            Rule::input_decl => out
                .items
                .push(Item::Variable(lower_variable(pair, VarKind::Input))),
            Rule::output_decl => out
                .items
                .push(Item::Variable(lower_variable(pair, VarKind::Output))),
            Rule::rule_block => out.items.push(Item::Rules(lower_block(pair))),
            _ => {}
        }
    }
    out
}

fn lower_system(pair: Pair<Rule>) -> System {
    let mut name = None;
    let mut description = None;
    for p in pair.into_inner() {
        match p.as_rule() {
            Rule::ident => name = Some(ident(p)),
            Rule::string => description = Some(string(p)),
            _ => {}
        }
    }
    System {
        name: name.unwrap_or_else(|| Ident {
            name: String::new(),
            span: Span::default(),
        }),
        description,
    }
}

fn lower_variable(pair: Pair<Rule>, kind: VarKind) -> Variable {
    let span = span_of(&pair);
    let mut var = Variable {
        kind,
        name: Ident {
            name: String::new(),
            span,
        },
        description: None,
        min: Number { value: 0.0, span },
        max: Number { value: 0.0, span },
        range_span: span,
        unit: None,
        terms: Vec::new(),
        properties: Vec::new(),
        span,
    };
    for p in pair.into_inner() {
        match p.as_rule() {
            Rule::ident => var.name = ident(p),
            Rule::string => var.description = Some(string(p)),
            Rule::range => {
                var.range_span = span_of(&p);
                let mut bounds = p.into_inner().map(number);
                if let (Some(lo), Some(hi)) = (bounds.next(), bounds.next()) {
                    var.min = lo;
                    var.max = hi;
                }
            }
            Rule::unit => var.unit = lower_unit(p),
            Rule::term_decl => var.terms.push(lower_term(p)),
            Rule::defuzzify => var.properties.push(Property::Defuzzify(first_op_value(p))),
            Rule::aggregation => var
                .properties
                .push(Property::Aggregation(first_op_value(p))),
            Rule::no_fire => var.properties.push(lower_no_fire(p)),
            Rule::clamp => var.properties.push(Property::Clamp(span_of(&p))),
            _ => {}
        }
    }
    var
}

fn lower_unit(pair: Pair<Rule>) -> Option<Unit> {
    let span = span_of(&pair);
    let inner = pair.into_inner().next()?;
    let quoted = inner.as_rule() == Rule::string;
    let text = if quoted {
        string(inner)
    } else {
        inner.as_str().to_string()
    };
    Some(Unit { text, quoted, span })
}

fn lower_term(pair: Pair<Rule>) -> TermDecl {
    let span = span_of(&pair);
    let mut inner = pair.into_inner();
    let name = inner.next().map(ident);
    let mut term = TermDecl {
        name: name.unwrap_or(Ident {
            name: String::new(),
            span,
        }),
        shape: Ident {
            name: String::new(),
            span,
        },
        args: Vec::new(),
        args_span: span,
        formula: None,
        height: None,
        span,
    };
    for p in inner {
        match p.as_rule() {
            Rule::shape => lower_shape(p, &mut term),
            Rule::formula => {
                let s = span_of(&p);
                term.shape = Ident {
                    name: "function".to_string(),
                    span: Span::new(s.start, s.start + "function".len()),
                };
                term.args_span = s;
                term.formula = p.into_inner().next().map(lower_fexpr);
            }
            Rule::height => {
                term.height = p
                    .into_inner()
                    .find(|q| q.as_rule() == Rule::number)
                    .map(number)
            }
            _ => {}
        }
    }
    term
}

fn lower_shape(pair: Pair<Rule>, term: &mut TermDecl) {
    let whole = span_of(&pair);
    let mut inner = pair.into_inner();
    if let Some(name) = inner.next() {
        term.shape = ident(name);
    }
    term.args_span = Span::new(term.shape.span.end, whole.end);
    for arg in inner {
        match arg.as_rule() {
            Rule::number => term.args.push(ShapeArg::Number(number(arg))),
            Rule::point => {
                let s = span_of(&arg);
                let mut xy = arg.into_inner().map(number);
                if let (Some(x), Some(y)) = (xy.next(), xy.next()) {
                    term.args.push(ShapeArg::Point(x, y, s));
                }
            }
            _ => {}
        }
    }
}

fn lower_fexpr(pair: Pair<Rule>) -> Formula {
    let span = span_of(&pair);
    match pair.as_rule() {
        Rule::fexpr | Rule::fproduct => lower_chain(pair),
        Rule::funary => {
            let parts: Vec<Pair<Rule>> = pair.into_inner().collect();
            let negations = parts.iter().filter(|p| p.as_rule() == Rule::fneg).count();
            let mut value = parts
                .into_iter()
                .find(|p| p.as_rule() == Rule::fpower)
                .map(lower_fexpr)
                .unwrap_or(Formula::Number(f64::NAN, span));
            for _ in 0..negations {
                value = Formula::Neg(Box::new(value), span);
            }
            value
        }
        Rule::fpower => {
            let mut inner = pair.into_inner();
            let base = inner
                .next()
                .map(lower_fexpr)
                .unwrap_or(Formula::Number(f64::NAN, span));
            match inner.next() {
                Some(exp) => Formula::Binary(
                    BinaryOp::Pow,
                    Box::new(base),
                    Box::new(lower_fexpr(exp)),
                    span,
                ),
                None => base,
            }
        }
        Rule::fcall => {
            let mut inner = pair.into_inner();
            let name = inner.next().map(ident).unwrap_or(Ident {
                name: String::new(),
                span,
            });
            Formula::Call(name, inner.map(lower_fexpr).collect(), span)
        }
        Rule::fvar => Formula::Var(pair.into_inner().next().map(ident).unwrap_or(Ident {
            name: String::new(),
            span,
        })),
        _ => Formula::Number(pair.as_str().parse().unwrap_or(f64::NAN), span),
    }
}

/// A run of `+ -` or `* / %` becomes one [`Formula::Chain`], built by a loop.
/// A parenthesised run of the same level in first place (`(a + b) + c`) is
/// spliced in: it means the same left-to-right fold, and the formatter prints
/// it without the parentheses, so the round trip gives the same tree.
fn lower_chain(pair: Pair<Rule>) -> Formula {
    let span = span_of(&pair);
    let mut inner = pair.into_inner();
    let first = inner
        .next()
        .map(lower_fexpr)
        .unwrap_or(Formula::Number(f64::NAN, span));
    let mut rest = Vec::new();
    while let (Some(op), Some(rhs)) = (inner.next(), inner.next()) {
        let op = match op.as_str() {
            "+" => BinaryOp::Add,
            "-" => BinaryOp::Sub,
            "*" => BinaryOp::Mul,
            "/" => BinaryOp::Div,
            _ => BinaryOp::Mod,
        };
        rest.push((op, lower_fexpr(rhs)));
    }
    if rest.is_empty() {
        return first;
    }
    let level = crate::depth::chain_precedence(&rest);
    match first {
        Formula::Chain(head, mut earlier, _)
            if crate::depth::chain_precedence(&earlier) == level =>
        {
            earlier.append(&mut rest);
            Formula::Chain(head, earlier, span)
        }
        first => Formula::Chain(Box::new(first), rest, span),
    }
}

fn first_op_value(pair: Pair<Rule>) -> OpValue {
    let span = span_of(&pair);
    pair.into_inner()
        .find(|p| p.as_rule() == Rule::op_value)
        .map(lower_op_value)
        .unwrap_or_else(|| OpValue {
            name: Ident {
                name: String::new(),
                span,
            },
            args: Vec::new(),
            span,
        })
}

fn lower_op_value(pair: Pair<Rule>) -> OpValue {
    let span = span_of(&pair);
    let mut inner = pair.into_inner();
    let name = inner.next().map(ident).unwrap_or(Ident {
        name: String::new(),
        span,
    });
    let args = inner
        .map(|a| match a.as_rule() {
            Rule::number => OpArg::Number(number(a)),
            Rule::comparator => OpArg::Comparator(a.as_str().to_string(), span_of(&a)),
            _ => OpArg::Word(ident(a)),
        })
        .collect();
    OpValue { name, args, span }
}

fn lower_no_fire(pair: Pair<Rule>) -> Property {
    let span = span_of(&pair);
    let mut fallbacks = pair
        .into_inner()
        .filter(|p| p.as_rule() == Rule::fallback)
        .map(lower_fallback);
    let first = fallbacks.next().unwrap_or(Fallback::Nan(span));
    Property::NoFire {
        first,
        second: fallbacks.next(),
        span,
    }
}

fn lower_fallback(pair: Pair<Rule>) -> Fallback {
    let span = span_of(&pair);
    match pair.into_inner().next() {
        Some(p) if p.as_rule() == Rule::number => Fallback::Value(number(p)),
        Some(p) if p.as_rule() == Rule::kw_hold => Fallback::Hold(span),
        _ => Fallback::Nan(span),
    }
}

fn lower_block(pair: Pair<Rule>) -> RuleBlock {
    let mut block = RuleBlock {
        name: None,
        ops: Vec::new(),
        rules: Vec::new(),
        span: span_of(&pair),
    };
    let mut header_end = block.span.start + "rules".len();
    for p in pair.into_inner() {
        match p.as_rule() {
            Rule::ident => {
                header_end = p.as_span().end();
                block.name = Some(ident(p));
            }
            Rule::block_ops => {
                header_end = p.as_span().end();
                block.ops = p.into_inner().map(lower_block_op).collect();
            }
            Rule::rule => block.rules.push(lower_rule(p)),
            _ => {}
        }
    }
    block.span = Span::new(block.span.start, header_end);
    block
}

fn lower_block_op(pair: Pair<Rule>) -> BlockOp {
    let span = span_of(&pair);
    let mut inner = pair.into_inner();
    let key = inner.next().map(ident).unwrap_or(Ident {
        name: String::new(),
        span,
    });
    let value = inner.next().map(lower_op_value).unwrap_or(OpValue {
        name: key.clone(),
        args: Vec::new(),
        span,
    });
    BlockOp { key, value }
}

fn lower_rule(pair: Pair<Rule>) -> Rule_ {
    let span = span_of(&pair);
    let mut rule = Rule_ {
        label: None,
        antecedent: Expr::And(Vec::new()),
        conclusions: Vec::new(),
        weight: None,
        span,
    };
    for p in pair.into_inner() {
        match p.as_rule() {
            Rule::label => rule.label = Some(ident(p)),
            Rule::expr => rule.antecedent = lower_expr(p),
            Rule::conclusions => {
                rule.conclusions = p
                    .into_inner()
                    .filter(|c| c.as_rule() == Rule::conclusion)
                    .map(lower_conclusion)
                    .collect()
            }
            Rule::number => rule.weight = Some(number(p)),
            _ => {}
        }
    }
    rule
}

fn lower_expr(pair: Pair<Rule>) -> Expr {
    let operands: Vec<Expr> = pair
        .into_inner()
        .filter(|p| p.as_rule() == Rule::conjunction)
        .map(lower_conjunction)
        .collect();
    collapse(operands, Expr::Or)
}

fn lower_conjunction(pair: Pair<Rule>) -> Expr {
    let operands: Vec<Expr> = pair
        .into_inner()
        .filter_map(|p| match p.as_rule() {
            Rule::expr => Some(lower_expr(p)),
            Rule::proposition => Some(Expr::Prop(lower_proposition(p))),
            _ => None,
        })
        .collect();
    collapse(operands, Expr::And)
}

/// One operand stays itself; nested operands of the same connective are
/// flattened so that `(a and b) and c` and `a and b and c` are one tree.
fn collapse(operands: Vec<Expr>, make: fn(Vec<Expr>) -> Expr) -> Expr {
    if operands.len() == 1 {
        return operands.into_iter().next().unwrap_or(Expr::And(Vec::new()));
    }
    let is_and = matches!(make(Vec::new()), Expr::And(_));
    let mut flat = Vec::with_capacity(operands.len());
    for op in operands {
        match op {
            Expr::And(inner) if is_and => flat.extend(inner),
            Expr::Or(inner) if !is_and => flat.extend(inner),
            other => flat.push(other),
        }
    }
    make(flat)
}

fn lower_hedge(pair: &Pair<Rule>) -> Hedge {
    match pair.as_str() {
        "not" => Hedge::Not,
        "very" => Hedge::Very,
        "somewhat" => Hedge::Somewhat,
        "extremely" => Hedge::Extremely,
        _ => Hedge::Seldom,
    }
}

fn lower_proposition(pair: Pair<Rule>) -> Proposition {
    let span = span_of(&pair);
    let mut prop = Proposition {
        var: Ident {
            name: String::new(),
            span,
        },
        hedges: Vec::new(),
        term: None,
        span,
    };
    let mut seen_var = false;
    for p in pair.into_inner() {
        match p.as_rule() {
            Rule::ident if !seen_var => {
                prop.var = ident(p);
                seen_var = true;
            }
            Rule::ident => prop.term = Some(ident(p)),
            Rule::hedge => prop.hedges.push(lower_hedge(&p)),
            _ => {}
        }
    }
    prop
}

fn lower_conclusion(pair: Pair<Rule>) -> Conclusion {
    let span = span_of(&pair);
    let mut idents = Vec::new();
    let mut hedges = Vec::new();
    for p in pair.into_inner() {
        match p.as_rule() {
            Rule::ident => idents.push(ident(p)),
            Rule::hedge => hedges.push(lower_hedge(&p)),
            _ => {}
        }
    }
    let mut idents = idents.into_iter();
    let blank = Ident {
        name: String::new(),
        span,
    };
    Conclusion {
        var: idents.next().unwrap_or(blank.clone()),
        hedges,
        term: idents.next().unwrap_or(blank),
        span,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `KEYWORDS` restates the `keyword` rule of `fuzz.pest` (pest cannot
    /// export it); the importers' renaming trusts the two to agree.
    #[test]
    fn a_byte_order_mark_before_the_file_is_skipped() {
        let text = "input a [0, 1]\n  T = ramp(0, 1)\n";
        let plain = parse(text).expect("parses");
        let marked = parse(&format!("\u{FEFF}{text}")).expect("a BOM first is no error");
        assert_eq!(marked.items.len(), plain.items.len());
        // Spans stay in the text as read: the BOM is three bytes before them.
        let span = |f: &crate::ast::File| match &f.items[0] {
            crate::ast::Item::Variable(v) => v.name.span.start,
            crate::ast::Item::Rules(_) => unreachable!(),
        };
        assert_eq!(span(&marked), span(&plain) + 3);
        // Anywhere else it is a stray character, as before.
        assert!(parse(&format!("{text}\u{FEFF}")).is_err());
    }

    #[test]
    fn keywords_are_the_grammars_keyword_rule() {
        let pest = include_str!("fuzz.pest");
        let rule = &pest[pest.find("\nkeyword = ").expect("keyword rule")..];
        let alternatives = &rule[..rule.find("~ !ident_char").expect("end of the rule")];
        let words: Vec<&str> = alternatives.split('"').skip(1).step_by(2).collect();
        assert_eq!(words, KEYWORDS);
    }

    #[test]
    fn every_keyword_is_refused_as_a_name() {
        let head = "input ";
        for kw in KEYWORDS {
            let errors = parse(&format!("{head}{kw} [0, 1]\n  A = ramp(0, 1)\n")).expect_err(kw);
            let hint = format!("`{kw}` is a keyword");
            assert!(
                errors.iter().any(|e| e.span.start == head.len()
                    && e.hint.as_ref().is_some_and(|h| h.contains(&hint))),
                "{kw}: {errors:?}"
            );
        }
    }

    #[test]
    fn every_keyword_is_a_name_written_raw_and_formats_back_raw() {
        for kw in KEYWORDS {
            let src = format!(
                "input r#{kw} [0, 1]\n  r#{kw} = ramp(0, 1)\n\noutput y [0, 1]\n  A = ramp(0, 1)\n\n\
                 rules\n  r#{kw}: if r#{kw} is r#{kw} then y is A\n"
            );
            let file = parse(&src).unwrap_or_else(|e| panic!("{kw}: {e:?}"));
            let v = file.variables().next().expect("input");
            assert_eq!(v.name.name, *kw, "the name is stored without its r#");
            let printed = crate::format(&file, &src);
            assert!(
                printed.contains(&format!("if r#{kw} is r#{kw} then")),
                "{printed}"
            );
            assert_eq!(parse(&printed).expect("reparses"), file);
            // Every other place a name stands: a shape, a formula's function,
            // a setting's key, value and word argument.
            let src = format!(
                "input a [0, 1]\n  A = r#{kw}(0, 1)\n  F = function(r#{kw}(x))\n\n\
                 output y [0, 1]\n  A = ramp(0, 1)\n  aggregation r#{kw}(r#{kw})\n\n\
                 rules (r#{kw}: r#{kw}, and: r#{kw})\n  if a is A then y is A\n"
            );
            let file = parse(&src).unwrap_or_else(|e| panic!("{kw}: {e:?}"));
            let printed = crate::format(&file, &src);
            let reparsed = parse(&printed).unwrap_or_else(|e| panic!("{kw}: {e:?}\n{printed}"));
            assert_eq!(reparsed, file, "{printed}");
        }
        // The first rule of an unnamed block may have a label.
        let labelled = "input a [0, 1]\n  A = ramp(0, 1)\n\nrules\n  R1: if a is A then a is A\n";
        let file = parse(labelled).expect("a label is not the block's name");
        let block = file.blocks().next().expect("block");
        assert!(block.name.is_none());
        assert_eq!(
            block.rules[0].label.as_ref().map(|l| l.name.as_str()),
            Some("R1")
        );
        // A raw name that is no keyword is the name itself.
        let file = parse("input r#speed [0, 1]\n  A = ramp(0, 1)\n").expect("parses");
        assert!(crate::format(&file, "").starts_with("input speed [0, 1]"));
    }
}
