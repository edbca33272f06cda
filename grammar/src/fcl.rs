//! IEC 61131-7 FCL (with jFuzzyLogic's extensions) -> the `.fuzz` syntax tree.
//!
//! Keywords are case-insensitive; comments are `(* *)`, `/* */` and `//`.
//! As in jFuzzyLogic, `AND` and `OR` share one precedence level and group
//! left to right; the tree records that grouping explicitly, so the `.fuzz`
//! text prints the parentheses it implies. Spans point into the FCL text.

use crate::ast::{
    BlockOp, Conclusion, Dialect, Expr, Fallback, File, Hedge, Ident, Item, Number, OpArg, OpValue,
    Property, Proposition, Rule, RuleBlock, ShapeArg, System, TermDecl, VarKind, Variable,
};
use crate::diagnostic::Diagnostic;
use crate::span::Span;

#[derive(Debug, Clone, PartialEq)]
enum Tok {
    Word(String),
    Num(f64),
    Sym(&'static str),
}

#[derive(Debug, Clone)]
struct Token {
    tok: Tok,
    span: Span,
}

fn lex(source: &str) -> Result<Vec<Token>, Diagnostic> {
    let bytes = source.as_bytes();
    let mut out = Vec::new();
    let mut i = 0;
    while i < bytes.len() {
        let c = bytes[i];
        if c.is_ascii_whitespace() {
            i += 1;
        } else if source[i..].starts_with("(*") || source[i..].starts_with("/*") {
            let close = if c == b'(' { "*)" } else { "*/" };
            let end = source[i + 2..]
                .find(close)
                .ok_or_else(|| Diagnostic::error(Span::new(i, i + 2), "comment is never closed"))?;
            i += 2 + end + 2;
        } else if source[i..].starts_with("//") {
            i += source[i..].find('\n').unwrap_or(source.len() - i);
        } else if c.is_ascii_alphabetic() || c == b'_' {
            let start = i;
            while i < bytes.len() && (bytes[i].is_ascii_alphanumeric() || bytes[i] == b'_') {
                i += 1;
            }
            out.push(Token {
                tok: Tok::Word(source[start..i].to_string()),
                span: Span::new(start, i),
            });
        } else if c.is_ascii_digit()
            || (c == b'-' || c == b'+' || c == b'.')
                && bytes.get(i + 1).is_some_and(|n| n.is_ascii_digit())
        {
            let start = i;
            i += 1;
            while i < bytes.len()
                && (bytes[i].is_ascii_digit()
                    || bytes[i] == b'.' && bytes.get(i + 1) != Some(&b'.')
                    || matches!(bytes[i], b'e' | b'E')
                    || (matches!(bytes[i], b'-' | b'+') && matches!(bytes[i - 1], b'e' | b'E')))
            {
                i += 1;
            }
            let text = &source[start..i];
            let value = text.parse().map_err(|_| {
                Diagnostic::error(Span::new(start, i), format!("`{text}` is not a number"))
            })?;
            if let Some(why) = crate::number::out_of_range(text) {
                return Err(Diagnostic::error(Span::new(start, i), why));
            }
            out.push(Token {
                tok: Tok::Num(value),
                span: Span::new(start, i),
            });
        } else {
            let sym = [":=", "..", ":", ";", "(", ")", ",", "[", "|"]
                .into_iter()
                .find(|s| source[i..].starts_with(s));
            let Some(sym) = sym else {
                let len = source[i..].chars().next().map_or(1, char::len_utf8);
                return Err(Diagnostic::error(
                    Span::new(i, i + len),
                    format!("unexpected `{}`", &source[i..i + len]),
                ));
            };
            out.push(Token {
                tok: Tok::Sym(sym),
                span: Span::new(i, i + sym.len()),
            });
            i += sym.len();
        }
    }
    Ok(out)
}

/// Imports an FCL text.
pub fn import_fcl(source: &str) -> Result<File, Vec<Diagnostic>> {
    let tokens = lex(source).map_err(|d| vec![d])?;
    let mut p = Parser {
        tokens,
        pos: 0,
        end: source.len(),
        vars: Vec::new(),
        unaggregated: Vec::new(),
        file: File {
            dialect: Dialect::Imported,
            ..File::default()
        },
    };
    p.file_().map_err(|d| vec![d])?;
    Ok(p.file)
}

type Res<T> = Result<T, Diagnostic>;

struct Parser {
    tokens: Vec<Token>,
    pos: usize,
    end: usize,
    /// Declared variables in VAR_INPUT / VAR_OUTPUT order.
    vars: Vec<Variable>,
    /// Outputs written with `ACCU : NONE;` (each activation counted apart,
    /// fuzzylite's `aggregation: none`), which get no default MAX.
    unaggregated: Vec<usize>,
    file: File,
}

impl Parser {
    fn peek(&self) -> Option<&Token> {
        self.tokens.get(self.pos)
    }

