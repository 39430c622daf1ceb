//! What an analysis answers, apart from any transport: the JSON report (whole, as its summary, or
//! some of its sections: `include=`), one of its CSV tables (`table=` with `Accept: text/csv`),
//! or its segments and rough areas as GeoJSON (`format=geojson` or `Accept:
//! application/geo+json`, for a profile with coordinates).
//! These are output options: they shape the one report, never what is computed, so they are not
//! analysis settings (not in a JSON body, not in a multipart `options` part) and are read from the
//! query string beside [`UploadQuery`](crate::request::UploadQuery).
//!
//! Three report fields are computed only when asked (the continuous IRI, the speed sweep and the
//! time domain's series). A table, a chart or a section of one, asked for by name, turns it on
//! with its defaults ([`Needs::imply`]), as if the request had asked for it; only a speed sweep
//! beside a list of speeds is refused, naming the option to set, before any work.

use crate::request::{
    AnalysisSettings, ContinuousInput, IriInput, SpeedRangeInput, TimeDomainInput,
};
use crate::spectral::route::{check_geo_step, Route, DEFAULT_GEO_STEP_M};
use crate::spectral::{AnalysisOptions, InvalidInput};
use crate::summary::Include;
use crate::tables::TableKind;
use serde::Deserialize;
use utoipa::openapi::schema::{ObjectBuilder, Type};

/// A report field an analysis computes only when the request asks for it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Needs {
    /// `iri.continuous`: asked by `iri_continuous_m` (query) or `iri.continuous` (JSON).
    ContinuousIri,
    /// `speed_sweep`: asked by a range of speeds, `speeds` (query or JSON).
    SpeedSweep,
    /// `responses[].time_domain.series`: asked by `time_step_m` (query) or
    /// `time_domain.step_m` (JSON).
    TimeSeries,
}

/// The series step (m) a table or a chart of the time domain turns on when the request gives none.
pub const DEFAULT_TIME_STEP_M: f64 = 1.0;

impl Needs {
    /// Whether `options` ask for it.
    pub fn asked(self, options: &AnalysisOptions) -> bool {
        match self {
            Needs::ContinuousIri => options.iri_continuous.is_some(),
            Needs::SpeedSweep => options.speed_sweep.is_some(),
            Needs::TimeSeries => options.time_domain.is_some_and(|t| t.step_m().is_some()),
        }
    }

    /// `settings` asking for this field, as a request naming a chart, a table or a section of it
    /// expects: unchanged when they ask for it already; else with the defaults a request asking
    /// for it without values gets:
    /// * the continuous IRI: `"iri": {"continuous": {}}`, one value every 1 m, over the base
    ///   length of localized roughness when the settings give one (as the query's
    ///   `roughness_base_m` is the base length of both), else 7.62 m: the series drawn is then
    ///   the one the rough areas beside it come from;
    /// * a speed sweep: [`SpeedRangeInput::DEFAULT`], 20 to 120 km/h by 5, unless the settings
    ///   list speeds (`speeds_kmh`), which a range would replace: that request is left as it is,
    ///   and [`Needs::require`] refuses it;
    /// * the time domain's series: `"time_domain": {"step_m": 1}`, keeping the request's step
    ///   when it gives one (one point every [`DEFAULT_TIME_STEP_M`] of travel).
    pub fn imply(self, mut settings: AnalysisSettings) -> AnalysisSettings {
        match self {
            Needs::ContinuousIri => {
                let iri = settings.iri.get_or_insert_with(IriInput::default);
                if iri.continuous.is_none() {
                    iri.continuous = Some(ContinuousInput {
                        base_length_m: iri.localized_roughness.and_then(|r| r.base_length_m),
                        step_m: None,
                    });
                }
            }
            Needs::SpeedSweep => {
                if settings.speeds.is_none() && settings.speeds_kmh.is_none() {
                    settings.speeds = Some(SpeedRangeInput::DEFAULT);
                }
            }
            Needs::TimeSeries => {
                let t = settings
                    .time_domain
                    .get_or_insert_with(TimeDomainInput::default);
                t.step_m.get_or_insert(DEFAULT_TIME_STEP_M);
            }
        }
        settings
    }

