//! The whole analysis of one profile: the one code path every caller (HTTP, CLI, benches) uses.

use super::halfcar::{self, Mode, Vehicle};
use super::iri::{self, IriSegment, TrackIri};
use super::iso8608::{self, Iso8608};
use super::profile::Profile;
use super::psd::{self, PsdOptions, RoadPsd};
use super::response::{self, FrequencyGrid, Road, SpeedResponse};
use super::InvalidInput;
use serde::Serialize;
use utoipa::ToSchema;

/// Speeds (km/h) analysed when a request names none.
pub const DEFAULT_SPEEDS_KMH: [f64; 3] = [25.6, 80.0, 120.0];

/// What to compute beyond the defaults.
#[derive(Debug, Clone, PartialEq)]
pub struct AnalysisOptions {
    pub psd: PsdOptions,
    /// Segment length for segment IRIs (m); [`iri::DEFAULT_SEGMENT_M`] when `None`.
    pub iri_segment_length_m: Option<f64>,
    pub speeds_kmh: Vec<f64>,
    pub frequency: FrequencyGrid,
}

impl Default for AnalysisOptions {
    fn default() -> Self {
        Self {
            psd: PsdOptions::default(),
            iri_segment_length_m: None,
            speeds_kmh: DEFAULT_SPEEDS_KMH.to_vec(),
            frequency: FrequencyGrid::default(),
        }
    }
}

/// What the analysis took as its profile.
#[derive(Debug, Clone, PartialEq, Serialize, ToSchema)]
pub struct ProfileSummary {
    pub samples: usize,
    pub length_m: f64,
    pub spacing_m: f64,
    pub start_m: f64,
    /// Whether irregular stations were resampled to `spacing_m`.
    pub resampled: bool,
    pub tracks: usize,
}

/// The IRI of the profile. With several tracks `m_per_km` and `segments` are the MRI (mean of the
/// tracks' IRIs) and `hri` is the IRI of their point-by-point mean.
#[derive(Debug, Clone, PartialEq, Serialize, ToSchema)]
pub struct IriReport {
    pub m_per_km: f64,
    pub segment_length_m: f64,
    pub segments: Vec<IriSegment>,
    /// Each track's IRI, in upload order.
    pub tracks: Vec<TrackIri>,
    /// Mean of the tracks' IRIs; `null` for one track.
    pub mri_m_per_km: Option<f64>,
    /// IRI of the mean profile; `null` for one track.
    pub hri: Option<TrackIri>,
}

/// The whole analysis.
#[derive(Debug, Clone, PartialEq, Serialize, ToSchema)]
pub struct Report {
    pub profile: ProfileSummary,
    /// The PSD of the profile (of the mean of the tracks when there are several).
    pub psd: RoadPsd,
    /// `null` when no 1/3-octave band lies in the fit band (a warning says so).
    pub iso8608: Option<Iso8608>,
    pub iri: IriReport,
    pub vehicle: Vehicle,
    pub modes: Vec<Mode>,
    pub responses: Vec<SpeedResponse>,
    pub warnings: Vec<String>,
}

