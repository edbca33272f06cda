//! Binding a ruleset to the navigator by name: which table slot holds each
//! fuzzy input and output. A ruleset reads any of the inputs the navigator
//! computes (by name and unit); one whose signature does not fit is refused
//! with a message saying everything that is wrong.
//!
//! A binding remembers the stamp of the signature it was made for, and the
//! navigator evaluates only a table with that stamp: slots of one table are
//! never used to index another (see [`Navigator::bound`]).

use super::Navigator;
use crate::error::{BindError, Misfit};
use flexnav_engine::{InputId, OutputId, Port, Scratch, Signature, Table};

/// How the rules learn about linear acceleration.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum AccelInput {
    /// `ae`: the encoder acceleration of Eq. 11 (needs `odo_dist`).
    Encoder(InputId),
    /// `af`: |‖f‖ − g|, for IMU-only logs (needs `acc_z`).
    SpecificForce(InputId),
}

/// Slots of the FLEXnav inputs and outputs in a table. An input the
/// ruleset does not read is `None`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Binding {
    /// `omega_t`, deg/s (Eq. 8).
    pub omega_t: Option<InputId>,
    /// `dax`, m/s² (Eq. 9).
    pub dax: Option<InputId>,
    /// `day`, m/s² (Eq. 10).
    pub day: Option<InputId>,
    /// `ae` or `af`, m/s².
    pub accel: Option<AccelInput>,
    /// `tilt_gap`, deg: the angle between the gravity the gyro-propagated
    /// attitude predicts and the measured specific force.
    pub tilt_gap: Option<InputId>,
    /// `tilt_gap_mean`, deg: the lean of the measured gravity in nav over
    /// the last seconds (see `mean_gravity.rs`).
    pub tilt_gap_mean: Option<InputId>,
    /// `yaw_rate_wheel`, deg/s: |wheel-odometry yaw rate|.
    pub yaw_rate_wheel: Option<InputId>,
    /// `yaw_rate_gap`, deg/s: |gyro yaw rate − wheel yaw rate|.
    pub yaw_rate_gap: Option<InputId>,
    /// `phi_tau`.
    pub phi_tau: OutputId,
    /// `theta_tau`.
    pub theta_tau: OutputId,
    /// `bias_tau`, if the ruleset learns the gyro bias from the wheels.
    pub bias_tau: Option<OutputId>,
    /// [`Signature::stamp`] of the signature these slots index.
    stamp: u64,
}

const ACCEL_UNIT: &str = "m/s^2";
/// Every input the navigator computes, with its unit.
const FED: [(&str, &str); 9] = [
    ("omega_t", "deg/s"),
    ("dax", ACCEL_UNIT),
    ("day", ACCEL_UNIT),
    ("ae", ACCEL_UNIT),
    ("af", ACCEL_UNIT),
    ("tilt_gap", "deg"),
    ("tilt_gap_mean", "deg"),
    ("yaw_rate_wheel", "deg/s"),
    ("yaw_rate_gap", "deg/s"),
];

/// A unit's canonical spelling: `deg/s`, `deg/sec`, `°/s` and `degree/s`
/// are one unit, as are `m/s^2`, `m/s2`, `m/s²` and `m s^-2`. Units are
/// compared after this, so an expert's spelling is not a misfit.
pub fn normalise_unit(unit: &str) -> String {
    let compact: String = unit.chars().filter(|c| !c.is_whitespace()).collect();
    let lower = compact.to_lowercase();
    let lower = lower
        .replace('°', "deg")
        .replace("degrees", "deg")
        .replace("degree", "deg")
        .replace("sec", "s")
        .replace('²', "^2")
        .replace("s-2", "/s^2")
        .replace("m/s2", "m/s^2");
    match lower.as_str() {
        "ms^-2" | "m/s/s" => "m/s^2".to_string(),
        "deg/s" | "deg.s^-1" | "degs^-1" => "deg/s".to_string(),
        _ => lower,
    }
}

/// Other accepted spellings of a canonical unit, for a message.
fn spellings(unit: &str) -> &'static str {
    match unit {
        "deg/s" => "`deg/sec`, `°/s`, `degree/s`",
        "deg" => "`°`, `degree`, `degrees`",
        "m/s^2" => "`m/s2`, `m/s²`, `m s^-2`",
        _ => "no other way",
    }
}

