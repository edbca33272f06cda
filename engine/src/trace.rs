//! Explaining one evaluation: each rule's firing strength and each output's
//! aggregated fuzzy set. Allocates; meant for people, not for the sample loop.

use crate::defuzz::aggregated_membership;
use crate::eval::{EvalError, Scratch};
use crate::model::Defuzz;
use crate::table::{RuleId, Table};

/// How one evaluation came about.
#[derive(Debug, Clone, PartialEq)]
pub struct Trace {
    /// Every input with each of its terms' degrees (the rule viewer's left side).
    pub inputs: Vec<InputTrace>,
    /// Every rule, in file order.
    pub rules: Vec<RuleTrace>,
    /// Every output, in signature order.
    pub outputs: Vec<OutputTrace>,
}

/// One input's value and each of its terms' membership degree there.
#[derive(Debug, Clone, PartialEq)]
pub struct InputTrace {
    /// Input name.
    pub name: String,
    /// The value evaluated.
    pub value: f64,
    /// `(term, degree)` in declaration order.
    pub term_degrees: Vec<(String, f64)>,
}

/// One rule's firing strength.
#[derive(Debug, Clone, PartialEq)]
pub struct RuleTrace {
    /// `R1`, or `#n` for an unlabeled rule.
    pub label: String,
    /// Weight times antecedent degree, after the block's activation method.
    pub degree: f64,
}

/// One output's activated terms, aggregated set and value.
#[derive(Debug, Clone, PartialEq)]
pub struct OutputTrace {
    /// Output name.
    pub name: String,
    /// Final value (after fallback and clamp).
    pub value: f64,
    /// Each term's combined activation degree.
    pub term_degrees: Vec<(String, f64)>,
    /// The aggregated set sampled at 101 evenly spaced points over the range
    /// (empty for weighted defuzzifiers, which have no set).
    pub set: Vec<(f64, f64)>,
}

/// Points at which a trace samples an aggregated set.
const SET_POINTS: usize = 101;

impl Table {
    /// Evaluates `inputs` and reports how the result came about.
    pub fn trace(&self, inputs: &[f64]) -> Result<Trace, EvalError> {
        let mut scratch = Scratch::new(self);
        let mut outputs = vec![0.0; self.signature.outputs.len()];
        self.eval(inputs, &mut outputs, &mut scratch)?;
        let rules = (0..self.rules.len())
            .map(|r| RuleTrace {
                label: self.rule_label(RuleId(r as u32)).to_string(),
                degree: scratch.rule_degrees[r],
            })
            .collect();
        // Function and linear terms read the current values: inputs, then outputs.
        let values: Vec<f64> = inputs.iter().chain(&outputs).copied().collect();
        let inputs = self
            .signature
            .inputs
            .iter()
            .zip(&self.info.input_terms)
            .zip(inputs)
            .map(|((port, terms), &x)| InputTrace {
                name: port.name.clone(),
                value: x,
                term_degrees: terms
                    .iter()
                    .map(|(name, shape)| (name.clone(), shape.membership(x, &values)))
                    .collect(),
            })
            .collect();
        let outputs = outputs
            .iter()
            .enumerate()
            .map(|(o, &value)| self.output_trace(o, value, &scratch))
            .collect();
        Ok(Trace {
            inputs,
            rules,
            outputs,
        })
    }

    fn output_trace(&self, o: usize, value: f64, s: &Scratch) -> OutputTrace {
        let plan = &self.outputs[o];
        let offset = plan.degree_offset as usize;
        let degrees = &s.term_degrees[offset..offset + plan.terms.len()];
        let term_degrees = self.info.term_names[o]
            .iter()
            .cloned()
            // A term no rule activated (NaN: `OutputPlan::presence`) shows 0.
            .zip(degrees.iter().map(|&d| crate::ops::fired(d)))
            .collect();
        let set = match plan.defuzz {
            Defuzz::Integral { .. } => (0..SET_POINTS)
                .map(|i| {
                    let x = plan.min + (plan.max - plan.min) * i as f64 / (SET_POINTS - 1) as f64;
                    let y = if plan.by_term() {
                        aggregated_membership(plan, x, degrees.iter().copied().enumerate())
                    } else {
                        let list = self.output_conclusions[o].iter().map(|&c| {
                            (
                                self.conclusions[c as usize].term as usize,
                                s.conclusion_degrees[c as usize],
                            )
                        });
                        aggregated_membership(plan, x, list)
                    };
                    (x, y)
                })
                .collect(),
            _ => Vec::new(),
        };
        OutputTrace {
            name: self.signature.outputs[o].name.clone(),
            value,
            term_degrees,
            set,
        }
    }
}
