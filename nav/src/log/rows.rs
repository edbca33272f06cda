//! A sensor log split into rows and cells, fast.
//!
//! Sensor logs are plain text: numbers, commas, and `\n` or `\r\n` at the
//! end of each line. Such a line is split here at its commas with
//! `memchr`, which costs a fraction of the csv crate's state machine (that
//! machine exists for quoting, and was a third of a replay's reading).
//!
//! A row is one line, always. A line ends at `\n`, `\r\n` or a `\r` alone
//! (as old Mac software writes them), and lines are numbered so, as an
//! editor numbers them. A line holding a quote is read by that machine
//! (`csv_core`, as the csv crate configures it) as the csv crate would read
//! that line alone, so its cells are the csv crate's. The csv crate lets a
//! quoted cell run on over line ends; a sensor log's cells are numbers and
//! never hold one, so a quote still open at the end of its line is a
//! damaged cell, not a record lines long: that line is refused, naming
//! where the quote opened ([`OpenQuote`]), and the next line is a row
//! again. (Read as the csv crate reads it, one stray quote swallowed every
//! row after it into one record.) Blank lines are skipped and a byte-order
//! mark is taken off the start of the file, as the csv crate does: `tests`
//! below and the `log_rows` fuzz target compare the two, line by line.

use memchr::{memchr, memchr2, memchr_iter};
use std::io::{self, Read};
use std::ops::Range;

/// Bytes read at a time; a longer line grows the buffer to hold it.
const CHUNK: usize = 256 * 1024;

const BOM: &[u8] = b"\xef\xbb\xbf";

/// The rows of a CSV input, one at a time (module docs).
pub struct Rows<R: Read> {
    input: R,
    buf: Vec<u8>,
    /// The first byte not yet read into a row.
    start: usize,
    /// Bytes before it hold no `\n` (so a refill does not scan them again).
    scanned: usize,
    /// Bytes from `start` to it hold no `\r`, once no `\n` is in sight
    /// (the same, for lines that end in `\r` alone).
    scanned_cr: usize,
    end: usize,
    eof: bool,
    /// The line of the byte at `start`.
    next_line: usize,
    /// Nothing has been read yet: a byte-order mark may be taken off.
    at_file_start: bool,
    /// The current row's text: a range of `buf`, or `quoted`.
    row: Row,
    /// The current row's cells, as ranges of its text, once
    /// [`Rows::split`] has found them.
    cells: Vec<Range<usize>>,
    /// Whether `cells` is the current row's: a plain line is split only
    /// when asked, since a reader that can take its numbers in one pass
    /// (`log::fast`) does not need its cells. Until then `cells` is empty,
    /// so a reader that forgot to ask sees a row of no cells (which every
    /// check refuses), not the row before's.
    cells_current: bool,
    /// The current row's line.
    line: usize,
    /// The state machine for the lines with a quote (boxed: its tables are
    /// kilobytes, and a reader is moved between threads).
    csv: Box<Quoted>,
    /// An I/O error ends the input: a reader that failed once is not asked
    /// again (the csv crate does the same).
    failed: bool,
}

impl<R: Read> std::fmt::Debug for Rows<R> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Rows")
            .field("line", &self.line)
            .field("cells", &self.cells.len())
            .finish()
    }
}

/// Where the current row's text is.
#[derive(Debug, Clone)]
enum Row {
    Plain(Range<usize>),
    Quoted,
    /// A line refused for a quote left open (module docs): no text, no
    /// cells.
    OpenQuote(OpenQuote),
}

/// A quoted cell that its line ends inside: where its quote opened.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct OpenQuote {
    /// The cell's index in its row, 0-based.
    pub cell: usize,
    /// The quote's byte column in its line, 1-based.
    pub position: usize,
}

/// A record read by `csv_core`: its cells joined by commas again, so a
/// cell's place in the text is its place in an unquoted line.
struct Quoted {
    core: csv_core::Reader,
    fields: Vec<u8>,
    ends: Vec<usize>,
    text: Vec<u8>,
}

impl<R: Read> Rows<R> {
    /// Reads the header: its cells as text (a cell that is not UTF-8 is an
    /// error naming it); an input without one has an empty header.
    pub fn new(input: R) -> Result<(Self, Vec<String>), HeaderError> {
        Self::with_buffer(input, CHUNK)
    }

