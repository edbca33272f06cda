//! Checked model -> flat [`Table`].
//!
//! Every decision that does not depend on the inputs is taken here, once:
//! which memberships each block needs (each computed once per evaluation),
//! the postfix program of each antecedent, where each conclusion's degree
//! goes, and for integral outputs the sample grid with every term's
//! membership on it, or the knots and line pieces for exact integration.

use crate::model::{Condition, Defuzz, Model, OutputModel, Scheme, VarRef, WeightedKind};
use crate::ops::{SNorm, TNorm};
use crate::shape::Shape;
use crate::table::{
    BlockEntry, ConclusionEntry, Facts, Grid, Instr, LiteralRule, LiteralRules, LonePiece,
    MembershipId, MembershipSlot, OutputPlan, Pieces, Port, RuleEntry, SampleLine, SampleRun,
    SideTables, Signature, Sizes, Table, ValueId, PADDED_WIDTH,
};
use std::collections::HashMap;

/// Compiles a checked model.
pub fn compile(model: &Model) -> Table {
    let mut cx = Compiler::new(model);
    for (b, block) in model.blocks.iter().enumerate() {
        cx.block(b, block);
    }
    cx.finish()
}

struct Compiler<'a> {
    model: &'a Model,
    table: Table,
    slots: HashMap<(VarRef, usize), MembershipId>,
    negations: HashMap<u32, MembershipId>,
    depth: usize,
    max_depth: usize,
}

impl<'a> Compiler<'a> {
    fn new(model: &'a Model) -> Self {
        let signature = signature(model);
        let mut degree_offset = 0;
        let outputs = model
            .outputs
            .iter()
            .map(|o| {
                let implication = last_writer_implication(model, o, &model.outputs);
                let plan = output_plan(o, degree_offset, implication);
                degree_offset += o.var.terms.len() as u32;
                plan
            })
            .collect();
        let table = Table {
            signature,
            memberships: Vec::new(),
            program: Vec::new(),
            literals: Vec::new(),
            rules: Vec::new(),
            conclusions: Vec::new(),
            hedges: Vec::new(),
            blocks: Vec::new(),
            outputs,
            output_conclusions: vec![Vec::new(); model.outputs.len()],
            degree_init: Vec::new(),
            sizes: Sizes::default(),
            facts: Facts::default(),
            info: SideTables {
                name: model.name.clone(),
                term_names: model
                    .outputs
                    .iter()
                    .map(|o| o.var.terms.iter().map(|t| t.name.clone()).collect())
                    .collect(),
                input_terms: model
                    .inputs
                    .iter()
                    .map(|v| {
                        v.terms
                            .iter()
                            .map(|t| (t.name.clone(), t.shape.clone()))
                            .collect()
                    })
                    .collect(),
                ..SideTables::default()
            },
        };
        Compiler {
            model,
            table,
            slots: HashMap::new(),
            negations: HashMap::new(),
            depth: 0,
            max_depth: 0,
        }
    }

    fn block(&mut self, index: usize, block: &crate::model::BlockModel) {
        let memberships_start = self.table.memberships.len() as u32;
        let rules_start = self.table.rules.len() as u32;
        let conclusions_start = self.table.conclusions.len() as u32;
        for rule in &block.rules {
            let program_start = self.table.program.len() as u32;
            self.depth = 0;
            self.condition(&rule.antecedent);
            let literals = self.literals(&rule.antecedent);
            let conclusions_start = self.table.conclusions.len() as u32;
            for c in &rule.conclusions {
                let hedges_start = self.table.hedges.len() as u32;
                self.table.hedges.extend(c.hedges.iter().rev());
                let plan = &self.table.outputs[c.output];
                let id = self.table.conclusions.len() as u32;
                self.table.output_conclusions[c.output].push(id);
                self.table.conclusions.push(ConclusionEntry {
                    rule: self.table.rules.len() as u32,
                    output: c.output as u32,
                    degree_slot: plan.degree_offset + c.term as u32,
                    term: c.term as u32,
                    hedges: hedges_start..self.table.hedges.len() as u32,
                    combine: plan.combine,
                });
            }
            self.table.rules.push(RuleEntry {
                program: program_start..self.table.program.len() as u32,
                literals,
                conclusions: conclusions_start..self.table.conclusions.len() as u32,
                weight: rule.weight,
            });
            self.table.info.rule_labels.push(rule.label.clone());
            self.table.info.rule_spans.push(rule.span);
            let mut premises = Vec::new();
            crate::view::collect_premises(&rule.antecedent, &mut premises);
            self.table.info.rule_premises.push(premises);
            self.table.info.rule_blocks.push(index as u32);
        }
        let literal_rules = self.literal_rules(block.and, rules_start as usize);
        let plain_max = block.activation == crate::ops::Activation::General
            && self.table.conclusions[conclusions_start as usize..]
                .iter()
                .all(|c| {
                    c.hedges.is_empty()
                        && c.combine == SNorm::Maximum
                        && !self.table.outputs[c.output as usize].presence
                });
        let sequential = block.activation == crate::ops::Activation::General
            && self.table.program[self.table.rules[rules_start as usize..]
                .first()
                .map_or(0, |r| r.program.start as usize)..]
                .iter()
                .any(|i| matches!(i, Instr::LoadDegree(_)));
        self.table.blocks.push(BlockEntry {
            and: block.and,
            or: block.or,
            implication: block.implication,
            activation: block.activation,
            rules: rules_start..self.table.rules.len() as u32,
            conclusions: conclusions_start..self.table.conclusions.len() as u32,
            literal_rules,
            plain_max,
            memberships: memberships_start..self.table.memberships.len() as u32,
            sequential,
        });
    }

