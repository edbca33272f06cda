//! What a picture of a rule base needs and the evaluator does not keep:
//! each term's membership at any point of its range, the input terms each
//! rule reads, and each rule's implied (activated) output set. The CLI's
//! `flexnav plot` draws them (MATLAB's plotmf and rule viewer); like
//! [`crate::Trace`], these allocate and are meant for people, not for the
//! sample loop.

use crate::eval::{EvalError, Scratch};
use crate::model::{Condition, Defuzz, VarRef, WeightedKind};
use crate::ops::apply_hedge;
use crate::shape::ShapeKind;
use crate::table::{InputId, OutputId, RuleId, Table};
use flexnav_grammar::ast::Hedge;

/// One `input is hedges TERM` of a rule's antecedent.
#[derive(Debug, Clone, PartialEq)]
pub struct Premise {
    /// The input read.
    pub input: InputId,
    /// The term's index among the input's terms ([`Table::input_terms`]).
    pub term: usize,
    /// Hedges as written, outermost first (`not very SLOW` is `[Not, Very]`).
    pub hedges: Vec<Hedge>,
}

impl Premise {
    /// The premise's degree at `x` as the rule sees it: the term's
    /// membership with the hedges applied, innermost first (the evaluator's
    /// order), so a `not SLOW` column shows the complement the rule reads.
    pub fn degree(&self, table: &Table, x: f64) -> f64 {
        let m = table.input_membership(self.input, self.term, x);
        self.hedges.iter().rev().fold(m, |d, h| apply_hedge(*h, d))
    }
}

/// Records the input premises of an antecedent, left to right; `any` and
/// conditions on earlier outputs read no input term and are left out.
pub(crate) fn collect_premises(c: &Condition, out: &mut Vec<Premise>) {
    match c {
        Condition::And(ops) | Condition::Or(ops) => {
            ops.iter().for_each(|o| collect_premises(o, out));
        }
        Condition::Prop {
            var: VarRef::Input(i),
            term: Some(t),
            hedges,
        } => out.push(Premise {
            input: InputId(*i as u32),
            term: *t,
            hedges: hedges.clone(),
        }),
        Condition::Prop { .. } => {}
    }
}

/// How a picture can show one output term.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum TermForm {
    /// A membership curve over the output's range
    /// ([`Table::output_membership`]).
    Curve,
    /// A Takagi-Sugeno constant: a single value, drawn as a stem.
    Constant(f64),
    /// A Takagi-Sugeno linear term: its value depends on the inputs, so it
    /// has no curve of its own.
    Linear,
}

/// One conclusion of one rule after an evaluation: what the rule viewer
/// draws in the rule's output column.
#[derive(Debug, Clone, PartialEq)]
pub struct Implied {
    /// The rule.
    pub rule: RuleId,
    /// The output concluded.
    pub output: OutputId,
    /// The term concluded (index into [`Table::output_terms`]).
    pub term: usize,
    /// The rule's degree after its conclusion's hedges: the weight this
    /// conclusion carries.
    pub degree: f64,
    /// Integral outputs: the term cut by the implication at `degree`,
    /// sampled at evenly spaced points over the range (ends included).
    /// Empty for weighted outputs.
    pub set: Vec<(f64, f64)>,
    /// Weighted outputs: the value this conclusion votes for (the constant
    /// or linear term at the inputs; Tsukamoto: the term's inverse at
    /// `degree`). NaN for integral outputs.
    pub value: f64,
}

impl Table {
    /// The term names of an input, in declaration order.
    pub fn input_terms(&self, input: InputId) -> Vec<&str> {
        self.info.input_terms[input.index()]
            .iter()
            .map(|(name, _)| name.as_str())
            .collect()
    }

    /// Term `term` of `input` at `x`. A `function` term that reads other
    /// variables sees them as NaN: a picture of one variable has no values
    /// for the others.
    pub fn input_membership(&self, input: InputId, term: usize, x: f64) -> f64 {
        let values = self.lone_value(input.index(), x);
        self.info.input_terms[input.index()][term]
            .1
            .membership(x, &values)
    }

    /// Term `term` of `output` at `y`, for terms whose [`TermForm`] is a
    /// curve (other variables read as NaN, as in [`Table::input_membership`]).
    pub fn output_membership(&self, output: OutputId, term: usize, y: f64) -> f64 {
        let n_in = self.signature.inputs.len();
        let values = self.lone_value(n_in + output.index(), y);
        self.outputs[output.index()].terms[term].membership(y, &values)
    }

    /// How term `term` of `output` can be drawn.
    pub fn output_term_form(&self, output: OutputId, term: usize) -> TermForm {
        match self.outputs[output.index()].terms[term].kind {
            ShapeKind::Constant { value } => TermForm::Constant(value),
            ShapeKind::Linear { .. } => TermForm::Linear,
            _ => TermForm::Curve,
        }
    }

    /// The input terms rule `rule` reads, left to right as written.
    pub fn rule_premises(&self, rule: RuleId) -> &[Premise] {
        &self.info.rule_premises[rule.0 as usize]
    }

