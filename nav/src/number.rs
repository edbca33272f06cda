//! Numbers in and out of the CSV files, fast: `fast-float2` parses a cell,
//! `zmij` finds the shortest digits that read back to the same `f64`.
//!
//! The text written is laid out as `format!("{v}")` lays it out (fixed
//! notation, no exponent, `-0` and `1` rather than `-0.0` and `1.0`), with
//! as many digits, and reads back to the same `f64`. Where two spellings of
//! that length both read back (a tie in the last digit: about one number
//! in 400 at a trajectory's magnitudes, fewer over all bit patterns), zmij
//! may pick the other one.

use std::io::{self, Write};

/// Parses a trimmed cell as Rust's `str::parse::<f64>` does (the same
/// spellings, `inf` and `nan` included), only faster.
pub fn parse_f64(text: &str) -> Option<f64> {
    parse_f64_bytes(text.as_bytes())
}

/// [`parse_f64`] of a cell's bytes, read without checking them as UTF-8
/// first (only ASCII can spell a number).
pub fn parse_f64_bytes(cell: &[u8]) -> Option<f64> {
    fast_float2::parse::<f64, _>(cell).ok()
}

const ZEROS: &[u8; 64] = &[b'0'; 64];

fn zeros(out: &mut impl Write, mut n: usize) -> io::Result<()> {
    while n > 0 {
        let k = n.min(ZEROS.len());
        out.write_all(&ZEROS[..k])?;
        n -= k;
    }
    Ok(())
}

/// Room for zmij's longest text (24 bytes) and a separator after it.
pub(crate) const FIELD: usize = 32;

/// Writes a finite `v` as `{v}` would (module docs), without allocating. A non-finite one
/// is written as `{v}` writes it too (`NaN`, `inf`).
pub fn write_f64(out: &mut impl Write, v: f64) -> io::Result<()> {
    let mut line = Line::new(out);
    line.number(v)?;
    line.finish()
}

/// A CSV line assembled on the stack and handed to its writer in one
/// `write_all` (more only for a number whose exponent must be written out,
/// or a line past `CAP` bytes): a row is a dozen numbers, and a write
/// per number (and another per comma) cost as much as finding the digits.
/// Numbers are copied in with fixed-size moves, not a `memcpy` call each.
/// [`Line::finish`] writes what is held; a line dropped without it loses
/// that (a write in `drop` could not report its error). `CAP` is the bytes
/// held: one line's worth, or many lines' for a block of rows (see
/// [`Line::make_room`]), which spares each row zeroing a buffer of its own
/// and a `write_all` of its own.
pub struct Line<'a, W: Write, const CAP: usize = LINE> {
    out: &'a mut W,
    buf: [u8; CAP],
    len: usize,
}

/// Bytes a [`Line`] holds before it writes them out: a trajectory row
/// with its truth columns is under 600 (a longer line goes out in parts).
pub(crate) const LINE: usize = 640;

impl<W: Write, const CAP: usize> std::fmt::Debug for Line<'_, W, CAP> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Line").field("len", &self.len).finish()
    }
}

impl<'a, W: Write> Line<'a, W> {
    /// An empty line that will go to `out`.
    #[inline]
    pub fn new(out: &'a mut W) -> Self {
        Line::with_room(out)
    }
}

impl<'a, W: Write, const CAP: usize> Line<'a, W, CAP> {
    /// An empty buffer of `CAP` bytes that will go to `out`.
    #[inline]
    pub fn with_room(out: &'a mut W) -> Self {
        // Room for one number and its separator, which `number` and
        // `put_plain` assume of an emptied buffer.
        const { assert!(CAP > FIELD) };
        Line {
            out,
            buf: [0; CAP],
            len: 0,
        }
    }

