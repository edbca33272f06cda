//! Names from FLL and FCL that `.fuzz` cannot spell: an engine called
//! `my engine`, a term `a:b`, FCL's numbered rules read as `R-0`, a second
//! term of one variable with an earlier term's name. (A name that is a
//! `.fuzz` keyword needs no renaming: it is written `r#input`.) The
//! importers keep such names as written (so
//! their diagnostics quote the source), and `flexnav import` renames them
//! here before writing `.fuzz`, so that what it writes parses and checks.
//!
//! The renaming is deterministic: every character other than an ASCII
//! letter, digit or `_` becomes `_`, a leading digit gets a `_` before it, an
//! empty name becomes the fallback, and a
//! result that collides with another name of its kind gets `_2`, `_3`, ...

use crate::ast::{Expr, File, Formula, Ident, Item};
use crate::Diagnostic;
use std::collections::{HashMap, HashSet};

/// Whether the `#` at `bytes[i]` is the marker of a raw identifier
/// (`r#input`) rather than the start of a comment: it follows an `r` that
/// begins a word and comes before a letter or `_`, as the grammar's `ident`
/// rule reads it. Scanners that skip comments without the parser (the
/// nesting check, the formatter's comment finder) ask this first.
pub(crate) fn is_raw_marker(bytes: &[u8], i: usize) -> bool {
    let ident_char = |b: u8| b.is_ascii_alphanumeric() || b == b'_';
    bytes.get(i) == Some(&b'#')
        && i >= 1
        && bytes[i - 1] == b'r'
        && (i < 2 || !ident_char(bytes[i - 2]))
        && bytes
            .get(i + 1)
            .is_some_and(|&b| b.is_ascii_alphabetic() || b == b'_')
}

/// Whether `name` is a `.fuzz` identifier as written.
pub fn is_identifier(name: &str) -> bool {
    let mut chars = name.chars();
    let first_ok = chars
        .next()
        .is_some_and(|c| c.is_ascii_alphabetic() || c == '_');
    first_ok && name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_')
}

/// The spelling of `name` as an identifier (before making it unique).
fn spelled(name: &str, fallback: &str) -> String {
    let mut out: String = name
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '_' {
                c
            } else {
                '_'
            }
        })
        .collect();
    if out.is_empty() {
        out = fallback.to_string();
    }
    if out.starts_with(|c: char| c.is_ascii_digit()) {
        out.insert(0, '_');
    }
    out
}

/// One namespace (variables, one variable's terms, rule labels, blocks).
#[derive(Default)]
struct Scope {
    taken: HashSet<String>,
    renamed: HashMap<String, String>,
}

impl Scope {
    fn new<'a>(names: impl Iterator<Item = &'a str>) -> Self {
        Scope {
            taken: names
                .filter(|n| is_identifier(n))
                .map(str::to_string)
                .collect(),
            renamed: HashMap::new(),
        }
    }

    /// Renames `ident` in place if it needs it, with a warning saying so.
    fn fix(&mut self, ident: &mut Ident, what: &str, fallback: &str, out: &mut Vec<Diagnostic>) {
        self.fix_of(ident, what, None, fallback, out);
    }

    /// [`Scope::fix`] for a name that belongs to `owner` (a term of a variable).
    fn fix_of(
        &mut self,
        ident: &mut Ident,
        what: &str,
        owner: Option<&str>,
        fallback: &str,
        out: &mut Vec<Diagnostic>,
    ) {
        if is_identifier(&ident.name) {
            return;
        }
        if let Some(done) = self.renamed.get(&ident.name) {
            ident.name = done.clone();
            return;
        }
        let name = self.unique(&spelled(&ident.name, fallback));
        out.push(Diagnostic::warning(
            ident.span,
            format!(
                "{what} `{}`{} is not a .fuzz name; written as `{name}`",
                ident.name,
                owner.map_or(String::new(), |o| format!(" of `{o}`"))
            ),
        ));
        self.renamed.insert(ident.name.clone(), name.clone());
        ident.name = name;
    }

    /// `base`, or `base_2`, `base_3`, ... whichever is free first; taken.
    fn unique(&mut self, base: &str) -> String {
        let mut name = base.to_string();
        let mut k = 2;
        while self.taken.contains(&name) {
            name = format!("{base}_{k}");
            k += 1;
        }
        self.taken.insert(name.clone());
        name
    }

    /// A declaration shadowed by a later one of the same name: renamed, and
    /// not entered in `renamed`, so references keep meaning the last (the
    /// one fuzzylite 8's rules resolve to).
    fn fix_duplicate(&mut self, ident: &mut Ident, owner: &str, out: &mut Vec<Diagnostic>) {
        let name = self.unique(&spelled(&ident.name, "term"));
        out.push(Diagnostic::warning(
            ident.span,
            format!(
                "term `{}` of `{owner}` is declared again later, and rules read the last, as in fuzzylite 8; this one is written as `{name}`",
                ident.name
            ),
        ));
        ident.name = name;
    }

    fn apply(&self, ident: &mut Ident) {
        if let Some(n) = self.renamed.get(&ident.name) {
            ident.name = n.clone();
        }
    }
}

