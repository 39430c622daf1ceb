//! The request types of the API, apart from any transport: each turns into the core's validated
//! inputs, so the HTTP handlers and the CLI take the same path from a request to a report.

use crate::formats::TableOptions;
use crate::spectral::halfcar::{self, Vehicle};
use crate::spectral::psd::PsdOptions;
use crate::spectral::report::DEFAULT_SPEEDS_KMH;
use crate::spectral::response::{FrequencyGrid, Road};
use crate::spectral::{analyze, AnalysisOptions, InvalidInput, Profile, Report, Units};
use serde::{Deserialize, Deserializer, Serialize};
use utoipa::ToSchema;

/// A vehicle: a preset by name, or every parameter.
#[derive(Debug, Clone, PartialEq, Serialize, ToSchema)]
#[serde(untagged)]
pub enum VehicleSpec {
    Preset {
        /// A name from `GET /v1/vehicle/presets`, e.g. `barbosa-2011`.
        preset: String,
    },
    Parameters(Vehicle),
}

impl<'de> Deserialize<'de> for VehicleSpec {
    /// An object with `preset` is a preset; any other is the parameters, whose errors keep their
    /// path (`front.unsprung_mass_kg`) rather than an untagged enum's "no variant matched".
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        use serde::de::Error;
        let value = serde_json::Value::deserialize(d)?;
        if let Some(preset) = value.as_object().and_then(|o| o.get("preset")) {
            let Some(name) = preset.as_str() else {
                return Err(D::Error::custom("preset: must be a string"));
            };
            if value.as_object().is_some_and(|o| o.len() > 1) {
                return Err(D::Error::custom("a preset takes no other fields"));
            }
            return Ok(VehicleSpec::Preset {
                preset: name.to_string(),
            });
        }
        serde_path_to_error::deserialize(value)
            .map(VehicleSpec::Parameters)
            .map_err(|e| match e.path().to_string().as_str() {
                "." => D::Error::custom(e.inner()),
                path => D::Error::custom(format!("{path}: {}", e.inner())),
            })
    }
}

impl VehicleSpec {
    /// The vehicle, checked; the default preset when `None`.
    pub fn resolve(spec: Option<&VehicleSpec>) -> Result<Vehicle, InvalidInput> {
        let v = match spec {
            None => Vehicle::default(),
            Some(VehicleSpec::Parameters(v)) => *v,
            Some(VehicleSpec::Preset { preset }) => halfcar::preset(preset).ok_or_else(|| {
                let names: Vec<_> = halfcar::presets().iter().map(|p| p.name).collect();
                InvalidInput::new(
                    "vehicle.preset",
                    preset,
                    format!("is not a preset (presets: {})", names.join(", ")),
                )
            })?,
        };
        v.validate("vehicle")?;
        Ok(v)
    }
}

/// A profile in JSON: `elevations` (one track) or `tracks` (several), uniform at `spacing_m` or
/// at `stations_m`.
#[derive(Debug, Clone, PartialEq, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct ProfileInput {
    /// Elevations of one track.
    pub elevations: Option<Vec<f64>>,
    /// Elevations of several tracks (wheel paths), each as long as the others.
    pub tracks: Option<Vec<Vec<f64>>>,
    /// Sample spacing (m); required without stations; with stations, the spacing to resample at.
    pub spacing_m: Option<f64>,
    /// Stations (m), strictly increasing; irregular ones are resampled.
    pub stations_m: Option<Vec<f64>>,
    #[serde(default)]
    pub units: Units,
    /// Station of the first sample without stations (m, default 0).
    pub start_m: Option<f64>,
}

impl ProfileInput {
    /// Elevation samples per track, before any resampling.
    pub fn samples(&self) -> usize {
        match (&self.elevations, &self.tracks) {
            (Some(e), _) => e.len(),
            (None, Some(t)) => t.iter().map(Vec::len).max().unwrap_or(0),
            (None, None) => 0,
        }
    }

