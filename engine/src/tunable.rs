//! The numbers of a rule file that a tuner may move: the shape parameters
//! of chosen terms, each mapped to a bounded coordinate in `[0, 1]` so one
//! step size suits every variable whatever its unit, and mapped back to a
//! valid shape (breakpoints ordered, inside the variable's range) for any
//! coordinates an optimiser proposes. The rules are never touched.
//!
//! What stays fixed, and why:
//! - A breakpoint on its variable's range end, or infinite: it makes the term
//!   a shoulder, and moving it would open a hole at the end of the range.
//! - A breakpoint equal to another of the same term (`trapezoid(0, 2, 2, 5)`):
//!   they move as one, so a crisp edge or a flat top stays what the expert
//!   wrote.
//! - `discrete`, `function` and `linear` terms: their numbers are tables and
//!   formulas, not breakpoints.
//!
//! The edited file is the source text with only the tuned numbers replaced
//! (by their spans), so comments and layout stay; numbers are rounded to a
//! ten-thousandth of the variable's range, which is finer than any sensor
//! resolves and keeps the diff readable.

use flexnav_grammar::ast::{File, ShapeArg, TermDecl, VarKind, Variable};
use flexnav_grammar::Span;
use std::fmt;

/// A term picked for tuning, as `VAR.TERM`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct TermRef {
    /// The variable's name.
    pub var: String,
    /// The term's name.
    pub term: String,
}

impl TermRef {
    /// Reads `VAR.TERM`.
    pub fn parse(text: &str) -> Option<TermRef> {
        let (var, term) = text.split_once('.')?;
        let ok = |s: &str| !s.is_empty() && !s.contains('.');
        (ok(var) && ok(term)).then(|| TermRef {
            var: var.to_string(),
            term: term.to_string(),
        })
    }
}

impl fmt::Display for TermRef {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}.{}", self.var, self.term)
    }
}

/// Why terms cannot be tuned.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TunableError {
    /// `--terms` names a variable or term the file does not have.
    #[error("no term `{0}` in the rule file")]
    UnknownTerm(TermRef),
    /// The term's shape has no breakpoints to move.
    #[error("term `{term}` is `{shape}`: only breakpoint shapes can be tuned")]
    NotTunable {
        /// The term.
        term: TermRef,
        /// Its shape's name.
        shape: String,
    },
    /// `--terms` names a term twice.
    #[error("`{0}` is named twice")]
    Duplicate(TermRef),
    /// Every chosen parameter is fixed (range ends, infinities).
    #[error("the chosen terms have no free parameter (breakpoints on a range end stay fixed)")]
    NothingFree,
}

/// How a parameter's coordinate maps to its value.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Role {
    /// A point on the variable's axis: `min + u * width`.
    Position,
    /// A positive width or standard deviation: `u * width`, `u >= 1e-3`.
    Scale,
    /// A slope: the written value times `10^(2u - 1)`, a factor of 0.1 to 10,
    /// its sign kept.
    Slope,
}

/// One free coordinate of the search.
#[derive(Debug, Clone)]
struct Free {
    role: Role,
    /// The variable's range.
    min: f64,
    width: f64,
    /// The value as written.
    written: f64,
    /// Coordinate bounds: `[0, 1]`, widened to hold the written value.
    lo: f64,
    hi: f64,
    /// Every number in the text this coordinate writes.
    spans: Vec<Span>,
}

/// A term's parameters: a free coordinate index or a fixed value each.
#[derive(Debug, Clone)]
struct TunedTerm {
    term: TermRef,
    shape: String,
    params: Vec<Param>,
    /// Parameter indices that must stay in ascending (or, for a falling
    /// ramp, descending) order.
    ordered: &'static [usize],
    descending: bool,
}

#[derive(Debug, Clone, Copy)]
enum Param {
    Free(usize),
    Fixed(f64),
}

/// The tunable parameters of a file's chosen terms.
#[derive(Debug, Clone)]
pub struct Tunable {
    free: Vec<Free>,
    terms: Vec<TunedTerm>,
    /// The terms passed over when every input term was asked for, with why.
    skipped: Vec<TunableError>,
}

