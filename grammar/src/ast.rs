//! The typed syntax tree: exactly what the user wrote, with a span on every node.
//!
//! Nothing here is resolved or checked; names are strings and numbers are the
//! values as written. The engine's checker turns this into a model with ids.
//! Equality ignores spans (as `syn` does for its identifiers), so a tree parsed
//! from formatted text compares equal to the tree it was formatted from.

use crate::span::Span;

/// A name as written, with where it was written.
#[derive(Debug, Clone, PartialEq)]
pub struct Ident {
    /// The name (without the `r#` of a raw identifier).
    pub name: String,
    /// Where it stands in the source.
    pub span: Span,
}

impl Ident {
    /// The name as `.fuzz` spells it: `r#input` for a name that is a
    /// keyword (a variable fuzzylite calls `input`), the name itself
    /// otherwise.
    pub fn spelled(&self) -> std::borrow::Cow<'_, str> {
        spell(&self.name)
    }
}

/// [`Ident::spelled`] for a bare name.
pub fn spell(name: &str) -> std::borrow::Cow<'_, str> {
    if crate::parser::KEYWORDS.contains(&name) {
        format!("r#{name}").into()
    } else {
        name.into()
    }
}

/// A number literal: its value and where it was written.
#[derive(Debug, Clone, PartialEq)]
pub struct Number {
    /// The parsed value (`inf` and `-inf` are allowed by the grammar).
    pub value: f64,
    /// Where it stands in the source.
    pub span: Span,
}

/// A whole `.fuzz` file.
#[derive(Debug, Clone, Default)]
pub struct File {
    /// The optional `system NAME "description"` header.
    pub system: Option<System>,
    /// Variables and rule blocks in source order (order matters for blocks).
    pub items: Vec<Item>,
    /// Which language the text was written in, so the checker can be as
    /// lenient as the tool that wrote it. Not part of equality: an imported
    /// file and its `.fuzz` rendering are the same model.
    pub dialect: Dialect,
}

impl PartialEq for File {
    fn eq(&self, other: &Self) -> bool {
        self.system == other.system && self.items == other.items
    }
}

/// The language a [`File`] was read from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Dialect {
    /// `.fuzz`: every suspicious construct is an error.
    #[default]
    Fuzz,
    /// Written by a tool this project reads (fuzzylite's FLL, FCL, MATLAB
    /// FIS): what that tool accepts is accepted. The one difference from
    /// `.fuzz`: two terms of one variable with the same name are a warning
    /// (rules read the last, as fuzzylite 8 does), not an error; `import`
    /// renames the earlier ones.
    Imported,
}

/// The `system` header.
#[derive(Debug, Clone, PartialEq)]
pub struct System {
    /// The system's name.
    pub name: Ident,
    /// Free-text description.
    pub description: Option<String>,
}

/// A top-level item.
#[derive(Debug, Clone, PartialEq)]
pub enum Item {
    /// An `input` or `output` variable.
    Variable(Variable),
    /// A `rules` block.
    Rules(RuleBlock),
}

/// Whether a variable is read by rules or written by them.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum VarKind {
    /// `input`
    Input,
    /// `output`
    Output,
}

/// An input or output variable with its terms and properties.
#[derive(Debug, Clone, PartialEq)]
pub struct Variable {
    /// Input or output.
    pub kind: VarKind,
    /// The variable's name.
    pub name: Ident,
    /// Free-text description.
    pub description: Option<String>,
    /// Lower bound of the range.
    pub min: Number,
    /// Upper bound of the range.
    pub max: Number,
    /// Span of the whole `[min, max]`.
    pub range_span: Span,
    /// The unit as written (`deg/s`, `"m/s^2"`).
    pub unit: Option<Unit>,
    /// Linguistic terms in source order.
    pub terms: Vec<TermDecl>,
    /// Output properties (defuzzifier, aggregation, fallback, clamp).
    pub properties: Vec<Property>,
    /// The whole declaration.
    pub span: Span,
}

/// A unit annotation.
#[derive(Debug, Clone, PartialEq)]
pub struct Unit {
    /// The unit text without quotes.
    pub text: String,
    /// Whether it was written quoted (kept so formatting is faithful).
    pub quoted: bool,
    /// Where it stands.
    pub span: Span,
}

