//! Random engines in `.fuzz` for the property tests that compare the batch
//! evaluator with the scalar one: every shape, norm, hedge, activation and
//! defuzzifier the language has, drawn from a seed proptest shrinks.

/// How far the draws reach.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Reach {
    /// Every shape, norm, hedge, activation and defuzzifier
    /// (`tests/batch.rs`).
    Everything,
    /// Everything, and what makes rows depend on each other or on awkward
    /// values (`tests/batch_edges.rs`): formula terms reading another input
    /// or an output, conditions on an output in later blocks, infinite and
    /// zero-width breakpoints, Takagi-Sugeno formula outputs. No `hold`:
    /// those tests feed rows a scalar loop would not see in that order.
    Widened,
}

/// The s-norms, in the order the draws index them (the first is the one
/// an exact centroid's max aggregation takes).
pub const SNORMS: &[&str] = &[
    "max",
    "probabilistic",
    "bounded_sum",
    "normalized_sum",
    "drastic",
    "einstein",
    "hamacher",
    "nilpotent",
    "sum",
];

/// The activations, in the order the draws index them.
pub const ACTIVATIONS: [&str; 7] = [
    "general",
    "proportional",
    "first(2, 0.1)",
    "last",
    "highest(2)",
    "lowest",
    "threshold(>=, 0.3)",
];

const TNORMS: [&str; 7] = [
    "min",
    "product",
    "bounded_difference",
    "drastic",
    "einstein",
    "hamacher",
    "nilpotent",
];

const HEDGES: [&str; 6] = ["", "not ", "very ", "somewhat ", "extremely ", "seldom "];

/// The input shapes: `Reach::Widened` draws from all, the other from those
/// not marked widened (the order is the draws' index, so it stays).
const SHAPES: [(&str, bool); 30] = [
    ("triangle(0, 2, 5)", false),
    ("trapezoid(1, 3, 5, 8)", false),
    ("ramp(6, 2)", false),
    ("ramp(3, 9)", false),
    ("rectangle(2, 6)", false),
    ("gaussian(5, 2)", false),
    ("gaussian_product(3, 1, 6, 2)", false),
    ("bell(6, 2, 2)", false),
    ("sigmoid(5, 1.5)", false),
    ("sigmoid_difference(2, 3, 3, 8)", false),
    ("sigmoid_product(2, 3, -3, 8)", false),
    ("pi(1, 3, 5, 9)", false),
    ("s(2, 8)", false),
    ("z(2, 8)", false),
    ("cosine(4, 6)", false),
    ("spike(5, 4)", false),
    ("concave(4, 6)", false),
    ("binary(5, 1)", false),
    ("discrete((0, 0), (4, 1), (10, 0.5))", false),
    ("semi_ellipse(2, 8)", false),
    ("arc(2, 8)", false),
    ("function(x / 10)", false),
    ("function(x / 10 + i0 / 20)", true),
    ("function(x / 10 - y1)", true),
    ("function(1 / (x - 5))", true),
    ("triangle(0, 2, 5) height 0.7", false),
    ("trapezoid(-inf, -inf, 2, 4)", true),
    ("triangle(6, 8, inf)", true),
    ("triangle(2, 2, 2.5)", true),
    ("trapezoid(0, 0, 10, 10)", true),
];

/// The draws a seed stands for: `pick(n)` is in `0..n`, each draw mixing
/// the next seed word, so proptest shrinks an engine by shrinking words.
pub fn picker(seed: &[u32]) -> impl FnMut(u32) -> u32 + '_ {
    let mut k = 0;
    move |n: u32| {
        k += 1;
        seed[k % seed.len()]
            .wrapping_mul(2654435761)
            .rotate_left(k as u32 % 31)
            % n
    }
}

/// A random engine in `.fuzz`, from the choices `seed` stands for.
pub fn engine(seed: &[u32], reach: Reach) -> String {
    let widened = reach == Reach::Widened;
    let mut pick = picker(seed);
    let shapes: Vec<&str> = SHAPES
        .iter()
        .filter(|&&(_, wide)| widened || !wide)
        .map(|&(shape, _)| shape)
        .collect();
    let n_in = 1 + pick(3) as usize;
    let mut s = String::from("system random\n");
    for i in 0..n_in {
        let clamp = if pick(4) == 0 { " clamp" } else { "" };
        s += &format!("input i{i} [0, 10]{clamp}\n");
        for t in 0..3 {
            s += &format!("  T{t} = {}\n", shapes[pick(shapes.len() as u32) as usize]);
        }
    }
    for o in 0..2 {
        s += &output(o, n_in, &mut pick, reach);
    }
    let blocks = 1 + pick(if widened { 3 } else { 2 });
    for b in 0..blocks {
        s += &block_header(&mut pick);
        for _ in 0..(2 + pick(5)) {
            s += &rule(&mut pick, n_in, widened && b > 0);
        }
    }
    s
}

