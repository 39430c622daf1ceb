//! Uploads read into a [`Profile`](crate::spectral::Profile).
//!
//! [`TextReader`] reads delimited text incrementally, chunk by chunk as a request body arrives:
//! comma, semicolon, or whitespace (spaces and tabs) separated; `#` starts a comment; blank lines
//! are skipped; the first line may be a header (any field that is not a number makes it one).
//! One column is elevations (a spacing is then required); two are station, elevation; more are
//! station, then one elevation column per track.
//!
//! Not the `csv` crate: whitespace-separated profiles (the commonest export of profilers, runs of
//! spaces between columns) are not a single-byte delimiter it can split, and parsing straight from
//! the body's byte chunks into `f64` columns with `fast-float2` keeps every line allocation-free.

use crate::spectral::{InvalidInput, Profile, Units};

/// Longest line accepted (bytes); a profile row is tens of bytes.
pub const MAX_LINE_BYTES: usize = 64 * 1024;
/// Most columns in an upload (a station and up to 15 tracks).
pub const MAX_COLUMNS: usize = 16;

/// Why an upload was refused.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum UploadError {
    #[error(transparent)]
    Invalid(#[from] InvalidInput),
    #[error("the profile has more than {limit} samples")]
    TooManySamples { limit: usize },
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Delimiter {
    Byte(u8),
    Whitespace,
}

/// The numeric columns of an upload, in order.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Table {
    pub columns: Vec<Vec<f64>>,
    /// Whether the first line was taken as a header.
    pub header: bool,
}

/// An incremental reader of delimited numeric text.
#[derive(Debug)]
pub struct TextReader {
    max_rows: usize,
    carry: Vec<u8>,
    line: usize,
    delimiter: Option<Delimiter>,
    table: Table,
    fields: Vec<f64>,
}

impl TextReader {
    /// A reader that refuses more than `max_rows` data rows.
    pub fn new(max_rows: usize) -> Self {
        Self {
            max_rows,
            carry: Vec::new(),
            line: 0,
            delimiter: None,
            table: Table::default(),
            fields: Vec::with_capacity(MAX_COLUMNS),
        }
    }

    /// Read one chunk; a line may span chunks.
    pub fn feed(&mut self, mut chunk: &[u8]) -> Result<(), UploadError> {
        if !self.carry.is_empty() {
            match memchr(b'\n', chunk) {
                None => {
                    self.carry.extend_from_slice(chunk);
                    return self.check_carry();
                }
                Some(i) => {
                    self.carry.extend_from_slice(&chunk[..i]);
                    let line = std::mem::take(&mut self.carry);
                    self.line(&line)?;
                    self.carry = line;
                    self.carry.clear();
                    chunk = &chunk[i + 1..];
                }
            }
        }
        let Some(last) = memrchr(b'\n', chunk) else {
            self.carry.extend_from_slice(chunk);
            return self.check_carry();
        };
        for line in chunk[..last].split(|&b| b == b'\n') {
            self.line(line)?;
        }
        self.carry.extend_from_slice(&chunk[last + 1..]);
        self.check_carry()
    }

    /// The columns read, after the last (unterminated) line.
    pub fn finish(mut self) -> Result<Table, UploadError> {
        let rest = std::mem::take(&mut self.carry);
        self.line(&rest)?;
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

    fn check_carry(&self) -> Result<(), UploadError> {
        if self.carry.len() > MAX_LINE_BYTES {
            return Err(InvalidInput::new(
                format!("line {}", self.line + 1),
                String::from_utf8_lossy(&self.carry[..64]),
                format!("is longer than {MAX_LINE_BYTES} bytes"),
            )
            .into());
        }
        Ok(())
    }

    fn line<'a>(&mut self, raw: &'a [u8]) -> Result<(), UploadError> {
        self.line += 1;
        let mut text = raw;
        if let Some(hash) = memchr(b'#', text) {
            text = &text[..hash];
        }
        let text = text.trim_ascii();
        if text.is_empty() {
            return Ok(());
        }
        let delimiter = *self.delimiter.get_or_insert_with(|| {
            if text.contains(&b',') {
                Delimiter::Byte(b',')
            } else if text.contains(&b';') {
                Delimiter::Byte(b';')
            } else {
                Delimiter::Whitespace
            }
        });
        self.fields.clear();
        let mut bad: Option<(usize, &[u8])> = None;
        let mut push = |fields: &mut Vec<f64>, token: &'a [u8]| {
            let token = token.trim_ascii();
            match fast_float2::parse::<f64, _>(token) {
                Ok(v) => fields.push(v),
                Err(_) => {
                    if bad.is_none() {
                        bad = Some((fields.len(), token));
                    }
                    fields.push(f64::NAN);
                }
            }
        };
        match delimiter {
            Delimiter::Byte(d) => text
                .split(|&b| b == d)
                .for_each(|t| push(&mut self.fields, t)),
            Delimiter::Whitespace => text
                .split(|b| b.is_ascii_whitespace())
                .filter(|t| !t.is_empty())
                .for_each(|t| push(&mut self.fields, t)),
        }
        let line = self.line;
        if let Some((column, token)) = bad {
            if self.table.columns.is_empty() && !self.table.header {
                // The first line with a field that is not a number is a header.
                self.table.header = true;
                return Ok(());
            }
            return Err(InvalidInput::new(
                format!("line {line}, column {}", column + 1),
                String::from_utf8_lossy(token),
                "is not a number",
            )
            .into());
        }
        if self.table.columns.is_empty() {
            if self.fields.len() > MAX_COLUMNS {
                return Err(InvalidInput::new(
                    format!("line {line}"),
                    format!("{} columns", self.fields.len()),
                    format!("an upload has at most {MAX_COLUMNS} columns"),
                )
                .into());
            }
            self.table.columns = vec![Vec::new(); self.fields.len()];
        } else if self.fields.len() != self.table.columns.len() {
            return Err(InvalidInput::new(
                format!("line {line}"),
                format!("{} columns", self.fields.len()),
                format!(
                    "every row needs the {} columns of the first",
                    self.table.columns.len()
                ),
            )
            .into());
        }
        if self.table.columns[0].len() >= self.max_rows {
            return Err(UploadError::TooManySamples {
                limit: self.max_rows,
            });
        }
        for (c, (col, &v)) in self.table.columns.iter_mut().zip(&self.fields).enumerate() {
            if !v.is_finite() {
                return Err(InvalidInput::new(
                    format!("line {line}, column {}", c + 1),
                    v,
                    "must be a finite number",
                )
                .into());
            }
            col.push(v);
        }
        Ok(())
    }
}

