//! Which columns of a table are the stations and the tracks: `station=` and `tracks=` by header
//! name or 1-based index, or the default (first column stations, the rest tracks) held to names
//! that look like elevations; `lat=` and `lon=` (or a header's `lat`, `latitude`, `lon`, `lng`,
//! `longitude`, any case) the coordinates, which are never tracks.

use super::{ReadOptions, RowLines, Table};
use crate::spectral::report::ProfileColumns;
use crate::spectral::InvalidInput;
use serde::Deserialize;

/// Words (case-insensitive, whole words of a header name split at every character that is not a
/// letter or a digit) that mark a column as something other than an elevation, so that the
/// default choice of tracks (every column after the first) refuses it rather than analysing a
/// speed or a latitude as a wheel path: `speed_kmh`, `GPS Lat`, `time_s` are refused, `left_mm`,
/// `elevation`, `z_right` are not.
pub const NOT_ELEVATION_WORDS: &[&str] = &[
    "speed",
    "velocity",
    "kmh",
    "kph",
    "mph",
    "lat",
    "latitude",
    "lon",
    "lng",
    "long",
    "longitude",
    "gps",
    "time",
    "timestamp",
    "date",
    "utc",
    "heading",
    "bearing",
    "easting",
    "northing",
    "accel",
    "acceleration",
    "temperature",
    "temp",
    "iri",
    "id",
    "flag",
    "quality",
    "hdop",
    "satellites",
    "distance",
    "station",
    "chainage",
    "odometer",
];

/// A column named by its header name or its 1-based index (a name of digits only is an index).
#[derive(Debug, Clone, PartialEq, Eq, Deserialize)]
#[serde(from = "RawColumnRef")]
pub enum ColumnRef {
    Index(usize),
    Name(String),
}

#[derive(Deserialize)]
#[serde(untagged)]
enum RawColumnRef {
    Index(usize),
    Name(String),
}

impl From<RawColumnRef> for ColumnRef {
    fn from(r: RawColumnRef) -> Self {
        match r {
            RawColumnRef::Index(i) => ColumnRef::Index(i),
            RawColumnRef::Name(s) => ColumnRef::parse(&s),
        }
    }
}

impl ColumnRef {
    /// `3` is the third column, anything else a name (trimmed).
    pub fn parse(text: &str) -> Self {
        let t = text.trim();
        match t.parse::<usize>() {
            Ok(i) if t.bytes().all(|b| b.is_ascii_digit()) => ColumnRef::Index(i),
            _ => ColumnRef::Name(t.to_owned()),
        }
    }
}

impl std::fmt::Display for ColumnRef {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            ColumnRef::Index(i) => write!(f, "{i}"),
            ColumnRef::Name(n) => f.write_str(n),
        }
    }
}

/// A comma-separated list of columns, as `tracks=left_mm,right_mm` or `tracks=2,3` give it.
///
/// # Errors
/// An empty list or an empty item, naming `field`.
pub fn parse_column_list(field: &str, text: &str) -> Result<Vec<ColumnRef>, InvalidInput> {
    text.split(',')
        .enumerate()
        .map(|(i, item)| {
            if item.trim().is_empty() {
                Err(InvalidInput::new(
                    format!("{field}[{i}]"),
                    text,
                    "is empty: give column names or 1-based indices separated by commas",
                ))
            } else {
                Ok(ColumnRef::parse(item))
            }
        })
        .collect()
}

/// Whether a header name may be an elevation (no word of [`NOT_ELEVATION_WORDS`] in it).
fn looks_like_elevation(name: &str) -> bool {
    !name
        .split(|c: char| !c.is_alphanumeric())
        .filter(|w| !w.is_empty())
        .any(|w| {
            NOT_ELEVATION_WORDS
                .iter()
                .any(|n| w.eq_ignore_ascii_case(n))
        })
}

/// Header names (case-insensitive, trimmed) that are a latitude column.
pub const LAT_NAMES: &[&str] = &["lat", "latitude"];
/// Header names (case-insensitive, trimmed) that are a longitude column.
pub const LON_NAMES: &[&str] = &["lon", "lng", "longitude"];

