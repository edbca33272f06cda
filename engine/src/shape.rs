//! Membership shapes: construction from checked parameters, evaluation, and
//! the knots of the piecewise-linear ones (for exact integration).
//!
//! Formulas follow fuzzylite so that imported models give fuzzylite's numbers.

use std::f64::consts::PI;

/// A membership function with its parameters, scaled by `height`.
#[derive(Debug, Clone, PartialEq)]
pub struct Shape {
    /// The function.
    pub kind: ShapeKind,
    /// Multiplies the membership (1 unless written otherwise).
    pub height: f64,
}

/// The membership functions of the language.
#[derive(Debug, Clone, PartialEq)]
#[allow(missing_docs)]
pub enum ShapeKind {
    Triangle {
        a: f64,
        b: f64,
        c: f64,
    },
    Trapezoid {
        a: f64,
        b: f64,
        c: f64,
        d: f64,
    },
    /// Left or right shoulder: 0 at `start`, 1 at `end` (either order).
    Ramp {
        start: f64,
        end: f64,
    },
    Rectangle {
        start: f64,
        end: f64,
    },
    Gaussian {
        mean: f64,
        sd: f64,
    },
    GaussianProduct {
        mean_a: f64,
        sd_a: f64,
        mean_b: f64,
        sd_b: f64,
    },
    Bell {
        center: f64,
        width: f64,
        slope: f64,
    },
    Sigmoid {
        inflection: f64,
        slope: f64,
    },
    SigmoidDifference {
        left: f64,
        rising: f64,
        falling: f64,
        right: f64,
    },
    SigmoidProduct {
        left: f64,
        rising: f64,
        falling: f64,
        right: f64,
    },
    PiShape {
        bottom_left: f64,
        top_left: f64,
        top_right: f64,
        bottom_right: f64,
    },
    SShape {
        start: f64,
        end: f64,
    },
    ZShape {
        start: f64,
        end: f64,
    },
    Cosine {
        center: f64,
        width: f64,
    },
    Spike {
        center: f64,
        width: f64,
    },
    Concave {
        inflection: f64,
        end: f64,
    },
    Binary {
        start: f64,
        direction: f64,
    },
    /// Points sorted by x; linear in between, constant outside.
    Discrete {
        xs: Vec<f64>,
        ys: Vec<f64>,
    },
    SemiEllipse {
        start: f64,
        end: f64,
    },
    /// A quarter circle from 0 at `start` to 1 at `end` (either direction).
    Arc {
        start: f64,
        end: f64,
    },
    /// A formula in `x` and the values of other variables.
    Function {
        code: Vec<crate::formula::FormulaOp>,
        source: String,
    },
    /// Takagi-Sugeno constant consequent.
    Constant {
        value: f64,
    },
    /// Takagi-Sugeno linear consequent: `sum(coefficients[i] * input[i]) + constant`.
    Linear {
        coefficients: Vec<f64>,
        constant: f64,
    },
}

/// How a shape's parameters are written, for the checker's messages.
#[derive(Debug, Clone, Copy)]
pub struct ShapeSpec {
    /// The name in `.fuzz`.
    pub name: &'static str,
    /// The parameter names, in order (empty for variadic shapes).
    pub params: &'static [&'static str],
}

