//! The FIS target: `.fis` text imported in both readings, checked, compiled
//! and evaluated; what imports is exported back to a `.fis` for the same
//! reading, and an export that does not refuse must import and evaluate to
//! the same outputs.

use super::rules::{outputs, same, table_of};
use flexnav_engine::check;
use flexnav_engine::export::to_fis;
use flexnav_grammar::{has_errors, import_fis, FisReading};

/// `.fis` text through both readings and back.
pub fn fis(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    for reading in [FisReading::Matlab, FisReading::Fuzzylite] {
        let Ok(imported) = import_fis(text, reading) else {
            continue;
        };
        let checked = check(&imported.file);
        let Some(model) = checked.model.filter(|_| !has_errors(&checked.diagnostics)) else {
            continue;
        };
        let Some(table) = table_of(&imported.file) else {
            continue;
        };
        let original = outputs(&table, data);
        let Ok(exported) = to_fis(&model, reading) else {
            continue;
        };
        let back = import_fis(&exported, reading)
            .unwrap_or_else(|d| panic!("FIS export does not import: {d:?}\n{exported}"));
        let again =
            table_of(&back.file).unwrap_or_else(|| panic!("FIS export does not check\n{exported}"));
        if let Err(e) = same(&original, &outputs(&again, data)) {
            panic!("FIS export reads back differently: {e}\n{exported}");
        }
    }
}
