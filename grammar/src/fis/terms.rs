//! One membership function, `MFk='name':'type',[params]`, as a `.fuzz` term:
//! MATLAB's parameter order turned into the `.fuzz` shape's.

use super::lex::{bracketed, numbers, Text};
use super::FisReading;
use crate::ast::{Ident, Number, ShapeArg, TermDecl};
use crate::diagnostic::Diagnostic;
use crate::span::Span;

/// A FIS membership type: its `.fuzz` shape, MATLAB's parameter names
/// (empty: variadic), and whether MATLAB itself has it (the others are
/// fuzzylite's, which its FIS exporter writes).
struct Kind {
    fis: &'static str,
    shape: &'static str,
    params: &'static [&'static str],
    matlab: bool,
}

const fn kind(
    fis: &'static str,
    shape: &'static str,
    params: &'static [&'static str],
    matlab: bool,
) -> Kind {
    Kind {
        fis,
        shape,
        params,
        matlab,
    }
}

const KINDS: &[Kind] = &[
    kind("trimf", "triangle", &["a", "b", "c"], true),
    kind("trapmf", "trapezoid", &["a", "b", "c", "d"], true),
    kind("gaussmf", "gaussian", &["sigma", "c"], true),
    kind(
        "gauss2mf",
        "gaussian_product",
        &["sig1", "c1", "sig2", "c2"],
        true,
    ),
    kind("gbellmf", "bell", &["a", "b", "c"], true),
    kind("sigmf", "sigmoid", &["a", "c"], true),
    kind(
        "dsigmf",
        "sigmoid_difference",
        &["a1", "c1", "a2", "c2"],
        true,
    ),
    kind("psigmf", "sigmoid_product", &["a1", "c1", "a2", "c2"], true),
    kind("pimf", "pi", &["a", "b", "c", "d"], true),
    kind("smf", "s", &["a", "b"], true),
    kind("zmf", "z", &["a", "b"], true),
    kind("linsmf", "ramp", &["a", "b"], true),
    kind("linzmf", "ramp", &["a", "b"], true),
    kind("constant", "constant", &["c"], true),
    kind("linear", "linear", &[], true),
    kind("rampmf", "ramp", &["start", "end"], false),
    kind("rectmf", "rectangle", &["start", "end"], false),
    kind("concavemf", "concave", &["inflection", "end"], false),
    kind("cosinemf", "cosine", &["center", "width"], false),
    kind("spikemf", "spike", &["center", "width"], false),
    kind("binarymf", "binary", &["start", "direction"], false),
    kind("discretemf", "discrete", &[], false),
    kind("function", "function", &[], false),
];

/// Every membership type the reader knows, for messages.
pub(super) fn known_types() -> String {
    KINDS.iter().map(|k| k.fis).collect::<Vec<_>>().join(" ")
}

/// Reads one membership function; `line` is the whole `MFk=...` line.
pub(super) fn term(
    line: Text<'_>,
    value: Text<'_>,
    reading: FisReading,
    warnings: &mut Vec<Diagnostic>,
) -> Result<TermDecl, Diagnostic> {
    let (name, class, params) = split(value)?;
    let Some(k) = KINDS.iter().find(|k| k.fis == class.text) else {
        return Err(Diagnostic::error(
            class.span,
            format!("unknown membership type `{}`", class.text),
        )
        .with_hint(format!("known types: {}", known_types())));
    };
    if !k.matlab && reading == FisReading::Matlab {
        warnings.push(Diagnostic::warning(
            class.span,
            format!(
                "`{}` is fuzzylite's membership type, not MATLAB's; read as fuzzylite defines it",
                k.fis
            ),
        ));
    }
    let inner = bracketed(params, &format!("the parameters of `{}`", k.fis))?;
    let mut decl = TermDecl {
        name: Ident {
            name: name.text.to_string(),
            span: name.span,
        },
        shape: Ident {
            name: k.shape.to_string(),
            span: class.span,
        },
        args: Vec::new(),
        args_span: params.span,
        formula: None,
        height: None,
        span: line.span,
    };
    if k.fis == "function" {
        decl.formula = Some(crate::parser::parse_formula_at(
            inner.text,
            inner.span.start,
        )?);
        return Ok(decl);
    }
    let mut values = numbers(inner)?;
    decl.height = height(k, &mut values, reading, params.span)?;
    decl.args = arguments(k, values, params.span)?;
    Ok(decl)
}

