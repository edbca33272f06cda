//! The pictures: `plot mf`, `plot rules`, `plot run`, `surface --svg` and
//! `diff --svg` on the shipped rulesets and a simulated log. Every SVG is
//! parsed as XML and its series are counted against what the engine says
//! the rule base holds, so a lost term, rule or series fails here.

mod support;

use flexnav_engine::view::TermForm;
use flexnav_engine::{RuleId, Table};
use std::path::{Path, PathBuf};
use support::{flexnav, root, text};

const TABLE_II: &str = "rulesets/flexnav.fuzz";
const IMU: &str = "rulesets/flexnav-imu.fuzz";

fn table(file: &str) -> Table {
    flexnav_engine::load::load(&root().join(file))
        .expect("shipped ruleset loads")
        .table
}

/// The SVG text of `path`, checked to parse as XML.
fn svg(path: &Path) -> String {
    let text = std::fs::read_to_string(path).expect("the picture was written");
    roxmltree::Document::parse(&text).expect("the SVG is well-formed XML");
    text
}

fn texts(svg: &str) -> Vec<String> {
    let doc = roxmltree::Document::parse(svg).expect("xml");
    doc.descendants()
        .filter(|n| n.has_tag_name("text"))
        .map(|n| n.text().unwrap_or("").trim().to_string())
        .collect()
}

fn count(svg: &str, tag: &str) -> usize {
    let doc = roxmltree::Document::parse(svg).expect("xml");
    doc.descendants().filter(|n| n.has_tag_name(tag)).count()
}

/// Polylines with more than two points: data lines (axes, ticks, stems and
/// legend samples are two-point lines).
fn data_lines(svg: &str) -> usize {
    let doc = roxmltree::Document::parse(svg).expect("xml");
    doc.descendants()
        .filter(|n| n.has_tag_name("polyline"))
        .filter(|n| {
            n.attribute("points")
                .unwrap_or("")
                .split_whitespace()
                .count()
                > 2
        })
        .count()
}

fn has_text(svg: &str, wanted: &str) -> bool {
    texts(svg).iter().any(|t| t == wanted)
}

fn run_ok(args: &[&str]) {
    let out = flexnav(args);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
}

fn out_path(dir: &tempfile::TempDir, name: &str) -> PathBuf {
    dir.path().join(name)
}

fn s(p: &Path) -> &str {
    p.to_str().expect("utf-8 path")
}

#[test]
fn plot_mf_draws_every_term_of_every_variable_with_its_name_and_unit() {
    let dir = tempfile::tempdir().expect("tempdir");
    let path = out_path(&dir, "mf.svg");
    run_ok(&["plot", "mf", TABLE_II, "-o", s(&path)]);
    let svg = svg(&path);
    let t = table(TABLE_II);
    let sig = t.signature();
    let mut terms = 0;
    for i in sig.input_ids() {
        let port = sig.input_port(i);
        assert!(has_text(&svg, &format!("input {}", port.name)));
        let unit = port.unit.as_deref().expect("Table II's inputs have units");
        assert!(
            has_text(&svg, &format!("{} [{unit}]", port.name)),
            "{}",
            port.name
        );
        for name in t.input_terms(i) {
            assert!(has_text(&svg, name), "legend entry {name}");
            terms += 1;
        }
    }
    for o in sig.output_ids() {
        assert!(has_text(
            &svg,
            &format!("output {}", sig.output_port(o).name)
        ));
        terms += t.output_terms(o).len();
    }
    assert_eq!(data_lines(&svg), terms, "one curve per term");
}