    fn push(&mut self, instr: Instr) {
        match instr {
            Instr::Load(_) | Instr::LoadDegree(_) | Instr::One => self.depth += 1,
            Instr::And(n) | Instr::Or(n) => self.depth -= n as usize - 1,
            Instr::Hedge(_) => {}
        }
        self.max_depth = self.max_depth.max(self.depth);
        self.table.program.push(instr);
    }

    fn condition(&mut self, c: &Condition) {
        match c {
            Condition::And(ops) | Condition::Or(ops) if ops.is_empty() => self.push(Instr::One),
            Condition::And(ops) => {
                ops.iter().for_each(|o| self.condition(o));
                self.push(Instr::And(ops.len() as u32));
            }
            Condition::Or(ops) => {
                ops.iter().for_each(|o| self.condition(o));
                self.push(Instr::Or(ops.len() as u32));
            }
            Condition::Prop { var, term, hedges } => {
                match (var, term) {
                    (VarRef::Output(o), Some(t)) => {
                        let slot = self.table.outputs[*o].degree_offset + *t as u32;
                        self.push(Instr::LoadDegree(slot));
                    }
                    (VarRef::Input(_), Some(t)) => {
                        let id = self.membership(*var, *t);
                        self.push(Instr::Load(id));
                    }
                    (_, None) => self.push(Instr::One),
                }
                for h in hedges.iter().rev() {
                    self.push(Instr::Hedge(*h));
                }
            }
        }
    }

    /// The block's rules as one literal list, if every rule is a plain `min` conjunction.
    fn literal_rules(&self, and: TNorm, first_rule: usize) -> Option<LiteralRules> {
        let rules = &self.table.rules[first_rule..];
        if and != TNorm::Minimum || rules.is_empty() || rules.iter().any(|r| r.literals.is_none()) {
            return None;
        }
        let start = rules[0].literals.as_ref()?.start;
        let first_conclusion = rules[0].conclusions.start;
        let records: Vec<LiteralRule> = rules
            .iter()
            .filter_map(|r| {
                let literals = r.literals.as_ref()?;
                Some(LiteralRule {
                    start: literals.start - start,
                    end: literals.end - start,
                    slots_end: r.conclusions.end - first_conclusion,
                    weight: r.weight,
                })
            })
            .collect();
        let end = rules.last()?.literals.as_ref()?.end;
        let conclusions = first_conclusion as usize..rules.last()?.conclusions.end as usize;
        let all = &self.table.literals[start as usize..end as usize];
        let (width, padded) = padded_literals(all, &records);
        Some(LiteralRules {
            literals: start..end,
            rules: records,
            slots: self.table.conclusions[conclusions]
                .iter()
                .map(|c| c.degree_slot)
                .collect(),
            width,
            padded,
        })
    }