fn memchr(needle: u8, haystack: &[u8]) -> Option<usize> {
    haystack.iter().position(|&b| b == needle)
}

fn memrchr(needle: u8, haystack: &[u8]) -> Option<usize> {
    haystack.iter().rposition(|&b| b == needle)
}

/// How to read a table as a profile.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct TableOptions {
    /// Required for one column; for stations, the spacing to resample at (median spacing if `None`).
    pub spacing_m: Option<f64>,
    pub units: Units,
    /// Station of the first sample for one column (default 0).
    pub start_m: Option<f64>,
}

/// A profile from a table: one column of elevations, or stations then one column per track.
pub fn table_to_profile(table: Table, opts: &TableOptions) -> Result<Profile, InvalidInput> {
    let mut columns = table.columns;
    if columns.len() == 1 {
        let Some(dx) = opts.spacing_m else {
            return Err(InvalidInput::new(
                "spacing_m",
                "missing",
                "a one-column upload (elevations only) needs spacing_m",
            ));
        };
        return Profile::uniform(columns, dx, opts.start_m.unwrap_or(0.0), opts.units);
    }
    let stations = columns.remove(0);
    Profile::from_stations(&stations, columns, opts.spacing_m, opts.units)
}

/// Read a whole upload held in memory.
pub fn read_text(bytes: &[u8], max_rows: usize) -> Result<Table, UploadError> {
    let mut reader = TextReader::new(max_rows);
    reader.feed(bytes)?;
    reader.finish()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_every_delimiter_with_header_and_comments() {
        for text in [
            "# profile\nx,z\n0,1\n0.5,2 # trailing\n\n1,3\n",
            "x;z\r\n0;1\r\n0.5;2\r\n1;3",
            "0\t1\n0.5\t 2\n  1    3\n",
        ] {
            let t = read_text(text.as_bytes(), 100).unwrap();
            assert_eq!(
                t.columns,
                vec![vec![0.0, 0.5, 1.0], vec![1.0, 2.0, 3.0]],
                "{text:?}"
            );
        }
    }

    #[test]
    fn lines_split_across_chunks_read_the_same() {
        let text = b"station elevation\n478.00 583.1370\n478.25 583.1337\n478.50 583.1300\n";
        let whole = read_text(text, 100).unwrap();
        for size in 1..text.len() {
            let mut r = TextReader::new(100);
            for chunk in text.chunks(size) {
                r.feed(chunk).unwrap();
            }
            assert_eq!(r.finish().unwrap(), whole, "chunk size {size}");
        }
    }

    #[test]
    fn rejections_say_where() {
        let e = read_text(b"1,2\n3,x\n", 10).unwrap_err();
        assert_eq!(
            e,
            UploadError::Invalid(InvalidInput::new(
                "line 2, column 2",
                "x",
                "is not a number"
            ))
        );
        let e = read_text(b"1,2\n3\n", 10).unwrap_err();
        assert!(matches!(e, UploadError::Invalid(ref i) if i.field == "line 2"));
        let e = read_text(b"1\n2\nnan\n", 10).unwrap_err();
        assert!(matches!(e, UploadError::Invalid(ref i) if i.field == "line 3, column 1"));
        assert_eq!(
            read_text(b"1\n2\n3\n", 2).unwrap_err(),
            UploadError::TooManySamples { limit: 2 }
        );
        assert!(read_text(b"# nothing\n", 2).is_err());
    }
}
