//! The evaluator: runs a [`Table`] on one input vector, allocation-free.
//!
//! All working memory lives in a caller-owned [`Scratch`], sized from the
//! table once. The scratch also carries the previous outputs, which is the
//! only state `no rule fired => hold` needs; a fresh scratch starts with none.

use crate::defuzz;
use crate::model::Defuzz;
use crate::ops::{apply_hedge, Activation, SNorm, TNorm};
use crate::table::{BlockEntry, Instr, Literal, OutputPlan, Table};
use std::fmt;

/// Working memory for evaluating one table. Reuse it across evaluations.
#[derive(Debug, Clone)]
pub struct Scratch {
    pub(crate) values: Vec<f64>,
    pub(crate) memberships: Vec<f64>,
    pub(crate) stack: Vec<f64>,
    pub(crate) rule_degrees: Vec<f64>,
    pub(crate) selected: Vec<bool>,
    pub(crate) conclusion_degrees: Vec<f64>,
    pub(crate) term_degrees: Vec<f64>,
    pub(crate) previous: Vec<f64>,
    pub(crate) work: defuzz::Work,
    shape_key: (usize, usize, usize, usize),
}

impl Scratch {
    /// Working memory sized for `table`.
    pub fn new(table: &Table) -> Self {
        let s = table.sizes;
        Scratch {
            values: vec![f64::NAN; table.signature.inputs.len() + table.signature.outputs.len()],
            memberships: vec![0.0; table.memberships.len()],
            stack: Vec::with_capacity(s.stack),
            rule_degrees: vec![0.0; table.rules.len()],
            selected: vec![false; table.rules.len()],
            conclusion_degrees: vec![0.0; table.conclusions.len()],
            term_degrees: vec![0.0; s.degrees],
            previous: vec![f64::NAN; table.signature.outputs.len()],
            work: defuzz::Work::new(s.curve, s.breaks, s.segments, max_terms(table)),
            shape_key: key(table),
        }
    }

    /// Forgets the previous outputs (for `hold`), as after a restart.
    pub fn reset(&mut self) {
        self.previous.fill(f64::NAN);
    }

    /// The degree each rule fired with in the last evaluation, after activation.
    pub fn rule_degrees(&self) -> &[f64] {
        &self.rule_degrees
    }
}

fn max_terms(table: &Table) -> usize {
    table
        .outputs
        .iter()
        .map(|o| o.terms.len())
        .max()
        .unwrap_or(0)
}

fn key(table: &Table) -> (usize, usize, usize, usize) {
    (
        table.memberships.len(),
        table.rules.len(),
        table.conclusions.len(),
        table.sizes.degrees,
    )
}

/// Why an evaluation could not run.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum EvalError {
    /// The input slice does not match the signature.
    InputCount {
        /// What the table has.
        expected: usize,
        /// What was passed.
        found: usize,
    },
    /// The output slice does not match the signature.
    OutputCount {
        /// What the table has.
        expected: usize,
        /// What was passed.
        found: usize,
    },
}

impl fmt::Display for EvalError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            EvalError::InputCount { expected, found } => {
                write!(f, "expected {expected} inputs, got {found}")
            }
            EvalError::OutputCount { expected, found } => {
                write!(f, "expected {expected} outputs, got {found}")
            }
        }
    }
}

impl std::error::Error for EvalError {}

impl Table {
    /// Evaluates the rules for `inputs` (in signature order) into `outputs`.
    ///
    /// Allocation-free once `scratch` was made for this table; a scratch made
    /// for another table is rebuilt first (which allocates, once).
    pub fn eval(
        &self,
        inputs: &[f64],
        outputs: &mut [f64],
        scratch: &mut Scratch,
    ) -> Result<(), EvalError> {
        let (n_in, n_out) = (self.signature.inputs.len(), self.signature.outputs.len());
        if inputs.len() != n_in {
            return Err(EvalError::InputCount {
                expected: n_in,
                found: inputs.len(),
            });
        }
        if outputs.len() != n_out {
            return Err(EvalError::OutputCount {
                expected: n_out,
                found: outputs.len(),
            });
        }
        if scratch.shape_key != key(self) {
            *scratch = Scratch::new(self);
        }
        scratch.values[..n_in].copy_from_slice(inputs);
        scratch.values[n_in..].fill(f64::NAN);
        scratch.term_degrees.fill(0.0);
        for block in &self.blocks {
            self.run_block(block, scratch);
            for &o in &block.finishes {
                self.finish_output(o as usize, scratch);
            }
        }
        for &o in &self.orphans {
            self.finish_output(o as usize, scratch);
        }
        outputs.copy_from_slice(&scratch.values[n_in..]);
        Ok(())
    }