    /// Every rule's conclusions at `inputs`, in rule order; integral sets
    /// sampled at `points` points (at least 2).
    pub fn implied(&self, inputs: &[f64], points: usize) -> Result<Vec<Implied>, EvalError> {
        let mut scratch = Scratch::new(self);
        let mut outputs = vec![0.0; self.signature.outputs.len()];
        self.eval(inputs, &mut outputs, &mut scratch)?;
        let values: Vec<f64> = inputs.iter().chain(&outputs).copied().collect();
        Ok(self
            .conclusions
            .iter()
            .map(|c| {
                let hedges = &self.hedges[c.hedges.start as usize..c.hedges.end as usize];
                let degree = hedges
                    .iter()
                    .fold(scratch.rule_degrees[c.rule as usize], |d, h| {
                        apply_hedge(*h, d)
                    });
                self.implied_one(
                    c.rule,
                    c.output as usize,
                    c.term as usize,
                    degree,
                    points,
                    &values,
                )
            })
            .collect())
    }

    fn implied_one(
        &self,
        rule: u32,
        o: usize,
        term: usize,
        degree: f64,
        points: usize,
        values: &[f64],
    ) -> Implied {
        let plan = &self.outputs[o];
        let shape = &plan.terms[term];
        let (set, value) = match plan.defuzz {
            Defuzz::Integral { .. } => {
                let n = points.max(2);
                let set = (0..n)
                    .map(|i| {
                        let y = plan.min + (plan.max - plan.min) * i as f64 / (n - 1) as f64;
                        (y, plan.implication.apply(degree, shape.membership(y, &[])))
                    })
                    .collect();
                (set, f64::NAN)
            }
            Defuzz::WeightedAverage(k) | Defuzz::WeightedSum(k) => {
                let z = match k {
                    WeightedKind::TakagiSugeno => shape.kind.membership(degree, values),
                    WeightedKind::Tsukamoto => shape.tsukamoto(degree),
                };
                (Vec::new(), z)
            }
        };
        Implied {
            rule: RuleId(rule),
            output: OutputId(o as u32),
            term,
            degree,
            set,
            value,
        }
    }

    /// A value vector with NaN everywhere but `slot`.
    fn lone_value(&self, slot: usize, v: f64) -> Vec<f64> {
        let n = self.signature.inputs.len() + self.signature.outputs.len();
        let mut values = vec![f64::NAN; n];
        values[slot] = v;
        values
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const FAN: &str = "system fan\ninput t [0, 40] degC\n  COLD = ramp(20, 10)\n  HOT = ramp(20, 30)\n\
                       output s [0, 100] %\n  SLOW = triangle(0, 0, 50)\n  FAST = triangle(50, 100, 100)\n  \
                       defuzzify centroid\nrules (and: min, or: max, implication: min, aggregation: max)\n  \
                       R1: if t is not COLD then s is very FAST\n  R2: if t is COLD then s is SLOW\n";

    fn fan() -> Table {
        crate::compile_source(FAN).unwrap().table
    }

    #[test]
    fn input_membership_is_the_term_shape_and_premises_carry_hedges() {
        let table = fan();
        let t = table.signature().input("t").unwrap();
        assert_eq!(table.input_terms(t), ["COLD", "HOT"]);
        assert_eq!(table.input_membership(t, 0, 15.0), 0.5);
        assert_eq!(table.input_membership(t, 1, 25.0), 0.5);
        let p = &table.rule_premises(RuleId(0))[0];
        assert_eq!(
            (p.input, p.term, p.hedges.clone()),
            (t, 0, vec![Hedge::Not])
        );
        // `not COLD` at 12: COLD is 0.8 there, the rule reads 0.2.
        assert!((p.degree(&table, 12.0) - 0.2).abs() < 1e-12);
    }

    #[test]
    fn an_implied_set_is_the_term_cut_at_the_hedged_rule_degree() {
        let table = fan();
        let sig = table.signature();
        let s = sig.output("s").unwrap();
        let implied = table.implied(&[15.0], 101).unwrap();
        assert_eq!(implied.len(), 2);
        let r1 = &implied[0];
        // R1 fires at 1 - 0.5 = 0.5; `very` squares it.
        assert_eq!((r1.output, r1.term), (s, 1));
        assert!((r1.degree - 0.25).abs() < 1e-12);
        let top = r1.set.iter().map(|p| p.1).fold(0.0, f64::max);
        assert!((top - 0.25).abs() < 1e-12);
        for &(y, m) in &r1.set {
            let cut = table.output_membership(s, 1, y).min(r1.degree);
            assert!((m - cut).abs() < 1e-12, "at {y}: {m} vs {cut}");
        }
        assert!(r1.value.is_nan());
        assert_eq!(table.output_term_form(s, 0), TermForm::Curve);
    }

    #[test]
    fn a_weighted_conclusion_votes_for_its_constant() {
        let src = "input x [0, 1]\n  LOW = ramp(1, 0)\noutput y [0, 10]\n  A = constant(7)\n  \
                   defuzzify weighted_average\nrules\n  if x is LOW then y is A\n";
        let table = crate::compile_source(src).unwrap().table;
        let y = table.signature().output("y").unwrap();
        assert_eq!(table.output_term_form(y, 0), TermForm::Constant(7.0));
        let implied = table.implied(&[0.25], 11).unwrap();
        assert_eq!(implied[0].value, 7.0);
        assert!((implied[0].degree - 0.75).abs() < 1e-12);
        assert!(implied[0].set.is_empty());
    }
}
