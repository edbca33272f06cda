//! Batch evaluation: many input rows through one table, [`LANES`] at a time.
//!
//! Each stage of the scalar evaluator (`eval.rs`) runs here over a group of
//! rows at once. Every per-row quantity is stored as a lane group
//! (`buf[slot * LANES + lane]`), so the inner loops are fixed-width loops
//! over `[f64; LANES]` that the compiler turns into vector instructions (and
//! `kernel.rs` compiles them once more for AVX2 and AVX-512, picked at run
//! time). Every lane does the scalar evaluator's arithmetic in the scalar
//! evaluator's order, so both agree to the last bit (`tests/batch.rs` holds
//! them to it). Where a lane form would not pay (stack programs, activation
//! other than general, weighted and non-centroid defuzzifiers) each lane is
//! handed to the scalar routines in turn.
//!
//! Rows are independent only when nothing is carried from one evaluation to
//! the next: a `hold` output, or an output term formula reading an output,
//! sees the previous row's result, and a general block whose rules read
//! output terms runs rule by rule. Such tables are evaluated row after row
//! through [`Table::eval`], in order, exactly as a loop of `eval` calls.

mod defuzz;
mod kernel;

use crate::eval::{activate, aggregate, key, nan_min, EvalError, Scratch, ScratchKey};
use crate::formula::FormulaOp;
use crate::model::{Defuzz, IntegralMethod};
use crate::ops::{activated, apply_hedge, fired, Activation, TNorm};
use crate::shape::{at_most_one, ShapeKind};
use crate::table::{BlockEntry, Instr, MembershipSlot, Table};
use defuzz::{Sub, W};

/// Rows evaluated together. Each step of the evaluation (a membership, a
/// rule, a conclusion) loads its operands from the table once per lane
/// group and loops over the lanes, so the wider the group, the less of the
/// time goes to walking the table: 32 lanes took 45 % fewer instructions
/// per row than 8 on Table II. The defuzzifiers, whose running sums are
/// held in registers, work through it eight lanes at a time.
pub const LANES: usize = 32;

/// One `f64` per lane.
type Lanes = [f64; LANES];

/// Working memory for [`Table::eval_batch`], sized from the table once.
#[derive(Debug, Clone)]
pub struct BatchScratch {
    key: ScratchKey,
    /// The last table's rows depend on earlier rows, so they were evaluated
    /// in order, one by one (set on every call from the table's facts).
    in_order: bool,
    values: Vec<f64>,
    /// The clamped input rows, row after row (what formula terms read;
    /// written only for tables with general shapes).
    rows: Vec<f64>,
    memberships: Vec<f64>,
    rule_degrees: Vec<f64>,
    conclusion_degrees: Vec<f64>,
    term_degrees: Vec<f64>,
    /// Per rule and lane, whether the block's activation (other than
    /// general) triggered it.
    selected: Vec<bool>,
    /// The sampled aggregate of a grid output, one sub-group of lanes per
    /// sample.
    curve: Vec<f64>,
    /// One lane's sampled aggregate, for the scalar statistics.
    column: Vec<f64>,
    stack: Vec<f64>,
    /// The scalar evaluator's scratch: for one lane at a time, and for
    /// tables evaluated in order.
    lane: Scratch,
}

impl BatchScratch {
    /// Working memory sized for `table`.
    pub fn new(table: &Table) -> Self {
        let n_in = table.signature.inputs.len();
        let n_values = n_in + table.signature.outputs.len();
        let samples = table
            .outputs
            .iter()
            .filter_map(|o| o.grid.as_ref().map(|g| g.xs.len()))
            .max()
            .unwrap_or(0);
        BatchScratch {
            key: key(table),
            in_order: table.facts.carries_state,
            values: vec![f64::NAN; n_values * LANES],
            rows: vec![f64::NAN; n_in * LANES],
            memberships: vec![0.0; table.memberships.len() * LANES],
            rule_degrees: vec![0.0; table.rules.len() * LANES],
            conclusion_degrees: vec![0.0; table.conclusions.len() * LANES],
            term_degrees: vec![0.0; table.sizes.degrees * LANES],
            selected: vec![false; table.rules.len() * LANES],
            curve: vec![0.0; samples * W],
            column: vec![0.0; samples],
            stack: Vec::with_capacity(table.sizes.stack),
            lane: Scratch::new(table),
        }
    }

