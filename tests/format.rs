//! The formatter: canonical output is snapshotted for messy inputs, shipped
//! rulesets are already canonical, and formatting never changes meaning.

mod common;

use flexnav_grammar::{format, parse};

fn roundtrip(source: &str, name: &str) -> String {
    let file = parse(source).unwrap_or_else(|d| panic!("{name}: {d:?}"));
    let formatted = format(&file, source);
    let reparsed = parse(&formatted)
        .unwrap_or_else(|d| panic!("{name}: formatted text does not parse: {d:?}\n{formatted}"));
    assert_eq!(reparsed, file, "{name}: formatting changed the syntax tree");
    assert_eq!(
        format(&reparsed, &formatted),
        formatted,
        "{name}: formatting is not idempotent"
    );
    formatted
}

#[test]
fn messy_files_format_canonically() {
    insta::glob!("format/*.fuzz", |path| {
        let source = std::fs::read_to_string(path).expect("read");
        insta::assert_snapshot!(roundtrip(&source, &path.display().to_string()));
    });
}

#[test]
fn shipped_rulesets_are_canonical() {
    for path in common::shipped_rulesets() {
        let source = std::fs::read_to_string(&path).expect("read");
        let formatted = roundtrip(&source, &path.display().to_string());
        assert_eq!(
            formatted,
            source,
            "{} is not formatted; run `flexnav fmt` on it",
            path.display()
        );
    }
}

#[test]
fn formatting_keeps_every_comment() {
    let source = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/format/messy.fuzz"
    ))
    .expect("read");
    let formatted = roundtrip(&source, "messy.fuzz");
    for comment in source
        .lines()
        .filter_map(|l| l.find('#').map(|i| l[i..].trim_end()))
    {
        assert!(formatted.contains(comment), "lost comment {comment:?}");
    }
}

/// Found by `fuzz/fuzz_targets/fuzz_source.rs`: properties are printed after
/// the terms, so a comment that followed a property and a blank line ends up
/// right after a term; the second pass measured from the term's span, which
/// swallows the trailing whitespace, and dropped the blank line.
#[test]
fn comment_after_a_moved_property_keeps_its_blank_line_on_reformatting() {
    let src =
        "output y [0, 1]\n  A = constant(0)\n  no rule fired => 0\n\n  # c\n  B = constant(1)\n";
    let once = roundtrip(src, "moved property");
    assert!(once.contains("A = constant(0)\n\n  # c\n"), "{once}");
    assert_eq!(roundtrip(&once, "reformatted"), once);
}

/// Found by `fuzz/fuzz_targets/formula.rs`: `6e615` overflows to infinity,
/// which was printed as `inf`, a variable name inside a formula.
#[test]
fn an_overflowing_formula_constant_formats_to_the_same_tree() {
    let src = "input a [0, 10]\n  F = function(6e615 * x)\n";
    let formatted = roundtrip(src, "overflowing constant");
    assert!(formatted.contains("function(1e999 * x)"), "{formatted}");
}