/// Every shape name the language accepts, with its parameters.
pub const SHAPES: &[ShapeSpec] = &[
    spec("triangle", &["a", "b", "c"]),
    spec("trapezoid", &["a", "b", "c", "d"]),
    spec("ramp", &["start", "end"]),
    spec("rectangle", &["start", "end"]),
    spec("gaussian", &["mean", "sd"]),
    spec("gaussian_product", &["mean_a", "sd_a", "mean_b", "sd_b"]),
    spec("bell", &["center", "width", "slope"]),
    spec("sigmoid", &["inflection", "slope"]),
    spec(
        "sigmoid_difference",
        &["left", "rising", "falling", "right"],
    ),
    spec("sigmoid_product", &["left", "rising", "falling", "right"]),
    spec(
        "pi",
        &["bottom_left", "top_left", "top_right", "bottom_right"],
    ),
    spec("s", &["start", "end"]),
    spec("z", &["start", "end"]),
    spec("cosine", &["center", "width"]),
    spec("spike", &["center", "width"]),
    spec("concave", &["inflection", "end"]),
    spec("binary", &["start", "direction"]),
    spec("discrete", &[]),
    spec("semi_ellipse", &["start", "end"]),
    spec("arc", &["start", "end"]),
    spec("function", &[]),
    spec("constant", &["value"]),
    spec("linear", &[]),
];

const fn spec(name: &'static str, params: &'static [&'static str]) -> ShapeSpec {
    ShapeSpec { name, params }
}

/// Looks a shape up by name.
pub fn find_spec(name: &str) -> Option<&'static ShapeSpec> {
    SHAPES.iter().find(|s| s.name == name)
}

impl ShapeKind {
    /// Builds a shape from a name and numeric parameters whose count the
    /// checker has already verified against [`SHAPES`]. `points` is for `discrete`.
    pub fn build(name: &str, p: &[f64], points: &[(f64, f64)]) -> Option<ShapeKind> {
        use ShapeKind as S;
        Some(match (name, p) {
            ("triangle", &[a, b, c]) => S::Triangle { a, b, c },
            ("trapezoid", &[a, b, c, d]) => S::Trapezoid { a, b, c, d },
            ("ramp", &[start, end]) => S::Ramp { start, end },
            ("rectangle", &[start, end]) => S::Rectangle { start, end },
            ("gaussian", &[mean, sd]) => S::Gaussian { mean, sd },
            ("gaussian_product", &[mean_a, sd_a, mean_b, sd_b]) => S::GaussianProduct {
                mean_a,
                sd_a,
                mean_b,
                sd_b,
            },
            ("bell", &[center, width, slope]) => S::Bell {
                center,
                width,
                slope,
            },
            ("sigmoid", &[inflection, slope]) => S::Sigmoid { inflection, slope },
            ("sigmoid_difference", &[left, rising, falling, right]) => S::SigmoidDifference {
                left,
                rising,
                falling,
                right,
            },
            ("sigmoid_product", &[left, rising, falling, right]) => S::SigmoidProduct {
                left,
                rising,
                falling,
                right,
            },
            ("pi", &[bottom_left, top_left, top_right, bottom_right]) => S::PiShape {
                bottom_left,
                top_left,
                top_right,
                bottom_right,
            },
            ("s", &[start, end]) => S::SShape { start, end },
            ("z", &[start, end]) => S::ZShape { start, end },
            ("cosine", &[center, width]) => S::Cosine { center, width },
            ("spike", &[center, width]) => S::Spike { center, width },
            ("concave", &[inflection, end]) => S::Concave { inflection, end },
            ("binary", &[start, direction]) => S::Binary { start, direction },
            ("semi_ellipse", &[start, end]) => S::SemiEllipse { start, end },
            ("arc", &[start, end]) => S::Arc { start, end },
            ("constant", &[value]) => S::Constant { value },
            ("discrete", []) if !points.is_empty() => S::Discrete {
                xs: points.iter().map(|p| p.0).collect(),
                ys: points.iter().map(|p| p.1).collect(),
            },
            ("linear", [coefficients @ .., constant]) => S::Linear {
                coefficients: coefficients.to_vec(),
                constant: *constant,
            },
            _ => return None,
        })
    }