    /// What it is and how to ask for it, in every request form.
    pub fn how(self) -> &'static str {
        match self {
            Needs::ContinuousIri => {
                "the continuous IRI, which is computed only when asked: set iri_continuous_m \
                 (the step in m, e.g. iri_continuous_m=1) in the query, or \"iri\": \
                 {\"continuous\": {}} in a JSON body"
            }
            Needs::SpeedSweep => {
                "a speed sweep, a range of speeds in place of the list speeds_kmh: drop \
                 speeds_kmh for the default range (20 to 120 km/h by 5), or set \
                 speeds=from:to:step (e.g. speeds=20:120:5) in the query, or \"speeds\": \
                 {\"from_kmh\": 20, \"to_kmh\": 120, \"step_kmh\": 5} in a JSON body"
            }
            Needs::TimeSeries => {
                "the time domain's series, which is computed only when asked: set time_step_m \
                 (the step in m, e.g. time_step_m=1) in the query, or \"time_domain\": \
                 {\"step_m\": 1} in a JSON body"
            }
        }
    }

    /// The 422 of `field` = `value` (a table, a chart, a section) that needs this.
    pub fn refusal(self, field: &str, value: &str) -> InvalidInput {
        InvalidInput::new(field, value, format!("needs {}", self.how()))
    }

    /// Refuse `field` = `value` (a table, a chart, a section) when it needs a field `options`
    /// do not ask for.
    ///
    /// # Errors
    /// [`Needs::refusal`] of `field` and `value`, naming the option to set.
    pub fn require(
        need: Option<Needs>,
        options: &AnalysisOptions,
        field: &str,
        value: &str,
    ) -> Result<(), InvalidInput> {
        match need {
            Some(need) if !need.asked(options) => Err(need.refusal(field, value)),
            _ => Ok(()),
        }
    }
}

/// The output options of `POST /v1/analyses`, from its query string.
#[derive(Debug, Clone, Default, PartialEq, Deserialize, utoipa::IntoParams)]
#[serde(deny_unknown_fields)]
#[into_params(parameter_in = Query)]
pub struct OutputQuery {
    /// One table of the report as `text/csv` (with `Accept: text/csv`, `text/*`, `*/*` or no
    /// Accept; refused beside an Accept that does not take text/csv): a header row with the unit
    /// in each column name, then one row per value, numbers in their shortest round-trip form
    /// (the JSON's digits), `null` as an empty cell. `continuous_iri` and `speed_sweep` turn on
    /// what they need with its defaults when the request does not ask for it (the series every
    /// 1 m; the speeds 20 to 120 km/h by 5, unless `speeds_kmh` lists speeds).
    #[param(schema_with = table_name_schema)]
    pub table: Option<String>,
    /// The JSON's shape: `summary` (the figures a dashboard tile shows, under 4 KB: profile,
    /// ISO 8608 without its bands, IRI without segments, modes, and per speed the RMS, comfort
    /// and DLC figures as columns), or a comma-separated list of top-level sections (`profile`,
    /// `psd`, `iso8608`, `iri`, `vehicle`, `modes`, `responses`, `speed_sweep`, `warnings`).
    /// Default: the whole report.
    pub include: Option<String>,
    /// `geojson` answers the report on a map (as `Accept: application/geo+json` does): an RFC
    /// 7946 FeatureCollection of a LineString per IRI segment and per localized-roughness area,
    /// `[longitude, latitude]` in WGS 84 degrees, for an upload with `lat` and `lon` columns
    /// (a 422 naming `lat` for one without). `json` (the default) the report.
    #[param(inline)]
    pub format: Option<OutputFormat>,
    /// With GeoJSON: the profile's positions inside a segment or an area are kept at most one
    /// every this many metres (default 10; from 0.01 to 1000000); the ends are always kept.
    #[param(minimum = 0.01, maximum = 1e6)]
    pub geo_step_m: Option<f64>,
}

