//! The options of an analysis in a request, and the rule for an option given twice.

use super::iri::IriInput;
use super::json::object_only;
use super::profile::ProfileInput;
use super::schema::optional_speeds_schema;
use super::sweep::{resolve_speeds, ComfortInput, SpeedRangeInput, TimeDomainInput};
use super::vehicle::VehicleSpec;
use crate::spectral::iri::{ConditionScheme, IriUnits};
use crate::spectral::psd::PsdOptions;
use crate::spectral::response::{FrequencyGrid, Scale, Speeds};
use crate::spectral::{AnalysisOptions, InvalidInput, Model};
use serde::Deserialize;
use utoipa::ToSchema;

/// Segment length of a Welch estimate.
#[derive(Debug, Clone, Copy, Default, PartialEq, Deserialize, ToSchema)]
#[serde(deny_unknown_fields, remote = "Self")]
pub struct SegmentInput {
    /// Metres: 16 samples to the whole profile (at most 65536 samples).
    #[schema(exclusive_minimum = 0.0)]
    pub segment_length_m: Option<f64>,
}

/// The frequencies at which responses are computed: `points` from `min_hz` to `max_hz`.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize, ToSchema)]
#[serde(deny_unknown_fields, default, remote = "Self")]
#[schema(as = FrequencyGrid)]
pub struct FrequencyInput {
    /// Hz, from 1e-3 to 1e4.
    #[schema(minimum = 1e-3, maximum = 1e4)]
    pub min_hz: f64,
    /// Hz, above `min_hz` and at most 1e4.
    #[schema(exclusive_minimum = 1e-3, maximum = 1e4)]
    pub max_hz: f64,
    #[schema(minimum = 2, maximum = 10000)]
    pub points: usize,
    pub scale: Scale,
}

impl Default for FrequencyInput {
    fn default() -> Self {
        let g = FrequencyGrid::default();
        Self {
            min_hz: g.min_hz(),
            max_hz: g.max_hz(),
            points: g.points(),
            scale: g.scale(),
        }
    }
}

impl FrequencyInput {
    /// The grid, checked by the core.
    ///
    /// # Errors
    /// As [`FrequencyGrid::new`].
    pub fn resolve(&self) -> Result<FrequencyGrid, InvalidInput> {
        FrequencyGrid::new(self.min_hz, self.max_hz, self.points, self.scale)
    }
}

/// Options of an analysis, shared by every body form (in a query string for CSV uploads).
#[derive(Debug, Clone, Default, PartialEq, Deserialize, ToSchema)]
#[serde(deny_unknown_fields, remote = "Self")]
pub struct AnalysisSettings {
    /// The vehicle; `barbosa-2011` when absent.
    pub vehicle: Option<VehicleSpec>,
    /// Speeds (km/h); 25.6, 80 and 120 when absent.
    #[schema(schema_with = optional_speeds_schema)]
    pub speeds_kmh: Option<Vec<f64>>,
    /// Segment IRIs (default 100 m), the continuous series (when given) and localized
    /// roughness (default 7.62 m, 2.5 m/km).
    pub iri: Option<IriInput>,
    /// Welch segment (default: the smallest power of two of samples spanning 91 m).
    pub psd: Option<SegmentInput>,
    pub frequency: Option<FrequencyInput>,
    /// `in_per_mi` adds an `in_per_mi` beside every IRI value in m/km (default `m_per_km`).
    #[serde(default, deserialize_with = "super::json::present")]
    #[schema(nullable = false)]
    pub iri_units: Option<IriUnits>,
    /// The seat point of the comfort figures (default the CG).
    pub comfort: Option<ComfortInput>,
    /// A range of speeds for the compact `speed_sweep` table; not with `speeds_kmh`.
    pub speeds: Option<SpeedRangeInput>,
    /// The vehicle driven along the profile at every listed speed: `responses[].time_domain`.
    pub time_domain: Option<TimeDomainInput>,
}