/// `NAME = shape(args) [height h]`.
#[derive(Debug, Clone, PartialEq)]
pub struct TermDecl {
    /// The term's name.
    pub name: Ident,
    /// The shape function name as written (checked later).
    pub shape: Ident,
    /// The arguments in order.
    pub args: Vec<ShapeArg>,
    /// Span of the argument list including parentheses.
    pub args_span: Span,
    /// For `function(...)` terms, the formula (then `shape` is `function`
    /// and `args` is empty).
    pub formula: Option<Formula>,
    /// Optional height scaling the membership.
    pub height: Option<Number>,
    /// The whole declaration.
    pub span: Span,
}

/// An arithmetic formula, as written.
#[derive(Debug, Clone, PartialEq)]
pub enum Formula {
    /// A number.
    Number(f64, Span),
    /// A variable name (`x` is the variable's own value).
    Var(Ident),
    /// `-a`.
    Neg(Box<Formula>, Span),
    /// `a OP b`.
    Binary(BinaryOp, Box<Formula>, Box<Formula>, Span),
    /// `name(args)`.
    Call(Ident, Vec<Formula>, Span),
    /// `a OP b OP c ...`: a run of the left-associative operators of one
    /// precedence level (`+ -` or `* / %`), evaluated left to right. The parser
    /// keeps such a run as one node, so a 100,000-term sum is a wide tree, not
    /// a 100,000-deep one that every later stage would recurse down (see
    /// `crate::depth`). `Binary` is what it builds for `^`.
    Chain(Box<Formula>, Vec<(BinaryOp, Formula)>, Span),
}

/// A binary arithmetic operator.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[allow(missing_docs)]
pub enum BinaryOp {
    Add,
    Sub,
    Mul,
    Div,
    Mod,
    Pow,
}

impl BinaryOp {
    /// The operator's symbol.
    pub fn symbol(self) -> &'static str {
        match self {
            BinaryOp::Add => "+",
            BinaryOp::Sub => "-",
            BinaryOp::Mul => "*",
            BinaryOp::Div => "/",
            BinaryOp::Mod => "%",
            BinaryOp::Pow => "^",
        }
    }

    /// Binding strength: higher binds tighter.
    pub fn precedence(self) -> u8 {
        match self {
            BinaryOp::Add | BinaryOp::Sub => 1,
            BinaryOp::Mul | BinaryOp::Div | BinaryOp::Mod => 2,
            BinaryOp::Pow => 4,
        }
    }
}

impl Formula {
    /// Where the formula stands.
    pub fn span(&self) -> Span {
        match self {
            Formula::Number(_, s)
            | Formula::Neg(_, s)
            | Formula::Binary(_, _, _, s)
            | Formula::Call(_, _, s)
            | Formula::Chain(_, _, s) => *s,
            Formula::Var(v) => v.span,
        }
    }
}

/// A shape argument.
#[derive(Debug, Clone, PartialEq)]
pub enum ShapeArg {
    /// A plain number.
    Number(Number),
    /// An `(x, y)` point (for `discrete`).
    Point(Number, Number, Span),
}

impl ShapeArg {
    /// Where the argument stands.
    pub fn span(&self) -> Span {
        match self {
            ShapeArg::Number(n) => n.span,
            ShapeArg::Point(_, _, s) => *s,
        }
    }
}

/// A property line inside a variable.
#[derive(Debug, Clone, PartialEq)]
pub enum Property {
    /// `defuzzify METHOD(args)`.
    Defuzzify(OpValue),
    /// `aggregation NORM`.
    Aggregation(OpValue),
    /// `no rule fired => FALLBACK [else FALLBACK]`.
    NoFire {
        /// What to use first.
        first: Fallback,
        /// What to use if the first is unavailable (only after `hold`).
        second: Option<Fallback>,
        /// The whole property.
        span: Span,
    },
    /// `clamp`: clip the defuzzified value to the range.
    Clamp(Span),
}

/// What an output becomes when no rule fires.
#[derive(Debug, Clone, PartialEq)]
pub enum Fallback {
    /// Keep the previous value.
    Hold(Span),
    /// Not a number.
    Nan(Span),
    /// A fixed value.
    Value(Number),
}

