//! The one nesting limit every stage shares, and the checks that enforce it.
//!
//! Parsing, checking, compiling, formatting and dropping a syntax tree all
//! recurse once per nesting level, so an unbounded level count is a stack
//! overflow (an abort, not an error). The limit is checked where each tree is
//! born: [`scan`] runs over the source text *before* pest, because pest itself
//! recurses per level; the FCL reader counts as it parses; and
//! [`nesting_errors`] re-checks a whole tree iteratively for trees built by
//! hand, before the checker walks them.
//!
//! What counts as a level:
//! - in the text, every `(` (grouping or a call), every `^` and every prefix
//!   `-` that is still open: `-(-x)^y` is four levels deep at `y`;
//! - in the tree, every `Neg`, `Binary` and `Call`, and every connective or
//!   chain nested in another one except the tighter in the looser (`and` in
//!   `or`, `*` in `+`), which needs no parenthesis in the text.
//!
//! Long *flat* runs (a 100,000-term sum, an `or` of 100,000 propositions) are
//! not nesting: they are kept as one n-ary node ([`Formula::Chain`],
//! [`Expr::Or`]) and folded by loops, so they cost no stack at all.

use crate::ast::{BinaryOp, Expr, File, Formula, Item};
use crate::diagnostic::Diagnostic;
use crate::span::Span;

/// How many levels a rule condition or a formula may nest.
///
/// The budget is the stack of a thread spawned with Rust's default 2 MiB (the
/// rule-file watcher in `engine/src/live.rs` runs on one, and so does every
/// `cargo test` test). The deepest user is pest in an unoptimised build: one
/// level of a formula (`fexpr` → `fproduct` → `funary` → `fpower` → `fcall`)
/// takes about 8 KiB of stack there, one level of a rule condition about
/// 3 KiB. 128 levels are thus about 1 MiB at worst, half the thread, which
/// leaves the other half to the caller and to the later stages (each of which
/// needs well under 1 KiB per level). 128 is also rustc's default
/// `recursion_limit`; no hand-written rule or formula comes near it.
pub const MAX_NESTING: usize = 128;

/// The diagnostic for a construct that opens level `MAX_NESTING + 1`.
pub(crate) fn too_deep(span: Span) -> Diagnostic {
    Diagnostic::error(
        span,
        format!("nested more than {MAX_NESTING} levels deep (the nesting limit is {MAX_NESTING})"),
    )
    .with_hint(
        "every `(`, function call, `^`, prefix `-` and parenthesised `and`/`or` opens a level; \
         name a part as its own term or rule",
    )
}

/// Scans source text (a whole `.fuzz` file or one FLL rule or formula) for
/// nesting past [`MAX_NESTING`], without recursing; `offset` is where `text`
/// starts in its file. Comments and quoted strings are skipped.
pub(crate) fn scan(text: &str, offset: usize) -> Result<(), Diagnostic> {
    let mut s = Scanner {
        frames: vec![0],
        pending: 0,
        after_operand: false,
    };
    let bytes = text.as_bytes();
    let mut i = 0;
    while i < bytes.len() {
        let opened = match bytes[i] {
            // `r#name` is a raw identifier, not a comment: the rest of the
            // line is still scanned.
            b'#' if crate::names::is_raw_marker(bytes, i) => {
                i = skip_word(bytes, i + 1);
                s.after_operand = true;
                continue;
            }
            b'#' => {
                i = skip_until(bytes, i + 1, b'\n');
                continue;
            }
            b'"' => {
                i = skip_until(bytes, i + 1, b'"') + 1;
                s.after_operand = true;
                continue;
            }
            c if c.is_ascii_alphanumeric() || c == b'_' || c == b'.' => {
                i = skip_word(bytes, i);
                s.after_operand = true;
                continue;
            }
            c => s.byte(c),
        };
        if opened && s.level() > MAX_NESTING {
            return Err(too_deep(Span::new(i, i + 1).shifted(offset)));
        }
        i += 1;
    }
    Ok(())
}

/// The scanner's state: one pending count (open `^` and prefix `-`) per open
/// parenthesis, the outermost first.
struct Scanner {
    frames: Vec<usize>,
    /// The sum of `frames`, kept so each step is O(1).
    pending: usize,
    after_operand: bool,
}

impl Scanner {
    fn level(&self) -> usize {
        self.frames.len() - 1 + self.pending
    }

    /// Handles one punctuation byte; true if it opened a level.
    fn byte(&mut self, c: u8) -> bool {
        let operand_before = std::mem::replace(&mut self.after_operand, false);
        match c {
            b'(' => {
                self.frames.push(0);
                true
            }
            b')' => {
                if self.frames.len() > 1 {
                    self.pending -= self.frames.pop().unwrap_or(0);
                }
                self.after_operand = true;
                false
            }
            b'^' => self.open_pending(),
            b'-' if !operand_before => self.open_pending(),
            b'-' | b'+' | b'*' | b'/' | b'%' | b',' | b'=' | b'[' | b']' | b':' | b';' => {
                self.close_pending();
                false
            }
            b' ' | b'\t' | b'\r' | b'\n' => {
                self.after_operand = operand_before;
                false
            }
            _ => false,
        }
    }

    fn open_pending(&mut self) -> bool {
        if let Some(top) = self.frames.last_mut() {
            *top += 1;
            self.pending += 1;
        }
        true
    }

