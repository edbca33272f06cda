//! Bad arguments and bad files given to the commands that are not `run`:
//! each is refused with what is wrong and where (exit 2 for usage and
//! unreadable files, 1 for wrong data), and what was good is not lost.

mod support;

use std::path::Path;
use std::process::Output;
use support::{flexnav, text};

/// The exit code and stderr of a command expected to fail.
fn refused(out: &Output) -> (Option<i32>, String) {
    (out.status.code(), text(&out.stderr))
}

/// `eval`, `surface` and `plot rules` share the `--set` parsing; each
/// took the last of two values for one input in silence.
#[test]
fn an_input_set_twice_is_a_usage_error_naming_both_values() {
    let dir = tempfile::tempdir().expect("tempdir");
    let svg = dir.path().join("r.svg");
    let svg = svg.to_str().expect("utf-8 path");
    let tipper = [
        "--set",
        "service=1",
        "--set",
        "food=2",
        "--set",
        "service= 3",
    ];
    let table_ii = ["--set", "day=0.1", "--set", "ae=0", "--set", "day=0.2"];
    let surface = ["surface", "flexnav", "--x", "omega_t", "--y", "dax"];
    let cases: [(Vec<&str>, &str); 3] = [
        (
            [&["eval", "tipper"][..], &tipper].concat(),
            "input `service` twice, `service=1` and `service= 3`",
        ),
        (
            [&surface[..], &["--output", "phi_tau"], &table_ii].concat(),
            "input `day` twice, `day=0.1` and `day=0.2`",
        ),
        (
            [&["plot", "rules", "tipper"][..], &tipper, &["-o", svg]].concat(),
            "input `service` twice, `service=1` and `service= 3`",
        ),
    ];
    for (args, want) in &cases {
        let (code, err) = refused(&flexnav(args));
        assert_eq!(code, Some(2), "{args:?}: {err}");
        assert!(
            err.contains(&format!("error: --set gives {want}")),
            "{args:?}: {err}"
        );
    }
    assert!(!std::path::Path::new(svg).exists(), "plot rules left {svg}");
}

/// `--grid N` below 2^inputs wrote the two range ends of every input
/// anyway (2^inputs points, more than asked for), as if N were 2^inputs.
#[test]
fn a_grid_of_fewer_than_two_values_per_input_says_what_n_must_be() {
    for n in ["0", "1", "3"] {
        let (code, err) = refused(&flexnav(&[
            "eval",
            "rulesets/examples/tipper.fuzz",
            "--grid",
            n,
        ]));
        assert_eq!(code, Some(2), "--grid {n}: {err}");
        let want = format!(
            "error: --grid {n} gives fewer than 2 values per input over 2 input(s): N must be at least 4 (2^2)"
        );
        assert!(err.contains(&want), "--grid {n}: {err}");
    }
    let least = flexnav(&["eval", "rulesets/examples/tipper.fuzz", "--grid", "4"]);
    assert_eq!(least.status.code(), Some(0), "{}", text(&least.stderr));
}

/// A bare name is a built-in wherever a rule file is expected; `--grid`
/// alone read it as a path (`flexnav: error: cannot read`).
#[test]
fn eval_grid_reads_a_built_in_as_every_other_command_does() {
    let by_name = flexnav(&["eval", "tipper", "--grid", "9"]);
    assert_eq!(by_name.status.code(), Some(0), "{}", text(&by_name.stderr));
    let by_path = flexnav(&["eval", "rulesets/examples/tipper.fuzz", "--grid", "9"]);
    assert_eq!(by_path.status.code(), Some(0), "{}", text(&by_path.stderr));
    assert_eq!(text(&by_name.stdout), text(&by_path.stdout));
}

