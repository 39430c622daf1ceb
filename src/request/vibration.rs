//! `POST /v1/vibration` (and `ridespec vibration`): an acceleration record as JSON, or as
//! delimited text with its options in the query string (or the CLI's flags), into the core's
//! [`Record`]. The one conversion both transports call.
//!
//! A text upload is read by the profile reader ([`TextReader`]): one column of samples (then
//! `sample_rate_hz` is required), a time column (s) and one column of samples, or, by header,
//! columns `x`, `y`, `z` (any of them; with a time column first, or `sample_rate_hz`). A time
//! column gives the sample rate (n - 1) / (t_last - t_first) and must be uniform: every step
//! within [`TIME_STEP_TOLERANCE`] of the mean.

use super::json::present;
use super::RequestError;
use crate::formats::{Table, TextReader};
use crate::spectral::time::vibration::{Axis, Record, Samples, DEFAULT_AXES, MAX_RECORD_SAMPLES};
use crate::spectral::time::WeightingName;
use crate::spectral::InvalidInput;
use serde::{Deserialize, Deserializer};
use utoipa::ToSchema;

/// Largest relative departure of a time column's step from its mean step.
pub const TIME_STEP_TOLERANCE: f64 = 0.01;

fn weighting_name<'de, D: Deserializer<'de>>(d: D) -> Result<Option<WeightingName>, D::Error> {
    let s = String::deserialize(d)?;
    WeightingName::parse(&s).map(Some).ok_or_else(|| {
        serde::de::Error::custom(format!(
            "unknown weighting {s:?}: expected one of Wk, Wd, Wc, We, Wj, Wb, band-limiting"
        ))
    })
}

/// The axes of a several-axis record (m/s^2), each as many samples.
#[derive(Debug, Clone, Default, PartialEq, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct AxesInput {
    /// Fore-and-aft acceleration (m/s^2), weighted Wd.
    #[serde(default, deserialize_with = "present")]
    #[schema(schema_with = record_schema)]
    pub x: Option<Vec<f64>>,
    /// Lateral acceleration (m/s^2), weighted Wd.
    #[serde(default, deserialize_with = "present")]
    #[schema(schema_with = record_schema)]
    pub y: Option<Vec<f64>>,
    /// Vertical acceleration (m/s^2), weighted Wk.
    #[serde(default, deserialize_with = "present")]
    #[schema(schema_with = record_schema)]
    pub z: Option<Vec<f64>>,
}

/// The multiplying factors k of the vibration total value (default 1, 1, 1: ISO 2631-1 Table 1,
/// seated comfort, 8.2; health, 7.2.3, uses 1.4, 1.4, 1).
#[derive(Debug, Clone, Copy, Default, PartialEq, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct FactorsInput {
    #[serde(default, deserialize_with = "present")]
    #[schema(minimum = 0.0, maximum = 100.0)]
    pub x: Option<f64>,
    #[serde(default, deserialize_with = "present")]
    #[schema(minimum = 0.0, maximum = 100.0)]
    pub y: Option<f64>,
    #[serde(default, deserialize_with = "present")]
    #[schema(minimum = 0.0, maximum = 100.0)]
    pub z: Option<f64>,
}

impl FactorsInput {
    fn of(&self, axis: Axis) -> f64 {
        let k = match axis {
            Axis::X => self.x,
            Axis::Y => self.y,
            Axis::Z => self.z,
        };
        k.unwrap_or_else(|| {
            DEFAULT_AXES
                .iter()
                .find(|d| d.0 == axis)
                .map_or(1.0, |d| d.2)
        })
    }
}

/// A record's samples: 2 to [`MAX_RECORD_SAMPLES`], each within [`MAX_ACCELERATION`] in magnitude.
fn record_schema() -> utoipa::openapi::schema::Array {
    use crate::spectral::time::vibration::{
        MAX_ACCELERATION, MAX_RECORD_SAMPLES, MIN_RECORD_SAMPLES,
    };
    super::schema::array(
        super::schema::number(-MAX_ACCELERATION, MAX_ACCELERATION),
        MIN_RECORD_SAMPLES,
        Some(MAX_RECORD_SAMPLES),
    )
    .build()
}

