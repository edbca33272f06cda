//! Checked model -> other rule languages (FLL, FCL, FIS). Exporting from the model
//! rather than the syntax tree means every setting is already decided (an
//! output's aggregation, a block's defaults, a weighted defuzzifier's kind).
//! What the target cannot say is an error naming it.

mod fcl;
mod fis;
mod fll;

pub use fcl::to_fcl;
pub use fis::{to_fis, FisExportError};
pub use fll::to_fll;

use crate::model::{Condition, Model, VarRef};
use flexnav_grammar::ast::Hedge;
use std::fmt;

/// Why a model could not be written in another language.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ExportError {
    /// What could not be represented, and where.
    pub message: String,
}

impl fmt::Display for ExportError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.message)
    }
}

impl std::error::Error for ExportError {}

/// Options for a lossy export.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct ExportOptions {
    /// Write exact or endpoint integration as the midpoint rule at this
    /// resolution instead of refusing (FLL and FCL know only midpoint sampling).
    pub resolution: Option<usize>,
}

fn unsupported(what: impl Into<String>) -> ExportError {
    ExportError {
        message: what.into(),
    }
}

/// The name of a variable a condition reads.
fn var_name(model: &Model, var: VarRef) -> &str {
    match var {
        VarRef::Input(i) => &model.inputs[i].name,
        VarRef::Output(o) => &model.outputs[o].var.name,
    }
}

fn term_name(model: &Model, var: VarRef, term: usize) -> &str {
    match var {
        VarRef::Input(i) => &model.inputs[i].terms[term].name,
        VarRef::Output(o) => &model.outputs[o].var.terms[term].name,
    }
}

/// Writes a condition with the given keywords; `and` binds tighter than `or`.
fn condition(model: &Model, c: &Condition, words: &Words, in_and: bool, out: &mut String) {
    match c {
        Condition::Prop { var, term, hedges } => {
            out.push_str(words.ident(var_name(model, *var)).as_str());
            out.push(' ');
            out.push_str(words.is);
            for h in hedges {
                out.push(' ');
                out.push_str((words.hedge)(*h));
            }
            out.push(' ');
            match term {
                Some(t) => out.push_str(&words.ident(term_name(model, *var, *t))),
                None => out.push_str(words.any),
            }
        }
        Condition::And(ops) => join(model, ops, words, words.and, true, out),
        Condition::Or(ops) => {
            if in_and {
                out.push('(');
            }
            join(model, ops, words, words.or, false, out);
            if in_and {
                out.push(')');
            }
        }
    }
}

fn join(model: &Model, ops: &[Condition], words: &Words, op: &str, in_and: bool, out: &mut String) {
    for (i, o) in ops.iter().enumerate() {
        if i > 0 {
            out.push(' ');
            out.push_str(op);
            out.push(' ');
        }
        // A conjunction inside `or` is parenthesised too: FCL readers
        // (jFuzzyLogic, this project's) give AND and OR one precedence.
        let grouped = !in_and && matches!(o, Condition::And(_));
        if grouped {
            out.push('(');
        }
        condition(model, o, words, in_and, out);
        if grouped {
            out.push(')');
        }
    }
}

/// The spelling of a language's rule keywords.
struct Words {
    is: &'static str,
    and: &'static str,
    or: &'static str,
    any: &'static str,
    hedge: fn(Hedge) -> &'static str,
}

impl Words {
    fn ident(&self, name: &str) -> String {
        name.to_string()
    }
}

/// Whether `hedges` ends with `suffix`.
fn ends_with(hedges: &[Hedge], suffix: &[Hedge]) -> bool {
    hedges.len() >= suffix.len() && hedges[hedges.len() - suffix.len()..] == *suffix
}
