//! The flat evaluation table: immutable arrays indexed by small ids, built once
//! by the compiler and shared by reference across threads.
//!
//! What the evaluator needs per sample is laid out flat (memberships to
//! compute, a postfix program per antecedent, conclusions, per-output grids);
//! what only explains a result (labels, spans, names) sits in side tables.

use crate::model::{Defuzz, IntegralMethod, NoFire, Scheme, WeightedKind};
use crate::ops::{Activation, SNorm, TNorm};
use crate::shape::Shape;
use flexnav_grammar::ast::Hedge;
use flexnav_grammar::Span;
use std::hash::{Hash, Hasher};
use std::ops::Range;
use std::sync::OnceLock;

/// Index of a variable's value in the evaluation's value vector
/// (inputs first, then outputs).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ValueId(pub u32);

/// Index of a membership degree computed once per evaluation.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct MembershipId(pub u32);

/// Index of a rule, in file order across all blocks.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct RuleId(pub u32);

/// Position of an input in [`Signature::inputs`] and in the input slice
/// [`Table::eval`] takes; found by name with [`Signature::input`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct InputId(pub u32);

/// Position of an output in [`Signature::outputs`] and in the output slice
/// [`Table::eval`] fills; found by name with [`Signature::output`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct OutputId(pub u32);

impl InputId {
    /// The position, for indexing the input slice.
    pub fn index(self) -> usize {
        self.0 as usize
    }
}

impl OutputId {
    /// The position, for indexing the output slice.
    pub fn index(self) -> usize {
        self.0 as usize
    }
}

/// One step of an antecedent program (postfix, on a small degree stack).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Instr {
    /// Push a membership degree.
    Load(MembershipId),
    /// Push how strongly earlier rules have concluded an output term so far
    /// (a slot of the per-term degree array).
    LoadDegree(u32),
    /// Push 1 (`is any`).
    One,
    /// Replace the top of the stack with a hedge of it.
    Hedge(Hedge),
    /// Pop `n` degrees, push their conjunction.
    And(u32),
    /// Pop `n` degrees, push their disjunction.
    Or(u32),
}

/// A membership to compute once per evaluation.
#[derive(Debug, Clone, PartialEq)]
pub enum MembershipSlot {
    /// The shape of one term at one variable's value.
    Shape {
        /// Whose value.
        value: ValueId,
        /// Which shape.
        shape: Shape,
    },
    /// A triangle, trapezoid or ramp in trapezoid form (see
    /// [`crate::shape::ShapeKind::as_trapezoid`]).
    Trapezoid {
        /// Whose value.
        value: ValueId,
        /// The four points.
        points: [f64; 4],
        /// `1 / (b - a)` and `1 / (d - c)`. Both evaluators multiply by
        /// these instead of dividing by the spans: on a vector unit the two
        /// divisions cost more than the rest of the term together. The
        /// result is within an ulp of the quotient, never above 1
        /// ([`crate::shape::trapezoid_by_slopes`]).
        slopes: [f64; 2],
        /// Height.
        height: f64,
    },
    /// `1 - m` of an earlier slot: `not TERM` in a plain conjunction.
    Not(MembershipId),
}

/// A rule, flattened.
#[derive(Debug, Clone, PartialEq)]
pub struct RuleEntry {
    /// Its antecedent program in [`Table::program`].
    pub program: Range<u32>,
    /// The same antecedent as a plain conjunction of memberships (negations
    /// have slots of their own) in [`Table::literals`], when it is one: the
    /// common case, evaluated without the stack machine.
    pub literals: Option<Range<u32>>,
    /// Its conclusions in [`Table::conclusions`].
    pub conclusions: Range<u32>,
    /// Weight multiplying the antecedent degree.
    pub weight: f64,
}

/// `output is hedges term`, flattened.
#[derive(Debug, Clone, PartialEq)]
pub struct ConclusionEntry {
    /// The rule it belongs to.
    pub rule: u32,
    /// Output index.
    pub output: u32,
    /// Slot in the scratch's per-term degree array (output offset + term).
    pub degree_slot: u32,
    /// Term index within the output.
    pub term: u32,
    /// Hedges in [`Table::hedges`], applied innermost (last) first.
    pub hedges: Range<u32>,
    /// How the output combines degrees of the same term (copied from its plan).
    pub combine: SNorm,
}

