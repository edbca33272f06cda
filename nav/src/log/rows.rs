//! A sensor log split into rows and cells, fast.
//!
//! Sensor logs are plain text: numbers, commas, and `\n` or `\r\n` at the
//! end of each line. Such a line is split here at its commas with
//! `memchr`, which costs a fraction of the csv crate's state machine (that
//! machine exists for quoting, and was a third of a replay's reading).
//!
//! The first line holding a quote, or a carriage return anywhere but just
//! before its `\n`, hands the input from that line on to the csv crate, so
//! every file is split as the csv crate splits it: the same cells, quoted
//! or not, the same skipped blank lines and the same byte-order mark at the
//! start. `tests` below and the `log_rows` fuzz target compare the two.
//!
//! Line numbers are the file's own, counted at each `\n`. After a hand-over
//! they are the csv crate's, which counts a row after a blank line, or each
//! row of a `\r\n` file, one line early.

use memchr::{memchr, memchr2, memchr_iter};
use std::io::{self, Chain, Cursor, Read};
use std::ops::Range;

/// Bytes read at a time; a longer line grows the buffer to hold it.
const CHUNK: usize = 64 * 1024;

const BOM: &[u8] = b"\xef\xbb\xbf";

/// The rows of a CSV input, one at a time (module docs).
pub struct Rows<R: Read> {
    mode: Mode<R>,
    /// The current row's cells, as ranges of its text.
    cells: Vec<Range<usize>>,
    /// The current row's line.
    line: usize,
    /// An I/O error ends the input: a reader that failed once is not asked
    /// again (the csv crate does the same).
    failed: bool,
}

impl<R: Read> std::fmt::Debug for Rows<R> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let mode = match self.mode {
            Mode::Plain(_) => "split here",
            Mode::Csv(_) => "split by the csv crate",
            Mode::Gone => "handing over",
        };
        f.debug_struct("Rows")
            .field("line", &self.line)
            .field("mode", &mode)
            .finish()
    }
}

enum Mode<R: Read> {
    Plain(Plain<R>),
    Csv(Box<Csv<R>>),
    /// Only while handing over.
    Gone,
}

/// The input split here, at newlines and commas.
struct Plain<R> {
    input: R,
    buf: Vec<u8>,
    /// The first byte not yet returned as part of a line.
    start: usize,
    /// Bytes before it hold no `\n` (so a refill does not scan them again).
    scanned: usize,
    end: usize,
    eof: bool,
    /// The line of the byte at `start`.
    next_line: usize,
    /// The current row's text.
    row: Range<usize>,
    /// Nothing has been returned yet: a byte-order mark may be stripped.
    at_file_start: bool,
}

/// The input from a hand-over on, split by the csv crate.
struct Csv<R: Read> {
    reader: csv::Reader<Chain<Cursor<Vec<u8>>, R>>,
    record: csv::ByteRecord,
    /// The record's cells joined by commas again, so a cell's place in it
    /// is its place in an unquoted line.
    text: Vec<u8>,
    /// Added to the csv crate's line numbers.
    line_offset: usize,
}

/// A line the fast split cannot take (module docs).
fn needs_csv(line: &[u8]) -> bool {
    memchr2(b'"', b'\r', line).is_some()
}

impl<R: Read> Rows<R> {
    /// Reads the header: its cells as text (a cell that is not UTF-8 is an
    /// error naming it) and its line.
    pub fn new(input: R) -> Result<(Self, Vec<String>), HeaderError> {
        let mut plain = Plain {
            input,
            buf: vec![0; CHUNK],
            start: 0,
            scanned: 0,
            end: 0,
            eof: false,
            next_line: 1,
            row: 0..0,
            at_file_start: true,
        };
        let mut rows = Rows {
            mode: Mode::Gone,
            cells: Vec::with_capacity(64),
            line: 1,
            failed: false,
        };
        loop {
            let Some(line) = plain.next_line().map_err(HeaderError::Io)? else {
                rows.mode = Mode::Plain(plain);
                return Ok((rows, Vec::new()));
            };
            if needs_csv(&plain.buf[line.clone()]) {
                let line_number = plain.next_line - 1;
                let csv = Csv::new(plain.rest_of_line(line), line_number, true);
                rows.mode = Mode::Csv(Box::new(csv));
                return rows.csv_header();
            }
            if line.is_empty() {
                continue;
            }
            plain.row = line;
            rows.line = plain.next_line - 1;
            split(&plain.buf[plain.row.clone()], &mut rows.cells);
            let names = header_names(&plain.buf[plain.row.clone()], &rows.cells)?;
            rows.mode = Mode::Plain(plain);
            return Ok((rows, names));
        }
    }