    /// Writes out what is held unless `bytes` more fit after it: called
    /// before each line of many, so that a line goes out whole.
    #[inline]
    pub fn make_room(&mut self, bytes: usize) -> io::Result<()> {
        if self.len + bytes > CAP {
            self.flush_held()?;
        }
        Ok(())
    }

    /// Appends `v` as [`write_f64`] writes it.
    #[inline]
    pub fn number(&mut self, v: f64) -> io::Result<()> {
        if !v.is_finite() {
            self.flush_held()?;
            return write!(self.out, "{v}");
        }
        let mut buffer = zmij::Buffer::new();
        let text = buffer.format_finite(v).as_bytes();
        if has_exponent(text) {
            // Out of the fast way: what is held goes first, then the
            // number, its exponent written out.
            self.flush_held()?;
            return write_exponent_free(self.out, text);
        }
        if self.len + FIELD > CAP {
            self.flush_held()?;
        }
        self.put_plain(text);
        Ok(())
    }

    /// Copies zmij's text of a number without an exponent into the line,
    /// which has [`FIELD`] bytes of room. Without an exponent zmij's text
    /// is `{v}`'s, but for the `.0` it puts on integers. It goes straight
    /// into the line: copied into a field on the stack first and then
    /// moved whole, the move's load straddled the copy's two overlapping
    /// stores, which the CPU cannot forward (a stall per number that was a
    /// third of [`Line::number`]'s time).
    #[inline]
    fn put_plain(&mut self, text: &[u8]) {
        let text = text.strip_suffix(b".0").unwrap_or(text);
        let field = (&mut self.buf[self.len..self.len + FIELD]).try_into();
        copy_short(field.expect("FIELD bytes"), text);
        self.len += text.len();
    }

    /// Appends `values` as [`Line::number`] would, each followed by `sep`.
    ///
    /// All are formatted before any is copied into the line. zmij builds
    /// its text with stores of several sizes (the digits, then the point
    /// and the zeros one by one), and a wide load of that text right after
    /// cannot be forwarded from them: it waits for them to reach the cache,
    /// a stall per number that was a third of [`Line::number`]'s time. A
    /// dozen numbers later the first one's stores are long done.
    #[inline]
    pub fn numbers<const N: usize>(&mut self, values: &[f64; N], sep: u8) -> io::Result<()> {
        let mut buffers: [zmij::Buffer; N] = std::array::from_fn(|_| zmij::Buffer::new());
        let mut texts: [&[u8]; N] = [&[]; N];
        let mut plain = true;
        for ((buffer, text), &v) in buffers.iter_mut().zip(&mut texts).zip(values) {
            if !v.is_finite() {
                plain = false;
                continue;
            }
            *text = buffer.format_finite(v).as_bytes();
            plain &= !has_exponent(text);
        }
        if !plain || self.len + N * (FIELD + 1) > CAP {
            // A rare number (non-finite, or with its exponent written out)
            // or a long line: one at a time.
            for &v in values {
                self.number(v)?;
                self.byte(sep)?;
            }
            return Ok(());
        }
        for text in texts {
            // FIELD bytes for the number, then one for `sep`: in the room
            // checked above.
            self.put_plain(text);
            self.buf[self.len] = sep;
            self.len += 1;
        }
        Ok(())
    }

    /// Appends raw bytes (separators, integers).
    #[inline]
    pub fn bytes(&mut self, bytes: &[u8]) -> io::Result<()> {
        if self.len + bytes.len() > CAP {
            self.flush_held()?;
            return self.out.write_all(bytes);
        }
        self.buf[self.len..self.len + bytes.len()].copy_from_slice(bytes);
        self.len += bytes.len();
        Ok(())
    }

    /// Appends one byte (a comma, the newline).
    #[inline]
    pub fn byte(&mut self, b: u8) -> io::Result<()> {
        if self.len == CAP {
            self.flush_held()?;
        }
        self.buf[self.len] = b;
        self.len += 1;
        Ok(())
    }

