//! The reload smoke test stays bounded for tables with many inputs and
//! still refuses a table that yields a non-finite output.

mod support;

use flexnav_engine::live::smoke_test;

/// A table with `n` inputs `x0..`; `y` comes from rules on `x{a}` and
/// `x{b}` only, and is `fallback` where neither is LOW (both at their max).
fn wide(n: usize, a: usize, b: usize, fallback: &str) -> flexnav_engine::Table {
    let mut text = String::from("system wide\n");
    for i in 0..n {
        text.push_str(&format!("input x{i} [0, 1]\n  LOW = triangle(0, 0, 1)\n"));
    }
    text.push_str(&format!(
        "output y [0, 1]\n  SMALL = triangle(0, 0, 1)\n  defuzzify centroid(exact)\n  no rule fired => {fallback}\nrules (aggregation: max)\n  if x{a} is LOW then y is SMALL\n  if x{b} is LOW then y is SMALL\n"
    ));
    support::table(&text)
}

#[test]
fn a_table_with_64_inputs_is_smoke_tested_without_overflow() {
    assert!(smoke_test(&wide(64, 40, 63, "0")).is_ok());
    assert!(smoke_test(&wide(26, 3, 25, "0")).is_ok());
}

#[test]
fn a_non_finite_output_is_still_caught_with_64_inputs() {
    let err = smoke_test(&wide(64, 40, 63, "nan"))
        .unwrap_err()
        .to_string();
    assert!(err.contains("output `y` is NaN"), "{err}");
    assert!(err.contains("x40=1") && err.contains("x63=1"), "{err}");
}

#[test]
fn a_non_finite_output_is_caught_in_a_full_grid_too() {
    let err = smoke_test(&wide(8, 2, 7, "nan")).unwrap_err().to_string();
    assert!(err.contains("output `y` is NaN"), "{err}");
}
