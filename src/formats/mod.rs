//! Uploads read into a [`Profile`](crate::spectral::Profile).
//!
//! [`TextReader`] reads delimited text incrementally, chunk by chunk as a request body arrives:
//! comma, semicolon, or whitespace (spaces and tabs) separated, or as `delimiter=` says; fields
//! may be quoted (RFC 4180: `"..."`, `""` for a quote inside, delimiters and newlines allowed
//! inside); `#` outside quotes starts a comment; blank lines are skipped; a UTF-8 byte order mark
//! is dropped; the first line may be a header (any field that is not a number makes it one, and
//! its names are kept).
//!
//! Decimal commas (`478,00;583,1370`) are read when the delimiter is `;` or a tab (or runs of
//! whitespace) and the numbers use `,`, or when `decimal=comma` says so; never guessed where `,` is
//! the delimiter. A line that reads both ways (a comma and a tab in it) is refused, naming the
//! option to set.
//!
//! [`table_to_upload`] then picks the columns (`station=`, `tracks=`, by header name or 1-based
//! index; by default the first column is the stations and the rest are tracks, refused when a
//! name does not look like an elevation: see [`NOT_ELEVATION_WORDS`]), fills short gaps when
//! `missing=interpolate` asks (see [`MAX_GAP_M`]), and makes the profile.
//!
//! Not the `csv` crate: whitespace-separated profiles (the commonest export of profilers, runs of
//! spaces between columns) are not a single-byte delimiter it can split, and parsing straight from
//! the body's byte chunks into `f64` columns with `fast-float2` keeps every plain line
//! allocation-free.

mod columns;
pub mod erd;
mod fields;
mod missing;
mod number;
pub mod opencrg;
mod text;
pub mod upload;

pub use columns::{parse_column_list, ColumnRef, NOT_ELEVATION_WORDS};
pub use missing::{GAP_TOLERANCE, MAX_GAP_M};
pub use text::{RowLines, Table, TextReader};

use crate::spectral::report::ProfileColumns;
use crate::spectral::route::Route;
use crate::spectral::{DistanceUnits, InvalidInput, Profile, ProfileError, TooManySamples, Units};
pub(crate) use fields::is_blank;
pub(crate) use number::parse_number;
use serde::{Deserialize, Serialize};
use utoipa::ToSchema;

/// Longest line accepted (bytes); a profile row is tens of bytes.
pub const MAX_LINE_BYTES: usize = 64 * 1024;
/// Most columns in an upload (a station and up to 15 tracks).
pub const MAX_COLUMNS: usize = 16;
/// The UTF-8 byte order mark a text upload may start with (skipped).
pub(crate) const BOM: &[u8] = b"\xEF\xBB\xBF";

/// The first 64 bytes of `text`, as text: what an error quotes of a line (cut before it is
/// decoded, so a long line is never copied whole).
pub(crate) fn excerpt(text: &[u8]) -> String {
    String::from_utf8_lossy(&text[..text.len().min(64)]).into_owned()
}

/// A line of `text` over [`MAX_LINE_BYTES`], named by its number, with its first bytes.
pub(crate) fn long_line(line: usize, text: &[u8]) -> UploadError {
    InvalidInput::new(
        format!("line {line}"),
        excerpt(text),
        format!("is longer than {MAX_LINE_BYTES} bytes"),
    )
    .into()
}

/// Why an upload was refused.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum UploadError {
    #[error(transparent)]
    Invalid(#[from] InvalidInput),
    #[error("the profile has more than {limit} samples")]
    TooManySamples { limit: usize },
}

/// The decimal separator of an upload's numbers.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize, ToSchema)]
#[serde(rename_all = "lowercase")]
pub enum Decimal {
    /// A point, or a comma when the delimiter is `;`, a tab or whitespace and the numbers use one.
    #[default]
    Auto,
    Point,
    /// A comma (the delimiter is then `;`, a tab or whitespace, never `,`).
    Comma,
}