/// A candidate decoded: the new values of the free coordinates, and how far
/// the proposal lay outside the bounds (a penalty for the optimiser, so it
/// does not wander along a clamped, flat stretch).
#[derive(Debug, Clone)]
pub struct Decoded {
    /// One value per free coordinate, in the variable's unit.
    pub values: Vec<f64>,
    /// Sum of squared coordinate distances outside the bounds.
    pub out_of_bounds: f64,
}

impl Tunable {
    /// The parameters of `terms` in `file`, or of every input term when
    /// `terms` is empty (then terms without breakpoints are skipped, and
    /// listed by [`Tunable::skipped`]).
    pub fn new(file: &File, terms: &[TermRef]) -> Result<Tunable, TunableError> {
        let mut t = Tunable {
            free: Vec::new(),
            terms: Vec::new(),
            skipped: Vec::new(),
        };
        if terms.is_empty() {
            for v in file.variables().filter(|v| v.kind == VarKind::Input) {
                for term in &v.terms {
                    match t.add(v, term) {
                        Ok(()) => {}
                        Err(e @ TunableError::NotTunable { .. }) => t.skipped.push(e),
                        Err(e) => return Err(e),
                    }
                }
            }
        } else {
            for (k, r) in terms.iter().enumerate() {
                if terms[..k].contains(r) {
                    return Err(TunableError::Duplicate(r.clone()));
                }
                let (v, term) =
                    find(file, r).ok_or_else(|| TunableError::UnknownTerm(r.clone()))?;
                t.add(v, term)?;
            }
        }
        if t.free.is_empty() {
            return Err(TunableError::NothingFree);
        }
        Ok(t)
    }

    /// Number of free coordinates.
    pub fn dimension(&self) -> usize {
        self.free.len()
    }

    /// The terms passed over, with why.
    pub fn skipped(&self) -> &[TunableError] {
        &self.skipped
    }

    /// The tuned terms, as `VAR.TERM`.
    pub fn terms(&self) -> impl Iterator<Item = &TermRef> {
        self.terms.iter().map(|t| &t.term)
    }

    /// The values of the free coordinates as written (unrounded): what a
    /// search that found nothing better leaves in place.
    pub fn written(&self) -> Vec<f64> {
        self.free.iter().map(|f| f.written).collect()
    }

    /// The coordinates of the file as written.
    pub fn initial(&self) -> Vec<f64> {
        self.free.iter().map(|f| f.coordinate(f.written)).collect()
    }

    /// Values for proposed coordinates: clamped into the bounds, rounded
    /// as they will be written, then each term's breakpoints put in order.
    pub fn decode(&self, u: &[f64]) -> Decoded {
        debug_assert_eq!(u.len(), self.free.len());
        let mut out_of_bounds = 0.0;
        let mut values: Vec<f64> = self
            .free
            .iter()
            .zip(u)
            .map(|(f, &u)| {
                let clamped = if u.is_nan() {
                    f.lo
                } else {
                    u.clamp(f.lo, f.hi)
                };
                out_of_bounds += (u - clamped).powi(2);
                round_to_step(f.value(clamped), f.width)
            })
            .collect();
        for t in &self.terms {
            t.order(&self.free, &mut values);
        }
        if !out_of_bounds.is_finite() {
            out_of_bounds = f64::MAX;
        }
        Decoded {
            values,
            out_of_bounds,
        }
    }

    /// The file with the values put in (the tree a candidate is checked and
    /// compiled from).
    pub fn apply(&self, file: &File, values: &[f64]) -> File {
        let mut edited = file.clone();
        let by_span = self.by_span(values);
        for item in &mut edited.items {
            let flexnav_grammar::ast::Item::Variable(v) = item else {
                continue;
            };
            for term in &mut v.terms {
                for arg in &mut term.args {
                    if let ShapeArg::Number(n) = arg {
                        if let Some(&(_, x)) = by_span.iter().find(|(s, _)| same_span(*s, n.span)) {
                            n.value = x;
                        }
                    }
                }
            }
        }
        edited
    }

