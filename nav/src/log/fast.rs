//! A plain row's numbers in one pass, without splitting it into cells.
//!
//! A sensor log's row is numbers and commas. Parsing each number where it
//! starts and checking that a comma (or the end of the line) follows finds
//! the cells as a side effect, so the line is walked once instead of once
//! by the splitter and again by the parser: a fifth of the reader's time.
//!
//! The scan only says yes to what the cell-by-cell way would read to the
//! same numbers: a cell is empty, or a number that the parser takes whole
//! (nothing after it but the comma). Anything else (whitespace, a stray
//! character, a cell count other than the header's) answers `false`, and
//! the caller reads the row cell by cell, which words the refusal. Limits
//! and finiteness are checked by the caller too (`LogReader::assemble`).

/// Reads the numbers of `text`, one per cell, into `values` (`None` for an
/// empty cell); `false` if a cell is anything else or the row does not
/// have exactly `values.len()` cells (module docs).
pub(super) fn numbers(text: &[u8], values: &mut [Option<f64>]) -> bool {
    let mut rest = text;
    let Some((last, cells)) = values.split_last_mut() else {
        return false;
    };
    for value in cells {
        let Some((v, after)) = number(rest) else {
            return false;
        };
        match after.split_first() {
            Some((b',', next)) => (*value, rest) = (v, next),
            _ => return false,
        }
    }
    match number(rest) {
        Some((v, [])) => {
            *last = v;
            true
        }
        _ => false,
    }
}

/// The cell at the start of `text` (empty, or a number read whole by the
/// parser) and the text after it; `None` if the parser takes nothing.
fn number(text: &[u8]) -> Option<(Option<f64>, &[u8])> {
    if text.first().is_none_or(|&b| b == b',') {
        return Some((None, text));
    }
    let (v, used) = fast_float2::parse_partial::<f64, _>(text).ok()?;
    Some((Some(v), &text[used..]))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scan(text: &str, cells: usize) -> Option<Vec<Option<f64>>> {
        let mut values = vec![Some(-1.0); cells];
        numbers(text.as_bytes(), &mut values).then_some(values)
    }

    #[test]
    fn plain_rows_read_as_their_cells_parse() {
        assert_eq!(
            scan("1,2.5,-3", 3),
            Some(vec![Some(1.0), Some(2.5), Some(-3.0)])
        );
        assert_eq!(scan(",1e-3,", 3), Some(vec![None, Some(1e-3), None]));
        assert_eq!(scan("", 1), Some(vec![None]));
        assert_eq!(scan(",,", 3), Some(vec![None, None, None]));
        assert_eq!(scan("+.5,5.", 2), Some(vec![Some(0.5), Some(5.0)]));
        // Spelled numbers that are not finite are read; the limits refuse them.
        let inf = scan("inf,nan", 2).expect("read");
        assert!(inf[0] == Some(f64::INFINITY) && inf[1].is_some_and(f64::is_nan));
    }

    #[test]
    fn anything_else_is_left_to_the_cell_by_cell_way() {
        for (text, cells) in [
            ("1,2", 3),
            ("1,2,3", 2),
            ("1, 2", 2),
            ("1 ,2", 2),
            ("1,2 ", 2),
            (" 1,2", 2),
            ("1,x", 2),
            ("1,2e", 2),
            ("1,2.3.4", 2),
            ("1,--2", 2),
            ("1,0x10", 2),
            ("1;2", 1),
            ("1\t", 1),
            ("1,2", 0),
        ] {
            assert_eq!(scan(text, cells), None, "{text:?} as {cells} cells");
        }
    }
}
