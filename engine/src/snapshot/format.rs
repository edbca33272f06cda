//! The snapshot file: [`write()`] and [`parse`] (the layout is in the module
//! docs of [`super`]). A malformed file is a [`ParseError`] naming the line
//! and what was expected there, never a guess.

use super::{Finding, LogScores, Slice, Snapshot, FORMAT_VERSION};
use std::fmt::Write as _;

/// What is wrong with a snapshot file, and where.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("line {line}: expected {expected}, found {found}")]
pub struct ParseError {
    /// 1-based line number (one past the last line at the end of the file).
    pub line: usize,
    /// What the line should have held.
    pub expected: String,
    /// What it held, quoted, or "the end of the file".
    pub found: String,
}

/// Shortest text that parses back to the same number.
fn num(v: f64) -> String {
    if v.is_nan() {
        "nan".into()
    } else {
        flexnav_grammar::format_f64(v)
    }
}

fn nums(values: &[f64]) -> String {
    values.iter().map(|&v| num(v)).collect::<Vec<_>>().join(" ")
}

/// The snapshot as text (deterministic: the same snapshot, the same bytes).
pub fn write(s: &Snapshot) -> String {
    let mut t = format!("flexnav-snapshot {FORMAT_VERSION}\n");
    t.push_str("# `flexnav snapshot --check THIS.snap` re-evaluates it; `--accept` rewrites it.\n");
    t.push_str(
        "# Format: engine/src/snapshot/mod.rs. Paths are relative to this file; a bare name is a built-in.\n",
    );
    let _ = writeln!(t, "ruleset fnv1a64:{:016x} {}", s.hash, s.ruleset);
    if let Some(robot) = &s.robot {
        let _ = writeln!(t, "robot {robot}");
    }
    let _ = writeln!(t, "tolerance {}", num(s.tolerance));
    let _ = writeln!(t, "steps {}", s.steps);
    for log in &s.logs {
        let _ = writeln!(t, "log {}", log.path);
        for (name, v) in &log.scores {
            let _ = writeln!(t, "score {name} {}", num(*v));
        }
    }
    for f in &s.findings {
        let _ = writeln!(t, "finding {} {}", f.at, f.text.replace('\n', " "));
    }
    for slice in &s.slices {
        write_slice(&mut t, slice);
    }
    t.push_str("end\n");
    t
}

fn write_slice(t: &mut String, s: &Slice) {
    let _ = match &s.y {
        Some(y) => writeln!(t, "slice {} {} {y}", s.output, s.x),
        None => writeln!(t, "slice {} {}", s.output, s.x),
    };
    let fixed: Vec<String> = s
        .fixed
        .iter()
        .map(|(n, v)| format!(" {n}={}", num(*v)))
        .collect();
    let _ = writeln!(t, "fixed{}", fixed.concat());
    let _ = writeln!(t, "x {}", nums(&s.xs));
    if s.y.is_some() {
        for (row, y) in s.values.chunks(s.xs.len().max(1)).zip(&s.ys) {
            let _ = writeln!(t, "y {}: {}", num(*y), nums(row));
        }
    } else {
        let _ = writeln!(t, "sweep {}", nums(&s.values));
    }
}

/// The meaningful lines (not blank, not `#`), numbered from 1.
struct Lines<'a> {
    lines: Vec<(usize, &'a str)>,
    next: usize,
    total: usize,
}

impl<'a> Lines<'a> {
    fn new(text: &'a str) -> Lines<'a> {
        let lines: Vec<(usize, &str)> = text
            .lines()
            .enumerate()
            .map(|(i, l)| (i + 1, l.trim_end()))
            .filter(|(_, l)| !l.trim_start().is_empty() && !l.trim_start().starts_with('#'))
            .collect();
        Lines {
            lines,
            next: 0,
            total: text.lines().count(),
        }
    }

    /// The keyword of the next line, if any.
    fn peek(&self) -> Option<&'a str> {
        let (_, l) = self.lines.get(self.next)?;
        l.split_whitespace().next()
    }

