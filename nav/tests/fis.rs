//! MATLAB FIS interchange: the project's own `.fis` fixtures against the
//! tables pyfuzzylite computed from their fuzzylite-reading twins
//! (tools/fixtures/run.sh), FIS -> `.fuzz` -> FIS round trips in both
//! readings, the two readings' documented differences, and diagnostics
//! that name line and column.

use flexnav_engine::export::to_fis;
use flexnav_engine::load::{parse, parse_warned, FisReading, Format};
use flexnav_engine::{compile_file, Scratch, Table};
use flexnav_nav::conformance::{check_model, check_model_as};
use std::path::{Path, PathBuf};

const READINGS: [FisReading; 2] = [FisReading::Matlab, FisReading::Fuzzylite];

fn fixtures() -> Vec<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../tests/fixtures/fis");
    let mut out: Vec<PathBuf> = std::fs::read_dir(dir)
        .expect("fixture dir")
        .map(|e| e.expect("entry").path())
        .filter(|p| p.extension().is_some_and(|e| e == "fis"))
        .collect();
    out.sort();
    assert!(out.len() >= 3, "{out:?}");
    out
}

fn table(format: Format, text: &str) -> Table {
    let file = parse(format, text).unwrap_or_else(|d| panic!("does not parse: {d:?}\n{text}"));
    compile_file(&file)
        .unwrap_or_else(|d| panic!("does not compile: {d:?}\n{text}"))
        .table
}

/// Outputs over a grid of every input, rows in sequence on one state.
fn evaluate(t: &Table) -> Vec<u64> {
    let sig = t.signature();
    let fractions = flexnav_engine::even_fractions(13);
    let mut scratch = Scratch::new(t);
    let mut inputs = vec![0.0; sig.inputs.len()];
    let mut outputs = vec![0.0; sig.outputs.len()];
    let mut bits = Vec::new();
    for k in 0..13usize.pow(sig.inputs.len() as u32) {
        sig.grid_point(&fractions, k, &mut inputs);
        t.eval(&inputs, &mut outputs, &mut scratch).expect("eval");
        bits.extend(
            outputs
                .iter()
                .map(|v| if v.is_nan() { u64::MAX } else { v.to_bits() }),
        );
    }
    bits
}

fn one(t: &Table, x: f64) -> f64 {
    let mut out = vec![0.0; t.signature().outputs.len()];
    t.eval(&[x], &mut out, &mut Scratch::new(t)).expect("eval");
    out[0]
}

#[test]
fn fis_fixtures_match_fuzzylites_tables_in_fuzzylites_reading() {
    for fis in fixtures() {
        let r = check_model(&fis).unwrap_or_else(|e| panic!("{}: {e}", fis.display()));
        assert!(r.rows > 0, "{}", fis.display());
        assert_eq!(
            r.matched,
            r.rows,
            "{}: {:?}",
            fis.display(),
            r.first_mismatch
        );
        // MATLAB's reading samples and falls back differently, so the
        // fuzzylite tables must not match it: the reading is really chosen.
        let matlab = check_model_as(&fis, FisReading::Matlab).expect("reads");
        assert!(matlab.matched < matlab.rows, "{}", fis.display());
    }
}

#[test]
fn fis_round_trips_through_fuzz_and_back_evaluate_identically() {
    let mut sources: Vec<(String, String)> = fixtures()
        .iter()
        .map(|p| {
            (
                p.display().to_string(),
                std::fs::read_to_string(p).expect("fixture"),
            )
        })
        .collect();
    sources.push(("GAP".into(), GAP.into()));
    let mut matlab_trips = 0;
    for (path, fis) in &sources {
        for reading in READINGS {
            let format = Format::Fis(reading);
            // A file using fuzzylite's extensions is read by MATLAB's reading
            // with warnings, and MATLAB's export refuses those extensions.
            let (_, warnings) = parse_warned(format, fis).expect("imports");
            if reading == FisReading::Matlab && !warnings.is_empty() {
                continue;
            }
            matlab_trips += usize::from(reading == FisReading::Matlab);
            let original = table(format, fis);
            let fuzz = flexnav_grammar::format(&parse(format, fis).expect("imports"), "");
            let model = flexnav_engine::check(&parse(Format::Fuzz, &fuzz).expect("parses"))
                .model
                .expect("checks");
            let back = to_fis(&model, reading)
                .unwrap_or_else(|e| panic!("{path} ({reading:?}): {e}\n{fuzz}"));
            assert_eq!(
                evaluate(&original),
                evaluate(&table(format, &back)),
                "{path} ({reading:?})\n{back}"
            );
        }
    }
    assert!(matlab_trips >= 2, "{matlab_trips}");
}

