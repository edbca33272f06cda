//! The canonical printer: AST (plus the original text, for its comments) -> source.
//!
//! Canonical means: one blank line between top-level items, two-space indent,
//! term names aligned, terms before properties, parentheses only where `or`
//! sits inside `and`, numbers in Rust's shortest round-trip form. Comments are
//! kept: each is re-attached before the node that follows it, or at the end of
//! the line it trailed. Parsing the output gives an equal AST.

use crate::ast::{
    BinaryOp, Conclusion, Expr, Fallback, File, Formula, Ident, Item, Number, OpArg, OpValue,
    Property, Proposition, Rule, RuleBlock, ShapeArg, TermDecl, VarKind, Variable,
};
use crate::span::Span;

/// Formats `file`, which was parsed from `source`, keeping `source`'s comments.
pub fn format(file: &File, source: &str) -> String {
    let mut p = Printer::new(source);
    if let Some(system) = &file.system {
        p.node(system.name.span, 0, system_line(system));
    }
    for item in &file.items {
        p.blank_line();
        match item {
            Item::Variable(v) => p.variable(v),
            Item::Rules(b) => p.block(b),
        }
    }
    p.finish()
}

fn system_line(system: &crate::ast::System) -> String {
    let mut line = format!("system {}", system.name.spelled());
    if let Some(d) = &system.description {
        line.push_str(&format!(" \"{d}\""));
    }
    line
}

struct Comment {
    offset: usize,
    text: String,
    own_line: bool,
}

struct Printer<'a> {
    source: &'a str,
    comments: Vec<Comment>,
    next_comment: usize,
    lines: Vec<String>,
    last_offset: usize,
}

impl<'a> Printer<'a> {
    fn new(source: &'a str) -> Self {
        Printer {
            source,
            comments: collect_comments(source),
            next_comment: 0,
            lines: Vec::new(),
            last_offset: 0,
        }
    }

    fn blank_line(&mut self) {
        if self.lines.last().is_some_and(|l| !l.is_empty()) {
            self.lines.push(String::new());
        }
    }

    /// Emits the comments that stand before `offset`, then `text` indented.
    fn node(&mut self, span: Span, indent: usize, text: String) {
        self.flush_comments(span.start, indent);
        if self.had_blank_line(self.last_offset, span.start) {
            self.blank_line();
        }
        self.lines.push(format!("{}{text}", "  ".repeat(indent)));
        self.last_offset = self.content_end(span);
    }

    /// Where a node's own text ends. pest's implicit whitespace and comments
    /// after a node's last token can fall inside its span; measuring a blank
    /// line from there would miss one that sits in that tail, and the output
    /// would lose a blank line the previous pass printed.
    fn content_end(&self, span: Span) -> usize {
        let mut end = span.end.min(self.source.len());
        loop {
            let text = self.source.get(span.start..end).unwrap_or("");
            let trimmed = span.start + text.trim_end().len();
            let before = self.comments.partition_point(|c| c.offset < trimmed);
            match before.checked_sub(1).map(|i| &self.comments[i]) {
                Some(c) if c.offset >= span.start && c.offset + c.text.len() == trimmed => {
                    end = c.offset;
                }
                _ => return trimmed,
            }
        }
    }

    fn flush_comments(&mut self, before: usize, indent: usize) {
        while let Some(c) = self.comments.get(self.next_comment) {
            if c.offset >= before {
                break;
            }
            let (offset, own_line) = (c.offset, c.own_line);
            let text = c.text.clone();
            self.next_comment += 1;
            match self.lines.last_mut() {
                Some(last) if !own_line && !last.is_empty() => {
                    last.push_str("  ");
                    last.push_str(&text);
                }
                _ => {
                    if self.had_blank_line(self.last_offset, offset) {
                        self.blank_line();
                    }
                    self.lines.push(format!("{}{text}", "  ".repeat(indent)));
                }
            }
            self.last_offset = offset + text.len();
        }
    }

    /// Whether a whole empty line stands between two offsets.
    fn had_blank_line(&self, from: usize, to: usize) -> bool {
        if from == 0 || to <= from {
            return false;
        }
        let between = self.source.get(from..to).unwrap_or("");
        let lines: Vec<&str> = between.split('\n').collect();
        lines.len() >= 3
            && lines[1..lines.len() - 1]
                .iter()
                .any(|l| l.trim().is_empty())
    }

    fn variable(&mut self, v: &Variable) {
        let head_end = v.terms.first().map_or(v.span.end, |t| t.span.start);
        let header = Span::new(v.span.start, v.range_span.end.min(head_end));
        self.node(header, 0, variable_header(v));
        let width = v
            .terms
            .iter()
            .map(|t| t.name.spelled().len())
            .max()
            .unwrap_or(0);
        for t in &v.terms {
            self.node(t.span, 1, term_line(t, width));
        }
        for prop in &v.properties {
            let (span, text) = property_line(prop);
            self.node(span, 1, text);
        }
    }

    fn block(&mut self, b: &RuleBlock) {
        self.node(b.span, 0, block_header(b));
        for r in &b.rules {
            self.node(r.span, 1, rule_line(r));
        }
    }

