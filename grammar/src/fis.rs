//! MATLAB's Fuzzy Inference System files (`.fis`) -> the `.fuzz` syntax tree.
//!
//! As with FLL and FCL, the result is an ordinary [`File`] whose spans point
//! into the `.fis` text, so every later diagnostic names the `.fis` line.
//! What `.fuzz` cannot say is an error naming it; what it can say only
//! approximately, or what one of the two tools would not accept, is a
//! warning.
//!
//! A `.fis` file leaves open how it is evaluated, and the two tools that
//! write it read it differently, so the importer takes a [`FisReading`]:
//!
//! | | [`FisReading::Matlab`] (default) | [`FisReading::Fuzzylite`] |
//! |---|---|---|
//! | integral defuzzifiers | 101 points, both range ends included (`endpoint, 101`) | 1000 cells sampled at their midpoints (`midpoint, 1000`) |
//! | no rule fired | the midpoint of the output's range | NaN, or the output's `Default=` |
//! | Sugeno outputs | each rule's output weighted by its strength (`wtaver`) or summed (`wtsum`), no aggregation | the same, but repeated conclusions of one term aggregated by `AggMethod` |
//! | `sum` (`AggMethod`, `OrMethod`) | the plain sum | the probabilistic sum `a + b - ab` |
//! | `som`, `lom` | smallest / largest *magnitude* among the maximising points | smallest / largest maximising point |
//! | `Type` | `mamdani` or `sugeno`, outputs checked against it | ignored; each output is read by its terms |
//! | negative output index | NOT of the output's membership function: refused | `not` on the rule's degree |
//! | fuzzylite's keys (`Default`, `LockPrevious`, `LockRange`) | ignored with a warning | applied |

mod lex;
mod methods;
mod outputs;
mod rules;
mod terms;

use crate::ast::{
    BlockOp, Fallback, File, Ident, Item, Number, OpArg, OpValue, RuleBlock, ShapeArg, System,
    TermDecl, VarKind, Variable,
};
use crate::diagnostic::Diagnostic;
use crate::span::Span;
use lex::{Head, Section, Text};
use methods::{Method, SystemType};
use std::collections::HashMap;

/// How a `.fis` file is evaluated: as MATLAB's `evalfis` does, or as
/// fuzzylite's FIS importer reads it (see the module documentation for
/// every difference).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Hash)]
pub enum FisReading {
    /// MATLAB's `evalfis`.
    #[default]
    Matlab,
    /// fuzzylite's `FisImporter`.
    Fuzzylite,
}

impl FisReading {
    /// The name the command line spells it by.
    pub fn name(self) -> &'static str {
        match self {
            FisReading::Matlab => "matlab",
            FisReading::Fuzzylite => "fuzzylite",
        }
    }
}

/// MATLAB's `evalfis` samples an integral defuzzifier's range at this many points.
pub const MATLAB_POINTS: usize = 101;

/// fuzzylite's resolution when a FIS file names none (it cannot name one).
pub const FUZZYLITE_RESOLUTION: usize = 1000;

/// An imported `.fis` file and the warnings that came with it.
#[derive(Debug, Clone)]
pub struct FisImport {
    /// The syntax tree, spans into the `.fis` text.
    pub file: File,
    /// What was read with a caveat (never errors).
    pub warnings: Vec<Diagnostic>,
}

/// Imports a `.fis` text in the given reading; on failure, every error.
pub fn import_fis(source: &str, reading: FisReading) -> Result<FisImport, Vec<Diagnostic>> {
    let mut cx = Importer {
        reading,
        errors: Vec::new(),
        warnings: Vec::new(),
    };
    let sections = lex::sections(source, &mut cx.errors);
    let file = cx.file(&sections);
    if cx.errors.is_empty() {
        cx.warnings.sort_by_key(|d| d.span.start);
        Ok(FisImport {
            file,
            warnings: cx.warnings,
        })
    } else {
        cx.errors.sort_by_key(|d| d.span.start);
        Err(cx.errors)
    }
}

/// The keys of `[System]`.
const SYSTEM_KEYS: &[&str] = &[
    "Name",
    "Type",
    "Version",
    "NumInputs",
    "NumOutputs",
    "NumRules",
    "AndMethod",
    "OrMethod",
    "ImpMethod",
    "AggMethod",
    "DefuzzMethod",
];

/// A section's `key=value` entries by key.
struct Entries<'a> {
    span: Span,
    map: HashMap<&'a str, (Text<'a>, Text<'a>)>,
    /// `MFk` entries in file order: k, the line, the value.
    mfs: Vec<(usize, Text<'a>, Text<'a>)>,
}

