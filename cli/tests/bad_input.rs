//! Bad arguments and bad files given to the commands that are not `run`:
//! each is refused with what is wrong and where (exit 2 for usage and
//! unreadable files, 1 for wrong data), and what was good is not lost.

mod support;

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