#[test]
fn plot_mf_var_draws_one_panel_and_an_unknown_one_is_refused() {
    let dir = tempfile::tempdir().expect("tempdir");
    let path = out_path(&dir, "ae.svg");
    run_ok(&["plot", "mf", TABLE_II, "--var", "ae", "-o", s(&path)]);
    let svg = svg(&path);
    let t = table(TABLE_II);
    let ae = t.signature().input("ae").expect("ae");
    assert_eq!(data_lines(&svg), t.input_terms(ae).len());
    assert!(!has_text(&svg, "input dax"));

    let bad = out_path(&dir, "bad.svg");
    let out = flexnav(&["plot", "mf", TABLE_II, "--var", "nope", "-o", s(&bad)]);
    assert_eq!(out.status.code(), Some(2));
    assert!(text(&out.stderr).contains("unknown variable `nope`"));
    assert!(!bad.exists(), "a failed plot leaves no empty file behind");
}

#[test]
fn plot_mf_shows_takagi_sugeno_constants_as_named_stems() {
    let dir = tempfile::tempdir().expect("tempdir");
    let path = out_path(&dir, "imu.svg");
    run_ok(&["plot", "mf", IMU, "-o", s(&path)]);
    let svg = svg(&path);
    let t = table(IMU);
    let sig = t.signature();
    let curves: usize = sig.input_ids().map(|i| t.input_terms(i).len()).sum();
    assert_eq!(
        data_lines(&svg),
        curves,
        "inputs as curves, constants as stems"
    );
    for o in sig.output_ids() {
        for (k, name) in t.output_terms(o).iter().enumerate() {
            assert!(matches!(t.output_term_form(o, k), TermForm::Constant(_)));
            assert!(has_text(&svg, name), "legend entry {name}");
        }
    }
}

/// Each rule's line as written in the file (`R1: if ...`).
fn rule_lines(file: &str) -> Vec<String> {
    let source = std::fs::read_to_string(root().join(file)).expect("ruleset");
    source
        .lines()
        .map(str::trim)
        .filter(|l| {
            l.split_once(": if ")
                .is_some_and(|(label, _)| !label.contains(' ') && !label.is_empty())
        })
        .map(str::to_string)
        .collect()
}

#[test]
fn plot_rules_on_table_ii_has_a_row_per_rule_and_a_set_per_premise_and_conclusion() {
    let dir = tempfile::tempdir().expect("tempdir");
    let path = out_path(&dir, "rules.svg");
    let sets = ["omega_t=3", "dax=0.08", "day=0.2", "ae=0.1"];
    let mut args = vec!["plot", "rules", TABLE_II, "-o", s(&path)];
    for set in &sets {
        args.extend(["--set", set]);
    }
    run_ok(&args);
    let svg = svg(&path);
    let t = table(TABLE_II);
    let lines = rule_lines(TABLE_II);
    assert_eq!(lines.len(), t.rule_count());
    for line in &lines {
        assert!(has_text(&svg, line), "row label {line}");
    }
    assert!(has_text(
        &svg,
        "aggregate of all rules, and the defuzzified value"
    ));
    let premises: usize = (0..t.rule_count())
        .map(|r| t.rule_premises(RuleId(r as u32)).len())
        .sum();
    let conclusions = t.implied(&[3.0, 0.08, 0.2, 0.1], 11).expect("eval").len();
    let outputs = t.signature().outputs.len();
    // A filled area per premise, per implied set, per aggregate.
    assert_eq!(count(&svg, "polygon"), premises + conclusions + outputs);
    // A degree marked at the input value for each premise.
    assert_eq!(count(&svg, "circle"), premises);
    let (values, _) = flexnav_eval(TABLE_II, &sets);
    for (name, value) in values {
        let header = texts(&svg)
            .into_iter()
            .find(|x| x.starts_with(&format!("{name} [")))
            .unwrap_or_else(|| panic!("a column header for {name}"));
        let shown: f64 = header
            .rsplit(" = ")
            .next()
            .expect("value")
            .parse()
            .expect("number");
        assert!(
            (shown - value).abs() <= 1e-3 * value.abs().max(1e-9),
            "{header} vs {value}"
        );
    }
}

