//! [`TextReader`]: delimited text read incrementally, chunk by chunk as a request body arrives.
//!
//! Once the delimiter, the decimal separator and the columns are known, runs of plain lines are
//! read straight from the chunk in one pass (`plain.rs`). Any other line is read on its own:
//! plain numbers take a fast path (no split, no allocation: fields parsed in place, left to
//! right); a line it cannot read whole — a header, a quoted field, a blank or `NaN` cell, a
//! malformed number — is read again field by field by `fields::split`, which decides.

use super::fields::{self, is_blank, Delimiter, Span};
use super::number::parse_number;
use super::{
    excerpt, long_line, Decimal, FieldDelimiter, Missing, ReadOptions, UploadError, BOM,
    MAX_COLUMNS, MAX_LINE_BYTES,
};
use crate::spectral::InvalidInput;

/// Bytes read before a [`TextReader::size_hint`] is used to estimate the rows to come.
const ESTIMATE_AFTER_BYTES: usize = 4096;

mod detect;
mod plain;
mod row;

/// The numeric columns of an upload, in order.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Table {
    pub columns: Vec<Vec<f64>>,
    /// Whether the first line was taken as a header.
    pub header: bool,
    /// The header's names, unquoted and trimmed (empty without a header, or when its fields
    /// could not be split).
    pub names: Vec<String>,
    /// With `missing=interpolate`, every row holding a missing cell (a NaN in `columns`) as
    /// (row index, line number), in order. Empty otherwise: a missing cell is then refused.
    pub missing: Vec<(usize, usize)>,
    /// The line each row was read from, to name it in a refusal made after the reading (an
    /// out-of-range coordinate).
    pub lines: RowLines,
}

/// The line of every row, kept as the rows where the count of lines jumps (after a header, a
/// comment, a blank line, a quoted field over several lines): one comparison a row on the
/// per-line path and one a batch on the block path, and nothing stored for a plain file but its
/// first row.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct RowLines {
    /// (row, line) where row's line is not the line after the previous row's, in row order.
    jumps: Vec<(usize, usize)>,
}

impl RowLines {
    /// Rows from `row` on read on the lines from `line` on, one a line.
    #[inline]
    fn push(&mut self, row: usize, line: usize) {
        match self.jumps.last() {
            Some(&(r, l)) if l + (row - r) == line => {}
            _ => self.jumps.push((row, line)),
        }
    }

    /// The 1-based line of data row `row` (0-based); 0 when no row was read.
    pub fn line_of(&self, row: usize) -> usize {
        let i = self.jumps.partition_point(|(r, _)| *r <= row);
        match i {
            0 => 0,
            _ => {
                let (r, l) = self.jumps[i - 1];
                l + (row - r)
            }
        }
    }
}

/// The decimal separator, once known.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum DecimalState {
    Point,
    Comma,
    /// `;`, tab or whitespace separated with `decimal=auto`: the first data line with a `,` or a
    /// `.` decides.
    Undecided,
}

/// Whether a record was read, or goes on after its newline (an open quoted field).
enum Status {
    Done,
    Open,
}

/// An incremental reader of delimited numeric text.
#[derive(Debug)]
pub struct TextReader {
    max_rows: usize,
    decimal_option: Decimal,
    delimiter_option: Option<FieldDelimiter>,
    missing: Missing,
    /// The record not yet ended by a newline.
    carry: Vec<u8>,
    /// Physical lines ended so far.
    line: usize,
    /// When the carry is a record whose quoted field is open: its first line, and where in the
    /// carry the current physical line starts.
    open: Option<(usize, usize)>,
    delimiter: Option<Delimiter>,
    decimal: DecimalState,
    /// A header read before the delimiter was known (a tab and a comma in it, neither reading
    /// giving numbers): split once the first data line decides.
    pending_header: Option<Vec<u8>>,
    table: Table,
    /// The bytes the whole text is expected to hold ([`size_hint`](Self::size_hint)).
    expected_bytes: Option<usize>,
    /// Bytes of the chunks before the one being read.
    fed: usize,
    plain: plain::Plain,
    fields: Vec<f64>,
    spans: Vec<Span>,
    scratch: Vec<u8>,
}

impl TextReader {
    /// A reader that refuses more than `max_rows` data rows, with the default options
    /// (delimiter and decimal separator detected, a missing cell refused).
    pub fn new(max_rows: usize) -> Self {
        Self {
            max_rows,
            decimal_option: Decimal::Auto,
            delimiter_option: None,
            missing: Missing::Error,
            carry: Vec::new(),
            line: 0,
            open: None,
            delimiter: None,
            decimal: DecimalState::Point,
            pending_header: None,
            table: Table::default(),
            expected_bytes: None,
            fed: 0,
            plain: plain::Plain::default(),
            fields: Vec::with_capacity(MAX_COLUMNS + 1),
            spans: Vec::with_capacity(MAX_COLUMNS + 1),
            scratch: Vec::new(),
        }
    }