const GAP: &str = "[System]\nName='gap'\nType='mamdani'\nNumInputs=1\nNumOutputs=1\nNumRules=2\n\
AndMethod='min'\nOrMethod='max'\nImpMethod='min'\nAggMethod='sum'\nDefuzzMethod='centroid'\n\n\
[Input1]\nName='x'\nRange=[0 1]\nNumMFs=2\nMF1='lo':'trimf',[0 0 0.5]\nMF2='hi':'trimf',[0.5 1 1]\n\n\
[Output1]\nName='y'\nRange=[2 6]\nNumMFs=2\nMF1='a':'trimf',[2 2 6]\nMF2='b':'trimf',[2 6 6]\n\n\
[Rules]\n1, 1 (1) : 1\n1, 2 (0.5) : 1\n";

#[test]
fn matlab_reading_samples_101_points_and_falls_back_to_the_midpoint() {
    let (matlab, fuzzylite) = (
        table(Format::Fis(FisReading::Matlab), GAP),
        table(Format::Fis(FisReading::Fuzzylite), GAP),
    );
    // No rule fires at x = 0.9: MATLAB gives the range's midpoint, fuzzylite NaN.
    assert_eq!(one(&matlab, 0.9), 0.5 * (2.0 + 6.0));
    assert!(one(&fuzzylite, 0.9).is_nan());
    // At x = 0.1 both rules fire (0.8, and 0.8 weighted by 0.5); MATLAB sums
    // the clipped sets at 101 points with both ends.
    let (d1, d2) = (0.8, 0.4);
    let (mut area, mut moment) = (0.0, 0.0);
    for i in 0..101 {
        let y = 2.0 + 4.0 * f64::from(i) / 100.0;
        let mu = (6.0 - y) / 4.0_f64;
        let nu = (y - 2.0) / 4.0_f64;
        let agg = mu.min(d1) + nu.min(d2);
        area += agg;
        moment += y * agg;
    }
    assert!((one(&matlab, 0.1) - moment / area).abs() < 1e-12);
    // fuzzylite reads `sum` as the probabilistic sum, at its own resolution.
    assert!((one(&fuzzylite, 0.1) - moment / area).abs() > 1e-6);
}

#[test]
fn the_two_readings_name_sum_and_sugeno_aggregation_differently() {
    let sugeno = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../tests/fixtures/fis/sugeno.fis"),
    )
    .expect("fixture");
    let text = |r| flexnav_grammar::format(&parse(Format::Fis(r), &sugeno).expect("imports"), "");
    let (matlab, fuzzylite) = (text(FisReading::Matlab), text(FisReading::Fuzzylite));
    assert!(!matlab.contains("aggregation"), "{matlab}");
    assert!(matlab.contains("no rule fired => 0"), "{matlab}");
    assert!(
        fuzzylite.contains("aggregation probabilistic"),
        "{fuzzylite}"
    );
    assert!(fuzzylite.contains("or: probabilistic"), "{fuzzylite}");
    let gap = |r| flexnav_grammar::format(&parse(Format::Fis(r), GAP).expect("imports"), "");
    assert!(gap(FisReading::Matlab).contains("aggregation sum"));
    assert!(gap(FisReading::Matlab).contains("centroid(endpoint, 101)"));
    assert!(gap(FisReading::Fuzzylite).contains("centroid(midpoint, 1000)"));
}

fn rendered(reading: FisReading, text: &str) -> String {
    match parse_warned(Format::Fis(reading), text) {
        Ok((_, warnings)) => flexnav_grammar::render(&warnings, "m.fis", text),
        Err(errors) => flexnav_grammar::render(&errors, "m.fis", text),
    }
}

#[test]
fn bad_fis_files_get_errors_naming_line_and_column() {
    let cases = [
        (
            "1, 3 (1) : 1",
            "m.fis:29:4: error: index 3 is out of range: `y` has 2 membership functions",
        ),
        (
            "1, 1 (1) : 3",
            "m.fis:29:12: error: unknown connection `3` (1 is and, 2 is or)",
        ),
        (
            "1 1, 1 (1) : 1",
            "m.fis:29:1: error: expected 1 input indices (one per input), found 2",
        ),
        (
            "0, 1 (1) : 1",
            "m.fis:29:1: error: this rule has no condition: every input index is 0",
        ),
        (
            "1, -1 (1) : 1",
            "m.fis:29:4: error: a negative output index is MATLAB's NOT",
        ),
        (
            "1, 1 1 : 1",
            "m.fis:29:1: error: a rule is written `INPUTS, OUTPUTS (WEIGHT) : CONNECTION`",
        ),
        (
            "1.7, 1 (1) : 1",
            "m.fis:29:1: error: `1.7` is not a term index",
        ),
    ];
    for (rule, expected) in cases {
        let text = GAP.replace("1, 2 (0.5) : 1", rule);
        let out = rendered(FisReading::Matlab, &text);
        assert!(out.contains(expected), "{rule}:\n{out}");
    }
    let broken = GAP.replace("MF2='b':'trimf',[2 6 6]", "MF2='b':'trimf',[2 6]");
    assert!(rendered(FisReading::Matlab, &broken)
        .contains("m.fis:25:17: error: `trimf` takes 3 parameters [a b c], found 2"));
    let typo = GAP.replace("AggMethod='sum'", "AggMethod='summ'");
    assert!(
        rendered(FisReading::Matlab, &typo).contains("m.fis:10:12: error: unknown s-norm `summ`")
    );
    let hybrid = GAP.replace("Type='mamdani'", "Type='hybrid'");
    assert!(rendered(FisReading::Matlab, &hybrid)
        .contains("m.fis:3:7: error: Type 'hybrid' is not a MATLAB system type"));
}