/// `fmt A B C` stopped at the first file it could not read, leaving C
/// unformatted (or unchecked) and unmentioned.
#[test]
fn fmt_formats_every_file_it_can_read_and_exits_with_the_worst_status() {
    let dir = tempfile::tempdir().expect("tempdir");
    let messy = std::fs::read(support::root().join("tests/format/messy.fuzz")).expect("messy");
    let at = |name: &str| dir.path().join(name).to_str().expect("path").to_string();
    std::fs::create_dir(at("directory.fuzz")).expect("dir");
    std::fs::write(at("latin1.fuzz"), b"# caf\xe9\n").expect("write");
    for (b, code, says) in [
        ("missing.fuzz", 2, "missing.fuzz: error: cannot read"),
        ("directory.fuzz", 2, "directory.fuzz: error: cannot read"),
        ("latin1.fuzz", 1, "latin1.fuzz:1:6: error: not UTF-8"),
    ] {
        let (a, b, c) = (at("a.fuzz"), at(b), at("c.fuzz"));
        for p in [&a, &c] {
            std::fs::write(p, &messy).expect("write");
        }
        let checked = flexnav(&["fmt", "--check", &a, &b, &c]);
        let out = text(&checked.stdout);
        let (got, err) = refused(&checked);
        assert_eq!(got, Some(code), "{b}: {err}");
        assert!(err.contains(says), "{b}: {err}");
        for p in [&a, &c] {
            assert!(out.contains(&format!("{p}: not formatted")), "{out}");
        }
        let (got, err) = refused(&flexnav(&["fmt", &a, &b, &c]));
        assert_eq!(got, Some(code), "{b}: {err}");
        assert!(err.contains(says), "{b}: {err}");
        let again = flexnav(&["fmt", "--check", &a, &c]);
        assert_eq!(again.status.code(), Some(0), "{}", text(&again.stdout));
    }
}

/// `calibrate-ir --write` with a built-in robot solved and printed, then
/// wrote into whatever file of the robot's name the current directory
/// held (here a TOML file that is no robot), or failed to find one.
#[test]
fn calibrate_ir_write_refuses_a_built_in_robot_before_any_work() {
    let dir = tempfile::tempdir().expect("tempdir");
    let simulated = support::flexnav_in(
        dir.path(),
        &["simulate", "--scenario", "pitch-in-place", "-o", "rock.csv"],
    );
    assert!(simulated.status.success(), "{}", text(&simulated.stderr));
    let bystander = dir.path().join("segway-rmp");
    std::fs::write(&bystander, "# not a robot file\n").expect("write");
    let args = [
        "calibrate-ir",
        "rock.csv",
        "--robot",
        "segway-rmp",
        "--write",
    ];
    let out = support::flexnav_in(dir.path(), &args);
    let (code, err) = refused(&out);
    assert_eq!(code, Some(2), "{err}");
    assert!(
        err.contains("error: --write puts the solved geometry into a robot file, and `segway-rmp` is a built-in robot, which has no file; write it out with `flexnav list --print segway-rmp > segway-rmp.toml`"),
        "{err}"
    );
    assert_eq!(text(&out.stdout), "", "it solved before refusing");
    let kept = std::fs::read_to_string(&bystander).expect("read");
    assert_eq!(kept, "# not a robot file\n");
    let without = support::flexnav_in(dir.path(), &args[..4]);
    assert_eq!(without.status.code(), Some(0), "{}", text(&without.stderr));
}

/// The 1-based line and byte column of the first `needle` in `text`.
fn position(text: &str, needle: &str) -> (usize, usize) {
    let at = text.find(needle).expect("needle");
    let line_start = text[..at].rfind('\n').map_or(0, |i| i + 1);
    (1 + text[..at].matches('\n').count(), at - line_start + 1)
}

/// `lint A B C` stopped at the first file it could not read (missing, a
/// directory, not UTF-8), leaving C unlinted and unmentioned; `check`
/// already went on, and is held to it here too.
#[test]
fn lint_and_check_go_through_every_file_and_exit_with_the_worst_status() {
    let dir = tempfile::tempdir().expect("tempdir");
    let table_ii =
        std::fs::read_to_string(support::root().join("rulesets/flexnav.fuzz")).expect("rules");
    // Table II has findings of its own: the gap its comment documents.
    let (line, column) = position(&table_ii, "phi_tau \"");
    let at = |name: &str| dir.path().join(name).to_str().expect("path").to_string();
    let (a, c) = (at("a.fuzz"), at("c.fuzz"));
    for p in [&a, &c] {
        std::fs::write(p, &table_ii).expect("write");
    }
    std::fs::create_dir(at("directory.fuzz")).expect("dir");
    std::fs::write(at("latin1.fuzz"), b"# caf\xe9\n").expect("write");
    for (b, code, says) in [
        ("missing.fuzz", 2, "missing.fuzz: error: cannot read"),
        ("directory.fuzz", 2, "directory.fuzz: error: cannot read"),
        ("latin1.fuzz", 1, "latin1.fuzz:1:6: error: not UTF-8"),
    ] {
        let b = at(b);
        let linted = flexnav(&["lint", &a, &b, &c]);
        let out = text(&linted.stdout);
        let (got, err) = refused(&linted);
        assert_eq!(got, Some(code), "lint {b}: {err}");
        assert!(err.contains(says), "lint {b}: {err}");
        for p in [&a, &c] {
            let gap = format!("{p}:{line}:{column}: warning: no rule concluding `phi_tau`");
            assert!(out.contains(&gap), "lint {b}: {out}");
        }
        // The count is of the files linted, the one that was not apart.
        assert!(out.contains(" in 2 files (1 not linted"), "{out}");
        std::fs::write(&c, "input x [0\n").expect("write");
        let (got, err) = refused(&flexnav(&["check", &a, &b, &c]));
        assert_eq!(got, Some(code), "check {b}: {err}");
        assert!(
            err.contains(says) && err.contains(&format!("{c}:1:")),
            "check {b}: {err}"
        );
        std::fs::write(&c, &table_ii).expect("write");
    }
}