    fn finish(mut self) -> String {
        self.flush_comments(usize::MAX, 0);
        let mut out = self.lines.join("\n");
        out.push('\n');
        out
    }
}

/// Finds `#` comments outside quoted strings.
fn collect_comments(source: &str) -> Vec<Comment> {
    let mut out = Vec::new();
    let mut offset = 0;
    for line in source.split_inclusive('\n') {
        let mut in_string = false;
        for (i, ch) in line.char_indices() {
            match ch {
                '"' => in_string = !in_string,
                '#' if !in_string && !crate::names::is_raw_marker(line.as_bytes(), i) => {
                    out.push(Comment {
                        offset: offset + i,
                        text: line[i..].trim_end().to_string(),
                        own_line: line[..i].trim().is_empty(),
                    });
                    break;
                }
                _ => {}
            }
        }
        offset += line.len();
    }
    out
}

fn variable_header(v: &Variable) -> String {
    let kind = match v.kind {
        VarKind::Input => "input",
        VarKind::Output => "output",
    };
    let mut line = format!("{kind} {}", v.name.spelled());
    if let Some(d) = &v.description {
        line.push_str(&format!(" \"{d}\""));
    }
    line.push_str(&format!(" [{}, {}]", num(&v.min), num(&v.max)));
    if let Some(u) = &v.unit {
        if u.quoted {
            line.push_str(&format!(" \"{}\"", u.text));
        } else {
            line.push_str(&format!(" {}", u.text));
        }
    }
    line
}

/// The canonical one-line text of an item, as `format` writes it (for
/// tools that compare or show items one by one, like `flexnav diff`).
pub mod line {
    use crate::ast::{Property, Rule, RuleBlock, TermDecl, Variable};

    /// `NAME = shape(args)`.
    pub fn term(t: &TermDecl) -> String {
        super::term_line(t, 0)
    }

    /// `input NAME "description" [min, max] unit`.
    pub fn variable(v: &Variable) -> String {
        super::variable_header(v)
    }

    /// A variable's property line (`defuzzify ...`, `no rule fired => ...`).
    pub fn property(p: &Property) -> String {
        super::property_line(p).1
    }

    /// `LABEL: if ... then ... with W`.
    pub fn rule(r: &Rule) -> String {
        super::rule_line(r)
    }

    /// `rules NAME (and: ..., ...)`.
    pub fn block(b: &RuleBlock) -> String {
        super::block_header(b)
    }
}

fn term_line(t: &TermDecl, width: usize) -> String {
    if let Some(f) = &t.formula {
        let mut line = format!("{:width$} = function({})", t.name.spelled(), formula(f));
        if let Some(h) = &t.height {
            line.push_str(&format!(" height {}", num(h)));
        }
        return line;
    }
    let args: Vec<String> = t
        .args
        .iter()
        .map(|a| match a {
            ShapeArg::Number(n) => num(n),
            ShapeArg::Point(x, y, _) => format!("({}, {})", num(x), num(y)),
        })
        .collect();
    let mut line = format!(
        "{:width$} = {}({})",
        t.name.spelled(),
        t.shape.spelled(),
        args.join(", ")
    );
    if let Some(h) = &t.height {
        line.push_str(&format!(" height {}", num(h)));
    }
    line
}

/// Prints a formula with the parentheses its precedence needs.
pub fn formula(f: &Formula) -> String {
    formula_in(f, 0)
}

fn formula_in(f: &Formula, outer: u8) -> String {
    match f {
        Formula::Number(v, _) => formula_number(*v),
        Formula::Var(v) => v.spelled().into_owned(),
        Formula::Neg(inner, _) => {
            let s = format!("-{}", formula_in(inner, 3));
            if outer > 3 {
                format!("({s})")
            } else {
                s
            }
        }
        Formula::Call(name, args, _) => {
            let args: Vec<String> = args.iter().map(|a| formula_in(a, 0)).collect();
            format!("{}({})", name.spelled(), args.join(", "))
        }
        Formula::Chain(first, rest, _) => chain(first, rest, outer),
        Formula::Binary(op, a, b, _) => {
            let p = op.precedence();
            // Left-associative except `^`: the tighter side needs no parentheses.
            let (lp, rp) = if *op == BinaryOp::Pow {
                (p + 1, p)
            } else {
                (p, p + 1)
            };
            let s = format!(
                "{} {} {}",
                formula_in(a, lp),
                op.symbol(),
                formula_in(b, rp)
            );
            if p < outer {
                format!("({s})")
            } else {
                s
            }
        }
    }
}

/// A left-to-right run printed into one buffer (a long sum stays linear).
/// Operands bind one tighter than their operator, and the text so far is
/// parenthesised when a tighter operator follows a looser one (which only a
/// hand-built chain mixing levels has).
fn chain(first: &Formula, rest: &[(BinaryOp, Formula)], outer: u8) -> String {
    let mut level = crate::depth::chain_precedence(rest);
    let mut s = formula_in(first, level);
    for (op, rhs) in rest {
        let p = op.precedence();
        if p > level {
            s.insert(0, '(');
            s.push(')');
        }
        level = p;
        s.push(' ');
        s.push_str(op.symbol());
        s.push(' ');
        s.push_str(&formula_in(rhs, p + 1));
    }
    if level < outer {
        format!("({s})")
    } else {
        s
    }
}