    /// Whether this table's rows are evaluated in order, one at a time
    /// (module docs): the tables whose results depend on the rows before.
    pub fn in_order(&self) -> bool {
        self.in_order
    }

    /// The degree rule `rule` fired with, after activation, for row `row`
    /// of the last [`Table::eval_batch`] call. Only that call's last lane
    /// group is kept, so this answers for calls of at most [`LANES`] rows,
    /// and of one row for a table evaluated in order ([`Self::in_order`]);
    /// `None` for a rule or row outside that.
    pub fn rule_degree(&self, rule: usize, row: usize) -> Option<f64> {
        if self.in_order {
            return (row == 0).then(|| self.lane.rule_degrees().get(rule).copied())?;
        }
        (row < LANES)
            .then(|| self.rule_degrees.get(rule * LANES + row).copied())
            .flatten()
    }

    /// Rows per [`Table::eval_batch`] call for which [`Self::rule_degree`]
    /// answers: [`LANES`], or 1 for a table evaluated in order.
    pub fn rows_with_degrees(&self) -> usize {
        if self.in_order {
            1
        } else {
            LANES
        }
    }

    /// Forgets the previous outputs (for `hold`), as after a restart.
    pub fn reset(&mut self) {
        self.lane.reset();
    }
}

/// Whether an evaluation can see the one before it (module docs); found
/// when the table is compiled (`Facts::carries_state`).
pub(crate) fn carries_state(table: &Table) -> bool {
    let n_in = table.signature.inputs.len();
    let reads_outputs = |kind: &ShapeKind| match kind {
        ShapeKind::Function { code, .. } => crate::formula::reads_variables(code),
        ShapeKind::Linear { coefficients, .. } => coefficients.len() > n_in,
        _ => false,
    };
    table.outputs.iter().any(|o| o.no_fire.hold)
        || table.blocks.iter().any(|b| b.sequential)
        || table.outputs.iter().any(|o| {
            !matches!(o.defuzz, Defuzz::Integral { .. })
                && o.terms.iter().any(|t| reads_outputs(&t.kind))
        })
        || table.memberships.iter().any(|m| match m {
            // A term of an output, or one whose formula reads an output (a
            // term of an input may: it sees the value of the row before).
            MembershipSlot::Shape { value, shape } => {
                value.0 as usize >= n_in || formula_reads_an_output(&shape.kind, n_in)
            }
            MembershipSlot::Trapezoid { value, .. } => value.0 as usize >= n_in,
            MembershipSlot::Not(_) => false,
        })
}

/// Whether `kind` is a formula that reads a value past the `n_in` inputs.
fn formula_reads_an_output(kind: &ShapeKind, n_in: usize) -> bool {
    match kind {
        ShapeKind::Function { code, .. } => code
            .iter()
            .any(|op| matches!(op, FormulaOp::Value(i) if *i as usize >= n_in)),
        _ => false,
    }
}

/// The `N` values from `start` on, as an array (a lane group, a sub-group).
#[inline(always)]
fn at<const N: usize>(v: &[f64], start: usize) -> &[f64; N] {
    v[start..][..N].try_into().expect("the slice is N long")
}

/// [`at`], to write.
#[inline(always)]
fn at_mut<const N: usize>(v: &mut [f64], start: usize) -> &mut [f64; N] {
    (&mut v[start..][..N])
        .try_into()
        .expect("the slice is N long")
}

/// Lane group `slot`.
#[inline(always)]
fn group(v: &[f64], slot: usize) -> &Lanes {
    at(v, slot * LANES)
}

/// Lane group `slot`, to write.
#[inline(always)]
fn group_mut(v: &mut [f64], slot: usize) -> &mut Lanes {
    at_mut(v, slot * LANES)
}

/// The equality [`Table::eval_batch`] promises with [`Table::eval`]: the
/// same bits, any NaN equal to any NaN (a NaN's payload is not part of an
/// output's meaning).
pub fn same_bits(a: f64, b: f64) -> bool {
    a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan())
}

