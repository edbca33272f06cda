//! Binding a ruleset to the navigator by name: which table slot holds each
//! fuzzy input and output. A ruleset whose signature or units do not fit is
//! refused with a message saying what is missing.

use flexnav_engine::Signature;

/// How the rules learn about linear acceleration.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum AccelInput {
    /// `ae`: the encoder acceleration of Eq. 11 (needs `odo_dist`).
    Encoder(usize),
    /// `af`: |‖f‖ − g|, for IMU-only logs (needs `acc_z`).
    SpecificForce(usize),
}

/// Slots of the FLEXnav inputs and outputs in a table.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Binding {
    /// `omega_t`, deg/s.
    pub omega_t: usize,
    /// `dax`, m/s².
    pub dax: usize,
    /// `day`, m/s².
    pub day: usize,
    /// `ae` or `af`, m/s².
    pub accel: AccelInput,
    /// `phi_tau`.
    pub phi_tau: usize,
    /// `theta_tau`.
    pub theta_tau: usize,
}

const ACCEL_UNIT: &str = "m/s^2";
/// Every input the navigator computes.
const FED: [&str; 5] = ["omega_t", "dax", "day", "ae", "af"];

impl Binding {
    /// Binds a signature, or says everything that does not fit.
    pub fn new(sig: &Signature) -> Result<Binding, String> {
        let mut problems = Vec::new();
        for port in &sig.inputs {
            if !FED.contains(&port.name.as_str()) {
                problems.push(format!(
                    "input `{}` is not one the navigator feeds ({})",
                    port.name,
                    FED.join(", ")
                ));
            }
        }
        if sig.input("ae").is_some() && sig.input("af").is_some() {
            problems.push("both `ae` and `af`: a ruleset reads one acceleration input".into());
        }
        let mut input = |name: &str, unit: &str| -> usize {
            match sig.input(name) {
                None => {
                    problems.push(format!("no input `{name}` [{unit}]"));
                    0
                }
                Some(i) => {
                    let port = &sig.inputs[i];
                    let found = port.unit.as_deref().unwrap_or("");
                    if found != unit {
                        problems.push(format!(
                            "input `{name}` is in `{found}`, the navigator feeds `{unit}`"
                        ));
                    }
                    // Every input is a magnitude: its range must start at zero.
                    if port.min > 0.0 {
                        problems.push(format!(
                            "input `{name}` starts at {}, but the navigator feeds magnitudes from 0",
                            port.min
                        ));
                    }
                    i
                }
            }
        };
        let omega_t = input("omega_t", "deg/s");
        let dax = input("dax", ACCEL_UNIT);
        let day = input("day", ACCEL_UNIT);
        let accel = match (sig.input("ae"), sig.input("af")) {
            (Some(_), _) => AccelInput::Encoder(input("ae", ACCEL_UNIT)),
            (None, Some(_)) => AccelInput::SpecificForce(input("af", ACCEL_UNIT)),
            (None, None) => {
                problems.push(
                    "no acceleration input: `ae` (encoder acceleration) or `af` (|‖f‖ - g|)"
                        .to_string(),
                );
                AccelInput::Encoder(0)
            }
        };
        let mut output = |name: &str| match sig.output(name) {
            Some(o) => {
                let port = &sig.outputs[o];
                if port.min < 0.0 || port.max > 1.0 {
                    problems.push(format!(
                        "output `{name}` ranges over [{}, {}]; a blending gain lies in [0, 1]",
                        port.min, port.max
                    ));
                }
                o
            }
            None => {
                problems.push(format!("no output `{name}`"));
                0
            }
        };
        let (phi_tau, theta_tau) = (output("phi_tau"), output("theta_tau"));
        if problems.is_empty() {
            Ok(Binding {
                omega_t,
                dax,
                day,
                accel,
                phi_tau,
                theta_tau,
            })
        } else {
            Err(format!(
                "the ruleset does not fit the navigator: {}",
                problems.join("; ")
            ))
        }
    }
}
