//! `flexnav eval`: one input vector from `--set`, or a CSV of them.

use super::csv_lines::{Counted, LineIndex};
use super::inputs::number;
use super::CliError;
use flexnav_engine::load::FisReading;
use flexnav_engine::{BatchScratch, Scratch, Table};
use std::cell::RefCell;
use std::io::{Read, Write};
use std::path::Path;

pub fn run(
    file: &Path,
    sets: &[String],
    csv: Option<&Path>,
    trace: bool,
    reading: FisReading,
) -> Result<u8, CliError> {
    let loaded = super::builtin::load_rules_as(file, reading)?;
    let table = &loaded.table;
    match csv {
        Some(path) => eval_csv(table, path),
        None => eval_set(table, sets, trace.then_some(loaded.source.as_str())),
    }
}

/// Says which `--set` values lie outside their input's range, and what
/// the evaluation does with them.
fn warn_out_of_range(table: &Table, inputs: &[f64]) {
    let sig = table.signature();
    for (p, &x) in sig.inputs.iter().zip(inputs) {
        if x < p.min || x > p.max {
            let what = if p.clamp {
                format!("clamped to {}", number(x.clamp(p.min, p.max)))
            } else {
                "evaluated as given (the input does not clamp)".to_string()
            };
            eprintln!(
                "warning: --set {}={} is outside its range [{}, {}]; {what}",
                p.name,
                number(x),
                number(p.min),
                number(p.max)
            );
        }
    }
}

/// `trace` holds the rule file's text when the rules are to be explained.
fn eval_set(table: &Table, sets: &[String], trace: Option<&str>) -> Result<u8, CliError> {
    let sig = table.signature();
    let inputs = super::inputs::every_input(table, sets)?;
    warn_out_of_range(table, &inputs);
    let mut outputs = vec![0.0; sig.outputs.len()];
    table
        .eval(&inputs, &mut outputs, &mut Scratch::new(table))
        .map_err(|e| CliError::Usage(format!("error: {e}")))?;
    for (port, v) in sig.outputs.iter().zip(&outputs) {
        outln!("{}={}", port.name, number(*v));
    }
    if let Some(source) = trace {
        print_trace(table, source, &inputs)?;
    }
    Ok(0)
}

/// Each input's term degrees, each rule's degree with its text as written,
/// and each output's term activations: MATLAB's rule viewer, as text.
fn print_trace(table: &Table, source: &str, inputs: &[f64]) -> Result<(), CliError> {
    let trace = table
        .trace(inputs)
        .map_err(|e| CliError::Usage(format!("error: {e}")))?;
    for i in &trace.inputs {
        outln!("# {} = {}", i.name, number(i.value));
        for (term, degree) in &i.term_degrees {
            outln!("{}.{}={}", i.name, term, number(*degree));
        }
    }
    outln!("# rules");
    for (k, r) in trace.rules.iter().enumerate() {
        let span = table.rule_span(flexnav_engine::RuleId(k as u32));
        // A rule is one line; its span may run on over a comment after it.
        let text = source.get(span.start..span.end).unwrap_or("");
        let text = text.lines().next().unwrap_or("").trim();
        outln!("{}={}  # {text}", r.label, number(r.degree));
    }
    for o in &trace.outputs {
        outln!("# {}", o.name);
        for (term, degree) in &o.term_degrees {
            outln!("{}.{}={}", o.name, term, number(*degree));
        }
    }
    Ok(())
}

fn eval_csv(table: &Table, path: &Path) -> Result<u8, CliError> {
    let (name, reader) = csv_input(path)?;
    let (counted, lines) = Counted::new(reader);
    let mut csv = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .from_reader(counted);
    let header = csv
        .headers()
        .map_err(|e| csv_error(&name, &lines, &e))?
        .clone();
    let header_line = lines.borrow_mut().line_at(0);
    let columns = bind_columns(table, &header).map_err(|e| prefix(&name, header_line, e))?;
    let mut out = std::io::BufWriter::new(std::io::stdout().lock());
    let outputs: Vec<&str> = table
        .signature()
        .outputs
        .iter()
        .map(|p| p.name.as_str())
        .collect();
    let header = header.iter().collect::<Vec<_>>().join(",");
    writeln!(out, "{header},{}", outputs.join(",")).map_err(write_err)?;
    let mut batch = Batch::new(table, columns);
    for record in csv.records() {
        let pushed = record
            .map_err(|e| csv_error(&name, &lines, &e))
            .and_then(|r| {
                let at = r.position().map_or(0, csv::Position::byte);
                let line = lines.borrow_mut().line_at(at);
                batch
                    .push(r)
                    .map_err(|why| CliError::Invalid(format!("{name}:{line}: error: {why}")))
            });
        if let Err(e) = pushed {
            // Every good row before the bad one is written first.
            batch.flush(&mut out)?;
            return Err(e);
        }
        if batch.is_full() {
            batch.flush(&mut out)?;
        }
    }
    batch.flush(&mut out)?;
    out.flush().map_err(write_err)?;
    Ok(0)
}

/// The CSV's name in messages, and its bytes.
fn csv_input(path: &Path) -> Result<(String, Box<dyn Read>), CliError> {
    let name = crate::cli::shown_input(path);
    if path.as_os_str() == "-" {
        return Ok((name, Box::new(std::io::stdin())));
    }
    Ok((name, Box::new(crate::cli::open_file(path)?)))
}