impl Table {
    /// Evaluates many input rows: `inputs` holds the rows one after another
    /// (each in signature order), `outputs` receives theirs the same way.
    ///
    /// Equal to calling [`Table::eval`] on each row in order with one
    /// scratch, to the last bit, several times faster on tables whose rows
    /// are independent (see [`BatchScratch::in_order`]). Allocation-free once
    /// `scratch` was made for this table; one made for another table is
    /// rebuilt first.
    pub fn eval_batch(
        &self,
        inputs: &[f64],
        outputs: &mut [f64],
        scratch: &mut BatchScratch,
    ) -> Result<(), EvalError> {
        let (n_in, n_out) = (self.signature.inputs.len(), self.signature.outputs.len());
        let rows = inputs
            .len()
            .checked_div(n_in)
            .unwrap_or(outputs.len() / n_out.max(1));
        if rows * n_in != inputs.len() || rows * n_out != outputs.len() {
            return Err(EvalError::Rows {
                inputs: inputs.len(),
                outputs: outputs.len(),
                per_row: (n_in, n_out),
            });
        }
        if scratch.key != key(self) {
            *scratch = BatchScratch::new(self);
        }
        scratch.in_order = self.facts.carries_state;
        if scratch.in_order {
            for r in 0..rows {
                let row_out = &mut outputs[r * n_out..(r + 1) * n_out];
                self.eval(
                    &inputs[r * n_in..(r + 1) * n_in],
                    row_out,
                    &mut scratch.lane,
                )?;
            }
            return Ok(());
        }
        for first in (0..rows).step_by(LANES) {
            let count = LANES.min(rows - first);
            let chunk_in = &inputs[first * n_in..(first + count) * n_in];
            let chunk_out = &mut outputs[first * n_out..(first + count) * n_out];
            kernel::eval_group(self, chunk_in, count, chunk_out, scratch);
        }
        // As `eval` leaves its scratch: the last row's outputs are the
        // previous ones, for a table of the same sizes that holds or reads
        // them next on this scratch.
        if let Some(last) = rows.checked_sub(1) {
            scratch
                .lane
                .previous
                .copy_from_slice(&outputs[last * n_out..rows * n_out]);
        }
        Ok(())
    }

    /// One group of up to [`LANES`] rows (padded with copies of its last row).
    #[inline(always)]
    fn eval_group(&self, inputs: &[f64], count: usize, outputs: &mut [f64], s: &mut BatchScratch) {
        let (n_in, n_out) = (self.signature.inputs.len(), self.signature.outputs.len());
        // Each input into its lane group (the last row repeated into the
        // lanes past `count`), then clamped a whole group at once.
        for (i, port) in self.signature.inputs.iter().enumerate() {
            let x = group_mut(&mut s.values, i);
            if count == LANES {
                // A whole group (all but a batch's last): a plain strided
                // copy, without the clip to the last row.
                for (x, row) in x.iter_mut().zip(inputs.chunks_exact(n_in)) {
                    *x = row[i];
                }
            } else {
                for (l, x) in x.iter_mut().enumerate() {
                    *x = inputs[l.min(count - 1) * n_in + i];
                }
            }
            if port.clamp {
                for x in x {
                    *x = x.clamp(port.min, port.max);
                }
            }
        }
        if self.facts.shape_slots {
            for l in 0..LANES {
                for i in 0..n_in {
                    s.rows[l * n_in + i] = s.values[i * LANES + l];
                }
            }
        }
        // Trapezoids of inputs without NaN are finite: then no membership
        // needs its NaN test, nor the rules their NaN-aware minimum.
        let finite = !self.facts.shape_slots && all_finite(&s.values[..n_in * LANES]);
        s.values[n_in * LANES..].fill(f64::NAN);
        if self.facts.presence {
            for (slot, &init) in self.degree_init.iter().enumerate() {
                group_mut(&mut s.term_degrees, slot).fill(init);
            }
        } else {
            s.term_degrees.fill(0.0);
        }
        for block in &self.blocks {
            if finite {
                self.run_block_lanes::<true>(block, s);
            } else {
                self.run_block_lanes::<false>(block, s);
            }
        }
        for o in 0..n_out {
            // A sampled output's loops get a function of their own
            // (`kernel::finish_output`); the others stay inline, where a
            // call would cost more than it saves.
            if self.outputs[o].grid.is_some() {
                kernel::finish_output(self, o, s);
            } else {
                self.finish_output_lanes(o, s);
            }
        }
        // (A table may have no outputs at all: then there is nothing to copy.)
        for (l, row) in outputs
            .chunks_exact_mut(n_out.max(1))
            .take(count)
            .enumerate()
        {
            for (o, v) in row.iter_mut().enumerate() {
                *v = s.values[(n_in + o) * LANES + l];
            }
        }
    }