    /// The antecedent as a conjunction of plain or negated memberships, if it
    /// is one. A condition on an output is no membership: it reads how
    /// strongly the rules before it concluded the term (`LoadDegree`), so
    /// a rule with one keeps its program. (As a literal it read a
    /// membership of the output's value, the evaluation before's, under
    /// every activation but `general`, whose blocks run their programs.)
    fn literals(&mut self, c: &Condition) -> Option<std::ops::Range<u32>> {
        let props: Vec<&Condition> = match c {
            Condition::And(ops) if !ops.is_empty() => ops.iter().collect(),
            Condition::Prop { .. } => vec![c],
            _ => return None,
        };
        let mut literals = Vec::with_capacity(props.len());
        for p in props {
            let Condition::Prop {
                var: var @ VarRef::Input(_),
                term: Some(term),
                hedges,
            } = p
            else {
                return None;
            };
            let negated = match hedges.as_slice() {
                [] => false,
                [flexnav_grammar::ast::Hedge::Not] => true,
                _ => return None,
            };
            let id = self.membership(*var, *term);
            literals.push(if negated { self.negation(id) } else { id });
        }
        let start = self.table.literals.len() as u32;
        self.table.literals.extend(literals);
        Some(start..self.table.literals.len() as u32)
    }

    /// A slot holding `1 - m`, shared by every literal that negates `m`.
    fn negation(&mut self, m: MembershipId) -> MembershipId {
        if let Some(id) = self.negations.get(&m.0) {
            return *id;
        }
        let id = MembershipId(self.table.memberships.len() as u32);
        self.table.memberships.push(MembershipSlot::Not(m));
        self.negations.insert(m.0, id);
        id
    }

    fn membership(&mut self, var: VarRef, term: usize) -> MembershipId {
        if let Some(id) = self.slots.get(&(var, term)) {
            return *id;
        }
        let n_inputs = self.model.inputs.len();
        let (value, shape) = match var {
            VarRef::Input(i) => (i, self.model.inputs[i].terms[term].shape.clone()),
            VarRef::Output(o) => (
                n_inputs + o,
                self.model.outputs[o].var.terms[term].shape.clone(),
            ),
        };
        let id = MembershipId(self.table.memberships.len() as u32);
        let value = ValueId(value as u32);
        self.table
            .memberships
            .push(match shape.kind.as_trapezoid() {
                Some(points) if crate::shape::slopes_hold(points) => MembershipSlot::Trapezoid {
                    value,
                    points,
                    slopes: crate::shape::slopes(points),
                    height: shape.height,
                },
                _ => MembershipSlot::Shape { value, shape },
            });
        self.slots.insert((var, term), id);
        id
    }

    fn finish(mut self) -> Table {
        let t = &mut self.table;

        t.degree_init = t
            .outputs
            .iter()
            .flat_map(|o| {
                let init = if o.presence { f64::NAN } else { 0.0 };
                std::iter::repeat_n(init, o.terms.len())
            })
            .collect();
        t.sizes = Sizes {
            stack: self.max_depth.max(1),
            degrees: t.outputs.iter().map(|o| o.terms.len()).sum(),
            curve: t
                .outputs
                .iter()
                .filter_map(|o| o.grid.as_ref())
                .map(|g| g.xs.len())
                .max()
                .unwrap_or(0),
            breaks: t
                .outputs
                .iter()
                .filter_map(|o| o.pieces.as_ref().map(|p| max_breaks(p, o.terms.len())))
                .max()
                .unwrap_or(0),
            segments: 0,
            terms: t.outputs.iter().map(|o| o.terms.len()).max().unwrap_or(0),
        };
        t.sizes.segments = t
            .outputs
            .iter()
            .filter_map(|o| o.pieces.as_ref())
            .map(|p| (p.knots.len() - 1) * (t.sizes.breaks + 1))
            .max()
            .unwrap_or(0);
        t.facts = Facts {
            carries_state: crate::batch::carries_state(t),
            shape_slots: t
                .memberships
                .iter()
                .any(|m| matches!(m, MembershipSlot::Shape { .. })),
            presence: t.outputs.iter().any(|o| o.presence),
        };
        self.table
    }
}

/// [`LiteralRules::width`] and [`LiteralRules::padded`] of a block's rules.
fn padded_literals(literals: &[MembershipId], rules: &[LiteralRule]) -> (usize, Vec<MembershipId>) {
    let rule_literals = |r: &LiteralRule| &literals[r.start as usize..r.end as usize];
    let width = rules
        .iter()
        .map(|r| rule_literals(r).len())
        .max()
        .unwrap_or(0);
    if width > PADDED_WIDTH {
        return (0, Vec::new());
    }
    let padded = rules
        .iter()
        .flat_map(|r| {
            let own = rule_literals(r);
            (0..width).map(move |k| own[k.min(own.len() - 1)])
        })
        .collect();
    (width, padded)
}