    /// [`Rows::new`] with a buffer of `bytes` to start with: the check
    /// below reads with a few bytes, so that short inputs take every path
    /// a long log takes (refills, growth, lines of `\r` alone).
    fn with_buffer(input: R, bytes: usize) -> Result<(Self, Vec<String>), HeaderError> {
        let mut rows = Rows {
            input,
            buf: vec![0; bytes.max(1)],
            start: 0,
            scanned: 0,
            scanned_cr: 0,
            end: 0,
            eof: false,
            next_line: 1,
            at_file_start: true,
            row: Row::Plain(0..0),
            cells: Vec::with_capacity(64),
            cells_current: true,
            line: 1,
            csv: Box::new(Quoted {
                core: csv_core::Reader::new(),
                fields: vec![0; 1024],
                ends: vec![0; 64],
                text: Vec::new(),
            }),
            failed: false,
        };
        if !rows.next_row().map_err(HeaderError::Io)? {
            return Ok((rows, Vec::new()));
        }
        if let Some(open) = rows.open_quote() {
            return Err(HeaderError::OpenQuote(open));
        }
        rows.split();
        let names = (0..rows.cells.len())
            .map(|i| {
                let cell = rows.cell(i).unwrap_or_default();
                String::from_utf8(cell.to_vec()).map_err(|e| HeaderError::NotText {
                    column: i + 1,
                    position: rows.cells[i].start + 1 + e.utf8_error().valid_up_to(),
                })
            })
            .collect::<Result<_, _>>()?;
        Ok((rows, names))
    }

    /// Moves to the next row that is not blank; `false` at the end.
    pub fn next_row(&mut self) -> io::Result<bool> {
        if self.failed {
            return Ok(false);
        }
        let next = self.advance();
        self.failed = next.is_err();
        next
    }

    fn advance(&mut self) -> io::Result<bool> {
        loop {
            let Some(mut line) = self.next_line()? else {
                return Ok(false);
            };
            // One scan finds both rare bytes; a plain line has neither.
            let rare = memchr2(b'"', b'\r', &self.buf[line.clone()]).is_some();
            if rare {
                line = self.cut_at_carriage_return(line);
            }
            if line.is_empty() {
                continue;
            }
            self.line = self.next_line - 1;
            self.cells.clear();
            if rare && memchr(b'"', &self.buf[line.clone()]).is_some() {
                self.read_quoted(line);
            } else {
                self.cells_current = false;
                self.row = Row::Plain(line);
            }
            return Ok(true);
        }
    }

    /// A `\r` inside a line (its `\r\n`'s is off already) ends it there: it
    /// is a line end of its own, and the rest is the next line.
    fn cut_at_carriage_return(&mut self, line: Range<usize>) -> Range<usize> {
        match memchr(b'\r', &self.buf[line.clone()]) {
            Some(i) => {
                let cr = line.start + i;
                self.start = cr + 1;
                self.scanned = self.start;
                self.scanned_cr = self.start;
                line.start..cr
            }
            None => line,
        }
    }

    /// The current row's line.
    pub fn line(&self) -> usize {
        self.line
    }

    /// The line the next row can start on (for an error reading it).
    pub fn next_line_number(&self) -> usize {
        self.next_line
    }

    /// Where the current row's quote opened that its line ends inside:
    /// such a row has no cells, and is refused (module docs).
    pub fn open_quote(&self) -> Option<OpenQuote> {
        match self.row {
            Row::OpenQuote(open) => Some(open),
            _ => None,
        }
    }

    /// The current row's text (its cells with the commas between them).
    pub fn text(&self) -> &[u8] {
        match &self.row {
            Row::Plain(range) => &self.buf[range.clone()],
            Row::Quoted => &self.csv.text,
            Row::OpenQuote(_) => &[],
        }
    }