    /// One block over the lane group. `FINITE`: every membership is known
    /// finite (see `eval_group`), so none is tested for NaN.
    #[inline(always)]
    fn run_block_lanes<const FINITE: bool>(&self, block: &BlockEntry, s: &mut BatchScratch) {
        self.memberships_lanes::<FINITE>(block, s);
        let rules = block.rules.start as usize..block.rules.end as usize;
        match &block.literal_rules {
            Some(lr) => {
                let literals = &self.literals[lr.literals.start as usize..lr.literals.end as usize];
                // A literal may read any slot computed so far (a negation's
                // source can be in an earlier block).
                let seen = &s.memberships[..block.memberships.end as usize * LANES];
                if FINITE || all_finite(seen) {
                    fire_literal_rules::<false, true>(rules.clone(), lr, literals, s);
                } else if block.plain_max {
                    fire_literal_rules::<true, true>(rules.clone(), lr, literals, s);
                } else {
                    fire_literal_rules::<true, false>(rules.clone(), lr, literals, s);
                }
            }
            None if block.plain_max => {
                for r in rules.clone() {
                    self.fire_rule_lanes::<true>(block, r, s);
                }
            }
            None => {
                for r in rules.clone() {
                    self.fire_rule_lanes::<false>(block, r, s);
                }
            }
        }
        if block.activation != Activation::General {
            let lane = &mut s.lane;
            for l in 0..LANES {
                for r in rules.clone() {
                    lane.rule_degrees[r] = s.rule_degrees[r * LANES + l];
                }
                activate(
                    block.activation,
                    &mut lane.rule_degrees[rules.clone()],
                    &mut lane.selected[rules.clone()],
                );
                for r in rules.clone() {
                    s.rule_degrees[r * LANES + l] = lane.rule_degrees[r];
                    s.selected[r * LANES + l] = lane.selected[r];
                }
            }
        }
        self.record_lanes(block, s);
        if !block.plain_max {
            // As the scalar evaluator: the degrees shown are cleared of NaN.
            for r in rules {
                for d in group_mut(&mut s.rule_degrees, r) {
                    *d = fired(*d);
                }
            }
        }
    }

    #[inline(always)]
    fn memberships_lanes<const FINITE: bool>(&self, block: &BlockEntry, s: &mut BatchScratch) {
        let n_in = self.signature.inputs.len();
        for i in block.memberships.start as usize..block.memberships.end as usize {
            match &self.memberships[i] {
                MembershipSlot::Trapezoid {
                    value,
                    points,
                    slopes,
                    height,
                } => {
                    let x = *group(&s.values, value.0 as usize);
                    let out = group_mut(&mut s.memberships, i);
                    trapezoid_lanes::<FINITE>(&x, points, slopes, *height, out);
                }
                MembershipSlot::Shape { value, shape } => {
                    for l in 0..LANES {
                        let x = s.values[value.0 as usize * LANES + l];
                        let row = &s.rows[l * n_in..(l + 1) * n_in];
                        s.memberships[i * LANES + l] = shape.membership(x, row);
                    }
                }
                MembershipSlot::Not(m) => {
                    let source = *group(&s.memberships, m.0 as usize);
                    let out = group_mut(&mut s.memberships, i);
                    for l in 0..LANES {
                        out[l] = 1.0 - source[l];
                    }
                }
            }
        }
    }