    fn here(&self) -> Span {
        self.peek()
            .map_or(Span::new(self.end, self.end), |t| t.span)
    }

    fn is_word(&self, w: &str) -> bool {
        matches!(self.peek(), Some(Token { tok: Tok::Word(x), .. }) if x.eq_ignore_ascii_case(w))
    }

    /// Whether the token after next is the word `w` (`ACCU : NONE`).
    fn next_is_word(&self, w: &str) -> bool {
        matches!(self.tokens.get(self.pos + 2), Some(Token { tok: Tok::Word(x), .. }) if x.eq_ignore_ascii_case(w))
    }

    fn is_sym(&self, s: &str) -> bool {
        matches!(self.peek(), Some(Token { tok: Tok::Sym(x), .. }) if *x == s)
    }

    fn fail<T>(&self, expected: &str) -> Res<T> {
        let found = match self.peek() {
            Some(Token {
                tok: Tok::Word(w), ..
            }) => format!("`{w}`"),
            Some(Token {
                tok: Tok::Num(n), ..
            }) => format!("`{n}`"),
            Some(Token {
                tok: Tok::Sym(s), ..
            }) => format!("`{s}`"),
            None => "end of file".to_string(),
        };
        Err(Diagnostic::error(
            self.here(),
            format!("expected {expected}, found {found}"),
        ))
    }

    fn word(&mut self, w: &str) -> Res<Span> {
        if self.is_word(w) {
            let s = self.here();
            self.pos += 1;
            Ok(s)
        } else {
            self.fail(&format!("`{w}`"))
        }
    }

    fn sym(&mut self, s: &str) -> Res<()> {
        if self.is_sym(s) {
            self.pos += 1;
            Ok(())
        } else {
            self.fail(&format!("`{s}`"))
        }
    }

    fn name(&mut self) -> Res<Ident> {
        match self.peek().cloned() {
            Some(Token {
                tok: Tok::Word(w),
                span,
            }) => {
                self.pos += 1;
                Ok(Ident { name: w, span })
            }
            _ => self.fail("a name"),
        }
    }

    fn number(&mut self) -> Res<Number> {
        match self.peek().cloned() {
            Some(Token {
                tok: Tok::Num(value),
                span,
            }) => {
                self.pos += 1;
                Ok(Number { value, span })
            }
            _ => self.fail("a number"),
        }
    }

    fn file_(&mut self) -> Res<()> {
        self.word("FUNCTION_BLOCK")?;
        if !self.is_word("VAR_INPUT") && !self.is_word("VAR_OUTPUT") {
            let name = self.name()?;
            self.file.system = Some(System {
                name,
                description: None,
            });
        }
        loop {
            if self.is_word("VAR_INPUT") {
                self.var_section(VarKind::Input)?;
            } else if self.is_word("VAR_OUTPUT") {
                self.var_section(VarKind::Output)?;
            } else if self.is_word("FUZZIFY") {
                self.fuzzify(VarKind::Input, "END_FUZZIFY")?;
            } else if self.is_word("DEFUZZIFY") {
                self.fuzzify(VarKind::Output, "END_DEFUZZIFY")?;
            } else if self.is_word("RULEBLOCK") {
                self.rule_block()?;
            } else if self.is_word("END_FUNCTION_BLOCK") {
                self.pos += 1;
                break;
            } else {
                return self.fail(
                    "VAR_INPUT, VAR_OUTPUT, FUZZIFY, DEFUZZIFY, RULEBLOCK or END_FUNCTION_BLOCK",
                );
            }
        }
        // Accumulation may sit in a rule block instead; without either, use
        // MAX, the standard's default.
        let block_accu = self
            .file
            .blocks()
            .any(|b| b.ops.iter().any(|o| o.key.name == "aggregation"));
        let variables: Vec<Item> = self
            .vars
            .drain(..)
            .enumerate()
            .map(|(i, mut v)| {
                let has = self.unaggregated.contains(&i)
                    || v.properties
                        .iter()
                        .any(|p| matches!(p, Property::Aggregation(_)));
                if v.kind == VarKind::Output && !has && !block_accu {
                    let span = v.name.span;
                    v.properties.push(Property::Aggregation(OpValue {
                        name: Ident {
                            name: "max".into(),
                            span,
                        },
                        args: Vec::new(),
                        span,
                    }));
                }
                Item::Variable(finish_range(v))
            })
            .collect();
        self.file.items.splice(0..0, variables);
        Ok(())
    }

