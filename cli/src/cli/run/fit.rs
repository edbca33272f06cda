//! A ruleset that does not fit the navigator, said at its declarations:
//! each problem about a variable as a diagnostic at that variable (at its
//! unit, when the unit is what is wrong), so an FLL or FCL ruleset's
//! misfit names its own line, as every other diagnostic does.

use super::CliError;
use flexnav_engine::load::{self, Format};
use flexnav_grammar::ast::{Item, Variable};
use flexnav_grammar::Diagnostic;
use flexnav_nav::error::{BindError, Misfit};
use std::path::Path;

/// `e` for the ruleset at `path` whose text is `source`.
pub(super) fn bind_error(path: &Path, source: Option<&str>, e: BindError) -> CliError {
    let shown = path.display().to_string();
    let format = Format::of(path);
    let (BindError::Misfit { problems }, Some(source)) = (&e, source) else {
        return CliError::Invalid(format!("{shown}: error: {e}"));
    };
    let Ok(file) = load::parse(format, source) else {
        return CliError::Invalid(format!("{shown}: error: {e}"));
    };
    let variables: Vec<&Variable> = file
        .items
        .iter()
        .filter_map(|item| match item {
            Item::Variable(v) => Some(v),
            Item::Rules(_) => None,
        })
        .collect();
    let mut located = Vec::new();
    let mut rest = Vec::new();
    for problem in problems {
        match diagnostic(&variables, problem, format) {
            Some(d) => located.push(d),
            None => rest.push(problem.message.as_str()),
        }
    }
    let mut text = flexnav_grammar::render(&located, &shown, source);
    text += &format!("{shown}: error: the ruleset does not fit the navigator");
    if !rest.is_empty() {
        text += &format!(": {}", rest.join("; "));
    }
    CliError::Invalid(text)
}

/// `problem` at its variable's declaration, or `None` for a problem about
/// the ruleset as a whole (or a variable not found in the text).
fn diagnostic(variables: &[&Variable], problem: &Misfit, format: Format) -> Option<Diagnostic> {
    let name = problem.variable.as_deref()?;
    let var = variables.iter().find(|v| v.name.name == name)?;
    let span = match (&var.unit, problem.unit) {
        (Some(unit), true) => unit.span,
        _ => var.name.span,
    };
    let d = Diagnostic::error(span, problem.message.clone());
    Some(match (format, problem.unit && var.unit.is_none()) {
        (Format::Fuzz, true) => d.with_hint("write the unit after the range: `[0, 60] deg/s`"),
        (_, true) => d.with_hint(
            "FLL, FCL and FIS cannot write a unit: `flexnav import` the file to .fuzz and add the units there",
        ),
        _ => d,
    })
}
