//! The query string of an upload (delimited text, ERD or OpenCRG; plain or multipart), which the
//! CLI's flags also fill: how to read the upload, and the analysis options as `key=value` pairs.

use super::iri::{ConditionInput, ContinuousInput, IriInput, RoughnessInput};
use super::options::{AnalysisSettings, FrequencyInput, SegmentInput};
use super::schema::preset_name_schema;
use super::sweep::{ComfortInput, SpeedRangeInput, TimeDomainInput};
use super::vehicle::VehicleSpec;
use crate::formats::upload::UploadOptions;
use crate::formats::{
    parse_column_list, ColumnRef, Decimal, FieldDelimiter, Missing, ReadOptions, TableOptions,
};
use crate::output::Needs;
use crate::spectral::iri::IriUnits;
use crate::spectral::response::Scale;
use crate::spectral::{DistanceUnits, InvalidInput, Units};
use serde::de::DeserializeOwned;
use serde::Deserialize;

/// Options of an upload, from the query string (or the CLI's flags).
#[derive(Debug, Clone, Default, PartialEq, Deserialize, utoipa::IntoParams)]
#[serde(deny_unknown_fields)]
#[into_params(parameter_in = Query)]
pub struct UploadQuery {
    /// Spacing (in `distance_units`; from 1e-4 to 100 m): required for one column of text; for
    /// stations, the spacing to resample at. An ERD or OpenCRG file gives its own.
    #[param(minimum = 1e-4, maximum = 100.0)]
    pub spacing_m: Option<f64>,
    /// Units of the elevations of a text upload, and of an ERD file without `UNITSNAM`: `m`
    /// (default), `mm` or `in`. OpenCRG elevations are metres.
    pub units: Option<Units>,
    /// Station of the first sample (in `distance_units`) of a one-column text or an ERD upload.
    #[param(minimum = -1e9, maximum = 1e9)]
    pub start_m: Option<f64>,
    /// Units of the stations, `spacing_m` and `start_m` of a text upload, and of an ERD file's
    /// spacing without `XUNITS`: `m` (default) or `ft`.
    pub distance_units: Option<DistanceUnits>,
    /// Comma-separated lateral positions (m) of the OpenCRG long sections to read as tracks, e.g.
    /// `-0.75,0.75`: a position on a section reads it, one between two sections their linear
    /// interpolation. Default: the section nearest v = 0.
    pub crg_v_m: Option<String>,
    /// Decimal separator of the numbers: `auto` (default: a point, or a comma when the delimiter
    /// is `;`, a tab or whitespace and the numbers use one), `point` or `comma` (never with the
    /// delimiter `,`).
    pub decimal: Option<Decimal>,
    /// Field delimiter: `comma`, `semicolon`, `tab` (one tab between fields) or `whitespace`
    /// (runs of spaces and tabs); detected from the first data line when absent.
    pub delimiter: Option<FieldDelimiter>,
    /// A blank or `NaN` cell: `error` (default: refused, naming its line and column) or
    /// `interpolate` (filled linearly between its measured neighbours when the gap spans at most
    /// 1 m of stations, never at the ends, with a warning giving the count).
    pub missing: Option<Missing>,
    /// The station column, by header name or 1-based index (default: the first column, unless
    /// the table has one column).
    pub station: Option<String>,
    /// The elevation columns, one per track, comma-separated header names or 1-based indices,
    /// e.g. `left_mm,right_mm` or `2,3` (default: every column but the station's, refused when a
    /// header name says it is not an elevation: speed, lat, lon, time, gps, ...).
    pub tracks: Option<String>,
    /// The left wheel path's column for a vehicle on axles, by header name or 1-based index, with
    /// `right`: the same as `tracks=LEFT,RIGHT` (not with `tracks`).
    pub left: Option<String>,
    /// The right wheel path's column, with `left`.
    pub right: Option<String>,
    /// The latitude column (WGS 84 degrees, -90 to 90), by header name or 1-based index
    /// (default: the header's `lat` or `latitude`, any case). With `lon`, the segments and rough
    /// areas can be answered as GeoJSON; never a track.
    pub lat: Option<String>,
    /// The longitude column (WGS 84 degrees, -180 to 180), by header name or 1-based index
    /// (default: the header's `lon`, `lng` or `longitude`, any case).
    pub lon: Option<String>,
    /// Comma-separated speeds (km/h), e.g. `25.6,120`: 1 to 16, each from 1 to 500.
    pub speeds_kmh: Option<String>,
    /// A vehicle preset.
    #[param(schema_with = preset_name_schema)]
    pub vehicle: Option<String>,
    /// Segment length of segment IRIs (m).
    #[param(exclusive_minimum = 0.0)]
    pub iri_segment_m: Option<f64>,
    /// Ask for the continuous-IRI series, one value every this many metres (its base length is
    /// `roughness_base_m`, default 7.62): at least one spacing.
    #[param(exclusive_minimum = 0.0)]
    pub iri_continuous_m: Option<f64>,
    /// Base length of localized roughness and of the continuous IRI (m), default 7.62: at least
    /// one spacing, at most the profile.
    #[param(exclusive_minimum = 0.0)]
    pub roughness_base_m: Option<f64>,
    /// Localized-roughness threshold (m/km), default 2.5: finite, at least 0.
    #[param(minimum = 0.0)]
    pub roughness_threshold_m_per_km: Option<f64>,
    /// `in_per_mi` adds an `in_per_mi` beside every IRI value in m/km (default `m_per_km`).
    pub iri_units: Option<IriUnits>,
    /// Condition thresholds of the segment IRIs, comma-separated, lowest first, in
    /// `condition_unit`, e.g. `95,170` (in/mi): 1 to 9, each finite and at least 0, strictly
    /// increasing; with `condition_unit` and `condition_names` (the JSON `iri.condition`).
    /// Default: 23 CFR 490.313(b)(1), good < 95 in/mi <= fair <= 170 in/mi < poor.
    pub condition_thresholds: Option<String>,
    /// The unit of `condition_thresholds`: `m_per_km` or `in_per_mi`.
    pub condition_unit: Option<IriUnits>,
    /// Comma-separated category names, lowest IRI first, one more than the thresholds, e.g.
    /// `good,fair,poor`: distinct, not blank, at most 32 characters each.
    pub condition_names: Option<String>,
    /// Welch segment length (m).
    #[param(exclusive_minimum = 0.0)]
    pub psd_segment_m: Option<f64>,
    /// Lowest frequency of the response grid (Hz).
    #[param(minimum = 1e-3, maximum = 1e4)]
    pub frequency_min_hz: Option<f64>,
    /// Highest frequency of the response grid (Hz).
    #[param(exclusive_minimum = 1e-3, maximum = 1e4)]
    pub frequency_max_hz: Option<f64>,
    /// Points of the response grid.
    #[param(minimum = 2, maximum = 10000)]
    pub frequency_points: Option<usize>,
    pub frequency_scale: Option<Scale>,
    /// Seat point of the comfort figures ahead of the CG (m; negative is behind), from -100 to 100.
    #[param(minimum = -100.0, maximum = 100.0)]
    pub seat_x_m: Option<f64>,
    /// Seat point of the comfort figures left of the CG (m; negative is right), from -100 to
    /// 100; a vehicle on axles rolls, so its seat's vertical motion depends on it.
    #[param(minimum = -100.0, maximum = 100.0)]
    pub seat_y_m: Option<f64>,
    /// A range of speeds `from:to:step` (km/h), e.g. `20:120:5`, for the `speed_sweep` table: at
    /// most 500 speeds, each from 1 to 500; not with `speeds_kmh`.
    pub speeds: Option<String>,
    /// `true` drives the vehicle along the profile at every listed speed
    /// (`responses[].time_domain`: ISO 2631-1 time-domain figures, peaks, tyre force and contact
    /// loss); the JSON `"time_domain": {}`.
    pub time_domain: Option<bool>,
    /// With `time_domain`, a series one point every this many metres of travel (the JSON
    /// `time_domain.step_m`); turns the time domain on by itself.
    #[param(exclusive_minimum = 0.0, maximum = 1e6)]
    pub time_step_m: Option<f64>,
}