    pub fn into_profile(self) -> Result<Profile, InvalidInput> {
        let tracks = match (self.elevations, self.tracks) {
            (Some(e), None) => vec![e],
            (None, Some(t)) => t,
            (Some(_), Some(_)) => {
                return Err(InvalidInput::new(
                    "profile.tracks",
                    "both given",
                    "give elevations or tracks, not both",
                ))
            }
            (None, None) => {
                return Err(InvalidInput::new(
                    "profile.elevations",
                    "missing",
                    "give elevations (or tracks)",
                ))
            }
        };
        match self.stations_m {
            Some(stations) => {
                if self.start_m.is_some() {
                    return Err(InvalidInput::new(
                        "profile.start_m",
                        "given with stations_m",
                        "the first station is the start",
                    ));
                }
                Profile::from_stations(&stations, tracks, self.spacing_m, self.units)
            }
            None => {
                let Some(dx) = self.spacing_m else {
                    return Err(InvalidInput::new(
                        "profile.spacing_m",
                        "missing",
                        "is required without stations_m",
                    ));
                };
                Profile::uniform(tracks, dx, self.start_m.unwrap_or(0.0), self.units)
            }
        }
    }
}

/// Segment length of a Welch estimate or of segment IRIs.
#[derive(Debug, Clone, Copy, Default, PartialEq, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct SegmentInput {
    pub segment_length_m: Option<f64>,
}

/// Options of an analysis, shared by every body form (in a query string for CSV uploads).
#[derive(Debug, Clone, Default, PartialEq, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct AnalysisSettings {
    /// The vehicle; `barbosa-2011` when absent.
    pub vehicle: Option<VehicleSpec>,
    /// Speeds (km/h); 25.6, 80 and 120 when absent.
    pub speeds_kmh: Option<Vec<f64>>,
    /// Segment IRIs (default 100 m).
    pub iri: Option<SegmentInput>,
    /// Welch segment (default: the smallest power of two of samples spanning 91 m).
    pub psd: Option<SegmentInput>,
    pub frequency: Option<FrequencyGrid>,
}

impl AnalysisSettings {
    pub fn resolve(&self) -> Result<(Vehicle, AnalysisOptions), InvalidInput> {
        let vehicle = VehicleSpec::resolve(self.vehicle.as_ref())?;
        let options = AnalysisOptions {
            psd: PsdOptions {
                segment_length_m: self.psd.and_then(|p| p.segment_length_m),
            },
            iri_segment_length_m: self.iri.and_then(|i| i.segment_length_m),
            speeds_kmh: self
                .speeds_kmh
                .clone()
                .unwrap_or_else(|| DEFAULT_SPEEDS_KMH.to_vec()),
            frequency: self.frequency.unwrap_or_default(),
        };
        Ok((vehicle, options))
    }
}

/// `POST /v1/analyses` as JSON: the profile and the analysis settings beside it.
///
/// The settings' fields are repeated rather than `#[serde(flatten)]`ed: serde cannot deny
/// unknown fields through a flatten, and a misspelt option must not pass silently.
#[derive(Debug, Clone, PartialEq, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct AnalysisRequest {
    pub profile: ProfileInput,
    pub vehicle: Option<VehicleSpec>,
    pub speeds_kmh: Option<Vec<f64>>,
    pub iri: Option<SegmentInput>,
    pub psd: Option<SegmentInput>,
    pub frequency: Option<FrequencyGrid>,
}

impl AnalysisRequest {
    pub fn split(self) -> (ProfileInput, AnalysisSettings) {
        let settings = AnalysisSettings {
            vehicle: self.vehicle,
            speeds_kmh: self.speeds_kmh,
            iri: self.iri,
            psd: self.psd,
            frequency: self.frequency,
        };
        (self.profile, settings)
    }
}

/// A report through the one path every caller takes: resolve the settings, analyse.
pub fn run_analysis(
    profile: &Profile,
    settings: &AnalysisSettings,
) -> Result<Report, InvalidInput> {
    let (vehicle, options) = settings.resolve()?;
    analyze(profile, &vehicle, &options)
}