/// `'name':'type',[params]`; fuzzylite writes `'binarymf,[` without the
/// closing quote, which is read too.
fn split(value: Text<'_>) -> Result<(Text<'_>, Text<'_>, Text<'_>), Diagnostic> {
    let bad = || {
        Diagnostic::error(
            value.span,
            "a membership function is written `'name':'type',[parameters]`",
        )
    };
    let v = value.trim();
    let (name, rest) = if let Some(after) = v.text.strip_prefix('\'') {
        let end = after.find('\'').ok_or_else(bad)?;
        (&after[..end], &after[end + 1..])
    } else {
        let end = v.text.find(':').ok_or_else(bad)?;
        (v.text[..end].trim(), &v.text[end..])
    };
    let rest = rest
        .trim_start()
        .strip_prefix(':')
        .ok_or_else(bad)?
        .trim_start();
    let rest_unquoted = rest.strip_prefix('\'').unwrap_or(rest);
    let end = rest_unquoted.find(['\'', ',']).ok_or_else(bad)?;
    let class = rest_unquoted[..end].trim();
    let after = rest_unquoted[end..]
        .strip_prefix('\'')
        .unwrap_or(&rest_unquoted[end..]);
    let params = after.trim_start().strip_prefix(',').ok_or_else(bad)?.trim();
    Ok((v.slice(name), v.slice(class), v.slice(params)))
}

/// fuzzylite reads one number past a shape's parameters as its height;
/// MATLAB has no heights.
fn height(
    k: &Kind,
    values: &mut Vec<Number>,
    reading: FisReading,
    span: Span,
) -> Result<Option<Number>, Diagnostic> {
    let extra = match k.fis {
        "discretemf" => values.len() % 2 == 1,
        "linear" | "constant" => false,
        _ => values.len() == k.params.len() + 1,
    };
    if !extra {
        return Ok(None);
    }
    if reading == FisReading::Matlab {
        return Err(arity_error(k, values.len(), span)
            .with_hint("fuzzylite reads one more number as the height; MATLAB has no heights (--fis-reading fuzzylite reads it)"));
    }
    Ok(values.pop().filter(|h| h.value != 1.0))
}

fn arity_error(k: &Kind, found: usize, span: Span) -> Diagnostic {
    let expected = match k.fis {
        "discretemf" => "pairs of numbers `x y`".to_string(),
        "linear" => "one coefficient per input, then the constant".to_string(),
        _ => format!("{} parameters [{}]", k.params.len(), k.params.join(" ")),
    };
    Diagnostic::error(span, format!("`{}` takes {expected}, found {found}", k.fis))
}

