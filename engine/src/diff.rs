//! What changed between two versions of a ruleset: the items an expert
//! edited (by name, not by line: variables, terms, properties, blocks and
//! rules), and how far each output moved over a grid of the input space.
//! `flexnav diff` renders both; a CI job guards a rule change by its exit
//! status.

use crate::table::{InputId, Port};
use crate::{BatchScratch, Table};
use flexnav_grammar::ast::{File, RuleBlock, VarKind, Variable};
use flexnav_grammar::line;

/// One edited item.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Change {
    /// In the new file only.
    Added {
        /// What, e.g. `input omega_t term FAST` or `rule R4 in block imu`.
        what: String,
        /// Its text in the new file.
        new: String,
    },
    /// In the old file only.
    Removed {
        /// What.
        what: String,
        /// Its text in the old file.
        old: String,
    },
    /// In both, written differently.
    Changed {
        /// What.
        what: String,
        /// Its old text.
        old: String,
        /// Its new text.
        new: String,
    },
}

/// The edited items, variables first (in the new file's order, then removed
/// ones), then rule blocks. Layout and comments are not changes.
pub fn changes(old: &File, new: &File) -> Vec<Change> {
    let mut out = Vec::new();
    let name = |s: &Option<flexnav_grammar::ast::System>| s.as_ref().map(|s| s.name.name.clone());
    if name(&old.system) != name(&new.system) {
        let show = |n: Option<String>| n.unwrap_or_else(|| "(none)".into());
        out.push(Change::Changed {
            what: "system name".into(),
            old: show(name(&old.system)),
            new: show(name(&new.system)),
        });
    }
    let old_vars: Vec<&Variable> = old.variables().collect();
    let new_vars: Vec<&Variable> = new.variables().collect();
    let var_key = |v: &&Variable| (v.kind, v.name.name.clone());
    for p in pair(&old_vars, &new_vars, var_key) {
        let what = |v: &Variable| format!("{} {}", kind(v.kind), v.name.name);
        match p {
            Pairing::Both(o, n) => variable_changes(what(n), o, n, &mut out),
            Pairing::Added(n) => out.push(Change::Added {
                what: what(n),
                new: line::variable(n),
            }),
            Pairing::Removed(o) => out.push(Change::Removed {
                what: what(o),
                old: line::variable(o),
            }),
        }
    }
    let keyed = |f: &File| -> Vec<(String, RuleBlock)> {
        f.blocks()
            .enumerate()
            .map(|(i, b)| {
                let key = b
                    .name
                    .as_ref()
                    .map_or(format!("#{}", i + 1), |n| n.name.clone());
                (key, b.clone())
            })
            .collect()
    };
    let (old_blocks, new_blocks) = (keyed(old), keyed(new));
    for p in pair(&old_blocks, &new_blocks, |(k, _)| k.clone()) {
        match p {
            Pairing::Both((_, o), (k, n)) => block_changes(format!("block {k}"), o, n, &mut out),
            Pairing::Added((k, n)) => out.push(Change::Added {
                what: format!("block {k}"),
                new: line::block(n),
            }),
            Pairing::Removed((k, o)) => out.push(Change::Removed {
                what: format!("block {k}"),
                old: line::block(o),
            }),
        }
    }
    out
}

fn kind(k: VarKind) -> &'static str {
    match k {
        VarKind::Input => "input",
        VarKind::Output => "output",
    }
}

/// An item of the new list with its old twin, or one only one list has.
enum Pairing<'a, T> {
    Both(&'a T, &'a T),
    Added(&'a T),
    Removed(&'a T),
}

/// Matches two lists by key: the new list's order first, then what only the
/// old one has.
fn pair<'a, T, K: PartialEq>(
    old: &'a [T],
    new: &'a [T],
    key: impl Fn(&T) -> K,
) -> Vec<Pairing<'a, T>> {
    let mut out: Vec<Pairing<'a, T>> = new
        .iter()
        .map(|n| match old.iter().find(|o| key(o) == key(n)) {
            Some(o) => Pairing::Both(o, n),
            None => Pairing::Added(n),
        })
        .collect();
    out.extend(
        old.iter()
            .filter(|o| !new.iter().any(|n| key(n) == key(o)))
            .map(Pairing::Removed),
    );
    out
}