/// A rule block, flattened.
#[derive(Debug, Clone, PartialEq)]
pub struct BlockEntry {
    /// Conjunction.
    pub and: TNorm,
    /// Disjunction.
    pub or: SNorm,
    /// Implication.
    pub implication: TNorm,
    /// Activation method.
    pub activation: Activation,
    /// Its rules.
    pub rules: Range<u32>,
    /// Its rules' conclusions (contiguous, in rule order).
    pub conclusions: Range<u32>,
    /// Every rule is a plain `min` conjunction: the block's literals are then
    /// `literals` and rule `r` ends at `literal_ends[r]` (relative to its start).
    pub literal_rules: Option<LiteralRules>,
    /// Every conclusion is hedge-free, combines by max into an output
    /// without presence (`OutputPlan::presence`), and the activation is
    /// general, so recording one is a single comparison (the per-conclusion
    /// degrees are then not kept) and a rule's degree is cleared of NaN
    /// when it is fired.
    pub plain_max: bool,
    /// Memberships first needed by this block, computed before it runs.
    pub memberships: Range<u32>,
    /// Some rule reads an output term and activation is general: rules then
    /// fire one at a time, each seeing the conclusions of the rules before it.
    pub sequential: bool,
}

/// A block whose rules are all plain `min` conjunctions, laid out for one tight loop.
#[derive(Debug, Clone, PartialEq)]
pub struct LiteralRules {
    /// The block's literals in [`Table::literals`].
    pub literals: Range<u32>,
    /// The rules in order: one record each, so the loop walks one array.
    pub rules: Vec<LiteralRule>,
    /// The degree slot of each of the block's conclusions, in order: what
    /// a `plain_max` block records into, without the conclusion entries.
    pub slots: Vec<u32>,
    /// When no rule has more than [`PADDED_WIDTH`] literals: the most any
    /// has, and every rule's literals padded to it by repeating its last
    /// (a minimum with a value already in it is that minimum, to the bit,
    /// NaN included), `width` per rule. A fixed count is a loop the
    /// compiler unrolls, without the per-rule bounds and the loop control
    /// the varying counts cost; 0 and empty otherwise.
    pub width: usize,
    /// The padded literals.
    pub padded: Vec<MembershipId>,
}

/// The most literals a rule of [`LiteralRules::padded`] may have: Table
/// II's rules have 1 to 3.
pub const PADDED_WIDTH: usize = 4;

/// One rule of [`LiteralRules`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LiteralRule {
    /// Where its literals start, relative to `LiteralRules::literals.start`.
    pub start: u32,
    /// Where its literals end, relative to `LiteralRules::literals.start`.
    pub end: u32,
    /// Where its conclusions' slots end in `LiteralRules::slots`.
    pub slots_end: u32,
    /// Its weight.
    pub weight: f64,
}

/// How an output turns its term degrees into a value.
#[derive(Debug, Clone, PartialEq)]
pub struct OutputPlan {
    /// The defuzzifier.
    pub defuzz: Defuzz,
    /// How degrees of the same term combine.
    pub combine: SNorm,
    /// Implication of the (last) block that writes the output.
    pub implication: TNorm,
    /// The output's terms.
    pub terms: Vec<Shape>,
    /// Whether a term's degree slot tells a term no rule activated (NaN)
    /// from one activated at some degree, as fuzzylite's list of activated
    /// terms does: a weighted output defuzzifies the activated terms only,
    /// and a term's first activation is its degree as it is, not combined
    /// with 0. Not for an integral output read by term
    /// ([`OutputPlan::by_term`]), where an absent term and one at 0 give the
    /// same set (and its degrees are read as they are by the grid and the
    /// exact centroid).
    pub presence: bool,
    /// Offset of its terms in the per-term degree array.
    pub degree_offset: u32,
    /// Range.
    pub min: f64,
    /// Range.
    pub max: f64,
    /// Fallback when no rule fired.
    pub no_fire: NoFire,
    /// Clip to the range.
    pub clamp: bool,
    /// Precomputed sampling for grid schemes.
    pub grid: Option<Grid>,
    /// Precomputed pieces for the exact scheme.
    pub pieces: Option<Pieces>,
}