    /// A reader with the reading options of `opts` (`decimal`, `delimiter`, `missing`; the rest
    /// are for [`table_to_upload`](super::table_to_upload)).
    ///
    /// # Errors
    /// Options [`ReadOptions::check`] refuses.
    pub fn with_options(max_rows: usize, opts: &ReadOptions) -> Result<Self, UploadError> {
        opts.check()?;
        let mut r = Self::new(max_rows);
        r.decimal_option = opts.decimal;
        r.delimiter_option = opts.delimiter;
        r.missing = opts.missing;
        Ok(r)
    }

    /// The length of the whole text in bytes, when known before it arrives (a request's
    /// `Content-Length`, a file's size): the columns then grow once, to the rows the text will
    /// hold as estimated from the bytes a row has taken so far, rather than doubling (a copy of
    /// every column and fresh pages at each step). Only a hint: a wrong one costs memory or
    /// copies, never a different result, and the room reserved stays within `max_rows`.
    pub fn size_hint(&mut self, bytes: usize) {
        self.expected_bytes = Some(bytes);
    }

    /// Read one chunk; a line, or a quoted field, may span chunks.
    ///
    /// # Errors
    /// The first line refused (see [`UploadError`]), naming its line and column.
    pub fn feed(&mut self, chunk: &[u8]) -> Result<(), UploadError> {
        let mut start = 0;
        loop {
            // Plain lines in one pass; the first line that is not (or the carry's) line by line.
            start = self.plain_lines(chunk, start);
            let Some(n) = memchr::memchr(b'\n', &chunk[start..]) else {
                break;
            };
            self.piece(&chunk[start..start + n])?;
            start += n + 1;
        }
        self.fed += chunk.len();
        self.carry.extend_from_slice(&chunk[start..]);
        self.check_carry()
    }

    /// Room for `n` more rows in every column, `consumed` bytes of the text read. With a
    /// [`size_hint`](Self::size_hint) and a sample of at least [`ESTIMATE_AFTER_BYTES`], the
    /// rows still to come at the bytes a row has taken so far (the rows held and the `n` read
    /// into a batch, whose bytes `consumed` counts), an eighth more, and at least a
    /// quarter of the rows held (so that a hint too small still grows the columns
    /// geometrically); else the doubling of `Vec`. Never past `max_rows`.
    fn make_room(&mut self, n: usize, consumed: usize) {
        let columns = &mut self.table.columns;
        if columns.iter().all(|c| c.capacity() - c.len() >= n) {
            return;
        }
        let len = columns[0].len();
        let estimate = match self.expected_bytes {
            Some(total) if consumed >= ESTIMATE_AFTER_BYTES && len > 0 && total > consumed => {
                // The `n` rows asked room for are read already: `consumed` counts their bytes.
                let read = (len + n) as u128;
                let rows = ((total - consumed) as u128 * read / consumed as u128) as usize;
                let extra = (rows + rows / 8).max(len / 4);
                Some(extra.min(self.max_rows.saturating_sub(len)).max(n))
            }
            _ => None,
        };
        for column in columns {
            match estimate {
                Some(extra) => column.reserve_exact(extra),
                None => column.reserve(n),
            }
        }
    }

    /// The columns read, after the last (unterminated) line.
    ///
    /// # Errors
    /// That line refused, a quoted field never closed, or no data rows.
    pub fn finish(mut self) -> Result<Table, UploadError> {
        let rest = std::mem::take(&mut self.carry);
        let status = match self.open {
            Some((first, line_start)) if fields::still_open(&rest[line_start..]) => {
                return Err(unclosed(first, &rest));
            }
            Some((first, _)) => self.record(&rest, first)?,
            None => {
                self.line += 1;
                self.record(&rest, self.line)?
            }
        };
        if let Status::Open = status {
            return Err(unclosed(self.open.map_or(self.line, |o| o.0), &rest));
        }
        if self.table.columns.is_empty() {
            return Err(InvalidInput::new(
                "profile",
                "no data rows",
                "the upload holds no numeric rows",
            )
            .into());
        }
        Ok(self.table)
    }

    /// One physical line ended by a newline (its start may be in the carry).
    #[inline]
    fn piece(&mut self, piece: &[u8]) -> Result<(), UploadError> {
        self.line += 1;
        if self.carry.is_empty() {
            if let Status::Open = self.record(piece, self.line)? {
                self.carry.extend_from_slice(piece);
                self.reopen(self.line);
                return self.check_carry();
            }
            return Ok(());
        }
        self.carry.extend_from_slice(piece);
        let first = match self.open {
            Some((first, line_start)) => {
                if fields::still_open(&self.carry[line_start..]) {
                    self.reopen(first);
                    return self.check_carry();
                }
                first
            }
            None => self.line,
        };
        let record = std::mem::take(&mut self.carry);
        let status = self.record(&record, first);
        self.carry = record;
        match status? {
            Status::Done => {
                self.carry.clear();
                self.open = None;
                Ok(())
            }
            Status::Open => {
                self.reopen(first);
                self.check_carry()
            }
        }
    }

