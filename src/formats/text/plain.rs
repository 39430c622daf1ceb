//! The block path: a run of plain lines read straight from the chunk, in one pass, once the
//! reader knows its delimiter, decimal separator and column count.
//!
//! A plain line is `number (delimiter number)* [\r]\n` with exactly the table's columns, each
//! number a plain decimal ([`plain_decimal`]: 1 to 15 digits, no exponent), maybe in quotes,
//! with spaces or tabs (not a tab delimiter) allowed around the fields. That is what profilers
//! and spreadsheets write on every line after the header, and every such line is one the
//! per-line path reads the same way: its fast path (or, for quotes and tab delimiters, its
//! field-by-field path) finds the same fields and reads each with the same `plain_decimal`
//! (the same bytes, ended by the same quote, blank, delimiter or line end), the row has the
//! table's width and every number is finite. So the row is appended here without the per-line
//! work (finding the newline first, the BOM, comment and blank checks, splitting, the row's
//! checks), and anything else — a doubled quote, a blank cell, a comment, an exponent, a line
//! the chunk cuts, a line longer than [`MAX_LINE_BYTES`] (runs of blanks), the row limit —
//! stops the block at that line's start for the per-line path to read and decide, after which
//! the block goes on. Reading in chunks therefore never changes the result: a line is read here
//! only when it lies whole in one chunk, and then as the per-line path would.
//!
//! Two readings of a line, monomorphised: strict (no blanks around a byte delimiter, no quotes:
//! what most files are, and the cheapest to test for) and relaxed; the reader starts strict and
//! turns relaxed for good at the first line that needs it. Strict lines with a byte delimiter
//! take each field's end from a mask of the delimiters and newlines ([`Fields`],
//! `structural.rs`) rather than from the end of its number, so that the numbers of a line are
//! read side by side rather than one after the other; a two-column line's two numbers, when each
//! is at most eight bytes after its sign, are read together in one vector
//! ([`two_plain_decimals`]). A file whose lines are not plain (say
//! numbers with exponents) would pay a failed attempt on every line: after consecutive misses the
//! block path waits 1, 3, 7 ... up to 255 lines before it tries again.

use super::{DecimalState, TextReader};
use crate::formats::fields::Delimiter;
use crate::formats::number::{plain_decimal, two_plain_decimals};
use crate::formats::MAX_LINE_BYTES;
use structural::Structurals;

mod structural;

/// Rows in a batch.
const BATCH: usize = 64;

/// The block path's state.
#[derive(Debug, Default)]
pub(super) struct Plain {
    /// Rows gathered column by column (one array a column), then appended with one copy a
    /// column: cheaper than a push (a capacity check, a length store) for every number.
    batch: Vec<[f64; BATCH]>,
    /// A line needed the relaxed reading.
    relaxed: bool,
    /// Lines in a row the block path tried and left to the per-line path.
    misses: u32,
    /// Calls left before the block path tries again.
    wait: u32,
    /// Rows the block path read, for the tests to tell that it read them.
    #[cfg(test)]
    pub(super) rows: usize,
}

impl TextReader {
    /// The plain lines of `chunk` from `start` (the start of a line), appended to the table;
    /// returns where the first line not read starts.
    pub(super) fn plain_lines(&mut self, chunk: &[u8], start: usize) -> usize {
        // Only between records (no carry, so no open quoted field) and after the first row,
        // which fixed the columns.
        if !self.carry.is_empty() || self.table.columns.is_empty() {
            return start;
        }
        if self.plain.wait > 0 {
            self.plain.wait -= 1;
            return start;
        }
        // Monomorphised on the decimal separator and on whitespace or a byte as the delimiter,
        // so that neither is tested in the loop.
        let end = match (self.delimiter, self.decimal) {
            (Some(Delimiter::Byte(d)), DecimalState::Point) => {
                self.block::<b'.', false>(chunk, start, d)
            }
            (Some(Delimiter::Byte(d)), DecimalState::Comma) => {
                self.block::<b',', false>(chunk, start, d)
            }
            (Some(Delimiter::Whitespace), DecimalState::Point) => {
                self.block::<b'.', true>(chunk, start, 0)
            }
            (Some(Delimiter::Whitespace), DecimalState::Comma) => {
                self.block::<b',', true>(chunk, start, 0)
            }
            _ => return start,
        };
        if end > start {
            self.plain.misses = 0;
        } else if memchr::memchr(b'\n', &chunk[start..]).is_some() {
            // A whole line left (not one the chunk cuts): back off.
            self.plain.misses += 1;
            self.plain.wait = (1 << (self.plain.misses - 1).min(8)) - 1;
        }
        end
    }

