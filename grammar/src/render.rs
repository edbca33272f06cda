//! Renders diagnostics the way rustc does: `file:line:col: error: message`,
//! the source line, a caret under the span, and the hint.

use crate::diagnostic::{Diagnostic, Severity};
use crate::span::LineIndex;
use std::fmt::Write;

/// Renders every diagnostic for the file at `path` with text `source`.
pub fn render(diagnostics: &[Diagnostic], path: &str, source: &str) -> String {
    let index = LineIndex::new(source);
    let mut out = String::new();
    for d in diagnostics {
        render_one(&mut out, d, path, source, &index);
    }
    out
}

fn render_one(out: &mut String, d: &Diagnostic, path: &str, source: &str, index: &LineIndex) {
    let (line, col) = index.line_col(source, d.span.start);
    let level = match d.severity {
        Severity::Error => "error",
        Severity::Warning => "warning",
    };
    let _ = writeln!(out, "{path}:{line}:{col}: {level}: {}", d.message);
    let text = index.line_text(source, line);
    let gutter = " ".repeat(line.to_string().len());
    let (end_line, end_col) = index.line_col(source, d.span.end);
    let caret_len = if end_line == line && end_col > col {
        end_col - col
    } else {
        text.chars().count().saturating_sub(col - 1).max(1)
    };
    let _ = writeln!(out, "{gutter} |");
    let _ = writeln!(out, "{line} | {text}");
    let pad: String = text
        .chars()
        .take(col - 1)
        .map(|c| if c == '\t' { '\t' } else { ' ' })
        .collect();
    let _ = writeln!(out, "{gutter} | {pad}{}", "^".repeat(caret_len));
    if let Some(hint) = &d.hint {
        let _ = writeln!(out, "{gutter} = hint: {hint}");
    }
}

/// One line per diagnostic, `file:line:col: level: message`, for logs.
pub fn render_short(diagnostics: &[Diagnostic], path: &str, source: &str) -> String {
    let index = LineIndex::new(source);
    let mut out = String::new();
    for d in diagnostics {
        let (line, col) = index.line_col(source, d.span.start);
        let level = match d.severity {
            Severity::Error => "error",
            Severity::Warning => "warning",
        };
        let _ = writeln!(out, "{path}:{line}:{col}: {level}: {}", d.message);
    }
    out
}