/// `1e400` read as infinity: in an FCL file a shoulder at `inf` (the
/// FCL reader has no word for infinity, so it can only be a slip), in an
/// `eval --csv` cell or `--set` an infinite input.
#[test]
fn digits_past_the_largest_number_are_refused_where_they_stand() {
    let dir = tempfile::tempdir().expect("tempdir");
    let shapes = std::fs::read_to_string(support::root().join("tests/fixtures/fcl/shapes.fcl"))
        .expect("fixture");
    let fcl = shapes.replace("trian 0 2 4", "trian 0 2 1e400");
    assert_ne!(fcl, shapes, "the fixture changed");
    let path = dir.path().join("big.fcl");
    std::fs::write(&path, &fcl).expect("write");
    let (line, column) = position(&fcl, "1e400");
    let want = format!(
        "{}:{line}:{column}: error: `1e400` is not finite: out of range, past the largest number",
        path.display()
    );
    for command in ["check", "import"] {
        let (code, err) = refused(&flexnav(&[command, path.to_str().expect("path")]));
        assert_eq!(code, Some(1), "{command}: {err}");
        assert!(err.contains(&want), "{command}: {err}\nwanted {want}");
    }
    let csv = "service,food\n1,2\n3,1e400\n";
    let out = support::flexnav_stdin(&["eval", "tipper", "--csv", "-"], csv);
    let (code, err) = refused(&out);
    assert_eq!(code, Some(1), "{err}");
    assert!(
        err.contains("<stdin>:3: error: column `food`: `1e400` is not finite: out of range"),
        "{err}"
    );
    let good = text(&out.stdout);
    assert!(
        good.lines().nth(1).is_some_and(|l| l.starts_with("1,2,")),
        "{good}"
    );
    let (code, err) = refused(&flexnav(&[
        "eval",
        "tipper",
        "--set",
        "service=1",
        "--set",
        "food=-1e400",
    ]));
    assert_eq!(code, Some(2), "{err}");
    assert!(
        err.contains("error: --set food: `-1e400` is not finite: out of range"),
        "{err}"
    );
    let spelled = flexnav(&["eval", "tipper", "--set", "service=1", "--set", "food=inf"]);
    assert_eq!(spelled.status.code(), Some(0), "{}", text(&spelled.stderr));
}

/// `eval --csv` numbered rows, not lines: each blank line before a bad
/// row put its reported line one too early.
#[test]
fn eval_csv_names_a_bad_row_by_its_line_in_the_file_after_blank_lines() {
    for (csv, bad, why) in [
        (
            "\nservice,food\n1,2\n\n\n3,x\n",
            "3,x",
            "column `food`: `x` is not a number",
        ),
        (
            "service,food\r\n\r\n1,2\r\n\r\n3,y\r\n",
            "3,y",
            "column `food`: `y` is not a number",
        ),
        (
            "service,food\n1,2\n\n3\n",
            "3",
            "the row has 1 cell(s) and the header 2",
        ),
    ] {
        let out = support::flexnav_stdin(&["eval", "tipper", "--csv", "-"], csv);
        let (code, err) = refused(&out);
        assert_eq!(code, Some(1), "{csv:?}: {err}");
        let (line, _) = position(csv, bad);
        let want = format!("<stdin>:{line}: error: {why}");
        assert!(err.contains(&want), "{csv:?}: {err}\nwanted {want}");
        let good = text(&out.stdout);
        assert!(
            good.lines().nth(1).is_some_and(|l| l.starts_with("1,2,")),
            "{good}"
        );
    }
    let (code, err) = refused(&support::flexnav_stdin(
        &["eval", "tipper", "--csv", "-"],
        "\n\nservice,fod\n1,2\n",
    ));
    assert_eq!(code, Some(1), "{err}");
    assert!(
        err.contains("<stdin>:3: error: the header has no column for input `food`"),
        "{err}"
    );
}

