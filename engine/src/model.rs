//! The checked model: the AST with every name resolved to an index and every
//! setting decided. It is what the checker proves and what the compiler lowers;
//! it still mirrors the user's structure (trees of conditions, one entry per
//! term) rather than the evaluator's flat arrays.

use crate::ops::{Activation, SNorm, TNorm};
use crate::shape::Shape;
use flexnav_grammar::ast::Hedge;
use flexnav_grammar::Span;

/// A checked rule file.
#[derive(Debug, Clone)]
pub struct Model {
    /// The system name (empty if the file has no `system` line).
    pub name: String,
    /// The system description.
    pub description: Option<String>,
    /// Inputs in declaration order.
    pub inputs: Vec<VarModel>,
    /// Outputs in declaration order.
    pub outputs: Vec<OutputModel>,
    /// Rule blocks in evaluation order.
    pub blocks: Vec<BlockModel>,
}

/// A variable's declaration.
#[derive(Debug, Clone)]
pub struct VarModel {
    /// Name.
    pub name: String,
    /// Free-text description.
    pub description: Option<String>,
    /// Unit as written, if any.
    pub unit: Option<String>,
    /// Range lower bound.
    pub min: f64,
    /// Range upper bound.
    pub max: f64,
    /// Terms in declaration order.
    pub terms: Vec<TermModel>,
    /// Inputs only: clip the value to the range before evaluating (`clamp`).
    pub clamp: bool,
}

/// A named membership shape.
#[derive(Debug, Clone)]
pub struct TermModel {
    /// Name.
    pub name: String,
    /// The shape.
    pub shape: Shape,
}

/// An output: its variable plus how it is defuzzified.
#[derive(Debug, Clone)]
pub struct OutputModel {
    /// The variable.
    pub var: VarModel,
    /// The defuzzifier.
    pub defuzz: Defuzz,
    /// How activated terms are combined (`None` only for weighted defuzzifiers,
    /// which then add up repeated activations of a term).
    pub aggregation: Option<SNorm>,
    /// What the output is when no rule fires.
    pub no_fire: NoFire,
    /// Clip the value to the range.
    pub clamp: bool,
}

/// A defuzzification method with its integration settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Defuzz {
    /// An integral method over the output range.
    Integral {
        /// Which statistic of the aggregated set.
        method: IntegralMethod,
        /// How the range is sampled or integrated.
        scheme: Scheme,
    },
    /// `sum(w z) / sum(w)` over the activated terms.
    WeightedAverage(WeightedKind),
    /// `sum(w z)` over the activated terms.
    WeightedSum(WeightedKind),
}

/// The statistic an integral defuzzifier takes of the aggregated set.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[allow(missing_docs)]
pub enum IntegralMethod {
    Centroid,
    Bisector,
    SmallestOfMaximum,
    MeanOfMaximum,
    LargestOfMaximum,
}

/// How an integral defuzzifier integrates.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Scheme {
    /// fuzzylite: `resolution` cells, each sampled at its midpoint.
    Midpoint(usize),
    /// MATLAB: `resolution` points including both range ends.
    Endpoint(usize),
    /// Analytic, for piecewise-linear sets.
    Exact,
}

/// How a weighted defuzzifier reads a term's value.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum WeightedKind {
    /// Constant or linear terms: their value.
    TakagiSugeno,
    /// Monotonic terms: the x where membership equals the degree.
    Tsukamoto,
}

/// What an output is when no rule fires (the defuzzifier gives NaN).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NoFire {
    /// Keep the previous value if there is one.
    pub hold: bool,
    /// Otherwise this value (NaN allowed).
    pub value: f64,
}

/// A rule block with its operators.
#[derive(Debug, Clone)]
pub struct BlockModel {
    /// Block name, if given.
    pub name: Option<String>,
    /// Conjunction.
    pub and: TNorm,
    /// Disjunction.
    pub or: SNorm,
    /// Implication.
    pub implication: TNorm,
    /// Activation method.
    pub activation: Activation,
    /// Rules in order.
    pub rules: Vec<RuleModel>,
}

/// A resolved rule.
#[derive(Debug, Clone)]
pub struct RuleModel {
    /// Label as written, or `#n` (1-based in the file) when unlabeled.
    pub label: String,
    /// The antecedent.
    pub antecedent: Condition,
    /// The conclusions.
    pub conclusions: Vec<ConclusionModel>,
    /// Weight in [0, 1].
    pub weight: f64,
    /// Source span of the rule.
    pub span: Span,
}

/// A variable read by a condition.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum VarRef {
    /// An input, by index.
    Input(usize),
    /// An output computed by an earlier block, by index.
    Output(usize),
}

/// A resolved antecedent tree.
#[derive(Debug, Clone)]
pub enum Condition {
    /// All of.
    And(Vec<Condition>),
    /// Any of.
    Or(Vec<Condition>),
    /// `var is hedges term`; `term: None` is `any`.
    Prop {
        /// The variable.
        var: VarRef,
        /// The term's index in that variable, or `None` for `any`.
        term: Option<usize>,
        /// Hedges, outermost first.
        hedges: Vec<Hedge>,
    },
}

/// `output is hedges term`.
#[derive(Debug, Clone)]
pub struct ConclusionModel {
    /// Output index.
    pub output: usize,
    /// Term index in the output.
    pub term: usize,
    /// Hedges applied to the degree, outermost first.
    pub hedges: Vec<Hedge>,
}

/// The sample counts a sampled defuzzifier may take: fewer than two is no
/// grid, more than a million a grid of megabytes per evaluation.
pub const RESOLUTIONS: std::ops::RangeInclusive<usize> = 2..=1_000_000;
