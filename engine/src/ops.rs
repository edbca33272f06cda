//! Fuzzy operators: t-norms, s-norms, hedges and rule activation methods,
//! with the names the `.fuzz` language spells them by.
//!
//! The formulas are fuzzylite's, so imported models give fuzzylite's numbers.

/// A t-norm (conjunction, implication).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[allow(missing_docs)]
pub enum TNorm {
    Minimum,
    Product,
    BoundedDifference,
    Drastic,
    Einstein,
    Hamacher,
    Nilpotent,
}

/// An s-norm (disjunction, aggregation).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[allow(missing_docs)]
pub enum SNorm {
    Maximum,
    /// Probabilistic (algebraic) sum `a + b - ab`.
    Probabilistic,
    BoundedSum,
    NormalizedSum,
    Drastic,
    Einstein,
    Hamacher,
    Nilpotent,
    /// Unbounded sum `a + b`.
    Sum,
}

/// The `.fuzz` names of the t-norms.
pub const TNORM_NAMES: &[(&str, TNorm)] = &[
    ("min", TNorm::Minimum),
    ("product", TNorm::Product),
    ("bounded_difference", TNorm::BoundedDifference),
    ("drastic", TNorm::Drastic),
    ("einstein", TNorm::Einstein),
    ("hamacher", TNorm::Hamacher),
    ("nilpotent", TNorm::Nilpotent),
];

/// The `.fuzz` names of the s-norms.
pub const SNORM_NAMES: &[(&str, SNorm)] = &[
    ("max", SNorm::Maximum),
    ("probabilistic", SNorm::Probabilistic),
    ("bounded_sum", SNorm::BoundedSum),
    ("normalized_sum", SNorm::NormalizedSum),
    ("drastic", SNorm::Drastic),
    ("einstein", SNorm::Einstein),
    ("hamacher", SNorm::Hamacher),
    ("nilpotent", SNorm::Nilpotent),
    ("sum", SNorm::Sum),
];

impl TNorm {
    /// Combines two degrees. A NaN operand (a membership of a NaN input)
    /// makes the result NaN, as numpy's norms in fuzzylite do, so that the
    /// rule it belongs to does not fire (see [`fired`]).
    #[inline]
    pub fn apply(self, a: f64, b: f64) -> f64 {
        if a.is_nan() || b.is_nan() {
            return self.of_nan();
        }
        match self {
            TNorm::Minimum => a.min(b),
            TNorm::Product => a * b,
            TNorm::BoundedDifference => (a + b - 1.0).max(0.0),
            TNorm::Drastic => {
                if a.max(b) == 1.0 {
                    a.min(b)
                } else {
                    0.0
                }
            }
            TNorm::Einstein => (a * b) / (2.0 - (a + b - a * b)),
            TNorm::Hamacher => {
                if a + b != 0.0 {
                    (a * b) / (a + b - a * b)
                } else {
                    0.0
                }
            }
            TNorm::Nilpotent => {
                if a + b > 1.0 {
                    a.min(b)
                } else {
                    0.0
                }
            }
        }
    }

    /// The norm with a NaN operand, as pyfuzzylite's numpy formulas give it:
    /// NaN, except where a comparison with NaN (false) picks the constant
    /// branch: `drastic` (max(a, b) = 1 fails) and `nilpotent` (a + b > 1
    /// fails) give 0.
    #[inline]
    fn of_nan(self) -> f64 {
        match self {
            TNorm::Drastic | TNorm::Nilpotent => 0.0,
            _ => f64::NAN,
        }
    }

    /// The `.fuzz` name.
    pub fn name(self) -> &'static str {
        TNORM_NAMES
            .iter()
            .find(|(_, t)| *t == self)
            .map_or("min", |(n, _)| n)
    }
}

