//! `.fis` files through the command line: `--fis-reading`, `import`,
//! `export --to fis` refusals at the rule's line, and `eval --grid` writing
//! an FLD table that `conformance` accepts back.

mod support;

use support::{flexnav, text};

const SUGENO: &str = "tests/fixtures/fis/sugeno.fis";

#[test]
fn eval_grid_writes_an_fld_table_that_conformance_reads_back() {
    let dir = std::env::temp_dir().join(format!("flexnav-fis-grid-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    let fis = dir.join("sugeno.fis");
    std::fs::copy(support::root().join(SUGENO), &fis).expect("copy");
    let fld = dir.join("sugeno.fld");
    let (fis_s, fld_s) = (fis.to_string_lossy(), fld.to_string_lossy());
    let out = flexnav(&["eval", &fis_s, "--grid", "100", "-o", &fld_s]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    let table = std::fs::read_to_string(&fld).expect("written");
    let lines: Vec<&str> = table.lines().collect();
    assert_eq!(lines[0], "x w u v");
    // floor(sqrt(100)) = 10 values per input, the last input fastest.
    assert_eq!(lines.len(), 1 + 100);
    assert!(
        lines[1].starts_with("0.000000000 0.000000000 "),
        "{}",
        lines[1]
    );
    assert!(
        lines[2].starts_with("0.000000000 0.111111111 "),
        "{}",
        lines[2]
    );
    // The table is MATLAB's reading (the default): conformance, reading the
    // .fis as fuzzylite does, must disagree, and agree when told MATLAB's.
    let fuzzylite = flexnav(&["conformance", &dir.to_string_lossy()]);
    assert_eq!(
        fuzzylite.status.code(),
        Some(1),
        "{}",
        text(&fuzzylite.stdout)
    );
    let matlab = flexnav(&[
        "conformance",
        &dir.to_string_lossy(),
        "--fis-reading",
        "matlab",
    ]);
    assert_eq!(matlab.status.code(), Some(0), "{}", text(&matlab.stdout));
    assert!(text(&matlab.stdout).contains("1/1 engines match"));
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn import_and_export_fis_in_either_reading() {
    let matlab = flexnav(&["import", SUGENO]);
    assert_eq!(matlab.status.code(), Some(0), "{}", text(&matlab.stderr));
    assert!(text(&matlab.stdout).contains("no rule fired => 0"));
    let fuzzylite = flexnav(&["import", SUGENO, "--fis-reading", "fuzzylite"]);
    assert!(text(&fuzzylite.stdout).contains("aggregation probabilistic"));
    let back = flexnav(&["export", SUGENO, "--to", "fis"]);
    assert_eq!(back.status.code(), Some(0), "{}", text(&back.stderr));
    assert!(text(&back.stdout).contains("Type='sugeno'"));
    // Table II integrates exactly, which MATLAB cannot say.
    let refused = flexnav(&["export", "rulesets/flexnav.fuzz", "--to", "fis"]);
    assert_eq!(refused.status.code(), Some(1));
    let err = text(&refused.stderr);
    assert!(err.contains("rulesets/flexnav.fuzz: error: output `phi_tau`: `centroid(exact)` is not how MATLAB integrates"), "{err}");
    // A hedge MATLAB lacks is refused at the rule's line and column.
    let fuzz = std::env::temp_dir().join(format!("flexnav-fis-hedge-{}.fuzz", std::process::id()));
    let imported = text(&matlab.stdout).replacen(" then u is flat", " then u is very flat", 1);
    std::fs::write(&fuzz, &imported).expect("write");
    let hedged = flexnav(&["export", &fuzz.to_string_lossy(), "--to", "fis"]);
    std::fs::remove_file(&fuzz).ok();
    let line = imported
        .lines()
        .position(|l| l.contains("very flat"))
        .expect("rule")
        + 1;
    let err = text(&hedged.stderr);
    assert!(
        err.contains(&format!(
            ".fuzz:{line}:3: error: rule `#1`: its conclusion on `u` has hedge `very`"
        )),
        "{err}"
    );
    let check = flexnav(&["check", "tests/fixtures/fis/mamdani.fis"]);
    assert_eq!(check.status.code(), Some(0));
    assert!(text(&check.stderr).contains("`rampmf` is fuzzylite's membership type"));
    let quiet = flexnav(&[
        "check",
        "tests/fixtures/fis/mamdani.fis",
        "--fis-reading",
        "fuzzylite",
    ]);
    assert!(!text(&quiet.stderr).contains("fuzzylite's membership type"));
}
