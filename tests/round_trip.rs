//! Every export imports back to an equal table: FLL and FCL, for every model
//! in the repository's fixture folders and shipped rulesets, and for random
//! engines generated here. Equal means the same outputs, to 1e-12 relative,
//! on a grid over the inputs walked in sequence on one state (so `hold` is
//! exercised too). An export may refuse what its language cannot say; it
//! must never write something that reads back differently.

use flexnav_engine::export::{to_fcl, to_fll, ExportOptions};
use flexnav_engine::{compile_file, Model, Scratch, Table};
use flexnav_grammar::ast::File;
use proptest::prelude::*;

mod common;

#[derive(Clone, Copy, Debug, PartialEq)]
enum Lang {
    Fuzz,
    Fll,
    Fcl,
}

fn parse(lang: Lang, text: &str) -> File {
    let parsed = match lang {
        Lang::Fuzz => flexnav_grammar::parse(text),
        Lang::Fll => flexnav_grammar::import_fll(text),
        Lang::Fcl => flexnav_grammar::import_fcl(text),
    };
    parsed.unwrap_or_else(|d| panic!("{}", flexnav_grammar::render(&d, "text", text)))
}

fn model(lang: Lang, text: &str) -> Option<Model> {
    flexnav_engine::check(&parse(lang, text)).model
}

fn table(lang: Lang, text: &str) -> Table {
    compile_file(&parse(lang, text))
        .unwrap_or_else(|d| panic!("{}\n{text}", flexnav_grammar::render(&d, "text", text)))
        .table
}

/// Outputs over a grid of every input: each range's ends, evenly spaced
/// points between them and a point past each end.
fn outputs(t: &Table) -> Vec<f64> {
    let sig = t.signature();
    let per = (200f64.powf(1.0 / sig.inputs.len() as f64))
        .floor()
        .max(5.0) as usize;
    let mut fractions = vec![-0.1];
    fractions.extend(flexnav_engine::even_fractions(per - 2));
    fractions.push(1.1);
    let mut scratch = Scratch::new(t);
    let mut inputs = vec![0.0; sig.inputs.len()];
    let mut out = vec![0.0; sig.outputs.len()];
    let mut all = Vec::new();
    for k in 0..fractions.len().pow(sig.inputs.len() as u32) {
        sig.grid_point(&fractions, k, &mut inputs);
        t.eval(&inputs, &mut out, &mut scratch).expect("eval");
        all.extend_from_slice(&out);
    }
    all
}

fn same(a: &[f64], b: &[f64]) -> Result<(), String> {
    if a.len() != b.len() {
        return Err(format!("{} outputs vs {}", a.len(), b.len()));
    }
    for (i, (x, y)) in a.iter().zip(b).enumerate() {
        let close =
            (x.is_nan() && y.is_nan()) || (x - y).abs() <= 1e-12 * x.abs().max(y.abs()).max(1.0);
        if !close {
            return Err(format!("value {i}: {x} vs {y}"));
        }
    }
    Ok(())
}

/// Exports `source` to FLL and FCL; each export that succeeds must read back
/// equal. Returns how many succeeded.
fn round_trip(lang: Lang, source: &str, what: &str) -> usize {
    let m = model(lang, source).unwrap_or_else(|| panic!("{what} does not check"));
    let original = outputs(&table(lang, source));
    let mut ok = 0;
    for (target, text) in [
        (Lang::Fll, to_fll(&m, ExportOptions::default())),
        (Lang::Fcl, to_fcl(&m, ExportOptions::default())),
    ] {
        let Ok(text) = text else { continue };
        let back = outputs(&table(target, &text));
        if let Err(e) = same(&original, &back) {
            panic!("{what} -> {target:?} reads back differently: {e}\n{text}");
        }
        ok += 1;
    }
    ok
}

#[test]
fn every_fixture_and_ruleset_exports_to_an_equal_table() {
    let paths = common::files_under(&["tests/fixtures", "rulesets"], &["fuzz", "fll", "fcl"]);
    let mut exported = 0;
    for p in &paths {
        let lang = match p.extension().and_then(|e| e.to_str()) {
            Some("fll") => Lang::Fll,
            Some("fcl") => Lang::Fcl,
            _ => Lang::Fuzz,
        };
        let text = std::fs::read_to_string(p).expect("read");
        exported += round_trip(lang, &text, &p.display().to_string());
    }
    assert!(paths.len() >= 10, "{paths:?}");
    // Most fixtures are expressible in both languages; exact integration
    // (Table II) is refused by FLL and hedges by FCL.
    assert!(
        exported >= paths.len(),
        "only {exported} exports of {} files",
        paths.len()
    );
}