#[test]
fn counts_that_disagree_with_the_file_are_warnings_naming_the_line() {
    let text = GAP.replace("NumRules=2", "NumRules=3");
    let out = rendered(FisReading::Matlab, &text);
    assert!(
        out.contains("m.fis:6:10: warning: NumRules=3 but the file has 2 rules"),
        "{out}"
    );
    let hedged = GAP.replace("1, 2 (0.5) : 1", "1.2, 2 (0.5) : 1");
    assert!(rendered(FisReading::Matlab, &hedged).contains("carries fuzzylite's hedge code"));
    let (file, warnings) =
        parse_warned(Format::Fis(FisReading::Fuzzylite), &hedged).expect("reads");
    assert!(warnings.is_empty(), "{warnings:?}");
    assert!(flexnav_grammar::format(&file, "").contains("if x is very lo then y is b"));
}

fn export(fuzz: &str, reading: FisReading) -> Result<String, String> {
    let file = parse(Format::Fuzz, fuzz).expect("parses");
    let model = flexnav_engine::check(&file).model.expect("checks");
    to_fis(&model, reading).map_err(|e| match e.span {
        Some(s) => format!(
            "{}: {e}",
            flexnav_grammar::LineIndex::new(fuzz)
                .line_col(fuzz, s.start)
                .0
        ),
        None => e.to_string(),
    })
}

const FUZZ: &str = "system s\ninput x [0, 1]\n  LO = ramp(1, 0)\n  HI = ramp(0, 1)\n\
output y [0, 2]\n  A = triangle(0, 0, 2)\n  B = triangle(0, 2, 2)\n  defuzzify centroid(endpoint, 101)\n  \
aggregation max\n  no rule fired => 1\nrules (and: min, or: max, implication: min)\n  \
if x is LO then y is A\n  if x is HI then y is B\n";

#[test]
fn what_a_fis_cannot_say_is_an_export_error_naming_it() {
    let ok = export(FUZZ, FisReading::Matlab).expect("exports");
    assert!(ok.contains("MF1='LO':'linzmf',[0 1]"), "{ok}");
    let refused = [
        (
            FUZZ.replace("x is HI then", "x is very HI then"),
            "13: rule `#2`: hedge `very` has no MATLAB counterpart",
        ),
        (
            FUZZ.replace("(endpoint, 101)", "(midpoint, 100)"),
            "output `y`: `centroid(midpoint, 100)` is not how MATLAB integrates",
        ),
        (
            FUZZ.replace("=> 1", "=> hold"),
            "MATLAB gives the range's midpoint 1 when no rule fires",
        ),
        (
            FUZZ.replace("implication: min", "implication: einstein"),
            "implication `einstein` is not one of MATLAB's",
        ),
        (
            FUZZ.replace(
                "  if x is HI then y is B\n",
                "rules (and: product)\n  if x is HI then y is B\n",
            ),
            "use different operators",
        ),
        (
            FUZZ.replace("B = triangle(0, 2, 2)", "B = cosine(1, 2)"),
            "term `B` of `y`: `cosine` has no MATLAB membership type",
        ),
        (
            FUZZ.replace("x is LO then", "x is LO and x is HI then"),
            "12: rule `#1`: its condition names `x` twice",
        ),
    ];
    for (fuzz, expected) in refused {
        let e = export(&fuzz, FisReading::Matlab).expect_err(expected);
        assert!(e.contains(expected), "{e}\n{fuzz}");
    }
    // fuzzylite's reading has hedge codes and its own membership types.
    let fuzzylite = FUZZ
        .replace("x is HI then", "x is very HI then")
        .replace("B = triangle(0, 2, 2)", "B = cosine(1, 2)")
        .replace("(endpoint, 101)", "(midpoint, 1000)");
    let text = export(&fuzzylite, FisReading::Fuzzylite).expect("exports");
    assert!(
        text.contains("2.2, 2 (1) : 1") && text.contains("'cosinemf',[1 2]"),
        "{text}"
    );
}