    /// The current row's text when it is a plain line (no quote): its
    /// cells are exactly the text between its commas. `None` for a line
    /// read by `csv_core`.
    pub fn plain_text(&self) -> Option<&[u8]> {
        match &self.row {
            Row::Plain(range) => Some(&self.buf[range.clone()]),
            _ => None,
        }
    }
    /// Finds the current row's cells, which [`Rows::cell`] and the other
    /// cell methods read (a row read by `csv_core` has them already).
    pub fn split(&mut self) {
        if let (false, Row::Plain(range)) = (self.cells_current, &self.row) {
            split(&self.buf[range.clone()], &mut self.cells);
        }
        self.cells_current = true;
    }

    /// How many cells the current row has (after [`Rows::split`]).
    pub fn cell_count(&self) -> usize {
        debug_assert!(self.cells_current, "cells read before the row was split");
        self.cells.len()
    }

    /// Cell `i` of the current row, untrimmed (after [`Rows::split`]).
    pub fn cell(&self, i: usize) -> Option<&[u8]> {
        debug_assert!(self.cells_current, "cells read before the row was split");
        let range = self.cells.get(i)?.clone();
        self.text().get(range)
    }

    /// Where cell `i` starts in its line, 1-based (exact for unquoted
    /// cells, which sensor logs are; after [`Rows::split`]).
    pub fn position(&self, i: usize) -> Option<usize> {
        debug_assert!(self.cells_current, "cells read before the row was split");
        self.cells.get(i).map(|r| r.start + 1)
    }

    /// The next line without its line end (`\n`, `\r\n` or `\r`; a `\r`
    /// inside a line found at its `\n` is cut at by `advance`), `None` at
    /// the end of the input.
    fn next_line(&mut self) -> io::Result<Option<Range<usize>>> {
        loop {
            if let Some(i) = memchr(b'\n', &self.buf[self.scanned..self.end]) {
                let newline = self.scanned + i;
                let line = self.start..newline;
                self.start = newline + 1;
                self.scanned = self.start;
                self.scanned_cr = self.start;
                return Ok(Some(self.take(line)));
            }
            self.scanned = self.end;
            // No `\n` in what is read: a `\r` ends a line once the byte
            // after it is known not to be `\n` (a file of `\r` lines is
            // read line by line, in a buffer that does not grow).
            let from = self.scanned_cr.max(self.start);
            self.scanned_cr = self.end;
            if let Some(i) = memchr(b'\r', &self.buf[from..self.end]) {
                let cr = from + i;
                if cr + 1 < self.end || self.eof {
                    let line = self.start..cr;
                    self.start = cr + 1;
                    self.scanned_cr = self.start;
                    return Ok(Some(self.take(line)));
                }
                self.scanned_cr = cr;
            }
            if self.eof {
                if self.start == self.end {
                    return Ok(None);
                }
                let line = self.start..self.end;
                self.start = self.end;
                return Ok(Some(self.take(line)));
            }
            self.fill()?;
        }
    }

    /// A line found: counted, its `\r` before the `\n` and a byte-order
    /// mark at the start of the file left out.
    fn take(&mut self, mut line: Range<usize>) -> Range<usize> {
        self.next_line += 1;
        line.start = self.past_bom(line.start).min(line.end);
        if line.end > line.start && self.buf[line.end - 1] == b'\r' {
            line.end -= 1;
        }
        line
    }

    /// Where the text starting at `at` begins once a byte-order mark at the
    /// start of the file is left out (the first call only).
    fn past_bom(&mut self, at: usize) -> usize {
        let first = std::mem::take(&mut self.at_file_start);
        if first && self.buf[at..self.end].starts_with(BOM) {
            at + BOM.len()
        } else {
            at
        }
    }

    /// Reads more, first moving the unread bytes to the front (or growing
    /// the buffer when they fill it: one long line).
    fn fill(&mut self) -> io::Result<()> {
        if self.start > 0 {
            self.buf.copy_within(self.start..self.end, 0);
            self.end -= self.start;
            self.scanned -= self.start;
            self.scanned_cr -= self.start;
            self.start = 0;
        }
        if self.end == self.buf.len() {
            self.buf.resize(self.buf.len() * 2, 0);
        }
        loop {
            match self.input.read(&mut self.buf[self.end..]) {
                Ok(0) => self.eof = true,
                Ok(n) => self.end += n,
                Err(e) if e.kind() == io::ErrorKind::Interrupted => continue,
                Err(e) => return Err(e),
            }
            return Ok(());
        }
    }

