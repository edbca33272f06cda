//! Parsing `--set NAME=VALUE` against a table's signature.

use super::CliError;
use flexnav_engine::Signature;
use flexnav_grammar::did_you_mean;

/// Applies `NAME=VALUE` settings to `values` (indexed like the inputs).
/// Returns which inputs were set. An input set twice is refused: the
/// last value won in silence, so a script that appended an override never
/// learnt which of its two values was evaluated.
pub fn apply_sets(
    sig: &Signature,
    sets: &[String],
    values: &mut [f64],
) -> Result<Vec<bool>, CliError> {
    let mut given: Vec<Option<&str>> = vec![None; sig.inputs.len()];
    for s in sets {
        let (index, v) = parse_set(sig, s)?;
        if let Some(first) = given[index] {
            return Err(CliError::Usage(format!(
                "error: --set gives input `{}` twice, `{first}` and `{s}`; give each input once",
                sig.inputs[index].name
            )));
        }
        values[index] = v;
        given[index] = Some(s);
    }
    Ok(given.iter().map(Option::is_some).collect())
}

/// One `NAME=VALUE`: the input's index and the value.
fn parse_set(sig: &Signature, s: &str) -> Result<(usize, f64), CliError> {
    let (name, value) = s
        .split_once('=')
        .ok_or_else(|| CliError::Usage(format!("error: --set expects NAME=VALUE, got `{s}`")))?;
    let index = sig
        .input(name.trim())
        .ok_or_else(|| unknown_input(sig, name.trim()))?
        .index();
    let v = parse_number(value)
        .map_err(|why| CliError::Usage(format!("error: --set {name}: {why}")))?;
    Ok((index, v))
}

/// An input value as given on the command line or in a CSV cell (`nan`
/// and `inf` spelled out included), or why it is none: digits past the
/// largest number are refused, not read as infinity.
pub fn parse_number(text: &str) -> Result<f64, String> {
    if let Some(why) = flexnav_grammar::number::out_of_range(text) {
        return Err(why);
    }
    text.trim()
        .parse()
        .map_err(|_| format!("`{text}` is not a number"))
}

/// Every input from `--set` (one input vector: `eval --set`, the rule
/// viewer); a missing one is a usage error naming all that are missing.
pub fn every_input(table: &flexnav_engine::Table, sets: &[String]) -> Result<Vec<f64>, CliError> {
    let sig = table.signature();
    let mut inputs = vec![f64::NAN; sig.inputs.len()];
    let given = apply_sets(sig, sets, &mut inputs)?;
    let missing: Vec<&str> = sig
        .inputs
        .iter()
        .zip(&given)
        .filter(|(_, g)| !**g)
        .map(|(p, _)| p.name.as_str())
        .collect();
    if !missing.is_empty() {
        return Err(CliError::Usage(format!(
            "error: no value for input(s) {}; pass --set NAME=VALUE for each",
            missing.join(", ")
        )));
    }
    Ok(inputs)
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

/// Refuses `--steps` below 2 (no grid), or whose grid over `axes` axes is
/// past `diff::GRID_MAX_POINTS` (a hundred million steps were an
/// allocation of 160 PB and an abort).
pub fn grid_within_limits(steps: usize, axes: usize) -> Result<(), CliError> {
    if steps < 2 {
        return Err(CliError::Usage("error: --steps must be at least 2".into()));
    }
    match flexnav_engine::diff::grid_points(steps, axes) {
        Some(_) => Ok(()),
        None => Err(CliError::Usage(format!(
            "error: --steps {steps} makes a grid past {} points over {axes} axes; take fewer steps",
            flexnav_engine::diff::GRID_MAX_POINTS
        ))),
    }
}