#[test]
fn falling_ramps_export_to_fcl_in_ascending_order() {
    let src = "input a [0, 10]\n  DOWN = ramp(8, 2)\n  UP = ramp(2, 8)\n\noutput y [0, 1]\n  \
               LO = ramp(1, 0)\n  HI = ramp(0, 1)\n  defuzzify centroid(midpoint, 100)\n  aggregation max\n\n\
               rules\n  if a is DOWN then y is LO\n  if a is UP then y is HI\n";
    let fcl = to_fcl(
        &model(Lang::Fuzz, src).expect("checks"),
        ExportOptions::default(),
    )
    .expect("exports");
    assert!(fcl.contains("TERM DOWN := (2, 1) (8, 0);"), "{fcl}");
    assert!(fcl.contains("TERM LO := (0, 1) (1, 0);"), "{fcl}");
    assert!(fcl.contains("RESOLUTION := 100;"), "{fcl}");
    assert_eq!(round_trip(Lang::Fuzz, src, "ramps"), 2);
}

#[test]
fn fcl_keeps_fallbacks_and_clamps() {
    for fallback in ["nan", "hold", "hold else 0.25", "0.75"] {
        let src = format!(
            "input a [0, 1] clamp\n  ON = triangle(0.2, 0.5, 0.8)\n\noutput y [0, 1]\n  LO = triangle(0, 0, 1)\n  \
             defuzzify centroid(exact)\n  aggregation max\n  no rule fired => {fallback}\n  clamp\n\n\
             rules\n  if a is ON then y is LO\n"
        );
        assert_eq!(
            round_trip(Lang::Fuzz, &src, fallback),
            1,
            "{fallback}: FCL refused"
        );
    }
}

/// What `flexnav import` writes for every fixture: it checks as `.fuzz`,
/// and evaluates as the imported file does (fuzzylite's leniencies
/// included: keyword names, a term declared twice, an empty range, a term
/// peaking outside its range, an input with no terms).
#[test]
fn every_imported_fixture_writes_a_fuzz_that_checks_and_evaluates_alike() {
    let paths = common::files_under(&["tests/fixtures"], &["fll", "fcl"]);
    for p in &paths {
        let lang = if p.extension().is_some_and(|e| e == "fcl") {
            Lang::Fcl
        } else {
            Lang::Fll
        };
        let text = std::fs::read_to_string(p).expect("read");
        let mut file = parse(lang, &text);
        flexnav_grammar::sanitize_names(&mut file, "fixture");
        let fuzz = flexnav_grammar::format(&file, "");
        let written = flexnav_engine::compile_source(&fuzz).unwrap_or_else(|d| {
            panic!(
                "{}: import writes a .fuzz that fails check:\n{}",
                p.display(),
                flexnav_grammar::render(&d, "import.fuzz", &fuzz)
            )
        });
        let imported = outputs(&table(lang, &text));
        if let Err(e) = same(&imported, &outputs(&written.table)) {
            panic!(
                "{}: the .fuzz import writes evaluates differently: {e}\n{fuzz}",
                p.display()
            );
        }
    }
    let lenient = paths
        .iter()
        .filter(|p| p.display().to_string().contains("lenient-"))
        .count();
    assert_eq!(lenient, 5, "{paths:?}");
}

/// A keyword name read by a formula, as by a rule: fuzzylite's `input`
/// inside a `Function` term is escaped, its spans exact.
#[test]
fn a_keyword_name_in_an_fll_function_term_is_read() {
    let fll = "Engine: f\nInputVariable: input\n  range: 0 1\n  term: on Ramp 0 1\n\
               OutputVariable: y\n  range: 0 3\n  aggregation: none\n  \
               defuzzifier: WeightedAverage TakagiSugeno\n  default: nan\n  \
               term: f Function 2*input+1\n\
               RuleBlock: r\n  implication: none\n  rule: if input is on then y is f\n";
    let t = table(Lang::Fll, fll);
    let mut out = [0.0];
    t.eval(&[0.5], &mut out, &mut Scratch::new(&t))
        .expect("eval");
    assert!((out[0] - 2.0).abs() < 1e-12, "{out:?}");
    let typo = fll.replace("2*input+1", "2*inptu+1");
    let err = flexnav_engine::compile_file(&parse(Lang::Fll, &typo)).expect_err("unknown name");
    let rendered = flexnav_grammar::render(&err, "f.fll", &typo);
    assert!(rendered.contains("f.fll:10:"), "{rendered}");
    assert!(rendered.contains("inptu"), "{rendered}");
}

