//! IEC 61131-7 FCL (with jFuzzyLogic's extensions) -> the `.fuzz` syntax tree.

use crate::ast::File;
use crate::diagnostic::Diagnostic;
use crate::span::Span;

/// Imports an FCL text.
pub fn import_fcl(source: &str) -> Result<File, Vec<Diagnostic>> {
    Err(vec![Diagnostic::error(
        Span::new(0, source.len().min(1)),
        "FCL import is not written yet",
    )])
}