    /// `source` with every tuned number that moved replaced, and nothing
    /// else changed (a value equal to the written one keeps its text).
    pub fn splice(&self, source: &str, values: &[f64]) -> String {
        let written = self.written();
        let moved: Vec<f64> = values
            .iter()
            .zip(&written)
            .map(|(&v, &w)| if v == w { f64::NAN } else { v })
            .collect();
        let mut edits: Vec<(Span, f64)> = self
            .by_span(&moved)
            .into_iter()
            .filter(|(_, x)| !x.is_nan())
            .collect();
        edits.sort_by_key(|(s, _)| s.start);
        let mut out = String::with_capacity(source.len());
        let mut at = 0;
        for (span, x) in edits {
            out.push_str(&source[at..span.start]);
            let step_of = self
                .free
                .iter()
                .find(|f| f.spans.iter().any(|s| same_span(*s, span)));
            out.push_str(&write_number(x, step_of.map_or(1.0, |f| f.width)));
            at = span.end;
        }
        out.push_str(&source[at..]);
        out
    }

    /// Each free coordinate's name (`VAR.TERM.PARAM`) and value, for a report.
    pub fn describe(&self, values: &[f64]) -> Vec<(String, f64, f64)> {
        let mut rows = Vec::new();
        for t in &self.terms {
            let names = crate::shape::find_spec(&t.shape).map_or(&[][..], |s| s.params);
            for (k, p) in t.params.iter().enumerate() {
                if let Param::Free(i) = p {
                    let name = names.get(k).copied().unwrap_or("value");
                    rows.push((
                        format!("{}.{name}", t.term),
                        self.free[*i].written,
                        values[*i],
                    ));
                }
            }
        }
        rows
    }

    fn by_span(&self, values: &[f64]) -> Vec<(Span, f64)> {
        self.free
            .iter()
            .zip(values)
            .flat_map(|(f, &x)| f.spans.iter().map(move |s| (*s, x)))
            .collect()
    }

    fn add(&mut self, v: &Variable, term: &TermDecl) -> Result<(), TunableError> {
        let r = TermRef {
            var: v.name.name.clone(),
            term: term.name.name.clone(),
        };
        let shape = term.shape.name.as_str();
        let not_tunable = || TunableError::NotTunable {
            term: r.clone(),
            shape: shape.to_string(),
        };
        let (roles, ordered, descending) = roles(shape, &term.args).ok_or_else(not_tunable)?;
        let numbers: Vec<_> = term
            .args
            .iter()
            .filter_map(|a| match a {
                ShapeArg::Number(n) => Some(n),
                ShapeArg::Point(..) => None,
            })
            .collect();
        if numbers.len() != roles.len() || self.terms.iter().any(|t| t.term == r) {
            return Err(not_tunable());
        }
        let (min, max) = (v.min.value, v.max.value);
        let width = max - min;
        if !(width.is_finite() && width > 0.0) {
            return Err(not_tunable());
        }
        let mut params: Vec<Param> = Vec::with_capacity(numbers.len());
        for (k, (n, role)) in numbers.iter().zip(roles).enumerate() {
            let x = n.value;
            let pinned = !x.is_finite()
                || (*role == Role::Position && (x == min || x == max))
                || (*role != Role::Position && x == 0.0);
            if pinned {
                params.push(Param::Fixed(x));
                continue;
            }
            // Tie to an equal position of this term written earlier.
            let tie = (0..k).find_map(|j| match params[j] {
                Param::Free(i) if roles[j] == *role && self.free[i].written == x => Some(i),
                _ => None,
            });
            if let Some(i) = tie {
                self.free[i].spans.push(n.span);
                params.push(Param::Free(i));
                continue;
            }
            let mut f = Free {
                role: *role,
                min,
                width,
                written: x,
                lo: 0.0,
                hi: 1.0,
                spans: vec![n.span],
            };
            let u0 = f.coordinate(x);
            f.lo = f.lo.min(u0);
            f.hi = f.hi.max(u0);
            if f.role == Role::Scale {
                f.lo = f.lo.min(1e-3);
            }
            params.push(Param::Free(self.free.len()));
            self.free.push(f);
        }
        self.terms.push(TunedTerm {
            term: r,
            shape: shape.to_string(),
            params,
            ordered,
            descending,
        });
        Ok(())
    }
}

