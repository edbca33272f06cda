//! Nesting is bounded in every reader: input nested 10^5 deep is one error
//! that states the limit, at the opening that crosses it; input 10^5 terms
//! long but flat is read. These run on `cargo test`'s 2 MiB threads, so an
//! unbounded recursion anywhere would abort the test binary.

use flexnav_grammar::ast::{Expr, File, Formula, Item};
use flexnav_grammar::{format, import_fcl, import_fll, parse, Diagnostic, LineIndex, MAX_NESTING};

const DEEP: usize = 100_000;
const LONG: usize = 100_000;

fn fuzz_with_formula(formula: &str) -> String {
    format!("input a [0, 1]\n  T = function({formula})\n")
}

fn fuzz_with_condition(condition: &str) -> String {
    format!(
        "input a [0, 1]\n  LOW = triangle(0, 0, 1)\noutput y [0, 1]\n  S = triangle(0, 0, 1)\nrules\n  if {condition} then y is S\n"
    )
}

/// The one error, which must name the limit, and its (line, column).
fn single_error(source: &str, errors: &[Diagnostic]) -> (usize, usize) {
    assert_eq!(errors.len(), 1, "{errors:?}");
    let e = &errors[0];
    assert!(
        e.message.contains(&format!("limit is {MAX_NESTING}")),
        "{}",
        e.message
    );
    LineIndex::new(source).line_col(source, e.span.start)
}

/// Asserts that `errors` is the one nesting error and that it points at the
/// `n`-th `opening` on line `line` (1-based) of `source`.
fn refused_at(source: &str, errors: &[Diagnostic], line: usize, opening: char, n: usize) {
    let text = source.lines().nth(line - 1).expect("line");
    let column = text
        .char_indices()
        .filter(|(_, c)| *c == opening)
        .nth(n - 1)
        .map(|(i, _)| text[..i].chars().count() + 1)
        .expect("occurrence");
    assert_eq!(
        single_error(source, errors),
        (line, column),
        "{}",
        &text[..text.len().min(40)]
    );
}

fn formula_of(file: &File) -> &Formula {
    match &file.items[0] {
        Item::Variable(v) => v.terms[0].formula.as_ref().expect("formula"),
        Item::Rules(_) => panic!("expected a variable"),
    }
}

fn first_antecedent(file: &File) -> Option<&Expr> {
    file.blocks().next().map(|b| &b.rules[0].antecedent)
}

#[test]
fn deep_fuzz_conditions_are_refused_at_the_crossing_parenthesis() {
    let source = fuzz_with_condition(&format!("{}a is LOW{}", "(".repeat(DEEP), ")".repeat(DEEP)));
    let errors = parse(&source).expect_err("too deep");
    refused_at(&source, &errors, 6, '(', MAX_NESTING + 1);
}

#[test]
fn a_raw_identifier_does_not_hide_the_rest_of_its_line_from_the_nesting_limit() {
    // The `#` of `r#x` is no comment: the parentheses after it still count.
    let source = fuzz_with_formula(&format!("r#x + {}x{}", "(".repeat(DEEP), ")".repeat(DEEP)));
    let errors = parse(&source).expect_err("too deep");
    refused_at(&source, &errors, 2, '(', MAX_NESTING + 1);
    let source = fuzz_with_condition(&format!(
        "r#a is LOW and {}a is LOW{}",
        "(".repeat(DEEP),
        ")".repeat(DEEP)
    ));
    let errors = parse(&source).expect_err("too deep");
    refused_at(&source, &errors, 6, '(', MAX_NESTING + 1);
}

#[test]
fn a_raw_identifier_is_no_comment_to_the_formatter() {
    let source = "input a [0, 1]\n  T = function(-r#bs - r#is)  # a comment\n";
    let file = parse(source).expect("parses");
    let formatted = format(&file, source);
    assert_eq!(
        format(&parse(&formatted).expect("reparses"), &formatted),
        formatted
    );
    // `bs` needs no `r#`; `is` is a keyword and keeps it; the comment stays.
    assert!(
        formatted.contains("function(-bs - r#is)  # a comment\n"),
        "{formatted}"
    );
}