    /// The shape's name in `.fuzz`.
    pub fn name(&self) -> &'static str {
        use ShapeKind as S;
        match self {
            S::Triangle { .. } => "triangle",
            S::Trapezoid { .. } => "trapezoid",
            S::Ramp { .. } => "ramp",
            S::Rectangle { .. } => "rectangle",
            S::Gaussian { .. } => "gaussian",
            S::GaussianProduct { .. } => "gaussian_product",
            S::Bell { .. } => "bell",
            S::Sigmoid { .. } => "sigmoid",
            S::SigmoidDifference { .. } => "sigmoid_difference",
            S::SigmoidProduct { .. } => "sigmoid_product",
            S::PiShape { .. } => "pi",
            S::SShape { .. } => "s",
            S::ZShape { .. } => "z",
            S::Cosine { .. } => "cosine",
            S::Spike { .. } => "spike",
            S::Concave { .. } => "concave",
            S::Binary { .. } => "binary",
            S::Discrete { .. } => "discrete",
            S::SemiEllipse { .. } => "semi_ellipse",
            S::Arc { .. } => "arc",
            S::Function { .. } => "function",
            S::Constant { .. } => "constant",
            S::Linear { .. } => "linear",
        }
    }

    /// Whether this is a Takagi-Sugeno consequent (its value is not a fuzzy set).
    pub fn is_takagi_sugeno(&self) -> bool {
        matches!(self, ShapeKind::Constant { .. } | ShapeKind::Linear { .. })
    }

    /// Whether the membership is piecewise linear, so it can be integrated exactly.
    pub fn is_piecewise_linear(&self) -> bool {
        use ShapeKind as S;
        matches!(
            self,
            S::Triangle { .. }
                | S::Trapezoid { .. }
                | S::Ramp { .. }
                | S::Rectangle { .. }
                | S::Binary { .. }
                | S::Discrete { .. }
        )
    }

    /// Whether the membership of NaN is the formula's own value, not NaN
    /// (fuzzylite's constants, linear terms and functions).
    fn reads_x_as_written(&self) -> bool {
        matches!(
            self,
            ShapeKind::Constant { .. } | ShapeKind::Linear { .. } | ShapeKind::Function { .. }
        )
    }

    /// Whether the membership is monotonic (a Tsukamoto consequent).
    pub fn is_monotonic(&self) -> bool {
        use ShapeKind as S;
        matches!(
            self,
            S::Ramp { .. }
                | S::Sigmoid { .. }
                | S::SShape { .. }
                | S::ZShape { .. }
                | S::Concave { .. }
                | S::Arc { .. }
        )
    }

    /// Triangles, trapezoids and ramps as the four points of one trapezoid
    /// (ramps reach to an infinite shoulder), which evaluates identically and
    /// lets the evaluator use one branch-light routine for all three.
    pub fn as_trapezoid(&self) -> Option<[f64; 4]> {
        use ShapeKind as S;
        match *self {
            S::Triangle { a, b, c } => Some([a, b, b, c]),
            S::Trapezoid { a, b, c, d } => Some([a, b, c, d]),
            S::Ramp { start, end } if start < end => {
                Some([start, end, f64::INFINITY, f64::INFINITY])
            }
            S::Ramp { start, end } if start > end => {
                Some([f64::NEG_INFINITY, f64::NEG_INFINITY, end, start])
            }
            _ => None,
        }
    }

    /// The x positions where a piecewise-linear shape changes slope or jumps.
    pub fn knots(&self) -> Vec<f64> {
        use ShapeKind as S;
        match self {
            S::Triangle { a, b, c } => vec![*a, *b, *c],
            S::Trapezoid { a, b, c, d } => vec![*a, *b, *c, *d],
            S::Ramp { start, end } => vec![*start, *end],
            S::Rectangle { start, end } => vec![*start, *end],
            S::Binary { start, .. } => vec![*start],
            S::Discrete { xs, .. } => xs.clone(),
            _ => Vec::new(),
        }
    }

    /// Where the shape reaches full membership, for the checker's
    /// "never fully true inside the range" test. `None` for shapes without one.
    pub fn core(&self) -> Option<(f64, f64)> {
        use ShapeKind as S;
        match self {
            S::Triangle { b, .. } => Some((*b, *b)),
            S::Arc { end, .. } => Some((*end, *end)),
            S::Trapezoid { b, c, .. } => Some((*b, *c)),
            S::Rectangle { start, end } => Some((*start, *end)),
            S::Gaussian { mean, .. } | S::Bell { center: mean, .. } => Some((*mean, *mean)),
            S::Cosine { center, .. } | S::Spike { center, .. } => Some((*center, *center)),
            S::PiShape {
                top_left,
                top_right,
                ..
            } => Some((*top_left, *top_right)),
            _ => None,
        }
    }

    /// Membership of `x`, before height. `values` are the current variable
    /// values (inputs, then outputs): `linear` and `function` terms read them.
    pub fn membership(&self, x: f64, values: &[f64]) -> f64 {
        use ShapeKind as S;
        // Every shape of NaN is NaN (pyfuzzylite's terms test for it),
        // but a constant, a linear term and a formula are computed as
        // written there: `ge(x, 1)` of NaN is 0, and `not` of that fires.
        if x.is_nan() && !self.reads_x_as_written() {
            return f64::NAN;
        }
        match *self {
            S::Triangle { a, b, c } => triangle(x, a, b, c),
            S::Trapezoid { a, b, c, d } => trapezoid(x, a, b, c, d),
            S::Ramp { start, end } => ramp(x, start, end),
            S::Rectangle { start, end } => f64::from(u8::from(start <= x && x <= end)),
            S::Gaussian { mean, sd } => gaussian(x, mean, sd),
            S::GaussianProduct {
                mean_a,
                sd_a,
                mean_b,
                sd_b,
            } => {
                let a = if x < mean_a {
                    gaussian(x, mean_a, sd_a)
                } else {
                    1.0
                };
                let b = if x > mean_b {
                    gaussian(x, mean_b, sd_b)
                } else {
                    1.0
                };
                a * b
            }
            S::Bell {
                center,
                width,
                slope,
            } => 1.0 / (1.0 + ((x - center) / width).abs().powf(2.0 * slope)),
            S::Sigmoid { inflection, slope } => sigmoid(x, inflection, slope),
            S::SigmoidDifference {
                left,
                rising,
                falling,
                right,
            } => (sigmoid(x, left, rising) - sigmoid(x, right, falling)).abs(),
            S::SigmoidProduct {
                left,
                rising,
                falling,
                right,
            } => sigmoid(x, left, rising) * sigmoid(x, right, falling),
            S::PiShape {
                bottom_left,
                top_left,
                top_right,
                bottom_right,
            } => s_shape(x, bottom_left, top_left) * (1.0 - s_shape(x, top_right, bottom_right)),
            S::SShape { start, end } => s_shape(x, start, end),
            S::ZShape { start, end } => 1.0 - s_shape(x, start, end),
            S::Cosine { center, width } => cosine(x, center, width),
            S::Spike { center, width } => (-(10.0 / width * (x - center)).abs()).exp(),
            S::Concave { inflection, end } => concave(x, inflection, end),
            S::Binary { start, direction } => binary(x, start, direction),
            S::Discrete { ref xs, ref ys } => discrete(x, xs, ys),
            S::SemiEllipse { start, end } => semi_ellipse(x, start, end),
            S::Arc { start, end } => arc(x, start, end),
            S::Function { ref code, .. } => crate::formula::eval(code, x, values),
            S::Constant { value } => value,
            S::Linear {
                ref coefficients,
                constant,
            } => {
                coefficients
                    .iter()
                    .zip(values)
                    .map(|(c, v)| c * v)
                    .sum::<f64>()
                    + constant
            }
        }
    }

    /// The x at which a monotonic shape of height `h` reaches membership `y`
    /// (Tsukamoto), by pyfuzzylite's formulas: `y` is read against the
    /// height (a ramp of height 0.5 reaches 0.25 half way), and nothing is
    /// clamped, so a degree above the height (an aggregated sum) reaches
    /// past the shape as the formula extends it, or is NaN where it has no
    /// root.
    pub fn tsukamoto(&self, y: f64, h: f64) -> f64 {
        use ShapeKind as S;
        match *self {
            S::Ramp { start, end } => start + (end - start) * y / h,
            S::Sigmoid { inflection, slope } => inflection + (h / y - 1.0).ln() / -slope,
            S::SShape { start, end } => {
                if y <= h / 2.0 {
                    start + (end - start) * (y / (2.0 * h)).sqrt()
                } else {
                    end - (end - start) * ((h - y) / (2.0 * h)).sqrt()
                }
            }
            S::ZShape { start, end } => {
                if y <= h / 2.0 {
                    end - (end - start) * (y / (2.0 * h)).sqrt()
                } else {
                    start + (end - start) * ((h - y) / (2.0 * h)).sqrt()
                }
            }
            // One equation for rising and falling concaves.
            S::Concave { inflection, end } => h * (inflection - end) / y + 2.0 * end - inflection,
            // A quarter circle centred on `end`: the root on the arc's side.
            S::Arc { start, end } => {
                let r = end - start;
                let sign = if start < end { -1.0 } else { 1.0 };
                let t = y * r / h;
                end + sign * (r * r - t * t).sqrt()
            }
            _ => f64::NAN,
        }
    }
}