    /// A binary operator ends the operand that `^` and prefix `-` were part of.
    fn close_pending(&mut self) {
        if let Some(top) = self.frames.last_mut() {
            self.pending -= *top;
            *top = 0;
        }
    }
}

fn skip_until(bytes: &[u8], from: usize, end: u8) -> usize {
    bytes[from.min(bytes.len())..]
        .iter()
        .position(|&b| b == end || b == b'\n')
        .map_or(bytes.len(), |p| from + p)
}

/// A name or a number; a number's exponent sign (`1e-5`) is part of it.
fn skip_word(bytes: &[u8], start: usize) -> usize {
    let number = bytes[start].is_ascii_digit() || bytes[start] == b'.';
    let mut i = start;
    while i < bytes.len() {
        let b = bytes[i];
        let exponent_sign = number
            && matches!(b, b'+' | b'-')
            && matches!(bytes[i - 1], b'e' | b'E')
            && bytes.get(i + 1).is_some_and(u8::is_ascii_digit);
        if !(b.is_ascii_alphanumeric() || b == b'_' || b == b'.' || exponent_sign) {
            break;
        }
        i += 1;
    }
    i
}

/// Whether a connective nested directly in another costs a level: `and`
/// inside `or` does not (it binds tighter, so it needs no parentheses).
pub(crate) fn expr_cost(parent_is_and: bool, child: &Expr) -> usize {
    match child {
        Expr::And(_) if !parent_is_and => 0,
        Expr::And(_) | Expr::Or(_) => 1,
        Expr::Prop(_) => 0,
    }
}

/// The precedence a chain's operators share (`+` 1, `*` 2).
pub(crate) fn chain_precedence(rest: &[(BinaryOp, Formula)]) -> u8 {
    rest.first().map_or(0, |(op, _)| op.precedence())
}

/// What a formula nested directly in a chain of precedence `outer` costs: a
/// chain that binds no tighter needed parentheses, so it opens a level; a
/// tighter chain (`*` in `+`) does not, and the other nodes count their own
/// level for their operands.
fn formula_cost(outer: u8, child: &Formula) -> usize {
    match child {
        Formula::Chain(_, rest, _) if chain_precedence(rest) <= outer => 1,
        _ => 0,
    }
}

/// Nesting past [`MAX_NESTING`] anywhere in a file, found without recursing:
/// one error per rule or term, at the first node past the limit.
///
/// Trees from [`crate::parse`], [`crate::import_fll`] and
/// [`crate::import_fcl`] never have any; this is for trees built in code,
/// which the checker refuses before it walks them.
pub fn nesting_errors(file: &File) -> Vec<Diagnostic> {
    let mut out = Vec::new();
    for item in &file.items {
        match item {
            Item::Variable(v) => out.extend(
                v.terms
                    .iter()
                    .filter_map(|t| t.formula.as_ref().and_then(formula_too_deep)),
            ),
            Item::Rules(b) => {
                out.extend(b.rules.iter().filter_map(|r| expr_too_deep(&r.antecedent)))
            }
        }
    }
    out.into_iter().map(too_deep).collect()
}

fn expr_too_deep(e: &Expr) -> Option<Span> {
    let mut stack = vec![(e, 0usize)];
    while let Some((node, level)) = stack.pop() {
        let (ops, is_and) = match node {
            Expr::And(ops) => (ops, true),
            Expr::Or(ops) => (ops, false),
            Expr::Prop(_) => continue,
        };
        for child in ops {
            let l = level + expr_cost(is_and, child);
            if l > MAX_NESTING {
                return Some(first_span(child));
            }
            stack.push((child, l));
        }
    }
    None
}

fn first_span(e: &Expr) -> Span {
    let mut node = e;
    loop {
        match node {
            Expr::And(ops) | Expr::Or(ops) => match ops.first() {
                Some(first) => node = first,
                None => return Span::default(),
            },
            Expr::Prop(p) => return p.span,
        }
    }
}

fn formula_too_deep(f: &Formula) -> Option<Span> {
    let mut stack = vec![(f, 0usize)];
    while let Some((node, level)) = stack.pop() {
        let pushed = match node {
            Formula::Number(..) | Formula::Var(_) => Ok(()),
            Formula::Neg(inner, _) => push(&mut stack, inner, level + 1),
            Formula::Binary(_, a, b, _) => {
                push(&mut stack, a, level + 1).and_then(|()| push(&mut stack, b, level + 1))
            }
            Formula::Call(_, args, _) => {
                args.iter().try_for_each(|a| push(&mut stack, a, level + 1))
            }
            Formula::Chain(first, rest, _) => {
                let p = chain_precedence(rest);
                std::iter::once(&**first)
                    .chain(rest.iter().map(|(_, r)| r))
                    .try_for_each(|c| push(&mut stack, c, level + formula_cost(p, c)))
            }
        };
        if let Err(span) = pushed {
            return Some(span);
        }
    }
    None
}

fn push<'a>(
    stack: &mut Vec<(&'a Formula, usize)>,
    child: &'a Formula,
    level: usize,
) -> Result<(), Span> {
    if level > MAX_NESTING {
        return Err(child.span());
    }
    stack.push((child, level));
    Ok(())
}