#[test]
fn alternating_fuzz_connectives_are_refused() {
    let source = fuzz_with_condition(&format!(
        "{}a is LOW{}",
        "(a is LOW and (a is LOW or ".repeat(DEEP / 2),
        "))".repeat(DEEP / 2)
    ));
    let errors = parse(&source).expect_err("too deep");
    single_error(&source, &errors);
}

#[test]
fn deep_fuzz_formulas_are_refused_at_the_crossing_opening() {
    // `function(` is the first level, so the formula's own openings cross at MAX_NESTING.
    let cases = [
        (
            format!("{}x{}", "(".repeat(DEEP), ")".repeat(DEEP)),
            '(',
            MAX_NESTING + 1,
        ),
        (
            format!("{}x{}", "sin(".repeat(DEEP), ")".repeat(DEEP)),
            '(',
            MAX_NESTING + 1,
        ),
        (vec!["x"; DEEP].join("^"), '^', MAX_NESTING),
        (format!("{}x", "-".repeat(DEEP)), '-', MAX_NESTING),
        (
            format!("{}x", "-(".repeat(DEEP / 2)) + &")".repeat(DEEP / 2),
            '(',
            MAX_NESTING / 2 + 1,
        ),
    ];
    for (formula, opening, nth) in cases {
        let source = fuzz_with_formula(&formula);
        let errors = parse(&source).expect_err("too deep");
        refused_at(&source, &errors, 2, opening, nth);
    }
}

#[test]
fn the_limit_itself_is_accepted() {
    // One level is `function(`; the formula may open the rest.
    let inner = MAX_NESTING - 1;
    let ok = fuzz_with_formula(&format!("{}x{}", "(".repeat(inner), ")".repeat(inner)));
    parse(&ok).expect("at the limit");
    let over = fuzz_with_formula(&format!(
        "{}x{}",
        "(".repeat(inner + 1),
        ")".repeat(inner + 1)
    ));
    parse(&over).expect_err("one past the limit");
    let ok = fuzz_with_condition(&format!(
        "{}a is LOW{}",
        "(".repeat(MAX_NESTING),
        ")".repeat(MAX_NESTING)
    ));
    parse(&ok).expect("at the limit");
}

#[test]
fn long_flat_fuzz_runs_are_read_and_format_back() {
    let sum = fuzz_with_formula(&vec!["x"; LONG].join(" + "));
    let product = fuzz_with_formula(&vec!["x"; LONG].join(" * "));
    let or = fuzz_with_condition(&vec!["a is LOW"; LONG].join(" or "));
    let and = fuzz_with_condition(&vec!["a is LOW"; LONG].join(" and "));
    for source in [sum, product, or, and] {
        let file = parse(&source).expect("flat runs are not nesting");
        let again = parse(&format(&file, &source)).expect("formatted text parses");
        assert_eq!(again, file);
    }
    let file = parse(&fuzz_with_formula(&vec!["x"; LONG].join(" - "))).expect("parses");
    match formula_of(&file) {
        Formula::Chain(_, rest, _) => assert_eq!(rest.len(), LONG - 1),
        other => panic!("expected one chain, got {:?}", other.span()),
    }
}

#[test]
fn a_parenthesised_run_of_the_same_level_formats_back_to_the_same_tree() {
    let source = fuzz_with_formula("(x - 1) - (x - 2) * 3 / (4 * x) ^ 2");
    let file = parse(&source).expect("parses");
    let printed = format(&file, &source);
    assert!(
        printed.contains("x - 1 - (x - 2) * 3 / (4 * x) ^ 2"),
        "{printed}"
    );
    assert_eq!(parse(&printed).expect("parses"), file);
}

