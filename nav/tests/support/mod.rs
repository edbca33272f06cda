//! What the nav tests share: CSV text built from rows, and small bags.

pub mod bag;

/// A CSV text: the header line, then each row's cells joined by commas.
pub fn csv(header: &str, rows: &[Vec<String>]) -> String {
    let mut out = format!("{header}\n");
    for r in rows {
        out.push_str(&r.join(","));
        out.push('\n');
    }
    out
}
