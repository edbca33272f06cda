//! `flexnav lint FILE...`: holes in a rule base as diagnostics (uncovered
//! input stretches, contradicting rules, regions where no rule fires, rules
//! that never fire), beside the checker's warnings. Exit 0 with no
//! findings, 1 with findings or a file that does not compile, 2 on I/O.

use super::CliError;
use flexnav_engine::load::{parse, Format};
use std::path::{Path, PathBuf};

pub fn run(files: &[PathBuf], steps: Option<usize>) -> Result<u8, CliError> {
    if steps.is_some_and(|s| s < 2) {
        return Err(CliError::Usage("error: --steps must be at least 2".into()));
    }
    let mut findings = 0;
    for path in files {
        findings += lint_file(path, steps)?;
    }
    outln!(
        "{findings} finding{} in {} file{}",
        if findings == 1 { "" } else { "s" },
        files.len(),
        if files.len() == 1 { "" } else { "s" }
    );
    Ok(u8::from(findings > 0))
}

/// Prints one file's findings; how many.
fn lint_file(path: &Path, steps: Option<usize>) -> Result<usize, CliError> {
    let name = path.display().to_string();
    let text = std::fs::read_to_string(path)
        .map_err(|e| CliError::Usage(format!("{name}: error: cannot read: {e}")))?;
    let file = match parse(Format::of(path), &text) {
        Ok(f) => f,
        Err(d) => {
            outln!("{}", flexnav_grammar::render(&d, &name, &text).trim_end());
            return Ok(d.len());
        }
    };
    let checked = flexnav_engine::check(&file);
    let Some(model) = checked
        .model
        .filter(|_| !flexnav_grammar::has_errors(&checked.diagnostics))
    else {
        outln!(
            "{}",
            flexnav_grammar::render(&checked.diagnostics, &name, &text).trim_end()
        );
        return Ok(checked.diagnostics.len());
    };
    let table = flexnav_engine::compile(&model);
    let mut all = checked.diagnostics;
    all.extend(flexnav_engine::lint::lint(&file, &model, &table, steps));
    all.sort_by_key(|d| d.span.start);
    if !all.is_empty() {
        outln!("{}", flexnav_grammar::render(&all, &name, &text).trim_end());
    }
    Ok(all.len())
}