    /// A rule of a block that is not all plain conjunctions.
    #[inline(always)]
    /// `CLEAN`: the block is `plain_max`, and the degrees are cleared of
    /// NaN here; otherwise they stay raw, as the scalar `fire_rules`.
    fn fire_rule_lanes<const CLEAN: bool>(
        &self,
        block: &BlockEntry,
        r: usize,
        s: &mut BatchScratch,
    ) {
        let rule = &self.rules[r];
        let mut acc = [1.0; LANES];
        match &rule.literals {
            Some(lits) => {
                for m in &self.literals[lits.start as usize..lits.end as usize] {
                    let g = group(&s.memberships, m.0 as usize);
                    for l in 0..LANES {
                        acc[l] = match block.and {
                            TNorm::Minimum => nan_min(acc[l], g[l]),
                            and => and.apply(acc[l], g[l]),
                        };
                    }
                }
            }
            None => {
                let program = &self.program[rule.program.start as usize..rule.program.end as usize];
                for (l, a) in acc.iter_mut().enumerate() {
                    *a = run_program_lane(program, block, s, l);
                }
            }
        }
        let d = group_mut(&mut s.rule_degrees, r);
        for l in 0..LANES {
            d[l] = if CLEAN {
                fired(rule.weight * acc[l])
            } else {
                rule.weight * acc[l]
            };
        }
    }

    /// Records a block's conclusions into the per-term degrees.
    #[inline(always)]
    fn record_lanes(&self, block: &BlockEntry, s: &mut BatchScratch) {
        for c in block.conclusions.start as usize..block.conclusions.end as usize {
            let entry = &self.conclusions[c];
            let slot = group_mut(&mut s.term_degrees, entry.degree_slot as usize);
            if block.plain_max {
                // Read where it is: a copy of the group is a 256-byte move
                // per conclusion.
                *slot = lane_max(slot, group(&s.rule_degrees, entry.rule as usize));
                continue;
            }
            // As the scalar `record_conclusions`: the triggered rules only,
            // hedges on the raw degree, then `activated`.
            let mut d = *group(&s.rule_degrees, entry.rule as usize);
            let hedges = &self.hedges[entry.hedges.start as usize..entry.hedges.end as usize];
            for v in &mut d {
                *v = activated(hedges.iter().fold(*v, |v, h| apply_hedge(*h, v)));
            }
            if block.activation == Activation::General {
                for l in 0..LANES {
                    slot[l] = aggregate(entry.combine, slot[l], d[l]);
                }
            } else {
                let selected = &s.selected[entry.rule as usize * LANES..][..LANES];
                for l in 0..LANES {
                    if selected[l] {
                        slot[l] = aggregate(entry.combine, slot[l], d[l]);
                    } else {
                        d[l] = 0.0;
                    }
                }
            }
            *group_mut(&mut s.conclusion_degrees, c) = d;
        }
    }

    #[inline(always)]
    pub(super) fn finish_output_lanes(&self, o: usize, s: &mut BatchScratch) {
        let plan = &self.outputs[o];
        let mut raw = [f64::NAN; LANES];
        let degrees = &s.term_degrees;
        match (plan.defuzz, &plan.grid, &plan.pieces) {
            (Defuzz::Integral { method, .. }, Some(grid), _) if plan.by_term() => {
                for k in 0..LANES / W {
                    let buffers = (&mut s.curve[..], &mut s.column[..]);
                    let raw: &mut Sub = at_mut(&mut raw, k * W);
                    defuzz::grid(plan, grid, method, degrees, k, buffers, raw);
                }
            }
            (Defuzz::Integral { method, .. }, None, Some(pieces))
                if plan.by_term() && method == IntegralMethod::Centroid =>
            {
                defuzz::exact_centroid(plan, pieces, degrees, &mut s.lane.work, &mut raw)
            }
            _ => {
                for (l, r) in raw.iter_mut().enumerate() {
                    *r = self.defuzzify_lane(o, l, s);
                }
            }
        }
        let n_in = self.signature.inputs.len();
        let out = group_mut(&mut s.values, n_in + o);
        // Selects, not branches, so that the lanes go through as vectors:
        // the no-fire value where nothing fired, then the range (a NaN
        // no-fire value fails both comparisons and stays NaN).
        let fallback = plan.no_fire.value;
        let (lo, hi) = (plan.min, plan.max);
        for (out, &raw) in out.iter_mut().zip(&raw) {
            let v = if raw.is_nan() { fallback } else { raw };
            *out = if !plan.clamp {
                v
            } else if v < lo {
                lo
            } else if v > hi {
                hi
            } else {
                v
            };
        }
    }