/// An acceleration record: exactly one of `acceleration_m_s2`, `angular_acceleration_rad_s2` and
/// `axes`.
#[derive(Debug, Clone, Default, PartialEq, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct VibrationRequest {
    /// Samples per second (Hz): from 1 to 100000, and above twice the weighting's highest
    /// corner but 100 Hz (Wk 25, Wd 4, Wc 16, We 2, Wj 10.64, Wb 32 Hz); at or below 200 Hz the
    /// 100 Hz band-limiting corner is left out, with a warning.
    #[schema(minimum = 1.0, maximum = 100000.0, example = 1000.0)]
    pub sample_rate_hz: f64,
    /// One translational acceleration record (m/s^2), 2 to 4000000 samples, each within 1e6.
    #[serde(default, deserialize_with = "present")]
    #[schema(schema_with = record_schema)]
    pub acceleration_m_s2: Option<Vec<f64>>,
    /// One rotational acceleration record (rad/s^2), 2 to 4000000 samples, each within 1e6.
    #[serde(default, deserialize_with = "present")]
    #[schema(schema_with = record_schema)]
    pub angular_acceleration_rad_s2: Option<Vec<f64>>,
    /// Several translational axes at once (m/s^2): weighted Wd, Wd, Wk, giving the vibration
    /// total value.
    #[serde(default, deserialize_with = "present")]
    pub axes: Option<AxesInput>,
    /// The multiplying factors k of the axes.
    #[serde(default, deserialize_with = "present")]
    pub factors: Option<FactorsInput>,
    /// The weighting of a single record (ISO 8041-1 Table 3): default Wk for
    /// `acceleration_m_s2`, We for `angular_acceleration_rad_s2`; not for `axes`.
    #[serde(default, deserialize_with = "weighting_name")]
    #[schema(value_type = Option<String>, example = "Wk")]
    pub weighting: Option<WeightingName>,
}

/// The options of a text upload, from the query string (or the CLI's flags).
#[derive(Debug, Clone, Default, PartialEq, Deserialize, utoipa::IntoParams)]
#[serde(deny_unknown_fields)]
#[into_params(parameter_in = Query)]
pub struct VibrationQuery {
    /// Samples per second (Hz), for an upload without a time column (as in the JSON body).
    #[param(minimum = 1.0, maximum = 100000.0)]
    pub sample_rate_hz: Option<f64>,
    /// The weighting of a single record: `Wk` (default), `Wd`, `Wc`, `We`, `Wj`, `Wb` or
    /// `band-limiting`.
    #[serde(default, deserialize_with = "weighting_name")]
    #[param(value_type = Option<String>)]
    pub weighting: Option<WeightingName>,
    /// `true`: the single record is an angular acceleration (rad/s^2; default weighting We).
    pub angular: Option<bool>,
    /// Multiplying factor k of the `x` axis (default 1).
    pub factor_x: Option<f64>,
    /// Multiplying factor k of the `y` axis (default 1).
    pub factor_y: Option<f64>,
    /// Multiplying factor k of the `z` axis (default 1).
    pub factor_z: Option<f64>,
}

impl VibrationQuery {
    /// The query string parsed.
    ///
    /// # Errors
    /// `query` for a key not listed or a value of the wrong type.
    pub fn parse(query: Option<&str>) -> Result<Self, InvalidInput> {
        let text = query.unwrap_or("");
        serde_urlencoded::from_str(text)
            .map_err(|e| InvalidInput::new("query", text, e.to_string()))
    }

    fn factors(&self) -> FactorsInput {
        FactorsInput {
            x: self.factor_x,
            y: self.factor_y,
            z: self.factor_z,
        }
    }
}

