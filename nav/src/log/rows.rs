//! A sensor log split into rows and cells, fast.
//!
//! Sensor logs are plain text: numbers, commas, and `\n` or `\r\n` at the
//! end of each line. Such a line is split here at its commas with
//! `memchr`, which costs a fraction of the csv crate's state machine (that
//! machine exists for quoting, and was a third of a replay's reading).
//!
//! A line holding a quote, or a carriage return anywhere but just before
//! its `\n`, is read by that machine (`csv_core`, as the csv crate
//! configures it) from its first byte to the end of its record, which may
//! be lines later (a quoted newline); the lines after it are split here
//! again. So every file splits into the csv crate's cells, with the same
//! blank lines skipped and the same byte-order mark taken off the start:
//! `tests` below and the `log_rows` fuzz target compare the two.
//!
//! Line numbers are the file's own, counted at each `\n` (the csv crate's
//! count a row of a `\r\n` file, or after a blank line, a line early).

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
    /// The state machine for the lines the fast split cannot take (boxed:
    /// its tables are kilobytes, and a reader is moved between threads).
    csv: Box<Quoted>,
    /// An I/O error ends the input: a reader that failed once is not asked
    /// again (the csv crate does the same).
    failed: bool,
    /// Every record from here on is read by csv_core (see `next_line`).
    records_only: bool,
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
}

/// A record read by `csv_core`: its cells joined by commas again, so a
/// cell's place in the text is its place in an unquoted line.
struct Quoted {
    core: csv_core::Reader,
    fields: Vec<u8>,
    ends: Vec<usize>,
    text: Vec<u8>,
}