    /// One lane's output through the scalar defuzzifier.
    fn defuzzify_lane(&self, o: usize, l: usize, s: &mut BatchScratch) -> f64 {
        let plan = &self.outputs[o];
        let lane = &mut s.lane;
        for (k, v) in lane.values.iter_mut().enumerate() {
            *v = s.values[k * LANES + l];
        }
        let offset = plan.degree_offset as usize;
        for t in offset..offset + plan.terms.len() {
            lane.term_degrees[t] = s.term_degrees[t * LANES + l];
        }
        for &c in &self.output_conclusions[o] {
            let c = c as usize;
            lane.conclusion_degrees[c] = s.conclusion_degrees[c * LANES + l];
        }
        self.defuzzify(o, plan, lane)
    }
}

/// The scalar `if d > slot { d } else { slot }` lane by lane. Degrees are
/// never NaN (`ops::fired`) nor -0 (weights and degrees are >= 0), and then
/// `f64::max` is the same number. The comparison form, written in place,
/// became a masked store, which stalls the next load of the same slot;
/// `max` is one vector instruction and a plain store.
#[inline(always)]
fn lane_max(slot: &Lanes, d: &Lanes) -> Lanes {
    let mut next = [0.0; LANES];
    for l in 0..LANES {
        next[l] = slot[l].max(d[l]);
    }
    next
}

/// Whether every value is finite, tested a lane group at a time without an
/// early exit: `m * 0` is ±0 for a finite `m` and NaN for an infinity or a
/// NaN, so the sums are NaN exactly when some value is not finite. An
/// `any` over the values stopped at each one and ran a scalar loop: a
/// tenth of the group's time on Table II.
#[inline(always)]
fn all_finite(values: &[f64]) -> bool {
    let mut sum = [0.0; LANES];
    for g in values.chunks_exact(LANES) {
        for l in 0..LANES {
            sum[l] += g[l] * 0.0;
        }
    }
    sum.iter().all(|s| *s == 0.0)
}

/// A block of plain conjunctions over the lane group. With `NAN` false
/// every membership read is finite (checked by the caller over the whole
/// group), so the minimum is one vector instruction and a rule's degree, a
/// finite weight times a finite number, needs no NaN test: the same numbers
/// as the NaN-aware form, which runs otherwise.
#[inline(always)]
fn fire_literal_rules<const NAN: bool, const CLEAN: bool>(
    rules: std::ops::Range<usize>,
    lr: &crate::table::LiteralRules,
    literals: &[crate::table::MembershipId],
    s: &mut BatchScratch,
) {
    let mut start = 0;
    for (r, rule) in rules.zip(&lr.rules) {
        let (end, weight) = (rule.end, rule.weight);
        let mut acc = [1.0; LANES];
        for m in &literals[start..end as usize] {
            let g = group(&s.memberships, m.0 as usize);
            for l in 0..LANES {
                acc[l] = if NAN {
                    nan_min(acc[l], g[l])
                } else if g[l] < acc[l] {
                    g[l]
                } else {
                    acc[l]
                };
            }
        }
        let d = group_mut(&mut s.rule_degrees, r);
        for l in 0..LANES {
            d[l] = if NAN && CLEAN {
                fired(weight * acc[l])
            } else {
                weight * acc[l]
            };
        }
        start = end as usize;
    }
}