    /// Strict lines, then (for good, once one needs it) relaxed ones. With `WHITESPACE`, runs of
    /// spaces and tabs delimit; else `delimiter`.
    fn block<const DEC: u8, const WHITESPACE: bool>(
        &mut self,
        chunk: &[u8],
        start: usize,
        delimiter: u8,
    ) -> usize {
        let width = self.table.columns.len();
        if self.plain.batch.len() != width {
            self.plain.batch = vec![[0.0; BATCH]; width];
        }
        let mut p = start;
        if !self.plain.relaxed {
            p = if !WHITESPACE && Fields::<DEC>::reads(delimiter) {
                self.lines(chunk, p, Fields::<DEC>::new(chunk, p, delimiter))
            } else {
                self.lines(chunk, p, Scan::<DEC, WHITESPACE, false>(delimiter))
            };
        }
        let relaxed = self.lines(chunk, p, Scan::<DEC, WHITESPACE, true>(delimiter));
        self.plain.relaxed |= relaxed > p;
        relaxed
    }

    /// The lines `reader` reads from `start`, in batches; where the first it does not read starts.
    fn lines(&mut self, chunk: &[u8], start: usize, mut reader: impl ReadLine + Copy) -> usize {
        let mut rows = self.table.columns[0].len();
        let mut p = start;
        loop {
            let limit = BATCH.min(self.max_rows.saturating_sub(rows));
            let n;
            (n, p) = fill(&mut reader, chunk, p, &mut self.plain.batch, limit);
            self.make_room(n, self.fed + p);
            for (column, rows) in self.table.columns.iter_mut().zip(self.plain.batch.iter()) {
                column.extend_from_slice(&rows[..n]);
            }
            if n > 0 {
                self.table.lines.push(rows, self.line + 1);
            }
            rows += n;
            self.line += n;
            #[cfg(test)]
            {
                self.plain.rows += n;
            }
            if n < BATCH {
                return p;
            }
        }
    }
}

/// Up to `limit` (at most [`BATCH`]) lines `reader` reads from `start` into `batch`: how many, and
/// where the first not read starts. Out of line, so that the loop's state is its own (inlined
/// into the reader's `feed`, more of it was spilled to the stack and reloaded on every line).
#[inline(never)]
fn fill(
    reader: &mut (impl ReadLine + Copy),
    chunk: &[u8],
    start: usize,
    batch: &mut [[f64; BATCH]],
    limit: usize,
) -> (usize, usize) {
    // A local copy of the reader's state (the delimiter mask), so that it lives in registers
    // rather than being stored back through `reader` at every field.
    let mut local = *reader;
    let mut p = start;
    let mut n = 0;
    while n < limit {
        let Some(end) = local.line(chunk, p, batch, n) else {
            break;
        };
        p = end;
        n += 1;
    }
    *reader = local;
    (n, p)
}

/// A reading of one plain line.
trait ReadLine {
    /// The plain line at `chunk[start..]` into row `n` of `batch` (one number a column, exactly
    /// `batch.len()`), and where the next line starts; `None` if it is not one this reading
    /// takes, or not whole in `chunk`.
    fn line(
        &mut self,
        chunk: &[u8],
        start: usize,
        batch: &mut [[f64; BATCH]],
        n: usize,
    ) -> Option<usize>;
}

