//! Snapshot tests of diagnostics: one invalid (or warning-only) file per
//! case in `tests/invalid/`, rendered exactly as `flexnav check` prints them.

use flexnav_grammar::render;

#[test]
fn invalid_files() {
    insta::glob!("invalid/*.fuzz", |path| {
        let source = std::fs::read_to_string(path).expect("read case");
        let name = path
            .file_name()
            .expect("file name")
            .to_string_lossy()
            .to_string();
        let rendered = match flexnav_engine::compile_source(&source) {
            Ok(c) => format!(
                "accepted with {} warning(s)\n{}",
                c.warnings.len(),
                render(&c.warnings, &name, &source)
            ),
            Err(d) => format!("rejected\n{}", render(&d, &name, &source)),
        };
        insta::assert_snapshot!(rendered);
    });
}

#[test]
fn every_error_in_a_file_is_reported() {
    let source = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/invalid/many_errors.fuzz"
    ))
    .expect("read");
    let diagnostics = flexnav_engine::compile_source(&source).expect_err("must be rejected");
    let errors = diagnostics.iter().filter(|d| d.is_error()).count();
    assert!(
        errors >= 5,
        "expected every error, got {errors}: {diagnostics:?}"
    );
}

#[test]
fn syntax_errors_in_separate_items_are_all_reported() {
    let source = "input a [0, 1]\n  X = triangle(0, 0.5 1)\n\ninput b [0, 1]\n  Y = = ramp(0, 1)\n";
    let diagnostics = flexnav_grammar::parse(source).expect_err("must not parse");
    assert_eq!(diagnostics.len(), 2, "{diagnostics:?}");
}