/// The answer's format by name (`format=`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, utoipa::ToSchema)]
#[serde(rename_all = "lowercase")]
pub enum OutputFormat {
    Json,
    Geojson,
}

fn table_name_schema() -> ObjectBuilder {
    ObjectBuilder::new()
        .schema_type(Type::String)
        .enum_values(Some(TableKind::ALL.iter().map(|k| k.name())))
        .description(Some(
            "One table of the report as text/csv (with Accept: text/csv, text/*, */* or no \
             Accept; a 422 beside an Accept that does not take text/csv, or beside include=): a \
             header row with the unit in each column name, then one row per value, numbers in \
             their shortest round-trip form (the JSON's digits), null as an empty cell. \
             continuous_iri and speed_sweep turn on what they need with its defaults when the \
             request does not ask for it: the continuous IRI every 1 m (iri_continuous_m=1), \
             the speeds 20 to 120 km/h by 5 (speeds=20:120:5; refused beside speeds_kmh).",
        ))
}

/// The media ranges of an `Accept` header, with their qualities.
#[derive(Debug, Clone, PartialEq)]
pub struct Accept {
    /// (type, subtype, q), lower case; `None` for no header (anything is acceptable).
    ranges: Option<Vec<(String, String, f32)>>,
}

impl Accept {
    /// The ranges of `header` (`None`: no Accept header). A range that does not parse is
    /// ignored, as is an empty header.
    pub fn parse(header: Option<&str>) -> Self {
        let Some(header) = header.filter(|h| !h.trim().is_empty()) else {
            return Self { ranges: None };
        };
        let ranges = header
            .split(',')
            .filter_map(|range| {
                let mut parts = range.split(';');
                let (ty, sub) = parts.next()?.trim().split_once('/')?;
                let q = parts
                    .filter_map(|p| p.trim().split_once('='))
                    .find(|(k, _)| k.trim().eq_ignore_ascii_case("q"))
                    .map_or(Some(1.0), |(_, v)| v.trim().parse::<f32>().ok())?;
                Some((
                    ty.trim().to_ascii_lowercase(),
                    sub.trim().to_ascii_lowercase(),
                    q.clamp(0.0, 1.0),
                ))
            })
            .collect();
        Self {
            ranges: Some(ranges),
        }
    }

    /// The quality of `ty/sub` (lower case): that of the most specific range matching it, 0 when
    /// none does, 1 without an Accept header.
    pub fn quality(&self, ty: &str, sub: &str) -> f32 {
        let Some(ranges) = &self.ranges else {
            return 1.0;
        };
        ranges
            .iter()
            .filter_map(|(t, s, q)| {
                let specificity = match (t.as_str(), s.as_str()) {
                    (t, s) if t == ty && s == sub => 3,
                    (t, "*") if t == ty => 2,
                    ("*", "*") => 1,
                    _ => return None,
                };
                Some((specificity, *q))
            })
            .max_by(|a, b| a.0.cmp(&b.0))
            .map_or(0.0, |(_, q)| q)
    }

    /// Whether `ty/sub` is acceptable.
    pub fn takes(&self, ty: &str, sub: &str) -> bool {
        self.quality(ty, sub) > 0.0
    }
}

/// What `POST /v1/analyses` answers.
#[derive(Debug, Clone, PartialEq)]
pub enum Output {
    /// The report as JSON, shaped by `include`.
    Json(Include),
    /// One table as CSV.
    Table(TableKind),
    /// The segments and rough areas as GeoJSON, positions at most one every `step_m` inside.
    GeoJson { step_m: f64 },
}