    fn var_section(&mut self, kind: VarKind) -> Res<()> {
        self.pos += 1;
        while !self.is_word("END_VAR") {
            let name = self.name()?;
            self.sym(":")?;
            let ty = self.name()?;
            if !ty.name.eq_ignore_ascii_case("REAL") {
                return Err(Diagnostic::error(
                    ty.span,
                    format!("variables must be REAL, found `{}`", ty.name),
                ));
            }
            let mut range = None;
            if self.is_word("RANGE") {
                range = Some(self.range()?);
            }
            self.sym(";")?;
            let zero = Number {
                value: f64::NAN,
                span: name.span,
            };
            let mut v = Variable {
                kind,
                name: name.clone(),
                description: None,
                min: zero.clone(),
                max: zero,
                range_span: name.span,
                unit: None,
                terms: Vec::new(),
                properties: Vec::new(),
                span: name.span,
            };
            if let Some((lo, hi, s)) = range {
                (v.min, v.max, v.range_span) = (lo, hi, s);
            }
            self.vars.push(v);
        }
        self.pos += 1;
        Ok(())
    }

    /// `RANGE := (a .. b)` or jFuzzyLogic's `RANGE(a .. b)`.
    fn range(&mut self) -> Res<(Number, Number, Span)> {
        let start = self.word("RANGE")?;
        if self.is_sym(":=") {
            self.pos += 1;
        }
        self.sym("(")?;
        let lo = self.number()?;
        self.sym("..")?;
        let hi = self.number()?;
        let end = self.here();
        self.sym(")")?;
        Ok((lo, hi, Span::new(start.start, end.end)))
    }

    fn var_mut(&mut self, name: &Ident, kind: VarKind) -> Res<usize> {
        match self.vars.iter().position(|v| v.name.name == name.name) {
            Some(i) if self.vars[i].kind == kind => Ok(i),
            Some(_) => Err(Diagnostic::error(
                name.span,
                format!(
                    "`{}` is declared as {} elsewhere",
                    name.name,
                    if kind == VarKind::Input {
                        "an output"
                    } else {
                        "an input"
                    }
                ),
            )),
            None => Err(Diagnostic::error(
                name.span,
                format!("`{}` is not declared in VAR_INPUT or VAR_OUTPUT", name.name),
            )),
        }
    }