/// Pairs two lists of items by `key` and records what was added, removed or
/// rewritten, naming each `what(item)` and showing it as `text(item)`.
fn item_changes<T, K: PartialEq>(
    (old, new): (&[T], &[T]),
    key: impl Fn(&T) -> K,
    what: impl Fn(&T) -> String,
    text: impl Fn(&T) -> String,
    out: &mut Vec<Change>,
) {
    for p in pair(old, new, key) {
        match p {
            Pairing::Both(o, n) => changed(out, what(n), text(o), text(n)),
            Pairing::Added(n) => out.push(Change::Added {
                what: what(n),
                new: text(n),
            }),
            Pairing::Removed(o) => out.push(Change::Removed {
                what: what(o),
                old: text(o),
            }),
        }
    }
}

fn changed(out: &mut Vec<Change>, what: String, old: String, new: String) {
    if old != new {
        out.push(Change::Changed { what, old, new });
    }
}

fn variable_changes(what: String, o: &Variable, n: &Variable, out: &mut Vec<Change>) {
    changed(out, what.clone(), line::variable(o), line::variable(n));
    item_changes(
        (&o.terms, &n.terms),
        |t| t.name.name.clone(),
        |t| format!("{what} term {}", t.name.name),
        line::term,
        out,
    );
    let props = |v: &Variable| -> Vec<String> { v.properties.iter().map(line::property).collect() };
    changed(
        out,
        format!("{what} settings"),
        props(o).join("; "),
        props(n).join("; "),
    );
}

fn block_changes(what: String, o: &RuleBlock, n: &RuleBlock, out: &mut Vec<Change>) {
    changed(
        out,
        format!("{what} settings"),
        line::block(o),
        line::block(n),
    );
    // A labelled rule is matched by its label; an unlabelled one by its
    // text, so editing it reads as one rule removed and one added.
    item_changes(
        (&o.rules, &n.rules),
        |r| {
            r.label
                .as_ref()
                .map_or_else(|| line::rule(r), |l| format!("{}:", l.name))
        },
        |r| match &r.label {
            Some(l) => format!("rule {} in {what}", l.name),
            None => format!("a rule in {what}"),
        },
        line::rule,
        out,
    );
}

/// How far one output moved over the grid.
#[derive(Debug, Clone, PartialEq)]
pub struct OutputDiff {
    /// The output's name.
    pub output: String,
    /// Largest |new − old| (NaN on one side only counts as infinite).
    pub max_abs: f64,
    /// Root mean square of the difference over the grid (finite pairs).
    pub rms: f64,
    /// The input point of the largest difference, `(name, value)`.
    pub at: Vec<(String, f64)>,
    /// Old and new value there.
    pub values: (f64, f64),
}

/// Why two tables cannot be compared point for point.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum SurfaceDiffError {
    /// The two read different inputs: no common grid.
    #[error("the inputs differ (old: {old}; new: {new}), so the surfaces are not compared")]
    Inputs {
        /// The old table's input names.
        old: String,
        /// The new table's input names.
        new: String,
    },
}

/// The largest number of grid points, whatever the input count: `steps`
/// per axis shrinks until the grid fits (a second or so of evaluation).
pub const DIFF_MAX_POINTS: usize = 1 << 20;

/// The most points a grid asked for by hand (`--steps`, a snapshot's
/// `steps`) may have: some 17 million evaluations, seconds in batches. A
/// finer grid is refused, not run for hours or until its buffers cannot be
/// allocated.
pub const GRID_MAX_POINTS: usize = 1 << 24;

/// `steps` points on each of `axes` axes, if the grid is within
/// [`GRID_MAX_POINTS`].
pub fn grid_points(steps: usize, axes: usize) -> Option<usize> {
    steps
        .checked_pow(u32::try_from(axes).ok()?)
        .filter(|&p| p <= GRID_MAX_POINTS)
}

/// The densest grid that fits [`DIFF_MAX_POINTS`] for `inputs` inputs, at
/// most 101 points per input (every 1 % of the range): 32 for Table II's
/// four inputs, 101 for two.
pub fn default_steps(inputs: usize) -> usize {
    let mut steps = 101usize;
    while steps > 2
        && steps
            .checked_pow(inputs as u32)
            .is_none_or(|p| p > DIFF_MAX_POINTS)
    {
        steps -= 1;
    }
    steps
}