impl AnalysisSettings {
    /// The vehicle and the options, each checked once by the core.
    ///
    /// # Errors
    /// `speeds` for a range with a list; whatever [`VehicleSpec::resolve`], [`Speeds::new`],
    /// [`SpeedRange::new`](crate::spectral::sweep::SpeedRange::new), [`FrequencyGrid::new`] or
    /// [`Comfort::new`](crate::spectral::comfort::Comfort::new) refuses.
    pub fn resolve(&self) -> Result<(Model, AnalysisOptions), InvalidInput> {
        let vehicle = VehicleSpec::resolve(self.vehicle.as_ref())?;
        let (speeds, speed_sweep) =
            resolve_speeds(self.speeds_kmh.as_ref(), self.speeds.as_ref(), || {
                Ok(Some(Speeds::default()))
            })?;
        let frequency = match &self.frequency {
            None => FrequencyGrid::default(),
            Some(f) => f.resolve()?,
        };
        let options = AnalysisOptions {
            psd: PsdOptions {
                segment_length_m: self.psd.and_then(|p| p.segment_length_m),
            },
            iri_segment_length_m: self.iri.as_ref().and_then(|i| i.segment_length_m),
            iri_roughness: self
                .iri
                .as_ref()
                .and_then(|i| i.localized_roughness)
                .map(|r| r.options()),
            iri_continuous: self
                .iri
                .as_ref()
                .and_then(|i| i.continuous)
                .map(|c| c.options()),
            condition: match self.iri.as_ref().and_then(|i| i.condition.as_ref()) {
                None => ConditionScheme::default(),
                Some(c) => c.resolve()?,
            },
            iri_units: self.iri_units.unwrap_or_default(),
            speeds,
            frequency,
            comfort: ComfortInput::resolve(self.comfort.as_ref())?,
            speed_sweep,
            time_domain: self.time_domain.map(|t| t.resolve()).transpose()?,
            two_threads: true,
        };
        Ok((vehicle, options))
    }

    /// The one rule for an option given in two places (a body, or the CLI's JSON file, and the
    /// query string, or the CLI's flags): each option may be given once, in either place, and
    /// the two are combined; one given in both is refused, naming it.
    ///
    /// # Errors
    /// `{option}` given in both, with the text [`GIVEN_TWICE`].
    pub fn combine(body: Self, query: Self) -> Result<Self, InvalidInput> {
        fn once<T>(
            name: &str,
            body: Option<T>,
            query: Option<T>,
        ) -> Result<Option<T>, InvalidInput> {
            match (body, query) {
                (Some(_), Some(_)) => Err(InvalidInput::new(name, "given twice", GIVEN_TWICE)),
                (b, q) => Ok(b.or(q)),
            }
        }
        Ok(Self {
            vehicle: once("vehicle", body.vehicle, query.vehicle)?,
            speeds_kmh: once("speeds_kmh", body.speeds_kmh, query.speeds_kmh)?,
            iri: once("iri", body.iri, query.iri)?,
            psd: once("psd", body.psd, query.psd)?,
            frequency: once("frequency", body.frequency, query.frequency)?,
            iri_units: once("iri_units", body.iri_units, query.iri_units)?,
            comfort: once("comfort", body.comfort, query.comfort)?,
            speeds: once("speeds", body.speeds, query.speeds)?,
            time_domain: once("time_domain", body.time_domain, query.time_domain)?,
        })
    }
}

/// Why an option given in both the body and the query (or CLI flags) is refused.
pub const GIVEN_TWICE: &str =
    "is given both in the body (or the CLI's JSON file) and in the query string (or a \
     CLI flag): give each option once";

object_only!(SegmentInput);
object_only!(FrequencyInput);
object_only!(AnalysisSettings);

/// `POST /v1/analyses` as JSON: the profile and the analysis settings beside it.
///
/// The settings' fields are repeated rather than `#[serde(flatten)]`ed: serde cannot deny
/// unknown fields through a flatten, and a misspelt option must not pass silently.
#[derive(Debug, Clone, PartialEq, Deserialize, ToSchema)]
#[serde(deny_unknown_fields, remote = "Self")]
pub struct AnalysisRequest {
    pub profile: ProfileInput,
    pub vehicle: Option<VehicleSpec>,
    #[schema(schema_with = optional_speeds_schema)]
    pub speeds_kmh: Option<Vec<f64>>,
    pub iri: Option<IriInput>,
    pub psd: Option<SegmentInput>,
    pub frequency: Option<FrequencyInput>,
    #[serde(default, deserialize_with = "super::json::present")]
    #[schema(nullable = false)]
    pub iri_units: Option<IriUnits>,
    pub comfort: Option<ComfortInput>,
    pub speeds: Option<SpeedRangeInput>,
    pub time_domain: Option<TimeDomainInput>,
}

impl AnalysisRequest {
    pub fn split(self) -> (ProfileInput, AnalysisSettings) {
        let settings = AnalysisSettings {
            vehicle: self.vehicle,
            speeds_kmh: self.speeds_kmh,
            iri: self.iri,
            psd: self.psd,
            frequency: self.frequency,
            iri_units: self.iri_units,
            comfort: self.comfort,
            speeds: self.speeds,
            time_domain: self.time_domain,
        };
        (self.profile, settings)
    }
}

object_only!(AnalysisRequest);
