//! Holes in a rule base, as diagnostics an expert can act on: stretches of
//! an input no term covers, rules with the same condition and different
//! conclusions, regions of the input space where no rule concluding an
//! output fires (and what the output does there), and rules that never fire.
//! The grid findings are over the same grid `flexnav diff` uses.

use crate::diff::default_steps;
use crate::model::{Model, VarModel};
use crate::{BatchScratch, RuleId, Scratch, Table};
use flexnav_grammar::ast::{File, VarKind, Variable};
use flexnav_grammar::{line, Diagnostic, Span};

/// Points per input range for the term-coverage scan (every 0.1 %).
const COVERAGE_POINTS: usize = 1001;

/// Every finding for a checked file: its model and table must be the file's.
pub fn lint(file: &File, model: &Model, table: &Table, steps: Option<usize>) -> Vec<Diagnostic> {
    let mut out = Vec::new();
    for (v, ast) in model
        .inputs
        .iter()
        .zip(file.variables().filter(|v| v.kind == VarKind::Input))
    {
        uncovered(v, ast, &mut out);
    }
    same_conditions(file, &mut out);
    let steps = steps.unwrap_or_else(|| default_steps(table.signature().inputs.len()));
    grid_findings(file, model, table, steps, &mut out);
    out.sort_by_key(|d| d.span.start);
    out
}

/// Stretches of an input's range where every term is 0: only rules with
/// `not` or `any` on that input can fire there.
fn uncovered(v: &VarModel, ast: &Variable, out: &mut Vec<Diagnostic>) {
    // Terms that read other variables (function, linear) have no fixed coverage.
    let reads_others = |k: &crate::shape::ShapeKind| {
        matches!(
            k,
            crate::shape::ShapeKind::Function { .. } | crate::shape::ShapeKind::Linear { .. }
        )
    };
    if v.terms.is_empty() || v.terms.iter().any(|t| reads_others(&t.shape.kind)) {
        return;
    }
    let x = |i: usize| v.min + (v.max - v.min) * i as f64 / (COVERAGE_POINTS - 1) as f64;
    let bare = |i: usize| v.terms.iter().all(|t| t.shape.membership(x(i), &[]) <= 0.0);
    let mut i = 0;
    while i < COVERAGE_POINTS {
        if !bare(i) {
            i += 1;
            continue;
        }
        let start = i;
        while i < COVERAGE_POINTS && bare(i) {
            i += 1;
        }
        out.push(
            Diagnostic::warning(
                ast.name.span,
                format!(
                    "no term of `{}` covers [{}, {}]",
                    v.name,
                    short(x(start)),
                    short(x(i - 1))
                ),
            )
            .with_hint("only rules with `not` or `any` on it can fire there"),
        );
    }
}

/// Two rules of one block with the same condition and different conclusions.
fn same_conditions(file: &File, out: &mut Vec<Diagnostic>) {
    for block in file.blocks() {
        for (j, later) in block.rules.iter().enumerate() {
            let earlier = block.rules[..j]
                .iter()
                .find(|r| r.antecedent == later.antecedent && r.conclusions != later.conclusions);
            if let Some(earlier) = earlier {
                out.push(
                    Diagnostic::warning(
                        later.span,
                        "this rule has the same condition as an earlier one, with other conclusions",
                    )
                    .with_hint(format!("the earlier rule: {}", line::rule(earlier))),
                );
            }
        }
    }
}