impl UploadQuery {
    /// What the query says, checked: how to read a table, and the analysis options.
    ///
    /// # Errors
    /// As [`UploadQuery::settings`] and [`UploadQuery::read_options`].
    pub fn options(&self) -> Result<QueryOptions, InvalidInput> {
        Ok(QueryOptions {
            table: self.table_options(),
            crg_v_m: self
                .crg_v_m
                .as_deref()
                .map(|list| numbers("crg_v_m", list))
                .transpose()?,
            read: self.read_options()?,
            reads_table: self.reads_table(),
            settings: self.settings()?,
            implied: None,
        })
    }

    /// How to read the delimited text and which of its columns to use.
    ///
    /// # Errors
    /// An empty `station`, `lat` or `lon`, or an empty `tracks` or item of it.
    pub fn read_options(&self) -> Result<ReadOptions, InvalidInput> {
        let column = |field: &str, given: Option<&str>| match given {
            None => Ok(None),
            Some(s) if s.trim().is_empty() => Err(InvalidInput::new(
                field,
                s,
                "is empty: give a column's header name or its 1-based index",
            )),
            Some(s) => Ok(Some(ColumnRef::parse(s))),
        };
        let station = column("station", self.station.as_deref())?;
        Ok(ReadOptions {
            decimal: self.decimal.unwrap_or_default(),
            delimiter: self.delimiter,
            missing: self.missing.unwrap_or_default(),
            station,
            tracks: self.track_columns()?,
            lat: column("lat", self.lat.as_deref())?,
            lon: column("lon", self.lon.as_deref())?,
        })
    }