impl Shape {
    /// The x at which this shape (its height included) reaches `y`.
    #[inline]
    pub fn tsukamoto(&self, y: f64) -> f64 {
        self.kind.tsukamoto(y, self.height)
    }

    /// Membership of `x` including height.
    #[inline]
    pub fn membership(&self, x: f64, values: &[f64]) -> f64 {
        self.height * self.kind.membership(x, values)
    }
}

/// A vertex at infinity is a shoulder, as in fuzzylite (and as the
/// trapezoid `[a, b, b, c]` the compiled table evaluates for an input):
/// the quotient there is `inf / inf`, a NaN, which made such a term of an
/// output NaN under sampling and its exact centroid wrong, and the trace
/// print NaN for a degree the rules read as 1.
fn triangle(x: f64, a: f64, b: f64, c: f64) -> f64 {
    if x < a || x > c {
        0.0
    } else if x == b {
        1.0
    } else if x < b {
        if a == f64::NEG_INFINITY {
            1.0
        } else {
            (x - a) / (b - a)
        }
    } else if c == f64::INFINITY {
        1.0
    } else {
        (c - x) / (c - b)
    }
}

#[inline]
/// The reciprocal spans of a trapezoid `[a, b, c, d]` for
/// [`trapezoid_by_slopes`]: `1 / (b - a)` and `1 / (d - c)` (infinite for a
/// vertical edge, zero for an open end; neither is then used).
pub(crate) fn slopes([a, b, c, d]: [f64; 4]) -> [f64; 2] {
    [1.0 / (b - a), 1.0 / (d - c)]
}