impl Free {
    fn coordinate(&self, x: f64) -> f64 {
        match self.role {
            Role::Position => (x - self.min) / self.width,
            Role::Scale => x.abs() / self.width,
            Role::Slope => 0.5,
        }
    }

    fn value(&self, u: f64) -> f64 {
        match self.role {
            Role::Position => self.min + u * self.width,
            Role::Scale => self.written.signum() * u.max(1e-3) * self.width,
            Role::Slope => self.written * 10f64.powf(2.0 * u - 1.0),
        }
    }
}

impl TunedTerm {
    /// Puts the ordered breakpoints' values in order among themselves (the
    /// coordinates keep their slots, the values are handed out sorted) and
    /// keeps the shape from collapsing to a point, so any proposal is a
    /// valid shape: no penalty surface for the optimiser to learn.
    fn order(&self, free: &[Free], values: &mut [f64]) {
        // Free slots in parameter order, a tied coordinate once.
        let mut slots: Vec<usize> = Vec::new();
        for &k in self.ordered {
            if let Param::Free(i) = self.params[k] {
                if !slots.contains(&i) {
                    slots.push(i);
                }
            }
        }
        let Some(&first) = slots.first() else {
            return;
        };
        let mut sorted: Vec<f64> = slots.iter().map(|&i| values[i]).collect();
        sorted.sort_by(f64::total_cmp);
        // Ascending view: the slots as they run along the axis.
        let mut ascending = slots.clone();
        if self.descending {
            ascending.reverse();
        }
        for (&i, &x) in ascending.iter().zip(&sorted) {
            values[i] = x;
        }
        self.between_anchors(values);
        self.keep_apart(&free[first], &ascending, values);
    }

    /// A fixed breakpoint (a range end) may stand between free ones, as in
    /// `triangle(-2, -1, 0)` on `[-1, 1]` whose peak is pinned: each free
    /// value is clamped between the fixed values before and after it along
    /// the axis. Sorted values clamped by bounds that only grow stay sorted.
    fn between_anchors(&self, values: &mut [f64]) {
        let mut along: Vec<Param> = self.ordered.iter().map(|&k| self.params[k]).collect();
        if self.descending {
            along.reverse();
        }
        let fixed_at = |j: usize| match along[j] {
            Param::Fixed(x) => Some(x),
            Param::Free(_) => None,
        };
        for j in 0..along.len() {
            let Param::Free(i) = along[j] else { continue };
            let lo = (0..j)
                .filter_map(fixed_at)
                .fold(f64::NEG_INFINITY, f64::max);
            let hi = (j + 1..along.len())
                .filter_map(fixed_at)
                .fold(f64::INFINITY, f64::min);
            if lo <= hi {
                values[i] = values[i].clamp(lo, hi);
            }
        }
    }

    /// A shape whose breakpoints all coincide is a point (refused by the
    /// checker): the outermost free one steps one written unit away,
    /// inward from the range end.
    fn keep_apart(&self, f: &Free, ascending: &[usize], values: &mut [f64]) {
        let group = |values: &[f64]| -> (f64, f64) {
            self.ordered
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &k| {
                    let x = match self.params[k] {
                        Param::Free(i) => values[i],
                        Param::Fixed(x) => x,
                    };
                    (lo.min(x), hi.max(x))
                })
        };
        let (lo, hi) = group(values);
        let gap = step(f.width);
        if hi - lo >= gap {
            return;
        }
        let max = f.min + f.width;
        let (&last, &first) = (ascending.last().expect("non-empty"), &ascending[0]);
        if lo + gap <= max {
            values[last] = round_to_step(lo + gap, f.width);
        } else {
            values[first] = round_to_step(hi - gap, f.width);
        }
    }
}

