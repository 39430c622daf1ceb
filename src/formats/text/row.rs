//! One row: read field by field when the fast path cannot (quotes, missing cells, a header, a
//! refusal), then checked and appended to the table.

use super::{DecimalState, Status, TextReader};
use crate::formats::fields::{self, Delimiter, End};
use crate::formats::number::{read_cell, Cell};
use crate::formats::{excerpt, Missing, UploadError, MAX_COLUMNS, MAX_GAP_M};
use crate::spectral::InvalidInput;

impl TextReader {
    /// Field by field: quotes, missing cells, a header, or the refusal naming the column.
    pub(super) fn careful(
        &mut self,
        text: &[u8],
        line: usize,
        delimiter: Delimiter,
        comma: bool,
    ) -> Result<Status, UploadError> {
        let header_allowed = self.table.columns.is_empty() && !self.table.header;
        let mut spans = std::mem::take(&mut self.spans);
        let split = fields::split(text, delimiter, &mut spans);
        let end = match split {
            Ok(End::Open) => {
                self.spans = spans;
                return Ok(Status::Open);
            }
            Ok(End::Complete { trailing }) => trailing,
            Err(_) if header_allowed => {
                // A header whose fields cannot be split is still a header, without names.
                self.table.header = true;
                self.spans = spans;
                return Ok(Status::Done);
            }
            Err((at, message)) => {
                self.spans = spans;
                return Err(InvalidInput::new(
                    format!("line {line}"),
                    excerpt(&text[at..]),
                    message,
                )
                .into());
            }
        };
        self.fields.clear();
        let mut not_number = None;
        let mut missing = None;
        for (c, span) in spans.iter().enumerate() {
            let cell = fields::field(text, *span, &mut self.scratch);
            match read_cell(cell, comma) {
                Cell::Number(v) => self.fields.push(v),
                Cell::Missing => {
                    missing.get_or_insert((c, fields::name(cell)));
                    self.fields.push(f64::NAN);
                }
                Cell::NotNumber => {
                    not_number.get_or_insert((c, fields::name(cell)));
                    self.fields.push(f64::NAN);
                }
            }
        }
        if let Some((c, cell)) = not_number {
            if header_allowed {
                self.table.header = true;
                self.spans = spans;
                self.table.names = self.names(text, delimiter);
                return Ok(Status::Done);
            }
            self.spans = spans;
            let message = if comma && cell.contains('.') {
                "is not a number with a decimal comma (set decimal=point if the file's numbers use points)"
            } else {
                "is not a number"
            };
            return Err(
                InvalidInput::new(format!("line {line}, column {}", c + 1), cell, message).into(),
            );
        }
        self.spans = spans;
        self.decide_decimal(text, comma);
        // `1,2,` ends with an empty cell when the table has one column more.
        if end && self.row_width() == Some(self.fields.len() + 1) {
            missing.get_or_insert((self.fields.len(), String::new()));
            self.fields.push(f64::NAN);
        }
        self.push_row(line, missing)?;
        Ok(Status::Done)
    }

    /// A data row read in an undecided decimal: its separator decides.
    pub(super) fn decide_decimal(&mut self, text: &[u8], comma: bool) {
        if self.decimal == DecimalState::Undecided {
            if comma {
                self.decimal = DecimalState::Comma;
            } else if memchr::memchr(b'.', text).is_some() {
                self.decimal = DecimalState::Point;
            }
        }
    }

    /// `self.fields` as a row (NaN for a missing cell, the first of which is `missing`).
    pub(super) fn push_row(
        &mut self,
        line: usize,
        missing: Option<(usize, String)>,
    ) -> Result<(), UploadError> {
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
        let row = self.table.columns[0].len();
        if row >= self.max_rows {
            return Err(UploadError::TooManySamples {
                limit: self.max_rows,
            });
        }
        if let Some(c) = self.fields.iter().position(|v| v.is_infinite()) {
            let v = self.fields[c];
            return Err(InvalidInput::new(
                format!("line {line}, column {}", c + 1),
                v,
                "must be a finite number",
            )
            .into());
        }
        if let Some((c, cell)) = missing {
            if self.missing == Missing::Error {
                return Err(InvalidInput::new(
                    format!("line {line}, column {}", c + 1),
                    if cell.is_empty() { "(blank)".into() } else { cell },
                    format!("is a missing value: set missing=interpolate to fill gaps of up to {MAX_GAP_M} m linearly"),
                )
                .into());
            }
            self.table.missing.push((row, line));
        }
        self.make_room(1, self.fed);
        for (col, &v) in self.table.columns.iter_mut().zip(&self.fields) {
            col.push(v);
        }
        self.table.lines.push(row, line);
        Ok(())
    }
}