/// `height * crate::shape::trapezoid_by_slopes` over a lane group, every
/// case computed and one chosen, so the loop is straight arithmetic and
/// selects that the compiler vectorises. `NO_NAN`: no lane is NaN, so none
/// is tested. A trapezoid with both ends finite, or one open end (a ramp),
/// takes a shorter form of its own; open at both ends, the general one.
#[inline(always)]
fn trapezoid_lanes<const NO_NAN: bool>(
    x: &Lanes,
    points: &[f64; 4],
    slopes: &[f64; 2],
    height: f64,
    out: &mut Lanes,
) {
    match (points[0] == f64::NEG_INFINITY, points[3] == f64::INFINITY) {
        (false, false) => {}
        (false, true) => return rising_ramp_lanes::<NO_NAN>(x, points, slopes, height, out),
        (true, false) => return falling_ramp_lanes::<NO_NAN>(x, points, slopes, height, out),
        (true, true) => return open_trapezoid_lanes::<NO_NAN>(x, points, slopes, height, out),
    }
    let (&[a, b, c, d], &[rise_slope, fall_slope]) = (points, slopes);
    for l in 0..LANES {
        let x = x[l];
        let rise = at_most_one((x - a) * rise_slope);
        let fall = at_most_one((d - x) * fall_slope);
        // At `d` itself the fall is +0, the scalar form's 0 there, so with
        // both ends finite `x < d` needs no test of its own.
        let inner = if x <= c { 1.0 } else { fall };
        let inner = if x < b { rise } else { inner };
        let v = height * if (x < a) | (x > d) { 0.0 } else { inner };
        out[l] = if !NO_NAN && x.is_nan() { f64::NAN } else { v };
    }
}

/// [`trapezoid_lanes`] open to the right (`d = inf`, `a` finite): 0 left
/// of `a`, the rise up to `b`, and 1 from there on (the scalar form's 1 on
/// the top and on the open fall alike, `x = inf` included).
#[inline(always)]
fn rising_ramp_lanes<const NO_NAN: bool>(
    x: &Lanes,
    &[a, b, _, _]: &[f64; 4],
    &[rise_slope, _]: &[f64; 2],
    height: f64,
    out: &mut Lanes,
) {
    for l in 0..LANES {
        let x = x[l];
        let rise = at_most_one((x - a) * rise_slope);
        let inner = if x < b { rise } else { 1.0 };
        let v = height * if x < a { 0.0 } else { inner };
        out[l] = if !NO_NAN && x.is_nan() { f64::NAN } else { v };
    }
}

/// [`trapezoid_lanes`] open to the left (`a = -inf`, `d` finite): 1 up to
/// `c` (the scalar form's 1 on the open rise and on the top alike), the
/// fall up to `d` (+0 at `d` itself), 0 right of it.
#[inline(always)]
fn falling_ramp_lanes<const NO_NAN: bool>(
    x: &Lanes,
    &[_, _, c, d]: &[f64; 4],
    &[_, fall_slope]: &[f64; 2],
    height: f64,
    out: &mut Lanes,
) {
    for l in 0..LANES {
        let x = x[l];
        let fall = at_most_one((d - x) * fall_slope);
        let inner = if x <= c { 1.0 } else { fall };
        let v = height * if x > d { 0.0 } else { inner };
        out[l] = if !NO_NAN && x.is_nan() { f64::NAN } else { v };
    }
}

/// [`trapezoid_lanes`] for a trapezoid open at both ends. The open-end
/// tests are the same for every lane, so they are made once (with them
/// inside, the compiler kept eight scalar copies).
#[inline(always)]
fn open_trapezoid_lanes<const NO_NAN: bool>(
    x: &Lanes,
    &[a, b, c, d]: &[f64; 4],
    &[rise_slope, fall_slope]: &[f64; 2],
    height: f64,
    out: &mut Lanes,
) {
    let (rise_open, fall_open) = (a == f64::NEG_INFINITY, d == f64::INFINITY);
    let at_d = if fall_open { 1.0 } else { 0.0 };
    for l in 0..LANES {
        let x = x[l];
        // Either product may be NaN at an open end; it is then not chosen.
        let rise = at_most_one((x - a) * rise_slope);
        let fall = at_most_one((d - x) * fall_slope);
        let rise = if rise_open { 1.0 } else { rise };
        let fall = if fall_open { 1.0 } else { fall };
        let inner = if x < d { fall } else { at_d };
        let inner = if x <= c { 1.0 } else { inner };
        let inner = if x < b { rise } else { inner };
        let v = if (x < a) | (x > d) { 0.0 } else { inner };
        let v = height * v;
        out[l] = if !NO_NAN && x.is_nan() { f64::NAN } else { v };
    }
}

