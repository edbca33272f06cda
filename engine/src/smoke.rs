//! The reload smoke test: a bounded set of input points over every input's
//! range, each evaluated once; every output must be finite and in range.

use crate::{even_fractions, EvalError, Scratch, Signature, Table};

/// Most points one smoke test evaluates. A reload runs on the watcher's
/// thread between a save and the new generation going live: at about half a
/// microsecond per point for a Table II-sized table, 4096 points cost a few
/// milliseconds, well inside the 150 ms debounce. 4096 is also 2^12, 4^6
/// and 8^4, so a table of up to 12 inputs still gets every corner of its box.
pub const SMOKE_MAX_POINTS: usize = 4096;

/// Points per input of the full grid for small tables (ends and midpoint
/// included), when the cap allows that many.
const SMOKE_STEPS: usize = 5;

/// Levels per input (min, mid, max) of the sampled design a table with too
/// many inputs for any full grid gets.
const SAMPLED_LEVELS: usize = 3;

/// Which points the smoke test visits for a table with `n` inputs.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Design {
    /// Every combination of `steps` evenly spaced values per input.
    Grid { steps: usize, points: usize },
    /// `SMOKE_MAX_POINTS` points, each input at min, mid or max chosen by a
    /// fixed hash of (point, input): every input still moves over its whole
    /// range, and the all-min, all-max and all-mid points come first.
    Sampled,
}

impl Design {
    /// The densest full grid (2 to `SMOKE_STEPS` steps per input) under
    /// the cap; the point count is computed with `checked_pow`, so any
    /// number of inputs is safe.
    fn for_inputs(n: usize) -> Design {
        let exponent = u32::try_from(n).unwrap_or(u32::MAX);
        (2..=SMOKE_STEPS)
            .rev()
            .find_map(|steps| {
                let points = steps.checked_pow(exponent)?;
                (points <= SMOKE_MAX_POINTS).then_some(Design::Grid { steps, points })
            })
            .unwrap_or(Design::Sampled)
    }

    fn points(&self) -> usize {
        match *self {
            Design::Grid { points, .. } => points,
            Design::Sampled => SMOKE_MAX_POINTS,
        }
    }

    /// The values each input takes, as fractions of its range.
    fn fractions(&self) -> Vec<f64> {
        match *self {
            Design::Grid { steps, .. } => even_fractions(steps),
            Design::Sampled => even_fractions(SAMPLED_LEVELS),
        }
    }

    /// Fills `inputs` with point `k`; `fractions` is [`Design::fractions`].
    fn fill(&self, k: usize, sig: &Signature, fractions: &[f64], inputs: &mut [f64]) {
        match *self {
            Design::Grid { .. } => sig.grid_point(fractions, k, inputs),
            Design::Sampled => {
                let n = sig.inputs.len();
                for (i, (x, port)) in inputs.iter_mut().zip(&sig.inputs).enumerate() {
                    *x = port.at(fractions[sampled_level(k, i, n)]);
                }
            }
        }
    }
}

/// Point 0 is all minima, point 1 all maxima, point 2 all midpoints; the
/// rest are a splitmix64 hash of the point and input numbers.
fn sampled_level(k: usize, input: usize, inputs: usize) -> usize {
    match k {
        0 => 0,
        1 => SAMPLED_LEVELS - 1,
        2 => SAMPLED_LEVELS / 2,
        _ => {
            let seed = (k as u64)
                .wrapping_mul(inputs as u64)
                .wrapping_add(input as u64);
            (splitmix64(seed) % SAMPLED_LEVELS as u64) as usize
        }
    }
}

fn splitmix64(x: u64) -> u64 {
    let mut z = x.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// Evaluates at most [`SMOKE_MAX_POINTS`] points over every input's range
/// (a full grid while one fits, else a sampled design that still moves
/// every input); every output must be finite and inside its range.
pub fn smoke_test(table: &Table) -> Result<(), SmokeError> {
    let sig = table.signature();
    let design = Design::for_inputs(sig.inputs.len());
    let fractions = design.fractions();
    let mut scratch = Scratch::new(table);
    let mut inputs = vec![0.0; sig.inputs.len()];
    let mut outputs = vec![0.0; sig.outputs.len()];
    for k in 0..design.points() {
        design.fill(k, sig, &fractions, &mut inputs);
        table
            .eval(&inputs, &mut outputs, &mut scratch)
            .map_err(SmokeError::Eval)?;
        check_outputs(sig, &inputs, &outputs)?;
    }
    Ok(())
}

fn check_outputs(sig: &Signature, inputs: &[f64], outputs: &[f64]) -> Result<(), SmokeError> {
    let Some((v, port)) = outputs
        .iter()
        .zip(&sig.outputs)
        .find(|(v, port)| !v.is_finite() || **v < port.min || **v > port.max)
    else {
        return Ok(());
    };
    let at: Vec<String> = sig
        .inputs
        .iter()
        .zip(inputs)
        .map(|(p, x)| format!("{}={x}", p.name))
        .collect();
    Err(SmokeError::OutOfRange {
        output: port.name.clone(),
        value: *v,
        at: at.join(", "),
        min: port.min,
        max: port.max,
    })
}

/// What the smoke test found wrong with a table.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SmokeError {
    /// The table could not be evaluated at all.
    #[error("smoke test: {0}")]
    Eval(EvalError),
    /// An output non-finite or outside its range at some input point.
    #[error("smoke test: output `{output}` is {value} at {at}, outside [{min}, {max}]")]
    OutOfRange {
        /// The output's name.
        output: String,
        /// What it gave.
        value: f64,
        /// The input point, `name=value, ...`.
        at: String,
        /// Its range.
        min: f64,
        /// Its range.
        max: f64,
    },
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn no_design_exceeds_the_cap_and_small_tables_keep_a_full_grid() {
        for n in 0..=300 {
            assert!(Design::for_inputs(n).points() <= SMOKE_MAX_POINTS, "{n}");
        }
        assert_eq!(
            Design::for_inputs(2),
            Design::Grid {
                steps: 5,
                points: 25
            }
        );
        assert_eq!(
            Design::for_inputs(12),
            Design::Grid {
                steps: 2,
                points: 4096
            }
        );
        assert_eq!(Design::for_inputs(13), Design::Sampled);
    }

    #[test]
    fn the_sampled_design_moves_every_input_over_min_mid_and_max() {
        let n = 64;
        for i in 0..n {
            let mut seen = [false; SAMPLED_LEVELS];
            for k in 3..SMOKE_MAX_POINTS {
                seen[sampled_level(k, i, n)] = true;
            }
            assert_eq!(seen, [true; SAMPLED_LEVELS], "input {i}");
        }
    }
}