/// Over the grid: each rule's largest degree, and per output the points
/// where no rule concluding it fires (with their bounding box).
fn grid_findings(
    file: &File,
    model: &Model,
    table: &Table,
    steps: usize,
    out: &mut Vec<Diagnostic>,
) {
    let n_in = table.signature().inputs.len();
    if n_in == 0 {
        // No input, no grid: the outputs are constants, and an output no
        // rule writes is the checker's warning. The sweep cut its rows
        // into chunks of zero inputs, and panicked.
        return;
    }
    let Some(points) = crate::diff::grid_points(steps, n_in) else {
        out.push(Diagnostic::warning(
            flexnav_grammar::Span { start: 0, end: 0 },
            format!(
                "the grid of {steps} steps per input over {n_in} inputs is past {} points: rules that never fire are not looked for (take fewer steps)",
                crate::diff::GRID_MAX_POINTS
            ),
        ));
        return;
    };
    let Some(sweep) = sweep(model, table, steps, points) else {
        return;
    };
    let outputs_ast = file.variables().filter(|v| v.kind == VarKind::Output);
    for ((o, hole), ast) in sweep.holes.iter().enumerate().zip(outputs_ast) {
        if hole.count > 0 {
            let name = &model.outputs[o].var.name;
            let sig = table.signature();
            out.push(hole.diagnostic(name, ast.name.span, sig, points, model, o));
        }
    }
    for (r, &p) in sweep.peak.iter().enumerate() {
        if p <= 0.0 {
            let id = RuleId(r as u32);
            out.push(Diagnostic::warning(
                table.rule_span(id),
                format!(
                    "rule {} never fires over the grid ({points} points, {steps} per input)",
                    table.rule_label(id)
                ),
            ));
        }
    }
}

/// What a sweep of the grid found: each rule's largest degree, and per
/// output where no rule concluding it fired.
struct Sweep {
    peak: Vec<f64>,
    holes: Vec<Hole>,
}

/// Per output, the rules that conclude it.
fn writers(model: &Model, outputs: usize) -> Vec<Vec<usize>> {
    (0..outputs)
        .map(|o| {
            model
                .blocks
                .iter()
                .flat_map(|b| &b.rules)
                .enumerate()
                .filter(|(_, r)| r.conclusions.iter().any(|c| c.output == o))
                .map(|(i, _)| i)
                .collect()
        })
        .collect()
}

/// Evaluates the `points` of the grid of `steps` per input, `None` if the
/// batch evaluator refuses the table.
fn sweep(model: &Model, table: &Table, steps: usize, points: usize) -> Option<Sweep> {
    let sig = table.signature();
    let (n_in, n_out) = (sig.inputs.len(), sig.outputs.len());
    let fractions = crate::even_fractions(steps);
    let writers = writers(model, n_out);
    // The points go through `eval_batch` a lane group at a time, the
    // largest call whose rule degrees the scratch keeps.
    let mut scratch = BatchScratch::new(table);
    let chunk = scratch.rows_with_degrees();
    let (mut inputs, mut outputs) = (vec![0.0; n_in * chunk], vec![0.0; n_out * chunk]);
    let mut sweep = Sweep {
        peak: vec![0.0f64; table.rule_count()],
        holes: (0..n_out).map(|_| Hole::new(n_in)).collect(),
    };
    for first in (0..points).step_by(chunk) {
        let rows = chunk.min(points - first);
        for (row, point) in inputs.chunks_mut(n_in).take(rows).enumerate() {
            sig.grid_point(&fractions, first + row, point);
        }
        let (batch_in, batch_out) = (&inputs[..rows * n_in], &mut outputs[..rows * n_out]);
        table.eval_batch(batch_in, batch_out, &mut scratch).ok()?;
        for row in 0..rows {
            let degree = |r: usize| scratch.rule_degree(r, row).unwrap_or(0.0);
            for (r, p) in sweep.peak.iter_mut().enumerate() {
                // `f64::max` drops a NaN degree: a NaN rule does not fire.
                *p = p.max(degree(r));
            }
            for (o, hole) in sweep.holes.iter_mut().enumerate() {
                // A NaN degree does not fire (see the NaN semantics in ARCHITECTURE.md).
                if writers[o]
                    .iter()
                    .all(|&r| degree(r).is_nan() || degree(r) <= 0.0)
                {
                    hole.add(
                        &inputs[row * n_in..(row + 1) * n_in],
                        outputs[row * n_out + o],
                    );
                }
            }
        }
    }
    Some(sweep)
}