    /// `tracks`, or `left` and `right` as the first and the second track.
    fn track_columns(&self) -> Result<Option<Vec<ColumnRef>>, InvalidInput> {
        match (&self.tracks, &self.left, &self.right) {
            (t, None, None) => t
                .as_deref()
                .map(|t| parse_column_list("tracks", t))
                .transpose(),
            (Some(t), _, _) => Err(InvalidInput::new(
                if self.left.is_some() { "left" } else { "right" },
                t,
                "choose the columns with tracks, or with left and right, not both",
            )),
            (None, Some(l), Some(r)) => {
                let one = |field: &str, text: &str| -> Result<ColumnRef, InvalidInput> {
                    let mut c = parse_column_list(field, text)?;
                    match c.len() {
                        1 => Ok(c.remove(0)),
                        _ => Err(InvalidInput::new(field, text, "names one column")),
                    }
                };
                Ok(Some(vec![one("left", l)?, one("right", r)?]))
            }
            (None, Some(l), None) => Err(InvalidInput::new(
                "right",
                "absent",
                format!("left={l} needs right= too (the right wheel path's column)"),
            )),
            (None, None, Some(r)) => Err(InvalidInput::new(
                "left",
                "absent",
                format!("right={r} needs left= too (the left wheel path's column)"),
            )),
        }
    }