/// MATLAB's parameter order -> the `.fuzz` shape's.
fn arguments(k: &Kind, p: Vec<Number>, span: Span) -> Result<Vec<ShapeArg>, Diagnostic> {
    if k.fis == "discretemf" {
        if p.len() < 4 {
            return Err(arity_error(k, p.len(), span));
        }
        return Ok(p
            .chunks(2)
            .map(|c| {
                ShapeArg::Point(
                    c[0].clone(),
                    c[1].clone(),
                    Span::new(c[0].span.start, c[1].span.end),
                )
            })
            .collect());
    }
    if !k.params.is_empty() && p.len() != k.params.len() {
        return Err(arity_error(k, p.len(), span));
    }
    let ordered = match (k.fis, p.as_slice()) {
        ("gaussmf", [sigma, c]) => vec![c, sigma],
        ("gauss2mf", [s1, c1, s2, c2]) => vec![c1, s1, c2, s2],
        ("gbellmf", [a, b, c]) => vec![c, a, b],
        ("sigmf", [a, c]) => vec![c, a],
        ("dsigmf" | "psigmf", [a1, c1, a2, c2]) => vec![c1, a1, a2, c2],
        // 1 below a, 0 above b: a ramp from 0 at b to 1 at a.
        ("linzmf", [a, b]) => vec![b, a],
        (_, all) => all.iter().collect(),
    };
    Ok(ordered
        .into_iter()
        .map(|n| ShapeArg::Number(n.clone()))
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn read(src: &str, reading: FisReading) -> Result<(TermDecl, Vec<Diagnostic>), Diagnostic> {
        let t = Text {
            text: src,
            span: Span::new(0, src.len()),
        };
        let mut w = Vec::new();
        term(t, t, reading, &mut w).map(|d| (d, w))
    }

    fn args(d: &TermDecl) -> Vec<f64> {
        d.args
            .iter()
            .map(|a| match a {
                ShapeArg::Number(n) => n.value,
                ShapeArg::Point(..) => f64::NAN,
            })
            .collect()
    }

    #[test]
    fn matlab_parameter_orders_become_the_shapes_orders() {
        let cases = [
            ("'a':'gbellmf',[2 4 6]", "bell", vec![6.0, 2.0, 4.0]),
            ("'a':'gaussmf',[0.5 3]", "gaussian", vec![3.0, 0.5]),
            (
                "'a':'gauss2mf',[1 2 3 4]",
                "gaussian_product",
                vec![2.0, 1.0, 4.0, 3.0],
            ),
            ("'a':'sigmf',[-20 0.5]", "sigmoid", vec![0.5, -20.0]),
            (
                "'a':'dsigmf',[10 4.75 30 5.25]",
                "sigmoid_difference",
                vec![4.75, 10.0, 30.0, 5.25],
            ),
            (
                "'a':'psigmf',[20 5 -10 6]",
                "sigmoid_product",
                vec![5.0, 20.0, -10.0, 6.0],
            ),
            ("'a':'linzmf',[1 3]", "ramp", vec![3.0, 1.0]),
            ("'a':'linsmf',[1 3]", "ramp", vec![1.0, 3.0]),
            (
                "'a':'trimf',[1.00,2.00,3.00]",
                "triangle",
                vec![1.0, 2.0, 3.0],
            ),
        ];
        for (src, shape, expected) in cases {
            let (d, w) = read(src, FisReading::Matlab).unwrap();
            assert_eq!(
                (d.shape.name.as_str(), args(&d)),
                (shape, expected),
                "{src}"
            );
            assert!(w.is_empty());
        }
    }

    #[test]
    fn fuzzylite_types_warn_under_matlab_and_heights_only_under_fuzzylite() {
        let (d, w) = read("'a':'binarymf,[1 2]", FisReading::Matlab).unwrap();
        assert_eq!(d.shape.name, "binary");
        assert!(
            w[0].message.contains("fuzzylite's membership type"),
            "{w:?}"
        );
        let e = read("'a':'trimf',[0 1 2 0.5]", FisReading::Matlab).unwrap_err();
        assert!(
            e.message
                .contains("`trimf` takes 3 parameters [a b c], found 4"),
            "{e:?}"
        );
        let (d, _) = read("'a':'trimf',[0 1 2 0.5]", FisReading::Fuzzylite).unwrap();
        assert_eq!(d.height.map(|h| h.value), Some(0.5));
    }

    #[test]
    fn malformed_terms_are_errors_at_their_place() {
        let e = read("'a':'blob',[1]", FisReading::Matlab).unwrap_err();
        assert!(e.message.contains("unknown membership type `blob`"));
        assert_eq!((e.span.start, e.span.end), (5, 9));
        let e = read("'a':'trimf',[0 x 2]", FisReading::Matlab).unwrap_err();
        assert!(e.message.contains("`x` is not a number"));
        assert!(read("'a' 'trimf' [0 1 2]", FisReading::Matlab).is_err());
        let (d, _) = read("'f':'function',[sin(x)/x]", FisReading::Fuzzylite).unwrap();
        assert!(d.formula.is_some());
    }
}
