//! What moved between a recorded snapshot and a fresh one: slice by slice
//! (the largest move and how many points moved), score by score, and the
//! lint findings that appeared or went.

use super::{Finding, LogScores, Slice, Snapshot};

/// One thing that moved beyond the tolerance.
#[derive(Debug, Clone, PartialEq)]
pub enum Difference {
    /// Points of a slice moved; the largest move is given.
    Surface {
        /// The slice, e.g. `phi_tau over (omega_t, dax)`.
        slice: String,
        /// The output.
        output: String,
        /// Where the largest move is: every input, `(name, value)`.
        at: Vec<(String, f64)>,
        /// The recorded value there.
        old: f64,
        /// The value now.
        new: f64,
        /// How many of the slice's points moved beyond the tolerance.
        moved: usize,
        /// The slice's points.
        points: usize,
    },
    /// A slice that cannot be compared point for point: only one side has
    /// it, or its grid changed (an input's range, the inputs themselves).
    Grid {
        /// The slice.
        slice: String,
        /// Why.
        why: String,
    },
    /// A log's score moved, appeared or went.
    Score {
        /// The log, as recorded.
        log: String,
        /// The score's name.
        score: String,
        /// The recorded value (`None`: new).
        old: Option<f64>,
        /// The value now (`None`: gone).
        new: Option<f64>,
    },
    /// A lint finding appeared (or, with `appeared` false, went).
    Finding {
        /// True when only the new snapshot has it.
        appeared: bool,
        /// The finding (the position is the side that has it).
        finding: Finding,
    },
}

/// Everything in `new` that moved from `old` by more than `old.tolerance`.
/// The two are compared by name (outputs, inputs, logs, scores), not by
/// position, so a reordered file is no change.
pub fn compare(old: &Snapshot, new: &Snapshot) -> Vec<Difference> {
    let tol = old.tolerance;
    let mut out = Vec::new();
    for o in &old.slices {
        match new.slices.iter().find(|n| same_slice(o, n)) {
            Some(n) => out.extend(slice_moved(o, n, tol)),
            None => out.push(Difference::Grid {
                slice: o.label(),
                why: "the ruleset no longer has it (an input or output went)".into(),
            }),
        }
    }
    for n in &new.slices {
        if !old.slices.iter().any(|o| same_slice(o, n)) {
            out.push(Difference::Grid {
                slice: n.label(),
                why: "it is new (an input or output was added)".into(),
            });
        }
    }
    scores(&old.logs, &new.logs, tol, &mut out);
    findings(&old.findings, &new.findings, &mut out);
    out
}

fn same_slice(a: &Slice, b: &Slice) -> bool {
    a.output == b.output && a.x == b.x && a.y == b.y
}

/// The distance between two values: NaN on both sides is equal, on one
/// side infinitely far.
fn distance(a: f64, b: f64) -> f64 {
    match (a.is_nan(), b.is_nan()) {
        (true, true) => 0.0,
        (false, false) if a == b => 0.0,
        (false, false) => (b - a).abs(),
        _ => f64::INFINITY,
    }
}

fn slice_moved(o: &Slice, n: &Slice, tol: f64) -> Option<Difference> {
    let axis = |name: &str, a: &[f64], b: &[f64]| -> Option<String> {
        let show = |v: &[f64]| match (v.first(), v.last()) {
            (Some(lo), Some(hi)) => format!("{} points over [{lo}, {hi}]", v.len()),
            _ => "none".into(),
        };
        (a != b).then(|| format!("the {name} axis was {}, is {}", show(a), show(b)))
    };
    let why = axis(&o.x, &o.xs, &n.xs)
        .or_else(|| axis(o.y.as_deref().unwrap_or("y"), &o.ys, &n.ys))
        .or_else(|| {
            (o.fixed != n.fixed).then(|| {
                let show = |f: &[(String, f64)]| {
                    f.iter()
                        .map(|(k, v)| format!("{k}={v}"))
                        .collect::<Vec<_>>()
                        .join(" ")
                };
                format!(
                    "the other inputs were held at `{}`, are at `{}`",
                    show(&o.fixed),
                    show(&n.fixed)
                )
            })
        });
    if let Some(why) = why {
        return Some(Difference::Grid {
            slice: o.label(),
            why,
        });
    }
    let mut moved = 0;
    let mut largest: Option<(usize, f64)> = None;
    for (k, (&a, &b)) in o.values.iter().zip(&n.values).enumerate() {
        let d = distance(a, b);
        if d > tol {
            moved += 1;
            if largest.is_none_or(|(_, m)| d > m) {
                largest = Some((k, d));
            }
        }
    }
    let (k, _) = largest?;
    Some(Difference::Surface {
        slice: o.label(),
        output: o.output.clone(),
        at: o.point(k),
        old: o.values[k],
        new: n.values[k],
        moved,
        points: o.values.len(),
    })
}

fn scores(old: &[LogScores], new: &[LogScores], tol: f64, out: &mut Vec<Difference>) {
    let none = LogScores {
        path: String::new(),
        scores: Vec::new(),
    };
    let paths = old.iter().chain(new).map(|l| &l.path);
    let mut seen: Vec<&String> = Vec::new();
    for path in paths {
        if seen.contains(&path) {
            continue;
        }
        seen.push(path);
        let o = old.iter().find(|l| &l.path == path).unwrap_or(&none);
        let n = new.iter().find(|l| &l.path == path).unwrap_or(&none);
        let get =
            |l: &LogScores, name: &str| l.scores.iter().find(|(k, _)| k == name).map(|(_, v)| *v);
        let mut names: Vec<&String> = Vec::new();
        for (name, _) in o.scores.iter().chain(&n.scores) {
            if names.contains(&name) {
                continue;
            }
            names.push(name);
            let (a, b) = (get(o, name), get(n, name));
            let moved = match (a, b) {
                (Some(a), Some(b)) => distance(a, b) > tol,
                _ => true,
            };
            if moved {
                out.push(Difference::Score {
                    log: path.clone(),
                    score: name.clone(),
                    old: a,
                    new: b,
                });
            }
        }
    }
}

/// Findings matched by text, each at most once (two equal findings are two).
fn findings(old: &[Finding], new: &[Finding], out: &mut Vec<Difference>) {
    let unmatched = |from: &[Finding], to: &[Finding]| -> Vec<Finding> {
        let mut used = vec![false; to.len()];
        from.iter()
            .filter(
                |f| match (0..to.len()).find(|&j| !used[j] && to[j].text == f.text) {
                    Some(j) => {
                        used[j] = true;
                        false
                    }
                    None => true,
                },
            )
            .cloned()
            .collect()
    };
    for f in unmatched(old, new) {
        out.push(Difference::Finding {
            appeared: false,
            finding: f,
        });
    }
    for f in unmatched(new, old) {
        out.push(Difference::Finding {
            appeared: true,
            finding: f,
        });
    }
}