/// Every output both tables have, evaluated over a grid with `steps` points
/// per input (ends included) spanning the union of the two ranges; the rows
/// run in sequence on one state each, as a log would.
pub fn surfaces(
    old: &Table,
    new: &Table,
    steps: usize,
) -> Result<Vec<OutputDiff>, SurfaceDiffError> {
    let (so, sn) = (old.signature(), new.signature());
    let names = |ports: &[Port]| -> Vec<String> { ports.iter().map(|p| p.name.clone()).collect() };
    let sorted = |ports: &[Port]| {
        let mut v = names(ports);
        v.sort();
        v
    };
    if sorted(&so.inputs) != sorted(&sn.inputs) {
        return Err(SurfaceDiffError::Inputs {
            old: names(&so.inputs).join(", "),
            new: names(&sn.inputs).join(", "),
        });
    }
    let grid = Grid::new(old, new, steps);
    let pairs: Vec<(usize, usize)> = so
        .outputs
        .iter()
        .enumerate()
        .filter_map(|(i, p)| {
            sn.outputs
                .iter()
                .position(|q| q.name == p.name)
                .map(|j| (i, j))
        })
        .collect();
    let mut acc: Vec<Acc> = pairs.iter().map(|_| Acc::default()).collect();
    // Points go through in batches; `eval_batch` keeps the sequence (and so
    // `hold` across points) exactly as one `eval` after another.
    const CHUNK: usize = 256;
    let (mut s_old, mut s_new) = (BatchScratch::new(old), BatchScratch::new(new));
    let (n_old, n_new) = (so.inputs.len(), sn.inputs.len());
    let (mut in_old, mut in_new) = (vec![0.0; CHUNK * n_old], vec![0.0; CHUNK * n_new]);
    let mut out_old = vec![0.0; CHUNK * so.outputs.len()];
    let mut out_new = vec![0.0; CHUNK * sn.outputs.len()];
    for first in (0..grid.points()).step_by(CHUNK) {
        let count = CHUNK.min(grid.points() - first);
        for r in 0..count {
            grid.fill(
                first + r,
                &mut in_old[r * n_old..(r + 1) * n_old],
                &mut in_new[r * n_new..(r + 1) * n_new],
            );
        }
        let (oo, on) = (
            &mut out_old[..count * so.outputs.len()],
            &mut out_new[..count * sn.outputs.len()],
        );
        let ok_old = old
            .eval_batch(&in_old[..count * n_old], oo, &mut s_old)
            .is_ok();
        let ok_new = new
            .eval_batch(&in_new[..count * n_new], on, &mut s_new)
            .is_ok();
        debug_assert!(ok_old && ok_new, "slices sized by the signatures");
        for r in 0..count {
            let (row_old, row_new) = (&oo[r * so.outputs.len()..], &on[r * sn.outputs.len()..]);
            for (a, &(i, j)) in acc.iter_mut().zip(&pairs) {
                a.add(first + r, row_old[i], row_new[j]);
            }
        }
    }
    Ok(acc
        .into_iter()
        .zip(&pairs)
        .map(|(a, &(i, _))| OutputDiff {
            output: so.outputs[i].name.clone(),
            max_abs: a.max_abs,
            rms: (a.sum_sq / a.finite.max(1) as f64).sqrt(),
            at: grid.point(a.argmax, so),
            values: a.values,
        })
        .collect())
}

/// Running statistics of one output's difference.
#[derive(Debug, Default)]
struct Acc {
    max_abs: f64,
    argmax: usize,
    values: (f64, f64),
    sum_sq: f64,
    finite: usize,
}

impl Acc {
    fn add(&mut self, k: usize, a: f64, b: f64) {
        let d = match (a.is_nan(), b.is_nan()) {
            (true, true) => 0.0,
            (false, false) => (b - a).abs(),
            _ => f64::INFINITY,
        };
        if d.is_finite() {
            self.sum_sq += d * d;
            self.finite += 1;
        }
        // The first point stands until a larger difference replaces it.
        if k == 0 || d > self.max_abs {
            self.max_abs = d;
            self.argmax = k;
            self.values = (a, b);
        }
    }
}

/// The grid over the union of both tables' input ranges, in the old
/// table's input order (the new one's may differ).
struct Grid {
    /// Per input of the old table (its order), the united range.
    axes: Vec<(f64, f64)>,
    steps: usize,
    /// Where each of the old table's inputs sits in the new one's slice.
    to_new: Vec<usize>,
}

impl Grid {
    fn new(old: &Table, new: &Table, steps: usize) -> Grid {
        let (so, sn) = (old.signature(), new.signature());
        let n = so.inputs.len();
        let steps = steps.clamp(2, default_steps(n).max(2));
        let to_new: Vec<usize> = so
            .inputs
            .iter()
            .map(|p| sn.input(&p.name).map_or(0, InputId::index))
            .collect();
        let axes = so
            .inputs
            .iter()
            .zip(&to_new)
            .map(|(p, &j)| (p.min.min(sn.inputs[j].min), p.max.max(sn.inputs[j].max)))
            .collect();
        Grid {
            axes,
            steps,
            to_new,
        }
    }