    fn run_block(&self, block: &BlockEntry, s: &mut Scratch) {
        let n_in = self.signature.inputs.len();
        for m in block.memberships.start as usize..block.memberships.end as usize {
            let slot = &self.memberships[m];
            s.memberships[m] = slot
                .shape
                .membership(s.values[slot.value.0 as usize], &s.values[..n_in]);
        }
        let rules = block.rules.start as usize..block.rules.end as usize;
        for r in rules.clone() {
            let rule = &self.rules[r];
            let degree = match &rule.literals {
                Some(l) => conjunction(
                    &self.literals[l.start as usize..l.end as usize],
                    block,
                    &s.memberships,
                ),
                None => {
                    let program =
                        &self.program[rule.program.start as usize..rule.program.end as usize];
                    run_program(program, block, &s.memberships, &mut s.stack)
                }
            };
            s.rule_degrees[r] = rule.weight * degree;
        }
        activate(
            block.activation,
            &mut s.rule_degrees[rules.clone()],
            &mut s.selected[rules.clone()],
        );
        for r in rules {
            let degree = s.rule_degrees[r];
            let rule = &self.rules[r];
            for c in rule.conclusions.start as usize..rule.conclusions.end as usize {
                let entry = &self.conclusions[c];
                let mut d = degree;
                if !entry.hedges.is_empty() {
                    d = self.hedges[entry.hedges.start as usize..entry.hedges.end as usize]
                        .iter()
                        .fold(degree, |d, h| apply_hedge(*h, d));
                }
                s.conclusion_degrees[c] = d;
                let slot = entry.degree_slot as usize;
                s.term_degrees[slot] = entry.combine.apply(s.term_degrees[slot], d);
            }
        }
    }

    fn finish_output(&self, o: usize, s: &mut Scratch) {
        let plan = &self.outputs[o];
        let raw = self.defuzzify(o, plan, s);
        let mut v = raw;
        if v.is_nan() {
            v = if plan.no_fire.hold && !s.previous[o].is_nan() {
                s.previous[o]
            } else {
                plan.no_fire.value
            };
        }
        if plan.clamp && !v.is_nan() {
            v = v.clamp(plan.min, plan.max);
        }
        s.previous[o] = v;
        s.values[self.signature.inputs.len() + o] = v;
    }

    fn defuzzify(&self, o: usize, plan: &OutputPlan, s: &mut Scratch) -> f64 {
        let offset = plan.degree_offset as usize;
        let degrees = &s.term_degrees[offset..offset + plan.terms.len()];
        match plan.defuzz {
            Defuzz::Integral { method, .. } if plan.combine == SNorm::Maximum => {
                let activations = degrees.iter().copied().enumerate();
                defuzz::integral(plan, method, activations, &mut s.work)
            }
            Defuzz::Integral { method, .. } => {
                let list = &self.output_conclusions[o];
                let activations = list.iter().map(|&c| {
                    (
                        self.conclusions[c as usize].term as usize,
                        s.conclusion_degrees[c as usize],
                    )
                });
                defuzz::integral(plan, method, activations, &mut s.work)
            }
            Defuzz::WeightedAverage(kind) => defuzz::weighted(
                plan,
                kind,
                degrees,
                &s.values[..self.signature.inputs.len()],
                true,
            ),
            Defuzz::WeightedSum(kind) => defuzz::weighted(
                plan,
                kind,
                degrees,
                &s.values[..self.signature.inputs.len()],
                false,
            ),
        }
    }
}

