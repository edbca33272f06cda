//! Each output's defuzzifier, aggregation and no-rule-fired value, in the
//! two readings (see the table in the parent module).

use super::methods::SystemType;
use super::{
    fallback_value, number_arg, op, Extras, FisReading, Importer, OutputMethods,
    FUZZYLITE_RESOLUTION, MATLAB_POINTS,
};
use crate::ast::{Fallback, Ident, Number, OpArg, Property, TermDecl, Variable};
use crate::diagnostic::Diagnostic;
use crate::format::format_f64;
use crate::span::Span;

fn is_sugeno_term(t: &TermDecl) -> bool {
    matches!(t.shape.name.as_str(), "constant" | "linear")
}

impl Importer {
    /// Checks the system type against the defuzzifier, once per file.
    pub(super) fn check_type(&mut self, m: &OutputMethods<'_>) {
        if self.reading != FisReading::Matlab {
            return;
        }
        let d = m.defuzz;
        match m.kind {
            SystemType::Mamdani if d.is_weighted() => self.errors.push(Diagnostic::error(
                d.span,
                format!("`{}` is a Sugeno defuzzifier; a Mamdani system takes centroid, bisector, mom, som or lom", d.written),
            )),
            SystemType::Sugeno if !d.is_weighted() => self.errors.push(Diagnostic::error(
                d.span,
                format!("`{}` is a Mamdani defuzzifier; a Sugeno system takes wtaver or wtsum", d.written),
            )),
            SystemType::Mamdani if d.written == "bisector" => self.warnings.push(Diagnostic::warning(
                d.span,
                "MATLAB's bisector is the first of its 101 points where the running area reaches half; this engine's is the point closest to half, so the two may differ by one step (a hundredth of the range)",
            )),
            _ => {}
        }
    }

    /// Sets one output's properties.
    pub(super) fn output(&mut self, v: &mut Variable, x: Extras, m: &OutputMethods<'_>) {
        match self.reading {
            FisReading::Matlab => self.matlab_output(v, m),
            FisReading::Fuzzylite => self.fuzzylite_output(v, x, m),
        }
    }

    fn matlab_output(&mut self, v: &mut Variable, m: &OutputMethods<'_>) {
        let sugeno = m.kind == SystemType::Sugeno;
        for t in v.terms.iter().filter(|t| is_sugeno_term(t) != sugeno) {
            let message = if sugeno {
                format!("term `{}` of `{}` is a membership function; a Sugeno system's outputs take `constant` or `linear` functions", t.name.name, v.name.name)
            } else {
                format!("`{}` is a Sugeno output function; a Mamdani system's outputs take membership functions", t.shape.name)
            };
            self.errors.push(Diagnostic::error(t.shape.span, message));
        }
        let mid = 0.5 * (v.min.value + v.max.value);
        v.properties.push(Property::NoFire {
            first: fallback_value(mid, v.range_span),
            second: None,
            span: v.range_span,
        });
        if m.defuzz.is_weighted() {
            v.properties.push(Property::Defuzzify(op(
                m.defuzz.fuzz,
                m.defuzz.span,
                Vec::new(),
            )));
            return;
        }
        let Some(name) = self.matlab_maximum(v, m) else {
            return;
        };
        let span = m.defuzz.span;
        let args = vec![
            OpArg::Word(Ident {
                name: "endpoint".into(),
                span,
            }),
            OpArg::Number(Number {
                value: MATLAB_POINTS as f64,
                span,
            }),
        ];
        v.properties.push(Property::Defuzzify(op(name, span, args)));
        v.properties.push(Property::Aggregation(op(
            m.aggregation.fuzz,
            m.aggregation.span,
            Vec::new(),
        )));
    }