    /// The next line, which must start with `keyword`: its number and the
    /// rest of it.
    fn take(&mut self, keyword: &str, expected: &str) -> Result<(usize, &'a str), ParseError> {
        match self.lines.get(self.next) {
            Some(&(n, l)) if l.split_whitespace().next() == Some(keyword) => {
                self.next += 1;
                Ok((n, l.trim_start()[keyword.len()..].trim()))
            }
            Some(&(n, l)) => Err(error(n, expected, l)),
            None => Err(ParseError {
                line: self.total + 1,
                expected: expected.into(),
                found: "the end of the file".into(),
            }),
        }
    }
}

fn error(line: usize, expected: &str, found: &str) -> ParseError {
    let shown: String = found.trim().chars().take(60).collect();
    let cut = if shown.len() < found.trim().len() {
        "..."
    } else {
        ""
    };
    ParseError {
        line,
        expected: expected.into(),
        found: format!("`{shown}{cut}`"),
    }
}

fn number(line: usize, word: &str, what: &str) -> Result<f64, ParseError> {
    word.parse()
        .map_err(|_| error(line, &format!("a number ({what})"), word))
}

fn numbers(line: usize, words: &str, what: &str) -> Result<Vec<f64>, ParseError> {
    words
        .split_whitespace()
        .map(|w| number(line, w, what))
        .collect()
}

/// Reads a snapshot; the first thing out of place is the error.
pub fn parse(text: &str) -> Result<Snapshot, ParseError> {
    let mut lines = Lines::new(text);
    let header = format!("`flexnav-snapshot {FORMAT_VERSION}` (the format this flexnav reads)");
    let (n, version) = lines.take("flexnav-snapshot", &header)?;
    if version != FORMAT_VERSION.to_string() {
        return Err(error(n, &header, &format!("flexnav-snapshot {version}")));
    }
    let (ruleset, hash) = ruleset(&mut lines)?;
    let robot = match lines.peek() {
        Some("robot") => Some(path(lines.take("robot", "")?, "robot PATH")?),
        _ => None,
    };
    let (n, t) = lines.take("tolerance", "`tolerance T` (a number >= 0)")?;
    let tolerance = number(n, t, "the tolerance")?;
    if tolerance.is_nan() || tolerance < 0.0 {
        return Err(error(n, "a tolerance >= 0", t));
    }
    let (n, s) = lines.take("steps", "`steps N` (points per axis, at least 2)")?;
    // Slices are two-dimensional: at most GRID_MAX_POINTS points each.
    let steps = s
        .parse::<usize>()
        .ok()
        .filter(|&s| s >= 2 && crate::diff::grid_points(s, 2).is_some())
        .ok_or_else(|| error(n, "a whole number of steps, from 2 to 4096", s))?;
    let mut logs = Vec::new();
    while lines.peek() == Some("log") {
        logs.push(log(&mut lines)?);
    }
    let mut findings = Vec::new();
    while lines.peek() == Some("finding") {
        findings.push(finding(lines.take("finding", "")?)?);
    }
    let mut slices = Vec::new();
    while lines.peek() == Some("slice") {
        slices.push(slice(&mut lines)?);
    }
    lines.take(
        "end",
        "a `log`, `finding` or `slice` record in that order, or `end`",
    )?;
    if let Some(&(n, l)) = lines.lines.get(lines.next) {
        return Err(error(n, "nothing after `end`", l));
    }
    Ok(Snapshot {
        ruleset,
        hash,
        robot,
        tolerance,
        steps,
        logs,
        findings,
        slices,
    })
}

fn path((n, rest): (usize, &str), expected: &str) -> Result<String, ParseError> {
    if rest.is_empty() {
        return Err(error(n, expected, "nothing"));
    }
    Ok(rest.to_string())
}