impl OutputPlan {
    /// The pieces of an exact centroid read from one degree per term
    /// ([`OutputPlan::by_term`]), which
    /// `defuzz::integral` integrates from the term degrees
    /// (`defuzz::exact_centroid_of_degrees`): the evaluator calls it
    /// directly, without that dispatch (Table II's outputs, twice a sample).
    #[inline]
    pub(crate) fn exact_centroid_by_degrees(&self) -> Option<&Pieces> {
        // Pieces first: a sampled output (no pieces) pays one test.
        let pieces = self.pieces.as_ref()?;
        match self.defuzz {
            Defuzz::Integral {
                method: IntegralMethod::Centroid,
                ..
            } if self.by_term() && self.grid.is_none() => Some(pieces),
            _ => None,
        }
    }

    /// An integral output's set is read from one degree per term
    /// ([`crate::ops::by_term`]), not from its list of activations.
    #[inline]
    pub(crate) fn by_term(&self) -> bool {
        crate::ops::by_term(self.combine, self.implication)
    }
}

/// A sampled output range: sample positions and each term's membership there.
#[derive(Debug, Clone, PartialEq)]
pub struct Grid {
    /// Sample positions.
    pub xs: Vec<f64>,
    /// `memberships[t * xs.len() + i]` is term `t` at `xs[i]`.
    pub memberships: Vec<f64>,
    /// Per term, the sample indices `lo..hi` outside which it is zero.
    pub support: Vec<(u32, u32)>,
    /// Every membership is a finite number >= +0 (no formula term gave NaN,
    /// an infinity, -0 or a negative value). Then a term with degree 0 adds
    /// nothing under min or product implication and max aggregation (`0 *
    /// inf` would be NaN), so the batch path adds every lane without a
    /// per-lane test.
    pub plain: bool,
    /// The samples where at least one term is nonzero, cut into runs of
    /// samples that have the same nonzero terms: the sampled centroid of
    /// the batch path visits only these terms at these samples.
    pub runs: Vec<SampleRun>,
    /// The terms of every run, `runs[k].terms` indexing into it.
    pub run_terms: Vec<u32>,
    /// The lines of the runs that are one linear term ([`SampleRun::line`]),
    /// on plain grids only.
    pub lines: Vec<SampleLine>,
}

/// A run of `m` samples where one term alone is nonzero and linear: its
/// memberships are `a + b * j` at positions `x0 + h * j`, `j = 0..m`, taken
/// from the end where the membership is smallest (so `b >= 0`). Under min
/// implication a degree `d` then leaves the first `k` samples as they are
/// (they are not above `d`) and clips the others to `d`, and the run's area
/// and moment are polynomials in `k` (see `sampled.rs`): a few operations
/// for the whole run, where adding its samples took four per sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SampleLine {
    /// Samples.
    pub m: f64,
    /// The smallest membership.
    pub a: f64,
    /// The membership's step from sample to sample, >= 0.
    pub b: f64,
    /// `1 / b` (infinite on a flat run).
    pub inv_b: f64,
    /// The position of the sample with the smallest membership.
    pub x0: f64,
    /// The position's step from sample to sample (negative where the
    /// membership falls along the grid).
    pub h: f64,
    /// The area and the moment of the whole run at full degree, the
    /// polynomials at `k = m` (what product implication scales).
    pub whole: (f64, f64),
}

/// Consecutive grid samples `lo..hi` where exactly the terms
/// `Grid::run_terms[terms]` are nonzero.
#[derive(Debug, Clone, PartialEq)]
pub struct SampleRun {
    /// First sample.
    pub lo: u32,
    /// One past the last sample.
    pub hi: u32,
    /// Its nonzero terms in [`Grid::run_terms`], ascending.
    pub terms: Range<u32>,
    /// Its line in [`Grid::lines`], if it has one term and that term is
    /// linear over it.
    pub line: Option<u32>,
}