    /// The first parameter that says how to read an upload (which a JSON profile does not need).
    fn reads_table(&self) -> Option<&'static str> {
        [
            ("spacing_m", self.spacing_m.is_some()),
            ("units", self.units.is_some()),
            ("start_m", self.start_m.is_some()),
            ("distance_units", self.distance_units.is_some()),
            ("crg_v_m", self.crg_v_m.is_some()),
            ("decimal", self.decimal.is_some()),
            ("delimiter", self.delimiter.is_some()),
            ("missing", self.missing.is_some()),
            ("station", self.station.is_some()),
            ("tracks", self.tracks.is_some()),
            ("left", self.left.is_some()),
            ("right", self.right.is_some()),
            ("lat", self.lat.is_some()),
            ("lon", self.lon.is_some()),
        ]
        .into_iter()
        .find_map(|(name, given)| given.then_some(name))
    }

    pub fn table_options(&self) -> TableOptions {
        TableOptions {
            spacing_m: self.spacing_m,
            units: self.units.unwrap_or_default(),
            start_m: self.start_m,
            distance_units: self.distance_units.unwrap_or_default(),
        }
    }

    /// The analysis options the query gives (the rest `None`).
    ///
    /// # Errors
    /// `speeds_kmh[i]` that is not a number; `speeds` that is not `from:to:step`.
    pub fn settings(&self) -> Result<AnalysisSettings, InvalidInput> {
        let speeds_kmh = self
            .speeds_kmh
            .as_deref()
            .map(|list| numbers("speeds_kmh", list))
            .transpose()?;
        let mut frequency = FrequencyInput::default();
        let custom = self.frequency_min_hz.is_some()
            || self.frequency_max_hz.is_some()
            || self.frequency_points.is_some()
            || self.frequency_scale.is_some();
        frequency.min_hz = self.frequency_min_hz.unwrap_or(frequency.min_hz);
        frequency.max_hz = self.frequency_max_hz.unwrap_or(frequency.max_hz);
        frequency.points = self.frequency_points.unwrap_or(frequency.points);
        frequency.scale = self.frequency_scale.unwrap_or(frequency.scale);
        Ok(AnalysisSettings {
            vehicle: self
                .vehicle
                .clone()
                .map(|preset| VehicleSpec::Preset { preset }),
            speeds_kmh,
            iri: self.iri_input()?,
            psd: self.psd_segment_m.map(|l| SegmentInput {
                segment_length_m: Some(l),
            }),
            frequency: custom.then_some(frequency),
            iri_units: self.iri_units,
            comfort: (self.seat_x_m.is_some() || self.seat_y_m.is_some()).then(|| ComfortInput {
                seat_x_m: self.seat_x_m.unwrap_or(0.0),
                seat_y_m: self.seat_y_m,
            }),
            speeds: self
                .speeds
                .as_deref()
                .map(SpeedRangeInput::parse)
                .transpose()?,
            time_domain: self.time_domain_input()?,
        })
    }

    /// The `time_domain` object of `time_domain` and `time_step_m`.
    ///
    /// # Errors
    /// `time_step_m` beside `time_domain=false`.
    fn time_domain_input(&self) -> Result<Option<TimeDomainInput>, InvalidInput> {
        match (self.time_domain, self.time_step_m) {
            (Some(false), Some(step)) => Err(InvalidInput::new(
                "time_step_m",
                step,
                "asks for the time domain's series, which time_domain=false turns off",
            )),
            (Some(false), None) | (None, None) => Ok(None),
            (_, step_m) => Ok(Some(TimeDomainInput { step_m })),
        }
    }

    /// The `iri` object these parameters make, as its JSON would be: `roughness_base_m` is the
    /// base length of localized roughness and, when `iri_continuous_m` asks for it, of the series.
    ///
    /// # Errors
    /// A `condition_*` parameter without the other two; a threshold that is not a number.
    fn iri_input(&self) -> Result<Option<IriInput>, InvalidInput> {
        let roughness = (self.roughness_base_m.is_some()
            || self.roughness_threshold_m_per_km.is_some())
        .then_some(RoughnessInput {
            base_length_m: self.roughness_base_m,
            threshold_m_per_km: self.roughness_threshold_m_per_km,
        });
        let continuous = self.iri_continuous_m.map(|step| ContinuousInput {
            base_length_m: self.roughness_base_m,
            step_m: Some(step),
        });
        let condition = self.condition_input()?;
        Ok((self.iri_segment_m.is_some()
            || roughness.is_some()
            || continuous.is_some()
            || condition.is_some())
        .then_some(IriInput {
            segment_length_m: self.iri_segment_m,
            continuous,
            localized_roughness: roughness,
            condition,
        }))
    }

    /// The `iri.condition` the three `condition_*` parameters make: all three, or none.
    fn condition_input(&self) -> Result<Option<ConditionInput>, InvalidInput> {
        let given = [
            ("condition_thresholds", self.condition_thresholds.is_some()),
            ("condition_unit", self.condition_unit.is_some()),
            ("condition_names", self.condition_names.is_some()),
        ];
        if given.iter().all(|(_, g)| !g) {
            return Ok(None);
        }
        if let Some((missing, _)) = given.iter().find(|(_, g)| !g) {
            return Err(InvalidInput::new(
                *missing,
                "absent",
                "is needed with the other condition_* parameters: give condition_thresholds, condition_unit and condition_names together",
            ));
        }
        let thresholds = self.condition_thresholds.as_deref().unwrap_or_default();
        Ok(Some(ConditionInput {
            thresholds: if thresholds.trim().is_empty() {
                Vec::new()
            } else {
                numbers("condition_thresholds", thresholds)?
            },
            unit: self.condition_unit.unwrap_or_default(),
            names: self
                .condition_names
                .as_deref()
                .unwrap_or_default()
                .split(',')
                .map(|n| n.trim().to_string())
                .collect(),
        }))
    }
}

