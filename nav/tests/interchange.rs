//! FLL and FCL interchange: the project's own fixtures against the tables
//! pyfuzzylite computed for them (tools/fixtures/run.sh), round trips that
//! must evaluate identically, and import errors that name line and column.

use flexnav_engine::export::{to_fcl, to_fll, ExportOptions};
use flexnav_engine::load::{parse, Format};
use flexnav_engine::{compile_file, Model, Scratch, Table};
use flexnav_nav::conformance::check_model;
use std::path::{Path, PathBuf};

fn fixtures() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../tests/fixtures")
}

fn models(dir: &str, ext: &str) -> Vec<PathBuf> {
    let mut out: Vec<PathBuf> = std::fs::read_dir(fixtures().join(dir))
        .expect("fixture dir")
        .map(|e| e.expect("entry").path())
        .filter(|p| {
            p.extension().is_some_and(|e| e == ext) && !p.to_string_lossy().ends_with(".twin.fll")
        })
        .collect();
    out.sort();
    out
}

fn table_of(format: Format, text: &str) -> Table {
    let file = parse(format, text).unwrap_or_else(|d| panic!("does not parse: {d:?}\n{text}"));
    compile_file(&file)
        .unwrap_or_else(|d| panic!("does not compile: {d:?}\n{text}"))
        .table
}

fn model_of(format: Format, text: &str) -> Model {
    let file = parse(format, text).expect("parses");
    flexnav_engine::check(&file).model.expect("checks")
}

/// Outputs on a grid over every input, rows in sequence on one state.
fn evaluate(t: &Table) -> Vec<u64> {
    let sig = t.signature();
    let per = (300f64.powf(1.0 / sig.inputs.len() as f64))
        .floor()
        .max(2.0) as usize;
    let fractions = flexnav_engine::even_fractions(per);
    let mut scratch = Scratch::new(t);
    let mut inputs = vec![0.0; sig.inputs.len()];
    let mut outputs = vec![0.0; sig.outputs.len()];
    let mut bits = Vec::new();
    for k in 0..per.pow(sig.inputs.len() as u32) {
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

#[test]
fn fixtures_match_pyfuzzylite() {
    let all: Vec<PathBuf> = models("fll", "fll")
        .into_iter()
        .chain(models("fcl", "fcl"))
        .collect();
    assert!(all.len() >= 5);
    for model in all {
        let r = check_model(&model).unwrap_or_else(|e| panic!("{}: {e}", model.display()));
        assert_eq!(
            r.matched,
            r.rows,
            "{}: {:?}",
            model.display(),
            r.first_mismatch
        );
        assert!(r.rows >= 100);
    }
}

#[test]
fn fll_to_fuzz_to_fll_evaluates_identically() {
    for path in models("fll", "fll") {
        let fll = std::fs::read_to_string(&path).expect("read");
        let original = table_of(Format::Fll, &fll);
        // As `flexnav import` writes it: names `.fuzz` cannot take renamed.
        let mut file = parse(Format::Fll, &fll).expect("parses");
        flexnav_grammar::sanitize_names(&mut file, "fixture");
        let fuzz = flexnav_grammar::format(&file, "");
        let via_fuzz = table_of(Format::Fuzz, &fuzz);
        assert_eq!(
            evaluate(&via_fuzz),
            evaluate(&original),
            "{}: .fuzz differs\n{fuzz}",
            path.display()
        );
        let back =
            to_fll(&model_of(Format::Fuzz, &fuzz), ExportOptions::default()).expect("exports");
        assert_eq!(
            evaluate(&table_of(Format::Fll, &back)),
            evaluate(&original),
            "{}: FLL differs\n{back}",
            path.display()
        );
    }
}

#[test]
fn fuzz_to_fll_to_fuzz_evaluates_identically() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    for name in [
        "rulesets/examples/tipper.fuzz",
        "rulesets/examples/sugeno_tipper.fuzz",
    ] {
        let fuzz = std::fs::read_to_string(root.join(name)).expect("read");
        let original = table_of(Format::Fuzz, &fuzz);
        let fll =
            to_fll(&model_of(Format::Fuzz, &fuzz), ExportOptions::default()).expect("exports");
        let again = flexnav_grammar::format(&parse(Format::Fll, &fll).expect("parses"), "");
        assert_eq!(
            evaluate(&table_of(Format::Fuzz, &again)),
            evaluate(&original),
            "{name}\n{fll}"
        );
    }
}

#[test]
fn exact_integration_needs_an_explicit_resolution_for_fll() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let fuzz = std::fs::read_to_string(root.join("rulesets/flexnav.fuzz")).expect("read");
    let model = model_of(Format::Fuzz, &fuzz);
    let err = to_fll(&model, ExportOptions::default()).expect_err("exact cannot be FLL");
    assert!(
        err.message.contains("phi_tau") && err.message.contains("--resolution"),
        "{err}"
    );
    let fll = to_fll(
        &model,
        ExportOptions {
            resolution: Some(20000),
        },
    )
    .expect("exports");
    assert!(fll.contains("defuzzifier: Centroid 20000"));
    // Fine midpoint sampling approximates the exact centroid.
    let (exact, sampled) = (table_of(Format::Fuzz, &fuzz), table_of(Format::Fll, &fll));
    let mut s1 = Scratch::new(&exact);
    let mut s2 = Scratch::new(&sampled);
    for omega in [0.0, 1.0, 3.0, 6.0, 12.0] {
        let inputs = [omega, 0.02, 0.06, 0.1];
        let (mut a, mut b) = ([0.0; 2], [0.0; 2]);
        exact.eval(&inputs, &mut a, &mut s1).expect("eval");
        sampled.eval(&inputs, &mut b, &mut s2).expect("eval");
        for k in 0..2 {
            assert!((a[k] - b[k]).abs() < 1e-8, "{a:?} {b:?}");
        }
    }
}