/// Each rule's largest firing strength over points shown one after another,
/// such as the inputs a navigator fed to the table over a log: the grid
/// says what a rule base can do, a log what it did on the robot. The
/// points run in sequence on one state, as they did in the navigator.
#[derive(Debug)]
pub struct Firing<'a> {
    table: &'a Table,
    scratch: Scratch,
    outputs: Vec<f64>,
    peak: Vec<f64>,
    points: usize,
}

impl<'a> Firing<'a> {
    /// No points seen yet.
    pub fn new(table: &'a Table) -> Firing<'a> {
        Firing {
            table,
            scratch: Scratch::new(table),
            outputs: vec![0.0; table.signature().outputs.len()],
            peak: vec![0.0; table.rule_count()],
            points: 0,
        }
    }

    /// Evaluates one point (the table's inputs in signature order); a point
    /// of the wrong length is not counted.
    pub fn add(&mut self, inputs: &[f64]) {
        if self
            .table
            .eval(inputs, &mut self.outputs, &mut self.scratch)
            .is_err()
        {
            return;
        }
        self.points += 1;
        for (p, d) in self.peak.iter_mut().zip(self.scratch.rule_degrees()) {
            // `f64::max` drops a NaN degree: a NaN rule does not fire.
            *p = p.max(*d);
        }
    }

    /// The points evaluated.
    pub fn points(&self) -> usize {
        self.points
    }

    /// A warning at each rule that never fired, its hint naming `source`
    /// (the log), so the expert knows which recording never reached it.
    pub fn never_fired(&self, source: &str) -> Vec<Diagnostic> {
        let table = self.table;
        (0..table.rule_count())
            .filter(|&r| self.peak[r] <= 0.0)
            .map(|r| {
                let id = RuleId(r as u32);
                Diagnostic::warning(
                    table.rule_span(id),
                    format!("rule {} never fires over {source}", table.rule_label(id)),
                )
                .with_hint(format!(
                    "its firing strength is 0 at all {} samples the navigator fed the rules from {source}",
                    self.points
                ))
            })
            .collect()
    }
}

/// The grid points where no rule concluding an output fired.
struct Hole {
    count: usize,
    bounds: Vec<(f64, f64)>,
    value: f64,
}

impl Hole {
    fn new(inputs: usize) -> Hole {
        Hole {
            count: 0,
            bounds: vec![(f64::INFINITY, f64::NEG_INFINITY); inputs],
            value: f64::NAN,
        }
    }

    fn add(&mut self, inputs: &[f64], value: f64) {
        self.count += 1;
        self.value = value;
        for (b, &x) in self.bounds.iter_mut().zip(inputs) {
            *b = (b.0.min(x), b.1.max(x));
        }
    }