/// The output range cut at every term knot, with each term linear in between.
#[derive(Debug, Clone, PartialEq)]
pub struct Pieces {
    /// Knots from range min to range max.
    pub knots: Vec<f64>,
    /// `lines[j * terms + t]` is term `t`'s (left, right) limit on interval `j`.
    pub lines: Vec<(f64, f64)>,
    /// `runs[j * terms + t]`: the interval's width over the line's rise
    /// ([`crate::defuzz::run_per_rise`]), so that where a clip level
    /// crosses the line is a product, not a division per evaluation.
    pub runs: Vec<f64>,
    /// Per term, the intervals `j0..j1` outside which it is zero.
    pub spans: Vec<(u32, u32)>,
    /// Per interval, whether more than one term is nonzero on it.
    pub shared: Vec<bool>,
    /// The shared intervals, ascending.
    pub shared_list: Vec<u32>,
    /// Every term's intervals that no other term shares, term after term,
    /// each ascending, with what the exact centroid reads of them: term `t`'s
    /// are `lone[lone_spans[t].0..lone_spans[t].1]` ([`Pieces::lone_of`]).
    /// The centroid then walks a term's own pieces instead of testing and
    /// indexing every interval of its span.
    pub lone: Vec<LonePiece>,
    /// Per term, its range in [`Pieces::lone`].
    pub lone_spans: Vec<(u32, u32)>,
}

/// One term alone on one interval: the interval, the term's line on it
/// and its run per rise ([`Pieces::runs`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LonePiece {
    /// The interval's left knot.
    pub xa: f64,
    /// The interval's right knot.
    pub xb: f64,
    /// The term's (left, right) limit on it.
    pub line: (f64, f64),
    /// Its run per rise.
    pub run: f64,
}

impl Pieces {
    /// Term `t`'s lone pieces, ascending.
    #[inline]
    pub fn lone_of(&self, t: usize) -> &[LonePiece] {
        let (a, b) = self.lone_spans[t];
        &self.lone[a as usize..b as usize]
    }
}

/// Names, order, units and ranges of a table's inputs and outputs: what a
/// caller binds to, and what a reload must keep.
#[derive(Debug, Clone, PartialEq)]
pub struct Signature {
    /// Inputs in order.
    pub inputs: Vec<Port>,
    /// Outputs in order.
    pub outputs: Vec<Port>,
}

/// One input or output of a table.
#[derive(Debug, Clone, PartialEq)]
pub struct Port {
    /// Name.
    pub name: String,
    /// Unit as written.
    pub unit: Option<String>,
    /// Range lower bound.
    pub min: f64,
    /// Range upper bound.
    pub max: f64,
    /// Fallback value when no rule fired (NaN if none or `hold` alone).
    pub default: f64,
    /// Whether values are clipped to the range (inputs before evaluation,
    /// outputs after defuzzification).
    pub clamp: bool,
}

impl Signature {
    /// The input called `name`.
    pub fn input(&self, name: &str) -> Option<InputId> {
        let i = self.inputs.iter().position(|p| p.name == name)?;
        Some(InputId(i as u32))
    }

    /// The output called `name`.
    pub fn output(&self, name: &str) -> Option<OutputId> {
        let o = self.outputs.iter().position(|p| p.name == name)?;
        Some(OutputId(o as u32))
    }

    /// The input `id` names.
    pub fn input_port(&self, id: InputId) -> &Port {
        &self.inputs[id.index()]
    }

    /// The output `id` names.
    pub fn output_port(&self, id: OutputId) -> &Port {
        &self.outputs[id.index()]
    }

    /// Every input's id, in order.
    pub fn input_ids(&self) -> impl Iterator<Item = InputId> {
        (0..self.inputs.len() as u32).map(InputId)
    }

