//! Warnings: things that are legal but almost certainly not what was meant.

use super::Context;
use crate::model::{BlockModel, Condition, VarRef};
use flexnav_grammar::ast::{File, Formula, ShapeArg, VarKind, Variable};
use flexnav_grammar::Diagnostic;
use std::collections::HashSet;

/// Warns about unused inputs and terms, and outputs no rule writes.
pub(crate) fn warn_unused(cx: &mut Context, file: &File, blocks: &[BlockModel]) {
    let mut read: HashSet<(VarKind, usize, Option<usize>)> = HashSet::new();
    let mut written: HashSet<(usize, usize)> = HashSet::new();
    for rule in blocks.iter().flat_map(|b| &b.rules) {
        collect_reads(&rule.antecedent, &mut read);
        written.extend(rule.conclusions.iter().map(|c| (c.output, c.term)));
    }
    let (mut n_in, mut n_out) = (0, 0);
    for v in file.variables() {
        let index = match v.kind {
            VarKind::Input => post_inc(&mut n_in),
            VarKind::Output => post_inc(&mut n_out),
        };
        let is_read = read.iter().any(|&(k, i, _)| k == v.kind && i == index);
        let feeds_consequent =
            v.kind == VarKind::Input && read_by_consequents(file, index, &v.name.name);
        match v.kind {
            VarKind::Input if !is_read && !feeds_consequent => cx.push(Diagnostic::warning(
                v.name.span,
                format!("input `{}` is not used by any rule", v.name.name),
            )),
            VarKind::Output if !written.iter().any(|&(o, _)| o == index) => cx.push(
                Diagnostic::warning(
                    v.name.span,
                    format!("no rule writes output `{}`", v.name.name),
                )
                .with_hint("it will always take its `no rule fired` value"),
            ),
            _ => warn_unused_terms(cx, v, index, is_read, &read, &written),
        }
    }
}

/// Whether a Takagi-Sugeno consequent reads input `index` (named `name`):
/// a `linear` term with a nonzero coefficient for it, or a `function` term
/// whose formula names it. Such an input needs no rule of its own.
fn read_by_consequents(file: &File, index: usize, name: &str) -> bool {
    file.variables()
        .filter(|v| v.kind == VarKind::Output)
        .flat_map(|v| &v.terms)
        .any(|t| match &t.formula {
            Some(f) => formula_names(f, name),
            None if t.shape.name == "linear" => t
                .args
                .get(index)
                .is_some_and(|a| matches!(a, ShapeArg::Number(n) if n.value != 0.0)),
            None => false,
        })
}

fn formula_names(f: &Formula, name: &str) -> bool {
    let mut stack = vec![f];
    while let Some(f) = stack.pop() {
        match f {
            Formula::Var(v) if v.name == name => return true,
            Formula::Var(_) | Formula::Number(..) => {}
            Formula::Neg(a, _) => stack.push(a),
            Formula::Binary(_, a, b, _) => stack.extend([&**a, &**b]),
            Formula::Call(_, args, _) => stack.extend(args),
            Formula::Chain(first, rest, _) => {
                stack.push(first);
                stack.extend(rest.iter().map(|(_, r)| r));
            }
        }
    }
    false
}

fn post_inc(n: &mut usize) -> usize {
    *n += 1;
    *n - 1
}

fn warn_unused_terms(
    cx: &mut Context,
    v: &Variable,
    index: usize,
    is_read: bool,
    read: &HashSet<(VarKind, usize, Option<usize>)>,
    written: &HashSet<(usize, usize)>,
) {
    for (t, term) in v.terms.iter().enumerate() {
        let used = match v.kind {
            VarKind::Input => read.contains(&(VarKind::Input, index, Some(t))),
            VarKind::Output => {
                written.contains(&(index, t))
                    || (is_read && read.contains(&(VarKind::Output, index, Some(t))))
            }
        };
        if !used {
            cx.push(Diagnostic::warning(
                term.name.span,
                format!(
                    "term `{}` of `{}` is not used by any rule",
                    term.name.name, v.name.name
                ),
            ));
        }
    }
}

fn collect_reads(c: &Condition, out: &mut HashSet<(VarKind, usize, Option<usize>)>) {
    match c {
        Condition::And(ops) | Condition::Or(ops) => ops.iter().for_each(|o| collect_reads(o, out)),
        Condition::Prop { var, term, .. } => {
            let (kind, index) = match var {
                VarRef::Input(i) => (VarKind::Input, *i),
                VarRef::Output(o) => (VarKind::Output, *o),
            };
            out.insert((kind, index, *term));
        }
    }
}