    /// Reads a line holding a quote with `csv_core`; a quoted cell still
    /// open at its end refuses the line (module docs).
    fn read_quoted(&mut self, line: Range<usize>) {
        let text = &self.buf[line];
        self.row = match self.csv.read_line(text) {
            Some((out, ends)) => {
                self.csv.join(out, ends, &mut self.cells);
                Row::Quoted
            }
            None => Row::OpenQuote(open_quote(text)),
        };
        self.cells_current = true;
    }
}

impl Quoted {
    /// A fresh machine that has read something already: the csv crate
    /// takes a byte-order mark off the start of the file only, which the
    /// fast split has done, so a record mid-file keeps its first bytes.
    fn start_record(&mut self) {
        self.core.reset();
        let _ = self
            .core
            .read_record(b"\n", &mut self.fields, &mut self.ends);
    }

    /// `line` (no line end in it) as one record, then its end: the bytes
    /// and the field ends written, or `None` when a quoted cell takes the
    /// line end in (its quote is left open).
    fn read_line(&mut self, line: &[u8]) -> Option<(usize, usize)> {
        use csv_core::ReadRecordResult as Read;
        self.start_record();
        let (mut input, mut line_end_fed) = (line, false);
        let (mut out, mut ends) = (0, 0);
        loop {
            let (result, nin, nout, nend) =
                self.core
                    .read_record(input, &mut self.fields[out..], &mut self.ends[ends..]);
            input = &input[nin..];
            out += nout;
            ends += nend;
            match result {
                Read::InputEmpty if !line_end_fed => (input, line_end_fed) = (b"\n", true),
                Read::InputEmpty | Read::End => return None,
                Read::OutputFull => self.fields.resize(self.fields.len() * 2, 0),
                Read::OutputEndsFull => self.ends.resize(self.ends.len() * 2, 0),
                Read::Record => return Some((out, ends)),
            }
        }
    }

    /// The fields read (`out` bytes, `ends` of them) as one comma-joined
    /// text and its cells.
    fn join(&mut self, out: usize, ends: usize, cells: &mut Vec<Range<usize>>) {
        self.text.clear();
        cells.clear();
        let mut field_start = 0;
        for (i, &end) in self.ends[..ends].iter().enumerate() {
            if i > 0 {
                self.text.push(b',');
            }
            let start = self.text.len();
            self.text
                .extend_from_slice(&self.fields[field_start..end.min(out)]);
            cells.push(start..self.text.len());
            field_start = end;
        }
    }
}

/// Where the quote opened that is still open at the end of `line`, by the
/// csv crate's rules: a quote opens a cell only as its first byte, `""`
/// inside is a quote, and the next lone quote closes it (what follows, up
/// to a comma, is the cell's too).
fn open_quote(line: &[u8]) -> OpenQuote {
    let (mut cell, mut at_cell_start, mut open) = (0, true, None);
    let mut bytes = line.iter().enumerate().peekable();
    while let Some((i, &b)) = bytes.next() {
        match (open, b) {
            (Some(_), b'"') if bytes.next_if(|(_, &n)| n == b'"').is_none() => open = None,
            (Some(_), _) => {}
            (None, b'"') if at_cell_start => open = Some(i),
            (None, b',') => cell += 1,
            (None, _) => {}
        }
        at_cell_start = open.is_none() && b == b',';
    }
    // csv_core found the quote open, so the scan does; a line without
    // one would have no place to name but its start.
    let position = open.map_or(1, |i| i + 1);
    OpenQuote { cell, position }
}

/// Cells at the commas of `line`.
fn split(line: &[u8], cells: &mut Vec<Range<usize>>) {
    cells.clear();
    let mut start = 0;
    for comma in memchr_iter(b',', line) {
        cells.push(start..comma);
        start = comma + 1;
    }
    cells.push(start..line.len());
}

/// Why the header could not be read.
#[derive(Debug)]
pub enum HeaderError {
    /// Reading failed.
    Io(io::Error),
    /// A header cell is not UTF-8.
    NotText {
        /// Its column, 1-based.
        column: usize,
        /// Its first byte that is not UTF-8, 1-based in the line.
        position: usize,
    },
    /// The header's line ends inside a quoted cell.
    OpenQuote(OpenQuote),
}