    /// Every output's id, in order.
    pub fn output_ids(&self) -> impl Iterator<Item = OutputId> {
        (0..self.outputs.len() as u32).map(OutputId)
    }

    /// A 64-bit hash of every port (order, names, units, ranges, defaults):
    /// what a caller's binding remembers, so that indexing one table with
    /// another's slots is caught by one integer compare. Equal signatures
    /// have equal stamps in every build of this crate.
    pub fn stamp(&self) -> u64 {
        let mut h = std::hash::DefaultHasher::new();
        for (side, ports) in [(0u8, &self.inputs), (1, &self.outputs)] {
            side.hash(&mut h);
            ports.len().hash(&mut h);
            for p in ports {
                p.name.hash(&mut h);
                p.unit.hash(&mut h);
                for v in [p.min, p.max, p.default] {
                    v.to_bits().hash(&mut h);
                }
                p.clamp.hash(&mut h);
            }
        }
        h.finish()
    }
}

/// A compiled rule file.
#[derive(Debug, Clone, PartialEq)]
pub struct Table {
    pub(crate) signature: Signature,
    pub(crate) memberships: Vec<MembershipSlot>,
    pub(crate) program: Vec<Instr>,
    pub(crate) literals: Vec<MembershipId>,
    pub(crate) rules: Vec<RuleEntry>,
    pub(crate) conclusions: Vec<ConclusionEntry>,
    pub(crate) hedges: Vec<Hedge>,
    pub(crate) blocks: Vec<BlockEntry>,
    pub(crate) outputs: Vec<OutputPlan>,
    /// For each output, the conclusions that write it (for non-max aggregation).
    pub(crate) output_conclusions: Vec<Vec<u32>>,
    /// Each term degree slot's value before any rule ran: 0, or NaN (no
    /// activation yet) for the terms of an output with presence.
    pub(crate) degree_init: Vec<f64>,
    pub(crate) sizes: Sizes,
    pub(crate) facts: Facts,
    pub(crate) info: SideTables,
}

/// What the evaluators need to know of a table's structure, found once
/// when it is compiled. Kept in the table, not in a scratch: a scratch
/// is reused for any table of the same sizes, and a fact taken from another
/// table (whether its rows may be evaluated apart) would be wrong for this
/// one.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub(crate) struct Facts {
    /// An evaluation can see the one before it (`batch::carries_state`):
    /// rows are evaluated in order.
    pub(crate) carries_state: bool,
    /// Some membership is a general shape (not a trapezoid or a negation),
    /// which may read the whole input row and need not be finite.
    pub(crate) shape_slots: bool,
    /// Some output has presence (`OutputPlan::presence`): its term degree
    /// slots start NaN (`Table::degree_init`), not all 0.
    pub(crate) presence: bool,
}

/// Buffer sizes a [`crate::Scratch`] needs for this table.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub(crate) struct Sizes {
    pub(crate) stack: usize,
    pub(crate) degrees: usize,
    pub(crate) curve: usize,
    pub(crate) breaks: usize,
    pub(crate) segments: usize,
    /// The most terms any output has.
    pub(crate) terms: usize,
}

/// What explains a table but is not needed to evaluate it.
#[derive(Debug, Clone, PartialEq, Default)]
pub(crate) struct SideTables {
    pub(crate) name: String,
    pub(crate) rule_labels: Vec<String>,
    pub(crate) rule_spans: Vec<Span>,
    pub(crate) rule_blocks: Vec<u32>,
    pub(crate) term_names: Vec<Vec<String>>,
    /// Each input's terms with their shapes, for traces (the evaluator
    /// reads the deduplicated membership slots instead).
    pub(crate) input_terms: Vec<Vec<(String, crate::shape::Shape)>>,
    /// Per rule, the input terms its antecedent reads, for the rule viewer
    /// (the program only holds deduplicated membership slots).
    pub(crate) rule_premises: Vec<Vec<crate::view::Premise>>,
    pub(crate) stamp: StampCell,
}

/// [`Signature::stamp`], computed on first use (the table is immutable, so
/// once is enough). Not part of a table's equality: a table that has been
/// asked for its stamp equals one that has not.
#[derive(Debug, Clone, Default)]
pub(crate) struct StampCell(OnceLock<u64>);

