//! The shipped rulesets and robot files, compiled into the binary, so
//! `flexnav run LOG.csv`, `flexnav experiments` and the README's commands
//! work from any directory and from an installed binary.
//!
//! A bare name (no path separator, no extension: `flexnav`, `segway-rmp`)
//! names a built-in; anything else is a path. So `./flexnav` is a file
//! called `flexnav`, and a file is never shadowed by a built-in.

use super::CliError;
use flexnav_engine::load::{compile_text, load_as, FisReading, Format, Loaded};
use flexnav_nav::robot::{Platform, Robot, Terrain};
use std::path::{Path, PathBuf};

/// Built-in rulesets: name, what it is for, text.
pub const RULESETS: &[(&str, &str, &str)] = &[
    (
        "flexnav",
        "Table II, the paper's tilt rules (Segway or rigid robot with encoders)",
        include_str!("../../../rulesets/flexnav.fuzz"),
    ),
    (
        "flexnav-imu",
        "tilt fusion for a bare strapdown MEMS IMU, and the yaw-bias rules",
        include_str!("../../../rulesets/flexnav-imu.fuzz"),
    ),
    (
        "tipper",
        "example: fuzzylite's tipper",
        include_str!("../../../rulesets/examples/tipper.fuzz"),
    ),
    (
        "sugeno_tipper",
        "example: the tipper as Takagi-Sugeno",
        include_str!("../../../rulesets/examples/sugeno_tipper.fuzz"),
    ),
    (
        "chained_dimmer",
        "example: rules reading an earlier block's output",
        include_str!("../../../rulesets/examples/chained_dimmer.fuzz"),
    ),
];

/// Built-in robot files: name, what it is, text.
pub const ROBOTS: &[(&str, &str, &str)] = &[
    (
        "segway-rmp",
        "the paper's Segway RMP with fiber-optic gyros and IR terrain sensors",
        include_str!("../../../robots/segway-rmp.toml"),
    ),
    (
        "rigid-4wd",
        "a rigid four-wheeled robot with the paper's gyros",
        include_str!("../../../robots/rigid-4wd.toml"),
    ),
    (
        "rigid-mems",
        "a rigid four-wheeled robot with a consumer MEMS IMU",
        include_str!("../../../robots/rigid-mems.toml"),
    ),
    (
        "husky",
        "Clearpath Husky with a consumer MEMS IMU (the shared outdoor drive)",
        include_str!("../../../robots/husky.toml"),
    ),
    (
        "broad-imu",
        "a bare hand-held IMU (the BROAD recordings)",
        include_str!("../../../robots/broad-imu.toml"),
    ),
];

/// Whether `path` is a bare name, which names a built-in.
pub fn is_name(path: &Path) -> bool {
    let text = path.as_os_str().to_string_lossy();
    !text.is_empty()
        && text != "-"
        && path.components().count() == 1
        && path.extension().is_none()
        && !text.contains(['/', '\\'])
}

fn find<'a>(table: &'a [(&str, &str, &str)], name: &str) -> Option<&'a str> {
    table
        .iter()
        .find(|(n, _, _)| *n == name)
        .map(|(_, _, t)| *t)
}

fn names(table: &[(&str, &str, &str)]) -> String {
    table
        .iter()
        .map(|(n, _, _)| *n)
        .collect::<Vec<_>>()
        .join(", ")
}

/// How a built-in is shown in messages: it has no file, so no directory.
fn shown(name: &str, ext: &str) -> PathBuf {
    PathBuf::from(format!("<built-in {name}>.{ext}"))
}

/// The text of a rule file or built-in ruleset, and the path messages name.
pub fn rule_text(path: &Path) -> Result<(PathBuf, String), CliError> {
    if is_name(path) {
        let name = path.to_string_lossy();
        let text = find(RULESETS, &name).ok_or_else(|| unknown("ruleset", &name, RULESETS))?;
        return Ok((shown(&name, "fuzz"), text.to_string()));
    }
    Ok((path.to_path_buf(), super::read_text(path)?))
}

/// A rule file or built-in ruleset, compiled; its warnings on stderr.
pub fn load_rules(path: &Path) -> Result<Loaded, CliError> {
    load_rules_as(path, FisReading::default())
}

/// [`load_rules`] with a `.fis` file read as `reading` says.
pub fn load_rules_as(path: &Path, reading: FisReading) -> Result<Loaded, CliError> {
    let loaded = if is_name(path) {
        let (shown, text) = rule_text(path)?;
        compile_text(&shown, text)?
    } else {
        load_as(path, Format::of(path).with_fis_reading(reading))?
    };
    eprint!("{}", loaded.warnings);
    Ok(loaded)
}

/// A robot file or built-in robot. A built-in's `rules` key names the
/// shipped ruleset of that file name, so it resolves to the built-in too.
pub fn load_robot(path: &Path) -> Result<Robot, CliError> {
    if !is_name(path) {
        let mut robot = Robot::load(path)?;
        keep_builtin_rules(path, &mut robot);
        check_sections(path, &robot)?;
        return Ok(robot);
    }
    let name = path.to_string_lossy();
    let text = find(ROBOTS, &name).ok_or_else(|| unknown("robot", &name, ROBOTS))?;
    let mut robot = Robot::from_toml(text, &shown(&name, "toml"))?;
    robot.rules = robot
        .rules
        .as_deref()
        .and_then(Path::file_stem)
        .map(|stem| PathBuf::from(stem.to_string_lossy().into_owned()));
    Ok(robot)
}