/// A line the fast split cannot take (module docs).
fn needs_csv(line: &[u8]) -> bool {
    memchr2(b'"', b'\r', line).is_some()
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
            records_only: false,
        };
        if !rows.next_row().map_err(HeaderError::Io)? {
            return Ok((rows, Vec::new()));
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
        if self.records_only {
            return self.read_quoted();
        }
        loop {
            let Some(line) = self.next_line()? else {
                return if self.records_only {
                    self.read_quoted()
                } else {
                    Ok(false)
                };
            };
            if line.is_empty() {
                continue;
            }
            if needs_csv(&self.buf[line.clone()]) {
                // The line is read again from its start, and counted as it
                // is read.
                self.start = line.start;
                self.scanned = line.start;
                self.next_line -= 1;
                return self.read_quoted();
            }
            self.line = self.next_line - 1;
            self.cells.clear();
            self.cells_current = false;
            self.row = Row::Plain(line);
            return Ok(true);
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

    /// The current row's text (its cells with the commas between them).
    pub fn text(&self) -> &[u8] {
        match &self.row {
            Row::Plain(range) => &self.buf[range.clone()],
            Row::Quoted => &self.csv.text,
        }
    }

    /// The current row's text when it is a plain line (no quote, no stray
    /// carriage return): its cells are exactly the text between its
    /// commas. `None` for a record read by `csv_core`.
    pub fn plain_text(&self) -> Option<&[u8]> {
        match &self.row {
            Row::Plain(range) => Some(&self.buf[range.clone()]),
            Row::Quoted => None,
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

    /// The next line without its `\n` (and one `\r\n` before it), `None` at
    /// the end of the input.
    fn next_line(&mut self) -> io::Result<Option<Range<usize>>> {
        loop {
            if let Some(i) = memchr(b'\n', &self.buf[self.scanned..self.end]) {
                let newline = self.scanned + i;
                let line = self.start..newline;
                self.start = newline + 1;
                self.scanned = self.start;
                return Ok(Some(self.take(line)));
            }
            self.scanned = self.end;
            if self.start == 0 && self.end == self.buf.len() && memchr(b'\r', &self.buf).is_some() {
                // A full buffer without a newline but with carriage
                // returns: lines that end in `\r` alone (as old Mac
                // software writes them), or a quoted cell that long.
                // Looking for a `\n` would hold the whole file; csv_core
                // reads the rest record by record instead.
                self.records_only = true;
                self.start = self.past_bom(0);
                return Ok(None);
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

    /// Steps over the line ends before a record (csv_core would skip them
    /// as empty records, but the record's line is where its first byte
    /// is); `false` at the end of the input.
    fn skip_line_ends(&mut self) -> io::Result<bool> {
        loop {
            if self.start == self.end {
                if self.eof {
                    return Ok(false);
                }
                self.fill()?;
                continue;
            }
            match self.buf[self.start] {
                b'\n' => self.next_line += 1,
                b'\r' => {}
                _ => return Ok(true),
            }
            self.start += 1;
            self.scanned = self.start;
        }
    }

    /// Reads the record starting at `start` with `csv_core`, as far as it
    /// goes, counting the lines it spans. `false` when the input holds no
    /// record after all.
    fn read_quoted(&mut self) -> io::Result<bool> {
        use csv_core::ReadRecordResult as Read;
        if !self.skip_line_ends()? {
            return Ok(false);
        }
        self.line = self.next_line;
        self.csv.start_record();
        let (mut out, mut ends) = (0, 0);
        loop {
            // csv_core takes no input for the end of the file.
            if self.start == self.end && !self.eof {
                self.fill()?;
                continue;
            }
            let input = &self.buf[self.start..self.end];
            let q = &mut self.csv;
            let (result, nin, nout, nend) =
                q.core
                    .read_record(input, &mut q.fields[out..], &mut q.ends[ends..]);
            self.next_line += memchr_iter(b'\n', &input[..nin]).count();
            self.start += nin;
            self.scanned = self.start;
            out += nout;
            ends += nend;
            match result {
                Read::InputEmpty => {}
                Read::OutputFull => q.fields.resize(q.fields.len() * 2, 0),
                Read::OutputEndsFull => q.ends.resize(q.ends.len() * 2, 0),
                Read::Record => break,
                Read::End => return Ok(false),
            }
        }
        self.csv.join(out, ends, &mut self.cells);
        self.cells_current = true;
        self.row = Row::Quoted;
        Ok(true)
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
}

impl std::fmt::Display for HeaderError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            HeaderError::Io(e) => write!(f, "{e}"),
            HeaderError::NotText { column, .. } => {
                write!(f, "header column {column} is not UTF-8 text")
            }
        }
    }
}

/// The splitter held against the csv crate: for this module's tests and
/// the `log_rows` fuzz target.
#[cfg(any(test, feature = "unstable"))]
pub mod check {
    use super::Rows;
    use std::io::{self, Read};

    /// A file's header and its rows, each with its line and cells.
    #[derive(Debug, Clone, PartialEq)]
    pub struct Split {
        /// The header's cells.
        pub header: Vec<String>,
        /// Each row's line (0 from the csv crate, whose line numbers are
        /// not the file's) and cells.
        pub rows: Vec<(usize, Vec<Vec<u8>>)>,
    }

    impl Split {
        fn without_lines(mut self) -> Self {
            self.rows.iter_mut().for_each(|(line, _)| *line = 0);
            self
        }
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
            rows.split();
            let cells = (0..rows.cell_count())
                .map(|i| rows.cell(i).expect("a cell").to_vec())
                .collect();
            split.rows.push((rows.line(), cells));
        }
        Some(split)
    }

    /// `input` split by the csv crate.
    pub fn theirs(input: &[u8]) -> Option<Split> {
        let mut reader = csv::ReaderBuilder::new().flexible(true).from_reader(input);
        let header = reader.headers().ok()?.iter().map(str::to_string).collect();
        let rows = reader
            .byte_records()
            .map(|r| {
                let cells = r
                    .expect("no I/O error")
                    .iter()
                    .map(<[u8]>::to_vec)
                    .collect();
                (0, cells)
            })
            .collect();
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
    /// into the csv crate's header and cells, on lines that rise and lie in
    /// the file.
    pub fn against_csv_crate(input: &[u8], seed: usize) -> Result<(), String> {
        let expected = theirs(input);
        let newlines = input.iter().filter(|&&b| b == b'\n').count();
        let small = 1 + seed % 24;
        for split in [
            ours(input),
            ours(Trickle(input, seed)),
            ours_with_buffer(input, small),
            ours_with_buffer(Trickle(input, seed), small),
        ] {
            if let Some(split) = &split {
                let lines: Vec<usize> = split.rows.iter().map(|(line, _)| *line).collect();
                if lines.windows(2).any(|w| w[0] > w[1])
                    || lines.iter().any(|&l| l == 0 || l > newlines + 1)
                {
                    return Err(format!("lines {lines:?} in {newlines} newlines"));
                }
            }
            let split = split.map(Split::without_lines);
            if split != expected {
                return Err(first_difference(split.as_ref(), expected.as_ref()));
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::check::{against_csv_crate, ours, Split, Trickle};

    fn rows(split: Option<Split>) -> Vec<(usize, Vec<Vec<u8>>)> {
        split.expect("a header").rows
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
            let lines: Vec<usize> = split.rows.iter().map(|(line, _)| *line).collect();
            assert_eq!(lines, [2, 4], "{:?}", String::from_utf8_lossy(input));
        }
    }

    #[test]
    fn after_a_quoted_row_the_csv_crate_splits_and_lines_still_count() {
        let input = b"t,x\n1,2\n\"3\",\"4\n4\"\n5,6\n";
        let expected: Vec<(usize, Vec<Vec<u8>>)> = vec![
            (2, vec![b"1".to_vec(), b"2".to_vec()]),
            (3, vec![b"3".to_vec(), b"4\n4".to_vec()]),
            (5, vec![b"5".to_vec(), b"6".to_vec()]),
        ];
        assert_eq!(rows(ours(&input[..])), expected);
    }

    /// Found by the `log_rows` fuzz target: a row starting with the
    /// byte-order mark's bytes, mid-file, that the csv crate must read.
    #[test]
    fn a_quoted_row_that_starts_like_a_byte_order_mark_keeps_the_lines_after_it() {
        let input = b"t,x\r\n\xef\xbb\xbf1\"2,3\r\n4,5\r\n6,7\n";
        let split = ours(&input[..]).expect("a header");
        let lines: Vec<usize> = split.rows.iter().map(|(line, _)| *line).collect();
        assert_eq!(lines, [2, 3, 4]);
        assert_eq!(split.rows[0].1[0], b"\xef\xbb\xbf1\"2");
        assert_eq!(against_csv_crate(input, 0), Ok(()));
    }

    #[test]
    fn lines_of_carriage_returns_are_blank_and_counted() {
        let split = ours(&b"t,x\n\r\r\n\r\n1,2\r\r3,4\n"[..]).expect("a header");
        let lines: Vec<usize> = split.rows.iter().map(|(line, _)| *line).collect();
        assert_eq!(lines, [4, 4]);
    }

    /// Lines ended by `\r` alone are records to the csv crate; they are
    /// read one by one, in a buffer that does not grow.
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
            assert_eq!(rows[0].1.len(), cells + 1);
        }
        assert_eq!(against_csv_crate(input.as_bytes(), 0), Ok(()));
    }
}
