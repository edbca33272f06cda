//! Points in a table's input box: the reload smoke test walks a table over
//! them, and so do the tests that compare two tables output for output, so
//! that every caller numbers the points the same way.

use crate::table::{Port, Signature};

impl Port {
    /// The value `fraction` of the way from this port's min to its max;
    /// outside [0, 1] it lies past the range (which a clamped input clips).
    pub fn at(&self, fraction: f64) -> f64 {
        self.min + (self.max - self.min) * fraction
    }
}

impl Signature {
    /// Fills `inputs` with point `k` of the grid that puts every input at
    /// each of `fractions` of its range, the first input varying fastest;
    /// `k` runs over `0..fractions.len()^inputs`. Allocation-free, so a
    /// caller can evaluate the grid point by point with one input buffer.
    pub fn grid_point(&self, fractions: &[f64], k: usize, inputs: &mut [f64]) {
        let mut rest = k;
        for (x, port) in inputs.iter_mut().zip(&self.inputs) {
            *x = port.at(fractions[rest % fractions.len()]);
            rest /= fractions.len();
        }
    }
}

/// `steps` evenly spaced fractions from 0 to 1, both ends included (at
/// least the two ends): the grid of range ends and the points between.
pub fn even_fractions(steps: usize) -> Vec<f64> {
    let steps = steps.max(2);
    (0..steps).map(|i| i as f64 / (steps - 1) as f64).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn port(name: &str, min: f64, max: f64) -> Port {
        Port {
            name: name.into(),
            unit: None,
            min,
            max,
            default: f64::NAN,
            clamp: false,
        }
    }

    #[test]
    fn grid_points_run_the_first_input_fastest_over_every_combination() {
        let sig = Signature {
            inputs: vec![port("a", 0.0, 10.0), port("b", -1.0, 1.0)],
            outputs: Vec::new(),
        };
        let fractions = even_fractions(3);
        let mut seen = Vec::new();
        let mut inputs = [0.0; 2];
        for k in 0..9 {
            sig.grid_point(&fractions, k, &mut inputs);
            seen.push(inputs);
        }
        let expected: Vec<[f64; 2]> = [-1.0, 0.0, 1.0]
            .iter()
            .flat_map(|&b| [0.0, 5.0, 10.0].map(|a| [a, b]))
            .collect();
        assert_eq!(seen, expected);
    }

    #[test]
    fn even_fractions_include_both_ends() {
        assert_eq!(even_fractions(5), [0.0, 0.25, 0.5, 0.75, 1.0]);
        assert_eq!(even_fractions(1), [0.0, 1.0]);
    }
}