#[test]
fn imported_names_that_fuzz_cannot_spell_are_renamed() {
    let fll = "Engine: my engine\nInputVariable: in:1\n  range: 0 1\n  term: low:x Ramp 1 0\n  term: 2hi Ramp 0 1\n\
               InputVariable: in_1\n  range: 0 1\n  term: on Ramp 0 1\n\
               InputVariable: if\n  range: 0 1\n  term: on Ramp 0 1\n\
               OutputVariable: y\n  range: 0 1\n  aggregation: Maximum\n  defuzzifier: Centroid 100\n  default: nan\n\
               term: hi Triangle 0 1 1\n\
               RuleBlock: r\n  rule: if in_1 is on then y is hi\n";
    let mut file = parse(Lang::Fll, fll);
    let warnings = flexnav_grammar::sanitize_names(&mut file, "stem");
    let text = flexnav_grammar::format(&file, "");
    let rendered = flexnav_grammar::render(&warnings, "odd.fll", fll);
    for expected in [
        "odd.fll:1:9: warning: engine name `my engine` is not a .fuzz name; written as `my_engine`",
        "odd.fll:2:16: warning: variable `in:1` is not a .fuzz name; written as `in_1_2`",
        "term `low:x` of `in_1_2` is not a .fuzz name; written as `low_x`",
        "term `2hi` of `in_1_2` is not a .fuzz name; written as `_2hi`",
    ] {
        assert!(
            rendered.contains(expected),
            "missing {expected}:\n{rendered}"
        );
    }
    // A keyword is a name `.fuzz` can spell, as a raw identifier.
    assert!(!rendered.contains("`if`"), "{rendered}");
    assert!(text.contains("input r#if [0, 1]"), "{text}");
    let checked = flexnav_engine::check(&parse(Lang::Fuzz, &text));
    assert!(checked.model.is_some(), "{text}\n{:?}", checked.diagnostics);
}

#[test]
fn empty_engine_names_and_fcl_labels_are_renamed() {
    let mut file = parse(
        Lang::Fll,
        "Engine:\nInputVariable: a\n  range: 0 1\n  term: on Ramp 0 1\n",
    );
    flexnav_grammar::sanitize_names(&mut file, "tipper");
    assert!(flexnav_grammar::format(&file, "").starts_with("system tipper"));
    let fcl = "FUNCTION_BLOCK f\nVAR_INPUT a : REAL; END_VAR\nVAR_OUTPUT y : REAL; END_VAR\n\
               FUZZIFY a TERM on := (0, 0) (1, 1); END_FUZZIFY\n\
               DEFUZZIFY y TERM hi := (0, 0) (1, 1); METHOD : COG; END_DEFUZZIFY\n\
               RULEBLOCK r RULE -0 : IF a IS on THEN y IS hi; RULE 1.5 : IF a IS NOT on THEN y IS hi; END_RULEBLOCK\nEND_FUNCTION_BLOCK";
    let mut file = parse(Lang::Fcl, fcl);
    let warnings = flexnav_grammar::sanitize_names(&mut file, "f");
    let text = flexnav_grammar::format(&file, "");
    assert!(text.contains("R_0: if a is on"), "{text}");
    assert!(text.contains("R1_5: if a is not on"), "{text}");
    assert_eq!(warnings.len(), 2, "{warnings:?}");
    assert!(
        flexnav_engine::check(&parse(Lang::Fuzz, &text))
            .model
            .is_some(),
        "{text}"
    );
}