fn property_line(p: &Property) -> (Span, String) {
    match p {
        Property::Defuzzify(v) => (v.span, format!("defuzzify {}", op_value(v))),
        Property::Aggregation(v) => (v.span, format!("aggregation {}", op_value(v))),
        Property::NoFire {
            first,
            second,
            span,
        } => {
            let mut line = format!("no rule fired => {}", fallback(first));
            if let Some(s) = second {
                line.push_str(&format!(" else {}", fallback(s)));
            }
            (*span, line)
        }
        Property::Clamp(span) => (*span, "clamp".to_string()),
    }
}

fn fallback(f: &Fallback) -> String {
    match f {
        Fallback::Hold(_) => "hold".to_string(),
        Fallback::Nan(_) => "nan".to_string(),
        Fallback::Value(n) => num(n),
    }
}

/// A block setting's key, bare where the grammar takes it bare
/// (`crate::parser::BARE_KEYS`), else spelled as any name.
fn op_key(key: &Ident) -> std::borrow::Cow<'_, str> {
    if crate::parser::BARE_KEYS.contains(&key.name.as_str()) {
        key.name.as_str().into()
    } else {
        key.spelled()
    }
}

fn op_value(v: &OpValue) -> String {
    if v.args.is_empty() {
        return v.name.spelled().into_owned();
    }
    let args: Vec<String> = v
        .args
        .iter()
        .map(|a| match a {
            OpArg::Number(n) => num(n),
            OpArg::Word(w) => w.spelled().into_owned(),
            OpArg::Comparator(c, _) => c.clone(),
        })
        .collect();
    format!("{}({})", v.name.spelled(), args.join(", "))
}

fn block_header(b: &RuleBlock) -> String {
    let mut line = "rules".to_string();
    if let Some(n) = &b.name {
        line.push_str(&format!(" {}", n.spelled()));
    }
    if !b.ops.is_empty() {
        let ops: Vec<String> = b
            .ops
            .iter()
            .map(|o| format!("{}: {}", op_key(&o.key), op_value(&o.value)))
            .collect();
        line.push_str(&format!(" ({})", ops.join(", ")));
    }
    line
}

fn rule_line(r: &Rule) -> String {
    let mut line = String::new();
    if let Some(l) = &r.label {
        line.push_str(&format!("{}: ", l.spelled()));
    }
    line.push_str("if ");
    line.push_str(&expr(&r.antecedent, false));
    line.push_str(" then ");
    let conclusions: Vec<String> = r.conclusions.iter().map(conclusion).collect();
    line.push_str(&conclusions.join(" and "));
    if let Some(w) = &r.weight {
        line.push_str(&format!(" with {}", num(w)));
    }
    line
}

/// Prints an expression; `in_and` says whether an `or` here needs parentheses.
pub fn expr(e: &Expr, in_and: bool) -> String {
    match e {
        Expr::Prop(p) => proposition(p),
        Expr::And(ops) => ops
            .iter()
            .map(|o| expr(o, true))
            .collect::<Vec<_>>()
            .join(" and "),
        Expr::Or(ops) => {
            let s = ops
                .iter()
                .map(|o| expr(o, false))
                .collect::<Vec<_>>()
                .join(" or ");
            if in_and {
                format!("({s})")
            } else {
                s
            }
        }
    }
}

fn hedges(list: &[crate::ast::Hedge]) -> String {
    list.iter().map(|h| format!("{} ", h.keyword())).collect()
}

fn proposition(p: &Proposition) -> String {
    let term = p.term.as_ref().map_or("any".into(), Ident::spelled);
    format!("{} is {}{term}", p.var.spelled(), hedges(&p.hedges))
}

fn conclusion(c: &Conclusion) -> String {
    format!(
        "{} is {}{}",
        c.var.spelled(),
        hedges(&c.hedges),
        c.term.spelled()
    )
}

/// A formula number: formulas have no `inf` literal (`inf` there is a
/// variable name), so an overflowed constant is written as one that
/// overflows again, keeping the tree (the checker still refuses it).
fn formula_number(v: f64) -> String {
    if v == f64::INFINITY {
        "1e999".to_string()
    } else {
        format_f64(v)
    }
}

/// A number in canonical form: the shortest text that parses back to it.
pub fn num(n: &Number) -> String {
    format_f64(n.value)
}

/// The shortest text that parses back to `v` (`inf`, `-inf` for infinities).
pub fn format_f64(v: f64) -> String {
    if v.is_infinite() {
        return if v > 0.0 { "inf" } else { "-inf" }.to_string();
    }
    let s = format!("{v}");
    if s.len() > 12 {
        let e = format!("{v:e}");
        if e.len() < s.len() {
            return e;
        }
    }
    s
}