/// How an upload's fields are separated (detected when not given).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, ToSchema)]
#[serde(rename_all = "lowercase")]
pub enum FieldDelimiter {
    Comma,
    Semicolon,
    /// One tab between fields, so that two tabs are a blank cell between them.
    Tab,
    /// Runs of spaces and tabs.
    Whitespace,
}

/// What a blank or `NaN` cell means.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize, ToSchema)]
#[serde(rename_all = "lowercase")]
pub enum Missing {
    /// Refused, naming its line and column.
    #[default]
    Error,
    /// Filled linearly between its measured neighbours when the gap is at most [`MAX_GAP_M`]
    /// (never at the ends), with a warning giving the count.
    Interpolate,
}

/// How to read a table as a profile.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct TableOptions {
    /// Required for one column; for stations, the spacing to resample at (median spacing if `None`).
    pub spacing_m: Option<f64>,
    pub units: Units,
    /// Station of the first sample for one column (default 0).
    pub start_m: Option<f64>,
    /// Units of the stations column, `spacing_m` and `start_m` (default m).
    pub distance_units: DistanceUnits,
}

/// How to read delimited text and which of its columns to use (`decimal=`, `delimiter=`,
/// `missing=`, `station=`, `tracks=`).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ReadOptions {
    /// Read by [`TextReader::with_options`].
    pub decimal: Decimal,
    /// Read by [`TextReader::with_options`]; detected when `None`.
    pub delimiter: Option<FieldDelimiter>,
    /// Read by [`TextReader::with_options`] (cells kept as NaN) and [`table_to_upload`] (filled).
    pub missing: Missing,
    /// The station column (default: the first, unless the table has one column).
    pub station: Option<ColumnRef>,
    /// The elevation columns, one per track (default: every column but the station's and the
    /// coordinates').
    pub tracks: Option<Vec<ColumnRef>>,
    /// The latitude column (WGS 84 degrees); default the header's `lat` or `latitude`.
    pub lat: Option<ColumnRef>,
    /// The longitude column (WGS 84 degrees); default the header's `lon`, `lng` or `longitude`.
    pub lon: Option<ColumnRef>,
}

impl ReadOptions {
    /// Options that contradict each other, refused before a byte is read.
    ///
    /// # Errors
    /// `decimal=comma` with `delimiter=comma`, which cannot be told apart.
    pub fn check(&self) -> Result<(), UploadError> {
        if self.decimal == Decimal::Comma && self.delimiter == Some(FieldDelimiter::Comma) {
            return Err(InvalidInput::new(
                "decimal",
                "comma",
                "cannot be read with delimiter=comma: set delimiter=semicolon, tab or whitespace",
            )
            .into());
        }
        Ok(())
    }
}

/// A profile read from a table, with what the report says about its reading.
#[derive(Debug, Clone, PartialEq)]
pub struct TableProfile {
    pub profile: Profile,
    /// The columns used, by header name (or `column N` without a header).
    pub columns: ProfileColumns,
    /// For `Report.warnings` (the count of missing values filled).
    pub warnings: Vec<String>,
    /// Where the profile lies, when the table has latitude and longitude columns.
    pub route: Option<Route>,
}

/// [`table_to_upload`]'s profile alone (its columns and warnings dropped), with the default
/// [`ReadOptions`].
///
/// # Errors
/// As [`table_to_upload`].
pub fn table_to_profile(
    table: Table,
    opts: &TableOptions,
    max_samples: usize,
) -> Result<Profile, ProfileError> {
    table_to_upload(table, opts, &ReadOptions::default(), max_samples).map(|t| t.profile)
}

