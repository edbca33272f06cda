use super::*;

const BASE: &str = "system s\ninput x [0, 10]\n  LOW = ramp(6, 2)\n  HIGH = ramp(2, 6)\n\
                    input z [0, 1]\n  ON = ramp(0, 1)\n\
                    output y [0, 1]\n  A = triangle(0, 0, 1)\n  B = triangle(0, 1, 1)\n  \
                    defuzzify centroid\n  no rule fired => nan\nrules (aggregation: max)\n  \
                    R1: if x is LOW then y is A\n  R2: if x is HIGH and z is ON then y is B\n";

fn snapshot(source: &str, steps: usize) -> Snapshot {
    let table = crate::compile_source(source).expect("compiles").table;
    Snapshot {
        ruleset: "rules/my file.fuzz".into(),
        hash: content_hash(source.as_bytes()),
        robot: Some("robots/r.toml".into()),
        tolerance: DEFAULT_TOLERANCE,
        steps,
        logs: vec![LogScores {
            path: "logs/a b.csv".into(),
            scores: vec![("tilt_rmse_deg".into(), 0.1 + 0.2)],
        }],
        findings: vec![Finding {
            at: "12:3".into(),
            text: "warning: rule R9 never fires over the grid".into(),
        }],
        slices: slices(&table, steps).expect("evaluates"),
    }
}

#[test]
fn fnv1a_matches_its_published_test_vectors() {
    assert_eq!(content_hash(b""), 0xcbf2_9ce4_8422_2325);
    assert_eq!(content_hash(b"a"), 0xaf63_dc4c_8601_ec8c);
    assert_eq!(content_hash(b"foobar"), 0x8594_4171_f739_67e8);
}

#[test]
fn the_grid_is_the_surface_command_s_with_the_others_at_their_minimum() {
    let s = snapshot(BASE, 5);
    assert_eq!(s.slices.len(), 1);
    let slice = &s.slices[0];
    assert_eq!(slice.label(), "y over (x, z)");
    assert_eq!(slice.xs, [0.0, 2.5, 5.0, 7.5, 10.0]);
    assert_eq!(slice.ys, [0.0, 0.25, 0.5, 0.75, 1.0]);
    // At x = 10 only R2 can fire, and with z = 0 it does not: NaN.
    assert!(slice.values[4].is_nan());
    assert!(slice.values[4 * 5 + 4] > 0.5);
    // With three inputs, three pairs; the third input sits at its minimum.
    let three = BASE.replace(
        "input z [0, 1]",
        "input w [2, 3]\n  W = ramp(2, 3)\ninput z [0, 1]",
    );
    let s = snapshot(&three, 3);
    let labels: Vec<String> = s.slices.iter().map(Slice::label).collect();
    assert_eq!(labels, ["y over (x, w)", "y over (x, z)", "y over (w, z)"]);
    assert_eq!(s.slices[0].fixed, [("z".to_string(), 0.0)]);
    assert_eq!(s.slices[2].fixed, [("x".to_string(), 0.0)]);
}

#[test]
fn one_input_gives_a_sweep_along_it() {
    let one = BASE
        .replace("input z [0, 1]\n  ON = ramp(0, 1)\n", "")
        .replace(" and z is ON", "");
    let s = snapshot(&one, 3);
    let slice = &s.slices[0];
    assert_eq!((slice.y.as_deref(), slice.ys.len()), (None, 0));
    assert_eq!(slice.values.len(), 3);
    // LOW alone at 0 (y low), HIGH alone at 10 (y high).
    assert!(slice.values[0] < 0.5 && slice.values[2] > 0.5, "{slice:?}");
    let text = write(&s);
    assert!(text.contains("\nsweep "), "{text}");
    assert_eq!(write(&parse(&text).expect("parses")), text);
}

#[test]
fn what_is_written_parses_back_to_the_same_numbers_and_text() {
    let s = snapshot(BASE, 7);
    let text = write(&s);
    assert!(text.starts_with("flexnav-snapshot 1\n"), "{text}");
    assert!(
        text.contains("score tilt_rmse_deg 0.30000000000000004\n"),
        "{text}"
    );
    let back = parse(&text).expect("parses");
    // NaN is not equal to itself: compare bit patterns and the rest.
    let bits = |s: &Snapshot| -> Vec<u64> {
        s.slices
            .iter()
            .flat_map(|s| s.values.iter().map(|v| v.to_bits()))
            .collect()
    };
    assert_eq!(bits(&back), bits(&s));
    assert_eq!(
        (&back.ruleset, back.hash, &back.logs),
        (&s.ruleset, s.hash, &s.logs)
    );
    assert_eq!((&back.robot, &back.findings), (&s.robot, &s.findings));
    assert_eq!(write(&back), text);
    assert!(compare(&s, &back).is_empty());
}