/// Whether [`trapezoid_by_slopes`] stands for [`trapezoid`] on these
/// points: every edge is open (an infinite end), vertical, or of a width
/// whose reciprocal and itself are finite. An edge narrower than
/// 1 / `f64::MAX` has an infinite reciprocal, and one wider than `f64::MAX`
/// a zero one; then `0 * inf` or `inf * 0` is a NaN at an end of the edge
/// from a finite input, where the quotient is 0 (or 1). The compiled
/// table keeps such a term in its general form: both evaluators, and the
/// tables' "a trapezoid of a finite input is finite" fast paths, rely on
/// it (a fuzz-style audit found the batch and the scalar evaluator apart
/// on `ramp(1e-310, 0)` at `1e-310`).
pub(crate) fn slopes_hold(points: [f64; 4]) -> bool {
    let [rise, fall] = slopes(points);
    let edge = |lo: f64, hi: f64, slope: f64| {
        !(lo.is_finite() && hi.is_finite())
            || lo == hi
            || ((hi - lo).is_finite() && slope.is_finite())
    };
    edge(points[0], points[1], rise) && edge(points[2], points[3], fall)
}

/// [`trapezoid`] with the edges' divisions replaced by products with
/// [`slopes`]: within an ulp of it, and capped at 1 so that a point just
/// below `b` (where `x - a` rounds to `b - a`) cannot exceed full
/// membership. The compiled table's evaluators both use this form.
#[inline]
pub(crate) fn trapezoid_by_slopes(
    x: f64,
    &[a, b, c, d]: &[f64; 4],
    &[rise, fall]: &[f64; 2],
) -> f64 {
    trapezoid_with(
        x,
        [a, b, c, d],
        || at_most_one((x - a) * rise),
        || at_most_one((d - x) * fall),
    )
}