impl Output {
    /// The answer the query's output options and the Accept header ask for:
    /// * `table=` gives that table, when Accept takes `text/csv`; with an Accept that does not
    ///   (`application/json`) it is a 422 naming `table`, as is `table=` beside `include=`;
    /// * no `table=`: the JSON, shaped by `include=`; but an Accept that takes `text/csv` and
    ///   not JSON is a 422 naming `table` and listing the tables. Any other Accept gets the JSON,
    ///   as before there were tables.
    ///
    /// # Errors
    /// An [`InvalidInput`] naming `table` or `include` and the value.
    pub fn resolve(query: &OutputQuery, accept: &Accept) -> Result<Self, InvalidInput> {
        let csv = accept.takes("text", "csv");
        let json = accept.takes("application", "json");
        // GeoJSON: asked by name, or by an Accept that prefers application/geo+json to JSON.
        let geo = match query.format {
            Some(OutputFormat::Geojson) => true,
            Some(OutputFormat::Json) => false,
            None => {
                accept.ranges.is_some()
                    && accept.quality("application", "geo+json")
                        > accept.quality("application", "json")
            }
        };
        if geo {
            if let Some((name, value)) = query
                .table
                .as_ref()
                .map(|t| ("table", t))
                .or(query.include.as_ref().map(|i| ("include", i)))
            {
                return Err(InvalidInput::new(
                    name,
                    value,
                    "shapes the JSON or CSV answer; GeoJSON (format=geojson or Accept:                      application/geo+json) answers the segments and rough areas on a map: give one",
                ));
            }
            let step_m = check_geo_step(query.geo_step_m.unwrap_or(DEFAULT_GEO_STEP_M))?;
            return Ok(Output::GeoJson { step_m });
        }
        if let Some(step) = query.geo_step_m {
            return Err(InvalidInput::new(
                "geo_step_m",
                step,
                "shapes the GeoJSON answer: give it with format=geojson (or Accept: application/geo+json)",
            ));
        }
        match (&query.table, &query.include) {
            (Some(_), Some(include)) => Err(InvalidInput::new(
                "include",
                include,
                "shapes the JSON report; table= answers one table as CSV: give one of them",
            )),
            (Some(table), None) => {
                let kind = TableKind::parse(table)?;
                if csv {
                    Ok(Output::Table(kind))
                } else {
                    Err(InvalidInput::new(
                        "table",
                        table,
                        "is answered as text/csv, which this request's Accept header does not \
                         take: send Accept: text/csv (or drop table= for the JSON report)",
                    ))
                }
            }
            (None, include) => {
                if csv && !json && accept.ranges.is_some() {
                    return Err(InvalidInput::new(
                        "table",
                        "(none)",
                        format!(
                            "Accept: text/csv answers one table: give table= one of {}",
                            TableKind::names()
                        ),
                    ));
                }
                Ok(Output::Json(Include::parse(
                    include.as_deref().unwrap_or(""),
                )?))
            }
        }
    }

    /// The field this answer needs that an analysis computes only when asked: a table's, or a
    /// `speed_sweep` section's.
    pub fn needs(&self) -> Option<Needs> {
        match self {
            Output::Table(kind) => kind.needs(),
            Output::Json(Include::Sections(s)) if s.contains(&"speed_sweep") => {
                Some(Needs::SpeedSweep)
            }
            Output::Json(_) | Output::GeoJson { .. } => None,
        }
    }

    /// Refuse, before the analysis, an answer of a field the request does not ask for (once
    /// [`Needs::imply`] has turned it on, only a speed sweep beside listed speeds).
    ///
    /// # Errors
    /// An [`InvalidInput`] naming `table` (or `include`), the value and the option to set.
    pub fn check(&self, options: &AnalysisOptions) -> Result<(), InvalidInput> {
        match self {
            Output::Table(kind) => Needs::require(kind.needs(), options, "table", kind.name()),
            Output::Json(Include::Sections(s)) if s.contains(&"speed_sweep") => {
                Needs::require(Some(Needs::SpeedSweep), options, "include", "speed_sweep")
            }
            Output::Json(_) | Output::GeoJson { .. } => Ok(()),
        }
    }

