//! The report on a map (SPEC §1.16): GeoJSON (RFC 7946) of a geo-referenced profile, written by
//! the georust `geojson` crate.
//!
//! One Feature per IRI segment and per localized-roughness area, each a LineString in
//! `[longitude, latitude]` order (WGS 84 degrees): its ends interpolated along the stations, the
//! profile's positions inside kept at most one every `geo_step_m`. Every feature's properties
//! carry `kind` (`iri_segment` or `localized_roughness`), `source` and its stations and figures.
//! When the report has the time domain (SPEC §1.15), each speed adds a Point per seat peak
//! (`time_domain_peak`, at the front axle's station) and a LineString per interval where a wheel
//! leaves the road (`contact_lost`, the wheel's own stations). [`features`] is the one place
//! that lists what a report puts on the map.

use crate::spectral::route::Route;
use crate::spectral::Report;
use geojson::{Feature, Geometry, JsonObject};
use serde_json::{json, Value};
use std::io::Write;

/// The features of `report` on `route`, positions kept at most one every `step_m` inside a
/// segment or an area. `source` names the input (a file, `upload`).
pub fn features(report: &Report, route: &Route, step_m: f64, source: &str) -> Vec<Feature> {
    let iri = &report.iri;
    let segments = iri.segments.iter().map(|s| {
        feature(
            route.path(s.start_m, s.end_m, step_m),
            json!({
                "kind": "iri_segment",
                "source": source,
                "start_m": s.start_m,
                "end_m": s.end_m,
                "m_per_km": s.m_per_km,
                "in_per_mi": s.m_per_km * crate::spectral::iri::IN_PER_MI_PER_M_PER_KM,
                "condition": s.condition,
            }),
        )
    });
    let lr = &iri.localized_roughness;
    let areas = lr.areas.iter().map(|a| {
        feature(
            route.path(a.start_m, a.end_m, step_m),
            json!({
                "kind": "localized_roughness",
                "source": source,
                "start_m": a.start_m,
                "end_m": a.end_m,
                "length_m": a.length_m,
                "max_m_per_km": a.max_m_per_km,
                "max_in_per_mi": a.max_m_per_km * crate::spectral::iri::IN_PER_MI_PER_M_PER_KM,
                "threshold_m_per_km": lr.threshold_m_per_km,
                "base_length_m": lr.base_length_m,
            }),
        )
    });
    segments
        .chain(areas)
        .chain(time_domain(report, route, step_m, source))
        .collect()
}

/// The time domain's features, speed by speed: a Point per seat peak at the front axle's station,
/// then per wheel a LineString per listed interval of lost contact, over the samples it covers
/// (half a simulated sample's spacing either side of its first and last sample's station, so
/// that an interval of one sample is a line of one spacing); none without the time domain.
fn time_domain<'a>(
    report: &'a Report,
    route: &'a Route,
    step_m: f64,
    source: &'a str,
) -> impl Iterator<Item = Feature> + 'a {
    report.responses.iter().flat_map(move |r| {
        let Some(td) = &r.time_domain else {
            return Vec::new();
        };
        let half = r.speed_mps / td.sample_rate_hz / 2.0;
        let peaks = td.seat.peaks.iter().map(|p| Feature {
            geometry: Some(Geometry::new_point(route.at(p.station_m))),
            ..feature(
                Vec::new(),
                json!({
                    "kind": "time_domain_peak",
                    "source": source,
                    "speed_kmh": r.speed_kmh,
                    "station_m": p.station_m,
                    "time_s": p.time_s,
                    "weighted_m_s2": p.weighted_m_s2,
                }),
            )
        });
        let lost = td.wheels.iter().flat_map(|(wheel, w)| {
            w.contact_lost.iter().map(move |c| {
                feature(
                    route.path(c.start_m - half, c.end_m + half, step_m),
                    json!({
                        "kind": "contact_lost",
                        "source": source,
                        "wheel": wheel,
                        "speed_kmh": r.speed_kmh,
                        "start_m": c.start_m,
                        "end_m": c.end_m,
                    }),
                )
            })
        });
        peaks.chain(lost).collect()
    })
}

fn feature(positions: Vec<[f64; 2]>, properties: Value) -> Feature {
    let properties: JsonObject = match properties {
        Value::Object(map) => map,
        _ => unreachable!("built as an object"),
    };
    Feature {
        bbox: None,
        geometry: Some(Geometry::new_line_string(positions)),
        id: None,
        properties: Some(properties),
        foreign_members: None,
    }
}

/// A FeatureCollection being written feature by feature (the batch's whole network streams
/// through one).
pub struct Collection<W: Write> {
    writer: geojson::FeatureWriter<W>,
}

