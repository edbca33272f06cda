//! A file's bytes as text: where the first byte that is not UTF-8 stands,
//! so every reader of a text file (rule files, robot files, snapshots, the
//! live reload) can name the line and column instead of failing as if the
//! file could not be read.

use std::fmt;
use std::path::Path;

/// Bytes that are not UTF-8 text: where the first byte that is not stands.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct NotText {
    /// Its line, 1-based (lines counted at `\n`).
    pub line: usize,
    /// Its byte column in that line, 1-based.
    pub column: usize,
    /// The text with every such byte replaced (U+FFFD), for a caller that
    /// keeps what it read.
    pub lossy: String,
}

impl fmt::Display for NotText {
    /// `LINE:COL: error: ...`: the caller puts the file's name in front.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{}:{}: error: not UTF-8 text (the first byte that is not UTF-8 is here)",
            self.line, self.column
        )
    }
}

/// `bytes` as text, or where it stops being text.
pub fn utf8(bytes: Vec<u8>) -> Result<String, NotText> {
    String::from_utf8(bytes).map_err(|e| {
        let at = e.utf8_error().valid_up_to();
        let before = &e.as_bytes()[..at];
        NotText {
            line: 1 + before.iter().filter(|&&b| b == b'\n').count(),
            column: 1 + before.iter().rev().take_while(|&&b| b != b'\n').count(),
            lossy: String::from_utf8_lossy(e.as_bytes()).into_owned(),
        }
    })
}

/// Why [`read`] gave no text.
#[derive(Debug)]
pub enum ReadError {
    /// The file could not be read (exit 2 in the CLI).
    Io(std::io::Error),
    /// It was read, and is not text (a wrong file: exit 1).
    NotText(NotText),
}

/// The file at `path` as text. A byte-order mark at its start is dropped:
/// Windows editors write one, it is no part of the text, and every format
/// read this way (`.fuzz`, FLL, FCL, FIS, TOML, `.snap`) would otherwise
/// refuse it as a stray character at 1:1.
pub fn read(path: &Path) -> Result<String, ReadError> {
    let mut text = utf8(std::fs::read(path).map_err(ReadError::Io)?).map_err(ReadError::NotText)?;
    if text.starts_with('\u{feff}') {
        text.drain(..'\u{feff}'.len_utf8());
    }
    Ok(text)
}

#[cfg(test)]
mod tests {
    #[test]
    fn the_first_byte_that_is_not_text_is_named_by_line_and_column() {
        let e = super::utf8(b"ab\ncd\xffe\n\xfe".to_vec()).expect_err("not text");
        assert_eq!((e.line, e.column), (2, 3));
        assert_eq!(e.lossy, "ab\ncd\u{fffd}e\n\u{fffd}");
        assert_eq!(super::utf8(b"ok\n".to_vec()).as_deref(), Ok("ok\n"));
    }

    #[test]
    fn a_byte_order_mark_at_the_start_is_no_part_of_the_text() {
        let dir = std::env::temp_dir().join(format!("bom-{}", std::process::id()));
        std::fs::write(&dir, b"\xef\xbb\xbfInputVariable: a\n\xef\xbb\xbf").expect("write");
        let text = super::read(&dir).expect("text");
        std::fs::remove_file(&dir).expect("remove");
        // Only the first: one further on is a character of the text.
        assert_eq!(text, "InputVariable: a\n\u{feff}");
    }
}