    fn fuzzify(&mut self, kind: VarKind, end: &str) -> Res<()> {
        self.pos += 1;
        let name = self.name()?;
        let index = self.var_mut(&name, kind)?;
        let mut method: Option<(String, Span)> = None;
        let mut resolution: Option<Number> = None;
        while !self.is_word(end) {
            if self.is_word("TERM") {
                let t = self.term()?;
                self.vars[index].terms.push(t);
            } else if self.is_word("RANGE") {
                let (lo, hi, s) = self.range()?;
                self.sym(";")?;
                let v = &mut self.vars[index];
                (v.min, v.max, v.range_span) = (lo, hi, s);
            } else if kind == VarKind::Output && self.is_word("METHOD") {
                self.pos += 1;
                self.sym(":")?;
                let m = self.name()?;
                self.sym(";")?;
                method = Some((m.name.to_ascii_uppercase(), m.span));
            } else if kind == VarKind::Output && self.is_word("DEFAULT") {
                self.pos += 1;
                self.sym(":=")?;
                let property = self.default_value()?;
                self.vars[index].properties.push(property);
            } else if kind == VarKind::Output && self.is_word("RESOLUTION") {
                self.pos += 1;
                if self.is_sym(":=") {
                    self.sym(":=")?;
                } else {
                    self.sym(":")?;
                }
                resolution = Some(self.number()?);
                self.sym(";")?;
            } else if self.is_word("LOCK") {
                self.pos += 1;
                self.sym(":")?;
                let span = self.word("RANGE")?;
                self.sym(";")?;
                self.vars[index].properties.push(Property::Clamp(span));
            } else if kind == VarKind::Output && self.is_word("ACCU") && self.next_is_word("NONE") {
                self.pos += 2;
                self.word("NONE")?;
                self.sym(";")?;
                self.unaggregated.push(index);
            } else if kind == VarKind::Output && self.is_word("ACCU") {
                let value = self.setting("ACCU", ACCU)?;
                self.vars[index]
                    .properties
                    .push(Property::Aggregation(value));
            } else {
                return self.fail(&format!(
                    "TERM, RANGE, LOCK{} or {end}",
                    if kind == VarKind::Output {
                        ", METHOD, RESOLUTION, DEFAULT, ACCU"
                    } else {
                        ""
                    }
                ));
            }
        }
        self.pos += 1;
        if kind == VarKind::Output {
            let (m, span) = method.unwrap_or(("COG".to_string(), name.span));
            let d = defuzzify(&self.vars[index], &m, span, resolution)?;
            self.vars[index].properties.push(Property::Defuzzify(d));
        }
        Ok(())
    }

    /// `DEFAULT := V;`, `NAN`, `NC` (hold), or `V | NC` (hold, else V).
    fn default_value(&mut self) -> Res<Property> {
        let start = self.here();
        let first = self.fallback()?;
        let property = if self.is_sym("|") {
            self.pos += 1;
            let nc = self.word("NC")?;
            Property::NoFire {
                first: Fallback::Hold(nc),
                second: Some(first),
                span: Span::new(start.start, nc.end),
            }
        } else {
            Property::NoFire {
                first,
                second: None,
                span: Span::new(start.start, self.here().start),
            }
        };
        self.sym(";")?;
        Ok(property)
    }

    fn fallback(&mut self) -> Res<Fallback> {
        if self.is_word("NC") {
            Ok(Fallback::Hold(self.word("NC")?))
        } else if self.is_word("NAN") {
            Ok(Fallback::Nan(self.word("NAN")?))
        } else {
            Ok(Fallback::Value(self.number()?))
        }
    }

    fn term(&mut self) -> Res<TermDecl> {
        let start = self.word("TERM")?;
        let name = self.name()?;
        self.sym(":=")?;
        let args_start = self.here().start;
        let (shape, args) = if self.is_sym("(") {
            ramp_or_points(self.points()?)
        } else if let Some(Token {
            tok: Tok::Word(w),
            span,
        }) = self.peek().cloned()
        {
            self.pos += 1;
            let (shape, count) = jfuzzy_shape(&w).ok_or_else(|| {
                Diagnostic::error(span, format!("unknown membership function `{w}`"))
            })?;
            let mut nums = Vec::new();
            for _ in 0..count {
                nums.push(self.number()?);
            }
            (shape, reorder(&w, nums))
        } else {
            ("constant", vec![ShapeArg::Number(self.number()?)])
        };
        let end = self.here();
        self.sym(";")?;
        Ok(TermDecl {
            name,
            shape: Ident {
                name: shape.to_string(),
                span: Span::new(args_start, end.start),
            },
            args,
            args_span: Span::new(args_start, end.start),
            formula: None,
            height: None,
            span: Span::new(start.start, end.end),
        })
    }

    fn points(&mut self) -> Res<Vec<ShapeArg>> {
        let mut out = Vec::new();
        while self.is_sym("(") {
            let s = self.here();
            self.pos += 1;
            let x = self.number()?;
            self.sym(",")?;
            let y = self.number()?;
            let e = self.here();
            self.sym(")")?;
            out.push(ShapeArg::Point(x, y, Span::new(s.start, e.end)));
        }
        Ok(out)
    }

