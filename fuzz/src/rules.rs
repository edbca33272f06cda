//! The rule-file targets: `.fuzz`, FLL and FCL text through parse, check,
//! compile and evaluation, the formatter's round trip, formulas, and
//! export/import round trips.

use flexnav_engine::export::{to_fcl, to_fll, ExportOptions};
use flexnav_engine::{
    check, compile, compile_file, same_bits, BatchScratch, Model, Scratch, Table, LANES,
};
use flexnav_grammar::ast::File;
use flexnav_grammar::{format, has_errors, import_fcl, import_fll, parse};

/// `.fuzz` text: the formatter's output parses to the same tree and formats
/// to itself, and a file that checks compiles and evaluates.
pub fn fuzz_source(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let Ok(file) = parse(text) else { return };
    format_round_trip(&file, text);
    if let Some(table) = table_of(&file) {
        outputs(&table, data);
    }
}

/// FLL text imported, then checked, compiled and evaluated.
pub fn fll(data: &[u8]) {
    imported(data, import_fll);
}

/// FCL text imported, then checked, compiled and evaluated.
pub fn fcl(data: &[u8]) {
    imported(data, import_fcl);
}

/// The input as the formula of a `function(...)` term: once as an input's
/// membership, once as a Takagi-Sugeno output value, both reading `x` and
/// another variable.
pub fn formula(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    for template in [MEMBERSHIP, SUGENO] {
        fuzz_source(template.replace("DATA", text).as_bytes());
    }
}

/// A `.fuzz` file that checks, exported to FLL and FCL: each export that
/// does not refuse with an error must import, compile and evaluate to the
/// same outputs.
pub fn round_trip(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let Ok(file) = parse(text) else { return };
    let checked = check(&file);
    let Some(model) = checked.model.filter(|_| !has_errors(&checked.diagnostics)) else {
        return;
    };
    let original = outputs(&compile(&model), data);
    type Import = fn(&str) -> Result<File, Vec<flexnav_grammar::Diagnostic>>;
    let exports: [(&str, Result<String, _>, Import); 2] = [
        ("FLL", to_fll(&model, ExportOptions::default()), import_fll),
        ("FCL", to_fcl(&model, ExportOptions::default()), import_fcl),
    ];
    for (lang, export, import) in exports {
        let Ok(exported) = export else { continue };
        let back = reimport(&model, lang, &exported, import);
        let again = outputs(&back, data);
        if let Err(e) = same(&original, &again) {
            panic!("{lang} export reads back differently: {e}\n{exported}");
        }
    }
}

const MEMBERSHIP: &str = "input a [0, 10]\n  F = function(DATA)\n  LO = ramp(10, 0)\n\n\
    input b [-1, 1]\n  ANY = triangle(-1, 0, 1)\n\n\
    output y [0, 1]\n  LO = triangle(0, 0, 1)\n  HI = triangle(0, 1, 1)\n  \
    defuzzify centroid(midpoint, 50)\n  aggregation max\n  no rule fired => 0\n\n\
    rules\n  if a is F and b is ANY then y is HI\n  if a is LO then y is LO\n";

const SUGENO: &str = "input a [0, 10]\n  LO = ramp(10, 0)\n  HI = ramp(0, 10)\n\n\
    input b [-1, 1]\n  ANY = triangle(-1, 0, 1)\n\n\
    output y [-100, 100]\n  F = function(DATA)\n  C = constant(1)\n  \
    defuzzify weighted_average\n  no rule fired => 0\n\n\
    rules\n  if a is HI then y is F\n  if a is LO or b is ANY then y is C\n";

fn imported(data: &[u8], import: fn(&str) -> Result<File, Vec<flexnav_grammar::Diagnostic>>) {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let Ok(file) = import(text) else { return };
    if let Some(table) = table_of(&file) {
        outputs(&table, data);
    }
}

/// The formatter's contract: its text parses to an equal tree (spans aside)
/// and is a fixed point.
fn format_round_trip(file: &File, text: &str) {
    let formatted = format(file, text);
    let reparsed = parse(&formatted).unwrap_or_else(|d| {
        panic!("formatted text does not parse: {d:?}\n{formatted}");
    });
    assert!(
        reparsed == *file,
        "formatting changed the tree\n{formatted}"
    );
    assert_eq!(
        format(&reparsed, &formatted),
        formatted,
        "formatting is not idempotent"
    );
}

