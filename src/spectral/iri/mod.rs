//! International Roughness Index (ASTM E1926; Sayers 1995; World Bank Technical Papers 45/46).
//!
//! The Golden Car quarter-car, normalised by its sprung mass, runs at 80 km/h over the profile's
//! 250 mm moving-average slope. Its state x = [z_s, z_s', z_u, z_u'] (in slope units) advances by the
//! exact discretisation of a piecewise-linear input: x <- ST x + PR s_i with ST = expm(A dx/V) and
//! PR = A^-1 (ST - I) B. The IRI is the mean of |x_1 - x_3| over the steps, in m/km.
//!
//! * [`car`] — the discretised Golden Car.
//! * [`grid`] — the elevations it reads: the uniform samples, or the interpolant of irregular stations.
//! * [`windows`] — continuous IRI and localized roughness from the same run.
//! * [`run`] — one pass per track giving the IRI, the segment IRIs and the windows together.
//! * [`units`] — m/km, and in/mi beside it on request.

pub mod car;
pub mod condition;
pub mod grid;
pub mod run;
pub mod units;
pub mod windows;

pub use car::GoldenCar;
pub use condition::{ConditionScheme, ConditionShare, Conditions};
pub use run::{profile_iri, IriOptions, IriPlan, ProfileIri};
pub use units::{IriUnits, IN_PER_MI_PER_M_PER_KM};
pub use windows::{
    ContinuousIri, ContinuousOptions, LocalizedRoughness, RoughArea, RoughnessOptions,
    DEFAULT_CONTINUOUS_STEP_M, DEFAULT_ROUGHNESS_BASE_M, DEFAULT_ROUGHNESS_THRESHOLD_M_PER_KM,
    MAX_CONTINUOUS_POINTS, MAX_ROUGH_AREAS,
};

use super::{positive, InvalidInput};
use serde::Serialize;
use utoipa::ToSchema;

/// Golden Car parameters, per unit sprung mass.
pub const K1: f64 = 653.0;
pub const K2: f64 = 63.3;
pub const C: f64 = 6.0;
pub const MU: f64 = 0.15;
/// The IRI speed, 80 km/h, in m/s.
pub const SPEED_MPS: f64 = 80.0 / 3.6;
/// The moving-average base length (m).
pub const BASE_LENGTH_M: f64 = 0.25;
/// The initialisation length (m): x starts at the mean slope of the first 11 m.
pub const INIT_LENGTH_M: f64 = 11.0;
/// Default segment length for segment IRIs (m).
pub const DEFAULT_SEGMENT_M: f64 = 100.0;
/// Most segments in one report; bounds the response.
pub const MAX_SEGMENTS: usize = 100_000;

/// The IRI of one stretch.
#[derive(Debug, Clone, PartialEq, Serialize, ToSchema)]
pub struct IriSegment {
    pub start_m: f64,
    pub end_m: f64,
    pub m_per_km: f64,
    /// `m_per_km` in in/mi, when asked (`iri_units=in_per_mi`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub in_per_mi: Option<f64>,
    /// The condition category of `m_per_km` (23 CFR 490.313(b)(1) by default: `good` below
    /// 95 in/mi (1.4994 m/km), `fair` from 95 to 170 in/mi (2.6831 m/km) inclusive, `poor`
    /// above; or the request's `iri.condition`). On the profile's segments (the MRI's with
    /// several tracks); absent from each track's own.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub condition: Option<String>,
}

/// The IRI of one track: over its whole length, per segment, and its localized roughness, all
/// from the same continuous run; the continuous IRI series when asked.
#[derive(Debug, Clone, PartialEq, Serialize, ToSchema)]
pub struct TrackIri {
    pub m_per_km: f64,
    /// `m_per_km` in in/mi, when asked.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub in_per_mi: Option<f64>,
    pub segments: Vec<IriSegment>,
    pub localized_roughness: LocalizedRoughness,
    /// The continuous IRI, when asked.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub continuous: Option<ContinuousIri>,
}

/// Segment length in steps and the number of segments, checked against [`MAX_SEGMENTS`].
///
/// # Errors
/// When the length is not finite and positive, is below the spacing, or gives more than
/// [`MAX_SEGMENTS`] segments.
pub fn check_segment_length(
    segment_length_m: f64,
    spacing_m: f64,
    steps: usize,
) -> Result<usize, InvalidInput> {
    let field = "iri.segment_length_m";
    positive(field, segment_length_m)?;
    let per = (segment_length_m / spacing_m).round();
    if per < 1.0 {
        return Err(InvalidInput::new(
            field,
            segment_length_m,
            format!("must be at least the spacing ({spacing_m} m)"),
        ));
    }
    let per = per.min(usize::MAX as f64) as usize;
    if steps.div_ceil(per) > MAX_SEGMENTS {
        return Err(InvalidInput::new(
            field,
            segment_length_m,
            format!("gives more than {MAX_SEGMENTS} segments; use a longer segment"),
        ));
    }
    Ok(per)
}

/// The IRI of `z` (m) at `spacing_m`, starting at station `start_m`, with segment IRIs every
/// `segment_length_m` and the default localized roughness. Step i (driven by the slope from
/// sample i) belongs to the segment holding station start + i dx; the state carries across
/// segment boundaries.
///
/// # Errors
/// When `z` has too few samples for one step, or the segment length is refused
/// ([`check_segment_length`]); the default base length must fit in the profile.
pub fn track_iri(
    z: &[f64],
    spacing_m: f64,
    start_m: f64,
    segment_length_m: f64,
) -> Result<TrackIri, InvalidInput> {
    let profile = super::Profile::uniform(vec![z.to_vec()], spacing_m, start_m, super::Units::M)?;
    let options = IriOptions {
        segment_length_m,
        ..IriOptions::default()
    };
    let plan = IriPlan::new(&profile, &options)?;
    let mut out = profile_iri(&profile, &plan);
    Ok(out.tracks.remove(0))
}

/// The running IRI: entry i is the IRI from the start to station start + (i+1) dx (m/km).
pub fn running_iri(z: &[f64], spacing_m: f64) -> Vec<f64> {
    let car = GoldenCar::new(spacing_m);
    let steps = car.steps(z.len());
    if steps == 0 {
        return Vec::new();
    }
    let mut x = car.initial_state(z);
    let mut total = 0.0;
    (0..steps)
        .map(|i| {
            total += car.run(&mut x, z, i..i + 1);
            1000.0 * total / (i + 1) as f64
        })
        .collect()
}
