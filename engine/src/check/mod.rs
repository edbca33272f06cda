//! Semantic checks: AST -> [`Model`], collecting every problem in the file.
//!
//! Each pass records diagnostics and keeps going with a placeholder where
//! something is wrong, so one mistake does not hide the next. Any error
//! rejects the file whole; warnings ride along with an accepted model.

mod finite;
mod lints;
mod rules;
mod vars;

use crate::model::Model;
use flexnav_grammar::ast::{Dialect, File, VarKind};
use flexnav_grammar::{has_errors, Diagnostic};
use std::collections::HashMap;

/// The checker's result: a model if there were no errors, and every diagnostic.
#[derive(Debug)]
pub struct Checked {
    /// `Some` when the file has no errors.
    pub model: Option<Model>,
    /// Errors and warnings in source order.
    pub diagnostics: Vec<Diagnostic>,
}

/// Checks a parsed file.
pub fn check(file: &File) -> Checked {
    // Every pass below recurses per nesting level; a tree built in code may
    // be deeper than anything the parser makes, so it is measured first.
    let too_deep = flexnav_grammar::nesting_errors(file);
    if !too_deep.is_empty() {
        return Checked {
            model: None,
            diagnostics: too_deep,
        };
    }
    let mut cx = Context {
        lenient: file.dialect == Dialect::Imported,
        ..Context::default()
    };
    let (inputs, outputs) = vars::check_variables(&mut cx, file);
    let names = Names::new(file);
    let blocks = rules::check_blocks(&mut cx, file, &names);
    let outputs = vars::finish_outputs(&mut cx, outputs, &blocks);
    let blocks = blocks.0;
    // Unused-name warnings in a file with errors mostly echo the errors
    // (a broken rule "does not use" its terms), so they wait for a clean file.
    if !has_errors(&cx.diagnostics) {
        lints::warn_unused(&mut cx, file, &blocks);
    }
    let mut diagnostics = cx.diagnostics;
    diagnostics.sort_by_key(|d| d.span.start);
    let model = (!has_errors(&diagnostics)).then(|| Model {
        name: file
            .system
            .as_ref()
            .map(|s| s.name.name.clone())
            .unwrap_or_default(),
        description: file.system.as_ref().and_then(|s| s.description.clone()),
        inputs,
        outputs,
        blocks,
    });
    Checked { model, diagnostics }
}

/// Intervals a term is sampled at across its variable's range (both ends
/// too, so one more point): enough to find a misplaced breakpoint or a
/// formula that is nowhere finite, cheap enough for every term of a file.
const RANGE_SAMPLES: usize = 400;

/// The points the range checks of a term look at, `min` to `max`.
fn range_points(min: f64, max: f64) -> impl Iterator<Item = f64> {
    (0..=RANGE_SAMPLES).map(move |i| min + (max - min) * i as f64 / RANGE_SAMPLES as f64)
}

/// Where diagnostics collect.
#[derive(Debug, Default)]
pub(crate) struct Context {
    pub(crate) diagnostics: Vec<Diagnostic>,
    /// The file comes from another tool (see [`Dialect::Imported`]): two
    /// terms of one name are a warning, the rules reading the last.
    pub(crate) lenient: bool,
}

impl Context {
    pub(crate) fn push(&mut self, d: Diagnostic) {
        self.diagnostics.push(d);
    }

    /// Suspicious but well defined, and accepted by the tools this project
    /// imports from (fuzzylite writes such models, MATLAB more so): a
    /// warning, and the model is evaluated as written. So an imported file
    /// and the `.fuzz` that `import` writes from it check alike.
    pub(crate) fn suspicious(&mut self, d: Diagnostic) {
        let hint = d.hint.clone().map_or(String::new(), |h| format!("{h}; "));
        let mut w = Diagnostic::warning(d.span, d.message);
        w.hint = Some(format!(
            "{hint}accepted and evaluated as written, as fuzzylite does"
        ));
        self.diagnostics.push(w);
    }
}

/// Name lookup for variables and their terms, by the AST's first declaration.
#[derive(Debug)]
pub(crate) struct Names<'a> {
    vars: HashMap<&'a str, (VarKind, usize)>,
    terms: Vec<Vec<&'a str>>,
    var_names: Vec<&'a str>,
}

impl<'a> Names<'a> {
    fn new(file: &'a File) -> Self {
        let mut vars = HashMap::new();
        let mut terms = Vec::new();
        let mut var_names = Vec::new();
        let (mut n_in, mut n_out) = (0, 0);
        for v in file.variables() {
            let index = match v.kind {
                VarKind::Input => &mut n_in,
                VarKind::Output => &mut n_out,
            };
            vars.entry(v.name.name.as_str()).or_insert((v.kind, *index));
            *index += 1;
            terms.push(v.terms.iter().map(|t| t.name.name.as_str()).collect());
            var_names.push(v.name.name.as_str());
        }
        Names {
            vars,
            terms,
            var_names,
        }
    }

    /// Kind and per-kind index of a variable.
    pub(crate) fn var(&self, name: &str) -> Option<(VarKind, usize)> {
        self.vars.get(name).copied()
    }

    /// All variable names, for suggestions.
    pub(crate) fn var_names(&self) -> impl Iterator<Item = &'a str> + '_ {
        self.var_names.iter().copied()
    }

    /// The term names of the variable declared `position`-th in the file.
    pub(crate) fn terms_of(&self, file: &File, name: &str) -> Vec<&'a str> {
        file.variables()
            .position(|v| v.name.name == name)
            .map(|i| self.terms[i].clone())
            .unwrap_or_default()
    }
}