/// The scalar evaluator's antecedent program, reading lane `l`.
fn run_program_lane(program: &[Instr], block: &BlockEntry, s: &mut BatchScratch, l: usize) -> f64 {
    let (memberships, degrees) = (&s.memberships, &s.term_degrees);
    crate::eval::run_program_with(
        program,
        block,
        |m| memberships[m * LANES + l],
        |slot| degrees[slot * LANES + l],
        &mut s.stack,
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lane_trapezoid_is_the_scalar_one_everywhere() {
        let shapes = [
            [0.0, 1.0, 2.0, 3.0],
            [0.0, 0.0, 2.0, 3.0],
            [0.0, 1.0, 3.0, 3.0],
            [f64::NEG_INFINITY, f64::NEG_INFINITY, 2.0, 3.0],
            [0.0, 1.0, f64::INFINITY, f64::INFINITY],
            [1.0, 1.0, 1.0, 1.0],
            [0.1, 0.3, 0.7, 0.9],
            [0.0, 0.0, 0.0, 3.0],
            [0.0, 3.0, 3.0, 3.0],
            [-2.0, -1.0, -1.0, 0.0],
            [0.0, 1e-300, 2e-300, 3e-300],
            [f64::NEG_INFINITY, 0.0, 1.0, 3.0],
            [f64::NEG_INFINITY, f64::NEG_INFINITY, 3.0, 3.0],
            [0.0, 1.0, 2.0, f64::INFINITY],
            [1.0, 1.0, f64::INFINITY, f64::INFINITY],
            [f64::NEG_INFINITY, 1.0, 2.0, f64::INFINITY],
            [
                f64::NEG_INFINITY,
                f64::NEG_INFINITY,
                f64::INFINITY,
                f64::INFINITY,
            ],
        ];
        let mut xs: Vec<f64> = (-10..=40).map(|k| k as f64 / 10.0).collect();
        xs.extend([f64::NAN, f64::INFINITY, f64::NEG_INFINITY, 1.0 - 1e-16, 3.0]);
        xs.extend([0.3 - 1e-17, 0.7 + 1e-16, 0.9 - 1e-16, 0.1 + 1e-17]);
        xs.extend([
            -1e-320, 1e-320, -0.0, 5e-301, 1.5e-300, 2.5e-300, 4e-300, -1.5, -0.5,
        ]);
        for points in shapes {
            let slopes = crate::shape::slopes(points);
            for chunk in xs.chunks(LANES) {
                let mut x = [0.5; LANES];
                x[..chunk.len()].copy_from_slice(chunk);
                let mut lanes = [0.0; LANES];
                trapezoid_lanes::<false>(&x, &points, &slopes, 0.75, &mut lanes);
                if x.iter().all(|x| !x.is_nan()) {
                    let mut no_nan = [0.0; LANES];
                    trapezoid_lanes::<true>(&x, &points, &slopes, 0.75, &mut no_nan);
                    assert_eq!(no_nan.map(f64::to_bits), lanes.map(f64::to_bits));
                }
                for (&x, lane) in x.iter().zip(lanes) {
                    let scalar = 0.75 * crate::shape::trapezoid_by_slopes(x, &points, &slopes);
                    let [a, b, c, d] = points;
                    let exact = 0.75 * crate::shape::trapezoid(x, a, b, c, d);
                    assert!(
                        lane.to_bits() == scalar.to_bits() || (lane.is_nan() && scalar.is_nan()),
                        "trapezoid({x}; {points:?}): lane {lane}, scalar {scalar}"
                    );
                    assert!(
                        (scalar - exact).abs() <= 2.0 * f64::EPSILON
                            || (scalar.is_nan() && exact.is_nan()),
                        "trapezoid({x}; {points:?}): by slopes {scalar}, by division {exact}"
                    );
                    assert!(
                        scalar <= 0.75 || scalar.is_nan(),
                        "above full height at {x}: {scalar}"
                    );
                }
            }
        }
    }
}