/// A plain conjunction of (possibly negated) memberships.
#[inline]
fn conjunction(literals: &[Literal], block: &BlockEntry, memberships: &[f64]) -> f64 {
    let value = |l: &Literal| {
        let m = memberships[l.membership.0 as usize];
        if l.negated {
            1.0 - m
        } else {
            m
        }
    };
    let mut iter = literals.iter();
    let first = iter.next().map_or(1.0, value);
    match block.and {
        TNorm::Minimum => iter.fold(first, |acc, l| {
            let v = value(l);
            if v < acc {
                v
            } else {
                acc
            }
        }),
        and => iter.fold(first, |acc, l| and.apply(acc, value(l))),
    }
}

/// Runs one antecedent program on the degree stack.
#[inline]
fn run_program(
    program: &[Instr],
    block: &BlockEntry,
    memberships: &[f64],
    stack: &mut Vec<f64>,
) -> f64 {
    stack.clear();
    for instr in program {
        match *instr {
            Instr::Load(m) => stack.push(memberships[m.0 as usize]),
            Instr::One => stack.push(1.0),
            Instr::Hedge(h) => {
                if let Some(top) = stack.last_mut() {
                    *top = apply_hedge(h, *top);
                }
            }
            Instr::And(n) => fold(stack, n as usize, |a, b| block.and.apply(a, b)),
            Instr::Or(n) => fold(stack, n as usize, |a, b| block.or.apply(a, b)),
        }
    }
    stack.pop().unwrap_or(0.0)
}

#[inline]
fn fold(stack: &mut Vec<f64>, n: usize, op: impl Fn(f64, f64) -> f64) {
    let start = stack.len() - n;
    let folded = stack[start + 1..]
        .iter()
        .fold(stack[start], |acc, &x| op(acc, x));
    stack.truncate(start);
    stack.push(folded);
}

/// Applies a block's activation method to its rules' degrees in place.
fn activate(activation: Activation, degrees: &mut [f64], selected: &mut [bool]) {
    match activation {
        Activation::General => {}
        Activation::Proportional => {
            let sum: f64 = degrees.iter().sum();
            if sum > 0.0 {
                degrees.iter_mut().for_each(|d| *d /= sum);
            }
        }
        Activation::Threshold(cmp, value) => degrees
            .iter_mut()
            .filter(|d| !cmp.holds(**d, value))
            .for_each(|d| *d = 0.0),
        Activation::First { count, threshold } => keep_in_order(degrees, count, threshold, false),
        Activation::Last { count, threshold } => keep_in_order(degrees, count, threshold, true),
        Activation::Highest(count) => keep_extreme(degrees, selected, count, true),
        Activation::Lowest(count) => keep_extreme(degrees, selected, count, false),
    }
}

fn keep_in_order(degrees: &mut [f64], count: usize, threshold: f64, from_end: bool) {
    let mut kept = 0;
    let mut visit = |d: &mut f64| {
        if kept < count && *d > 0.0 && *d >= threshold {
            kept += 1;
        } else {
            *d = 0.0;
        }
    };
    if from_end {
        degrees.iter_mut().rev().for_each(&mut visit);
    } else {
        degrees.iter_mut().for_each(&mut visit);
    }
}

/// Keeps the `count` highest (or lowest) positive degrees; ties go to the earlier rule.
fn keep_extreme(degrees: &mut [f64], selected: &mut [bool], count: usize, highest: bool) {
    selected.fill(false);
    for _ in 0..count {
        let mut best: Option<usize> = None;
        for (i, &d) in degrees.iter().enumerate() {
            if selected[i] || d <= 0.0 {
                continue;
            }
            let better = best.is_none_or(|b| {
                if highest {
                    d > degrees[b]
                } else {
                    d < degrees[b]
                }
            });
            if better {
                best = Some(i);
            }
        }
        match best {
            Some(b) => selected[b] = true,
            None => break,
        }
    }
    degrees
        .iter_mut()
        .zip(selected.iter())
        .filter(|(_, s)| !**s)
        .for_each(|(d, _)| *d = 0.0);
}