    /// Writes out what is held; the line is complete.
    #[inline]
    pub fn finish(mut self) -> io::Result<()> {
        self.flush_held()
    }

    fn flush_held(&mut self) -> io::Result<()> {
        let held = std::mem::take(&mut self.len);
        self.out.write_all(&self.buf[..held])
    }
}

/// Whether zmij's text has an exponent: it writes one only past 1e16 and
/// below 1e-5, after the last digit (`e+X` to `e-XXX`), so its `e` is 3 to
/// 5 bytes from the end.
#[inline]
fn has_exponent(text: &[u8]) -> bool {
    let e_at = |k: usize| text.len() >= k && text[text.len() - k] == b'e';
    e_at(3) || e_at(4) || e_at(5)
}

/// `dst[..src.len()] = src` for up to 24 bytes, as two overlapping moves
/// of a fixed size (which the compiler inlines) instead of a `memcpy` call.
#[inline]
fn copy_short(dst: &mut [u8; FIELD], src: &[u8]) {
    let n = src.len();
    if n >= 16 {
        dst[..16].copy_from_slice(&src[..16]);
        dst[n - 16..n].copy_from_slice(&src[n - 16..]);
    } else if n >= 8 {
        dst[..8].copy_from_slice(&src[..8]);
        dst[n - 8..n].copy_from_slice(&src[n - 8..]);
    } else if n >= 4 {
        dst[..4].copy_from_slice(&src[..4]);
        dst[n - 4..n].copy_from_slice(&src[n - 4..]);
    } else {
        for (d, s) in dst.iter_mut().zip(src) {
            *d = *s;
        }
    }
}

/// Writes zmij's `text` in `{v}`'s fixed notation.
fn write_exponent_free(out: &mut impl Write, text: &[u8]) -> io::Result<()> {
    let (negative, text) = match text.split_first() {
        Some((b'-', rest)) => (true, rest),
        _ => (false, text),
    };
    // zmij writes `D.DDD`, `DeX`, `D.DDDe-X`, `D.DDDe+X` or `DDDD.0`:
    // split into the significant digits and the position of the decimal
    // point among them.
    let (mantissa, exponent) = match text.iter().position(|&b| b == b'e') {
        Some(e) => (&text[..e], parse_exponent(&text[e + 1..])),
        None => (text, 0),
    };
    let dot = mantissa
        .iter()
        .position(|&b| b == b'.')
        .unwrap_or(mantissa.len());
    let mut digits = [0u8; 32];
    let mut n = 0;
    for &b in mantissa.iter().filter(|&&b| b != b'.') {
        digits[n] = b;
        n += 1;
    }
    // Leading and trailing zeros carry no digits (`0.5`, `100.0`).
    let lead = digits[..n].iter().take_while(|&&b| b == b'0').count();
    let trail = digits[lead..n]
        .iter()
        .rev()
        .take_while(|&&b| b == b'0')
        .count();
    let significant = &digits[lead..n - trail];
    let point = dot as i64 - lead as i64 + exponent;
    if negative {
        out.write_all(b"-")?;
    }
    if significant.is_empty() {
        return out.write_all(b"0");
    }
    let len = significant.len() as i64;
    if point <= 0 {
        out.write_all(b"0.")?;
        zeros(out, (-point) as usize)?;
        out.write_all(significant)
    } else if point >= len {
        out.write_all(significant)?;
        zeros(out, (point - len) as usize)
    } else {
        let (int, frac) = significant.split_at(point as usize);
        out.write_all(int)?;
        out.write_all(b".")?;
        out.write_all(frac)
    }
}

