//! `[System]`'s `AndMethod OrMethod ImpMethod AggMethod DefuzzMethod` and
//! `Type`, in the two readings: the names MATLAB and fuzzylite write, and
//! the `.fuzz` operator each one is.

use super::lex::Text;
use super::FisReading;
use crate::diagnostic::Diagnostic;
use crate::span::Span;

/// A method as written and the `.fuzz` name it reads as.
#[derive(Debug, Clone)]
pub(super) struct Method {
    pub written: String,
    pub fuzz: &'static str,
    pub span: Span,
}

/// FIS t-norm name, `.fuzz` name, whether MATLAB has it.
const TNORMS: &[(&str, &str, bool)] = &[
    ("min", "min", true),
    ("prod", "product", true),
    ("bounded_difference", "bounded_difference", false),
    ("drastic_product", "drastic", false),
    ("einstein_product", "einstein", false),
    ("hamacher_product", "hamacher", false),
    ("nilpotent_minimum", "nilpotent", false),
];

/// FIS s-norm name, `.fuzz` name, whether MATLAB has it. `sum` is
/// reading-dependent (see [`snorm`]).
const SNORMS: &[(&str, &str, bool)] = &[
    ("max", "max", true),
    ("probor", "probabilistic", true),
    ("sum", "sum", true),
    ("bounded_sum", "bounded_sum", false),
    ("normalized_sum", "normalized_sum", false),
    ("drastic_sum", "drastic", false),
    ("einstein_sum", "einstein", false),
    ("hamacher_sum", "hamacher", false),
    ("nilpotent_maximum", "nilpotent", false),
];

/// FIS defuzzifier name and `.fuzz` name.
const DEFUZZIFIERS: &[(&str, &str)] = &[
    ("centroid", "centroid"),
    ("bisector", "bisector"),
    ("mom", "mean_of_maximum"),
    ("som", "smallest_of_maximum"),
    ("lom", "largest_of_maximum"),
    ("wtaver", "weighted_average"),
    ("wtsum", "weighted_sum"),
];

/// The kind of system `Type` names.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum SystemType {
    Mamdani,
    Sugeno,
    /// fuzzylite's own types (`tsukamoto`, `hybrid`, ...), read only as
    /// fuzzylite reads them: by each output's terms and the defuzzifier.
    Other,
}

/// Reads `Type`; under MATLAB's reading only `mamdani` and `sugeno` exist.
pub(super) fn system_type(
    value: Option<Text<'_>>,
    header: Span,
    reading: FisReading,
    errors: &mut Vec<Diagnostic>,
    warnings: &mut Vec<Diagnostic>,
) -> SystemType {
    let Some(v) = value else {
        warnings.push(Diagnostic::warning(
            header,
            "[System] has no `Type`; read as 'mamdani'",
        ));
        return SystemType::Mamdani;
    };
    match (v.text.to_ascii_lowercase().as_str(), reading) {
        ("mamdani", _) => SystemType::Mamdani,
        ("sugeno", _) => SystemType::Sugeno,
        (_, FisReading::Fuzzylite) => SystemType::Other,
        (other, FisReading::Matlab) => {
            errors.push(
                Diagnostic::error(
                    v.span,
                    format!("Type '{other}' is not a MATLAB system type (mamdani or sugeno)"),
                )
                .with_hint("fuzzylite writes it; read the file as fuzzylite does with --fis-reading fuzzylite"),
            );
            SystemType::Other
        }
    }
}

/// MATLAB's default methods for a system type (`mamfis`, `sugfis`).
pub(super) fn default_method(key: &str, kind: SystemType) -> &'static str {
    let sugeno = kind == SystemType::Sugeno;
    match key {
        "AndMethod" if sugeno => "prod",
        "AndMethod" => "min",
        "OrMethod" if sugeno => "probor",
        "OrMethod" => "max",
        "ImpMethod" if sugeno => "prod",
        "ImpMethod" => "min",
        "AggMethod" if sugeno => "sum",
        "AggMethod" => "max",
        _ if sugeno => "wtaver",
        _ => "centroid",
    }
}

/// A t-norm method.
pub(super) fn tnorm(
    v: Text<'_>,
    reading: FisReading,
    warnings: &mut Vec<Diagnostic>,
) -> Result<Method, Diagnostic> {
    lookup(v, TNORMS, "t-norm", reading, warnings)
}

/// An s-norm method. fuzzylite reads `sum` as the probabilistic sum
/// (`a + b - ab`); MATLAB as the plain sum.
pub(super) fn snorm(
    v: Text<'_>,
    reading: FisReading,
    warnings: &mut Vec<Diagnostic>,
) -> Result<Method, Diagnostic> {
    let mut m = lookup(v, SNORMS, "s-norm", reading, warnings)?;
    if m.written == "sum" && reading == FisReading::Fuzzylite {
        m.fuzz = "probabilistic";
    }
    Ok(m)
}

fn lookup(
    v: Text<'_>,
    table: &[(&str, &'static str, bool)],
    what: &str,
    reading: FisReading,
    warnings: &mut Vec<Diagnostic>,
) -> Result<Method, Diagnostic> {
    let Some(&(written, fuzz, matlab)) = table.iter().find(|(n, _, _)| *n == v.text) else {
        let known: Vec<&str> = table.iter().map(|(n, _, _)| *n).collect();
        return Err(
            Diagnostic::error(v.span, format!("unknown {what} `{}`", v.text))
                .with_hint(format!("expected one of {}", known.join(", "))),
        );
    };
    if !matlab && reading == FisReading::Matlab {
        warnings.push(Diagnostic::warning(
            v.span,
            format!("`{written}` is fuzzylite's {what}; MATLAB would call a user function of that name. Read as fuzzylite defines it"),
        ));
    }
    Ok(Method {
        written: written.to_string(),
        fuzz,
        span: v.span,
    })
}

/// A defuzzifier method.
pub(super) fn defuzzifier(v: Text<'_>) -> Result<Method, Diagnostic> {
    match DEFUZZIFIERS.iter().find(|(n, _)| *n == v.text) {
        Some(&(written, fuzz)) => Ok(Method {
            written: written.to_string(),
            fuzz,
            span: v.span,
        }),
        None => {
            let known: Vec<&str> = DEFUZZIFIERS.iter().map(|(n, _)| *n).collect();
            Err(
                Diagnostic::error(v.span, format!("unknown defuzzifier `{}`", v.text))
                    .with_hint(format!("expected one of {}", known.join(", "))),
            )
        }
    }
}

impl Method {
    /// Whether this defuzzifier weighs the rules' outputs (Sugeno's).
    pub fn is_weighted(&self) -> bool {
        self.fuzz.starts_with("weighted")
    }
}