#[test]
fn fcl_round_trip_evaluates_identically() {
    for path in models("fcl", "fcl") {
        let fcl = std::fs::read_to_string(&path).expect("read");
        let original = table_of(Format::Fcl, &fcl);
        let back = to_fcl(&model_of(Format::Fcl, &fcl), ExportOptions::default()).expect("exports");
        assert_eq!(
            evaluate(&table_of(Format::Fcl, &back)),
            evaluate(&original),
            "{}\n{back}",
            path.display()
        );
    }
}

#[test]
fn fcl_dialect_features() {
    let fcl = "FUNCTION_BLOCK t (* block comment *)\nvar_input a : REAL; b : REAL; END_VAR\nVAR_OUTPUT y : REAL; END_VAR\n\
               FUZZIFY a TERM lo := (0, 1) (1, 0); TERM hi := (0, 0) (1, 1); END_FUZZIFY\n\
               FUZZIFY b TERM lo := TRAPE 0 0 0.2 0.8; TERM hi := GAUSS 1 0.3; END_FUZZIFY\n\
               DEFUZZIFY y TERM s := 1; TERM l := 5; METHOD : COGS; DEFAULT := NC; END_DEFUZZIFY\n\
               // line comment\n/* another */\n\
               RULEBLOCK r AND : PROD; OR : MAX;\n\
               RULE 1 : IF a IS lo OR b IS lo AND a IS NOT hi THEN y IS s;\n\
               RULE 2 : if a is hi then y is l, y is s with 0.5;\nEND_RULEBLOCK END_FUNCTION_BLOCK";
    let file = parse(Format::Fcl, fcl).expect("parses");
    let text = flexnav_grammar::format(&file, "");
    // AND and OR share one level, left to right: (lo or lo) and not hi.
    assert!(
        text.contains("if (a is lo or b is lo) and a is not hi then y is s"),
        "{text}"
    );
    assert!(text.contains("then y is l and y is s with 0.5"), "{text}");
    assert!(text.contains("no rule fired => hold"), "{text}");
    assert!(text.contains("defuzzify weighted_average"), "{text}");
    let t = table_of(Format::Fcl, fcl);
    let mut out = [0.0];
    t.eval(&[0.25, 0.1], &mut out, &mut Scratch::new(&t))
        .expect("eval");
    let (lo_a, lo_b, hi_a) = (0.75, 1.0, 0.25);
    let r1 = f64::max(lo_a, lo_b) * (1.0 - hi_a);
    let r2 = 0.5 * hi_a;
    // Without ACCU the standard's MAX combines the two conclusions on `s`.
    let s = f64::max(r1, r2);
    let expected = (s * 1.0 + r2 * 5.0) / (s + r2);
    assert!(
        (out[0] - expected).abs() < 1e-12,
        "{} vs {expected}",
        out[0]
    );
}

/// A disabled rule block is kept in the text and never runs.
#[test]
fn disabled_rule_blocks_do_not_run() {
    let fll = "Engine: e\nInputVariable: a\n  range: 0 1\n  term: on Ramp 0 1\nOutputVariable: y\n  range: 0 1\n  aggregation: Maximum\n  defuzzifier: WeightedAverage TakagiSugeno\n  default: -1\n  term: one Constant 1\n  term: two Constant 2\n\
               RuleBlock: live\n  rule: if a is on then y is one\nRuleBlock: off\n  enabled: false\n  rule: if a is on then y is two\n";
    let file = parse(Format::Fll, fll).expect("parses");
    let text = flexnav_grammar::format(&file, "");
    assert!(text.contains("rules off (enabled: false)"), "{text}");
    let t = table_of(Format::Fuzz, &text);
    let mut out = [0.0];
    t.eval(&[0.5], &mut out, &mut Scratch::new(&t))
        .expect("eval");
    assert_eq!(out[0], 1.0);
}