    fn setting(&mut self, key: &str, table: &[(&str, &str)]) -> Res<OpValue> {
        self.word(key)?;
        self.sym(":")?;
        let v = self.name()?;
        self.sym(";")?;
        let upper = v.name.to_ascii_uppercase();
        let name = table
            .iter()
            .find(|(k, _)| *k == upper)
            .map(|(_, n)| *n)
            .ok_or_else(|| {
                let known: Vec<&str> = table.iter().map(|(k, _)| *k).collect();
                Diagnostic::error(v.span, format!("unknown {key} method `{}`", v.name))
                    .with_hint(format!("expected one of {}", known.join(", ")))
            })?;
        Ok(OpValue {
            name: Ident {
                name: name.to_string(),
                span: v.span,
            },
            args: Vec::new(),
            span: v.span,
        })
    }

    fn rule_block(&mut self) -> Res<()> {
        let start = self.word("RULEBLOCK")?;
        let name = if self.is_word("AND")
            || self.is_word("OR")
            || self.is_word("ACT")
            || self.is_word("ACCU")
            || self.is_word("RULE")
        {
            None
        } else {
            Some(self.name()?)
        };
        let mut block = RuleBlock {
            name,
            ops: Vec::new(),
            rules: Vec::new(),
            span: start,
        };
        while !self.is_word("END_RULEBLOCK") {
            let (key, table) = if self.is_word("AND") {
                ("and", AND)
            } else if self.is_word("OR") {
                ("or", OR)
            } else if self.is_word("ACT") {
                ("implication", ACT)
            } else if self.is_word("ACCU") {
                ("aggregation", ACCU)
            } else if self.is_word("RULE") {
                let rule = self.rule()?;
                block.rules.push(rule);
                continue;
            } else {
                return self.fail("AND, OR, ACT, ACCU, RULE or END_RULEBLOCK");
            };
            let span = self.here();
            let keyword = match key {
                "and" => "AND",
                "or" => "OR",
                "implication" => "ACT",
                _ => "ACCU",
            };
            let value = self.setting(keyword, table)?;
            block.ops.push(BlockOp {
                key: Ident {
                    name: key.to_string(),
                    span,
                },
                value,
            });
        }
        self.pos += 1;
        self.file.items.push(Item::Rules(block));
        Ok(())
    }

    fn rule(&mut self) -> Res<Rule> {
        let start = self.word("RULE")?;
        let label = match self.peek().cloned() {
            Some(Token {
                tok: Tok::Num(n),
                span,
            }) => {
                self.pos += 1;
                Some(Ident {
                    name: format!("R{n}"),
                    span,
                })
            }
            Some(Token {
                tok: Tok::Word(w),
                span,
            }) if !w.eq_ignore_ascii_case("IF") => {
                self.pos += 1;
                Some(Ident { name: w, span })
            }
            _ => None,
        };
        if label.is_some() {
            self.sym(":")?;
        }
        self.word("IF")?;
        let antecedent = self.condition(0)?.expr;
        self.word("THEN")?;
        let mut conclusions = vec![self.conclusion()?];
        while self.is_sym(",") || self.is_word("AND") {
            self.pos += 1;
            conclusions.push(self.conclusion()?);
        }
        let weight = if self.is_word("WITH") {
            self.pos += 1;
            Some(self.number()?)
        } else {
            None
        };
        let end = self.here();
        self.sym(";")?;
        Ok(Rule {
            label,
            antecedent,
            conclusions,
            weight,
            span: Span::new(start.start, end.end),
        })
    }

    /// `AND` and `OR` share one level, grouped left to right (jFuzzyLogic).
    /// A run of one connective is kept as one node, so a long run is wide,
    /// not deep; each switch between them nests, and so does each `(`. Both
    /// count against [`MAX_NESTING`](crate::MAX_NESTING), checked here
    /// because this parser recurses per parenthesis.
    fn condition(&mut self, parens: usize) -> Res<Nested> {
        let mut acc = self.operand(parens)?;
        loop {
            let and = if self.is_word("AND") {
                true
            } else if self.is_word("OR") {
                false
            } else {
                return Ok(acc);
            };
            let at = self.here();
            self.pos += 1;
            let rhs = self.operand(parens)?;
            acc = acc
                .join(and, rhs)
                .ok_or_else(|| crate::depth::too_deep(at))?;
        }
    }