    fn diagnostic(
        &self,
        name: &str,
        span: Span,
        sig: &crate::Signature,
        points: usize,
        model: &Model,
        o: usize,
    ) -> Diagnostic {
        let within: Vec<String> = sig
            .inputs
            .iter()
            .zip(&self.bounds)
            .map(|(p, (lo, hi))| format!("{} in [{}, {}]", p.name, short(*lo), short(*hi)))
            .collect();
        let then = if model.outputs[o].no_fire.hold {
            "it holds its last value".to_string()
        } else {
            format!("it takes its `no rule fired` value {}", short(self.value))
        };
        Diagnostic::warning(
            span,
            format!(
                "no rule concluding `{name}` fires at {} of {points} grid points, within {}",
                self.count,
                within.join(", ")
            ),
        )
        .with_hint(then)
    }
}

fn short(v: f64) -> String {
    flexnav_grammar::format_f64(format!("{v:.4e}").parse().unwrap_or(v))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn findings(source: &str) -> Vec<String> {
        let file = flexnav_grammar::parse(source).expect("parses");
        let model = crate::check(&file).model.expect("checks");
        let table = crate::compile(&model);
        lint(&file, &model, &table, Some(21))
            .into_iter()
            .map(|d| d.message)
            .collect()
    }

    const COVERED: &str = "system s\ninput x [0, 10]\n  LOW = ramp(6, 2)\n  HIGH = ramp(2, 6)\n\
                           output y [0, 1]\n  A = triangle(0, 0, 1)\n  B = triangle(0, 1, 1)\n  \
                           defuzzify centroid\n  no rule fired => 0.5\nrules (aggregation: max)\n  \
                           R1: if x is LOW then y is A\n  R2: if x is HIGH then y is B\n";

    /// A ruleset without inputs (an empty file, or outputs alone) checks;
    /// lint panicked on its grid of no inputs. It has no grid findings
    /// (an output no rule writes is the checker's warning).
    #[test]
    fn a_ruleset_without_inputs_is_linted_without_a_grid() {
        let constant = "output y [0, 1]\n  A = constant(0.5)\n  defuzzify weighted_average\n  \
                        no rule fired => 0.2\n";
        for source in ["# nothing yet\n", constant] {
            assert_eq!(findings(source), Vec::<String>::new(), "{source}");
        }
    }

    #[test]
    fn a_covered_rule_base_has_no_findings() {
        assert_eq!(findings(COVERED), Vec::<String>::new());
    }

    #[test]
    fn a_hole_cut_between_two_terms_is_found_with_its_bounds() {
        let cut = COVERED
            .replace("LOW = ramp(6, 2)", "LOW = ramp(4, 2)")
            .replace("HIGH = ramp(2, 6)", "HIGH = ramp(6, 8)");
        let f = findings(&cut);
        assert!(
            f.iter().any(|m| m == "no term of `x` covers [4, 6]"),
            "{f:?}"
        );
        // Grid points every 0.5: x = 4, 4.5, ..., 6 (five points).
        assert!(
            f.iter().any(|m| m.starts_with(
                "no rule concluding `y` fires at 5 of 21 grid points, within x in [4, 6]"
            )),
            "{f:?}"
        );
    }

    #[test]
    fn rules_the_points_shown_never_reach_are_named_and_the_others_not() {
        let src = COVERED.replace(
            "  R2: if x is HIGH then y is B\n",
            "  R2: if x is HIGH then y is B\n  R3: if x is very HIGH then y is A\n",
        );
        let table = crate::compile_source(&src).expect("compiles").table;
        let mut firing = Firing::new(&table);
        // x stays at or below 2, where HIGH (and so R2 and R3) is 0.
        for x in [0.0, 1.0, 2.0] {
            firing.add(&[x]);
        }
        firing.add(&[1.0, 2.0]); // wrong length: not a point
        assert_eq!(firing.points(), 3);
        let found: Vec<String> = firing
            .never_fired("a.csv")
            .into_iter()
            .map(|d| format!("{} | {}", d.message, d.hint.unwrap_or_default()))
            .collect();
        assert_eq!(found.len(), 2, "{found:?}");
        assert!(
            found[0].starts_with("rule R2 never fires over a.csv |"),
            "{found:?}"
        );
        assert!(found[1].starts_with("rule R3 never fires"), "{found:?}");
        assert!(found
            .iter()
            .all(|f| f.contains("3 samples") && f.contains("a.csv")));
        firing.add(&[10.0]);
        assert!(firing.never_fired("a.csv").is_empty());
    }

    #[test]
    fn a_rule_that_cannot_fire_and_a_contradiction_are_found() {
        // LOW and HIGH no longer overlap: R3 cannot fire anywhere.
        let src = COVERED
            .replace("LOW = ramp(6, 2)", "LOW = ramp(4, 2)")
            .replace("HIGH = ramp(2, 6)", "HIGH = ramp(6, 8)")
            .replace(
                "  R2: if x is HIGH then y is B\n",
                "  R2: if x is HIGH then y is B\n  R3: if x is LOW and x is HIGH then y is B\n  R4: if x is HIGH then y is A\n",
            );
        let f = findings(&src);
        assert!(
            f.iter().any(|m| m.starts_with("rule R3 never fires")),
            "{f:?}"
        );
        assert!(
            !f.iter().any(|m| m.starts_with("rule R4 never fires")),
            "{f:?}"
        );
        assert_eq!(
            f.iter()
                .filter(|m| m.contains("same condition as an earlier one"))
                .count(),
            1,
            "{f:?}"
        );
    }
}