/// Each numeric parameter's role, the indices that must stay ordered, and
/// whether that order is descending (a falling ramp or an s-shape written
/// end first), for the shapes whose numbers are breakpoints.
fn roles(shape: &str, args: &[ShapeArg]) -> Option<(&'static [Role], &'static [usize], bool)> {
    use Role::{Position as P, Scale as W, Slope as K};
    let first_two_descending = || match args {
        [ShapeArg::Number(a), ShapeArg::Number(b), ..] => a.value > b.value,
        _ => false,
    };
    Some(match shape {
        "triangle" => (&[P, P, P], &[0, 1, 2], false),
        "trapezoid" | "pi" => (&[P, P, P, P], &[0, 1, 2, 3], false),
        "rectangle" | "semi_ellipse" => (&[P, P], &[0, 1], false),
        "ramp" | "s" | "z" | "concave" | "arc" => (&[P, P], &[0, 1], first_two_descending()),
        "gaussian" | "cosine" | "spike" => (&[P, W], &[], false),
        "gaussian_product" => (&[P, W, P, W], &[], false),
        "bell" => (&[P, W, K], &[], false),
        "sigmoid" => (&[P, K], &[], false),
        "sigmoid_difference" | "sigmoid_product" => (&[P, K, K, P], &[0, 3], false),
        "constant" => (&[P], &[], false),
        _ => return None,
    })
}

fn find<'f>(file: &'f File, r: &TermRef) -> Option<(&'f Variable, &'f TermDecl)> {
    file.variables()
        .filter(|v| v.name.name == r.var)
        .find_map(|v| {
            v.terms
                .iter()
                .find(|t| t.name.name == r.term)
                .map(|t| (v, t))
        })
}

/// Spans compare equal whatever they hold (the tree's equality ignores
/// them), so positions are compared here.
fn same_span(a: Span, b: Span) -> bool {
    a.start == b.start && a.end == b.end
}

/// The granularity numbers are written at: a ten-thousandth of the
/// variable's range, rounded down to a power of ten.
fn step(width: f64) -> f64 {
    10f64.powf((width / 1e4).log10().floor())
}

fn round_to_step(x: f64, width: f64) -> f64 {
    let s = step(width);
    let r = (x / s).round() * s;
    // Through the printed text, so the value compiled is the value written.
    write_number(r, width).parse().unwrap_or(r)
}