/// `flexnav eval` of `sets`: each output's value.
fn flexnav_eval(file: &str, sets: &[&str]) -> (Vec<(String, f64)>, String) {
    let mut args = vec!["eval", file];
    for set in sets {
        args.extend(["--set", set]);
    }
    let out = flexnav(&args);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    let stdout = text(&out.stdout);
    let values = stdout
        .lines()
        .filter_map(|l| l.split_once('='))
        .map(|(n, v)| (n.to_string(), v.parse().expect("number")))
        .collect();
    (values, stdout)
}

#[test]
fn plot_rules_on_weighted_outputs_draws_each_vote_as_a_stem() {
    let dir = tempfile::tempdir().expect("tempdir");
    let path = out_path(&dir, "imu.svg");
    let sets = [
        "omega_t=120",
        "af=0.1",
        "tilt_gap=1",
        "tilt_gap_mean=7",
        "yaw_rate_wheel=0.5",
        "yaw_rate_gap=2",
    ];
    let mut args = vec!["plot", "rules", IMU, "-o", s(&path)];
    for set in &sets {
        args.extend(["--set", set]);
    }
    run_ok(&args);
    let svg = svg(&path);
    let t = table(IMU);
    let premises: usize = (0..t.rule_count())
        .map(|r| t.rule_premises(RuleId(r as u32)).len())
        .sum();
    let conclusions = t
        .implied(&[120.0, 0.1, 1.0, 7.0, 0.5, 2.0], 11)
        .expect("eval")
        .len();
    // No areas: weighted outputs have no sets; premises are areas.
    assert_eq!(count(&svg, "polygon"), premises);
    // Degree dots, plus a stem top per vote in its rule's row and again
    // in the aggregate row.
    assert_eq!(count(&svg, "circle"), premises + 2 * conclusions);
    for line in rule_lines(IMU) {
        assert!(has_text(&svg, &line), "row label {line}");
    }
}

#[test]
fn plot_rules_without_every_input_is_refused_and_leaves_no_file() {
    let dir = tempfile::tempdir().expect("tempdir");
    let path = out_path(&dir, "r.svg");
    let out = flexnav(&["plot", "rules", TABLE_II, "--set", "ae=0.1", "-o", s(&path)]);
    assert_eq!(out.status.code(), Some(2));
    assert!(text(&out.stderr).contains("no value for input(s) omega_t, dax, day"));
    assert!(!path.exists());
}