/// Makes every name in an imported file a `.fuzz` identifier and every
/// description a `.fuzz` string, renaming references along; returns one
/// warning per renamed name. `system` names an unnamed engine (the file stem).
pub fn sanitize_names(file: &mut File, system: &str) -> Vec<Diagnostic> {
    let mut warnings = Vec::new();
    if let Some(s) = &mut file.system {
        Scope::default().fix(
            &mut s.name,
            "engine name",
            &spelled(system, "engine"),
            &mut warnings,
        );
        s.description = s.description.take().map(|d| string(&d));
    }
    let (vars, terms) = declarations(file, &mut warnings);
    let mut labels = Scope::new(
        file.blocks()
            .flat_map(|b| b.rules.iter())
            .filter_map(|r| r.label.as_ref().map(|l| l.name.as_str())),
    );
    let mut blocks = Scope::new(
        file.blocks()
            .filter_map(|b| b.name.as_ref().map(|n| n.name.as_str())),
    );
    for item in &mut file.items {
        match item {
            Item::Variable(v) => {
                for t in &mut v.terms {
                    if let Some(f) = &mut t.formula {
                        formula_names(f, &vars);
                    }
                }
            }
            Item::Rules(b) => {
                if let Some(n) = &mut b.name {
                    blocks.fix(n, "rule block", "block", &mut warnings);
                }
                for r in &mut b.rules {
                    if let Some(l) = &mut r.label {
                        labels.fix(l, "rule label", "rule", &mut warnings);
                    }
                    references(&mut r.antecedent, &vars, &terms);
                    for c in &mut r.conclusions {
                        let var = c.var.name.clone();
                        vars.apply(&mut c.var);
                        if let Some(t) = terms.get(&var) {
                            t.apply(&mut c.term);
                        }
                    }
                }
            }
        }
    }
    warnings
}

/// Renames declared variables and terms; returns the variable scope and each
/// variable's term scope, keyed by the variable's name as imported.
fn declarations(
    file: &mut File,
    warnings: &mut Vec<Diagnostic>,
) -> (Scope, HashMap<String, Scope>) {
    let mut vars = Scope::new(file.variables().map(|v| v.name.name.as_str()));
    let mut terms = HashMap::new();
    for item in &mut file.items {
        let Item::Variable(v) = item else { continue };
        let imported = v.name.name.clone();
        vars.fix(&mut v.name, "variable", "variable", warnings);
        v.description = v.description.take().map(|d| string(&d));
        let mut scope = Scope::new(v.terms.iter().map(|t| t.name.name.as_str()));
        let names: Vec<String> = v.terms.iter().map(|t| t.name.name.clone()).collect();
        for (i, t) in v.terms.iter_mut().enumerate() {
            let shadowed = names[i + 1..].contains(&t.name.name);
            if shadowed {
                scope.fix_duplicate(&mut t.name, &v.name.name, warnings);
            } else {
                scope.fix_of(&mut t.name, "term", Some(&v.name.name), "term", warnings);
            }
        }
        terms.entry(imported).or_insert(scope);
    }
    (vars, terms)
}

/// A description as a `.fuzz` string, which has no quote or line break.
fn string(text: &str) -> String {
    text.replace('"', "'").replace(['\n', '\r'], " ")
}

fn references(expr: &mut Expr, vars: &Scope, terms: &HashMap<String, Scope>) {
    let mut stack = vec![expr];
    while let Some(e) = stack.pop() {
        match e {
            Expr::And(ops) | Expr::Or(ops) => stack.extend(ops.iter_mut()),
            Expr::Prop(p) => {
                let var = p.var.name.clone();
                vars.apply(&mut p.var);
                if let (Some(t), Some(scope)) = (&mut p.term, terms.get(&var)) {
                    scope.apply(t);
                }
            }
        }
    }
}

fn formula_names(f: &mut Formula, vars: &Scope) {
    let mut stack = vec![f];
    while let Some(f) = stack.pop() {
        match f {
            Formula::Number(..) => {}
            Formula::Var(v) => vars.apply(v),
            Formula::Neg(a, _) => stack.push(a),
            Formula::Binary(_, a, b, _) => {
                stack.push(a);
                stack.push(b);
            }
            Formula::Call(_, args, _) => stack.extend(args.iter_mut()),
            Formula::Chain(first, rest, _) => {
                stack.push(first);
                stack.extend(rest.iter_mut().map(|(_, operand)| operand));
            }
        }
    }
}