impl<'a> Entries<'a> {
    fn value(&self, key: &str) -> Option<Text<'a>> {
        self.map.get(key).map(|(_, v)| v.unquote())
    }
}

/// fuzzylite's per-output keys, which MATLAB does not have.
#[derive(Default)]
struct Extras {
    default: Option<Number>,
    hold: Option<Span>,
    clamp: Option<Span>,
}

struct Importer {
    reading: FisReading,
    errors: Vec<Diagnostic>,
    warnings: Vec<Diagnostic>,
}

impl Importer {
    fn file(&mut self, sections: &[Section<'_>]) -> File {
        let system = self.system(sections);
        let kind = methods::system_type(
            system.value("Type"),
            system.span,
            self.reading,
            &mut self.errors,
            &mut self.warnings,
        );
        let inputs = self.variables(sections, VarKind::Input);
        let outputs = self.variables(sections, VarKind::Output);
        let inputs: Vec<Variable> = inputs.into_iter().map(|(v, _)| v).collect();
        let (outputs, extras): (Vec<Variable>, Vec<Extras>) = outputs.into_iter().unzip();
        let (rules, rules_span, lines) = self.rules(sections, &inputs, &outputs);
        self.counts(&system, inputs.len(), outputs.len(), lines);
        let method = |cx: &mut Self, key: &str| cx.method(&system, key, kind);
        let and = method(self, "AndMethod");
        let or = method(self, "OrMethod");
        let implication = method(self, "ImpMethod");
        let aggregation = method(self, "AggMethod");
        let defuzz = method(self, "DefuzzMethod");
        let mut outputs = outputs;
        if let (Some(imp), Some(agg), Some(defuzz)) = (&implication, &aggregation, &defuzz) {
            let methods = OutputMethods {
                kind,
                implication: imp,
                aggregation: agg,
                defuzz,
            };
            self.check_type(&methods);
            for (v, x) in outputs.iter_mut().zip(extras) {
                self.output(v, x, &methods);
            }
        }
        let ops = [("and", and), ("or", or), ("implication", implication)]
            .into_iter()
            .filter_map(|(key, m)| m.map(|m| block_op(key, &m)))
            .collect();
        let mut items: Vec<Item> = inputs.into_iter().map(Item::Variable).collect();
        items.extend(outputs.into_iter().map(Item::Variable));
        items.push(Item::Rules(RuleBlock {
            name: None,
            ops,
            rules,
            span: rules_span,
        }));
        File {
            system: system.value("Name").map(|n| System {
                name: Ident {
                    name: n.text.to_string(),
                    span: n.span,
                },
                description: None,
            }),
            items,
            dialect: crate::ast::Dialect::Imported,
        }
    }

    /// Collects a section's entries; `MFk` keys separately, in order.
    fn entries<'a>(&mut self, s: &Section<'a>, known: &[&str]) -> Entries<'a> {
        let mut out = Entries {
            span: s.span,
            map: HashMap::new(),
            mfs: Vec::new(),
        };
        for line in &s.lines {
            let Some((k, v)) = line.key_value() else {
                self.errors.push(Diagnostic::error(
                    line.span,
                    format!("expected `key=value`, found `{}`", line.text),
                ));
                continue;
            };
            if let Some(n) = k
                .text
                .strip_prefix("MF")
                .and_then(|n| n.parse::<usize>().ok())
            {
                if !known.contains(&"MF") {
                    self.unknown_key(k);
                } else if out.mfs.iter().any(|(m, _, _)| *m == n) {
                    self.errors.push(Diagnostic::error(
                        k.span,
                        format!("`{}` is given twice", k.text),
                    ));
                } else {
                    out.mfs.push((n, *line, v));
                }
                continue;
            }
            if !known.contains(&k.text) {
                self.unknown_key(k);
            } else if out.map.contains_key(k.text) {
                self.errors.push(Diagnostic::error(
                    k.span,
                    format!("`{}` is given twice", k.text),
                ));
            } else {
                out.map.insert(k.text, (k, v));
            }
        }
        out
    }

    fn unknown_key(&mut self, k: Text<'_>) {
        self.warnings.push(Diagnostic::warning(
            k.span,
            format!("unknown key `{}` ignored", k.text),
        ));
    }

    fn system<'a>(&mut self, sections: &[Section<'a>]) -> Entries<'a> {
        let mut found = sections.iter().filter(|s| s.head == Head::System);
        let Some(first) = found.next() else {
            self.errors.push(Diagnostic::error(
                Span::new(0, 0),
                "this file has no [System] section",
            ));
            return Entries {
                span: Span::new(0, 0),
                map: HashMap::new(),
                mfs: Vec::new(),
            };
        };
        for again in found {
            self.errors
                .push(Diagnostic::error(again.span, "a second [System] section"));
        }
        self.entries(first, SYSTEM_KEYS)
    }

    /// `[InputN]` or `[OutputN]` sections in order of N, which must run 1, 2, ...
    fn variables(&mut self, sections: &[Section<'_>], kind: VarKind) -> Vec<(Variable, Extras)> {
        let mut numbered: Vec<(usize, &Section<'_>)> = sections
            .iter()
            .filter_map(|s| match (s.head, kind) {
                (Head::Input(n), VarKind::Input) | (Head::Output(n), VarKind::Output) => {
                    Some((n, s))
                }
                _ => None,
            })
            .collect();
        numbered.sort_by_key(|(n, _)| *n);
        let mut out = Vec::new();
        for (i, (n, s)) in numbered.into_iter().enumerate() {
            if n != i + 1 {
                self.errors.push(Diagnostic::error(
                    s.span,
                    format!(
                        "sections must be numbered 1, 2, ...; expected number {} here",
                        i + 1
                    ),
                ));
                continue;
            }
            if let Some(v) = self.variable(s, kind) {
                out.push(v);
            }
        }
        out
    }

    fn variable(&mut self, s: &Section<'_>, kind: VarKind) -> Option<(Variable, Extras)> {
        const INPUT: &[&str] = &["Name", "Range", "NumMFs", "MF", "Enabled"];
        const OUTPUT: &[&str] = &[
            "Name",
            "Range",
            "NumMFs",
            "MF",
            "Enabled",
            "Default",
            "LockPrevious",
            "LockValid",
            "LockRange",
        ];
        let known = if kind == VarKind::Input {
            INPUT
        } else {
            OUTPUT
        };
        let e = self.entries(s, known);
        let Some(name) = e.value("Name") else {
            self.errors
                .push(Diagnostic::error(s.span, "this section has no `Name`"));
            return None;
        };
        let (min, max, range_span) = self.range(&e)?;
        let terms = self.terms(&e);
        self.count_warning(&e, "NumMFs", terms.len(), "membership functions");
        if let Some(v) = e.value("Enabled") {
            if v.text.parse::<f64>().ok() != Some(1.0) {
                self.errors.push(Diagnostic::error(
                    v.span,
                    "a disabled variable cannot be represented in .fuzz",
                ));
            }
        }
        let extras = self.extras(&e);
        let variable = Variable {
            kind,
            name: Ident {
                name: name.text.to_string(),
                span: name.span,
            },
            description: None,
            min,
            max,
            range_span,
            unit: None,
            terms,
            properties: Vec::new(),
            span: s.span,
        };
        Some((variable, extras))
    }

    fn range(&mut self, e: &Entries<'_>) -> Option<(Number, Number, Span)> {
        let Some(r) = e.value("Range") else {
            self.errors
                .push(Diagnostic::error(e.span, "this section has no `Range`"));
            return None;
        };
        let parsed = lex::bracketed(r, "a range").and_then(lex::numbers);
        match parsed.map(<[Number; 2]>::try_from) {
            Ok(Ok([lo, hi])) => Some((lo, hi, r.span)),
            Ok(Err(_)) => {
                self.errors.push(Diagnostic::error(
                    r.span,
                    "a range takes two numbers, `[min max]`",
                ));
                None
            }
            Err(d) => {
                self.errors.push(d);
                None
            }
        }
    }

    fn terms(&mut self, e: &Entries<'_>) -> Vec<TermDecl> {
        let mut mfs = e.mfs.clone();
        mfs.sort_by_key(|(n, _, _)| *n);
        let mut out = Vec::new();
        for (i, (n, line, value)) in mfs.into_iter().enumerate() {
            if n != i + 1 {
                self.errors.push(Diagnostic::error(
                    line.span,
                    format!(
                        "membership functions must be numbered MF1, MF2, ...; expected MF{} here",
                        i + 1
                    ),
                ));
                continue;
            }
            match terms::term(line, value, self.reading, &mut self.warnings) {
                Ok(t) => out.push(t),
                Err(d) => self.errors.push(d),
            }
        }
        out
    }

    /// fuzzylite's `Default`, `LockPrevious` (`LockValid` before 6.0) and
    /// `LockRange`; MATLAB has none of them.
    fn extras(&mut self, e: &Entries<'_>) -> Extras {
        let mut x = Extras::default();
        for key in ["Default", "LockPrevious", "LockValid", "LockRange"] {
            let Some(v) = e.value(key) else { continue };
            if self.reading == FisReading::Matlab {
                self.warnings.push(Diagnostic::warning(
                    v.span,
                    format!("`{key}` is fuzzylite's; MATLAB ignores it, and so does this reading"),
                ));
                continue;
            }
            match lex::number(v) {
                Ok(n) if key == "Default" => x.default = Some(n),
                Ok(n) if n.value == 1.0 && key == "LockRange" => x.clamp = Some(v.span),
                Ok(n) if n.value == 1.0 => x.hold = Some(v.span),
                Ok(_) => {}
                Err(d) => self.errors.push(d),
            }
        }
        x
    }

    /// The rule block: its rules, its span, and how many rule lines it has.
    fn rules(
        &mut self,
        sections: &[Section<'_>],
        inputs: &[Variable],
        outputs: &[Variable],
    ) -> (Vec<crate::ast::Rule>, Span, usize) {
        let mut found = sections.iter().filter(|s| s.head == Head::Rules);
        let Some(first) = found.next() else {
            let end = sections.last().map_or(Span::new(0, 0), |s| s.span);
            self.warnings
                .push(Diagnostic::warning(end, "this file has no [Rules] section"));
            return (Vec::new(), end, 0);
        };
        for again in found {
            self.errors
                .push(Diagnostic::error(again.span, "a second [Rules] section"));
        }
        let scope = rules::Scope {
            inputs,
            outputs,
            reading: self.reading,
        };
        let mut out = Vec::new();
        for line in &first.lines {
            match rules::rule(*line, &scope, &mut self.warnings) {
                Ok(r) => out.push(r),
                Err(d) => self.errors.push(d),
            }
        }
        (out, first.span, first.lines.len())
    }

    /// `NumInputs`, `NumOutputs`, `NumRules` against what the file holds.
    fn counts(&mut self, system: &Entries<'_>, inputs: usize, outputs: usize, rules: usize) {
        self.count_warning(system, "NumInputs", inputs, "[InputN] sections");
        self.count_warning(system, "NumOutputs", outputs, "[OutputN] sections");
        self.count_warning(system, "NumRules", rules, "rules");
    }

    fn count_warning(&mut self, e: &Entries<'_>, key: &str, found: usize, what: &str) {
        let Some(v) = e.value(key) else { return };
        match v.text.parse::<f64>() {
            Ok(n) if n == found as f64 => {}
            Ok(_) => self.warnings.push(Diagnostic::warning(
                v.span,
                format!(
                    "{key}={} but the file has {found} {what}; read as the file has them",
                    v.text
                ),
            )),
            Err(_) => self.errors.push(Diagnostic::error(
                v.span,
                format!("`{key}` takes a number, found `{}`", v.text),
            )),
        }
    }

    /// One of the five methods of `[System]`, or MATLAB's default for the type.
    fn method(&mut self, system: &Entries<'_>, key: &str, kind: SystemType) -> Option<Method> {
        let default;
        let value = match system.value(key) {
            Some(v) => v,
            None => {
                default = methods::default_method(key, kind);
                self.warnings.push(Diagnostic::warning(
                    system.span,
                    format!("[System] has no `{key}`; read as MATLAB's default '{default}'"),
                ));
                Text {
                    text: default,
                    span: system.span,
                }
            }
        };
        let read = match key {
            "AndMethod" | "ImpMethod" => methods::tnorm(value, self.reading, &mut self.warnings),
            "OrMethod" | "AggMethod" => methods::snorm(value, self.reading, &mut self.warnings),
            _ => methods::defuzzifier(value),
        };
        read.map_err(|d| self.errors.push(d)).ok()
    }
}

/// The methods every output shares.
struct OutputMethods<'m> {
    kind: SystemType,
    implication: &'m Method,
    aggregation: &'m Method,
    defuzz: &'m Method,
}

fn block_op(key: &str, m: &Method) -> BlockOp {
    BlockOp {
        key: Ident {
            name: key.to_string(),
            span: m.span,
        },
        value: op(m.fuzz, m.span, Vec::new()),
    }
}

fn op(name: &str, span: Span, args: Vec<OpArg>) -> OpValue {
    OpValue {
        name: Ident {
            name: name.to_string(),
            span,
        },
        args,
        span,
    }
}

fn fallback_value(value: f64, span: Span) -> Fallback {
    if value.is_nan() {
        Fallback::Nan(span)
    } else {
        Fallback::Value(Number { value, span })
    }
}

fn number_arg(value: f64, span: Span) -> ShapeArg {
    ShapeArg::Number(Number { value, span })
}