#[test]
fn surface_svg_is_a_heat_map_with_a_colour_bar_in_the_output_range() {
    let dir = tempfile::tempdir().expect("tempdir");
    let path = out_path(&dir, "s.svg");
    let out = flexnav(&[
        "surface",
        TABLE_II,
        "--x",
        "omega_t",
        "--y",
        "ae",
        "--output",
        "phi_tau",
        "--steps",
        "9",
        "--svg",
        s(&path),
    ]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    assert_eq!(
        text(&out.stdout).lines().count(),
        1 + 81,
        "the CSV is unchanged"
    );
    let svg = svg(&path);
    assert!(has_text(&svg, "omega_t [deg/s]") && has_text(&svg, "ae [m/s^2]"));
    assert!(
        has_text(&svg, "phi_tau [1]"),
        "the colour bar names the output and unit"
    );
    let port = table(TABLE_II).signature().outputs[0].clone();
    // The colour bar's ticks span the output's range.
    let ticks: Vec<f64> = texts(&svg).iter().filter_map(|t| t.parse().ok()).collect();
    assert!(ticks.contains(&port.min) && ticks.contains(&port.max));
    assert!(count(&svg, "rect") > 9, "cells and colour bands");
}

#[test]
fn an_unwritable_picture_path_is_refused_before_any_work() {
    let dir = tempfile::tempdir().expect("tempdir");
    let bad = dir.path().join("no-such-dir").join("x.svg");
    let cases: [Vec<&str>; 4] = [
        vec![
            "surface",
            TABLE_II,
            "--x",
            "omega_t",
            "--y",
            "ae",
            "--output",
            "phi_tau",
            "--svg",
            s(&bad),
        ],
        vec!["diff", TABLE_II, TABLE_II, "--svg", s(&bad)],
        vec!["plot", "mf", TABLE_II, "-o", s(&bad)],
        vec!["plot", "run", "no-such-trajectory.csv", "-o", s(&bad)],
    ];
    for args in cases {
        let out = flexnav(&args);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        let stderr = text(&out.stderr);
        assert!(
            stderr.contains(&format!("{}: error: cannot write", bad.display())),
            "{stderr}"
        );
        assert!(
            out.stdout.is_empty(),
            "nothing computed before the refusal: {args:?}"
        );
    }
}

#[test]
fn diff_svg_draws_each_outputs_change_with_a_diverging_colour_bar() {
    let dir = tempfile::tempdir().expect("tempdir");
    let source = std::fs::read_to_string(root().join(TABLE_II)).expect("ruleset");
    let edited = source.replace("HIGH = ramp(0.2, 0.5)", "HIGH = ramp(0.3, 0.6)");
    assert_ne!(source, edited);
    let new = out_path(&dir, "new.fuzz");
    std::fs::write(&new, edited).expect("write");
    let path = out_path(&dir, "d.svg");
    let out = flexnav(&["diff", TABLE_II, s(&new), "--svg", s(&path)]);
    assert_eq!(out.status.code(), Some(1), "{}", text(&out.stderr));
    let svg = svg(&path);
    let all = texts(&svg);
    for o in ["phi_tau", "theta_tau"] {
        assert!(
            all.iter()
                .any(|t| t.starts_with(&format!("{o}: new - old"))),
            "{o}"
        );
        assert!(has_text(&svg, &format!("change of {o} [1]")));
    }
    // Only ae's term was edited: both pictures run along ae.
    assert_eq!(
        all.iter().filter(|t| *t == "ae [m/s^2]").count(),
        2,
        "{all:?}"
    );
    // Diverging: ticks on both sides of zero.
    let ticks: Vec<f64> = all.iter().filter_map(|t| t.parse().ok()).collect();
    let (lo, hi) = ticks
        .iter()
        .fold((0.0f64, 0.0f64), |(a, b), &v| (a.min(v), b.max(v)));
    assert!(lo < 0.0 && hi > 0.0, "{ticks:?}");

    let same = out_path(&dir, "same.svg");
    let out = flexnav(&["diff", TABLE_II, TABLE_II, "--svg", s(&same)]);
    assert_eq!(out.status.code(), Some(0));
    assert!(texts(&svg_text(&same))
        .iter()
        .any(|t| t.ends_with("(no change)")));
}

fn svg_text(path: &Path) -> String {
    svg(path)
}

/// A simulated log and the trajectory `flexnav run` makes of it.
fn simulated_run(dir: &tempfile::TempDir) -> (PathBuf, PathBuf) {
    let log = out_path(dir, "log.csv");
    let traj = out_path(dir, "traj.csv");
    run_ok(&[
        "simulate",
        "--scenario",
        "carpet",
        "--seed",
        "3",
        "-o",
        s(&log),
    ]);
    run_ok(&["run", s(&log), "-o", s(&traj)]);
    (log, traj)
}

#[test]
fn plot_run_draws_the_track_attitude_and_gains_beside_the_logs_truth() {
    let dir = tempfile::tempdir().expect("tempdir");
    let (log, traj) = simulated_run(&dir);
    let path = out_path(&dir, "run.svg");
    run_ok(&["plot", "run", s(&traj), "--log", s(&log), "-o", s(&path)]);
    let svg = svg(&path);
    for legend in [
        "estimate",
        "log truth",
        "roll (estimate)",
        "roll (log truth)",
        "pitch (estimate)",
        "pitch (log truth)",
        "phi_tau (roll gain)",
        "theta_tau (pitch gain)",
    ] {
        assert!(has_text(&svg, legend), "legend {legend}");
    }
    for axis in [
        "x (east) [m]",
        "y (north) [m]",
        "roll [deg]",
        "pitch [deg]",
        "t [s]",
    ] {
        assert!(has_text(&svg, axis), "axis {axis}");
    }
    assert_eq!(data_lines(&svg), 8, "two tracks, two per angle, two gains");
    assert!(
        !has_text(&svg, "reload (new generation)"),
        "no reload in a plain run"
    );

    let alone = out_path(&dir, "alone.svg");
    run_ok(&["plot", "run", s(&traj), "-o", s(&alone)]);
    let alone = svg_text(&alone);
    assert_eq!(data_lines(&alone), 5, "without a log: no truth lines");
    assert!(!has_text(&alone, "log truth"));
}

const HEADER: &str = "t,x,y,z,roll,pitch,yaw,terrain_pitch,phi_tau,theta_tau,dist,generation";

/// A trajectory of `rows` rows whose generation steps from 1 to 2 halfway.
fn trajectory_text(rows: usize) -> String {
    let mut out = format!("{HEADER}\n");
    for k in 0..rows {
        let t = k as f64 * 0.01;
        let generation = if k < rows / 2 { 1 } else { 2 };
        out.push_str(&format!(
            "{t},{x},{y},0,{r},{p},0,0,0.01,0.02,{x},{generation}\n",
            x = t * 0.5,
            y = (t * 3.0).sin(),
            r = 0.01 * (t * 5.0).sin(),
            p = 0.02 * (t * 2.0).cos(),
        ));
    }
    out
}

#[test]
fn plot_run_marks_a_reload_where_the_generation_changes() {
    let dir = tempfile::tempdir().expect("tempdir");
    let traj = out_path(&dir, "t.csv");
    std::fs::write(&traj, trajectory_text(200)).expect("write");
    let path = out_path(&dir, "run.svg");
    run_ok(&["plot", "run", s(&traj), "-o", s(&path)]);
    let svg = svg(&path);
    assert!(has_text(&svg, "reload (new generation)"));
    // The mark is drawn at t = 1.00 s in each of the three time panels: a
    // vertical two-point line whose both ends share one x.
    let doc = roxmltree::Document::parse(&svg).expect("xml");
    let verticals = doc
        .descendants()
        .filter(|n| n.has_tag_name("polyline") && n.attribute("stroke") == Some("#9467BD"))
        .count();
    assert_eq!(
        verticals,
        3 * 2,
        "a mark and a legend sample per time panel"
    );
}

#[test]
fn plot_run_refuses_a_trajectory_without_a_column_naming_file_line_and_column() {
    let dir = tempfile::tempdir().expect("tempdir");
    let traj = out_path(&dir, "t.csv");
    let text_in = trajectory_text(10).replace(",pitch,", ",pitch_typo,");
    std::fs::write(&traj, text_in).expect("write");
    let path = out_path(&dir, "run.svg");
    let out = flexnav(&["plot", "run", s(&traj), "-o", s(&path)]);
    assert_eq!(out.status.code(), Some(1));
    let stderr = text(&out.stderr);
    assert!(
        stderr.contains(&format!(
            "{}:1: error: column `pitch` is missing",
            traj.display()
        )),
        "{stderr}"
    );
    assert!(!path.exists());

    let mut rows = trajectory_text(5);
    rows = rows.replacen("\n0.02,0.01,", "\n0.02,oops,", 1);
    std::fs::write(&traj, rows).expect("write");
    let out = flexnav(&["plot", "run", s(&traj), "-o", s(&path)]);
    assert_eq!(out.status.code(), Some(1));
    let stderr = text(&out.stderr);
    assert!(
        stderr.contains(&format!(
            "{}:4:6: error: column `x`: `oops` is not a finite number",
            traj.display()
        )),
        "{stderr}"
    );
}