impl std::fmt::Display for HeaderError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            HeaderError::Io(e) => write!(f, "{e}"),
            HeaderError::NotText { column, .. } => {
                write!(f, "header column {column} is not UTF-8 text")
            }
            HeaderError::OpenQuote(open) => {
                write!(f, "header column {}: {}", open.cell + 1, OPEN_QUOTE)
            }
        }
    }
}

/// Why a line with a quote left open is refused (module docs).
pub const OPEN_QUOTE: &str =
    "a quote opens a cell that its line ends inside (a log's cells hold no line breaks)";

/// The splitter held against the csv crate: for this module's tests and
/// the `log_rows` fuzz target.
#[cfg(any(test, feature = "unstable"))]
pub mod check {
    use super::Rows;
    use std::io::{self, Read};

    /// A row's cells, or the cell (0-based) whose quote its line ends in.
    pub type Cells = Result<Vec<Vec<u8>>, usize>;

    /// A file's header and its rows, each with its line and cells.
    #[derive(Debug, Clone, PartialEq)]
    pub struct Split {
        /// The header's cells.
        pub header: Vec<String>,
        /// Each row's line and cells.
        pub rows: Vec<(usize, Cells)>,
    }

    /// A reader handing out one to seven bytes per call, as a pipe may.
    #[derive(Debug)]
    pub struct Trickle<'a>(pub &'a [u8], pub usize);

    impl Read for Trickle<'_> {
        fn read(&mut self, buf: &mut [u8]) -> io::Result<usize> {
            self.1 = self.1 % 7 + 1;
            let n = self.1.min(buf.len()).min(self.0.len());
            buf[..n].copy_from_slice(&self.0[..n]);
            self.0 = &self.0[n..];
            Ok(n)
        }
    }

    /// `input` split here; `None` when it has no readable header.
    pub fn ours(input: impl Read) -> Option<Split> {
        ours_with_buffer(input, super::CHUNK)
    }

    /// [`ours`], starting with a buffer of `bytes`.
    pub fn ours_with_buffer(input: impl Read, bytes: usize) -> Option<Split> {
        let (mut rows, header) = Rows::with_buffer(input, bytes).ok()?;
        let mut split = Split {
            header,
            rows: Vec::new(),
        };
        while rows.next_row().expect("no I/O error") {
            let cells = match rows.open_quote() {
                Some(open) => Err(open.cell),
                None => {
                    rows.split();
                    Ok((0..rows.cell_count())
                        .map(|i| rows.cell(i).expect("a cell").to_vec())
                        .collect())
                }
            };
            split.rows.push((rows.line(), cells));
        }
        Some(split)
    }

    /// The lines of `input` and their numbers, each without its line end
    /// (`\n`, `\r\n` or `\r`): the plain reading the splitter streams.
    pub fn lines(input: &[u8]) -> Vec<(usize, &[u8])> {
        let mut lines = Vec::new();
        let (mut start, mut i) = (0, 0);
        while i < input.len() {
            if matches!(input[i], b'\n' | b'\r') {
                lines.push((lines.len() + 1, &input[start..i]));
                if input[i] == b'\r' && input.get(i + 1) == Some(&b'\n') {
                    i += 1;
                }
                start = i + 1;
            }
            i += 1;
        }
        if start < input.len() {
            lines.push((lines.len() + 1, &input[start..]));
        }
        lines
    }

    /// One line read alone by the csv crate, its line end after it: a
    /// cell that takes that line end in is one whose quote is left open.
    /// A blank line before it is skipped, and keeps a byte-order mark at
    /// its start (the csv crate takes one off the start of its input).
    fn their_cells(line: &[u8]) -> Cells {
        let text = [b"\n", line, b"\n"].concat();
        let mut reader = csv::ReaderBuilder::new()
            .has_headers(false)
            .flexible(true)
            .from_reader(&text[..]);
        let record = reader
            .byte_records()
            .next()
            .expect("a line that is not blank is a record")
            .expect("no I/O error");
        let cells: Vec<Vec<u8>> = record.iter().map(<[u8]>::to_vec).collect();
        match cells.iter().position(|c| c.contains(&b'\n')) {
            Some(open) => Err(open),
            None => Ok(cells),
        }
    }

    /// `input` split line by line by the csv crate: a byte-order mark off
    /// the start, blank lines skipped, the first line the header.
    pub fn theirs(input: &[u8]) -> Option<Split> {
        let input = input.strip_prefix(super::BOM).unwrap_or(input);
        let lines = lines(input);
        let mut lines = lines.into_iter().filter(|(_, l)| !l.is_empty());
        let header = match lines.next() {
            None => Vec::new(),
            Some((_, line)) => their_cells(line)
                .ok()?
                .into_iter()
                .map(String::from_utf8)
                .collect::<Result<_, _>>()
                .ok()?,
        };
        let rows = lines.map(|(n, line)| (n, their_cells(line))).collect();
        Some(Split { header, rows })
    }

    /// Where two splits part, briefly (a whole file's rows are too many to
    /// print).
    fn first_difference(ours: Option<&Split>, theirs: Option<&Split>) -> String {
        let (Some(ours), Some(theirs)) = (ours, theirs) else {
            return format!(
                "a header here: {}, by the csv crate: {}",
                ours.is_some(),
                theirs.is_some()
            );
        };
        if ours.header != theirs.header {
            return format!(
                "header {:?}, the csv crate's {:?}",
                ours.header, theirs.header
            );
        }
        let at = ours
            .rows
            .iter()
            .zip(&theirs.rows)
            .position(|(a, b)| a != b)
            .unwrap_or(ours.rows.len().min(theirs.rows.len()));
        format!(
            "{} rows, the csv crate's {}; row {at}: {:?}, the csv crate's {:?}",
            ours.rows.len(),
            theirs.rows.len(),
            ours.rows.get(at),
            theirs.rows.get(at)
        )
    }

    /// Whether `input`, read whole and a few bytes at a time, into the
    /// usual buffer and into one of a few bytes (chosen by `seed`), splits
    /// into the csv crate's header and cells line by line, on the same
    /// lines, with the same lines refused for a quote left open.
    pub fn against_csv_crate(input: &[u8], seed: usize) -> Result<(), String> {
        let expected = theirs(input);
        let small = 1 + seed % 24;
        for split in [
            ours(input),
            ours(Trickle(input, seed)),
            ours_with_buffer(input, small),
            ours_with_buffer(Trickle(input, seed), small),
        ] {
            if split != expected {
                return Err(first_difference(split.as_ref(), expected.as_ref()));
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::check::{against_csv_crate, ours, Cells, Split, Trickle};

    fn rows(split: Option<Split>) -> Vec<(usize, Cells)> {
        split.expect("a header").rows
    }

    fn lines_of(input: &[u8]) -> Vec<usize> {
        rows(ours(input)).iter().map(|(line, _)| *line).collect()
    }

    fn cells(cells: &[&str]) -> Cells {
        Ok(cells.iter().map(|c| c.as_bytes().to_vec()).collect())
    }

    #[test]
    fn every_input_splits_into_the_csv_crates_cells() {
        // The bytes that steer a CSV parser, and some that do not.
        let alphabet = b"a1,,\"\r\n\n \xef\xbb\xbf\xff";
        let mut state: u64 = 0x2545_F491_4F6C_DD1D;
        for case in 0..10_000 {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            let len = (state % 48) as usize;
            let input: Vec<u8> = (0..len)
                .map(|k| alphabet[((state >> (k % 56)) as usize + k * 7) % alphabet.len()])
                .collect();
            if let Err(e) = against_csv_crate(&input, case) {
                panic!("{:?}: {e}", String::from_utf8_lossy(&input));
            }
        }
    }

    #[test]
    fn a_plain_files_rows_carry_their_own_line_numbers() {
        for input in [
            &b"t,x\n1,2\n\n3,4\n"[..],
            b"t,x\r\n1,2\r\n\r\n3,4\r\n",
            b"\xef\xbb\xbft,x\n1,2\n\n3,4",
        ] {
            let split = ours(input).expect("a header");
            assert_eq!(split.header, ["t", "x"]);
            assert_eq!(
                lines_of(input),
                [2, 4],
                "{:?}",
                String::from_utf8_lossy(input)
            );
        }
    }

    /// A stray quote used to open a cell that ran to the end of the file:
    /// every row after it was one record, dropped as one bad row.
    #[test]
    fn a_quote_left_open_refuses_its_line_and_the_next_line_is_a_row_again() {
        let input = b"t,x\n1,2\n\"3,4\n5,6\n7,\"8\n\"9\",\"1\"\"0\"\n";
        assert_eq!(
            rows(ours(&input[..])),
            [
                (2, cells(&["1", "2"])),
                (3, Err(0)),
                (4, cells(&["5", "6"])),
                (5, Err(1)),
                (6, cells(&["9", "1\"0"])),
            ]
        );
        assert_eq!(against_csv_crate(input, 0), Ok(()));
    }

    #[test]
    fn an_open_quote_is_named_where_it_opened() {
        for (line, cell, position) in [
            ("\"3,4", 0, 1),
            ("1,\"2", 1, 3),
            ("\"a\"\"b", 0, 1),
            ("\"a\"b,\"c", 1, 6),
            ("a\"b,\"c,d", 1, 5),
        ] {
            let input = format!("t,x\n{line}\n");
            let (mut reader, _) = super::Rows::new(input.as_bytes()).expect("a header");
            assert!(reader.next_row().expect("no I/O error"));
            let open = super::OpenQuote { cell, position };
            assert_eq!(reader.open_quote(), Some(open), "{line}");
            assert_eq!(reader.text(), b"");
        }
    }

    /// Found by the `log_rows` fuzz target: a row starting with the
    /// byte-order mark's bytes, mid-file, that the csv crate must read.
    #[test]
    fn a_quoted_row_that_starts_like_a_byte_order_mark_keeps_the_lines_after_it() {
        let input = b"t,x\r\n\xef\xbb\xbf1\"2,3\r\n4,5\r\n6,7\n";
        let split = ours(&input[..]).expect("a header");
        assert_eq!(lines_of(input), [2, 3, 4]);
        assert_eq!(split.rows[0].1, cells(&["\u{feff}1\"2", "3"]));
        assert_eq!(against_csv_crate(input, 0), Ok(()));
    }

    /// A `\r` alone ends a line as `\n` and `\r\n` do, and is counted so.
    #[test]
    fn lines_of_carriage_returns_are_blank_and_counted() {
        assert_eq!(lines_of(b"t,x\n\r\r\n\r\n1,2\r\r3,4\n"), [5, 7]);
        assert_eq!(lines_of(b"t,x\r1,2\r3,\"4\"\r\r5,6"), [2, 3, 5]);
    }

    /// Lines ended by `\r` alone are read one by one, in a buffer that
    /// does not grow, each on its own line number.
    #[test]
    fn a_file_of_carriage_return_lines_streams() {
        let count = super::CHUNK / 2;
        let rows: String = (0..count).map(|i| format!("{i},{}\r", i * 2)).collect();
        let input = format!("\u{feff}t,x\r{rows}");
        assert!(input.len() > 3 * super::CHUNK);
        let (mut reader, header) = super::Rows::new(input.as_bytes()).expect("a header");
        assert_eq!(header, ["t", "x"]);
        let mut n = 0;
        while reader.next_row().expect("no I/O error") {
            reader.split();
            assert_eq!(reader.cell(0), Some(n.to_string().as_bytes()));
            assert_eq!(reader.line(), n + 2);
            n += 1;
        }
        assert_eq!(n, count);
        assert_eq!(reader.buf.len(), super::CHUNK);
        assert_eq!(against_csv_crate(input.as_bytes(), 3), Ok(()));
    }

    #[test]
    fn a_line_longer_than_the_buffer_is_read_whole() {
        let cells = super::CHUNK / 2;
        let long: String = (0..cells).map(|i| format!("{i},")).collect();
        let input = format!("t,x\n{long}\n1,2\n");
        assert!(input.len() > 2 * super::CHUNK);
        for split in [ours(input.as_bytes()), ours(Trickle(input.as_bytes(), 0))] {
            let rows = rows(split);
            assert_eq!((rows.len(), rows[1].0), (2, 3));
            assert_eq!(rows[0].1.as_ref().map(Vec::len), Ok(cells + 1));
        }
        assert_eq!(against_csv_crate(input.as_bytes(), 0), Ok(()));
    }
}
