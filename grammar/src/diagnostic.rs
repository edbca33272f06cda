//! Diagnostics as data: what went wrong, where, and a hint. Rendering lives in
//! [`crate::render()`], so the checker and compiler never format text for a terminal.

use crate::span::Span;

/// How bad a diagnostic is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Severity {
    /// The file is still accepted.
    Warning,
    /// The file is rejected whole.
    Error,
}

/// One finding about a source file.
#[derive(Debug, Clone, PartialEq)]
pub struct Diagnostic {
    /// Error or warning.
    pub severity: Severity,
    /// One-line message, lower case, no trailing period (rustc style).
    pub message: String,
    /// Where the problem is.
    pub span: Span,
    /// An optional suggestion ("did you mean `MED`?").
    pub hint: Option<String>,
}

impl Diagnostic {
    /// An error at `span`.
    pub fn error(span: Span, message: impl Into<String>) -> Self {
        Diagnostic {
            severity: Severity::Error,
            message: message.into(),
            span,
            hint: None,
        }
    }

    /// A warning at `span`.
    pub fn warning(span: Span, message: impl Into<String>) -> Self {
        Diagnostic {
            severity: Severity::Warning,
            message: message.into(),
            span,
            hint: None,
        }
    }

    /// The same diagnostic with a hint.
    pub fn with_hint(mut self, hint: impl Into<String>) -> Self {
        self.hint = Some(hint.into());
        self
    }

    /// Whether this rejects the file.
    pub fn is_error(&self) -> bool {
        self.severity == Severity::Error
    }
}

/// Whether any diagnostic in the list is an error.
pub fn has_errors(diagnostics: &[Diagnostic]) -> bool {
    diagnostics.iter().any(Diagnostic::is_error)
}

/// The closest candidate to `name` by edit distance, if it is close enough to
/// be a plausible typo (at most a third of the name's length, at least one
/// edit) or an abbreviation (`MEDIUM` for `MED`).
pub fn did_you_mean<'a>(
    name: &str,
    candidates: impl IntoIterator<Item = &'a str>,
) -> Option<&'a str> {
    let limit = (name.chars().count() / 3).max(1);
    candidates
        .into_iter()
        .map(|c| (name_distance(name, c), c))
        .filter(|&(d, _)| d <= limit)
        .min_by_key(|&(d, _)| d)
        .map(|(_, c)| c)
}

fn name_distance(name: &str, candidate: &str) -> usize {
    let (a, b) = (name.to_lowercase(), candidate.to_lowercase());
    if a.len() >= 2 && b.len() >= 2 && (a.starts_with(&b) || b.starts_with(&a)) {
        return 1;
    }
    edit_distance(&a, &b)
}

fn edit_distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut row: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut diagonal = row[0];
        row[0] = i + 1;
        for (j, &cb) in b.iter().enumerate() {
            let substitution = diagonal + usize::from(ca != cb);
            diagonal = row[j + 1];
            row[j + 1] = substitution.min(row[j] + 1).min(diagonal + 1);
        }
    }
    row[b.len()]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn suggests_close_names_only() {
        assert_eq!(did_you_mean("MEDIUM", ["LOW", "MED", "HIGH"]), Some("MED"));
        assert_eq!(did_you_mean("HIGG", ["LOW", "MED", "HIGH"]), Some("HIGH"));
        assert_eq!(
            did_you_mean("trapezium", ["triangle", "trapezoid"]),
            Some("trapezoid")
        );
        assert_eq!(did_you_mean("xyz", ["triangle"]), None);
    }
}