/// The commands that replay logs to score rules (`lint`, `diff`, `tune`,
/// `snapshot`) refused nothing `run` refuses: a log without the encoder
/// distance Table II's `ae` is read from was scored in silence. Each now
/// refuses the log in `run`'s words. (A log whose rows were nearly all
/// refused is refused too, in words of each command's own:
/// `a_mostly_refused_log_is_refused_in_words_that_fit_the_command`.)
#[test]
fn a_log_that_run_refuses_is_refused_by_every_command_that_scores_logs() {
    let dir = tempfile::tempdir().expect("tempdir");
    let (log, run_says) = refused_by_run(dir.path(), "no-odo.csv", |c| c == "odo_dist");
    assert!(
        run_says.starts_with(&format!("{log}:1: error: the ruleset reads `ae`")),
        "{run_says}"
    );
    each_scoring_command_refuses(dir.path(), &log, |args, says| {
        assert_eq!(says, run_says, "{args:?}");
    });
}

/// Runs each of [`scoring_commands`] on `log` (with the robot file
/// [`ROBOT`], `tune` writing into `dir`): each must exit 1, `check` is
/// asked of its first error line, and `tune` must write nothing.
fn each_scoring_command_refuses(dir: &Path, log: &str, check: impl Fn(&[&str], &str)) -> String {
    let out = dir.join("out.fuzz").to_str().expect("path").to_string();
    for args in scoring_commands(log, ROBOT, &out) {
        let (code, err) = refused(&flexnav(&args));
        assert_eq!(code, Some(1), "{args:?}: {err}");
        check(&args, &error_of(&err));
    }
    assert!(!Path::new(&out).exists(), "tune wrote {out}");
    out
}

// Files, not built-ins, for the commands that score logs: `snapshot`
// records the paths it read.
const RULES: &str = "rulesets/flexnav.fuzz";
const ROBOT: &str = "robots/segway-rmp.toml";

/// A pitch-in-place log in `dir` without the columns `drop` names, saved
/// as `name`, and the first error line of `run`'s refusal of it (exit 1).
fn refused_by_run(dir: &Path, name: &str, drop: impl Fn(&str) -> bool) -> (String, String) {
    let at = |n: &str| dir.join(n).to_str().expect("path").to_string();
    let csv = pitch_in_place(&at("full.csv"));
    let cut = support::drop_columns(&csv, drop);
    assert_ne!(
        cut, csv,
        "the simulated log has none of the columns dropped"
    );
    let log = at(name);
    std::fs::write(&log, cut).expect("write");
    let (code, err) = refused(&flexnav(&["run", &log, "--rules", RULES, "--robot", ROBOT]));
    assert_eq!(code, Some(1), "run {log}: {err}");
    (log, error_of(&err))
}

/// A simulated pitch-in-place log at `path`, and its text.
fn pitch_in_place(path: &str) -> String {
    let simulated = flexnav(&["simulate", "--scenario", "pitch-in-place", "-o", path]);
    assert!(simulated.status.success(), "{}", text(&simulated.stderr));
    std::fs::read_to_string(path).expect("log")
}

/// The first error line of `err`.
fn error_of(err: &str) -> String {
    let line = err.lines().find(|l| l.contains(": error: "));
    line.unwrap_or_else(|| panic!("no error: {err}"))
        .to_string()
}

/// `lint`, `diff`, `snapshot` and `tune` (writing `out`) over `log`
/// recorded on `robot`.
fn scoring_commands<'a>(log: &'a str, robot: &'a str, out: &'a str) -> [Vec<&'a str>; 4] {
    let scored = ["--log", log, "--robot", robot];
    [
        [&["lint", RULES][..], &scored].concat(),
        [&["diff", RULES, RULES][..], &scored].concat(),
        [&["snapshot", RULES][..], &scored].concat(),
        [&["tune", RULES, "--budget", "2", "-o", out][..], &scored].concat(),
    ]
}