    /// MATLAB's `som` and `lom` pick by magnitude: over a range below 0
    /// they are this engine's `lom` and `som`, over one spanning 0 they
    /// cannot be written.
    fn matlab_maximum(&mut self, v: &Variable, m: &OutputMethods<'_>) -> Option<&'static str> {
        let d = m.defuzz;
        if !matches!(d.written.as_str(), "som" | "lom") || v.min.value >= 0.0 {
            return Some(d.fuzz);
        }
        if v.max.value <= 0.0 {
            return Some(if d.written == "som" {
                "largest_of_maximum"
            } else {
                "smallest_of_maximum"
            });
        }
        self.errors.push(Diagnostic::error(
            d.span,
            format!(
                "MATLAB's `{}` takes the maximising point of {} magnitude, which .fuzz cannot say over the range [{}, {}] of `{}`, which spans 0",
                d.written,
                if d.written == "som" { "smallest" } else { "largest" },
                format_f64(v.min.value),
                format_f64(v.max.value),
                v.name.name
            ),
        ));
        None
    }

    fn fuzzylite_output(&mut self, v: &mut Variable, x: Extras, m: &OutputMethods<'_>) {
        let d = m.defuzz;
        if d.is_weighted() {
            v.properties
                .push(Property::Defuzzify(op(d.fuzz, d.span, Vec::new())));
        } else {
            let args = vec![
                OpArg::Word(Ident {
                    name: "midpoint".into(),
                    span: d.span,
                }),
                OpArg::Number(Number {
                    value: FUZZYLITE_RESOLUTION as f64,
                    span: d.span,
                }),
            ];
            v.properties
                .push(Property::Defuzzify(op(d.fuzz, d.span, args)));
            self.flat_sets(v, m);
        }
        v.properties.push(Property::Aggregation(op(
            m.aggregation.fuzz,
            m.aggregation.span,
            Vec::new(),
        )));
        let default = x.default.as_ref().map(|n| fallback_value(n.value, n.span));
        let (first, second, span) = match (x.hold, default) {
            (Some(h), d) => (Fallback::Hold(h), d, h),
            (None, Some(d)) => {
                let span = fallback_span(&d);
                (d, None, span)
            }
            (None, None) => (Fallback::Nan(v.range_span), None, v.range_span),
        };
        if x.hold.is_some() || x.default.is_some() {
            v.properties.push(Property::NoFire {
                first,
                second,
                span,
            });
        }
        if let Some(c) = x.clamp {
            v.properties.push(Property::Clamp(c));
        }
    }

    /// Under an integral defuzzifier fuzzylite takes a `constant` term's
    /// value as its membership everywhere: a flat set over the range, which
    /// `.fuzz` writes as a rectangle over the range with that height.
    fn flat_sets(&mut self, v: &mut Variable, m: &OutputMethods<'_>) {
        let all_constant = v.terms.iter().all(|t| t.shape.name == "constant");
        let (lo, hi) = (v.min.value, v.max.value);
        for t in v.terms.iter_mut().filter(|t| is_sugeno_term(t)) {
            let c = match t.args.first() {
                Some(crate::ast::ShapeArg::Number(n)) if t.shape.name == "constant" => n.clone(),
                _ => {
                    self.errors.push(Diagnostic::error(
                        t.shape.span,
                        format!("under `{}` fuzzylite reads `linear` term `{}` as a flat set whose height follows the inputs, which .fuzz cannot write", m.defuzz.written, t.name.name),
                    ));
                    continue;
                }
            };
            let exact =
                c.value > 0.0 && (c.value <= 1.0 || m.implication.fuzz == "min" || all_constant);
            if !exact {
                self.errors.push(Diagnostic::error(
                    t.span,
                    format!("under `{}` fuzzylite reads constant `{}` of `{}` as a flat set of height {}, which .fuzz can write only for a height in (0, 1], or above 1 with implication min or only constant terms", m.defuzz.written, t.name.name, v.name.name, format_f64(c.value)),
                ));
                continue;
            }
            self.warnings.push(Diagnostic::warning(
                t.span,
                format!(
                    "under `{}` fuzzylite reads constant `{}` of `{}` as a flat set over the whole range; written as `rectangle({}, {})`{}",
                    m.defuzz.written,
                    t.name.name,
                    v.name.name,
                    format_f64(lo),
                    format_f64(hi),
                    if c.value < 1.0 { format!(" height {}", format_f64(c.value)) } else { String::new() }
                ),
            ));
            t.shape.name = "rectangle".into();
            t.args = vec![number_arg(lo, c.span), number_arg(hi, c.span)];
            t.height = (c.value < 1.0).then_some(c);
        }
    }
}

fn fallback_span(f: &Fallback) -> Span {
    match f {
        Fallback::Hold(s) | Fallback::Nan(s) => *s,
        Fallback::Value(n) => n.span,
    }
}
