//! Numbers written with digits that no `f64` holds. Rust's parser reads
//! `1e400` as infinity without complaint, so a reader that takes its
//! result reads a typo or a unit slip as a deliberate `inf`; every reader
//! of numbers refuses it in these words.

/// The refusal of `text` when it is a number written with digits that
/// reads as infinity (`1e400`); `None` when it is finite, not a number, or
/// spells infinity itself (`inf`), which its writer meant.
pub fn out_of_range(text: &str) -> Option<String> {
    let text = text.trim();
    let digits = text
        .trim_start_matches(['+', '-'])
        .starts_with(|c: char| c.is_ascii_digit() || c == '.');
    let value: f64 = text.parse().ok()?;
    (digits && value.is_infinite()).then(|| {
        format!("`{text}` is not finite: out of range, past the largest number (about 1.8e308)")
    })
}

#[cfg(test)]
mod tests {
    use super::out_of_range;

    #[test]
    fn only_digits_that_overflow_are_out_of_range() {
        for text in ["1e400", "-1e400", " +1.5e309 ", ".1e310", "2e308"] {
            let why = out_of_range(text).unwrap_or_else(|| panic!("{text} fits?"));
            assert!(
                why.starts_with(&format!("`{}` is not finite", text.trim())),
                "{why}"
            );
        }
        for text in [
            "1e308",
            "-1.7976931348623157e308",
            "inf",
            "-infinity",
            "nan",
            "x",
            "1e-400",
        ] {
            assert_eq!(out_of_range(text), None, "{text}");
        }
    }
}