/// Analyse `profile` with `vehicle`: PSD, ISO 8608 class, IRI, modes and the ride response at every
/// speed. Every input is checked before any work.
///
/// ```
/// use ridespec::spectral::{analyze, AnalysisOptions, Profile, Units, Vehicle};
/// let z: Vec<f64> = (0..4000).map(|i| 1e-3 * (0.05 * i as f64).sin()).collect();
/// let profile = Profile::uniform(vec![z], 0.25, 0.0, Units::M).unwrap();
/// let report = analyze(&profile, &Vehicle::default(), &AnalysisOptions::default()).unwrap();
/// assert_eq!(report.modes.len(), 4);
/// assert!(report.iri.m_per_km > 0.0);
/// ```
pub fn analyze(
    profile: &Profile,
    vehicle: &Vehicle,
    options: &AnalysisOptions,
) -> Result<Report, InvalidInput> {
    let dx = profile.spacing_m();
    let samples = profile.samples();
    vehicle.validate("vehicle")?;
    response::check_speeds(&options.speeds_kmh)?;
    options.frequency.validate()?;
    psd::segment_samples(samples, dx, &options.psd)?;
    let segment_length_m = options
        .iri_segment_length_m
        .unwrap_or(iri::DEFAULT_SEGMENT_M);
    let car = iri::GoldenCar::new(dx);
    iri::check_segment_length(segment_length_m, dx, car.steps(samples))?;

    let mut warnings = Vec::new();
    if profile.resampled() {
        warnings.push(format!(
            "the stations were not uniform: the profile was linearly resampled at {dx} m ({samples} samples)"
        ));
    }
    if dx > iri::BASE_LENGTH_M {
        warnings.push(format!(
            "spacing {dx} m is coarser than the 0.25 m the IRI's moving average assumes; ASTM E1926 asks for 0.25 m or less"
        ));
    }

    let mean = profile.mean_track();
    let tracks = profile.tracks();
    let start = profile.start_m();
    let track_iris = tracks
        .iter()
        .map(|z| iri::track_iri(z, dx, start, segment_length_m))
        .collect::<Result<Vec<_>, _>>()?;
    let (iri_report, road_psd) = std::thread::scope(|scope| {
        let psd = scope.spawn(|| psd::road_psd(&mean, dx, &options.psd));
        let hri = (tracks.len() > 1)
            .then(|| iri::track_iri(&mean, dx, start, segment_length_m))
            .transpose();
        let iri = summarise_iri(track_iris, hri, segment_length_m);
        (iri, psd.join().expect("the PSD thread does not panic"))
    });
    let iri = iri_report?;
    let road_psd = road_psd?;
    drop(mean);

    let iso = iso8608::classify(&road_psd);
    if iso.is_none() {
        warnings.push(format!(
            "no 1/3-octave band centre lies in [0.011, 2.83] cycles/m within the resolved band [{:.4}, {:.4}] cycles/m: \
             the profile is too short or too coarse for an ISO 8608 class",
            road_psd.resolved_band_cpm[0], road_psd.resolved_band_cpm[1]
        ));
    }
    let modes = halfcar::modes(vehicle)?;
    let responses = response::responses(
        vehicle,
        &options.speeds_kmh,
        &options.frequency,
        &Road::Measured(&road_psd),
    )?;
    for r in &responses {
        match r.covered_band_hz {
            None => warnings.push(format!(
                "at {} km/h the profile's resolved band covers no frequency of the grid: no ride response",
                r.speed_kmh
            )),
            Some([lo, hi]) if r.frequency_hz.first() != Some(&lo) || r.frequency_hz.last() != Some(&hi) => {
                warnings.push(format!(
                    "at {} km/h the profile's PSD covers {lo:.3} to {hi:.3} Hz of the grid; the response is not extrapolated beyond",
                    r.speed_kmh
                ))
            }
            Some(_) => {}
        }
    }
    Ok(Report {
        profile: ProfileSummary {
            samples,
            length_m: profile.length_m(),
            spacing_m: dx,
            start_m: start,
            resampled: profile.resampled(),
            tracks: tracks.len(),
        },
        psd: road_psd,
        iso8608: iso,
        iri,
        vehicle: *vehicle,
        modes,
        responses,
        warnings,
    })
}

fn summarise_iri(
    tracks: Vec<TrackIri>,
    hri: Result<Option<TrackIri>, InvalidInput>,
    segment_length_m: f64,
) -> Result<IriReport, InvalidInput> {
    let hri = hri?;
    if tracks.len() == 1 {
        return Ok(IriReport {
            m_per_km: tracks[0].m_per_km,
            segment_length_m,
            segments: tracks[0].segments.clone(),
            tracks,
            mri_m_per_km: None,
            hri,
        });
    }
    let count = tracks.len() as f64;
    let mri = tracks.iter().map(|t| t.m_per_km).sum::<f64>() / count;
    let segments = (0..tracks[0].segments.len())
        .map(|s| IriSegment {
            m_per_km: tracks.iter().map(|t| t.segments[s].m_per_km).sum::<f64>() / count,
            ..tracks[0].segments[s].clone()
        })
        .collect();
    Ok(IriReport {
        m_per_km: mri,
        segment_length_m,
        segments,
        tracks,
        mri_m_per_km: Some(mri),
        hri,
    })
}