/// A record the csv crate refused, at its line in the file: its own
/// message names the line it counted, which skips blank lines.
fn csv_error(name: &str, lines: &RefCell<LineIndex>, e: &csv::Error) -> CliError {
    let line = lines
        .borrow_mut()
        .line_at(e.position().map_or(0, csv::Position::byte));
    match e.kind() {
        csv::ErrorKind::Io(e) => CliError::Usage(format!("{name}: error: cannot read: {e}")),
        csv::ErrorKind::UnequalLengths {
            expected_len, len, ..
        } => CliError::Invalid(format!(
            "{name}:{line}: error: the row has {len} cell(s) and the header {expected_len}"
        )),
        csv::ErrorKind::Utf8 { err, .. } => CliError::Invalid(format!(
            "{name}:{line}: error: cell {} is not UTF-8 text",
            err.field() + 1
        )),
        _ => CliError::Invalid(format!("{name}:{line}: error: {e}")),
    }
}

/// A write to stdout that failed ([`crate::cli::write_error`]).
fn write_err(e: std::io::Error) -> CliError {
    crate::cli::write_error("<stdout>", e)
}

/// Rows go through `eval_batch` CHUNK at a time (in order, so a `hold`
/// output still sees the row before): the stream stays a stream, and a
/// bad row is reported after every good row before it has been written.
const CHUNK: usize = 256;

/// The rows read and not yet evaluated.
struct Batch<'a> {
    table: &'a Table,
    /// Each input's CSV column.
    columns: Vec<usize>,
    scratch: BatchScratch,
    inputs: Vec<f64>,
    outputs: Vec<f64>,
    records: Vec<csv::StringRecord>,
}

impl<'a> Batch<'a> {
    fn new(table: &'a Table, columns: Vec<usize>) -> Self {
        let sig = table.signature();
        Batch {
            table,
            scratch: BatchScratch::new(table),
            inputs: Vec::with_capacity(CHUNK * columns.len()),
            outputs: vec![0.0; CHUNK * sig.outputs.len()],
            records: Vec::with_capacity(CHUNK),
            columns,
        }
    }

    /// Takes a row, or says what is wrong with it (and takes nothing).
    fn push(&mut self, record: csv::StringRecord) -> Result<(), String> {
        let sig = self.table.signature();
        let kept = self.inputs.len();
        for (port, &col) in sig.inputs.iter().zip(&self.columns) {
            let cell = record.get(col).unwrap_or("");
            match super::inputs::parse_number(cell) {
                Ok(v) => self.inputs.push(v),
                Err(why) => {
                    self.inputs.truncate(kept);
                    return Err(format!("column `{}`: {why}", port.name));
                }
            }
        }
        self.records.push(record);
        Ok(())
    }

    fn is_full(&self) -> bool {
        self.records.len() == CHUNK
    }

    /// Evaluates the rows held and writes them with their outputs.
    fn flush(&mut self, out: &mut impl Write) -> Result<(), CliError> {
        let n_out = self.table.signature().outputs.len();
        let outputs = &mut self.outputs[..self.records.len() * n_out];
        self.table
            .eval_batch(&self.inputs, outputs, &mut self.scratch)
            .map_err(|e| CliError::Usage(format!("error: {e}")))?;
        for (k, record) in self.records.iter().enumerate() {
            let row = &outputs[k * n_out..(k + 1) * n_out];
            let values: Vec<String> = row.iter().map(|v| number(*v)).collect();
            let cells = record.iter().collect::<Vec<_>>().join(",");
            writeln!(out, "{cells},{}", values.join(",")).map_err(write_err)?;
        }
        self.inputs.clear();
        self.records.clear();
        Ok(())
    }
}

fn prefix(name: &str, line: usize, e: CliError) -> CliError {
    match e {
        CliError::Usage(m) | CliError::Invalid(m) => {
            CliError::Invalid(format!("{name}:{line}: {m}"))
        }
    }
}

/// For each input, the CSV column holding it. Every column must be an input.
/// Each input's column. Columns that are no input are passed through to
/// the output as they are (a log's other columns stay beside the results),
/// and named on stderr, so a misspelt input is not silently ignored.
fn bind_columns(table: &Table, header: &csv::StringRecord) -> Result<Vec<usize>, CliError> {
    refuse_duplicates(header)?;
    let sig = table.signature();
    let extra: Vec<&str> = header.iter().filter(|h| sig.input(h).is_none()).collect();
    if !extra.is_empty() {
        let inputs: Vec<&str> = sig.inputs.iter().map(|p| p.name.as_str()).collect();
        eprintln!(
            "note: column(s) {} are no input ({}); passed through unevaluated",
            extra.join(", "),
            inputs.join(", ")
        );
    }
    sig.inputs
        .iter()
        .map(|p| {
            header.iter().position(|h| h == p.name).ok_or_else(|| {
                let hint = flexnav_grammar::did_you_mean(&p.name, extra.iter().copied())
                    .map_or(String::new(), |s| format!(" (is `{s}` it, misspelt?)"));
                CliError::Invalid(format!(
                    "error: the header has no column for input `{}`{hint}",
                    p.name
                ))
            })
        })
        .collect()
}

/// A column named twice: only the first would be read as the input, and
/// the other passed through beside it unread, in silence.
fn refuse_duplicates(header: &csv::StringRecord) -> Result<(), CliError> {
    let names: Vec<&str> = header.iter().collect();
    let twice: Vec<String> = names
        .iter()
        .enumerate()
        .filter(|(_, n)| !n.is_empty())
        .filter_map(|(j, name)| {
            let i = names[..j].iter().position(|n| n == name)?;
            Some(format!(
                "`{name}` is both column {} and column {}",
                i + 1,
                j + 1
            ))
        })
        .collect();
    if twice.is_empty() {
        return Ok(());
    }
    Err(CliError::Invalid(format!(
        "error: duplicate column: {}",
        twice.join("; ")
    )))
}
