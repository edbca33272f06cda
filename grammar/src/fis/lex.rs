//! The layout of a `.fis` file: lines, sections, `key=value` entries,
//! quoted names and bracketed number lists, each a slice of the source with
//! its span, so that every diagnostic names the `.fis` line and column.

use crate::ast::Number;
use crate::diagnostic::Diagnostic;
use crate::span::Span;

/// A piece of the source text and where it stands.
#[derive(Debug, Clone, Copy)]
pub(super) struct Text<'a> {
    pub text: &'a str,
    pub span: Span,
}

impl<'a> Text<'a> {
    /// The part of `self` that `part` (a subslice of `self.text`) is.
    pub fn slice(&self, part: &'a str) -> Text<'a> {
        let start = (part.as_ptr() as usize)
            .saturating_sub(self.text.as_ptr() as usize)
            .min(self.text.len());
        Text {
            text: part,
            span: Span::new(
                self.span.start + start,
                self.span.start + start + part.len(),
            ),
        }
    }

    pub fn trim(&self) -> Text<'a> {
        self.slice(self.text.trim())
    }

    /// The text without the single quotes MATLAB writes around names.
    pub fn unquote(&self) -> Text<'a> {
        let t = self.trim();
        let inner = t.text.strip_prefix('\'').unwrap_or(t.text);
        let inner = inner.strip_suffix('\'').unwrap_or(inner);
        t.slice(inner)
    }

    /// `key=value`, both trimmed.
    pub fn key_value(&self) -> Option<(Text<'a>, Text<'a>)> {
        let (k, v) = self.text.split_once('=')?;
        Some((self.slice(k).trim(), self.slice(v).trim()))
    }
}

/// Which section a header opens.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Head {
    System,
    Input(usize),
    Output(usize),
    Rules,
}

/// A section: its header and its non-empty lines (comments removed).
#[derive(Debug)]
pub(super) struct Section<'a> {
    pub head: Head,
    pub span: Span,
    pub lines: Vec<Text<'a>>,
}

/// Splits a file into sections; a line outside any section or an unknown
/// header is an error.
pub(super) fn sections<'a>(source: &'a str, errors: &mut Vec<Diagnostic>) -> Vec<Section<'a>> {
    let mut out: Vec<Section<'a>> = Vec::new();
    let mut offset = 0;
    for raw in source.split_inclusive('\n') {
        let whole = Text {
            text: raw,
            span: Span::new(offset, offset + raw.len()),
        };
        offset += raw.len();
        let line = whole.slice(strip_comment(raw)).trim();
        if line.text.is_empty() {
            continue;
        }
        if line.text.starts_with('[') && line.text.ends_with(']') && !line.text.contains('=') {
            match head(line.text) {
                Some(head) => out.push(Section {
                    head,
                    span: line.span,
                    lines: Vec::new(),
                }),
                None => errors.push(
                    Diagnostic::error(line.span, format!("unknown section `{}`", line.text))
                        .with_hint(
                            "a .fis file has [System], [Input1], ..., [Output1], ..., [Rules]",
                        ),
                ),
            }
            continue;
        }
        match out.last_mut() {
            Some(s) => s.lines.push(line),
            None => errors.push(
                Diagnostic::error(line.span, "this line is outside any section")
                    .with_hint("a .fis file starts with [System]"),
            ),
        }
    }
    out
}

fn head(text: &str) -> Option<Head> {
    let name = &text[1..text.len() - 1];
    let number = |prefix: &str| {
        name.strip_prefix(prefix)
            .and_then(|n| n.parse::<usize>().ok())
            .filter(|&n| n >= 1)
    };
    match name {
        "System" => Some(Head::System),
        "Rules" => Some(Head::Rules),
        _ => number("Input")
            .map(Head::Input)
            .or_else(|| number("Output").map(Head::Output)),
    }
}

/// The line before its comment: MATLAB's `%`, fuzzylite's `#` and `//`,
/// outside quoted names.
fn strip_comment(line: &str) -> &str {
    let mut quoted = false;
    let bytes = line.as_bytes();
    for (i, &b) in bytes.iter().enumerate() {
        match b {
            b'\'' => quoted = !quoted,
            b'%' | b'#' if !quoted => return &line[..i],
            b'/' if !quoted && bytes.get(i + 1) == Some(&b'/') => return &line[..i],
            _ => {}
        }
    }
    line
}

/// The inside of `[ ... ]`.
pub(super) fn bracketed<'a>(t: Text<'a>, what: &str) -> Result<Text<'a>, Diagnostic> {
    let t = t.trim();
    match t.text.strip_prefix('[').and_then(|s| s.strip_suffix(']')) {
        Some(inner) => Ok(t.slice(inner)),
        None => Err(Diagnostic::error(
            t.span,
            format!("{what} must be written in brackets, as `[1 2 3]`"),
        )),
    }
}

/// Numbers separated by spaces or commas.
pub(super) fn numbers(t: Text<'_>) -> Result<Vec<Number>, Diagnostic> {
    t.text
        .split(|c: char| c.is_whitespace() || c == ',')
        .filter(|w| !w.is_empty())
        .map(|w| number(t.slice(w)))
        .collect()
}

/// One number.
pub(super) fn number(t: Text<'_>) -> Result<Number, Diagnostic> {
    t.text
        .parse::<f64>()
        .map(|value| Number {
            value,
            span: t.span,
        })
        .map_err(|_| Diagnostic::error(t.span, format!("`{}` is not a number", t.text)))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn comments_and_quotes_and_spans() {
        let mut errors = Vec::new();
        let src = "% MATLAB\n[System]\nName='a#b' # note\n\n[Input1]\nRange=[0 1]\n";
        let s = sections(src, &mut errors);
        assert!(errors.is_empty(), "{errors:?}");
        assert_eq!(s.len(), 2);
        let (k, v) = s[0].lines[0].key_value().unwrap();
        assert_eq!((k.text, v.unquote().text), ("Name", "a#b"));
        assert_eq!(&src[v.unquote().span.start..v.unquote().span.end], "a#b");
        assert_eq!(s[1].head, Head::Input(1));
        let (_, range) = s[1].lines[0].key_value().unwrap();
        let nums = numbers(bracketed(range, "a range").unwrap()).unwrap();
        assert_eq!(nums.iter().map(|n| n.value).collect::<Vec<_>>(), [0.0, 1.0]);
        assert_eq!(&src[nums[1].span.start..nums[1].span.end], "1");
    }

    #[test]
    fn stray_lines_and_unknown_sections_are_errors() {
        let mut errors = Vec::new();
        sections("Name='x'\n[Sistem]\n", &mut errors);
        assert_eq!(errors.len(), 2);
        assert!(errors[0].message.contains("outside any section"));
        assert!(errors[1].message.contains("unknown section `[Sistem]`"));
    }
}