impl VibrationRequest {
    /// The core's record.
    ///
    /// # Errors
    /// `acceleration_m_s2` (naming the others) unless exactly one record form is given;
    /// `weighting` given with `axes`; `axes` with no axis.
    pub fn into_record(self) -> Result<Record, RequestError> {
        let forms = [
            self.acceleration_m_s2.is_some(),
            self.angular_acceleration_rad_s2.is_some(),
            self.axes.is_some(),
        ];
        if forms.iter().filter(|&&f| f).count() != 1 {
            return Err(InvalidInput::new(
                "acceleration_m_s2",
                "",
                "give exactly one of acceleration_m_s2, angular_acceleration_rad_s2 and axes",
            )
            .into());
        }
        let factors = self.factors.unwrap_or_default();
        if self.factors.is_some() && self.axes.is_none() {
            return Err(InvalidInput::new("factors", "", "is for axes only").into());
        }
        let (samples, weighting, field) = if let Some(x) = self.acceleration_m_s2 {
            (
                Samples::Translational(x),
                self.weighting.unwrap_or(WeightingName::Wk),
                "acceleration_m_s2",
            )
        } else if let Some(x) = self.angular_acceleration_rad_s2 {
            (
                Samples::Rotational(x),
                self.weighting.unwrap_or(WeightingName::We),
                "angular_acceleration_rad_s2",
            )
        } else {
            if self.weighting.is_some() {
                return Err(InvalidInput::new(
                    "weighting",
                    self.weighting.map_or("", |w| w.as_str()),
                    "is for a single record: axes are weighted Wd (x, y) and Wk (z)",
                )
                .into());
            }
            let a = self.axes.unwrap_or_default();
            let list: Vec<_> = [(Axis::X, a.x), (Axis::Y, a.y), (Axis::Z, a.z)]
                .into_iter()
                .filter_map(|(axis, x)| x.map(|x| (axis, factors.of(axis), x)))
                .collect();
            (Samples::Axes(list), WeightingName::Wk, "axes")
        };
        Ok(Record {
            sample_rate_hz: self.sample_rate_hz,
            weighting,
            samples,
            field: field.into(),
        })
    }
}

/// A text upload's table with its query, into the core's record.
///
/// # Errors
/// `sample_rate_hz` when neither it nor a time column gives the rate, or both do; `time` for a
/// time column that is not increasing and uniform; `header` for columns it cannot place; the
/// options as [`VibrationRequest::into_record`] refuses them.
pub fn table_to_record(table: Table, query: &VibrationQuery) -> Result<Record, RequestError> {
    let names: Vec<Option<Axis>> = (0..table.columns.len())
        .map(|i| table.names.get(i).and_then(|n| Axis::parse(n)))
        .collect();
    let axes = names.iter().filter(|a| a.is_some()).count();
    let mut columns = table.columns;
    // The time column: the first, when it is not an axis and another column follows.
    let time = if columns.len() >= 2 && names[0].is_none() {
        Some(columns.remove(0))
    } else {
        None
    };
    let names = if time.is_some() {
        &names[1..]
    } else {
        &names[..]
    };
    let rate = match (time, query.sample_rate_hz) {
        (Some(_), Some(fs)) => {
            return Err(InvalidInput::new(
                "sample_rate_hz",
                fs,
                "is given by the time column too: give one of them",
            )
            .into())
        }
        (Some(t), None) => rate_of(&t)?,
        (None, Some(fs)) => fs,
        (None, None) => {
            return Err(InvalidInput::new(
                "sample_rate_hz",
                "missing",
                "is required for an upload without a time column",
            )
            .into())
        }
    };
    let request = if axes > 0 {
        if names.iter().any(Option::is_none) || axes != columns.len() {
            return Err(InvalidInput::new(
                "header",
                table.names.join(","),
                "must name a time column first (optional) and then only x, y, z",
            )
            .into());
        }
        let mut a = AxesInput::default();
        for (axis, column) in names.iter().flatten().zip(columns) {
            let slot = match axis {
                Axis::X => &mut a.x,
                Axis::Y => &mut a.y,
                Axis::Z => &mut a.z,
            };
            if slot.is_some() {
                return Err(
                    InvalidInput::new("header", axis.as_str(), "names an axis twice").into(),
                );
            }
            *slot = Some(column);
        }
        if query.angular == Some(true) {
            return Err(
                InvalidInput::new("angular", "true", "is for a single record, not axes").into(),
            );
        }
        VibrationRequest {
            sample_rate_hz: rate,
            axes: Some(a),
            factors: Some(query.factors()),
            weighting: query.weighting,
            ..VibrationRequest::default()
        }
    } else {
        if columns.len() != 1 {
            return Err(InvalidInput::new(
                "header",
                format!(
                    "{} columns",
                    columns.len() + usize::from(names.len() < columns.len())
                ),
                "must be one column of samples, time and samples, or columns named x, y, z",
            )
            .into());
        }
        if query.factors() != FactorsInput::default() {
            return Err(
                InvalidInput::new("factor_x", "", "factors are for x, y, z columns only").into(),
            );
        }
        let x = columns.pop();
        let angular = query.angular == Some(true);
        VibrationRequest {
            sample_rate_hz: rate,
            acceleration_m_s2: if angular { None } else { x.clone() },
            angular_acceleration_rad_s2: if angular { x } else { None },
            weighting: query.weighting,
            ..VibrationRequest::default()
        }
    };
    request.into_record()
}