    /// The carry goes on past its newline, inside a quoted field opened on line `first`.
    fn reopen(&mut self, first: usize) {
        self.carry.push(b'\n');
        self.open = Some((first, self.carry.len()));
    }

    fn check_carry(&self) -> Result<(), UploadError> {
        if self.carry.len() > MAX_LINE_BYTES {
            let line = self.open.map_or(self.line + 1, |o| o.0);
            return Err(long_line(line, &self.carry));
        }
        Ok(())
    }

    /// One record (a line, or several when a quoted field holds newlines) starting on `line`.
    fn record(&mut self, text: &[u8], line: usize) -> Result<Status, UploadError> {
        if text.len() > MAX_LINE_BYTES {
            return Err(long_line(line, text));
        }
        let text = if line == 1 {
            text.strip_prefix(BOM).unwrap_or(text)
        } else {
            text
        };
        let Some(first) = text.iter().position(|b| !is_blank(*b)) else {
            return Ok(Status::Done);
        };
        if text[first] == b'#' {
            return Ok(Status::Done);
        }
        let delimiter = match self.delimiter {
            Some(d) => d,
            None => {
                let seps = fields::separators(text);
                if seps.open {
                    return Ok(Status::Open);
                }
                match self.detect(text, seps, line)? {
                    Some((d, decimal)) => {
                        self.delimiter = Some(d);
                        self.decimal = decimal;
                        if let Some(h) = self.pending_header.take() {
                            self.table.names = self.names(&h, d);
                        }
                        d
                    }
                    None if !self.table.header => {
                        self.table.header = true;
                        self.pending_header = Some(text.to_vec());
                        return Ok(Status::Done);
                    }
                    None => {
                        // A second line that is not numbers: read as comma-separated (never a
                        // guessed decimal comma), to be refused below.
                        self.delimiter = Some(Delimiter::Byte(b','));
                        Delimiter::Byte(b',')
                    }
                }
            }
        };
        let comma = match self.decimal {
            DecimalState::Point => false,
            DecimalState::Comma => true,
            DecimalState::Undecided => {
                let content = &text[..memchr::memchr(b'#', text).unwrap_or(text.len())];
                memchr::memchr(b',', content).is_some()
            }
        };
        let fast = delimiter != Delimiter::Byte(b'\t')
            && if comma {
                self.fast::<b','>(text, first, delimiter)
            } else {
                self.fast::<b'.'>(text, first, delimiter)
            };
        // A short row (`1,2,` in three columns) may end with an empty cell: read carefully.
        if fast && self.fields.len() == self.row_width().unwrap_or(self.fields.len()) {
            self.decide_decimal(text, comma);
            self.push_row(line, None)?;
            return Ok(Status::Done);
        }
        self.careful(text, line, delimiter, comma)
    }

    /// The columns a row must have: the first row's, or before it the header's names.
    fn row_width(&self) -> Option<usize> {
        match (self.table.columns.len(), self.table.names.len()) {
            (0, 0) => None,
            (0, n) | (n, _) => Some(n),
        }
    }

    /// Plain numbers only, every one finite: `self.fields` filled, or `false` for the careful
    /// path to decide.
    #[inline]
    fn fast<const DEC: u8>(&mut self, text: &[u8], first: usize, delimiter: Delimiter) -> bool {
        self.fields.clear();
        let mut p = first;
        loop {
            // At the start of a field, blanks skipped.
            match parse_number::<DEC>(&text[p..]) {
                Some((v, n)) if self.fields.len() <= MAX_COLUMNS && v.is_finite() => {
                    self.fields.push(v);
                    p += n;
                }
                // Past the limit: refused by the column count, whatever follows.
                Some(_) if self.fields.len() > MAX_COLUMNS => return true,
                _ => return false,
            }
            let after = p;
            while p < text.len() && is_blank(text[p]) {
                p += 1;
            }
            if p == text.len() || text[p] == b'#' {
                return true;
            }
            match delimiter {
                Delimiter::Byte(d) if text[p] == d => p += 1,
                Delimiter::Whitespace if p > after => {}
                _ => return false,
            }
            while p < text.len() && is_blank(text[p]) {
                p += 1;
            }
            if p == text.len() || text[p] == b'#' {
                return true;
            }
        }
    }
}

fn unclosed(line: usize, text: &[u8]) -> UploadError {
    InvalidInput::new(
        format!("line {line}"),
        excerpt(text),
        "holds a quoted field that is never closed",
    )
    .into()
}

#[cfg(test)]
mod tests;