/// Lines read left to right, each field's end found by its number ([`plain_line`]), with the
/// delimiter byte it holds.
#[derive(Clone, Copy)]
struct Scan<const DEC: u8, const WHITESPACE: bool, const RELAXED: bool>(u8);

impl<const DEC: u8, const WHITESPACE: bool, const RELAXED: bool> ReadLine
    for Scan<DEC, WHITESPACE, RELAXED>
{
    #[inline(always)]
    fn line(
        &mut self,
        chunk: &[u8],
        start: usize,
        batch: &mut [[f64; BATCH]],
        n: usize,
    ) -> Option<usize> {
        plain_line::<DEC, WHITESPACE, RELAXED>(chunk, start, self.0, batch, n)
    }
}

/// The strict reading of lines delimited by a byte: each field ends at the next delimiter or
/// newline, found by [`Structurals`], and is one whole plain decimal; the last may end with a
/// `\r`. The same lines as `Scan` strict, read the same way: a number holds no delimiter or
/// newline ([`Fields::reads`]), so it ends at the next one exactly when the byte after it is that
/// delimiter (or newline, or a `\r` before it) as `Scan` asks.
#[derive(Clone, Copy)]
struct Fields<'a, const DEC: u8> {
    delimiter: u8,
    ends: Structurals<'a>,
}

impl<'a, const DEC: u8> Fields<'a, DEC> {
    /// Whether a field delimited by `delimiter` can be found before its number is read: no byte
    /// of a plain decimal (digits, sign, separator), no line end, not 0 (the padding of
    /// [`Structurals`]).
    fn reads(delimiter: u8) -> bool {
        !matches!(delimiter, 0 | b'\n' | b'\r' | b'0'..=b'9' | b'+' | b'-') && delimiter != DEC
    }

    fn new(chunk: &'a [u8], start: usize, delimiter: u8) -> Self {
        Self {
            delimiter,
            ends: Structurals::new(chunk, start, delimiter, b'\n'),
        }
    }
}

impl<const DEC: u8> Fields<'_, DEC> {
    /// The field at `chunk[p..]` that the delimiter ends: its number and where the delimiter is.
    #[inline(always)]
    fn inner(&mut self, chunk: &[u8], p: usize) -> Option<(f64, usize)> {
        let q = self.ends.next()?;
        let v = whole::<DEC>(chunk, p, q)?;
        (chunk[q] == self.delimiter).then_some((v, q))
    }

    /// The line's last field at `chunk[p..]` (the line from `start`), which the newline ends,
    /// maybe after a `\r`: its number and where the newline is.
    #[inline(always)]
    fn last(&mut self, chunk: &[u8], p: usize, start: usize) -> Option<(f64, usize)> {
        let q = self.ends.next()?;
        let v = whole::<DEC>(chunk, p, last_end(chunk, p, q))?;
        (chunk[q] == b'\n' && q - start <= MAX_LINE_BYTES).then_some((v, q))
    }

    /// A two-column line: both numbers at once when they are short
    /// ([`two_plain_decimals`]), else one at a time as [`Fields::inner`] and [`Fields::last`]
    /// read them.
    #[inline(always)]
    fn two(
        &mut self,
        chunk: &[u8],
        start: usize,
        first: &mut [f64; BATCH],
        second: &mut [f64; BATCH],
        n: usize,
    ) -> Option<usize> {
        let q0 = self.ends.next()?;
        let q1 = self.ends.next()?;
        // The line to its newline; the positions come in order, which the one test here tells
        // the compiler too, so that the indexing below needs no bounds checks of its own.
        let line = chunk.get(..=q1)?;
        if start > q0 || q0 >= q1 || line[q0] != self.delimiter || line[q1] != b'\n' {
            return None;
        }
        let p1 = q0 + 1;
        // From the delimiter, which the test above puts before the newline.
        let e1 = last_end(line, q0, q1);
        let (a, b) = match two_plain_decimals::<DEC>(line, (start, q0), (p1, e1)) {
            Some(v) => v,
            None if q1 - start <= MAX_LINE_BYTES => (
                whole::<DEC>(chunk, start, q0)?,
                whole::<DEC>(chunk, p1, e1)?,
            ),
            None => return None,
        };
        first[n] = a;
        second[n] = b;
        Some(q1 + 1)
    }
}