fn fll(term: &str, rule: &str) -> String {
    format!(
        "Engine: e\nInputVariable: a\n  range: 0 1\n  term: LOW Triangle 0 0 1\n  term: F {term}\n\
         OutputVariable: y\n  range: 0 1\n  term: S Triangle 0 0 1\nRuleBlock: b\n  rule: {rule}\n"
    )
}

#[test]
fn deep_fll_functions_and_rules_are_refused() {
    let deep_function = fll(
        &format!("Function {}x{}", "(".repeat(DEEP), ")".repeat(DEEP)),
        "if a is LOW then y is S",
    );
    let errors = import_fll(&deep_function).expect_err("too deep");
    refused_at(&deep_function, &errors, 5, '(', MAX_NESTING + 1);
    let deep_rule = fll(
        "Triangle 0 1 1",
        &format!(
            "if {}a is LOW{} then y is S",
            "(".repeat(DEEP),
            ")".repeat(DEEP)
        ),
    );
    let errors = import_fll(&deep_rule).expect_err("too deep");
    refused_at(&deep_rule, &errors, 10, '(', MAX_NESTING + 1);
    let powers = fll(
        &format!("Function {}", vec!["x"; DEEP].join("^")),
        "if a is LOW then y is S",
    );
    single_error(&powers, &import_fll(&powers).expect_err("too deep"));
}

#[test]
fn long_fll_functions_and_rules_are_read() {
    let long = fll(
        &format!("Function {}", vec!["x"; LONG].join(" + ")),
        &format!("if {} then y is S", vec!["a is LOW"; LONG].join(" or ")),
    );
    let file = import_fll(&long).expect("flat runs are not nesting");
    match first_antecedent(&file) {
        Some(Expr::Or(ops)) => assert_eq!(ops.len(), LONG),
        other => panic!("expected one `or`, got {:?}", other.map(|_| ())),
    }
}

fn fcl(condition: &str) -> String {
    format!(
        "FUNCTION_BLOCK f\nVAR_INPUT a : REAL; END_VAR\nVAR_OUTPUT y : REAL; END_VAR\n\
         FUZZIFY a TERM low := (0, 1) (1, 0); END_FUZZIFY\n\
         DEFUZZIFY y TERM s := (0, 1) (1, 0); END_DEFUZZIFY\n\
         RULEBLOCK r\nRULE 1 : IF {condition} THEN y IS s;\nEND_RULEBLOCK\nEND_FUNCTION_BLOCK\n"
    )
}

#[test]
fn deep_fcl_rules_are_refused() {
    let parens = fcl(&format!("{}a IS low{}", "(".repeat(DEEP), ")".repeat(DEEP)));
    let errors = import_fcl(&parens).expect_err("too deep");
    refused_at(&parens, &errors, 7, '(', MAX_NESTING + 1);
    // Left to right, `a OR a AND a OR a AND ...` nests one level per `AND` after an `OR`.
    let alternating: Vec<&str> = (0..LONG)
        .map(|i| {
            if i % 2 == 0 {
                "a IS low OR"
            } else {
                "a IS low AND"
            }
        })
        .collect();
    let alternating = fcl(&format!("{} a IS low", alternating.join(" ")));
    single_error(
        &alternating,
        &import_fcl(&alternating).expect_err("too deep"),
    );
}

#[test]
fn long_fcl_runs_are_one_wide_node() {
    let and = fcl(&vec!["a IS low"; LONG].join(" AND "));
    let file = import_fcl(&and).expect("a flat run is not nesting");
    match first_antecedent(&file) {
        Some(Expr::And(ops)) => assert_eq!(ops.len(), LONG),
        other => panic!("expected one `and`, got {:?}", other.map(|_| ())),
    }
    let mixed = fcl("a IS low AND a IS low OR a IS low OR a IS low");
    let file = import_fcl(&mixed).expect("parses");
    match first_antecedent(&file) {
        Some(Expr::Or(ops)) => {
            assert_eq!(ops.len(), 3);
            assert!(matches!(&ops[0], Expr::And(inner) if inner.len() == 2));
        }
        other => panic!("expected `(a and a) or a or a`, got {other:?}"),
    }
}