/// The sample rate of a time column (s): (n - 1) / (t_last - t_first), every step within
/// [`TIME_STEP_TOLERANCE`] of the mean.
fn rate_of(t: &[f64]) -> Result<f64, InvalidInput> {
    let n = t.len();
    if n < 2 {
        return Err(InvalidInput::new(
            "time",
            format!("{n} rows"),
            "must hold at least 2 rows",
        ));
    }
    let mean = (t[n - 1] - t[0]) / (n - 1) as f64;
    if !(mean.is_finite() && mean > 0.0) {
        return Err(InvalidInput::new("time", t[n - 1], "must increase"));
    }
    for (i, w) in t.windows(2).enumerate() {
        let step = w[1] - w[0];
        if ((step - mean) / mean).abs() > TIME_STEP_TOLERANCE {
            return Err(InvalidInput::new(
                format!("time[{}]", i + 1),
                w[1],
                format!(
                    "must follow a uniform step: {step} s here against the mean {mean} s (within {} %)",
                    TIME_STEP_TOLERANCE * 100.0
                ),
            ));
        }
    }
    Ok(1.0 / mean)
}

/// A text upload read whole into a table (at most [`MAX_RECORD_SAMPLES`] rows), then a record.
///
/// # Errors
/// The reader's refusals (naming line and column; more rows than the limit as `samples`), then
/// [`table_to_record`]'s.
pub fn text_to_record(bytes: &[u8], query: &VibrationQuery) -> Result<Record, RequestError> {
    let mut reader = TextReader::new(MAX_RECORD_SAMPLES);
    reader.size_hint(bytes.len());
    let too_many = |_| {
        InvalidInput::new(
            "samples",
            format!("more than {MAX_RECORD_SAMPLES}"),
            format!("must be at most {MAX_RECORD_SAMPLES} rows"),
        )
    };
    let table = reader
        .feed(bytes)
        .and_then(|()| reader.finish())
        .map_err(|e| match e {
            // The reader names the whole upload `profile`; here it is the body.
            crate::formats::UploadError::Invalid(i) if i.field == "profile" => InvalidInput {
                field: "body".into(),
                ..i
            },
            crate::formats::UploadError::Invalid(i) => i,
            crate::formats::UploadError::TooManySamples { limit } => too_many(limit),
        })?;
    table_to_record(table, query)
}

/// A `/v1/vibration` body as it came.
#[derive(Debug, Clone, Copy)]
pub enum VibrationBody<'a> {
    /// A JSON [`VibrationRequest`].
    Json(&'a [u8]),
    /// Delimited text, read with the query's options.
    Text(&'a [u8]),
}

/// The figures of a body and its query string (or the CLI's file and flags): the one path of
/// the HTTP service and the CLI.
///
/// # Errors
/// Malformed JSON (400); for a JSON body any query option (its fields go in the body); whatever
/// [`text_to_record`], [`VibrationRequest::into_record`] and
/// [`evaluate`](crate::spectral::time::vibration::evaluate) refuse, by field.
pub fn vibration(
    body: VibrationBody<'_>,
    query: &VibrationQuery,
) -> Result<crate::spectral::time::vibration::VibrationReport, RequestError> {
    let record = match body {
        VibrationBody::Json(bytes) => {
            if *query != VibrationQuery::default() {
                return Err(InvalidInput::new(
                    "query",
                    "",
                    "a JSON body carries its own options: give them in the body",
                )
                .into());
            }
            super::parse_json::<VibrationRequest>(bytes)?.into_record()?
        }
        VibrationBody::Text(bytes) => text_to_record(bytes, query)?,
    };
    Ok(crate::spectral::time::vibration::evaluate(&record)?)
}