pub(crate) fn table_of(file: &File) -> Option<Table> {
    compile_file(file).ok().map(|c| c.table)
}

/// An export must import and check: writing what cannot be read back is a
/// bug, refusing is not.
fn reimport(
    model: &Model,
    lang: &str,
    exported: &str,
    import: fn(&str) -> Result<File, Vec<flexnav_grammar::Diagnostic>>,
) -> Table {
    let file = import(exported).unwrap_or_else(|d| {
        panic!(
            "{lang} export of {} does not import: {d:?}\n{exported}",
            model.name
        );
    });
    compile_file(&file)
        .unwrap_or_else(|d| panic!("{lang} export does not check: {d:?}\n{exported}"))
        .table
}

/// Every output at a few points: each input's range ends, middle, a point
/// past each end, NaN, and points picked by the input's bytes, walked in
/// sequence on one scratch (so `hold` is exercised). The batch evaluator
/// is held to the same rows and more: two whole lane groups and a partial
/// one, so that both of its ways of taking a group's inputs are run.
pub(crate) fn outputs(table: &Table, data: &[u8]) -> Vec<f64> {
    let sig = table.signature();
    let mut scratch = Scratch::new(table);
    let mut out = vec![0.0; sig.outputs.len()];
    let mut all = Vec::new();
    let fractions = fractions(data);
    let mut inputs = vec![0.0; sig.inputs.len()];
    let mut rows = Vec::new();
    let n = fractions.len();
    for k in 0..n.max(2 * LANES + 3) {
        // Input i takes fraction k + i, so the inputs do not move in step
        // (past the first pass, fraction 7k + i: other combinations); the
        // NaN fraction gives NaN (a checked range is finite).
        for (i, (x, p)) in inputs.iter_mut().zip(&sig.inputs).enumerate() {
            let f = if k < n { (k + i) % n } else { (7 * k + i) % n };
            *x = p.at(fractions[f]);
        }
        table
            .eval(&inputs, &mut out, &mut scratch)
            .expect("inputs and outputs sized by the signature");
        all.extend_from_slice(&out);
        rows.extend_from_slice(&inputs);
    }
    batch_is_scalar(table, &rows, &all);
    all.truncate(n * sig.outputs.len());
    all
}

/// The same rows through `eval_batch` give the scalar results to the bit
/// (any NaN equals any NaN): the batch evaluator's promise, on any table.
fn batch_is_scalar(table: &Table, rows: &[f64], scalar: &[f64]) {
    let mut batch = vec![0.0; scalar.len()];
    table
        .eval_batch(rows, &mut batch, &mut BatchScratch::new(table))
        .expect("rows and outputs sized by the signature");
    for (i, (s, b)) in scalar.iter().zip(&batch).enumerate() {
        assert!(same_bits(*s, *b), "value {i}: scalar {s:?}, batch {b:?}");
    }
}

/// Where in each input's range to evaluate: fixed points plus up to eight
/// taken from the data, in [-0.25, 1.25].
fn fractions(data: &[u8]) -> Vec<f64> {
    let mut f = vec![0.0, 1.0, 0.5, -0.1, 1.1, f64::NAN, 0.25];
    let step = (data.len() / 8).max(1);
    f.extend(
        data.iter()
            .step_by(step)
            .take(8)
            .map(|&b| -0.25 + 1.5 * f64::from(b) / 255.0),
    );
    f
}

pub(crate) fn same(a: &[f64], b: &[f64]) -> Result<(), String> {
    if a.len() != b.len() {
        return Err(format!("{} outputs vs {}", a.len(), b.len()));
    }
    for (i, (x, y)) in a.iter().zip(b).enumerate() {
        let close = (x.is_nan() && y.is_nan())
            || x == y
            || (x - y).abs() <= 1e-9 * x.abs().max(y.abs()).max(1.0);
        if !close {
            return Err(format!("value {i}: {x} vs {y}"));
        }
    }
    Ok(())
}