    /// Refuse GeoJSON of a profile that has no coordinates, before the analysis.
    ///
    /// # Errors
    /// An [`InvalidInput`] naming `lat` (and `lon`).
    pub fn check_route(&self, route: Option<&Route>) -> Result<(), InvalidInput> {
        match (self, route) {
            (Output::GeoJson { .. }, None) => Err(InvalidInput::new(
                "lat",
                "absent",
                "GeoJSON needs the profile's coordinates: a text upload with lat and lon columns                  (header lat/latitude and lon/lng/longitude, or lat= and lon= naming them)",
            )),
            _ => Ok(()),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn resolve(table: Option<&str>, include: Option<&str>, accept: Option<&str>) -> Output {
        try_resolve(table, include, accept).unwrap()
    }

    fn try_resolve(
        table: Option<&str>,
        include: Option<&str>,
        accept: Option<&str>,
    ) -> Result<Output, InvalidInput> {
        let q = OutputQuery {
            table: table.map(String::from),
            include: include.map(String::from),
            ..OutputQuery::default()
        };
        Output::resolve(&q, &Accept::parse(accept))
    }

    #[test]
    fn accept_takes_the_most_specific_range() {
        let a = Accept::parse(Some("text/*;q=0.5, text/csv;q=0, */*"));
        assert_eq!(a.quality("text", "csv"), 0.0);
        assert_eq!(a.quality("text", "plain"), 0.5);
        assert_eq!(a.quality("application", "json"), 1.0);
        assert_eq!(Accept::parse(None).quality("text", "csv"), 1.0);
        assert_eq!(Accept::parse(Some("")).quality("text", "csv"), 1.0);
        assert_eq!(
            Accept::parse(Some("application/json")).quality("text", "csv"),
            0.0
        );
        assert_eq!(
            Accept::parse(Some("Text/CSV ; Q=0.3")).quality("text", "csv"),
            0.3
        );
    }

    #[test]
    fn a_table_is_csv_and_the_rest_json() {
        let psd = Output::Table(TableKind::Psd);
        assert_eq!(resolve(Some("psd"), None, Some("text/csv")), psd);
        assert_eq!(resolve(Some("psd"), None, None), psd);
        assert_eq!(resolve(Some("psd"), None, Some("*/*")), psd);
        assert_eq!(resolve(None, None, None), Output::Json(Include::Full));
        assert_eq!(
            resolve(None, Some("summary"), Some("application/json")),
            Output::Json(Include::Summary)
        );
        // Accept of neither keeps the JSON, as before tables existed.
        assert_eq!(
            resolve(None, None, Some("image/png")),
            Output::Json(Include::Full)
        );
        assert_eq!(
            resolve(None, None, Some("text/csv, application/json;q=0.5")),
            Output::Json(Include::Full)
        );
    }

    #[test]
    fn bad_output_options_name_their_field() {
        let field = |t, i, a| try_resolve(t, i, a).unwrap_err();
        let e = field(None, None, Some("text/csv"));
        assert_eq!(e.field, "table");
        assert!(e.message.contains("speed_sweep"), "{}", e.message);
        let e = field(Some("nope"), None, Some("text/csv"));
        assert_eq!((e.field.as_str(), e.value.as_str()), ("table", "nope"));
        let e = field(Some("psd"), None, Some("application/json"));
        assert_eq!((e.field.as_str(), e.value.as_str()), ("table", "psd"));
        let e = field(Some("psd"), Some("summary"), Some("text/csv"));
        assert_eq!(e.field, "include");
        let e = field(None, Some("psd,nope"), None);
        assert_eq!((e.field.as_str(), e.value.as_str()), ("include", "nope"));
    }

    #[test]
    fn fields_computed_on_request_must_be_asked_for() {
        let options = AnalysisOptions::default();
        let e = Output::Table(TableKind::ContinuousIri)
            .check(&options)
            .unwrap_err();
        assert_eq!(e.field, "table");
        assert!(e.message.contains("iri_continuous_m"), "{}", e.message);
        let e = Output::Json(Include::parse("iri,speed_sweep").unwrap())
            .check(&options)
            .unwrap_err();
        assert_eq!(
            (e.field.as_str(), e.value.as_str()),
            ("include", "speed_sweep")
        );
        assert!(e.message.contains("speeds=20:120:5"), "{}", e.message);
        assert!(Output::Table(TableKind::Psd).check(&options).is_ok());
    }
}