#[test]
fn a_moved_breakpoint_is_reported_at_its_largest_move() {
    let old = snapshot(BASE, 11);
    let new = snapshot(&BASE.replace("HIGH = ramp(2, 6)", "HIGH = ramp(4, 6)"), 11);
    let d = compare(&old, &new);
    assert_eq!(d.len(), 1, "{d:?}");
    let Difference::Surface {
        slice,
        at,
        old: a,
        new: b,
        moved,
        points,
        ..
    } = &d[0]
    else {
        panic!("{d:?}")
    };
    assert_eq!(slice, "y over (x, z)");
    // HIGH changed only on 2 < x < 6.
    assert!(at[0].0 == "x" && at[0].1 > 2.0 && at[0].1 < 6.0, "{at:?}");
    assert!(
        (b - a).abs() > 1e-3 && *moved > 0 && *moved < *points,
        "{d:?}"
    );
    // Past the tolerance only: a loose snapshot lets it through.
    let loose = Snapshot {
        tolerance: 1.0,
        ..old.clone()
    };
    assert!(compare(&loose, &new).is_empty());
}

#[test]
fn scores_findings_and_regridded_slices_are_reported() {
    let old = snapshot(BASE, 5);
    let mut new = snapshot(&BASE.replace("input x [0, 10]", "input x [0, 12]"), 5);
    new.logs[0].scores[0].1 += 1e-6;
    new.findings[0].at = "14:3".into(); // moved only: no change
    new.findings.push(Finding {
        at: "2:1".into(),
        text: "warning: no term of `x` covers [10, 12]".into(),
    });
    let d = compare(&old, &new);
    assert!(
        matches!(&d[0], Difference::Grid { why, .. } if why.contains("the x axis was 5 points over [0, 10], is 5 points over [0, 12]")),
        "{d:?}"
    );
    assert!(
        matches!(&d[1], Difference::Score { score, old: Some(_), new: Some(_), .. } if score == "tilt_rmse_deg"),
        "{d:?}"
    );
    assert!(
        matches!(&d[2], Difference::Finding { appeared: true, finding } if finding.at == "2:1"),
        "{d:?}"
    );
    assert_eq!(d.len(), 3, "{d:?}");
}

/// The error for `text` with `line` replaced by `by`.
fn broken(line: &str, by: &str) -> ParseError {
    let text = write(&snapshot(BASE, 3));
    assert!(text.contains(line), "{text}");
    parse(&text.replacen(line, by, 1)).expect_err("malformed")
}

#[test]
fn a_malformed_file_names_the_line_and_what_was_expected() {
    let e = broken("flexnav-snapshot 1", "flexnav-snapshot 2");
    assert_eq!(e.line, 1);
    assert!(e.expected.contains("`flexnav-snapshot 1`"), "{e}");
    let e = broken("steps 3", "steps three");
    let text = write(&snapshot(BASE, 3));
    let row = text.lines().position(|l| l == "steps 3").expect("steps") + 1;
    assert_eq!(
        e.to_string(),
        format!("line {row}: expected a whole number of steps, from 2 to 4096, found `three`")
    );
    // A grid too fine to build is refused there, not allocated.
    let e = broken("steps 3", "steps 100000000");
    assert_eq!(e.line, row);
    assert!(e.expected.contains("from 2 to 4096"), "{e}");
    let e = broken("x 0 5 10", "x 0 five 10");
    assert!(
        e.to_string()
            .ends_with("expected a number (an x value), found `five`"),
        "{e}"
    );
    let e = broken("y 0: ", "y 0: 1 ");
    assert!(
        e.expected.starts_with("3 output values (one per x), got 4"),
        "{e}"
    );
    let e = broken("end\n", "");
    assert_eq!(e.found, "the end of the file");
    let total = write(&snapshot(BASE, 3)).lines().count();
    assert_eq!(e.line, total);
    let e = broken("end\n", "end\nslice y x z\n");
    assert!(e.expected.contains("nothing after `end`"), "{e}");
}
