//! The evaluator: runs a [`Table`] on one input vector, allocation-free.
//!
//! All working memory lives in a caller-owned [`Scratch`], sized from the
//! table once. The scratch also carries the previous outputs, which is the
//! only state `no rule fired => hold` needs; a fresh scratch starts with none.

use crate::defuzz;
use crate::model::Defuzz;
use crate::ops::{activated, apply_hedge, fired, Activation, SNorm, TNorm};
use crate::table::{
    BlockEntry, Instr, LiteralRules, MembershipId, MembershipSlot, OutputPlan, Table,
};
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
    shape_key: ScratchKey,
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
            work: defuzz::Work::new(
                s.curve,
                s.breaks,
                s.segments,
                s.terms.max(table.conclusions.len()),
            ),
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

/// Every size a scratch is made to: a scratch whose key differs from a
/// table's is rebuilt before that table runs on it. The sizes of every
/// buffer are in it (the grid's sample count among them: a table that
/// differs from another only in its resolution needs a longer curve).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct ScratchKey {
    ports: (usize, usize),
    slots: (usize, usize, usize),
    sizes: crate::table::Sizes,
}

pub(crate) fn key(table: &Table) -> ScratchKey {
    ScratchKey {
        ports: (table.signature.inputs.len(), table.signature.outputs.len()),
        slots: (
            table.memberships.len(),
            table.rules.len(),
            table.conclusions.len(),
        ),
        sizes: table.sizes,
    }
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
    /// A batch's input and output slices do not hold the same number of
    /// whole rows.
    Rows {
        /// Input values passed.
        inputs: usize,
        /// Output slots passed.
        outputs: usize,
        /// Inputs and outputs per row.
        per_row: (usize, usize),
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
            EvalError::Rows {
                inputs,
                outputs,
                per_row: (n_in, n_out),
            } => write!(
                f,
                "{inputs} input values and {outputs} output slots are not the same number of rows of {n_in} inputs and {n_out} outputs"
            ),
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
        // Trapezoids of inputs without NaN are finite, and then the rules
        // need no NaN-aware minimum (as in the batch evaluator). Copied,
        // clamped and tested in one pass.
        let mut finite = !self.facts.shape_slots;
        let ports = &self.signature.inputs;
        for ((v, &x), port) in scratch.values[..n_in].iter_mut().zip(inputs).zip(ports) {
            *v = if port.clamp {
                x.clamp(port.min, port.max)
            } else {
                x
            };
            finite &= !v.is_nan();
        }
        // Until an output is defuzzified below, formulas that read it see its
        // previous value (as fuzzylite's do). A table that does not carry
        // state has none that reads an output (`batch::carries_state`), and
        // every output's value is written before it is read.
        if self.facts.carries_state {
            let (values, previous) = (&mut scratch.values, &scratch.previous);
            values[n_in..].copy_from_slice(previous);
        }
        if self.facts.presence {
            scratch.term_degrees.copy_from_slice(&self.degree_init);
        } else {
            scratch.term_degrees.fill(0.0);
        }
        for block in &self.blocks {
            if block.sequential {
                self.run_block_sequentially(block, scratch);
            } else {
                self.run_block(block, scratch, finite);
            }
        }
        for o in 0..n_out {
            self.finish_output(o, scratch);
        }
        outputs.copy_from_slice(&scratch.values[n_in..]);
        Ok(())
    }

    fn run_block(&self, block: &BlockEntry, s: &mut Scratch, finite: bool) {
        let (m0, m1) = (
            block.memberships.start as usize,
            block.memberships.end as usize,
        );
        compute_memberships(&self.memberships, m0..m1, &s.values, &mut s.memberships);
        let rules = block.rules.start as usize..block.rules.end as usize;
        match &block.literal_rules {
            Some(lr) => {
                let literals = &self.literals[lr.literals.start as usize..lr.literals.end as usize];
                let degrees = &mut s.rule_degrees[rules.clone()];
                let (memberships, term_degrees) = (&s.memberships, &mut s.term_degrees);
                if block.plain_max {
                    // NaN-aware minimums only where an input may be NaN.
                    let fire = if finite {
                        fire_and_record::<false>
                    } else {
                        fire_and_record::<true>
                    };
                    return fire(literals, lr, memberships, degrees, term_degrees);
                }
                if finite {
                    fire_literal_rules::<false, true>(literals, lr, memberships, degrees)
                } else {
                    fire_literal_rules::<true, false>(literals, lr, memberships, degrees)
                }
            }
            None => fire_rules(
                self,
                block,
                &s.memberships,
                &s.term_degrees,
                &mut s.stack,
                &mut s.rule_degrees[rules.clone()],
                rules.start,
            ),
        }
        let (c0, c1) = (
            block.conclusions.start as usize,
            block.conclusions.end as usize,
        );
        if block.plain_max {
            record_plain_max(
                &self.conclusions[c0..c1],
                &s.rule_degrees,
                &mut s.term_degrees,
            );
            return;
        }
        // The degrees are raw here (NaN kept): the activation and the
        // conclusions' hedges see them as fuzzylite's do.
        let general = block.activation == Activation::General;
        if !general {
            activate(
                block.activation,
                &mut s.rule_degrees[rules.clone()],
                &mut s.selected[rules.clone()],
            );
        }
        record_conclusions(
            &self.conclusions[c0..c1],
            &self.hedges,
            &s.rule_degrees,
            (!general).then_some(&s.selected[..]),
            &mut s.conclusion_degrees[c0..c1],
            &mut s.term_degrees,
        );
        for d in &mut s.rule_degrees[rules] {
            *d = fired(*d);
        }
    }

    /// Fires a general block's rules one by one, recording each rule's
    /// conclusions before the next rule reads output terms.
    fn run_block_sequentially(&self, block: &BlockEntry, s: &mut Scratch) {
        let (m0, m1) = (
            block.memberships.start as usize,
            block.memberships.end as usize,
        );
        compute_memberships(&self.memberships, m0..m1, &s.values, &mut s.memberships);
        for r in block.rules.start as usize..block.rules.end as usize {
            let rule = &self.rules[r];
            let program = &self.program[rule.program.start as usize..rule.program.end as usize];
            s.rule_degrees[r] = rule.weight
                * run_program(
                    program,
                    block,
                    &s.memberships,
                    &s.term_degrees,
                    &mut s.stack,
                );
            let (c0, c1) = (
                rule.conclusions.start as usize,
                rule.conclusions.end as usize,
            );
            record_conclusions(
                &self.conclusions[c0..c1],
                &self.hedges,
                &s.rule_degrees,
                None,
                &mut s.conclusion_degrees[c0..c1],
                &mut s.term_degrees,
            );
            s.rule_degrees[r] = fired(s.rule_degrees[r]);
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

    pub(crate) fn defuzzify(&self, o: usize, plan: &OutputPlan, s: &mut Scratch) -> f64 {
        let offset = plan.degree_offset as usize;
        let degrees = &s.term_degrees[offset..offset + plan.terms.len()];
        if let Some(pieces) = plan.exact_centroid_by_degrees() {
            return defuzz::exact_centroid_of_degrees(plan, pieces, degrees, &mut s.work);
        }
        match plan.defuzz {
            Defuzz::Integral { method, .. } if plan.by_term() => {
                let activations = degrees.iter().copied().enumerate();
                defuzz::integral(plan, method, (activations, Some(degrees)), &mut s.work)
            }
            Defuzz::Integral { method, .. } => {
                let list = &self.output_conclusions[o];
                let activations = list.iter().map(|&c| {
                    (
                        self.conclusions[c as usize].term as usize,
                        s.conclusion_degrees[c as usize],
                    )
                });
                defuzz::integral(plan, method, (activations, None), &mut s.work)
            }
            Defuzz::WeightedAverage(kind) => defuzz::weighted(plan, kind, degrees, &s.values, true),
            Defuzz::WeightedSum(kind) => defuzz::weighted(plan, kind, degrees, &s.values, false),
        }
    }
}

// The hot loops take their buffers as separate slice parameters, so the
// compiler knows they do not alias and keeps pointers in registers.

fn compute_memberships(
    slots: &[MembershipSlot],
    range: std::ops::Range<usize>,
    values: &[f64],
    out: &mut [f64],
) {
    // A formula term may read any variable: the inputs, and the outputs'
    // values from the previous evaluation (they are defuzzified after every
    // block, as in fuzzylite).
    for i in range {
        out[i] = match &slots[i] {
            MembershipSlot::Trapezoid {
                value,
                points,
                slopes,
                height,
            } => {
                height * crate::shape::trapezoid_by_slopes(values[value.0 as usize], points, slopes)
            }
            MembershipSlot::Shape { value, shape } => {
                shape.membership(values[value.0 as usize], values)
            }
            // The negated slot always comes after its source (possibly in an earlier block).
            MembershipSlot::Not(m) => 1.0 - out[m.0 as usize],
        };
    }
}

/// Rules that are all plain `min` conjunctions, in one pass over their
/// literals. `NAN` false (as in the batch evaluator's twin): every
/// membership is finite, so a plain minimum and product give the NaN-aware
/// ones' numbers. `CLEAN` false leaves the degrees raw (a NaN antecedent
/// stays NaN), for a block that is not `plain_max`: its activation and
/// hedges read them before they are cleared.
fn fire_literal_rules<const NAN: bool, const CLEAN: bool>(
    literals: &[MembershipId],
    rules: &LiteralRules,
    memberships: &[f64],
    degrees: &mut [f64],
) {
    let mut start = 0;
    for (degree, rule) in degrees.iter_mut().zip(&rules.rules) {
        let acc = literal_min::<NAN>(&literals[start..rule.end as usize], memberships);
        *degree = literal_degree::<NAN, CLEAN>(rule.weight, acc);
        start = rule.end as usize;
    }
}

/// [`fire_literal_rules`] for a `plain_max` block, each rule's conclusions
/// recorded as soon as its degree is known: the slots see the degrees in
/// the order [`record_plain_max`] gives them, without a second pass over
/// the rules and their conclusion entries. The literals are read padded
/// to the block's width where it has one ([`LiteralRules::padded`]).
fn fire_and_record<const NAN: bool>(
    literals: &[MembershipId],
    rules: &LiteralRules,
    memberships: &[f64],
    degrees: &mut [f64],
    term_degrees: &mut [f64],
) {
    let out = (degrees, term_degrees);
    match rules.width {
        1 => fire_padded::<NAN, 1>(rules, memberships, out),
        2 => fire_padded::<NAN, 2>(rules, memberships, out),
        3 => fire_padded::<NAN, 3>(rules, memberships, out),
        4 => fire_padded::<NAN, 4>(rules, memberships, out),
        _ => fire_and_record_by::<NAN>(rules, out, |r| {
            let rule = &rules.rules[r];
            literal_min::<NAN>(
                &literals[rule.start as usize..rule.end as usize],
                memberships,
            )
        }),
    }
}

/// [`fire_and_record`] over [`LiteralRules::padded`] of width `K`.
#[inline(always)]
fn fire_padded<const NAN: bool, const K: usize>(
    rules: &LiteralRules,
    memberships: &[f64],
    out: (&mut [f64], &mut [f64]),
) {
    let (padded, _) = rules.padded.as_chunks::<K>();
    fire_and_record_by::<NAN>(rules, out, |r| literal_min::<NAN>(&padded[r], memberships));
}

/// The loop of [`fire_and_record`], rule `r`'s antecedent from
/// `antecedent(r)`. A slot is never below +0 (it starts at 0 and only ever
/// takes a larger degree), so a rule that did not fire records nothing and
/// is skipped.
#[inline(always)]
fn fire_and_record_by<const NAN: bool>(
    rules: &LiteralRules,
    (degrees, term_degrees): (&mut [f64], &mut [f64]),
    antecedent: impl Fn(usize) -> f64,
) {
    let mut slots_start = 0;
    for (r, (degree, rule)) in degrees.iter_mut().zip(&rules.rules).enumerate() {
        let d = literal_degree::<NAN, true>(rule.weight, antecedent(r));
        *degree = d;
        if d > 0.0 {
            for &slot in &rules.slots[slots_start..rule.slots_end as usize] {
                raise(&mut term_degrees[slot as usize], d);
            }
        }
        slots_start = rule.slots_end as usize;
    }
}

/// The minimum of a rule's literals, from 1 (see [`fire_literal_rules`] for `NAN`).
#[inline(always)]
fn literal_min<const NAN: bool>(literals: &[MembershipId], memberships: &[f64]) -> f64 {
    let mut acc = 1.0;
    for m in literals {
        let v = memberships[m.0 as usize];
        acc = if NAN {
            nan_min(acc, v)
        } else if v < acc {
            v
        } else {
            acc
        };
    }
    acc
}

/// A literal rule's degree from its weight and antecedent (see
/// [`fire_literal_rules`] for `NAN` and `CLEAN`).
#[inline(always)]
fn literal_degree<const NAN: bool, const CLEAN: bool>(weight: f64, acc: f64) -> f64 {
    if NAN && CLEAN {
        fired(weight * acc)
    } else {
        weight * acc
    }
}

/// Fires the rules of a block; the degrees are cleared of NaN ([`fired`])
/// in a `plain_max` block, raw otherwise (see `run_block`).
fn fire_rules(
    table: &Table,
    block: &BlockEntry,
    memberships: &[f64],
    term_degrees: &[f64],
    stack: &mut Vec<f64>,
    degrees: &mut [f64],
    first: usize,
) {
    let rules = &table.rules[first..first + degrees.len()];
    for (rule, degree) in rules.iter().zip(degrees.iter_mut()) {
        let d = match &rule.literals {
            Some(l) => conjunction(
                &table.literals[l.start as usize..l.end as usize],
                block,
                memberships,
            ),
            None => run_program(
                &table.program[rule.program.start as usize..rule.program.end as usize],
                block,
                memberships,
                term_degrees,
                stack,
            ),
        };
        *degree = if block.plain_max {
            fired(rule.weight * d)
        } else {
            rule.weight * d
        };
    }
}

/// `min` that keeps a NaN membership (f64::min would drop it and let the
/// rule fire fully); `fired` then turns the NaN into "does not fire". Both
/// tests are made (`|`, not `||`), so the batch's lane loops vectorise it
/// too (the scalar code is the same either way).
#[inline(always)]
pub(crate) fn nan_min(acc: f64, v: f64) -> f64 {
    if (v < acc) | v.is_nan() {
        v
    } else {
        acc
    }
}

fn record_plain_max(
    conclusions: &[crate::table::ConclusionEntry],
    rule_degrees: &[f64],
    term_degrees: &mut [f64],
) {
    for entry in conclusions {
        raise(
            &mut term_degrees[entry.degree_slot as usize],
            rule_degrees[entry.rule as usize],
        );
    }
}

/// Max aggregation of one more degree into a term's slot (neither NaN).
#[inline(always)]
fn raise(slot: &mut f64, d: f64) {
    if d > *slot {
        *slot = d;
    }
}

/// Records the conclusions of the rules fuzzylite triggers (all, or with
/// `selected` those the activation picked; an other rule's conclusions
/// record nothing, and their degree is 0). A conclusion's degree is its
/// rule's raw degree through the hedges, then [`activated`]; a term's
/// degree is its first activation as it is (its slot NaN until then, for
/// an output with presence), then each later one aggregated into it.
pub(crate) fn record_conclusions(
    conclusions: &[crate::table::ConclusionEntry],
    hedges: &[flexnav_grammar::ast::Hedge],
    rule_degrees: &[f64],
    selected: Option<&[bool]>,
    conclusion_degrees: &mut [f64],
    term_degrees: &mut [f64],
) {
    for (entry, out) in conclusions.iter().zip(conclusion_degrees.iter_mut()) {
        if selected.is_some_and(|s| !s[entry.rule as usize]) {
            *out = 0.0;
            continue;
        }
        let mut d = rule_degrees[entry.rule as usize];
        if !entry.hedges.is_empty() {
            d = hedges[entry.hedges.start as usize..entry.hedges.end as usize]
                .iter()
                .fold(d, |d, h| apply_hedge(*h, d));
        }
        let d = activated(d);
        *out = d;
        let slot = &mut term_degrees[entry.degree_slot as usize];
        *slot = aggregate(entry.combine, *slot, d);
    }
}

/// A term's degree after one more activation `d` (both never NaN but
/// for a slot not activated yet, which takes `d` as it is).
#[inline(always)]
pub(crate) fn aggregate(combine: SNorm, slot: f64, d: f64) -> f64 {
    if slot.is_nan() {
        d
    } else {
        match combine {
            SNorm::Maximum => {
                if d > slot {
                    d
                } else {
                    slot
                }
            }
            other => activated(other.apply(slot, d)),
        }
    }
}

/// A plain conjunction of (possibly negated) memberships.
#[inline]
fn conjunction(literals: &[MembershipId], block: &BlockEntry, memberships: &[f64]) -> f64 {
    // 1 is the identity of every t-norm, so it can start the fold.
    let mut acc = 1.0;
    match block.and {
        TNorm::Minimum => {
            for m in literals {
                acc = nan_min(acc, memberships[m.0 as usize]);
            }
        }
        and => {
            for m in literals {
                acc = and.apply(acc, memberships[m.0 as usize]);
            }
        }
    }
    acc
}

/// Runs one antecedent program on the degree stack.
#[inline]
fn run_program(
    program: &[Instr],
    block: &BlockEntry,
    memberships: &[f64],
    term_degrees: &[f64],
    stack: &mut Vec<f64>,
) -> f64 {
    run_program_with(
        program,
        block,
        |m| memberships[m],
        |slot| term_degrees[slot],
        stack,
    )
}

/// [`run_program`] reading memberships and output-term degrees through
/// `membership` and `degree`: the batch evaluator runs the same program on
/// one lane of its structure-of-arrays scratch.
#[inline]
pub(crate) fn run_program_with(
    program: &[Instr],
    block: &BlockEntry,
    membership: impl Fn(usize) -> f64,
    degree: impl Fn(usize) -> f64,
    stack: &mut Vec<f64>,
) -> f64 {
    stack.clear();
    for instr in program {
        match *instr {
            Instr::Load(m) => stack.push(membership(m.0 as usize)),
            // A term no rule activated yet (NaN) reads 0.
            Instr::LoadDegree(slot) => stack.push(fired(degree(slot as usize))),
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

/// Applies a block's activation method to its rules' raw degrees (NaN
/// kept) in place: `selected` says which rules fuzzylite triggers, and the
/// others' degrees become 0. Every rule is triggered under `General`.
pub(crate) fn activate(activation: Activation, degrees: &mut [f64], selected: &mut [bool]) {
    match activation {
        Activation::General => selected.fill(true),
        Activation::Proportional => {
            // The rules above 0 (not NaN), each divided by their sum.
            let sum: f64 = degrees.iter().filter(|d| **d > 0.0).sum();
            for (d, s) in degrees.iter_mut().zip(selected.iter_mut()) {
                *s = *d > 0.0;
                *d = if *s { *d / sum } else { 0.0 };
            }
        }
        Activation::Threshold(cmp, value) => {
            for (d, s) in degrees.iter_mut().zip(selected.iter_mut()) {
                *s = cmp.holds(*d, value);
                if !*s {
                    *d = 0.0;
                }
            }
        }
        Activation::First { count, threshold } => {
            keep_in_order(degrees, selected, count, threshold, false)
        }
        Activation::Last { count, threshold } => {
            keep_in_order(degrees, selected, count, threshold, true)
        }
        Activation::Highest(count) => keep_extreme(degrees, selected, count, true),
        Activation::Lowest(count) => keep_extreme(degrees, selected, count, false),
    }
}

fn keep_in_order(
    degrees: &mut [f64],
    selected: &mut [bool],
    count: usize,
    threshold: f64,
    from_end: bool,
) {
    let mut kept = 0;
    let mut visit = |(d, s): (&mut f64, &mut bool)| {
        *s = kept < count && *d > 0.0 && *d >= threshold;
        if *s {
            kept += 1;
        } else {
            *d = 0.0;
        }
    };
    let pairs = degrees.iter_mut().zip(selected.iter_mut());
    if from_end {
        pairs.rev().for_each(&mut visit);
    } else {
        pairs.for_each(&mut visit);
    }
}

/// Keeps the `count` highest (or lowest) positive degrees; ties go to the earlier rule.
fn keep_extreme(degrees: &mut [f64], selected: &mut [bool], count: usize, highest: bool) {
    selected.fill(false);
    for _ in 0..count {
        let mut best: Option<usize> = None;
        for (i, &d) in degrees.iter().enumerate() {
            // Only degrees above 0 (a NaN is not).
            if selected[i] || d <= 0.0 || d.is_nan() {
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

#[cfg(test)]
mod tests;