/// An operator or method with optional arguments: `min`, `centroid(exact)`,
/// `threshold(>=, 0.3)`.
#[derive(Debug, Clone, PartialEq)]
pub struct OpValue {
    /// The name.
    pub name: Ident,
    /// Arguments, if parenthesised.
    pub args: Vec<OpArg>,
    /// The whole value.
    pub span: Span,
}

/// An argument of an operator.
#[derive(Debug, Clone, PartialEq)]
pub enum OpArg {
    /// A number.
    Number(Number),
    /// A word (`midpoint`, `exact`).
    Word(Ident),
    /// A comparison operator (`>=`).
    Comparator(String, Span),
}

impl OpArg {
    /// Where the argument stands.
    pub fn span(&self) -> Span {
        match self {
            OpArg::Number(n) => n.span,
            OpArg::Word(w) => w.span,
            OpArg::Comparator(_, s) => *s,
        }
    }
}

/// A `rules` block.
#[derive(Debug, Clone, PartialEq)]
pub struct RuleBlock {
    /// Optional block name.
    pub name: Option<Ident>,
    /// `key: value` operator settings.
    pub ops: Vec<BlockOp>,
    /// Rules in order.
    pub rules: Vec<Rule>,
    /// The `rules` keyword and header.
    pub span: Span,
}

/// One `key: value` setting of a block.
#[derive(Debug, Clone, PartialEq)]
pub struct BlockOp {
    /// `and`, `or`, `implication`, `activation`, `aggregation`.
    pub key: Ident,
    /// The operator.
    pub value: OpValue,
}

/// `[LABEL:] if EXPR then CONCLUSIONS [with W]`.
#[derive(Debug, Clone, PartialEq)]
pub struct Rule {
    /// Optional label such as `R1`.
    pub label: Option<Ident>,
    /// The antecedent.
    pub antecedent: Expr,
    /// One or more conclusions.
    pub conclusions: Vec<Conclusion>,
    /// Optional rule weight.
    pub weight: Option<Number>,
    /// The whole rule.
    pub span: Span,
}

/// A boolean expression over propositions. `and` binds tighter than `or`.
#[derive(Debug, Clone, PartialEq)]
pub enum Expr {
    /// All operands (two or more).
    And(Vec<Expr>),
    /// Any operand (two or more).
    Or(Vec<Expr>),
    /// `VAR is HEDGES TERM`.
    Prop(Proposition),
}

/// A linguistic hedge.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Hedge {
    /// `not`: 1 - x.
    Not,
    /// `very`: x².
    Very,
    /// `somewhat`: √x.
    Somewhat,
    /// `extremely`: fuzzylite's S-curve intensifier.
    Extremely,
    /// `seldom`: fuzzylite's inverse S-curve.
    Seldom,
}

impl Hedge {
    /// The keyword.
    pub fn keyword(self) -> &'static str {
        match self {
            Hedge::Not => "not",
            Hedge::Very => "very",
            Hedge::Somewhat => "somewhat",
            Hedge::Extremely => "extremely",
            Hedge::Seldom => "seldom",
        }
    }
}

/// `VAR is HEDGES (TERM | any)`.
#[derive(Debug, Clone, PartialEq)]
pub struct Proposition {
    /// The variable.
    pub var: Ident,
    /// Hedges in written order (outermost first).
    pub hedges: Vec<Hedge>,
    /// The term; `None` for `any`.
    pub term: Option<Ident>,
    /// The whole proposition.
    pub span: Span,
}

/// `OUTPUT is HEDGES TERM` after `then`.
#[derive(Debug, Clone, PartialEq)]
pub struct Conclusion {
    /// The output variable.
    pub var: Ident,
    /// Hedges applied to the rule's degree (outermost first).
    pub hedges: Vec<Hedge>,
    /// The term.
    pub term: Ident,
    /// The whole conclusion.
    pub span: Span,
}

impl File {
    /// The variables in source order.
    pub fn variables(&self) -> impl Iterator<Item = &Variable> {
        self.items.iter().filter_map(|i| match i {
            Item::Variable(v) => Some(v),
            Item::Rules(_) => None,
        })
    }

    /// The rule blocks in source order.
    pub fn blocks(&self) -> impl Iterator<Item = &RuleBlock> {
        self.items.iter().filter_map(|i| match i {
            Item::Rules(b) => Some(b),
            Item::Variable(_) => None,
        })
    }
}