impl SNorm {
    /// Combines two degrees; a NaN operand makes the result NaN (see [`TNorm::apply`]).
    #[inline]
    pub fn apply(self, a: f64, b: f64) -> f64 {
        if a.is_nan() || b.is_nan() {
            return self.of_nan();
        }
        match self {
            SNorm::Maximum => a.max(b),
            SNorm::Probabilistic => a + b - a * b,
            SNorm::BoundedSum => (a + b).min(1.0),
            SNorm::NormalizedSum => (a + b) / (a + b).max(1.0),
            SNorm::Drastic => {
                if a.min(b) == 0.0 {
                    a.max(b)
                } else {
                    1.0
                }
            }
            SNorm::Einstein => (a + b) / (1.0 + a * b),
            SNorm::Hamacher => {
                if a * b != 1.0 {
                    (a + b - 2.0 * a * b) / (1.0 - a * b)
                } else {
                    1.0
                }
            }
            SNorm::Nilpotent => {
                if a + b < 1.0 {
                    a.max(b)
                } else {
                    1.0
                }
            }
            SNorm::Sum => a + b,
        }
    }

    /// The s-norm with a NaN operand, as pyfuzzylite's numpy formulas give
    /// it: NaN, except `drastic` (min(a, b) = 0 fails) and `nilpotent`
    /// (a + b < 1 fails), which take their constant branch, 1.
    #[inline]
    fn of_nan(self) -> f64 {
        match self {
            SNorm::Drastic | SNorm::Nilpotent => 1.0,
            _ => f64::NAN,
        }
    }

    /// The `.fuzz` name.
    pub fn name(self) -> &'static str {
        SNORM_NAMES
            .iter()
            .find(|(_, s)| *s == self)
            .map_or("max", |(n, _)| n)
    }
}

/// Whether an integral output's aggregated set is read from one degree per
/// term, the largest of the term's activations, over the term's support.
/// fuzzylite aggregates every activation's implied set `T(d, m)` over the
/// whole range; under `max` that is `T` of the largest `d`, zero where the
/// term is, when `T(d, m)` grows with `d` and `T(d, 0)` is 0 for every
/// degree a rule reaches (above 1 under an unbounded sum, below 0 under
/// `not` of such a degree). `min`, `product` and `nilpotent` do; `drastic`
/// and `einstein` fall above 1 (`drastic(1.0004, 1)` is 0 where
/// `drastic(0.04, 1)` is 0.04), `hamacher` below 0 (`hamacher(-0.5, 0.2)`
/// is 0.5), and `bounded_difference(d, 0)` is `d - 1` above 1. Otherwise
/// the output reads its list of activations, as under any other
/// aggregation.
#[inline]
pub fn by_term(aggregation: SNorm, implication: TNorm) -> bool {
    aggregation == SNorm::Maximum
        && matches!(
            implication,
            TNorm::Minimum | TNorm::Product | TNorm::Nilpotent
        )
}

/// A rule's firing degree from its antecedent's value: a NaN antecedent
/// (one of its inputs is NaN) does not fire, as fuzzylite turns a NaN
/// activation degree into 0. What a rule's degree shows after an
/// evaluation; its conclusions record [`activated`] of their hedged degree.
#[inline]
pub fn fired(degree: f64) -> f64 {
    if degree.is_nan() {
        0.0
    } else {
        degree
    }
}

/// The degree an activated term gets (pyfuzzylite's `Activated.degree`,
/// numpy's `nan_to_num`): NaN and -inf are 0, +inf is 1. Applied after a
/// conclusion's hedges (the hedges of a NaN degree are NaN, so 0) and
/// after each aggregation of a term's degrees.
#[inline]
pub fn activated(degree: f64) -> f64 {
    if degree.is_nan() || degree == f64::NEG_INFINITY {
        0.0
    } else if degree == f64::INFINITY {
        1.0
    } else {
        degree
    }
}

/// Applies a hedge to a degree (fuzzylite's definitions).
#[inline]
pub fn apply_hedge(hedge: flexnav_grammar::ast::Hedge, x: f64) -> f64 {
    use flexnav_grammar::ast::Hedge as H;
    match hedge {
        H::Not => 1.0 - x,
        H::Very => x * x,
        H::Somewhat => x.sqrt(),
        H::Extremely => {
            if x <= 0.5 {
                2.0 * x * x
            } else {
                1.0 - 2.0 * (1.0 - x) * (1.0 - x)
            }
        }
        H::Seldom => {
            if x <= 0.5 {
                (0.5 * x).sqrt()
            } else {
                1.0 - (0.5 * (1.0 - x)).sqrt()
            }
        }
    }
}

/// A comparison for `threshold` activation.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[allow(missing_docs)]
pub enum Comparison {
    Less,
    LessEqual,
    Equal,
    NotEqual,
    GreaterEqual,
    Greater,
}

