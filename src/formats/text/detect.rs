//! How an upload is delimited and which decimal separator it uses, from its first line to read,
//! and its header's names.

use super::{DecimalState, TextReader};
use crate::formats::excerpt;
use crate::formats::fields::{self, Delimiter, End, Separators, Span};
use crate::formats::number::{read_cell, Cell};
use crate::formats::{Decimal, FieldDelimiter, UploadError};
use crate::spectral::InvalidInput;

impl TextReader {
    /// The delimiter and decimal separator, from the first line to read (`None`: a line that no
    /// reading gives numbers, a header kept until a data line decides).
    pub(super) fn detect(
        &mut self,
        text: &[u8],
        seps: Separators,
        line: usize,
    ) -> Result<Option<(Delimiter, DecimalState)>, UploadError> {
        let auto = match self.decimal_option {
            Decimal::Point => DecimalState::Point,
            Decimal::Comma => DecimalState::Comma,
            Decimal::Auto => DecimalState::Undecided,
        };
        let fixed = match self.delimiter_option {
            Some(FieldDelimiter::Comma) => Some(Delimiter::Byte(b',')),
            Some(FieldDelimiter::Semicolon) => Some(Delimiter::Byte(b';')),
            Some(FieldDelimiter::Tab) => Some(Delimiter::Byte(b'\t')),
            Some(FieldDelimiter::Whitespace) => Some(Delimiter::Whitespace),
            None => None,
        };
        Ok(Some(match fixed {
            Some(Delimiter::Byte(b',')) => (Delimiter::Byte(b','), DecimalState::Point),
            Some(d) => (d, auto),
            None if seps.semicolon => (Delimiter::Byte(b';'), auto),
            None if seps.comma => match self.decimal_option {
                Decimal::Comma => (Delimiter::Whitespace, DecimalState::Comma),
                Decimal::Point => (Delimiter::Byte(b','), DecimalState::Point),
                Decimal::Auto if !seps.tab => (Delimiter::Byte(b','), DecimalState::Point),
                Decimal::Auto => {
                    let csv = self.reads_as_numbers(text, Delimiter::Byte(b','), false);
                    let tsv = self.reads_as_numbers(text, Delimiter::Whitespace, true);
                    match (csv, tsv) {
                        (true, false) => (Delimiter::Byte(b','), DecimalState::Point),
                        (false, true) => (Delimiter::Whitespace, DecimalState::Comma),
                        (false, false) => return Ok(None),
                        (true, true) => return Err(InvalidInput::new(
                            format!("line {line}"),
                            excerpt(text),
                            "reads both as comma-separated numbers and as tab-separated numbers \
                                 with decimal commas: set delimiter=comma, or decimal=comma",
                        )
                        .into()),
                    }
                }
            },
            None if seps.tab => (Delimiter::Whitespace, auto),
            None => (
                Delimiter::Whitespace,
                if auto == DecimalState::Undecided {
                    DecimalState::Point
                } else {
                    auto
                },
            ),
        }))
    }

    /// Whether every field of `text` read this way is a number (or a missing cell).
    fn reads_as_numbers(&mut self, text: &[u8], delimiter: Delimiter, comma: bool) -> bool {
        let mut spans = std::mem::take(&mut self.spans);
        let ok = matches!(
            fields::split(text, delimiter, &mut spans),
            Ok(End::Complete { .. })
        ) && spans.iter().all(|s| {
            read_cell(fields::field(text, *s, &mut self.scratch), comma) != Cell::NotNumber
        }) && !spans.is_empty();
        self.spans = spans;
        ok
    }

    /// A header's names. Whitespace-separated with a tab in it: split at tabs only, so a name
    /// may hold spaces.
    pub(super) fn names(&mut self, text: &[u8], delimiter: Delimiter) -> Vec<String> {
        let delimiter =
            if delimiter == Delimiter::Whitespace && memchr::memchr(b'\t', text).is_some() {
                Delimiter::Byte(b'\t')
            } else {
                delimiter
            };
        let mut spans = std::mem::take(&mut self.spans);
        let names = match fields::split(text, delimiter, &mut spans) {
            Ok(End::Complete { .. }) => self.names_of(text, &spans),
            _ => Vec::new(),
        };
        self.spans = spans;
        names
    }

    fn names_of(&mut self, text: &[u8], spans: &[Span]) -> Vec<String> {
        spans
            .iter()
            .map(|s| fields::name(fields::field(text, *s, &mut self.scratch)))
            .collect()
    }
}