fn signature(model: &Model) -> Signature {
    let port = |v: &crate::model::VarModel, default: f64, clamp: bool| Port {
        name: v.name.clone(),
        unit: v.unit.clone(),
        min: v.min,
        max: v.max,
        default,
        clamp,
    };
    Signature {
        inputs: model
            .inputs
            .iter()
            .map(|v| port(v, f64::NAN, v.clamp))
            .collect(),
        outputs: model
            .outputs
            .iter()
            .map(|o| port(&o.var, o.no_fire.value, o.clamp))
            .collect(),
    }
}

fn last_writer(model: &Model, output: usize) -> Option<usize> {
    model.blocks.iter().rposition(|b| {
        b.rules
            .iter()
            .any(|r| r.conclusions.iter().any(|c| c.output == output))
    })
}

fn last_writer_implication(model: &Model, output: &OutputModel, outputs: &[OutputModel]) -> TNorm {
    let index = outputs
        .iter()
        .position(|o| std::ptr::eq(o, output))
        .unwrap_or(0);
    last_writer(model, index).map_or(TNorm::Minimum, |b| model.blocks[b].implication)
}

fn output_plan(o: &OutputModel, degree_offset: u32, implication: TNorm) -> OutputPlan {
    let terms: Vec<Shape> = o.var.terms.iter().map(|t| t.shape.clone()).collect();
    let (min, max) = (o.var.min, o.var.max);
    let (grid, pieces) = match o.defuzz {
        Defuzz::Integral {
            scheme: Scheme::Exact,
            ..
        } => (None, Some(pieces(&terms, min, max))),
        Defuzz::Integral { scheme, .. } => (Some(grid(&terms, min, max, scheme)), None),
        _ => (None, None),
    };
    let combine = match o.defuzz {
        Defuzz::Integral { .. } => o.aggregation.unwrap_or(SNorm::Maximum),
        _ => o.aggregation.unwrap_or(SNorm::Sum),
    };
    OutputPlan {
        presence: !matches!(o.defuzz, Defuzz::Integral { .. })
            || !crate::ops::by_term(combine, implication),
        defuzz: infer_weighted(o.defuzz, &terms),
        combine,
        implication,
        terms,
        degree_offset,
        min,
        max,
        no_fire: o.no_fire,
        clamp: o.clamp,
        grid,
        pieces,
    }
}

/// A weighted defuzzifier over monotonic terms is Tsukamoto's.
fn infer_weighted(d: Defuzz, terms: &[Shape]) -> Defuzz {
    let tsukamoto = !terms.is_empty() && terms.iter().all(|t| t.kind.is_monotonic());
    match d {
        Defuzz::WeightedAverage(WeightedKind::TakagiSugeno) if tsukamoto => {
            Defuzz::WeightedAverage(WeightedKind::Tsukamoto)
        }
        Defuzz::WeightedSum(WeightedKind::TakagiSugeno) if tsukamoto => {
            Defuzz::WeightedSum(WeightedKind::Tsukamoto)
        }
        other => other,
    }
}

pub(crate) fn grid(terms: &[Shape], min: f64, max: f64, scheme: Scheme) -> Grid {
    let xs: Vec<f64> = match scheme {
        Scheme::Midpoint(n) => {
            let dx = (max - min) / n as f64;
            (0..n).map(|i| min + (i as f64 + 0.5) * dx).collect()
        }
        Scheme::Endpoint(n) => {
            let dx = (max - min) / (n - 1) as f64;
            (0..n).map(|i| min + i as f64 * dx).collect()
        }
        Scheme::Exact => Vec::new(),
    };
    let memberships: Vec<f64> = terms
        .iter()
        .flat_map(|t| xs.iter().map(move |&x| t.membership(x, &[])))
        .collect();
    let n = xs.len();
    let support = memberships
        .chunks(n.max(1))
        .map(|m| {
            let lo = m.iter().position(|&v| v != 0.0).unwrap_or(0);
            let hi = m.iter().rposition(|&v| v != 0.0).map_or(lo, |i| i + 1);
            (lo as u32, hi as u32)
        })
        .collect();
    let plain = memberships
        .iter()
        .all(|&m| m.is_finite() && m.is_sign_positive());
    let (runs, run_terms) = sample_runs(&memberships, terms.len(), n);
    let (runs, lines) = if plain {
        line_runs(terms, &xs, &memberships, runs, &run_terms)
    } else {
        (runs, Vec::new())
    };
    Grid {
        xs,
        memberships,
        support,
        plain,
        runs,
        run_terms,
        lines,
    }
}