/// A random engine in `.fuzz`, built from the choices proptest draws.
fn engine(seed: &[u32]) -> String {
    let mut pick = common::random_engine::picker(seed);
    let shapes = [
        "triangle(0, 2, 5)",
        "trapezoid(1, 3, 5, 8)",
        "ramp(6, 2)",
        "ramp(3, 9)",
        "gaussian(5, 2)",
        "bell(6, 2, 2)",
        "sigmoid(5, 1.5)",
        "cosine(4, 6)",
        "discrete((0, 0), (4, 1), (10, 0.5))",
    ];
    let n_in = 1 + pick(2) as usize;
    let mut s = String::from("system random\n");
    for i in 0..n_in {
        s += &format!(
            "input i{i} [0, 10]{}\n",
            if pick(4) == 0 { " clamp" } else { "" }
        );
        for t in 0..3 {
            s += &format!("  T{t} = {}\n", shapes[pick(shapes.len() as u32) as usize]);
        }
    }
    let linear = pick(2) == 0;
    let out_terms: [&str; 3] = if linear {
        [
            "triangle(0, 0, 0.5)",
            "ramp(0.8, 0.2)",
            "trapezoid(0.4, 0.6, 1, 1)",
        ]
    } else {
        ["gaussian(0.2, 0.1)", "ramp(0.8, 0.2)", "sigmoid(0.7, 12)"]
    };
    let method = ["centroid", "bisector", "mean_of_maximum", "som", "lom"][pick(5) as usize];
    let scheme = match (linear, pick(3)) {
        (true, 0) => "exact".to_string(),
        (_, 1) => "midpoint, 1000".to_string(),
        _ => format!("midpoint, {}", 50 + pick(400)),
    };
    let fallback = ["0.5", "nan", "hold", "hold else 0.1"][pick(4) as usize];
    s += "output y [0, 1]\n";
    for (t, shape) in out_terms.iter().enumerate() {
        s += &format!("  O{t} = {shape}\n");
    }
    s += &format!("  defuzzify {method}({scheme})\n  no rule fired => {fallback}\n");
    if pick(3) == 0 {
        s += "  clamp\n";
    }
    let and = ["min", "product"][pick(2) as usize];
    let or = ["max", "probabilistic"][pick(2) as usize];
    let implication = ["min", "product"][pick(2) as usize];
    let aggregation = ["max", "sum", "bounded_sum"][pick(3) as usize];
    s += &format!(
        "rules (and: {and}, or: {or}, implication: {implication}, aggregation: {aggregation})\n"
    );
    for _ in 0..(2 + pick(4)) {
        let prop = |p: &mut dyn FnMut(u32) -> u32| {
            let not = if p(3) == 0 { "not " } else { "" };
            format!("i{} is {not}T{}", p(n_in as u32), p(3))
        };
        let mut cond = prop(&mut pick);
        for _ in 0..pick(3) {
            let op = if pick(2) == 0 { "and" } else { "or" };
            cond = format!("{cond} {op} {}", prop(&mut pick));
        }
        let weight = if pick(4) == 0 { " with 0.5" } else { "" };
        s += &format!("  if {cond} then y is O{}{weight}\n", pick(3));
    }
    s
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]
    #[test]
    fn random_engines_export_to_equal_tables(seed in prop::collection::vec(any::<u32>(), 8)) {
        let src = engine(&seed);
        let checked = flexnav_engine::check(&parse(Lang::Fuzz, &src));
        prop_assume!(checked.model.is_some());
        let exported = round_trip(Lang::Fuzz, &src, &src);
        // FLL refuses exact integration only; FCL writes all of these.
        prop_assert!(exported >= 1, "nothing exported:\n{src}");
    }
}

#[test]
fn fcl_keeps_unaggregated_weighted_outputs_and_labels_across_blocks() {
    // Two rules conclude `MID`: counted apart (no aggregation) their weights
    // add up in the average; merged by MAX they would not. Two blocks would
    // both number their rules from 1, which are duplicate labels.
    let src = "input a [0, 1]\n  LO = ramp(1, 0)\n  HI = ramp(0, 1)\n\noutput y [0, 10]\n  \
               LOW = constant(1)\n  MID = constant(5)\n  defuzzify weighted_average\n  no rule fired => nan\n\n\
               rules first\n  if a is LO then y is MID\n  if a is HI then y is LOW\n\
               rules second\n  if a is not HI then y is MID\n";
    let fcl = to_fcl(
        &model(Lang::Fuzz, src).expect("checks"),
        ExportOptions::default(),
    )
    .expect("exports");
    assert!(fcl.contains("ACCU : NONE;"), "{fcl}");
    assert!(fcl.contains("RULE 3 :"), "{fcl}");
    assert_eq!(round_trip(Lang::Fuzz, src, "weighted"), 2);
}