fn parse_exponent(text: &[u8]) -> i64 {
    let (sign, digits) = match text.split_first() {
        Some((b'-', rest)) => (-1, rest),
        Some((b'+', rest)) => (1, rest),
        _ => (1, text),
    };
    sign * digits
        .iter()
        .fold(0i64, |acc, &b| acc * 10 + i64::from(b - b'0'))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// What `write_f64` writes, checked to be what a [`Line`] holding
    /// other fields writes between them (the fast way and the slow one
    /// both keep their place in the line).
    fn written(v: f64) -> String {
        let mut out = Vec::new();
        write_f64(&mut out, v).expect("write to a Vec");
        let mut line_out = Vec::new();
        let mut line = Line::new(&mut line_out);
        line.bytes(b"a,").expect("write to a Vec");
        line.number(v).expect("write to a Vec");
        line.byte(b';').expect("write to a Vec");
        line.finish().expect("write to a Vec");
        let middle = line_out
            .strip_prefix(b"a,")
            .and_then(|t| t.strip_suffix(b";"));
        assert_eq!(middle, Some(&out[..]), "{v:e}");
        String::from_utf8(out).expect("ascii")
    }

    #[test]
    fn numbers_are_written_as_display_writes_them_and_read_back_exactly() {
        let mut values = vec![
            0.0,
            -0.0,
            1.0,
            -1.0,
            0.5,
            100.0,
            0.01,
            1e-7,
            9.878612425890005e-8,
            123456789.125,
            1e20,
            1e21,
            1e-300,
            5e-324,
            f64::MAX,
            f64::MIN_POSITIVE,
            f64::EPSILON,
            0.1 + 0.2,
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
        ];
        // Bit patterns spread over every exponent.
        let mut state: u64 = 0x9E37_79B9_7F4A_7C15;
        for _ in 0..20_000 {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            values.push(f64::from_bits(state));
            // And the magnitudes a trajectory holds (zmij's exponent-free
            // text, the fast way out), from 1e-9 to 1e17.
            let unit = (state >> 11) as f64 / (1u64 << 53) as f64 - 0.5;
            values.push(unit * 10f64.powi((state % 27) as i32 - 9));
        }
        let mut ties = 0;
        for v in values {
            let (ours, std) = (written(v), format!("{v}"));
            if ours == std {
                continue;
            }
            // A tie: the same length, the same text up to the last digit,
            // and the same number read back.
            let back: f64 = ours.parse().expect("a number");
            assert!(
                ours.len() == std.len()
                    && ours[..ours.len() - 1] == std[..std.len() - 1]
                    && back.to_bits() == v.to_bits(),
                "bits {:#x}: {ours} vs {std}",
                v.to_bits()
            );
            ties += 1;
        }
        assert!(ties < 200, "{ties} ties in 40000");
    }

    #[test]
    fn a_line_longer_than_its_buffer_keeps_every_field_in_order() {
        // 200 numbers of up to 24 bytes overflow the 640-byte line several
        // times; every fifth one takes the slow way (an exponent to write
        // out), and the commas go between them as single bytes.
        let values: Vec<f64> = (0..200)
            .map(|k| match k % 5 {
                0 => 1.5e-7 * f64::from(k + 1),
                1 => -0.123_456_789_012_345_67 * f64::from(k),
                2 => f64::from(k),
                3 => 1e20 + f64::from(k),
                _ => 0.1 + 0.2,
            })
            .collect();
        let mut out = Vec::new();
        let mut line = Line::new(&mut out);
        for (k, &v) in values.iter().enumerate() {
            if k > 0 {
                line.byte(b',').expect("write to a Vec");
            }
            line.number(v).expect("write to a Vec");
        }
        line.bytes(b"\n").expect("write to a Vec");
        line.finish().expect("write to a Vec");
        let text = String::from_utf8(out).expect("ascii");
        let fields: Vec<&str> = text.trim_end().split(',').collect();
        assert_eq!(fields.len(), values.len());
        for (field, v) in fields.iter().zip(&values) {
            assert_eq!(
                field.parse::<f64>().map(f64::to_bits),
                Ok(v.to_bits()),
                "{field}"
            );
        }
    }

    #[test]
    fn numbers_in_one_go_are_written_as_one_at_a_time() {
        // Plain rows take the two-pass way; a row with a NaN, an infinity
        // or an exponent to write out takes the one-at-a-time way, and a
        // line already long goes out in parts. All write what `number` and
        // `byte` write.
        let rows: [[f64; 4]; 6] = [
            [0.1 + 0.2, -0.004_316_870_968_973_793, 1.0, -0.0],
            [12_345.678, 0.5, 100.0, 7e-3],
            [1.5e-7, 0.5, 2.0, 3.0],
            [1.0, 1e20, 2.0, 3.0],
            [f64::NAN, 1.0, f64::INFINITY, f64::NEG_INFINITY],
            [-123_456_789.012_345_67, 0.0, 1e15, 9.87e-5],
        ];
        for prefix in [0, 600] {
            for values in rows {
                let one_at_a_time = {
                    let mut out = Vec::new();
                    let mut line = Line::new(&mut out);
                    line.bytes(&vec![b'x'; prefix]).expect("write to a Vec");
                    for v in values {
                        line.number(v).expect("write to a Vec");
                        line.byte(b';').expect("write to a Vec");
                    }
                    line.finish().expect("write to a Vec");
                    out
                };
                let mut out = Vec::new();
                let mut line = Line::new(&mut out);
                line.bytes(&vec![b'x'; prefix]).expect("write to a Vec");
                line.numbers(&values, b';').expect("write to a Vec");
                line.finish().expect("write to a Vec");
                assert_eq!(
                    String::from_utf8(out),
                    String::from_utf8(one_at_a_time),
                    "{values:?} after {prefix} bytes"
                );
            }
        }
    }

    #[test]
    fn plain_decimals_parse_as_str_parse_does() {
        let mut state: u64 = 0x9E37_79B9_7F4A_7C15;
        let mut next = || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            state
        };
        for _ in 0..200_000 {
            // Up to 19 digits, the point anywhere among them (or none),
            // leading and trailing zeros, a sign.
            let r = next();
            let len = 1 + (r % 19) as usize;
            let mut text: String = (0..len)
                .map(|k| {
                    let d = (next() % 10) as u8;
                    char::from(b'0' + if k == 0 && r & 64 != 0 { 0 } else { d })
                })
                .collect();
            let point = (r >> 8) as usize % (len + 2);
            if point <= len {
                text.insert(point, '.');
            }
            match (r >> 16) % 3 {
                0 => text.insert(0, '-'),
                1 => text.insert(0, '+'),
                _ => {}
            }
            let ours = parse_f64(&text).map(f64::to_bits);
            let std = text.parse::<f64>().ok().map(f64::to_bits);
            assert_eq!(ours, std, "`{text}`");
        }
    }

    #[test]
    fn cells_parse_as_str_parse_does() {
        let cells = [
            "0",
            "-0",
            "1",
            "+1",
            "1.",
            ".5",
            "-.5",
            "1e5",
            "1E-5",
            "1e+5",
            "0.0100",
            "inf",
            "-inf",
            "infinity",
            "NaN",
            "nan",
            "1e400",
            "1e-400",
            "",
            "-",
            ".",
            "e5",
            "1e",
            "1.2.3",
            "0x10",
            "1,5",
            "1_000",
            "abc",
            "1 2",
            "9007199254740993",
            "9007199254740992",
            "0.00000000000000000000001",
            "0.0000000000000000000001",
            "-0.0",
            "+.5",
            "+",
            "1..2",
            "00000000000000000000000000001.5",
            "1.00000000000000000000000000000",
        ];
        for cell in cells {
            let ours = parse_f64(cell);
            let std = cell.parse::<f64>().ok();
            assert!(
                ours == std || ours.is_some_and(|o| o.is_nan() && std.is_some_and(f64::is_nan)),
                "`{cell}`: {ours:?} vs {std:?}"
            );
        }
    }
}