/// A line costs about as much as this many samples added one by one
/// (some 37 vector operations for a group of lanes, against 4 or 5 a
/// sample: a minimum, two adds, a multiply, a load), so shorter stretches
/// are added sample by sample.
const MIN_LINE: usize = 8;

/// How far a sample's membership or position may be from its line, in
/// units of the largest on the stretch: a few dozen roundings, far below
/// anything a rule or a centroid can tell apart.
const LINE_TOLERANCE: f64 = 64.0 * f64::EPSILON;

/// [`Grid::runs`] with every one-term run of a piecewise-linear term cut
/// at the term's knots, and each stretch of at least [`MIN_LINE`] samples
/// whose memberships lie on a line given that line ([`SampleLine`]).
/// A stretch that is not on its line (a sample on a jump) stays sampled.
fn line_runs(
    terms: &[Shape],
    xs: &[f64],
    memberships: &[f64],
    runs: Vec<SampleRun>,
    run_terms: &[u32],
) -> (Vec<SampleRun>, Vec<SampleLine>) {
    let n = xs.len();
    let (mut out, mut lines) = (Vec::with_capacity(runs.len()), Vec::new());
    for run in runs {
        let t = run_terms[run.terms.start as usize] as usize;
        if run.terms.len() != 1 || !terms[t].kind.is_piecewise_linear() {
            out.push(run);
            continue;
        }
        let mu = &memberships[t * n..(t + 1) * n];
        for (lo, hi) in stretches(xs, &terms[t].kind.knots(), run.lo as usize, run.hi as usize) {
            let line = (hi - lo >= MIN_LINE)
                .then(|| fit_line(&xs[lo..hi], &mu[lo..hi]))
                .flatten();
            out.push(SampleRun {
                lo: lo as u32,
                hi: hi as u32,
                terms: run.terms.clone(),
                line: line.map(|line| {
                    lines.push(line);
                    lines.len() as u32 - 1
                }),
            });
        }
    }
    (out, lines)
}

/// Samples `lo..hi` cut wherever a knot lies after one sample and not
/// after the next: each stretch is on one piece of the term. The knots are
/// sorted once and each sample placed among them by a search (a discrete
/// term may have thousands, and a grid a million samples).
fn stretches(xs: &[f64], knots: &[f64], lo: usize, hi: usize) -> Vec<(usize, usize)> {
    let mut knots = knots.to_vec();
    knots.sort_by(f64::total_cmp);
    // How many knots are at or before `x`.
    let placed = |x: f64| knots.partition_point(|&k| k <= x);
    let mut cuts = vec![lo];
    cuts.extend((lo + 1..hi).filter(|&c| placed(xs[c]) > placed(xs[c - 1])));
    cuts.push(hi);
    cuts.windows(2).map(|w| (w[0], w[1])).collect()
}

/// The line through a stretch's end samples, from the end with the smaller
/// membership; `None` if a sample is off it by more than
/// [`LINE_TOLERANCE`].
fn fit_line(xs: &[f64], mu: &[f64]) -> Option<SampleLine> {
    let m = xs.len();
    let steps = (m - 1) as f64;
    let (first, last) = if mu[m - 1] < mu[0] {
        (m - 1, 0)
    } else {
        (0, m - 1)
    };
    let (a, x0) = (mu[first], xs[first]);
    let (b, h) = ((mu[last] - a) / steps, (xs[last] - x0) / steps);
    let scale = |v: &[f64]| v.iter().fold(0.0_f64, |s, v| s.max(v.abs()));
    let (mu_tol, x_tol) = (LINE_TOLERANCE * scale(mu), LINE_TOLERANCE * scale(xs));
    let on_line = (0..m).all(|c| {
        let j = c.abs_diff(first) as f64;
        (a + b * j - mu[c]).abs() <= mu_tol && (x0 + h * j - xs[c]).abs() <= x_tol
    });
    if !on_line {
        return None;
    }
    let mut line = SampleLine {
        m: m as f64,
        a,
        b,
        inv_b: 1.0 / b,
        x0,
        h,
        whole: (0.0, 0.0),
    };
    line.whole = crate::sampled::line_sums(&line, m as f64);
    Some(line)
}