fn ruleset(lines: &mut Lines) -> Result<(String, u64), ParseError> {
    let expected = "`ruleset fnv1a64:HEX PATH`";
    let (n, rest) = lines.take("ruleset", expected)?;
    let (hash, file) = rest.split_once(' ').unwrap_or((rest, ""));
    let hash = hash
        .strip_prefix("fnv1a64:")
        .and_then(|h| u64::from_str_radix(h, 16).ok())
        .ok_or_else(|| error(n, "`fnv1a64:` and 16 hex digits", hash))?;
    Ok((path((n, file.trim()), expected)?, hash))
}

fn log(lines: &mut Lines) -> Result<LogScores, ParseError> {
    let path = path(lines.take("log", "")?, "log PATH")?;
    let mut scores = Vec::new();
    while lines.peek() == Some("score") {
        let (n, rest) = lines.take("score", "")?;
        let mut words = rest.split_whitespace();
        let (Some(name), Some(v), None) = (words.next(), words.next(), words.next()) else {
            return Err(error(n, "`score NAME VALUE`", &format!("score {rest}")));
        };
        scores.push((name.to_string(), number(n, v, "the score")?));
    }
    Ok(LogScores { path, scores })
}

fn finding((n, rest): (usize, &str)) -> Result<Finding, ParseError> {
    let expected = "`finding LINE:COL SEVERITY: MESSAGE`";
    let (at, text) = rest.split_once(' ').unwrap_or((rest, ""));
    let located = at
        .split_once(':')
        .is_some_and(|(l, c)| l.parse::<usize>().is_ok() && c.parse::<usize>().is_ok());
    if !located || !text.contains(": ") {
        return Err(error(n, expected, &format!("finding {rest}")));
    }
    Ok(Finding {
        at: at.to_string(),
        text: text.trim().to_string(),
    })
}

fn slice(lines: &mut Lines) -> Result<Slice, ParseError> {
    let (n, head) = lines.take("slice", "")?;
    let words: Vec<&str> = head.split_whitespace().collect();
    let (output, x, y) = match words[..] {
        [o, x] => (o, x, None),
        [o, x, y] => (o, x, Some(y.to_string())),
        _ => return Err(error(n, "`slice OUTPUT X [Y]`", &format!("slice {head}"))),
    };
    let fixed = fixed(lines.take("fixed", "`fixed NAME=VALUE ...` (the other inputs)")?)?;
    let (n, xs) = lines.take("x", "`x VALUE ...` (the x axis)")?;
    let xs = numbers(n, xs, "an x value")?;
    if xs.is_empty() {
        return Err(error(n, "at least one x value", "x"));
    }
    let row = |(n, rest): (usize, &str)| -> Result<Vec<f64>, ParseError> {
        let v = numbers(n, rest, "an output value")?;
        if v.len() != xs.len() {
            let expected = format!("{} output values (one per x), got {}", xs.len(), v.len());
            return Err(error(n, &expected, rest));
        }
        Ok(v)
    };
    let (mut ys, mut values) = (Vec::new(), Vec::new());
    if y.is_some() {
        let expected = "`y VALUE: OUTPUT_VALUE ...` (a row of the slice)";
        loop {
            let (n, rest) = lines.take("y", expected)?;
            let (at, rest) = rest
                .split_once(':')
                .ok_or_else(|| error(n, expected, &format!("y {rest}")))?;
            ys.push(number(n, at.trim(), "the row's y")?);
            values.extend(row((n, rest))?);
            if lines.peek() != Some("y") {
                break;
            }
        }
    } else {
        values = row(lines.take("sweep", "`sweep OUTPUT_VALUE ...` (a 1-D slice)")?)?;
    }
    Ok(Slice {
        output: output.to_string(),
        x: x.to_string(),
        y,
        fixed,
        xs,
        ys,
        values,
    })
}

fn fixed((n, rest): (usize, &str)) -> Result<Vec<(String, f64)>, ParseError> {
    rest.split_whitespace()
        .map(|w| {
            let (name, v) = w.split_once('=').ok_or_else(|| error(n, "NAME=VALUE", w))?;
            Ok((
                name.to_string(),
                number(n, v, &format!("the value of {name}"))?,
            ))
        })
        .collect()
}