impl Binding {
    /// Binds a signature, or says everything that does not fit.
    pub fn new(sig: &Signature) -> Result<Binding, BindError> {
        let mut problems = Vec::new();
        for port in &sig.inputs {
            input_misfits(port, &mut problems);
        }
        let accel = match (sig.input("ae"), sig.input("af")) {
            (Some(_), Some(_)) => {
                problems.push(misfit(
                    None,
                    "both `ae` and `af`: a ruleset reads one acceleration input".into(),
                ));
                None
            }
            (Some(i), None) => Some(AccelInput::Encoder(i)),
            (None, Some(i)) => Some(AccelInput::SpecificForce(i)),
            (None, None) => None,
        };
        let mut output = |name: &str| match sig.output(name) {
            Some(o) => {
                let port = &sig.outputs[o.index()];
                if port.min < 0.0 || port.max > 1.0 {
                    problems.push(misfit(
                        Some(name),
                        format!(
                            "output `{name}` ranges over [{}, {}]; a blending gain lies in [0, 1]",
                            port.min, port.max
                        ),
                    ));
                }
                o
            }
            None => {
                problems.push(misfit(None, format!("no output `{name}`")));
                OutputId(0)
            }
        };
        let (phi_tau, theta_tau) = (output("phi_tau"), output("theta_tau"));
        let bias_tau = sig.output("bias_tau").map(|_| output("bias_tau"));
        for port in &sig.outputs {
            if !["phi_tau", "theta_tau", "bias_tau"].contains(&port.name.as_str()) {
                problems.push(misfit(
                    Some(&port.name),
                    format!(
                        "output `{}` is not one the navigator reads (phi_tau, theta_tau, bias_tau)",
                        port.name
                    ),
                ));
            }
        }
        if !problems.is_empty() {
            return Err(BindError::Misfit { problems });
        }
        Ok(Binding {
            omega_t: sig.input("omega_t"),
            dax: sig.input("dax"),
            day: sig.input("day"),
            accel,
            tilt_gap: sig.input("tilt_gap"),
            tilt_gap_mean: sig.input("tilt_gap_mean"),
            yaw_rate_wheel: sig.input("yaw_rate_wheel"),
            yaw_rate_gap: sig.input("yaw_rate_gap"),
            phi_tau,
            theta_tau,
            bias_tau,
            stamp: sig.stamp(),
        })
    }

    /// Whether these slots index `table` (one integer compare per sample).
    pub fn fits(&self, table: &Table) -> bool {
        self.stamp == table.signature_stamp()
    }
}

/// A problem about `variable` (or the ruleset as a whole), not its unit.
fn misfit(variable: Option<&str>, message: String) -> Misfit {
    Misfit {
        variable: variable.map(str::to_string),
        unit: false,
        message,
    }
}

/// What does not fit in one input: its name, its unit, where it starts.
fn input_misfits(port: &Port, problems: &mut Vec<Misfit>) {
    let Some((name, unit)) = FED.iter().find(|(n, _)| *n == port.name) else {
        let names: Vec<&str> = FED.iter().map(|(n, _)| *n).collect();
        problems.push(misfit(
            Some(&port.name),
            format!(
                "input `{}` is not one the navigator feeds ({})",
                port.name,
                names.join(", ")
            ),
        ));
        return;
    };
    let found = port.unit.as_deref().map(str::trim).unwrap_or("");
    if normalise_unit(found) != normalise_unit(unit) {
        // An empty unit was shown as ``: say that there is none.
        let is = match found {
            "" => "has no unit".to_string(),
            _ => format!("is in `{found}`"),
        };
        problems.push(Misfit {
            variable: Some(name.to_string()),
            unit: true,
            message: format!(
                "input `{name}` {is}, the navigator feeds `{unit}` (also spelt {})",
                spellings(unit)
            ),
        });
    }
    // Every input is a magnitude: its range must start at zero.
    if port.min > 0.0 {
        problems.push(misfit(
            Some(name),
            format!(
                "input `{name}` starts at {}, but the navigator feeds magnitudes from 0",
                port.min
            ),
        ));
    }
}

impl Navigator {
    /// The rules for this sample, if they are the table the binding was
    /// made for. Another table (swapped in without [`Navigator::rebind`])
    /// counts as no table: gyro-only gains for this sample, and the sample
    /// is counted in [`Navigator::stale_table_samples`].
    pub(super) fn bound<'a>(
        &mut self,
        rules: Option<(&'a Table, &'a mut Scratch)>,
    ) -> Option<(&'a Table, &'a mut Scratch)> {
        let (table, scratch) = rules?;
        match self.binding {
            Some(b) if b.fits(table) => Some((table, scratch)),
            Some(_) => {
                self.stale_table_samples += 1;
                None
            }
            // Not flexnav mode: the gains ignore the table anyway.
            None => None,
        }
    }

    /// Samples given a table that does not match the binding (and so
    /// navigated on the gyro alone). Zero through [`crate::session::Session`],
    /// which rebinds before it swaps.
    pub fn stale_table_samples(&self) -> u64 {
        self.stale_table_samples
    }
}

#[cfg(test)]
mod tests {
    use super::normalise_unit;

    #[test]
    fn spellings_of_one_unit_are_one_unit() {
        for u in ["deg/s", "deg/sec", "°/s", "degree/s", "degrees/s", "Deg/S"] {
            assert_eq!(normalise_unit(u), "deg/s", "{u}");
        }
        for u in ["m/s^2", "m/s2", "m/s²", "m s^-2", "m/s/s"] {
            assert_eq!(normalise_unit(u), "m/s^2", "{u}");
        }
        for u in ["deg", "°", "degrees"] {
            assert_eq!(normalise_unit(u), "deg", "{u}");
        }
        assert_ne!(normalise_unit("rad/s"), "deg/s");
        assert_ne!(normalise_unit("m/s"), "m/s^2");
    }
}
