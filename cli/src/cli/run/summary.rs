//! The run's summary as printed: text or JSON, with what made it.

use super::Args;
use crate::cli::{builtin, CliError};
use flexnav_nav::trajectory::Summary;
use std::path::Path;

/// What produced a summary: so a number read later can be traced to the
/// mode, the exact ruleset (its content hash: FNV-1a 64 of the text), the
/// robot file and the binary.
pub(in crate::cli) struct Identity {
    mode: String,
    ruleset: Option<(String, String)>,
    robot: String,
}

impl Identity {
    pub(in crate::cli) fn new(
        args: &Args,
        loaded: Option<&flexnav_engine::load::Loaded>,
        rules_path: &Path,
    ) -> Identity {
        Identity {
            mode: args.mode.clone(),
            ruleset: loaded.map(|l| {
                let shown = if builtin::is_name(rules_path) {
                    format!("built-in {}", rules_path.display())
                } else {
                    rules_path.display().to_string()
                };
                let hash = flexnav_engine::snapshot::content_hash(l.source.as_bytes());
                (shown, format!("{hash:016x}"))
            }),
            robot: match &args.robot {
                Some(p) if builtin::is_name(p) => format!("built-in {}", p.display()),
                Some(p) => p.display().to_string(),
                None => "built-in segway-rmp (default)".to_string(),
            },
        }
    }

    fn text(&self) -> String {
        let rules = self
            .ruleset
            .as_ref()
            .map_or(String::new(), |(shown, hash)| {
                format!("  ruleset {shown} (fnv1a {hash})")
            });
        format!(
            "mode {}{rules}  robot {}  flexnav {}\n",
            self.mode,
            self.robot,
            env!("CARGO_PKG_VERSION")
        )
    }

    /// The summary as JSON, with only the fields the log supports: no
    /// distance without encoders, and the final error named a return
    /// error only when the truth returns to its start.
    fn json(&self, report: &flexnav_nav::trajectory::Report) -> Result<String, CliError> {
        let mut value =
            serde_json::to_value(report).map_err(|e| CliError::Usage(format!("error: {e}")))?;
        let map = value
            .as_object_mut()
            .ok_or_else(|| CliError::Usage("error: the summary is not an object".into()))?;
        if !report.has_encoders {
            map.remove("distance_m");
            map.remove("error_pct_of_distance");
        }
        if report.returns != Some(true) {
            if let Some(e) = map.remove("return_error") {
                map.insert("final_error".into(), e);
            }
            map.remove("error_pct_of_distance");
        }
        let units = units_of(map);
        map.insert("units".into(), units);
        map.insert("mode".into(), self.mode.clone().into());
        if let Some((shown, hash)) = &self.ruleset {
            map.insert("ruleset".into(), shown.clone().into());
            map.insert("ruleset_fnv1a".into(), hash.clone().into());
        }
        map.insert("robot".into(), self.robot.clone().into());
        map.insert("version".into(), env!("CARGO_PKG_VERSION").into());
        serde_json::to_string(&value).map_err(|e| CliError::Usage(format!("error: {e}")))
    }
}

/// The unit of every numeric summary field present in `map`, by name: the
/// contract's names (`final`, `return_error`, counts) carry no suffix, so
/// the JSON says each unit here instead of renaming fields other tools read.
fn units_of(map: &serde_json::Map<String, serde_json::Value>) -> serde_json::Value {
    const UNITS: [(&str, &str); 14] = [
        ("samples", "count"),
        ("duration_s", "s"),
        ("distance_m", "m"),
        ("final", "m"),
        ("rows_rejected", "count"),
        ("reloads", "count"),
        ("bias_updates", "count"),
        ("odometer_resets", "count"),
        ("return_error", "m"),
        ("final_error", "m"),
        ("error_pct_of_distance", "%"),
        ("tilt_rmse_deg", "deg"),
        ("heading_rmse_deg", "deg"),
        ("track_rmse_m", "m"),
    ];
    let units = UNITS
        .iter()
        .filter(|(field, _)| map.contains_key(*field))
        .map(|(field, unit)| (field.to_string(), serde_json::Value::from(*unit)))
        .collect();
    serde_json::Value::Object(units)
}

pub(in crate::cli) fn print_summary(
    format: &str,
    name: &str,
    summary: &Summary,
    identity: &Identity,
    to_stderr: bool,
) -> Result<u8, CliError> {
    let report = summary.report();
    if let Some((field, v)) = report.non_finite_field() {
        return Err(CliError::Invalid(format!(
            "{name}: error: the summary's `{field}` is {v}; refusing to print a non-finite summary"
        )));
    }
    let text = if format == "json" {
        format!("{}\n", identity.json(&report)?)
    } else {
        report.text() + &identity.text()
    };
    if to_stderr {
        eprint!("{text}");
    } else {
        out!("{text}");
    }
    Ok(0)
}