/// `v` capped at 1 (a comparison, so both evaluators do exactly this).
#[inline(always)]
pub(crate) fn at_most_one(v: f64) -> f64 {
    if v > 1.0 {
        1.0
    } else {
        v
    }
}

pub(crate) fn trapezoid(x: f64, a: f64, b: f64, c: f64, d: f64) -> f64 {
    trapezoid_with(x, [a, b, c, d], || (x - a) / (b - a), || (d - x) / (d - c))
}

/// The trapezoid's cases, with the value on the rising and the falling edge
/// left to the caller (a quotient, or a product with a stored reciprocal).
#[inline(always)]
fn trapezoid_with(
    x: f64,
    [a, b, c, d]: [f64; 4],
    rise: impl FnOnce() -> f64,
    fall: impl FnOnce() -> f64,
) -> f64 {
    if x < a || x > d {
        0.0
    } else if x < b {
        if a == f64::NEG_INFINITY {
            1.0
        } else {
            rise()
        }
    } else if x <= c {
        1.0
    } else if x < d {
        if d == f64::INFINITY {
            1.0
        } else {
            fall()
        }
    } else if x.is_nan() {
        // Only x == d or NaN get here, so the common cases pay nothing.
        f64::NAN
    } else if d < f64::INFINITY {
        0.0
    } else {
        1.0
    }
}

fn ramp(x: f64, start: f64, end: f64) -> f64 {
    if start == end {
        0.0
    } else if start < end {
        if x <= start {
            0.0
        } else if x >= end {
            1.0
        } else {
            (x - start) / (end - start)
        }
    } else if x >= start {
        0.0
    } else if x <= end {
        1.0
    } else {
        (start - x) / (start - end)
    }
}

fn gaussian(x: f64, mean: f64, sd: f64) -> f64 {
    (-((x - mean) * (x - mean)) / (2.0 * sd * sd)).exp()
}

fn sigmoid(x: f64, inflection: f64, slope: f64) -> f64 {
    1.0 / (1.0 + (-slope * (x - inflection)).exp())
}

fn s_shape(x: f64, start: f64, end: f64) -> f64 {
    if x <= start {
        0.0
    } else if x <= 0.5 * (start + end) {
        let t = (x - start) / (end - start);
        2.0 * t * t
    } else if x < end {
        let t = (x - end) / (end - start);
        1.0 - 2.0 * t * t
    } else {
        1.0
    }
}

fn cosine(x: f64, center: f64, width: f64) -> f64 {
    if x < center - 0.5 * width || x > center + 0.5 * width {
        0.0
    } else {
        0.5 * (1.0 + (2.0 / width * PI * (x - center)).cos())
    }
}

fn concave(x: f64, inflection: f64, end: f64) -> f64 {
    if inflection <= end {
        if x < end {
            (end - inflection) / (2.0 * end - inflection - x)
        } else {
            1.0
        }
    } else if x > end {
        (inflection - end) / (inflection - 2.0 * end + x)
    } else {
        1.0
    }
}