/// A profile from a table: the columns `read` chooses (one column of elevations, or stations then
/// one column per track), short gaps filled when `read.missing` asks.
///
/// `max_samples` bounds the samples per track a resampling of irregular stations may make (see
/// [`Profile::from_stations`]); the spacing a refusal names is the query string's `spacing_m`.
///
/// # Errors
/// A column choice that names no column (or a station among the tracks), default tracks whose
/// names are not elevations, a missing value that cannot be filled (naming its line and column),
/// and every refusal of [`Profile::uniform`] and [`Profile::from_stations`].
pub fn table_to_upload(
    table: Table,
    opts: &TableOptions,
    read: &ReadOptions,
    max_samples: usize,
) -> Result<TableProfile, ProfileError> {
    let mut chosen = columns::choose(table, read)?;
    let metres = opts.distance_units.to_metres();
    if let (Some(stations), true) = (chosen.station.as_mut(), metres != 1.0) {
        stations.iter_mut().for_each(|s| *s *= metres);
    }
    let spacing_m = opts.spacing_m.map(|d| d * metres);
    let start_m = opts.start_m.unwrap_or(0.0) * metres;
    let names = chosen.names;
    let mut tracks = chosen.tracks;
    let mut track_columns = chosen.track_columns;
    let coordinates = chosen.coordinates;
    if let Some(c) = &coordinates {
        // Filled as any column (missing=interpolate), then taken back.
        tracks.extend([c.lat.clone(), c.lon.clone()]);
        track_columns.extend([c.lat_column, c.lon_column]);
    }
    let mut warnings = Vec::new();
    let uniform = |dx| missing::Stations::Uniform { start: start_m, dx };
    let stations = match (&chosen.station, spacing_m) {
        (Some(x), _) => Some(missing::Stations::Given(x)),
        (None, Some(dx)) => Some(uniform(dx)),
        (None, None) => None,
    };
    if let (false, Some(stations)) = (chosen.missing.is_empty(), stations) {
        let filled = missing::fill(
            stations,
            &mut tracks,
            &track_columns,
            chosen.station_column,
            &chosen.missing,
        )?;
        if filled.cells > 0 {
            warnings.push(format!(
                "{} missing values in {} gaps filled by linear interpolation between their \
                 measured neighbours (missing=interpolate; gaps of at most {MAX_GAP_M} m)",
                filled.cells, filled.gaps
            ));
        }
    }
    let route = match coordinates {
        None => None,
        Some(c) => {
            let lon = tracks.pop().expect("pushed above");
            let lat = tracks.pop().expect("pushed above");
            let n = lat.len();
            let stations_m = match (&chosen.station, spacing_m) {
                (Some(x), _) => x.clone(),
                (None, Some(dx)) => (0..n).map(|i| start_m + i as f64 * dx).collect(),
                (None, None) => Vec::new(),
            };
            let lines = &chosen.lines;
            let line_of = |row: usize, is_lat: bool| {
                let column = if is_lat { c.lat_column } else { c.lon_column };
                format!("line {}, column {}", lines.line_of(row), column + 1)
            };
            if stations_m.is_empty() {
                None
            } else {
                Some(Route::new(stations_m, lat, lon, line_of)?)
            }
        }
    };
    let Some(stations) = chosen.station else {
        let Some(dx) = spacing_m else {
            return Err(InvalidInput::new(
                "spacing_m",
                "missing",
                "a one-column upload (elevations only) needs spacing_m",
            )
            .into());
        };
        let profile = Profile::uniform(tracks, dx, start_m, opts.units)?;
        return Ok(TableProfile {
            profile,
            columns: names,
            warnings,
            route,
        });
    };
    let profile = Profile::from_stations(&stations, tracks, spacing_m, opts.units, max_samples)
        .map_err(|e| match e {
            ProfileError::TooManySamples(t) => ProfileError::TooManySamples(TooManySamples {
                field: "spacing_m".into(),
                ..t
            }),
            e => e,
        })?;
    Ok(TableProfile {
        profile,
        columns: names,
        warnings,
        route,
    })
}

/// Read a whole upload held in memory.
///
/// # Errors
/// As [`TextReader::feed`] and [`TextReader::finish`].
pub fn read_text(bytes: &[u8], max_rows: usize) -> Result<Table, UploadError> {
    let mut reader = TextReader::new(max_rows);
    reader.feed(bytes)?;
    reader.finish()
}