/// Options of a delimited-text upload, from the query string (or the CLI's flags).
#[derive(Debug, Clone, Default, PartialEq, Deserialize, ToSchema, utoipa::IntoParams)]
#[serde(deny_unknown_fields)]
#[into_params(parameter_in = Query)]
pub struct UploadQuery {
    /// Spacing (m): required for one column; for stations, the spacing to resample at.
    pub spacing_m: Option<f64>,
    /// Units of the elevations, `m` (default) or `mm`.
    pub units: Option<Units>,
    /// Station of the first sample of a one-column upload (m).
    pub start_m: Option<f64>,
    /// Comma-separated speeds (km/h), e.g. `25.6,120`.
    pub speeds_kmh: Option<String>,
    /// A vehicle preset.
    pub vehicle: Option<String>,
    /// Segment length of segment IRIs (m).
    pub iri_segment_m: Option<f64>,
    /// Welch segment length (m).
    pub psd_segment_m: Option<f64>,
    pub frequency_min_hz: Option<f64>,
    pub frequency_max_hz: Option<f64>,
    pub frequency_points: Option<usize>,
    pub frequency_scale: Option<crate::spectral::response::Scale>,
}

impl UploadQuery {
    /// Whether the query sets anything beyond how to read the table.
    pub fn has_settings(&self) -> bool {
        self.speeds_kmh.is_some()
            || self.vehicle.is_some()
            || self.iri_segment_m.is_some()
            || self.psd_segment_m.is_some()
            || self.frequency_min_hz.is_some()
            || self.frequency_max_hz.is_some()
            || self.frequency_points.is_some()
            || self.frequency_scale.is_some()
    }

    pub fn table_options(&self) -> TableOptions {
        TableOptions {
            spacing_m: self.spacing_m,
            units: self.units.unwrap_or_default(),
            start_m: self.start_m,
        }
    }

    pub fn settings(&self) -> Result<AnalysisSettings, InvalidInput> {
        let speeds_kmh = match &self.speeds_kmh {
            None => None,
            Some(list) => Some(
                list.split(',')
                    .enumerate()
                    .map(|(i, s)| {
                        s.trim().parse::<f64>().map_err(|_| {
                            InvalidInput::new(format!("speeds_kmh[{i}]"), s, "is not a number")
                        })
                    })
                    .collect::<Result<Vec<_>, _>>()?,
            ),
        };
        let mut frequency = FrequencyGrid::default();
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
            iri: self.iri_segment_m.map(|l| SegmentInput {
                segment_length_m: Some(l),
            }),
            psd: self.psd_segment_m.map(|l| SegmentInput {
                segment_length_m: Some(l),
            }),
            frequency: custom.then_some(frequency),
        })
    }
}

/// A model road for `POST /v1/vehicle/response`: an ISO 8608 class, or G_d(n0) and a waviness.
#[derive(Debug, Clone, Default, PartialEq, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct RoadSpec {
    /// A class A-H: its geometric-mean G_d(n0), w = 2.
    pub iso_class: Option<String>,
    /// G_d(n0) at n0 = 0.1 cycles/m (m^3).
    pub gd_n0_m3: Option<f64>,
    /// The waviness w (default 2).
    pub waviness: Option<f64>,
}

impl RoadSpec {
    pub fn resolve(&self) -> Result<Road<'static>, InvalidInput> {
        match (&self.iso_class, self.gd_n0_m3) {
            (Some(_), Some(_)) => Err(InvalidInput::new(
                "road",
                "iso_class and gd_n0_m3",
                "give one of them",
            )),
            (Some(class), None) => {
                if self.waviness.is_some() {
                    return Err(InvalidInput::new(
                        "road.waviness",
                        "given with iso_class",
                        "a class fixes w = 2",
                    ));
                }
                Road::iso_class(class)
            }
            (None, Some(g)) => Road::model(g, self.waviness.unwrap_or(2.0)),
            (None, None) => Err(InvalidInput::new(
                "road",
                "{}",
                "give iso_class or gd_n0_m3",
            )),
        }
    }
}

/// `POST /v1/vehicle/modes`.
#[derive(Debug, Clone, Default, PartialEq, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct ModesRequest {
    pub vehicle: Option<VehicleSpec>,
}

/// `POST /v1/vehicle/response`.
#[derive(Debug, Clone, PartialEq, Deserialize, ToSchema)]
#[serde(deny_unknown_fields)]
pub struct ResponseRequest {
    pub vehicle: Option<VehicleSpec>,
    pub speeds_kmh: Vec<f64>,
    pub frequency: Option<FrequencyGrid>,
    /// Without a road the response is the inertance alone.
    pub road: Option<RoadSpec>,
}