impl PartialEq for StampCell {
    fn eq(&self, _: &StampCell) -> bool {
        true
    }
}

impl Table {
    /// The inputs and outputs.
    pub fn signature(&self) -> &Signature {
        &self.signature
    }

    /// The signature's [`Signature::stamp`], hashed once per table: cheap
    /// enough (one atomic load) to check on every evaluation.
    pub fn signature_stamp(&self) -> u64 {
        *self.info.stamp.0.get_or_init(|| self.signature.stamp())
    }

    /// The system name from the file (may be empty).
    pub fn name(&self) -> &str {
        &self.info.name
    }

    /// Number of rules across all blocks.
    pub fn rule_count(&self) -> usize {
        self.rules.len()
    }

    /// The label of a rule (`R1`, or `#3` when unlabeled).
    pub fn rule_label(&self, rule: RuleId) -> &str {
        &self.info.rule_labels[rule.0 as usize]
    }

    /// Where a rule is written in the source.
    pub fn rule_span(&self, rule: RuleId) -> Span {
        self.info.rule_spans[rule.0 as usize]
    }

    /// The inputs (ascending) that rules concluding about `output` read.
    pub fn inputs_read_by(&self, output: OutputId) -> Vec<InputId> {
        let output = output.index();
        let n_in = self.signature.inputs.len();
        let mut read = vec![false; n_in];
        for rule in &self.rules {
            let writes = self.conclusions
                [rule.conclusions.start as usize..rule.conclusions.end as usize]
                .iter()
                .any(|c| c.output as usize == output);
            if !writes {
                continue;
            }
            for instr in &self.program[rule.program.start as usize..rule.program.end as usize] {
                if let Instr::Load(m) = instr {
                    let value = match &self.memberships[m.0 as usize] {
                        MembershipSlot::Shape { value, .. }
                        | MembershipSlot::Trapezoid { value, .. } => value.0 as usize,
                        MembershipSlot::Not(_) => continue,
                    };
                    if value < n_in {
                        read[value] = true;
                    }
                }
            }
        }
        (0..n_in as u32)
            .map(InputId)
            .filter(|i| read[i.index()])
            .collect()
    }

    /// The term names of an output.
    pub fn output_terms(&self, output: OutputId) -> &[String] {
        &self.info.term_names[output.index()]
    }

    /// Whether an output is integrated over its range (centroid family).
    pub fn is_integral(&self, output: OutputId) -> bool {
        matches!(self.outputs[output.index()].defuzz, Defuzz::Integral { .. })
    }

    /// The defuzzifier of an output.
    pub fn defuzzifier(&self, output: OutputId) -> Defuzz {
        self.outputs[output.index()].defuzz
    }
}

/// Describes a defuzzifier the way `.fuzz` writes it.
pub fn describe_defuzz(d: Defuzz) -> String {
    let scheme = |s: Scheme| match s {
        Scheme::Midpoint(n) => format!("midpoint, {n}"),
        Scheme::Endpoint(n) => format!("endpoint, {n}"),
        Scheme::Exact => "exact".to_string(),
    };
    let kind = |k: WeightedKind| match k {
        WeightedKind::TakagiSugeno => "takagi_sugeno",
        WeightedKind::Tsukamoto => "tsukamoto",
    };
    match d {
        Defuzz::Integral { method, scheme: s } => {
            let name = match method {
                IntegralMethod::Centroid => "centroid",
                IntegralMethod::Bisector => "bisector",
                IntegralMethod::SmallestOfMaximum => "smallest_of_maximum",
                IntegralMethod::MeanOfMaximum => "mean_of_maximum",
                IntegralMethod::LargestOfMaximum => "largest_of_maximum",
            };
            format!("{name}({})", scheme(s))
        }
        Defuzz::WeightedAverage(k) => format!("weighted_average({})", kind(k)),
        Defuzz::WeightedSum(k) => format!("weighted_sum({})", kind(k)),
    }
}