impl<W: Write> Collection<W> {
    pub fn new(out: W) -> Self {
        Self {
            writer: geojson::FeatureWriter::from_writer(out),
        }
    }

    /// # Errors
    /// Writing to the output.
    pub fn write(&mut self, features: &[Feature]) -> std::io::Result<()> {
        for f in features {
            self.writer.write_feature(f).map_err(io_error)?;
        }
        Ok(())
    }

    /// Close the collection (an empty one when nothing was written).
    ///
    /// # Errors
    /// Writing to the output.
    pub fn finish(mut self) -> std::io::Result<()> {
        self.writer.finish().map_err(io_error)?;
        self.writer.flush().map_err(io_error)
    }
}

fn io_error(e: geojson::Error) -> std::io::Error {
    std::io::Error::other(e.to_string())
}

/// The whole FeatureCollection of one report, as bytes.
///
/// # Errors
/// Never for memory output in practice; a serialization error is passed on.
pub fn to_bytes(
    report: &Report,
    route: &Route,
    step_m: f64,
    source: &str,
) -> std::io::Result<Vec<u8>> {
    let mut out = Vec::new();
    let mut c = Collection::new(&mut out);
    c.write(&features(report, route, step_m, source))?;
    c.finish()?;
    out.push(b'\n');
    Ok(out)
}

/// The GeoJSON answer, for the OpenAPI document (the bytes are written by the `geojson` crate):
/// an RFC 7946 FeatureCollection.
#[derive(utoipa::ToSchema)]
#[allow(dead_code)]
pub struct GeoJsonCollection {
    /// `FeatureCollection`.
    #[schema(example = "FeatureCollection")]
    r#type: String,
    /// A LineString per IRI segment, then one per localized-roughness area; with the time domain
    /// (`time_domain=true`), per speed a Point per seat peak (`time_domain_peak`) and a
    /// LineString per interval a wheel leaves the road (`contact_lost`).
    features: Vec<GeoJsonFeature>,
}

/// One segment or rough area on the map.
#[derive(utoipa::ToSchema)]
#[allow(dead_code)]
pub struct GeoJsonFeature {
    /// `Feature`.
    #[schema(example = "Feature")]
    r#type: String,
    geometry: GeoJsonLineString,
    properties: GeoJsonProperties,
}

/// The stretch's positions.
#[derive(utoipa::ToSchema)]
#[allow(dead_code)]
pub struct GeoJsonLineString {
    /// `LineString` (a `Point` for a `time_domain_peak`, its `coordinates` one position: the
    /// peak's station interpolated along the stations).
    #[schema(example = "LineString")]
    r#type: String,
    /// `[longitude, latitude]` (WGS 84 degrees): the stretch's start and end interpolated along
    /// the stations, and the profile's positions between them at most one every `geo_step_m`.
    /// A `contact_lost` line runs from half a simulated sample's spacing before `start_m` to half
    /// one after `end_m`.
    #[schema(min_items = 2)]
    coordinates: Vec<[f64; 2]>,
}

/// A feature's figures.
#[derive(utoipa::ToSchema)]
#[allow(dead_code)]
pub struct GeoJsonProperties {
    /// `iri_segment`, `localized_roughness`, `time_domain_peak` or `contact_lost`.
    kind: String,
    /// The input: `upload` over HTTP, the file's path in the CLI.
    source: String,
    /// Station of the start (m; of a `contact_lost` interval's first sample, the wheel's own).
    start_m: Option<f64>,
    /// Station of the end (m; of a `contact_lost` interval's last sample).
    end_m: Option<f64>,
    /// The speed of a time-domain feature (km/h).
    speed_kmh: Option<f64>,
    /// A peak's station, the front axle's (m).
    station_m: Option<f64>,
    /// A peak's time from the start of the run (s).
    time_s: Option<f64>,
    /// A peak's Wk-weighted seat acceleration, with its sign (m/s^2).
    weighted_m_s2: Option<f64>,
    /// The wheel of a `contact_lost` interval (`front`, `rear`, `axle_1_left`, ...).
    wheel: Option<String>,
    /// A segment's IRI (m/km; the MRI with two tracks).
    m_per_km: Option<f64>,
    /// A segment's IRI (in/mi).
    in_per_mi: Option<f64>,
    /// A segment's condition (`iri.segments[].condition`).
    condition: Option<String>,
    /// An area's length (m).
    length_m: Option<f64>,
    /// An area's highest continuous IRI (m/km).
    max_m_per_km: Option<f64>,
    /// An area's highest continuous IRI (in/mi).
    max_in_per_mi: Option<f64>,
    /// The localized-roughness threshold (m/km).
    threshold_m_per_km: Option<f64>,
    /// The localized-roughness base length (m).
    base_length_m: Option<f64>,
}