    fn points(&self) -> usize {
        self.steps.saturating_pow(self.axes.len() as u32)
    }

    fn value(&self, axis: usize, k: usize) -> f64 {
        let i = k / self.steps.pow(axis as u32) % self.steps;
        let (lo, hi) = self.axes[axis];
        lo + (hi - lo) * i as f64 / (self.steps - 1) as f64
    }

    fn fill(&self, k: usize, old: &mut [f64], new: &mut [f64]) {
        for axis in 0..self.axes.len() {
            let v = self.value(axis, k);
            old[axis] = v;
            new[self.to_new[axis]] = v;
        }
    }

    fn point(&self, k: usize, old: &crate::Signature) -> Vec<(String, f64)> {
        (0..self.axes.len())
            .map(|axis| (old.inputs[axis].name.clone(), self.value(axis, k)))
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const BASE: &str = "system s\ninput x [0, 10]\n  LOW = ramp(6, 2)\n  HIGH = ramp(2, 6)\n\
                        output y [0, 1]\n  A = triangle(0, 0, 1)\n  B = triangle(0, 1, 1)\n  \
                        defuzzify centroid\nrules (aggregation: max)\n  R1: if x is LOW then y is A\n  \
                        R2: if x is HIGH then y is B\n";

    fn both(old: &str, new: &str) -> (Vec<Change>, Vec<OutputDiff>) {
        let (fo, fno) = (
            flexnav_grammar::parse(old).unwrap(),
            flexnav_grammar::parse(new).unwrap(),
        );
        let to = crate::compile_source(old).unwrap().table;
        let tn = crate::compile_source(new).unwrap().table;
        (changes(&fo, &fno), surfaces(&to, &tn, 101).unwrap())
    }

    #[test]
    fn a_file_against_itself_changes_nothing_and_moves_nothing() {
        let (c, s) = both(BASE, BASE);
        assert!(c.is_empty(), "{c:?}");
        assert_eq!(s.len(), 1);
        assert_eq!(s[0].max_abs, 0.0);
    }

    #[test]
    fn a_moved_breakpoint_is_named_and_its_largest_effect_located() {
        let new = BASE.replace("HIGH = ramp(2, 6)", "HIGH = ramp(3, 6)");
        let (c, s) = both(BASE, &new);
        assert_eq!(
            c,
            vec![Change::Changed {
                what: "input x term HIGH".into(),
                old: "HIGH = ramp(2, 6)".into(),
                new: "HIGH = ramp(3, 6)".into(),
            }]
        );
        // Only where HIGH's rising edge moved (2 < x < 6) can y change.
        let x = s[0].at[0].1;
        assert!(s[0].max_abs > 0.01 && x > 2.0 && x < 6.0, "{s:?}");
        assert!(s[0].rms > 0.0 && s[0].rms < s[0].max_abs);
    }

    #[test]
    fn rules_are_matched_by_label_and_blocks_by_name() {
        let new = BASE
            .replace(
                "R2: if x is HIGH then y is B",
                "R2: if x is very HIGH then y is B",
            )
            .replace("  R1: if x is LOW then y is A\n", "")
            + "  R3: if x is any then y is A with 0.1\n";
        let (c, _) = both(BASE, &new);
        let whats: Vec<&str> = c
            .iter()
            .map(|c| match c {
                Change::Added { what, .. }
                | Change::Removed { what, .. }
                | Change::Changed { what, .. } => what.as_str(),
            })
            .collect();
        assert_eq!(
            whats,
            [
                "rule R2 in block #1",
                "rule R3 in block #1",
                "rule R1 in block #1"
            ]
        );
        assert!(matches!(c[1], Change::Added { .. }) && matches!(c[2], Change::Removed { .. }));
    }

    #[test]
    fn different_inputs_have_no_common_grid() {
        let new = BASE
            .replace("input x [0, 10]", "input z [0, 10]")
            .replace("x is", "z is");
        let to = crate::compile_source(BASE).unwrap().table;
        let tn = crate::compile_source(&new).unwrap().table;
        assert!(matches!(
            surfaces(&to, &tn, 11),
            Err(SurfaceDiffError::Inputs { .. })
        ));
    }
}