    fn csv_header(mut self) -> Result<(Self, Vec<String>), HeaderError> {
        let Mode::Csv(csv) = &mut self.mode else {
            unreachable!("called after the hand-over")
        };
        let header = csv.reader.headers().map_err(HeaderError::Csv)?;
        let names = header.iter().map(str::to_string).collect();
        Ok((self, names))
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
            match &mut self.mode {
                Mode::Plain(plain) => {
                    let Some(line) = plain.next_line()? else {
                        return Ok(false);
                    };
                    if needs_csv(&plain.buf[line.clone()]) {
                        self.hand_over(line);
                        continue;
                    }
                    if line.is_empty() {
                        continue;
                    }
                    self.line = plain.next_line - 1;
                    split(&plain.buf[line.clone()], &mut self.cells);
                    plain.row = line;
                    return Ok(true);
                }
                Mode::Csv(csv) => {
                    let more = csv.next_row(&mut self.cells).map_err(io::Error::from)?;
                    self.line = csv.line();
                    return Ok(more);
                }
                Mode::Gone => unreachable!("the hand-over is done"),
            }
        }
    }

    /// Gives the input from `line` (the line the fast split cannot take) on
    /// to the csv crate.
    fn hand_over(&mut self, line: Range<usize>) {
        let Mode::Plain(plain) = std::mem::replace(&mut self.mode, Mode::Gone) else {
            unreachable!("handed over twice")
        };
        // That line was counted already.
        let line_number = plain.next_line - 1;
        let csv = Csv::new(plain.rest_of_line(line), line_number, false);
        self.mode = Mode::Csv(Box::new(csv));
    }

    /// The current row's line.
    pub fn line(&self) -> usize {
        self.line
    }

    /// The line the next row can start on (for an error reading it).
    pub fn next_line(&self) -> usize {
        match &self.mode {
            Mode::Plain(plain) => plain.next_line,
            Mode::Csv(csv) => csv.line(),
            Mode::Gone => self.line,
        }
    }

    /// The current row's text (its cells with the commas between them).
    pub fn text(&self) -> &[u8] {
        match &self.mode {
            Mode::Plain(plain) => &plain.buf[plain.row.clone()],
            Mode::Csv(csv) => &csv.text,
            Mode::Gone => &[],
        }
    }

    /// How many cells the current row has.
    pub fn cell_count(&self) -> usize {
        self.cells.len()
    }

    /// Cell `i` of the current row, untrimmed.
    pub fn cell(&self, i: usize) -> Option<&[u8]> {
        let range = self.cells.get(i)?.clone();
        self.text().get(range)
    }

    /// Where cell `i` starts in its line, 1-based (exact for unquoted
    /// cells, which sensor logs are).
    pub fn position(&self, i: usize) -> Option<usize> {
        self.cells.get(i).map(|r| r.start + 1)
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

/// The header's cells as text.
fn header_names(line: &[u8], cells: &[Range<usize>]) -> Result<Vec<String>, HeaderError> {
    cells
        .iter()
        .enumerate()
        .map(|(i, cell)| {
            let bytes = &line[cell.clone()];
            String::from_utf8(bytes.to_vec()).map_err(|e| HeaderError::NotText {
                column: i + 1,
                position: cell.start + 1 + e.utf8_error().valid_up_to(),
            })
        })
        .collect()
}

/// Why the header could not be read.
#[derive(Debug)]
pub enum HeaderError {
    /// Reading failed.
    Io(io::Error),
    /// The csv crate, reading a quoted header, refused it.
    Csv(csv::Error),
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
            HeaderError::Csv(e) => write!(f, "{e}"),
            HeaderError::NotText { column, .. } => {
                write!(f, "header column {column} is not UTF-8 text")
            }
        }
    }
}

