//! UMTRI ERD files (text data), the exchange format of LTPP's profile files and ProVAL.
//!
//! Over 400 lines: the header description below (which fields are relied on, and why) is a third
//! of it; the reader itself is one concern.
//!
//! An ERD file, as UMTRI's description of the format ("The ERD File Specification") lays it out,
//! is a text header and a data part. What ridespec relies on:
//!
//! * line 1 starts with `ERDFILEV2` (`ERDFILEV2.00`): the file is ERD;
//! * line 2 holds comma- or blank-separated fields of which field 1 is the channel count, field 2
//!   the sample count per channel and field 6 the spacing of the samples (in `XUNITS`). LTPP's
//!   files read `      3,   6295,     -1,      1,      5,       0.0250,     -1,`. Fields 3, 4, 5
//!   and 7 describe how the numbers are stored (text or binary, records per line, bytes per
//!   number, the type of the independent variable): they must be numbers, and are otherwise taken
//!   as they stand, since the data this reader accepts are always text rows;
//! * keyword lines follow, the keyword in columns 1-8 and its value after: `UNITSNAM` (one unit
//!   per channel, blank separated: `m`, `cm`, `mm`, `in`, `ft`; when absent, the caller's
//!   `units`), `XUNITS` (the unit of the spacing: the same names; when absent, the caller's
//!   `distance_units`); every other keyword (`TITLE`, `SHORTNAM`, `LONGNAME`, `NAME`, `DATE`,
//!   `HISTORY`, ...) is descriptive and skipped; `END` ends the header;
//! * then one row per sample, the channels as columns separated by blanks (or commas); each
//!   channel is a track. A row with another number of values, a value that is not a finite
//!   number, or a row count that is not the declared sample count is refused, naming the line.
//!
//! ERD's binary variant keeps its numbers in a second file (`name.bin`), which a single upload
//! cannot carry; it is not read. The station of the first sample is the caller's `start_m`
//! (ERD has none), 0 by default.

use super::{
    is_blank, long_line, parse_number, TableOptions, UploadError, BOM, MAX_COLUMNS, MAX_LINE_BYTES,
};
use crate::spectral::units::{METRES_PER_FOOT, METRES_PER_INCH};
use crate::spectral::{InvalidInput, Profile, Units};

/// What the first line of an ERD file starts with.
pub const ERD_MAGIC: &[u8] = b"ERDFILEV2";
/// Most header lines before `END`.
pub const MAX_ERD_HEADER_LINES: usize = 256;
/// Most channels (tracks) in an ERD upload.
pub const MAX_ERD_CHANNELS: usize = MAX_COLUMNS;

#[derive(Debug, Clone, Copy, PartialEq)]
struct Layout {
    channels: usize,
    samples: usize,
    spacing: f64,
}

/// An incremental reader of an ERD upload: `feed` chunks as they arrive, then `finish`.
#[derive(Debug)]
pub struct ErdReader {
    max_samples: usize,
    carry: Vec<u8>,
    line: usize,
    layout: Option<Layout>,
    in_data: bool,
    /// Metres per unit of each channel, from `UNITSNAM`.
    units: Option<Vec<f64>>,
    /// Metres per unit of the spacing, from `XUNITS`.
    xunits: Option<f64>,
    columns: Vec<Vec<f64>>,
    row: Vec<f64>,
}

impl ErdReader {
    /// A reader that refuses a declared sample count over `max_samples`.
    pub fn new(max_samples: usize) -> Self {
        Self {
            max_samples,
            carry: Vec::new(),
            line: 0,
            layout: None,
            in_data: false,
            units: None,
            xunits: None,
            columns: Vec::new(),
            row: Vec::with_capacity(MAX_ERD_CHANNELS + 1),
        }
    }