/// A `term:` line without a type was refused on the line after it, as
/// "unknown FLL term type ``" (found by the bad-input campaign, F11).
#[test]
fn a_term_without_a_type_is_refused_at_its_own_name() {
    for (line, want) in [
        ("  term: low", "bad.fll:4:9: error: term `low` has no type"),
        (
            "  term:",
            "bad.fll:4:3: error: a term needs a name and a type",
        ),
    ] {
        let fll =
            format!("Engine: e\nInputVariable: a\n  range: 0 1\n{line}\n  term: high Ramp 0 1\n");
        let d = parse(Format::Fll, &fll).expect_err("an untyped term");
        let rendered = flexnav_grammar::render(&d, "bad.fll", &fll);
        assert!(rendered.starts_with(want), "{rendered}");
        assert!(!rendered.contains("``"), "{rendered}");
    }
}

/// fuzzylite splits a term line at any whitespace; the importer split it
/// at single spaces, so two spaces (or a tab) before the type made the
/// type the empty word between them: "term `LOW` has no type".
#[test]
fn a_term_line_may_space_its_words_as_it_likes() {
    let fll = |sep: &str| {
        format!("Engine: e\nInputVariable: a\n  range: 0 2\n  term: LOW{sep}Triangle 0  1\t2\n")
    };
    let single = parse(Format::Fll, &fll(" ")).expect("one space");
    for sep in ["  ", "\t", " \t  "] {
        let spaced = parse(Format::Fll, &fll(sep)).unwrap_or_else(|d| panic!("{sep:?}: {d:?}"));
        assert_eq!(spaced, single, "{sep:?}");
    }
    let typo = "Engine: e\nInputVariable: a\n  range: 0 1\n  term: x  Trianglee 0 0.5 1\n";
    let d = parse(Format::Fll, typo).expect_err("bad term type");
    let rendered = flexnav_grammar::render(&d, "bad.fll", typo);
    assert!(
        rendered.starts_with("bad.fll:4:12: error: unknown FLL term type `Trianglee`"),
        "{rendered}"
    );
}

#[test]
fn import_errors_name_line_and_column() {
    let fll = "Engine: e\nInputVariable: a\n  range: 0 1\n  term: x Trianglee 0 0.5 1\n";
    let d = parse(Format::Fll, fll).expect_err("bad term type");
    let rendered = flexnav_grammar::render(&d, "bad.fll", fll);
    assert!(
        rendered.starts_with("bad.fll:4:11: error: unknown FLL term type `Trianglee`"),
        "{rendered}"
    );
    // A disabled input is read (tests/fixtures/fll/disabled-variables); a
    // condition on a disabled output is refused at the condition.
    let disabled = "Engine: e\nOutputVariable: y\n  enabled: false\n  range: 0 1\n  term: t Ramp 0 1\nRuleBlock: r\n  rule: if y is t then y is t\n";
    let d = parse(Format::Fll, disabled).expect_err("condition on a disabled output");
    let rendered = flexnav_grammar::render(&d, "d.fll", disabled);
    assert!(
        rendered
            .contains("d.fll:7:12: error: a condition on the disabled output `y` is not supported"),
        "{rendered}"
    );
    // pyfuzzylite's own formula syntax is refused by name at its column.
    let formula = "Engine: e\nInputVariable: a\n  range: 0 1\n  term: f Function 1 - ~x\n";
    let d = parse(Format::Fll, formula).expect_err("pyfuzzylite formula syntax");
    let rendered = flexnav_grammar::render(&d, "f.fll", formula);
    assert!(
        rendered.starts_with(
            "f.fll:4:24: error: pyfuzzylite's formula syntax `~` (negation) is not supported"
        ),
        "{rendered}"
    );
    let fcl = "FUNCTION_BLOCK f\nVAR_INPUT a : REAL; END_VAR\nFUZZIFY a\n  TERM t := SQUIGGLE 1 2;\nEND_FUZZIFY\nEND_FUNCTION_BLOCK\n";
    let d = parse(Format::Fcl, fcl).expect_err("unknown shape");
    assert!(flexnav_grammar::render(&d, "f.fcl", fcl)
        .starts_with("f.fcl:4:13: error: unknown membership function `SQUIGGLE`"));
    // Semantic errors of an imported file point into the imported text too.
    let fll = "Engine: e\nInputVariable: a\n  range: 0 1\n  term: lo Ramp 1 0\nOutputVariable: y\n  range: 0 1\n  aggregation: Maximum\n  defuzzifier: Centroid 100\n  term: t Triangle 0 0.5 1\nRuleBlock: r\n  rule: if a is low then y is t\n";
    let file = parse(Format::Fll, fll).expect("parses");
    let d = compile_file(&file).expect_err("unknown term");
    assert!(flexnav_grammar::render(&d, "s.fll", fll)
        .contains("s.fll:11:17: error: unknown term `low` for input `a`"));
}