impl<R: Read> Plain<R> {
    /// The next line without its `\n` (and one `\r` before it), `None` at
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
        if self.at_file_start {
            self.at_file_start = false;
            if self.buf[line.clone()].starts_with(BOM) {
                line.start += BOM.len();
            }
        }
        if line.end > line.start && self.buf[line.end - 1] == b'\r' {
            line.end -= 1;
        }
        line
    }

    /// Reads more, first moving the unreturned bytes to the front (or
    /// growing the buffer when they fill it: one long line).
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

    /// The input from the start of `line` (just returned) on, for the csv
    /// crate. The first line of the file is given from byte 0, byte-order
    /// mark and all, as the csv crate reads a file. A later line that starts
    /// with the mark's bytes is given after a blank line (which the csv
    /// crate skips), so that they are not the first bytes it reads and it
    /// keeps them as the cell's, as it would have in the whole file.
    fn rest_of_line(self, line: Range<usize>) -> Chain<Cursor<Vec<u8>>, R> {
        let first = self.next_line == 2;
        let from = if first { 0 } else { line.start };
        let mark = !first && self.buf[from..self.end].starts_with(BOM);
        let mut buffered = Vec::with_capacity(self.end - from + 1);
        if mark {
            buffered.push(b'\n');
        }
        buffered.extend_from_slice(&self.buf[from..self.end]);
        Cursor::new(buffered).chain(self.input)
    }
}

impl<R: Read> Csv<R> {
    /// `line` is the file's line the input starts on; `header`: whether
    /// the csv crate reads the header too.
    fn new(rest: Chain<Cursor<Vec<u8>>, R>, line: usize, header: bool) -> Self {
        let reader = csv::ReaderBuilder::new()
            .flexible(true)
            .has_headers(header)
            .from_reader(rest);
        Csv {
            reader,
            record: csv::ByteRecord::new(),
            text: Vec::new(),
            // The csv crate counts from 1.
            line_offset: line - 1,
        }
    }

    fn line(&self) -> usize {
        self.record
            .position()
            .map_or_else(|| self.reader.position().line(), |p| p.line()) as usize
            + self.line_offset
    }

    fn next_row(&mut self, cells: &mut Vec<Range<usize>>) -> csv::Result<bool> {
        if !self.reader.read_byte_record(&mut self.record)? {
            return Ok(false);
        }
        self.text.clear();
        cells.clear();
        for (i, cell) in self.record.iter().enumerate() {
            if i > 0 {
                self.text.push(b',');
            }
            let start = self.text.len();
            self.text.extend_from_slice(cell);
            cells.push(start..self.text.len());
        }
        Ok(true)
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
        /// Each row's line (0 where the csv crate split it: its line
        /// numbers are not the file's) and cells.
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
        let (mut rows, header) = Rows::new(input).ok()?;
        let mut split = Split {
            header,
            rows: Vec::new(),
        };
        while rows.next_row().expect("no I/O error") {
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

    /// Whether `input`, read whole and a few bytes at a time, splits into
    /// the csv crate's header and cells, on lines that rise and lie in the
    /// file.
    pub fn against_csv_crate(input: &[u8], seed: usize) -> Result<(), String> {
        let expected = theirs(input);
        let newlines = input.iter().filter(|&&b| b == b'\n').count();
        for split in [ours(input), ours(Trickle(input, seed))] {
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
                return Err(format!("ours {split:?}, the csv crate's {expected:?}"));
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::check::{against_csv_crate, ours, theirs, Split, Trickle};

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

    #[test]
    fn a_line_longer_than_the_buffer_is_read_whole() {
        let long: String = (0..30_000).map(|i| format!("{i},")).collect();
        let input = format!("t,x\n{long}\n1,2\n");
        assert!(input.len() > 2 * super::CHUNK);
        for split in [ours(input.as_bytes()), ours(Trickle(input.as_bytes(), 0))] {
            let rows = rows(split);
            assert_eq!((rows.len(), rows[1].0), (2, 3));
            assert_eq!(rows[0].1.len(), 30_001);
        }
        assert_eq!(against_csv_crate(input.as_bytes(), 0), Ok(()));
        assert!(theirs(input.as_bytes()).is_some());
    }
}