/// The commands that score logs refused a mostly refused log (`t` in
/// milliseconds) or one with no usable row in `run`'s words, "so no
/// summary is given", a summary they never give; they have only read the
/// log, and say that they do not replay it. The counts and the hint about
/// `t` are `run`'s.
#[test]
fn a_mostly_refused_log_is_refused_in_words_that_fit_the_command() {
    let dir = tempfile::tempdir().expect("tempdir");
    let at = |name: &str| dir.path().join(name).to_str().expect("path").to_string();
    let csv = pitch_in_place(&at("full.csv"));
    let mut ms: Vec<String> = vec![csv.lines().next().expect("header").to_string()];
    for line in csv.lines().skip(1) {
        let (t, rest) = line.split_once(',').expect("cells");
        ms.push(format!("{},{rest}", t.parse::<f64>().expect("t") * 1000.0));
    }
    std::fs::write(at("ms.csv"), ms.join("\n") + "\n").expect("write");
    std::fs::write(at("header.csv"), format!("{}\n", ms[0])).expect("write");
    let out = at("out.fuzz");
    for (name, run_words, words) in [
        (
            "ms.csv",
            "navigated: with more refused than kept, the result is not the log's, so no summary is given",
            "kept: with more refused than kept, the rows kept are not the log, so it is not replayed",
        ),
        (
            "header.csv",
            "no usable rows; nothing was navigated",
            "no usable rows; there is nothing to replay",
        ),
    ] {
        let log = at(name);
        let (code, err) = refused(&flexnav(&["run", &log, "--rules", RULES, "--robot", ROBOT]));
        assert_eq!(code, Some(1), "run {log}: {err}");
        let run_says = error_of(&err);
        let (before, after) = run_says.split_once(run_words).unwrap_or_else(|| panic!("{run_says}"));
        let before = before.split_once(name).expect("the log").1;
        for args in scoring_commands(&log, ROBOT, &out) {
            let (code, err) = refused(&flexnav(&args));
            assert_eq!(code, Some(1), "{args:?}: {err}");
            let says = error_of(&err);
            assert!(!says.contains("summary"), "{args:?}: {says}");
            let tail = says.split_once(name).expect("the log").1;
            assert_eq!(tail, format!("{before}{words}{after}"), "{args:?}");
        }
    }
    assert!(!std::path::Path::new(&out).exists(), "tune wrote {out}");
}

/// `plot rules` printed a rule file's warnings twice (the loader prints
/// them, and so did the picture).
#[test]
fn plot_rules_prints_each_warning_once() {
    let dir = tempfile::tempdir().expect("tempdir");
    let svg = dir.path().join("w.svg");
    let file = "tests/invalid/warnings_only.fuzz";
    let sets = ["--set", "a=0", "--set", "unused=0"];
    let args = [
        &["plot", "rules", file][..],
        &sets,
        &["-o", svg.to_str().expect("path")],
    ]
    .concat();
    let out = flexnav(&args);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    let err = text(&out.stderr);
    let warnings: Vec<&str> = err.lines().filter(|l| l.contains(": warning: ")).collect();
    assert!(!warnings.is_empty(), "{err}");
    for w in &warnings {
        assert_eq!(err.matches(w).count(), 1, "{w} in {err}");
    }
}