fn block_header(p: &mut dyn FnMut(u32) -> u32) -> String {
    format!(
        "rules (and: {}, or: {}, implication: {}, activation: {})\n",
        TNORMS[p(TNORMS.len() as u32) as usize],
        SNORMS[p(SNORMS.len() as u32) as usize],
        TNORMS[p(2) as usize],
        ACTIVATIONS[p(ACTIVATIONS.len() as u32) as usize],
    )
}

/// A rule; `on_outputs` lets a condition read an output (a block after
/// the first, where the outputs' degrees so far are defined).
fn rule(pick: &mut dyn FnMut(u32) -> u32, n_in: usize, on_outputs: bool) -> String {
    let prop = |p: &mut dyn FnMut(u32) -> u32| {
        let hedge = HEDGES[p(HEDGES.len() as u32) as usize];
        if on_outputs && p(4) == 0 {
            format!("y{} is {hedge}O{}", p(2), p(3))
        } else {
            format!("i{} is {hedge}T{}", p(n_in as u32), p(3))
        }
    };
    let mut cond = prop(pick);
    for _ in 0..pick(3) {
        let op = if pick(2) == 0 { "and" } else { "or" };
        cond = format!("{cond} {op} {}", prop(pick));
    }
    let weight = if pick(4) == 0 { " with 0.5" } else { "" };
    let o = pick(2);
    let hedge = ["", "very "][pick(3).min(1) as usize * pick(2) as usize];
    format!("  if {cond} then y{o} is {hedge}O{}{weight}\n", pick(3))
}

fn output(o: usize, n_in: usize, pick: &mut dyn FnMut(u32) -> u32, reach: Reach) -> String {
    let widened = reach == Reach::Widened;
    let kind = pick(if widened { 5 } else { 4 });
    let coefficients = vec!["0.05"; n_in + 1].join(", ");
    let linear = format!("linear({coefficients})");
    let terms: [&str; 3] = match kind {
        0 => ["constant(0.2)", &linear, "constant(0.9)"],
        1 => ["ramp(0, 1)", "s(0.2, 0.9)", "concave(0.3, 0.8)"],
        2 => [
            "triangle(0, 0, 0.5)",
            "ramp(0.8, 0.2)",
            "trapezoid(0.4, 0.6, 1, 1)",
        ],
        3 => ["gaussian(0.2, 0.1)", "ramp(0.8, 0.2)", "sigmoid(0.7, 12)"],
        _ => ["constant(0.2)", "function(x / 2 + 0.1)", "function(1 / x)"],
    };
    let exact = kind == 2 && pick(2) == 0;
    let defuzz = if kind < 2 || kind == 4 {
        let weighted = ["weighted_average", "weighted_sum"][pick(2) as usize];
        let of = ["(takagi_sugeno)", "(tsukamoto)", "", "", "(takagi_sugeno)"][kind as usize];
        format!("{weighted}{of}")
    } else {
        let method = ["centroid", "bisector", "mean_of_maximum", "som", "lom"][pick(5) as usize];
        let scheme = match pick(3) {
            _ if exact => "exact".to_string(),
            0 => format!("endpoint, {}", 21 + pick(80)),
            _ => format!("midpoint, {}", 50 + pick(150)),
        };
        format!("{method}({scheme})")
    };
    let fallbacks = if widened {
        ["0.5", "nan", "0.5", "0.7", "2"]
    } else {
        ["0.5", "nan", "0.5", "hold", "hold else 0.1"]
    };
    let fallback = fallbacks[pick(5) as usize];
    let mut s = format!("output y{o} [0, 1]\n");
    for (t, shape) in terms.iter().enumerate() {
        s += &format!("  O{t} = {shape}\n");
    }
    s += &format!("  defuzzify {defuzz}\n  no rule fired => {fallback}\n");
    let aggregations = if exact { &SNORMS[..1] } else { SNORMS };
    let aggregation = aggregations[pick(aggregations.len() as u32) as usize];
    s += &format!(
        "  aggregation {}\n",
        if exact && pick(2) == 0 {
            "sum"
        } else {
            aggregation
        }
    );
    if pick(3) == 0 {
        s += "  clamp\n";
    }
    s
}