fn binary(x: f64, start: f64, direction: f64) -> f64 {
    let on = if direction > start {
        x >= start
    } else {
        x <= start
    };
    f64::from(u8::from(on))
}

fn discrete(x: f64, xs: &[f64], ys: &[f64]) -> f64 {
    let n = xs.len();
    if x <= xs[0] {
        return ys[0];
    }
    if x >= xs[n - 1] {
        return ys[n - 1];
    }
    let upper = xs.partition_point(|&xi| xi <= x);
    let (x0, x1, y0, y1) = (xs[upper - 1], xs[upper], ys[upper - 1], ys[upper]);
    if x == x0 {
        return y0;
    }
    y0 + (y1 - y0) * (x - x0) / (x1 - x0)
}

/// pyfuzzylite's Arc: centred on `end`, radius `end - start`.
fn arc(x: f64, start: f64, end: f64) -> f64 {
    let r = end - start;
    let on_arc = if start < end {
        start <= x && x <= end
    } else {
        end <= x && x <= start
    };
    if on_arc {
        (r * r - (x - end) * (x - end)).max(0.0).sqrt() / r.abs()
    } else {
        let beyond = if start < end { x > end } else { x < end };
        f64::from(u8::from(beyond))
    }
}

fn semi_ellipse(x: f64, start: f64, end: f64) -> f64 {
    if x < start || x > end {
        return 0.0;
    }
    let center = 0.5 * (start + end);
    let radius = 0.5 * (end - start);
    let t = (x - center) / radius;
    (1.0 - t * t).max(0.0).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn m(kind: ShapeKind, x: f64) -> f64 {
        kind.membership(x, &[])
    }

    /// A triangle's infinite vertex is a shoulder (fuzzylite's reading),
    /// and the shape evaluates as the trapezoid the table compiles it to;
    /// the quotient gave NaN on the shoulder.
    #[test]
    fn a_triangle_vertex_at_infinity_is_a_shoulder() {
        let inf = f64::INFINITY;
        let xs = [-inf, -7.0, 2.0, 3.5, 5.0, 6.0, 9.0, inf, f64::NAN];
        for (a, b, c) in [(-inf, 2.0, 5.0), (2.0, 5.0, inf), (-inf, 3.5, inf)] {
            let tri = ShapeKind::Triangle { a, b, c };
            let [p, q, r, s] = tri.as_trapezoid().expect("a trapezoid");
            for x in xs {
                let (got, want) = (m(tri.clone(), x), trapezoid(x, p, q, r, s));
                assert!(
                    got == want || got.is_nan() && want.is_nan(),
                    "{tri:?} at {x}: {got} vs {want}"
                );
            }
            let shoulder = if a == -inf { -7.0 } else { 9.0 };
            assert_eq!(m(tri, shoulder), 1.0, "({a}, {b}, {c})");
        }
    }

    #[test]
    fn piecewise_linear_values_by_hand() {
        let tri = ShapeKind::Triangle {
            a: 2.0,
            b: 8.0,
            c: 20.0,
        };
        assert_eq!(m(tri.clone(), 5.0), 0.5);
        assert_eq!(m(tri.clone(), 14.0), 0.5);
        assert_eq!(m(tri.clone(), 8.0), 1.0);
        assert_eq!(m(tri, 21.0), 0.0);
        let trap = ShapeKind::Trapezoid {
            a: 0.0,
            b: 0.0,
            c: 2.0,
            d: 5.0,
        };
        assert_eq!(m(trap.clone(), 0.0), 1.0);
        assert_eq!(m(trap.clone(), 3.5), 0.5);
        assert_eq!(m(trap, 5.0), 0.0);
        assert_eq!(
            m(
                ShapeKind::Ramp {
                    start: 8.0,
                    end: 20.0
                },
                11.0
            ),
            0.25
        );
        assert_eq!(
            m(
                ShapeKind::Ramp {
                    start: 20.0,
                    end: 8.0
                },
                11.0
            ),
            0.75
        );
        let d = ShapeKind::Discrete {
            xs: vec![0.0, 1.0, 3.0],
            ys: vec![0.0, 1.0, 0.0],
        };
        assert_eq!(m(d.clone(), 2.0), 0.5);
        assert_eq!(m(d, -1.0), 0.0);
    }

    #[test]
    fn smooth_shapes_by_hand() {
        let g = ShapeKind::Gaussian { mean: 1.0, sd: 2.0 };
        assert!((m(g, 3.0) - (-0.5f64).exp()).abs() < 1e-15);
        let s = ShapeKind::SShape {
            start: 0.0,
            end: 4.0,
        };
        assert_eq!(m(s.clone(), 1.0), 0.125);
        assert_eq!(m(s, 3.0), 0.875);
        assert_eq!(
            m(
                ShapeKind::Sigmoid {
                    inflection: 1.0,
                    slope: 3.0
                },
                1.0
            ),
            0.5
        );
        assert!(
            (m(
                ShapeKind::Cosine {
                    center: 0.0,
                    width: 2.0
                },
                0.5
            ) - 0.5)
                .abs()
                < 1e-15
        );
        assert_eq!(
            m(
                ShapeKind::Bell {
                    center: 0.0,
                    width: 2.0,
                    slope: 1.0
                },
                2.0
            ),
            0.5
        );
        assert!(
            (m(
                ShapeKind::SemiEllipse {
                    start: 0.0,
                    end: 2.0
                },
                1.5
            ) - 0.75f64.sqrt())
            .abs()
                < 1e-15
        );
    }

    #[test]
    fn trapezoid_form_matches_every_shape_it_replaces() {
        let shapes = [
            ShapeKind::Triangle {
                a: 2.0,
                b: 8.0,
                c: 20.0,
            },
            ShapeKind::Triangle {
                a: 0.0,
                b: 0.0,
                c: 1.0,
            },
            ShapeKind::Triangle {
                a: 0.0,
                b: 1.0,
                c: 1.0,
            },
            ShapeKind::Trapezoid {
                a: 0.0,
                b: 0.0,
                c: 2.0,
                d: 5.0,
            },
            ShapeKind::Ramp {
                start: 8.0,
                end: 20.0,
            },
            ShapeKind::Ramp {
                start: 20.0,
                end: 8.0,
            },
        ];
        for kind in shapes {
            let [a, b, c, d] = kind.as_trapezoid().expect("piecewise linear");
            for i in -10..=250 {
                let x = i as f64 * 0.1;
                assert_eq!(
                    trapezoid(x, a, b, c, d),
                    m(kind.clone(), x),
                    "{kind:?} at {x}"
                );
            }
        }
    }

    #[test]
    fn tsukamoto_inverts_monotonic_shapes() {
        for kind in [
            ShapeKind::Ramp {
                start: 1.0,
                end: 3.0,
            },
            ShapeKind::Sigmoid {
                inflection: 1.0,
                slope: 2.0,
            },
            ShapeKind::SShape {
                start: 0.0,
                end: 4.0,
            },
            ShapeKind::ZShape {
                start: 0.0,
                end: 4.0,
            },
            ShapeKind::Concave {
                inflection: 1.0,
                end: 3.0,
            },
            ShapeKind::Concave {
                inflection: 3.0,
                end: 1.0,
            },
        ] {
            for y in [0.1, 0.3, 0.7, 0.9] {
                let x = kind.tsukamoto(y, 1.0);
                assert!(
                    (kind.membership(x, &[]) - y).abs() < 1e-12,
                    "{kind:?} at {y}"
                );
            }
        }
    }
}