/// `snapshot` read a built-in's name (`flexnav`, `segway-rmp`) as a path
/// and failed with `cannot read`, where every other command takes it.
/// A built-in is recorded by its name, and a file of such a name as
/// `./NAME`, so `--check` reads back what was snapshotted.
#[test]
fn snapshot_reads_built_in_rulesets_and_robots_by_name() {
    let dir = tempfile::tempdir().expect("tempdir");
    let at = |name: &str| dir.path().join(name).to_str().expect("path").to_string();
    let log = at("pip.csv");
    let sim = flexnav(&["simulate", "--scenario", "pitch-in-place", "-o", &log]);
    assert!(sim.status.success(), "{}", text(&sim.stderr));
    let snap = |rules: &str, robot: &str, out: &str| {
        let made = flexnav(&[
            "snapshot", rules, "--log", &log, "--robot", robot, "-o", out,
        ]);
        assert_eq!(
            made.status.code(),
            Some(0),
            "{rules}: {}",
            text(&made.stderr)
        );
        std::fs::read_to_string(out).expect("written")
    };
    let named = snap("flexnav", "segway-rmp", &at("named.snap"));
    let files = snap(
        "rulesets/flexnav.fuzz",
        "robots/segway-rmp.toml",
        &at("files.snap"),
    );
    let line = |body: &str, key: &str| {
        let l = body.lines().find(|l| l.starts_with(key));
        l.unwrap_or_else(|| panic!("no {key}: {body}")).to_string()
    };
    let hash = |body: &str| line(body, "ruleset ").split(' ').nth(1).map(String::from);
    assert!(line(&named, "ruleset ").ends_with(" flexnav"), "{named}");
    assert_eq!(line(&named, "robot "), "robot segway-rmp");
    assert_eq!(hash(&named), hash(&files));
    let rest = |body: &str| {
        let kept = body
            .lines()
            .filter(|l| !l.starts_with("ruleset ") && !l.starts_with("robot "));
        kept.collect::<Vec<_>>().join("\n")
    };
    assert_eq!(rest(&named), rest(&files));
    let checked = flexnav(&["snapshot", "--check", &at("named.snap")]);
    assert_eq!(checked.status.code(), Some(0), "{}", text(&checked.stdout));
    // A rule file named like a built-in is written so it reads back as the file.
    let bare = at("rules");
    std::fs::copy(support::root().join("rulesets/flexnav-imu.fuzz"), &bare).expect("copy");
    let out = flexnav(&["snapshot", &bare, "-o", &at("bare.snap")]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    let body = std::fs::read_to_string(at("bare.snap")).expect("written");
    assert!(line(&body, "ruleset ").ends_with(" ./rules"), "{body}");
    let checked = flexnav(&["snapshot", "--check", &at("bare.snap")]);
    assert_eq!(checked.status.code(), Some(0), "{}", text(&checked.stdout));
}

/// `snapshot` read its rule file with every byte that is not UTF-8
/// replaced, where every other command refuses it at the byte; a comment
/// of Latin-1 left a ruleset of nothing, and lint's sweep of it panicked.
/// The error names the file as typed (it named it relative to the
/// snapshot's folder, `../../tmp/...`).
#[test]
fn snapshot_refuses_a_rule_file_that_is_not_utf8_at_its_first_byte() {
    let dir = tempfile::tempdir().expect("tempdir");
    let latin1 = dir.path().join("latin1.fuzz");
    std::fs::write(&latin1, b"# caf\xe9\n").expect("write");
    let latin1 = latin1.to_str().expect("path");
    let (code, err) = refused(&flexnav(&["snapshot", latin1]));
    assert_eq!(code, Some(1), "{err}");
    // Named as typed: not as the snapshot would record it (relative to its
    // folder), which only a path near the current directory resembles.
    assert!(
        error_of(&err).starts_with(&format!("{latin1}:1:6: error: not UTF-8 text")),
        "{err}"
    );
}

/// A robot whose terrain pitch comes from the IR ranges (a Segway's
/// default) on a log without them is refused by `run`; `lint`, `diff`,
/// `tune` and `snapshot` replayed it on a flat terrain in silence. Each
/// now refuses it in `run`'s words, with a remedy it takes (none of them
/// has `--terrain`), and a robot without IR terrain is replayed as before.
#[test]
fn a_log_without_ir_ranges_is_refused_for_an_ir_terrain_by_every_command_that_scores_logs() {
    let dir = tempfile::tempdir().expect("tempdir");
    let (log, run_says) = refused_by_run(dir.path(), "no-ir.csv", |c| c.starts_with("ir_"));
    let what = |line: &str| {
        let (_, asked) = line.split_once(" asks for ").expect("asks for");
        asked.split_once(';').expect("a remedy").0.to_string()
    };
    assert!(
        run_says.starts_with(&format!("{log}:1: error: the robot file {ROBOT} asks for")),
        "{run_says}"
    );
    let out = each_scoring_command_refuses(dir.path(), &log, |args, says| {
        assert!(
            says.contains(":1: error: the robot file "),
            "{args:?}: {says}"
        );
        assert_eq!(what(says), what(&run_says), "{args:?}: {says}");
        assert!(says.contains("terrain = \"platform\""), "{args:?}: {says}");
    });
    let rigid = scoring_commands(&log, "rigid-4wd", &out);
    for args in &rigid {
        let ran = flexnav(args);
        assert!(!text(&ran.stderr).contains(" asks for "), "{args:?}");
        assert_ne!(ran.status.code(), Some(2), "{args:?}");
    }
    let diffed = flexnav(&rigid[1]);
    assert_eq!(diffed.status.code(), Some(0), "{}", text(&diffed.stderr));
}