/// A bare name in a robot file's `rules` (`rules = "flexnav-imu"`) is the
/// built-in ruleset of that name, unless a file of that name lies beside
/// the robot file: `Robot::load` puts the robot's directory before it,
/// which made it a missing file for every robot path with a directory.
fn keep_builtin_rules(path: &Path, robot: &mut Robot) {
    let (Some(joined), Some(dir)) = (&robot.rules, path.parent()) else {
        return;
    };
    if let Ok(raw) = joined.strip_prefix(dir) {
        if is_name(raw) && !joined.exists() {
            robot.rules = Some(raw.to_path_buf());
        }
    }
}

/// The sections a robot's platform needs that its file leaves to the
/// defaults: warnings, except a Segway's IR geometry when its terrain pitch
/// comes from the IR sensors, whose defaults describe no real robot.
fn check_sections(path: &Path, robot: &Robot) -> Result<(), CliError> {
    let Ok(text) = std::fs::read_to_string(path) else {
        return Ok(());
    };
    let Ok(doc) = text.parse::<toml_edit::DocumentMut>() else {
        return Ok(());
    };
    let has = |key: &str| doc.get(key).is_some();
    let segway = robot.platform == Platform::Segway;
    let ir = robot.terrain.map_or(segway, |t| t == Terrain::Ir);
    if segway && ir && !has("geometry") {
        return Err(CliError::Invalid(format!(
            "{}: error: a Segway whose terrain pitch comes from the IR sensors needs their geometry: add [geometry] (H_CR, H_S, R_D, F_D; `flexnav calibrate-ir` measures them) or set terrain = \"platform\"",
            path.display()
        )));
    }
    if segway && ir {
        // A partial table took the rest from the defaults in silence, which
        // describe no real robot either.
        let geometry = doc.get("geometry").and_then(|g| g.as_table_like());
        let missing: Vec<&str> = ["H_CR", "H_S", "R_D", "F_D"]
            .into_iter()
            .filter(|k| !geometry.is_some_and(|g| g.contains_key(k)))
            .collect();
        if !missing.is_empty() {
            return Err(CliError::Invalid(format!(
                "{}: error: [geometry] lacks {}: the IR terrain pitch needs all four of H_CR, H_S, R_D, F_D (`flexnav calibrate-ir` measures them)",
                path.display(),
                missing.join(", ")
            )));
        }
    }
    let needed: &[(&str, &str)] = &[
        ("calibration", "the still window and stillness thresholds"),
        ("site", "latitude and gravity"),
    ];
    for (section, what) in needed {
        if !has(section) {
            eprintln!(
                "{}: warning: no [{section}] section: {what} take their defaults",
                path.display()
            );
        }
    }
    Ok(())
}

fn unknown(what: &str, name: &str, table: &[(&str, &str, &str)]) -> CliError {
    CliError::Usage(format!(
        "error: no built-in {what} `{name}` (built-ins: {}; a file needs a path such as ./{name}.{})",
        names(table),
        if what == "robot" { "toml" } else { "fuzz" }
    ))
}

/// `flexnav list`: the built-ins, or one built-in's text with `--print`.
pub fn list(print: Option<&str>) -> Result<u8, CliError> {
    if let Some(name) = print {
        let text = find(RULESETS, name)
            .or_else(|| find(ROBOTS, name))
            .ok_or_else(|| unknown("ruleset or robot", name, RULESETS))?;
        out!("{text}");
        return Ok(0);
    }
    outln!("built-in rulesets (--rules NAME, or NAME where a rule file is expected):");
    for (name, what, _) in RULESETS {
        outln!("  {name:<16} {what}");
    }
    outln!("built-in robots (--robot NAME):");
    for (name, what, _) in ROBOTS {
        outln!("  {name:<16} {what}");
    }
    outln!("`flexnav list --print NAME` writes one out, to edit or to read.");
    Ok(0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bare_names_are_built_ins_and_paths_are_files() {
        assert!(is_name(Path::new("flexnav")));
        assert!(is_name(Path::new("segway-rmp")));
        for path in ["./flexnav", "flexnav.fuzz", "rulesets/flexnav", "-", ""] {
            assert!(!is_name(Path::new(path)), "{path}");
        }
    }

    #[test]
    fn every_built_in_loads() {
        for (name, _, _) in RULESETS {
            assert!(load_rules(Path::new(name)).is_ok(), "{name}");
        }
        for (name, _, _) in ROBOTS {
            let robot = load_robot(Path::new(name)).unwrap_or_else(|e| panic!("{name}: {e}"));
            if let Some(rules) = &robot.rules {
                assert!(
                    load_rules(rules).is_ok(),
                    "{name}'s rules {}",
                    rules.display()
                );
            }
        }
    }
}