    fn operand(&mut self, parens: usize) -> Res<Nested> {
        if self.is_sym("(") {
            if parens >= crate::MAX_NESTING {
                return Err(crate::depth::too_deep(self.here()));
            }
            self.pos += 1;
            let e = self.condition(parens + 1)?;
            self.sym(")")?;
            return Ok(e);
        }
        let var = self.name()?;
        self.word("IS")?;
        let mut hedges = Vec::new();
        if self.is_word("NOT") {
            self.pos += 1;
            hedges.push(Hedge::Not);
        }
        let term = self.name()?;
        let span = Span::new(var.span.start, term.span.end);
        Ok(Nested {
            expr: Expr::Prop(Proposition {
                var,
                hedges,
                term: Some(term),
                span,
            }),
            levels: 0,
        })
    }

    fn conclusion(&mut self) -> Res<Conclusion> {
        let var = self.name()?;
        self.word("IS")?;
        let term = self.name()?;
        let span = Span::new(var.span.start, term.span.end);
        Ok(Conclusion {
            var,
            hedges: Vec::new(),
            term,
            span,
        })
    }
}

/// A condition with its nesting depth as `crate::depth` counts it.
struct Nested {
    expr: Expr,
    levels: usize,
}

impl Nested {
    /// `self AND rhs` or `self OR rhs`, grouped left to right: the same
    /// connective extends `self`, the other one wraps it. `None` past the limit.
    fn join(self, and: bool, rhs: Nested) -> Option<Nested> {
        let rhs_levels = rhs.levels + crate::depth::expr_cost(and, &rhs.expr);
        let (expr, lhs_levels) = match (self.expr, and) {
            (Expr::And(mut ops), true) => {
                ops.push(rhs.expr);
                (Expr::And(ops), self.levels)
            }
            (Expr::Or(mut ops), false) => {
                ops.push(rhs.expr);
                (Expr::Or(ops), self.levels)
            }
            (lhs, _) => {
                let levels = self.levels + crate::depth::expr_cost(and, &lhs);
                let ops = vec![lhs, rhs.expr];
                (if and { Expr::And(ops) } else { Expr::Or(ops) }, levels)
            }
        };
        let levels = lhs_levels.max(rhs_levels);
        (levels <= crate::MAX_NESTING).then_some(Nested { expr, levels })
    }
}

const AND: &[(&str, &str)] = &[
    ("MIN", "min"),
    ("PROD", "product"),
    ("BDIF", "bounded_difference"),
];
const OR: &[(&str, &str)] = &[
    ("MAX", "max"),
    ("ASUM", "probabilistic"),
    ("PROBOR", "probabilistic"),
    ("BSUM", "bounded_sum"),
];
const ACT: &[(&str, &str)] = &[("MIN", "min"), ("PROD", "product")];
const ACCU: &[(&str, &str)] = &[
    ("MAX", "max"),
    ("BSUM", "bounded_sum"),
    ("NSUM", "normalized_sum"),
    ("SUM", "sum"),
    ("PROBOR", "probabilistic"),
    ("ASUM", "probabilistic"),
];

/// Two points from 0 to 1 (or 1 to 0) are a ramp, which is how a ramp is
/// exported: read as a ramp it evaluates bit for bit as it was written (a
/// point list interpolates a falling ramp with different rounding).
fn ramp_or_points(points: Vec<ShapeArg>) -> (&'static str, Vec<ShapeArg>) {
    if let [ShapeArg::Point(x0, y0, _), ShapeArg::Point(x1, y1, _)] = points.as_slice() {
        if x0.value < x1.value {
            match (y0.value, y1.value) {
                (0.0, 1.0) => {
                    return (
                        "ramp",
                        vec![ShapeArg::Number(x0.clone()), ShapeArg::Number(x1.clone())],
                    )
                }
                (1.0, 0.0) => {
                    return (
                        "ramp",
                        vec![ShapeArg::Number(x1.clone()), ShapeArg::Number(x0.clone())],
                    )
                }
                _ => {}
            }
        }
    }
    ("discrete", points)
}

/// jFuzzyLogic's shape keywords: the `.fuzz` shape and how many numbers follow.
fn jfuzzy_shape(word: &str) -> Option<(&'static str, usize)> {
    Some(match word.to_ascii_uppercase().as_str() {
        "TRIAN" => ("triangle", 3),
        "TRAPE" => ("trapezoid", 4),
        "GAUSS" => ("gaussian", 2),
        "GAUSS2" => ("gaussian_product", 4),
        "GBELL" => ("bell", 3),
        "SIGM" => ("sigmoid", 2),
        "DSIGM" => ("sigmoid_difference", 4),
        "COSINE" => ("cosine", 2),
        _ => return None,
    })
}

/// jFuzzyLogic orders some parameters differently from `.fuzz`.
fn reorder(word: &str, n: Vec<Number>) -> Vec<ShapeArg> {
    let pick = |idx: &[usize]| {
        idx.iter()
            .map(|&i| ShapeArg::Number(n[i].clone()))
            .collect()
    };
    match word.to_ascii_uppercase().as_str() {
        // GBELL width slope center -> bell(center, width, slope)
        "GBELL" => pick(&[2, 0, 1]),
        // SIGM gain center -> sigmoid(inflection, slope)
        "SIGM" => pick(&[1, 0]),
        // DSIGM gain1 center1 gain2 center2 -> sigmoid_difference(left, rising, falling, right)
        "DSIGM" => pick(&[1, 0, 2, 3]),
        // COSINE net_max offset: (cos(pi (x - offset) / net_max) + 1) / 2 within
        // offset +- net_max, i.e. cosine(center = offset, width = 2 net_max).
        "COSINE" => {
            let width = Number {
                value: 2.0 * n[0].value,
                span: n[0].span,
            };
            vec![ShapeArg::Number(n[1].clone()), ShapeArg::Number(width)]
        }
        _ => n.into_iter().map(ShapeArg::Number).collect(),
    }
}

fn defuzzify(v: &Variable, method: &str, span: Span, resolution: Option<Number>) -> Res<OpValue> {
    let singletons = !v.terms.is_empty() && v.terms.iter().all(|t| t.shape.name == "constant");
    let linear = v.terms.iter().all(|t| {
        matches!(
            t.shape.name.as_str(),
            "discrete" | "ramp" | "triangle" | "trapezoid"
        )
    });
    let word = |name: &str| {
        OpArg::Word(Ident {
            name: name.to_string(),
            span,
        })
    };
    // FCL names no resolution: COG is the true centre of gravity, exact for
    // piecewise-linear sets and fine sampling otherwise.
    let scheme = if let Some(n) = resolution {
        vec![word("midpoint"), OpArg::Number(n)]
    } else if linear {
        vec![word("exact")]
    } else {
        vec![
            word("midpoint"),
            OpArg::Number(Number {
                value: 1000.0,
                span,
            }),
        ]
    };
    let (name, args) = match method {
        "COGS" => ("weighted_average", Vec::new()),
        "COG" if singletons => ("weighted_average", Vec::new()),
        "COG" => ("centroid", scheme),
        "COA" => ("bisector", scheme),
        "LM" => ("smallest_of_maximum", scheme),
        "RM" => ("largest_of_maximum", scheme),
        "MM" | "MOM" => ("mean_of_maximum", scheme),
        other => {
            return Err(Diagnostic::error(span, format!("unknown METHOD `{other}`"))
                .with_hint("expected COG, COGS, COA, LM, RM or MM"))
        }
    };
    Ok(OpValue {
        name: Ident {
            name: name.to_string(),
            span,
        },
        args,
        span,
    })
}

/// Without a RANGE, a variable spans its terms' points (as jFuzzyLogic does).
fn finish_range(mut v: Variable) -> Variable {
    if v.min.value.is_nan() || v.max.value.is_nan() {
        let xs: Vec<f64> = v
            .terms
            .iter()
            .flat_map(|t| t.args.iter())
            .map(|a| match a {
                ShapeArg::Point(x, _, _) => x.value,
                ShapeArg::Number(n) => n.value,
            })
            .collect();
        let lo = xs.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = xs.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        v.min.value = if lo.is_finite() { lo } else { 0.0 };
        v.max.value = if hi.is_finite() { hi } else { 1.0 };
    }
    if v.kind == VarKind::Output
        && !v
            .properties
            .iter()
            .any(|p| matches!(p, Property::NoFire { .. }))
    {
        // IEC 61131-7: without DEFAULT an output with no active rule is 0.
        let zero = Number {
            value: 0.0,
            span: v.name.span,
        };
        v.properties.push(Property::NoFire {
            first: Fallback::Value(zero),
            second: None,
            span: v.name.span,
        });
    }
    v
}