/// A query string split in two: the parameters named in `keys`, read as the caller's own struct
/// `T` (e.g. the output options or a chart's `name`), and the rest, read as an [`UploadQuery`] (so
/// an unknown parameter is still refused).
///
/// # Errors
/// A query that does not parse, or whose parts do not read as `T` or an [`UploadQuery`], naming
/// `query` and the query string.
pub fn split_query<T: DeserializeOwned>(
    query: Option<&str>,
    keys: &[&str],
) -> Result<(T, UploadQuery), InvalidInput> {
    let text = query.unwrap_or("");
    let bad = |e: String| InvalidInput::new("query", text, e);
    let pairs: Vec<(String, String)> =
        serde_urlencoded::from_str(text).map_err(|e| bad(e.to_string()))?;
    let (taken, rest): (Vec<_>, Vec<_>) = pairs
        .into_iter()
        .partition(|(k, _)| keys.contains(&k.as_str()));
    let encode =
        |p: &[(String, String)]| serde_urlencoded::to_string(p).map_err(|e| bad(e.to_string()));
    let rest = serde_urlencoded::from_str(&encode(&rest)?).map_err(|e| bad(e.to_string()))?;
    let taken = serde_urlencoded::from_str(&encode(&taken)?).map_err(|e| bad(e.to_string()))?;
    Ok((taken, rest))
}

/// A comma-separated list of numbers, each refused as `name[i]`.
fn numbers(name: &str, list: &str) -> Result<Vec<f64>, InvalidInput> {
    list.split(',')
        .enumerate()
        .map(|(i, s)| {
            s.trim()
                .parse::<f64>()
                .map_err(|_| InvalidInput::new(format!("{name}[{i}]"), s, "is not a number"))
        })
        .collect()
}

/// A query string (or the CLI's flags), checked: what [`AnalysisInputs`](super::AnalysisInputs)
/// combines with a body.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct QueryOptions {
    pub table: TableOptions,
    /// The OpenCRG long sections to read (`crg_v_m`), as numbers; each checked by the reader.
    pub crg_v_m: Option<Vec<f64>>,
    /// How to read delimited text: for [`TextReader::with_options`](crate::formats::TextReader::with_options)
    /// and [`table_to_upload`](crate::formats::table_to_upload).
    pub read: ReadOptions,
    /// The first table-reading parameter given, if any.
    pub reads_table: Option<&'static str>,
    pub settings: AnalysisSettings,
    /// A field the answer asked for by name needs (a chart, a table, a section): turned on with
    /// its defaults after the body's and the query's settings are combined, unless they ask for
    /// it themselves ([`Needs::imply`]).
    pub implied: Option<Needs>,
}

impl QueryOptions {
    /// `settings` (the body's and the query's, combined) with what [`QueryOptions::implied`]
    /// needs turned on.
    pub fn imply(&self, settings: AnalysisSettings) -> AnalysisSettings {
        match self.implied {
            Some(need) => need.imply(settings),
            None => settings,
        }
    }

    /// What the upload reader needs: the table options, the CRG lateral positions and how to
    /// read delimited text.
    pub fn upload_options(&self) -> UploadOptions {
        UploadOptions {
            table: self.table,
            crg_v_m: self.crg_v_m.clone(),
            read: self.read.clone(),
        }
    }
}
