//! The file's own line numbers for the csv crate's records.
//!
//! The csv crate skips blank lines, and the position it gives the first
//! record after them is the first blank line's (rust-csv issue 208), so
//! `eval --csv` counted records instead and named every line after a blank
//! one too early. The input is read through [`Counted`], which notes where
//! each line that is not empty starts; a record's line is that of the
//! first such line at or after the byte where the csv crate began reading
//! it. Lines end at `\n`, `\r\n` or a bare `\r`, as the csv crate and the
//! log reader end them.

use std::cell::RefCell;
use std::collections::VecDeque;
use std::io::Read;
use std::rc::Rc;

/// Where the lines that are not empty start, for the bytes read so far.
#[derive(Debug)]
pub struct LineIndex {
    /// Bytes read so far.
    offset: u64,
    /// The line of the next byte.
    line: usize,
    at_line_start: bool,
    after_cr: bool,
    /// The first byte and the number of each line that is not empty, from
    /// the last one asked about on.
    starts: VecDeque<(u64, usize)>,
}

impl Default for LineIndex {
    fn default() -> Self {
        LineIndex {
            offset: 0,
            line: 1,
            at_line_start: true,
            after_cr: false,
            starts: VecDeque::new(),
        }
    }
}

impl LineIndex {
    fn see(&mut self, bytes: &[u8]) {
        for &b in bytes {
            let crlf = std::mem::take(&mut self.after_cr) && b == b'\n';
            if b == b'\r' || (b == b'\n' && !crlf) {
                self.line += 1;
                self.at_line_start = true;
                self.after_cr = b == b'\r';
            } else if b != b'\n' && std::mem::take(&mut self.at_line_start) {
                self.starts.push_back((self.offset, self.line));
            }
            self.offset += 1;
        }
    }

    /// The line of a record the csv crate began reading at byte `at`: the
    /// first line at or after it that is not empty (the blank lines before
    /// a record are read with it). Asked in order of `at`, so the lines
    /// before it are forgotten.
    pub fn line_at(&mut self, at: u64) -> usize {
        while self.starts.front().is_some_and(|&(start, _)| start < at) {
            self.starts.pop_front();
        }
        self.starts.front().map_or(self.line, |&(_, line)| line)
    }
}

/// A reader that notes its lines in a shared [`LineIndex`].
pub struct Counted<R> {
    inner: R,
    index: Rc<RefCell<LineIndex>>,
}

impl<R: Read> Counted<R> {
    /// `inner`, and the index its lines go to.
    pub fn new(inner: R) -> (Self, Rc<RefCell<LineIndex>>) {
        let index = Rc::new(RefCell::new(LineIndex::default()));
        let counted = Counted {
            inner,
            index: Rc::clone(&index),
        };
        (counted, index)
    }
}

impl<R: Read> Read for Counted<R> {
    fn read(&mut self, buf: &mut [u8]) -> std::io::Result<usize> {
        let n = self.inner.read(buf)?;
        self.index.borrow_mut().see(&buf[..n]);
        Ok(n)
    }
}

#[cfg(test)]
mod tests {
    use super::Counted;

    /// Each record's line as the index gives it, read through the csv
    /// crate a few bytes at a time (so lines straddle reads).
    fn record_lines(text: &str) -> Vec<(String, usize)> {
        let trickle = Trickle(text.as_bytes());
        let (counted, index) = Counted::new(trickle);
        let mut csv = csv::ReaderBuilder::new()
            .has_headers(false)
            .flexible(true)
            .from_reader(counted);
        csv.records()
            .map(|r| {
                let r = r.expect("record");
                let at = r.position().expect("position").byte();
                (r[0].to_string(), index.borrow_mut().line_at(at))
            })
            .collect()
    }

    struct Trickle<'a>(&'a [u8]);

    impl std::io::Read for Trickle<'_> {
        fn read(&mut self, buf: &mut [u8]) -> std::io::Result<usize> {
            let n = buf.len().min(self.0.len()).min(3);
            buf[..n].copy_from_slice(&self.0[..n]);
            self.0 = &self.0[n..];
            Ok(n)
        }
    }

    /// Every record's first cell is the line it stands on.
    #[test]
    fn records_after_blank_lines_are_on_their_own_lines() {
        for text in [
            "1\n2\n\n\n5\n6\n\n8",
            "1\r\n\r\n3\r\n4\r\n\r\n\r\n7\r\n",
            "1\r\r3\r4\n\n6\r\n\r8\n",
            "\n\n3,a\n4,\"b\"\n\n6,\"c\n\nd\"\n\n10\n",
        ] {
            for (first, line) in record_lines(text) {
                assert_eq!(first.parse::<usize>().ok(), Some(line), "{text:?}");
            }
        }
    }
}