impl Comparison {
    /// Parses `<`, `<=`, `==`, `!=`, `>=`, `>`.
    pub fn parse(text: &str) -> Option<Self> {
        Some(match text {
            "<" => Comparison::Less,
            "<=" => Comparison::LessEqual,
            "==" => Comparison::Equal,
            "!=" => Comparison::NotEqual,
            ">=" => Comparison::GreaterEqual,
            ">" => Comparison::Greater,
            _ => return None,
        })
    }

    /// The operator text.
    pub fn symbol(self) -> &'static str {
        match self {
            Comparison::Less => "<",
            Comparison::LessEqual => "<=",
            Comparison::Equal => "==",
            Comparison::NotEqual => "!=",
            Comparison::GreaterEqual => ">=",
            Comparison::Greater => ">",
        }
    }

    /// Whether `a OP b` holds.
    pub fn holds(self, a: f64, b: f64) -> bool {
        match self {
            Comparison::Less => a < b,
            Comparison::LessEqual => a <= b,
            Comparison::Equal => a == b,
            Comparison::NotEqual => a != b,
            Comparison::GreaterEqual => a >= b,
            Comparison::Greater => a > b,
        }
    }
}

/// Which rules of a block contribute, and with what degree (fuzzylite's activation methods).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Activation {
    /// Every rule, with its own degree.
    General,
    /// The first `count` rules in order whose degree is positive and at least `threshold`.
    First {
        /// How many rules.
        count: usize,
        /// Minimum degree.
        threshold: f64,
    },
    /// The last `count` such rules.
    Last {
        /// How many rules.
        count: usize,
        /// Minimum degree.
        threshold: f64,
    },
    /// The `count` rules with the highest positive degrees.
    Highest(usize),
    /// The `count` rules with the lowest positive degrees.
    Lowest(usize),
    /// Degrees divided by their sum.
    Proportional,
    /// Rules whose degree satisfies `degree OP value`.
    Threshold(Comparison, f64),
}

/// Names of the activation methods, for messages.
pub const ACTIVATION_NAMES: &[&str] = &[
    "general",
    "first",
    "last",
    "highest",
    "lowest",
    "proportional",
    "threshold",
];

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn norms_by_hand() {
        let (a, b) = (0.5, 0.25);
        assert_eq!(TNorm::Minimum.apply(a, b), 0.25);
        assert_eq!(TNorm::Product.apply(a, b), 0.125);
        assert_eq!(TNorm::BoundedDifference.apply(a, b), 0.0);
        assert_eq!(TNorm::Drastic.apply(1.0, b), 0.25);
        assert_eq!(TNorm::Drastic.apply(a, b), 0.0);
        assert_eq!(TNorm::Einstein.apply(a, b), 0.125 / (2.0 - 0.625));
        assert_eq!(TNorm::Hamacher.apply(a, b), 0.125 / 0.625);
        assert_eq!(TNorm::Nilpotent.apply(0.75, 0.5), 0.5);
        assert_eq!(SNorm::Maximum.apply(a, b), 0.5);
        assert_eq!(SNorm::Probabilistic.apply(a, b), 0.625);
        assert_eq!(SNorm::BoundedSum.apply(0.75, 0.5), 1.0);
        assert_eq!(SNorm::NormalizedSum.apply(0.75, 0.5), 1.0);
        assert_eq!(SNorm::Einstein.apply(a, b), 0.75 / 1.125);
        assert_eq!(SNorm::Hamacher.apply(a, b), 0.5 / 0.875);
        assert_eq!(SNorm::Nilpotent.apply(a, b), 0.5);
        assert_eq!(SNorm::Sum.apply(0.75, 0.5), 1.25);
    }

    #[test]
    fn hedges_by_hand() {
        use flexnav_grammar::ast::Hedge as H;
        assert_eq!(apply_hedge(H::Not, 0.25), 0.75);
        assert_eq!(apply_hedge(H::Very, 0.5), 0.25);
        assert_eq!(apply_hedge(H::Somewhat, 0.25), 0.5);
        assert_eq!(apply_hedge(H::Extremely, 0.25), 0.125);
        assert_eq!(apply_hedge(H::Seldom, 0.5), 0.5);
    }
}
