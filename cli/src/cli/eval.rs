//! `flexnav eval`: one input vector from `--set`, or a CSV of them.

use super::inputs::number;
use super::CliError;
use flexnav_engine::load::FisReading;
use flexnav_engine::{BatchScratch, Scratch, Table};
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
    let name = if path.as_os_str() == "-" {
        "<stdin>".to_string()
    } else {
        path.display().to_string()
    };
    let reader: Box<dyn Read> = if path.as_os_str() == "-" {
        Box::new(std::io::stdin())
    } else {
        Box::new(crate::cli::open_file(path)?)
    };
    let mut csv = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .from_reader(reader);
    let header = csv
        .headers()
        .map_err(|e| CliError::Invalid(format!("{name}:1: error: {e}")))?
        .clone();
    let sig = table.signature();
    let columns = bind_columns(table, &header).map_err(|e| prefix(&name, 1, e))?;
    let out = std::io::stdout();
    let mut out = std::io::BufWriter::new(out.lock());
    let write_err = |e: std::io::Error| {
        if e.kind() == std::io::ErrorKind::BrokenPipe {
            std::process::exit(0);
        }
        CliError::Usage(format!("<stdout>: error: {e}"))
    };
    let outputs_header: Vec<&str> = sig.outputs.iter().map(|p| p.name.as_str()).collect();
    writeln!(
        out,
        "{},{}",
        header.iter().collect::<Vec<_>>().join(","),
        outputs_header.join(",")
    )
    .map_err(write_err)?;
    // Rows go through `eval_batch` CHUNK at a time (in order, so a `hold`
    // output still sees the row before): the stream stays a stream, and a
    // bad row is reported after every good row before it has been written.
    const CHUNK: usize = 256;
    let (n_in, n_out) = (sig.inputs.len(), sig.outputs.len());
    let mut scratch = BatchScratch::new(table);
    let mut inputs: Vec<f64> = Vec::with_capacity(CHUNK * n_in);
    let mut outputs = vec![0.0; CHUNK * n_out];
    let mut records: Vec<csv::StringRecord> = Vec::with_capacity(CHUNK);
    let mut flush = |inputs: &mut Vec<f64>,
                     records: &mut Vec<csv::StringRecord>,
                     out: &mut dyn Write|
     -> Result<(), CliError> {
        let rows = records.len();
        table
            .eval_batch(inputs, &mut outputs[..rows * n_out], &mut scratch)
            .map_err(|e| CliError::Usage(format!("error: {e}")))?;
        for (record, values) in records.iter().zip(outputs.chunks(n_out)) {
            let values: Vec<String> = values.iter().map(|v| number(*v)).collect();
            writeln!(
                out,
                "{},{}",
                record.iter().collect::<Vec<_>>().join(","),
                values.join(",")
            )
            .map_err(write_err)?;
        }
        inputs.clear();
        records.clear();
        Ok(())
    };
    for (row, record) in csv.records().enumerate() {
        let line = row + 2;
        let parsed = record
            .map_err(|e| CliError::Invalid(format!("{name}:{line}: error: {e}")))
            .and_then(|record| {
                for (i, &col) in columns.iter().enumerate() {
                    let cell = record.get(col).unwrap_or("");
                    inputs.push(super::inputs::parse_number(cell).map_err(|why| {
                        CliError::Invalid(format!(
                            "{name}:{line}: error: column `{}`: {why}",
                            sig.inputs[i].name
                        ))
                    })?);
                }
                Ok(record)
            });
        match parsed {
            Ok(record) => records.push(record),
            Err(e) => {
                inputs.truncate(records.len() * n_in);
                flush(&mut inputs, &mut records, &mut out)?;
                return Err(e);
            }
        }
        if records.len() == CHUNK {
            flush(&mut inputs, &mut records, &mut out)?;
        }
    }
    flush(&mut inputs, &mut records, &mut out)?;
    out.flush().map_err(write_err)?;
    Ok(0)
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