    /// Read one chunk; a line may span chunks.
    ///
    /// # Errors
    /// A malformed header, a row that does not fit the declared layout, more rows than declared,
    /// or a line over [`MAX_LINE_BYTES`]: an [`UploadError`] naming the line.
    pub fn feed(&mut self, mut chunk: &[u8]) -> Result<(), UploadError> {
        if !self.carry.is_empty() {
            match memchr::memchr(b'\n', chunk) {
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
        let mut start = 0;
        for end in memchr::memchr_iter(b'\n', chunk) {
            self.line(&chunk[start..end])?;
            start = end + 1;
        }
        self.carry.extend_from_slice(&chunk[start..]);
        self.check_carry()
    }

    /// The profile: channels as tracks, in metres, at the declared spacing.
    ///
    /// # Errors
    /// A header without `END`, fewer rows than declared, or a profile the core refuses (fewer
    /// than 2 samples, a start that is not finite): an [`UploadError`].
    pub fn finish(mut self, opts: &TableOptions) -> Result<Profile, UploadError> {
        let rest = std::mem::take(&mut self.carry);
        if !rest.is_empty() {
            self.line(&rest)?;
        }
        let Some(layout) = self.layout.filter(|_| self.in_data) else {
            return Err(InvalidInput::new(
                format!("line {}", self.line + 1),
                "end of upload",
                "the ERD header ends with an END line before the data",
            )
            .into());
        };
        let rows = self.columns.first().map_or(0, Vec::len);
        if rows != layout.samples {
            return Err(InvalidInput::new(
                format!("line {}", self.line + 1),
                format!("{rows} rows"),
                format!("line 2 declares {} samples", layout.samples),
            )
            .into());
        }
        let factors = self
            .units
            .unwrap_or_else(|| vec![opts.units.to_metres(); layout.channels]);
        for (column, f) in self.columns.iter_mut().zip(factors) {
            if f != 1.0 {
                column.iter_mut().for_each(|z| *z *= f);
            }
        }
        let metres = self.xunits.unwrap_or(opts.distance_units.to_metres());
        let start = opts.start_m.unwrap_or(0.0) * opts.distance_units.to_metres();
        Ok(Profile::uniform(
            self.columns,
            layout.spacing * metres,
            start,
            Units::M,
        )?)
    }

    fn check_carry(&self) -> Result<(), UploadError> {
        if self.carry.len() > MAX_LINE_BYTES {
            return Err(long_line(self.line + 1, &self.carry));
        }
        Ok(())
    }

    fn line(&mut self, text: &[u8]) -> Result<(), UploadError> {
        self.line += 1;
        if text.len() > MAX_LINE_BYTES {
            return Err(long_line(self.line, text));
        }
        let text = text.strip_suffix(b"\r").unwrap_or(text);
        if self.line == 1
            && text
                .strip_prefix(BOM)
                .unwrap_or(text)
                .iter()
                .all(u8::is_ascii_whitespace)
        {
            // Blank lines before ERDFILEV2: lines are counted from that one.
            self.line = 0;
            return Ok(());
        }
        if self.in_data {
            return self.data_row(text);
        }
        let at = format!("line {}", self.line);
        match self.line {
            1 => {
                let text = text.strip_prefix(BOM).unwrap_or(text);
                if !text.trim_ascii_start().starts_with(ERD_MAGIC) {
                    return Err(InvalidInput::new(
                        at,
                        String::from_utf8_lossy(text),
                        "an ERD file starts with ERDFILEV2.00",
                    )
                    .into());
                }
                Ok(())
            }
            2 => {
                self.layout = Some(self.layout_line(text)?);
                Ok(())
            }
            n if n > MAX_ERD_HEADER_LINES => Err(InvalidInput::new(
                at,
                String::from_utf8_lossy(text),
                format!("no END line within the first {MAX_ERD_HEADER_LINES} lines"),
            )
            .into()),
            _ => self.keyword_line(text),
        }
    }

    /// Line 2: channel count, sample count and spacing (fields 1, 2 and 6).
    fn layout_line(&self, text: &[u8]) -> Result<Layout, UploadError> {
        let s = String::from_utf8_lossy(text);
        let fields: Vec<&str> = s
            .split(|c: char| c == ',' || c.is_ascii_whitespace())
            .filter(|f| !f.is_empty())
            .collect();
        let bad = |message: String| -> UploadError {
            InvalidInput::new("line 2", s.trim(), message).into()
        };
        if fields.len() < 6 {
            return Err(bad(format!(
                "needs at least 6 fields (channels, samples, ..., spacing), has {}",
                fields.len()
            )));
        }
        for (i, f) in fields.iter().enumerate() {
            if f.parse::<f64>().is_err() {
                return Err(InvalidInput::new(
                    format!("line 2, field {}", i + 1),
                    f,
                    "is not a number",
                )
                .into());
            }
        }
        let count = |i: usize, what: &str, max: usize| -> Result<usize, UploadError> {
            match fields[i].parse::<usize>() {
                Ok(n) if (1..=max).contains(&n) => Ok(n),
                Ok(n) if n > max && what == "sample" => {
                    Err(UploadError::TooManySamples { limit: max })
                }
                _ => Err(InvalidInput::new(
                    format!("line 2, field {}", i + 1),
                    fields[i],
                    format!("the {what} count must be a whole number from 1 to {max}"),
                )
                .into()),
            }
        };
        let channels = count(0, "channel", MAX_ERD_CHANNELS)?;
        let samples = count(1, "sample", self.max_samples)?;
        let spacing: f64 = fields[5].parse().unwrap_or(f64::NAN);
        if !(spacing.is_finite() && spacing > 0.0) {
            return Err(InvalidInput::new(
                "line 2, field 6",
                fields[5],
                "the spacing must be a finite number greater than zero",
            )
            .into());
        }
        Ok(Layout {
            channels,
            samples,
            spacing,
        })
    }

    fn keyword_line(&mut self, text: &[u8]) -> Result<(), UploadError> {
        let cut = text.len().min(8);
        let keyword = String::from_utf8_lossy(&text[..cut])
            .trim()
            .to_ascii_uppercase();
        let value = String::from_utf8_lossy(&text[cut..]);
        let at = format!("line {}", self.line);
        let channels = self.layout.map_or(0, |l| l.channels);
        match keyword.as_str() {
            "END" => {
                self.in_data = true;
                self.columns = vec![Vec::new(); channels];
            }
            "UNITSNAM" => {
                let names: Vec<&str> = value.split_ascii_whitespace().collect();
                if names.len() != channels {
                    return Err(InvalidInput::new(
                        format!("{at} (UNITSNAM)"),
                        value.trim(),
                        format!("needs one unit per channel ({channels})"),
                    )
                    .into());
                }
                let factors = names
                    .iter()
                    .map(|n| length_unit(n).ok_or(n))
                    .collect::<Result<Vec<_>, _>>()
                    .map_err(|n| {
                        InvalidInput::new(
                            format!("{at} (UNITSNAM)"),
                            n,
                            "an elevation unit must be m, cm, mm, in or ft",
                        )
                    })?;
                self.units = Some(factors);
            }
            "XUNITS" => {
                let name = value.trim();
                self.xunits = Some(length_unit(name).ok_or_else(|| {
                    InvalidInput::new(
                        format!("{at} (XUNITS)"),
                        name,
                        "the distance unit must be m, cm, mm, in or ft",
                    )
                })?);
            }
            _ => {}
        }
        Ok(())
    }

    fn data_row(&mut self, text: &[u8]) -> Result<(), UploadError> {
        let channels = self.columns.len();
        self.row.clear();
        let mut p = 0;
        loop {
            while p < text.len() && (is_blank(text[p]) || text[p] == b',') {
                p += 1;
            }
            if p == text.len() {
                break;
            }
            let Some((v, n)) = parse_number::<b'.'>(&text[p..]) else {
                let end = text[p..]
                    .iter()
                    .position(|&b| is_blank(b) || b == b',')
                    .map_or(text.len(), |e| p + e.max(1));
                return Err(InvalidInput::new(
                    format!("line {}, column {}", self.line, self.row.len() + 1),
                    String::from_utf8_lossy(&text[p..end]),
                    "is not a number",
                )
                .into());
            };
            if !v.is_finite() {
                return Err(InvalidInput::new(
                    format!("line {}, column {}", self.line, self.row.len() + 1),
                    v,
                    "must be a finite number",
                )
                .into());
            }
            if self.row.len() == channels {
                return Err(self.wrong_width(channels + 1));
            }
            self.row.push(v);
            p += n;
            if p < text.len() && !(is_blank(text[p]) || text[p] == b',') {
                return Err(InvalidInput::new(
                    format!("line {}, column {}", self.line, self.row.len()),
                    String::from_utf8_lossy(&text[p - n..text.len().min(p + 8)]),
                    "is not a number",
                )
                .into());
            }
        }
        if self.row.is_empty() {
            return Ok(());
        }
        if self.row.len() != channels {
            return Err(self.wrong_width(self.row.len()));
        }
        let declared = self.layout.map_or(0, |l| l.samples);
        if self.columns[0].len() >= declared {
            return Err(InvalidInput::new(
                format!("line {}", self.line),
                "one row more",
                format!("line 2 declares {declared} samples"),
            )
            .into());
        }
        for (col, &v) in self.columns.iter_mut().zip(&self.row) {
            col.push(v);
        }
        Ok(())
    }

    fn wrong_width(&self, got: usize) -> UploadError {
        InvalidInput::new(
            format!("line {}", self.line),
            format!("{got} values"),
            format!(
                "every row needs one value per channel ({} declared on line 2)",
                self.columns.len()
            ),
        )
        .into()
    }
}

/// Metres per unit of a length unit's name (any case).
pub fn length_unit(name: &str) -> Option<f64> {
    match name.to_ascii_lowercase().as_str() {
        "m" => Some(1.0),
        "cm" => Some(1e-2),
        "mm" => Some(1e-3),
        "in" => Some(METRES_PER_INCH),
        "ft" => Some(METRES_PER_FOOT),
        _ => None,
    }
}

/// Read a whole ERD upload held in memory.
///
/// # Errors
/// As [`ErdReader::feed`] and [`ErdReader::finish`].
pub fn read_erd(
    bytes: &[u8],
    opts: &TableOptions,
    max_samples: usize,
) -> Result<Profile, UploadError> {
    let mut reader = ErdReader::new(max_samples);
    reader.feed(bytes)?;
    reader.finish(opts)
}