fn write_number(x: f64, width: f64) -> String {
    let decimals = (-step(width).log10()).max(0.0) as usize;
    let text = format!("{x:.decimals$}");
    let text = if text.contains('.') {
        text.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        text
    };
    if text == "-0" {
        "0".into()
    } else {
        text
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const SRC: &str = "# kept\ninput a [0, 10]\n  LO = triangle(0, 0, 4)   # shoulder\n  MID = trapezoid(2, 5, 5, 8)\n  HI = ramp(9, 6)\n  G = gaussian(5, 1.5)\n\noutput y [0, 1]\n  Z = constant(0)\n  O = constant(1)\n  defuzzify weighted_average\n\nrules\n  if a is LO then y is Z\n  if a is MID or a is HI or a is G then y is O\n";

    /// Breakpoints written outside the range, with a pinned one between
    /// free ones (fuzzylite-style shoulders).
    const PINNED: &str = "input b [-1, 1]\n  NEG = triangle(-2, -1, 0)\n  TOP = trapezoid(0.2, 0.6, 1, 1.4)\n\noutput y [0, 1]\n  O = constant(1)\n  defuzzify weighted_average\n\nrules\n  if b is NEG or b is TOP then y is O\n";

    fn tunable() -> (File, Tunable) {
        let file = flexnav_grammar::parse(SRC).unwrap();
        let t = Tunable::new(&file, &[]).unwrap();
        (file, t)
    }

    #[test]
    fn range_ends_stay_fixed_and_equal_breakpoints_move_as_one() {
        let (_, t) = tunable();
        // LO: only 4; MID: 2, 5 (twice, one coordinate), 8; HI: 9, 6; G: 5, 1.5.
        assert_eq!(t.dimension(), 1 + 3 + 2 + 2);
        let rows = t.describe(&t.initial().iter().map(|_| 0.0).collect::<Vec<_>>());
        assert!(rows.iter().any(|r| r.0 == "a.LO.c"), "{rows:?}");
        assert!(!rows.iter().any(|r| r.0 == "a.LO.a"), "{rows:?}");
    }

    #[test]
    fn the_written_file_decodes_to_itself() {
        let (_, t) = tunable();
        let d = t.decode(&t.initial());
        assert_eq!(d.out_of_bounds, 0.0);
        let written: Vec<f64> = t.free.iter().map(|f| f.written).collect();
        assert_eq!(d.values, written);
    }

    #[test]
    fn any_proposal_is_a_valid_shape_in_range() {
        let (file, t) = tunable();
        for seed in 0..200u32 {
            let u: Vec<f64> = (0..t.dimension())
                .map(|i| f64::from((seed * 7919 + i as u32 * 104_729) % 1000) / 400.0 - 0.5)
                .collect();
            let d = t.decode(&u);
            let edited = t.apply(&file, &d.values);
            let compiled = crate::compile_file(&edited);
            assert!(compiled.is_ok(), "{u:?} -> {:?}", d.values);
            let text = t.splice(SRC, &d.values);
            let reparsed = flexnav_grammar::parse(&text).unwrap();
            assert_eq!(reparsed, edited, "{text}");
        }
    }

    #[test]
    fn a_pinned_breakpoint_between_free_ones_keeps_its_place() {
        let file = flexnav_grammar::parse(PINNED).unwrap();
        let t = Tunable::new(&file, &[]).unwrap();
        for seed in 0..300u32 {
            let u: Vec<f64> = (0..t.dimension())
                .map(|i| f64::from((seed * 7919 + i as u32 * 104_729) % 1000) / 500.0 - 0.5)
                .collect();
            let d = t.decode(&u);
            let compiled = crate::compile_file(&t.apply(&file, &d.values));
            assert!(compiled.is_ok(), "{u:?} -> {:?}: {compiled:?}", d.values);
        }
    }

    #[test]
    fn a_falling_ramp_stays_falling() {
        let (_, t) = tunable();
        let hi: Vec<usize> = t.terms[2]
            .params
            .iter()
            .filter_map(|p| match p {
                Param::Free(i) => Some(*i),
                Param::Fixed(_) => None,
            })
            .collect();
        let mut u = t.initial();
        u[hi[0]] = 0.1;
        u[hi[1]] = 0.9;
        let d = t.decode(&u);
        assert!(d.values[hi[0]] > d.values[hi[1]]);
    }

    #[test]
    fn splicing_keeps_comments_and_layout() {
        let (_, t) = tunable();
        let mut values = t.decode(&t.initial()).values;
        values[0] = 3.25;
        let text = t.splice(SRC, &values);
        assert!(
            text.contains("LO = triangle(0, 0, 3.25)   # shoulder"),
            "{text}"
        );
        assert!(text.starts_with("# kept\n"));
        assert_eq!(text.lines().count(), SRC.lines().count());
    }

    #[test]
    fn the_written_values_leave_the_text_untouched() {
        let src = SRC.replace("triangle(0, 0, 4)", "triangle(0, 0, 4.123456)");
        let file = flexnav_grammar::parse(&src).unwrap();
        let t = Tunable::new(&file, &[]).unwrap();
        assert_eq!(t.splice(&src, &t.written()), src);
    }

    #[test]
    fn proposals_outside_the_bounds_are_penalised() {
        let (_, t) = tunable();
        let mut u = t.initial();
        u[0] = 1.5;
        assert!(t.decode(&u).out_of_bounds > 0.2);
    }

    #[test]
    fn unknown_and_untunable_terms_are_refused() {
        let file = flexnav_grammar::parse(SRC).unwrap();
        let r = |s: &str| TermRef::parse(s).unwrap();
        assert_eq!(
            Tunable::new(&file, &[r("a.NOPE")]).unwrap_err(),
            TunableError::UnknownTerm(r("a.NOPE"))
        );
        assert!(
            Tunable::new(&file, &[r("y.Z")]).is_err(),
            "constant 0 is pinned"
        );
        assert!(
            Tunable::new(&file, &[r("y.O")]).is_err(),
            "constant 1 is pinned"
        );
        assert!(TermRef::parse("nodot").is_none());
        assert_eq!(
            Tunable::new(&file, &[r("a.LO"), r("a.LO")]).unwrap_err(),
            TunableError::Duplicate(r("a.LO"))
        );
    }
}
