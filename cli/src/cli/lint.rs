//! `flexnav lint FILE... [--log L.csv ... --robot R.toml]`: holes in a rule
//! base as diagnostics (uncovered input stretches, contradicting rules,
//! regions where no rule fires, rules that never fire over the grid or over
//! the logs), beside the checker's warnings. Exit 0 with no findings, 1
//! with findings or a file that does not compile, 2 on I/O.

use super::scores::{read_log, replay, robot_for_logs, Log};
use super::CliError;
use flexnav_engine::lint::Firing;
use flexnav_engine::load::{parse, Format};
use flexnav_engine::Table;
use flexnav_grammar::Diagnostic;
use flexnav_nav::robot::Robot;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// The logs every file is replayed over, with their robot.
pub(super) struct Logs {
    robot: Robot,
    logs: Vec<Log>,
}

pub fn run(
    files: &[PathBuf],
    steps: Option<usize>,
    logs: &[PathBuf],
    robot: Option<&Path>,
) -> Result<u8, CliError> {
    if steps.is_some_and(|s| s < 2) {
        return Err(CliError::Usage("error: --steps must be at least 2".into()));
    }
    let logs = match robot_for_logs(robot, logs)? {
        Some((robot, file)) => Some(Logs {
            logs: logs
                .iter()
                .map(|p| read_log(p, &robot, file))
                .collect::<Result<_, _>>()?,
            robot,
        }),
        None => None,
    };
    // A file that cannot be read or replayed is reported and the rest are
    // linted ([`super::each_file`]): the first such file ended the command.
    let (mut findings, mut linted) = (0, 0);
    let status = super::each_file(files, |path| {
        let found = lint_file(path, steps, logs.as_ref())?;
        findings += found;
        linted += 1;
        Ok(u8::from(found > 0))
    });
    let plural = |n: usize, what: &str| format!("{n} {what}{}", if n == 1 { "" } else { "s" });
    // The files it could not lint are no files without findings.
    let not_linted = match files.len() - linted {
        0 => String::new(),
        n => format!(" ({n} not linted: see the errors above)"),
    };
    outln!(
        "{} in {}{not_linted}",
        plural(findings, "finding"),
        plural(linted, "file")
    );
    Ok(status)
}

/// Prints one file's findings; how many.
fn lint_file(path: &Path, steps: Option<usize>, logs: Option<&Logs>) -> Result<usize, CliError> {
    let (shown, text) = super::builtin::rule_text(path)?;
    let name = shown.display().to_string();
    let (table, mut all) = match findings(&shown, &text, steps) {
        Ok(found) => found,
        Err(diagnostics) => {
            outln!(
                "{}",
                flexnav_grammar::render(&diagnostics, &name, &text).trim_end()
            );
            return Ok(diagnostics.len());
        }
    };
    if let Some(logs) = logs {
        let table = Arc::new(table);
        for log in &logs.logs {
            all.extend(never_fired(log, &logs.robot, &table)?);
        }
        all.sort_by_key(|d| d.span.start);
    }
    if !all.is_empty() {
        outln!("{}", flexnav_grammar::render(&all, &name, &text).trim_end());
    }
    Ok(all.len())
}

/// A rule file's table and its findings over the grid with the checker's
/// warnings (in source order), or the diagnostics that stop it compiling.
pub(super) fn findings(
    path: &Path,
    text: &str,
    steps: Option<usize>,
) -> Result<(Table, Vec<Diagnostic>), Vec<Diagnostic>> {
    let file = parse(Format::of(path), text)?;
    let checked = flexnav_engine::check(&file);
    let Some(model) = checked
        .model
        .filter(|_| !flexnav_grammar::has_errors(&checked.diagnostics))
    else {
        return Err(checked.diagnostics);
    };
    let table = flexnav_engine::compile(&model);
    let mut all = checked.diagnostics;
    all.extend(flexnav_engine::lint::lint(&file, &model, &table, steps));
    all.sort_by_key(|d| d.span.start);
    Ok((table, all))
}

/// The rules that never fire over `log`: it is replayed under `table`, and
/// every sample's table inputs are evaluated again to see each rule's degree.
fn never_fired(log: &Log, robot: &Robot, table: &Arc<Table>) -> Result<Vec<Diagnostic>, CliError> {
    let mut firing = Firing::new(table);
    replay(log, robot, table, |session| {
        if let Some(inputs) = session.table_inputs() {
            firing.add(inputs);
        }
    })?;
    Ok(firing.never_fired(&format!("log {}", log.name)))
}