/// The coordinate columns chosen, moved out of the table.
#[derive(Debug)]
pub(crate) struct Coordinates {
    pub lat: Vec<f64>,
    pub lon: Vec<f64>,
    /// 0-based columns in the table.
    pub lat_column: usize,
    pub lon_column: usize,
}

/// The columns chosen, moved out of the table.
#[derive(Debug)]
pub(crate) struct Chosen {
    pub station: Option<Vec<f64>>,
    pub tracks: Vec<Vec<f64>>,
    /// 0-based columns of the station and the tracks in the table.
    pub station_column: Option<usize>,
    pub track_columns: Vec<usize>,
    pub names: ProfileColumns,
    pub missing: Vec<(usize, usize)>,
    pub coordinates: Option<Coordinates>,
    /// The line of each row, for a refusal of a coordinate.
    pub lines: RowLines,
}

pub(crate) fn choose(mut table: Table, opts: &ReadOptions) -> Result<Chosen, InvalidInput> {
    let n = table.columns.len();
    let named = table.header && table.names.len() == n;
    let resolve = |field: &str, r: &ColumnRef| -> Result<usize, InvalidInput> {
        match r {
            ColumnRef::Index(i) if (1..=n).contains(i) => Ok(i - 1),
            ColumnRef::Index(i) => Err(InvalidInput::new(
                field,
                i,
                format!("is not a column: the upload has columns 1 to {n}"),
            )),
            ColumnRef::Name(name) if !named => Err(InvalidInput::new(
                field,
                name,
                if table.header {
                    format!(
                        "cannot be looked up: the header has {} names for {n} columns; give a 1-based index",
                        table.names.len()
                    )
                } else {
                    "cannot be looked up: the upload has no header; give a 1-based index".into()
                },
            )),
            ColumnRef::Name(name) => {
                let exact: Vec<usize> = (0..n).filter(|&c| table.names[c] == *name).collect();
                let found = if exact.is_empty() {
                    (0..n)
                        .filter(|&c| table.names[c].to_lowercase() == name.to_lowercase())
                        .collect()
                } else {
                    exact
                };
                match found[..] {
                    [c] => Ok(c),
                    [] => Err(InvalidInput::new(
                        field,
                        name,
                        format!("is not a column of the header ({})", table.names.join(", ")),
                    )),
                    _ => Err(InvalidInput::new(
                        field,
                        name,
                        "names more than one column of the header; give a 1-based index",
                    )),
                }
            }
        }
    };
    // Latitude and longitude: as lat= / lon= say, else by the header's names; both or neither.
    let by_name = |names: &[&str]| -> Vec<usize> {
        if !named {
            return Vec::new();
        }
        (0..n)
            .filter(|&c| {
                let h = table.names[c].trim();
                names.iter().any(|w| h.eq_ignore_ascii_case(w))
            })
            .collect()
    };
    let pick = |field: &str, given: &Option<ColumnRef>, names: &[&str]| match given {
        Some(r) => resolve(field, r).map(Some),
        None => match by_name(names)[..] {
            [] => Ok(None),
            [c] => Ok(Some(c)),
            _ => Err(InvalidInput::new(
                field,
                names.join(" / "),
                format!("names more than one column of the header; choose one with {field}="),
            )),
        },
    };
    let lat = pick("lat", &opts.lat, LAT_NAMES)?;
    let lon = pick("lon", &opts.lon, LON_NAMES)?;
    let coordinates = match (lat, lon) {
        (None, None) => None,
        (Some(a), Some(o)) if a == o => {
            return Err(InvalidInput::new(
                "lon",
                o + 1,
                "is the latitude column: latitude and longitude are two columns",
            ))
        }
        (Some(a), Some(o)) => Some((a, o)),
        (Some(_), None) => {
            return Err(InvalidInput::new(
                "lon",
                "absent",
                format!(
                    "a latitude column needs a longitude column: name one {} in the header, or give lon=",
                    LON_NAMES.join(", ")
                ),
            ))
        }
        (None, Some(_)) => {
            return Err(InvalidInput::new(
                "lat",
                "absent",
                format!(
                    "a longitude column needs a latitude column: name one {} in the header, or give lat=",
                    LAT_NAMES.join(", ")
                ),
            ))
        }
    };
    let is_coordinate = |c: usize| coordinates.is_some_and(|(a, o)| c == a || c == o);
    let coordinate_name = |c: usize| {
        if coordinates.is_some_and(|(a, _)| a == c) {
            "the latitude column"
        } else {
            "the longitude column"
        }
    };
    let station = match &opts.station {
        Some(r) => Some(resolve("station", r)?),
        None if n == 1 => None,
        None => Some(0),
    };
    if let Some(c) = station.filter(|&c| is_coordinate(c)) {
        return Err(InvalidInput::new(
            "station",
            c + 1,
            format!(
                "is {}: name the station column with station=",
                coordinate_name(c)
            ),
        ));
    }
    let tracks: Vec<usize> = match &opts.tracks {
        Some(list) => list
            .iter()
            .enumerate()
            .map(|(i, r)| resolve(&format!("tracks[{i}]"), r))
            .collect::<Result<_, _>>()?,
        None => {
            let t: Vec<usize> = (0..n)
                .filter(|&c| Some(c) != station && !is_coordinate(c))
                .collect();
            if named {
                if let Some(&bad) = t.iter().find(|&&c| !looks_like_elevation(&table.names[c])) {
                    let good: Vec<&str> = t
                        .iter()
                        .filter(|&&c| looks_like_elevation(&table.names[c]))
                        .map(|&c| table.names[c].as_str())
                        .collect();
                    let example = if good.is_empty() {
                        String::new()
                    } else {
                        format!(", e.g. tracks={}", good.join(","))
                    };
                    return Err(InvalidInput::new(
                        "tracks",
                        &table.names[bad],
                        format!(
                            "column {} does not look like an elevation (a speed, a time, a position?): \
                             name the elevation columns with tracks= (header names or 1-based indices){example}",
                            bad + 1
                        ),
                    ));
                }
            }
            t
        }
    };
    if tracks.is_empty() {
        return Err(InvalidInput::new(
            "tracks",
            "none",
            "no column is left for elevations",
        ));
    }
    for (i, &c) in tracks.iter().enumerate() {
        if Some(c) == station {
            return Err(InvalidInput::new(
                format!("tracks[{i}]"),
                c + 1,
                "is the station column",
            ));
        }
        if is_coordinate(c) {
            return Err(InvalidInput::new(
                format!("tracks[{i}]"),
                c + 1,
                format!("is {}, not an elevation", coordinate_name(c)),
            ));
        }
        if tracks[..i].contains(&c) {
            return Err(InvalidInput::new(
                format!("tracks[{i}]"),
                c + 1,
                "is chosen twice",
            ));
        }
    }
    let name = |c: usize| {
        if named {
            table.names[c].clone()
        } else {
            format!("column {}", c + 1)
        }
    };
    let names = ProfileColumns {
        station: station.map(name),
        tracks: tracks.iter().map(|&c| name(c)).collect(),
        lat: coordinates.map(|(a, _)| name(a)),
        lon: coordinates.map(|(_, o)| name(o)),
    };
    Ok(Chosen {
        station: station.map(|c| std::mem::take(&mut table.columns[c])),
        tracks: tracks
            .iter()
            .map(|&c| std::mem::take(&mut table.columns[c]))
            .collect(),
        station_column: station,
        track_columns: tracks,
        names,
        missing: table.missing,
        coordinates: coordinates.map(|(a, o)| Coordinates {
            lat: std::mem::take(&mut table.columns[a]),
            lon: std::mem::take(&mut table.columns[o]),
            lat_column: a,
            lon_column: o,
        }),
        lines: table.lines,
    })
}
