//! The `flexnav` binary on generated files nested 10^5 deep in every format:
//! exit 1 with the nesting limit in the message, never an abort (exit 134);
//! and on files 10^5 terms long but flat: accepted.

use flexnav_grammar::MAX_NESTING;
use std::path::Path;
use std::process::{Command, Output};

const DEEP: usize = 100_000;

fn flexnav(args: &[&str], dir: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_flexnav"))
        .args(args)
        .current_dir(dir)
        .output()
        .expect("run flexnav")
}

fn fuzz(formula: &str, condition: &str) -> String {
    format!(
        "input a [0, 1]\n  LOW = triangle(0, 0, 1)\n  F = function({formula})\n\
         output y [0, 1]\n  S = triangle(0, 0, 1)\n  B = triangle(0, 1, 1)\n\
         defuzzify centroid(midpoint, 100)\n  aggregation max\n\
         rules\n  if {condition} then y is S\n  if a is F then y is B\n"
    )
}

fn fll(formula: &str, condition: &str) -> String {
    format!(
        "Engine: e\nInputVariable: a\n  range: 0 1\n  term: LOW Triangle 0 0 1\n  term: F Function {formula}\n\
         OutputVariable: y\n  range: 0 1\n  aggregation: Maximum\n  defuzzifier: Centroid 100\n  default: nan\n\
         term: S Triangle 0 0 1\nRuleBlock: b\n  conjunction: Minimum\n  implication: Minimum\n\
         rule: if {condition} then y is S\n"
    )
}

fn fcl(condition: &str) -> String {
    format!(
        "FUNCTION_BLOCK f\nVAR_INPUT a : REAL; END_VAR\nVAR_OUTPUT y : REAL; END_VAR\n\
         FUZZIFY a TERM low := (0, 1) (1, 0); END_FUZZIFY\n\
         DEFUZZIFY y TERM s := (0, 1) (1, 0); END_DEFUZZIFY\n\
         RULEBLOCK r\nAND : MIN;\nACT : MIN;\nRULE 1 : IF {condition} THEN y IS s;\nEND_RULEBLOCK\nEND_FUNCTION_BLOCK\n"
    )
}

fn assert_refused(out: &Output, what: &str) {
    let stderr = String::from_utf8_lossy(&out.stderr);
    let head = &stderr[..stderr.len().min(400)];
    assert_eq!(out.status.code(), Some(1), "{what}: {head}");
    assert!(
        stderr.contains(&format!("the nesting limit is {MAX_NESTING}")),
        "{what}: {head}"
    );
}

fn deep_files() -> Vec<(&'static str, String)> {
    let parens = |inner: &str| format!("{}{inner}{}", "(".repeat(DEEP), ")".repeat(DEEP));
    let powers = vec!["x"; DEEP].join("^");
    vec![
        ("rule.fuzz", fuzz("x", &parens("a is LOW"))),
        ("parens.fuzz", fuzz(&parens("x"), "a is LOW")),
        (
            "calls.fuzz",
            fuzz(
                &format!("{}x{}", "sin(".repeat(DEEP), ")".repeat(DEEP)),
                "a is LOW",
            ),
        ),
        ("powers.fuzz", fuzz(&powers, "a is LOW")),
        (
            "minus.fuzz",
            fuzz(&format!("{}x", "-".repeat(DEEP)), "a is LOW"),
        ),
        ("function.fll", fll(&parens("x"), "a is LOW")),
        ("powers.fll", fll(&powers, "a is LOW")),
        ("rule.fll", fll("x", &parens("a is LOW"))),
        ("rule.fcl", fcl(&parens("a IS low"))),
    ]
}

#[test]
fn deep_files_are_refused_with_the_limit_by_every_command() {
    let dir = tempfile::tempdir().expect("tempdir");
    for (name, text) in deep_files() {
        std::fs::write(dir.path().join(name), text).expect("write");
        let commands: Vec<Vec<&str>> = if name.ends_with(".fuzz") {
            vec![
                vec!["check", name],
                vec!["eval", name, "--set", "a=0.5"],
                vec!["fmt", name],
            ]
        } else {
            vec![vec!["import", name], vec!["check", name]]
        };
        for args in commands {
            let out = flexnav(&args, dir.path());
            assert_refused(&out, &args.join(" "));
        }
    }
}

#[test]
fn long_flat_files_are_accepted() {
    const LONG: usize = 100_000;
    let dir = tempfile::tempdir().expect("tempdir");
    let sum = vec!["x"; LONG].join(" + ");
    let or = vec!["a is LOW"; LONG].join(" or ");
    let files = [
        ("long.fuzz", fuzz(&sum, &or)),
        ("long.fll", fll(&sum, &or)),
        ("long.fcl", fcl(&vec!["a IS low"; LONG].join(" OR "))),
    ];
    for (name, text) in files {
        std::fs::write(dir.path().join(name), text).expect("write");
        let command = if name.ends_with(".fuzz") {
            "fmt"
        } else {
            "import"
        };
        for args in [vec!["check", name], vec![command, name]] {
            let out = flexnav(&args, dir.path());
            let stderr = String::from_utf8_lossy(&out.stderr);
            assert_eq!(
                out.status.code(),
                Some(0),
                "{}: {}",
                args.join(" "),
                &stderr[..stderr.len().min(400)]
            );
        }
    }
}