impl<const DEC: u8> ReadLine for Fields<'_, DEC> {
    #[inline(always)]
    fn line(
        &mut self,
        chunk: &[u8],
        start: usize,
        batch: &mut [[f64; BATCH]],
        n: usize,
    ) -> Option<usize> {
        // Two columns (station and elevation, what most profiles hold) as straight-line code:
        // the compiler does not unroll the loop below, which kept its state on the stack.
        if let [first, second] = batch {
            return self.two(chunk, start, first, second, n);
        }
        let (last, columns) = batch.split_last_mut()?;
        let mut p = start;
        for column in columns {
            let (v, q) = self.inner(chunk, p)?;
            column[n] = v;
            p = q + 1;
        }
        let (v, q) = self.last(chunk, p, start)?;
        last[n] = v;
        Some(q + 1)
    }
}

/// The plain decimal that is exactly `chunk[p..end]`, as [`plain_decimal`] reads it.
#[inline(always)]
fn whole<const DEC: u8>(chunk: &[u8], p: usize, end: usize) -> Option<f64> {
    match plain_decimal::<DEC>(chunk, p)? {
        (v, e) if e == end => Some(v),
        _ => None,
    }
}

/// Where the last field of a line ends, its newline at `q`: before a `\r` there may be, after `p`
/// (the field's start, or the delimiter before it, which is never a `\r`). A number holds no
/// `\r`, so a field that reaches the newline through one is not a number either way.
#[inline(always)]
fn last_end(chunk: &[u8], p: usize, q: usize) -> usize {
    q - usize::from(q > p && chunk[q - 1] == b'\r')
}

/// The plain line at `chunk[start..]` into row `n` of `batch` (one number a column, exactly
/// `batch.len()`), and where the next line starts; `None` if it is not a plain line (read
/// strictly or, with `RELAXED`, with quotes and blanks around a byte delimiter) or not whole in
/// `chunk`.
#[inline(always)]
fn plain_line<const DEC: u8, const WHITESPACE: bool, const RELAXED: bool>(
    chunk: &[u8],
    start: usize,
    delimiter: u8,
    batch: &mut [[f64; BATCH]],
    n: usize,
) -> Option<usize> {
    // The blanks the per-line path skips around fields, spaces and tabs, less a tab delimiter.
    let blanks = |mut p: usize| {
        if WHITESPACE || RELAXED {
            while let Some(&b) = chunk.get(p) {
                if b != b' ' && (b != b'\t' || delimiter == b'\t') {
                    break;
                }
                p += 1;
            }
        }
        p
    };
    let mut p = blanks(start);
    let last = batch.len() - 1;
    for (c, column) in batch.iter_mut().enumerate() {
        // A number, or (relaxed) a number in quotes: a spreadsheet may quote every field.
        let quoted = RELAXED && chunk.get(p) == Some(&b'"');
        let (v, end) = plain_decimal::<DEC>(chunk, p + usize::from(quoted))?;
        p = end;
        if quoted {
            if chunk.get(p) != Some(&b'"') {
                return None;
            }
            p += 1;
        }
        column[n] = v;
        // Then the delimiter, which also tells that no exponent follows the number.
        let after = blanks(p);
        if c == last {
            p = after;
            break;
        }
        if WHITESPACE {
            if after == p {
                return None;
            }
            p = after;
        } else if chunk.get(after) == Some(&delimiter) {
            p = blanks(after + 1);
        } else {
            return None;
        }
    }
    if chunk.get(p) == Some(&b'\r') {
        p += 1;
    }
    // Blanks are unbounded, so a line may be longer than the per-line path takes.
    (chunk.get(p) == Some(&b'\n') && p - start <= MAX_LINE_BYTES).then_some(p + 1)
}

#[cfg(test)]
mod tests;
