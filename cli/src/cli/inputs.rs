//! Parsing `--set NAME=VALUE` against a table's signature.

use super::CliError;
use flexnav_engine::Signature;
use flexnav_grammar::did_you_mean;

/// Applies `NAME=VALUE` settings to `values` (indexed like the inputs).
/// Returns which inputs were set.
pub fn apply_sets(
    sig: &Signature,
    sets: &[String],
    values: &mut [f64],
) -> Result<Vec<bool>, CliError> {
    let mut given = vec![false; sig.inputs.len()];
    for s in sets {
        let (name, value) = s.split_once('=').ok_or_else(|| {
            CliError::Usage(format!("error: --set expects NAME=VALUE, got `{s}`"))
        })?;
        let index = sig
            .input(name.trim())
            .ok_or_else(|| unknown_input(sig, name.trim()))?
            .index();
        let v: f64 = value.trim().parse().map_err(|_| {
            CliError::Usage(format!("error: --set {name}: `{value}` is not a number"))
        })?;
        values[index] = v;
        given[index] = true;
    }
    Ok(given)
}

/// An error naming an unknown input, with a suggestion.
pub fn unknown_input(sig: &Signature, name: &str) -> CliError {
    let names: Vec<&str> = sig.inputs.iter().map(|p| p.name.as_str()).collect();
    let hint = match did_you_mean(name, names.iter().copied()) {
        Some(s) => format!("; did you mean `{s}`?"),
        None => format!("; inputs are {}", names.join(", ")),
    };
    CliError::Usage(format!("error: unknown input `{name}`{hint}"))
}

/// Formats a number so that it parses back to the same f64 (`nan`, `inf`).
pub fn number(v: f64) -> String {
    if v.is_nan() {
        "nan".to_string()
    } else {
        flexnav_grammar::format_f64(v)
    }
}