/// [`Grid::runs`]: sample after sample, the terms nonzero there; a new run
/// wherever that set changes, none where it is empty.
fn sample_runs(memberships: &[f64], terms: usize, n: usize) -> (Vec<SampleRun>, Vec<u32>) {
    let (mut runs, mut run_terms) = (Vec::<SampleRun>::new(), Vec::new());
    let mut here = Vec::with_capacity(terms);
    for i in 0..n {
        here.clear();
        here.extend((0..terms as u32).filter(|&t| memberships[t as usize * n + i] != 0.0));
        if here.is_empty() {
            continue;
        }
        if let Some(last) = runs.last_mut() {
            if last.hi as usize == i && run_terms[last.terms.start as usize..] == here[..] {
                last.hi += 1;
                continue;
            }
        }
        let start = run_terms.len() as u32;
        run_terms.extend_from_slice(&here);
        runs.push(SampleRun {
            lo: i as u32,
            hi: i as u32 + 1,
            terms: start..run_terms.len() as u32,
            line: None,
        });
    }
    (runs, run_terms)
}

fn pieces(terms: &[Shape], min: f64, max: f64) -> Pieces {
    let mut knots: Vec<f64> = vec![min, max];
    knots.extend(
        terms
            .iter()
            .flat_map(|t| t.kind.knots())
            .filter(|&k| k > min && k < max),
    );
    knots.sort_by(f64::total_cmp);
    knots.dedup();
    let mut lines = Vec::with_capacity((knots.len() - 1) * terms.len());
    for w in knots.windows(2) {
        let (a, b) = (w[0], w[1]);
        for t in terms {
            // Each term is linear inside the interval: sample two interior
            // points and extend to the ends, which also gives the one-sided
            // limits at a jump (rectangle, binary).
            let v1 = t.membership(a + (b - a) / 3.0, &[]);
            let v2 = t.membership(a + 2.0 * (b - a) / 3.0, &[]);
            let clip = |v: f64| v.clamp(0.0, t.height);
            lines.push((clip(2.0 * v1 - v2), clip(2.0 * v2 - v1)));
        }
    }
    let intervals = knots.len() - 1;
    let nonzero = |j: usize, t: usize| {
        let (l, r) = lines[j * terms.len() + t];
        l > 0.0 || r > 0.0
    };
    let spans: Vec<(u32, u32)> = (0..terms.len())
        .map(|t| {
            let j0 = (0..intervals).find(|&j| nonzero(j, t)).unwrap_or(0);
            let j1 = (0..intervals)
                .rev()
                .find(|&j| nonzero(j, t))
                .map_or(j0, |j| j + 1);
            (j0 as u32, j1 as u32)
        })
        .collect();
    let shared: Vec<bool> = (0..intervals)
        .map(|j| (0..terms.len()).filter(|&t| nonzero(j, t)).count() > 1)
        .collect();
    let shared_list = (0..intervals as u32)
        .filter(|&j| shared[j as usize])
        .collect();
    let runs: Vec<f64> = lines
        .iter()
        .enumerate()
        .map(|(k, &(l, r))| {
            let j = k / terms.len();
            crate::defuzz::run_per_rise(knots[j], knots[j + 1], l, r)
        })
        .collect();
    let (lone, lone_spans) = lone_pieces(&knots, &lines, &runs, &spans, &shared);
    Pieces {
        knots,
        lines,
        runs,
        spans,
        shared,
        shared_list,
        lone,
        lone_spans,
    }
}

/// [`Pieces::lone`] and [`Pieces::lone_spans`]: each term's unshared
/// intervals of its span, in order.
fn lone_pieces(
    knots: &[f64],
    lines: &[(f64, f64)],
    runs: &[f64],
    spans: &[(u32, u32)],
    shared: &[bool],
) -> (Vec<LonePiece>, Vec<(u32, u32)>) {
    let terms = spans.len();
    let (mut lone, mut lone_spans) = (Vec::new(), Vec::with_capacity(terms));
    for (t, &(j0, j1)) in spans.iter().enumerate() {
        let start = lone.len() as u32;
        for j in (j0 as usize..j1 as usize).filter(|&j| !shared[j]) {
            lone.push(LonePiece {
                xa: knots[j],
                xb: knots[j + 1],
                line: lines[j * terms + t],
                run: runs[j * terms + t],
            });
        }
        lone_spans.push((start, lone.len() as u32));
    }
    (lone, lone_spans)
}

/// Most break points one interval can need: a clip crossing per active term
/// and up to four crossings per pair of activated terms.
fn max_breaks(p: &Pieces, terms: usize) -> usize {
    let active = p
        .lines
        .chunks(terms.max(1))
        .map(|c| c.iter().filter(|(l, r)| *l > 0.0 || *r > 0.0).count())
        .max()
        .unwrap_or(0);
    active + 2 * active * active.saturating_sub(1)
}
