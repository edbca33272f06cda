//! The valid range of every numeric robot-file key. TOML reads `nan`, `inf`
//! and any sign as floats, and serde takes them all; a value outside its
//! key's range would only show later as NaN output, so every violation is
//! reported at load time, all at once, each with its file, line and key.

use super::Robot;
use crate::limits::Limits;
use std::path::Path;

/// What a key accepts; every range excludes NaN and infinities.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) enum Range {
    /// A length, duration, rate or threshold that is zero only by mistake.
    Positive,
    /// A threshold where zero is meaningful (`still_*` = 0: never still).
    NonNegative,
    /// Any finite number (an angle taken modulo a turn).
    Finite,
    /// A closed interval (latitude, a blending gain).
    Within(f64, f64),
}

impl Range {
    fn admits(self, v: f64) -> bool {
        v.is_finite()
            && match self {
                Range::Positive => v > 0.0,
                Range::NonNegative => v >= 0.0,
                Range::Finite => true,
                Range::Within(lo, hi) => (lo..=hi).contains(&v),
            }
    }

    fn describe(self) -> String {
        match self {
            Range::Positive => "a finite number > 0".into(),
            Range::NonNegative => "a finite number >= 0".into(),
            Range::Finite => "a finite number".into(),
            Range::Within(lo, hi) => format!("a finite number in [{lo}, {hi}]"),
        }
    }
}

/// Every numeric key: (section, key, value, range).
fn keys(r: &Robot) -> Vec<(&'static str, &'static str, f64, Range)> {
    use Range::*;
    let (g, c, s) = (&r.geometry, &r.calibration, &r.site);
    let mut keys = vec![
        ("geometry", "H_CR", g.H_CR, Positive),
        ("geometry", "H_S", g.H_S, Positive),
        ("geometry", "R_D", g.R_D, Positive),
        ("geometry", "F_D", g.F_D, Positive),
        ("calibration", "still_window_s", c.still_window_s, Positive),
        ("calibration", "rule2_window_s", c.rule2_window_s, Positive),
        (
            "calibration",
            "still_rate_deg_s",
            c.still_rate_deg_s,
            NonNegative,
        ),
        (
            "calibration",
            "still_accel_m_s2",
            c.still_accel_m_s2,
            NonNegative,
        ),
        (
            "calibration",
            "still_speed_m_s",
            c.still_speed_m_s,
            NonNegative,
        ),
        ("site", "latitude_deg", s.latitude_deg, Within(-90.0, 90.0)),
        ("site", "gravity_m_s2", s.gravity_m_s2, Positive),
        ("site", "gain_rate_hz", s.gain_rate_hz, Positive),
        (
            "site",
            "complementary_gain",
            s.complementary_gain,
            Within(0.0, 1.0),
        ),
    ];
    if let Some(front) = g.H_S_F {
        keys.push(("geometry", "H_S_F", front, Positive));
    }
    if let Some(heading) = s.initial_heading_deg {
        keys.push(("site", "initial_heading_deg", heading, Finite));
    }
    if let Some(bias) = c.turn_on_bias_deg_s {
        keys.push(("calibration", "turn_on_bias_deg_s", bias, NonNegative));
    }
    keys.extend(limit_keys(&r.limits));
    if let Some(ros) = &r.ros {
        keys.push(("ros", "odometry_gap_s", ros.odometry_gap_s, Positive));
        keys.push(("ros", "max_lag_s", ros.max_lag_s, Positive));
    }
    if let Some(b) = &r.bias {
        keys.extend([
            ("bias", "initial_deg_s", b.initial_deg_s, Positive),
            ("bias", "calibrated_deg_s", b.calibrated_deg_s, Positive),
            (
                "bias",
                "drift_deg_s_per_sqrt_s",
                b.drift_deg_s_per_sqrt_s,
                NonNegative,
            ),
            ("bias", "wheel_deg_s", b.wheel_deg_s, Positive),
            (
                "bias",
                "wheel_correlation_s",
                b.wheel_correlation_s,
                Positive,
            ),
        ]);
    }
    keys
}

fn limit_keys(l: &Limits) -> impl Iterator<Item = (&'static str, &'static str, f64, Range)> {
    l.entries()
        .into_iter()
        .map(|(key, v)| ("limits", key, v, Range::Positive))
}

/// Every key outside its range, as `FILE:LINE: [section] key = value: must
/// be ...`, in file order.
pub(super) fn violations(robot: &Robot, text: &str, path: &Path) -> Vec<String> {
    let doc = toml_edit::ImDocument::parse(text).ok();
    let mut found: Vec<(usize, String)> = keys(robot)
        .into_iter()
        .filter(|(_, _, v, range)| !range.admits(*v))
        .map(|(section, key, v, range)| {
            let span = doc.as_ref().and_then(|d| d.get(section)?.get(key)?.span());
            match span {
                // Rendered like every other diagnostic: file:line:col, the
                // line itself and a caret under the value.
                Some(s) => {
                    let shown = text[s.clone()].trim().to_string();
                    let d = flexnav_grammar::Diagnostic::error(
                        flexnav_grammar::Span::new(s.start, s.end),
                        format!("[{section}] {key} = {shown}: must be {}", range.describe()),
                    );
                    let rendered = flexnav_grammar::render(&[d], &path.display().to_string(), text);
                    (
                        super::line_col(text, s.start).0,
                        rendered.trim_end().to_string(),
                    )
                }
                None => (
                    0,
                    format!(
                        "{}: error: [{section}] {key} = {v}: must be {}",
                        path.display(),
                        range.describe()
                    ),
                ),
            }
        })
        .collect();
    found.sort_by_key(|(line, _)| *line);
    found.into_iter().map(|(_, m)| m).collect()
}