#[test]
fn fcl_refuses_an_implication_its_act_cannot_say() {
    // ACT is MIN or PROD; `ACT : BDIF` was written and then refused on import.
    let src = "input a [0, 1]\n  ON = ramp(0, 1)\n\noutput y [0, 1]\n  HI = ramp(0, 1)\n  \
               defuzzify centroid(midpoint, 100)\n  aggregation max\n\n\
               rules (implication: bounded_difference)\n  if a is ON then y is HI\n";
    let err = to_fcl(
        &model(Lang::Fuzz, src).expect("checks"),
        ExportOptions::default(),
    )
    .expect_err("FCL has no bounded_difference ACT");
    assert!(
        err.message.contains("`bounded_difference` implication"),
        "{err}"
    );
    // FLL says it, and reads back equal.
    assert_eq!(
        round_trip(Lang::Fuzz, src, "bounded_difference implication"),
        1
    );
}

/// An infinite shoulder was written as `inf` (`TRAPE -inf -inf 2 5`),
/// which FCL has no word for and the FCL reader refused. It is written as
/// the ramp it equals, a point pair, and reads back equal, at the
/// infinities and NaN too.
#[test]
fn infinite_shoulders_export_to_fcl_as_the_ramps_they_equal() {
    let inputs = [
        "trapezoid(-inf, -inf, 2, 5)",
        "trapezoid(-inf, 1, 3, 4)",
        "triangle(-inf, 3, 6)",
        "triangle(4, 7, inf)",
        "trapezoid(5, 8, inf, inf)",
        "trapezoid(6, 7, 9, inf)",
    ];
    let mut src = String::from("input a [0, 10]\n");
    for (i, shape) in inputs.iter().enumerate() {
        src += &format!("  T{i} = {shape}\n");
    }
    src += "\noutput y [0, 1]\n  LO = trapezoid(-inf, -inf, 0.2, 0.6)\n  \
            HI = triangle(0.4, 0.9, inf)\n  defuzzify centroid(SCHEME)\n  aggregation max\n\nrules\n";
    for i in 0..inputs.len() {
        src += &format!("  if a is T{i} then y is {}\n", ["LO", "HI"][i % 2]);
    }
    for (scheme, exports) in [("exact", 1), ("midpoint, 100", 2)] {
        let src = src.replace("SCHEME", scheme);
        let fcl = to_fcl(
            &model(Lang::Fuzz, &src).expect("checks"),
            ExportOptions::default(),
        )
        .expect("exports");
        assert!(!fcl.contains("inf"), "{fcl}");
        assert_eq!(round_trip(Lang::Fuzz, &src, scheme), exports, "{scheme}");
        let at = |t: &Table| {
            let mut scratch = Scratch::new(t);
            [f64::NEG_INFINITY, f64::INFINITY, f64::NAN].map(|x| {
                let mut out = [0.0];
                t.eval(&[x], &mut out, &mut scratch).expect("eval");
                out[0]
            })
        };
        let (original, back) = (table(Lang::Fuzz, &src), table(Lang::Fcl, &fcl));
        same(&at(&original), &at(&back)).unwrap_or_else(|e| panic!("{scheme}: {e}\n{fcl}"));
    }
}

/// A corner at infinity a point list cannot say (a shoulder on both sides,
/// or beside a vertical edge) is refused by name, not written as `inf`.
#[test]
fn fcl_refuses_an_infinite_corner_no_point_list_can_say() {
    for shape in [
        "trapezoid(-inf, 2, 5, inf)",
        "trapezoid(-inf, -inf, 5, 5)",
        "trapezoid(2, 2, inf, inf)",
    ] {
        let src = format!(
            "input a [0, 10]\n  ODD = {shape}\n\noutput y [0, 1]\n  HI = ramp(0, 1)\n  \
             defuzzify centroid(midpoint, 100)\n  aggregation max\n\nrules\n  if a is ODD then y is HI\n"
        );
        let err = to_fcl(
            &model(Lang::Fuzz, &src).expect("checks"),
            ExportOptions::default(),
        )
        .expect_err("no spelling");
        let want = format!("term `ODD` of `a` is `{shape}`: FCL has no word for infinity");
        assert!(err.message.contains(&want), "{shape}: {err}");
    }
}
