//! `flexnav import` and `flexnav export`: FLL, FCL and FIS to and from `.fuzz`.

use super::CliError;
use flexnav_engine::export::{to_fcl, to_fis, to_fll, ExportOptions};
use flexnav_engine::load::{parse_warned, FisReading, Format};
use std::path::Path;

fn write(output: Option<&Path>, text: &str) -> Result<(), CliError> {
    match output {
        Some(p) => std::fs::write(p, text)
            .map_err(|e| CliError::Usage(format!("{}: error: cannot write: {e}", p.display()))),
        None => {
            out!("{text}");
            Ok(())
        }
    }
}

/// Parses and checks a rule file in any format; errors are rendered against it.
fn checked(
    path: &Path,
    format: Format,
) -> Result<(flexnav_grammar::ast::File, flexnav_engine::Model, String), CliError> {
    checked_with(path, format, |_| Vec::new())
}

/// [`checked`], with `prepare` changing the tree before the check; its
/// warnings are rendered with the checker's.
fn checked_with(
    path: &Path,
    format: Format,
    prepare: impl FnOnce(&mut flexnav_grammar::ast::File) -> Vec<flexnav_grammar::Diagnostic>,
) -> Result<(flexnav_grammar::ast::File, flexnav_engine::Model, String), CliError> {
    let (shown, source) = super::builtin::rule_text(path)?;
    let name = shown.display().to_string();
    let (mut file, mut warnings) = parse_warned(format, &source)
        .map_err(|d| CliError::Invalid(flexnav_grammar::render(&d, &name, &source)))?;
    warnings.extend(prepare(&mut file));
    let checked = flexnav_engine::check(&file);
    warnings.extend(
        checked
            .diagnostics
            .iter()
            .filter(|d| !d.is_error())
            .cloned(),
    );
    warnings.sort_by_key(|d| d.span.start);
    match checked.model {
        Some(model) => {
            eprint!("{}", flexnav_grammar::render(&warnings, &name, &source));
            Ok((file, model, source))
        }
        None => Err(CliError::Invalid(flexnav_grammar::render(
            &checked.diagnostics,
            &name,
            &source,
        ))),
    }
}

/// `reading` is how a `.fis` file is read.
pub fn import(path: &Path, output: Option<&Path>, reading: FisReading) -> Result<u8, CliError> {
    let format = Format::of(path).with_fis_reading(reading);
    if format == Format::Fuzz {
        return Err(CliError::Usage(format!(
            "{}: error: import reads .fll, .fcl or .fis files",
            path.display()
        )));
    }
    // Names `.fuzz` cannot spell are renamed (with a warning each) so that
    // the written file parses and checks; an unnamed engine takes the stem.
    let stem = path
        .file_stem()
        .map_or("engine".into(), |s| s.to_string_lossy().into_owned());
    let (file, _, source) = checked_with(path, format, |file| {
        flexnav_grammar::sanitize_names(file, &stem)
    })?;
    // Comments in the source (`#` in FLL) are carried over by position.
    let text = if Format::of(path) == Format::Fll {
        flexnav_grammar::format(&file, &source)
    } else {
        flexnav_grammar::format(&file, "")
    };
    write(output, &text)?;
    Ok(0)
}

/// `reading` is how a `.fis` source is read and, for `--to fis`, the
/// reading the written file is for.
pub fn export(
    path: &Path,
    to: &str,
    output: Option<&Path>,
    resolution: Option<usize>,
    reading: FisReading,
) -> Result<u8, CliError> {
    // The resolutions a rule file may have: a file written with another
    // would be refused by `check` itself.
    let allowed = flexnav_engine::RESOLUTIONS;
    if let Some(r) = resolution.filter(|r| !allowed.contains(r)) {
        return Err(CliError::Usage(format!(
            "error: --resolution {r}: a sampled defuzzifier takes a whole number from {} to {}",
            allowed.start(),
            allowed.end()
        )));
    }
    super::refuse_overwriting(output, &[path])?;
    let (_, model, source) = checked(path, Format::of(path).with_fis_reading(reading))?;
    let options = ExportOptions { resolution };
    let text = match to {
        "fll" => to_fll(&model, options),
        "fis" => return export_fis(path, &model, &source, output, reading),
        _ => to_fcl(&model, options),
    }
    .map_err(|e| CliError::Invalid(format!("{}: error: {e}", path.display())))?;
    write(output, &text)?;
    Ok(0)
}

/// A refusal that concerns one rule is rendered at that rule's line.
fn export_fis(
    path: &Path,
    model: &flexnav_engine::Model,
    source: &str,
    output: Option<&Path>,
    reading: FisReading,
) -> Result<u8, CliError> {
    let text = to_fis(model, reading).map_err(|e| {
        let name = path.display().to_string();
        CliError::Invalid(match e.span {
            Some(span) => {
                let d = flexnav_grammar::Diagnostic::error(span, e.message);
                flexnav_grammar::render(&[d], &name, source)
            }
            None => format!("{name}: error: {}", e.message),
        })
    })?;
    write(output, &text)?;
    Ok(0)
}
