//! The whole analysis of one profile: the one code path every caller (HTTP, CLI, benches) uses.

use super::comfort::Comfort;
use super::iri::units::WithUnits;
use super::iri::{
    self, ConditionScheme, Conditions, ContinuousIri, ContinuousOptions, IriOptions, IriPlan,
    IriSegment, IriUnits, LocalizedRoughness, ProfileIri, RoughnessOptions, TrackIri,
};
use super::iso8608::{self, Iso8608};
use super::models;
use super::profile::Profile;
use super::psd::{self, PsdOptions, RoadPsd};
use super::response::{self, FrequencyGrid, Road, SpeedResponse, Speeds, TwoTracks};
use super::sweep::{self, SpeedRange, SweepRow};
use super::time::drive::{self, TimeDomainOptions, TimeRoad};
use super::vehicle::{Mode, Model, Parameters};
use super::InvalidInput;
use serde::Serialize;
use utoipa::ToSchema;

pub use super::response::DEFAULT_SPEEDS_KMH;

/// What to compute beyond the defaults. The speeds and the grid are checked when they are made;
/// the segment lengths depend on the profile and are checked by [`analyze`].
#[derive(Debug, Clone, PartialEq)]
pub struct AnalysisOptions {
    pub psd: PsdOptions,
    /// Segment length for segment IRIs (m); [`iri::DEFAULT_SEGMENT_M`] when `None`.
    pub iri_segment_length_m: Option<f64>,
    /// Localized roughness (always computed): base length and threshold, checked by [`analyze`].
    /// `None`: the defaults (fitted to a profile too short or coarse for them).
    pub iri_roughness: Option<RoughnessOptions>,
    /// The continuous-IRI series, when asked: base length and decimation step.
    pub iri_continuous: Option<ContinuousOptions>,
    /// With [`IriUnits::InPerMi`] every IRI value also carries its in/mi.
    pub iri_units: IriUnits,
    /// The listed speeds, each with its spectra; `None` for none (a sweep alone).
    pub speeds: Option<Speeds>,
    pub frequency: FrequencyGrid,
    /// The seat point of the comfort figures (default the CG).
    pub comfort: Comfort,
    /// A range of speeds for the compact `speed_sweep` table; none by default.
    pub speed_sweep: Option<SpeedRange>,
    /// The condition categories of the segment IRIs (default the FHWA's, 23 CFR 490.313(b)(1)).
    pub condition: ConditionScheme,
    /// The vehicle driven along the profile at every listed speed (SPEC §1.15), when asked.
    pub time_domain: Option<TimeDomainOptions>,
    /// The PSD on a thread of its own beside the IRIs, and the time domain's simulation beside
    /// its filters (the default: one report's latency). A caller that already runs a report on
    /// every core (the batch, one input per `--jobs` worker; the server while no other worker is
    /// free) sets `false`, so that a report takes one core and N jobs take N. The report is the
    /// same either way.
    pub two_threads: bool,
}

impl Default for AnalysisOptions {
    /// The default speeds ([`response::DEFAULT_SPEEDS_KMH`]) and grid, the seat at the CG, no sweep.
    fn default() -> Self {
        Self {
            psd: PsdOptions::default(),
            iri_segment_length_m: None,
            iri_roughness: None,
            iri_continuous: None,
            iri_units: IriUnits::default(),
            speeds: Some(Speeds::default()),
            frequency: FrequencyGrid::default(),
            comfort: Comfort::default(),
            speed_sweep: None,
            condition: ConditionScheme::default(),
            time_domain: None,
            two_threads: true,
        }
    }
}

impl AnalysisOptions {
    /// The IRI's options, defaults filled in.
    pub fn iri_options(&self) -> IriOptions {
        IriOptions {
            segment_length_m: self.iri_segment_length_m.unwrap_or(iri::DEFAULT_SEGMENT_M),
            localized_roughness: self.iri_roughness,
            continuous: self.iri_continuous,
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
    /// The columns of a table upload used as stations and tracks (absent for JSON bodies).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub columns: Option<ProfileColumns>,
}

/// The columns of an uploaded table the profile was read from: header names, or `column N`.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, ToSchema)]
pub struct ProfileColumns {
    /// `null` for an upload of elevations only.
    pub station: Option<String>,
    /// One per track, in the profile's order.
    pub tracks: Vec<String>,
    /// The latitude column (WGS 84 degrees), when the upload has coordinates.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub lat: Option<String>,
    /// The longitude column (WGS 84 degrees), when the upload has coordinates.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub lon: Option<String>,
}

/// The IRI of the profile. With several tracks `m_per_km` and `segments` are the MRI (mean of the
/// tracks' IRIs), `localized_roughness` and `continuous` are those of the continuous MRI (the
/// mean of the tracks' continuous IRIs, as FHWA's smoothness specifications judge localized
/// roughness), each track's own are in `tracks[]`, and `hri` is the IRI of their point-by-point
/// mean. With one track they are that track's.
#[derive(Debug, Clone, PartialEq, Serialize, ToSchema)]
pub struct IriReport {
    pub m_per_km: f64,
    /// `m_per_km` in in/mi, when asked (`iri_units=in_per_mi`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub in_per_mi: Option<f64>,
    pub segment_length_m: f64,
    /// Each with its `condition`.
    pub segments: Vec<IriSegment>,
    /// The length and percent of the profile in each condition category of `segments`.
    pub conditions: Conditions,
    /// Each track's IRI, in upload order.
    pub tracks: Vec<TrackIri>,
    /// Mean of the tracks' IRIs; `null` for one track.
    pub mri_m_per_km: Option<f64>,
    /// `mri_m_per_km` in in/mi, when asked and there are several tracks.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub mri_in_per_mi: Option<f64>,
    /// IRI of the mean profile; `null` for one track.
    pub hri: Option<TrackIri>,
    pub localized_roughness: LocalizedRoughness,
    /// The continuous IRI, when asked.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub continuous: Option<ContinuousIri>,
}

impl WithUnits for IriReport {
    fn set_units(&mut self, units: IriUnits) {
        self.in_per_mi = units.second(self.m_per_km);
        self.mri_in_per_mi = self.mri_m_per_km.and_then(|m| units.second(m));
        self.segments.iter_mut().for_each(|s| s.set_units(units));
        self.tracks.iter_mut().for_each(|t| t.set_units(units));
        if let Some(h) = &mut self.hri {
            h.set_units(units);
        }
        self.localized_roughness.set_units(units);
        if let Some(c) = &mut self.continuous {
            c.set_units(units);
        }
    }
}

/// The whole analysis.
#[derive(Debug, Clone, PartialEq, Serialize, ToSchema)]
pub struct Report {
    pub profile: ProfileSummary,
    /// The PSD of the profile (the mean of the tracks' PSDs when there are several).
    pub psd: RoadPsd,
    /// `null` when no 1/3-octave band lies in the fit band (a warning says so).
    pub iso8608: Option<Iso8608>,
    pub iri: IriReport,
    /// The vehicle's parameters as resolved: the half-car's, or a vehicle on axles.
    pub vehicle: Parameters,
    pub modes: Vec<Mode>,
    pub responses: Vec<SpeedResponse>,
    /// One compact row per speed of the requested range; absent unless a range was asked for.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub speed_sweep: Option<Vec<SweepRow>>,
    pub warnings: Vec<String>,
}

/// Analyse `profile` with `vehicle`: PSD, ISO 8608 class, IRI, modes and the ride response at every
/// speed (and, when `options.speed_sweep` names a range, at every speed of it, as compact rows).
/// The speeds, the grid, the seat and the range are checked when they are made; what depends on
/// the profile (the segment lengths) is checked before any work.
///
/// # Errors
/// An [`InvalidInput`] naming the segment length or profile property out of range.
///
/// ```
/// use ridespec::spectral::{analyze, AnalysisOptions, Model, Profile, Units};
/// let z: Vec<f64> = (0..4000).map(|i| 1e-3 * (0.05 * i as f64).sin()).collect();
/// let profile = Profile::uniform(vec![z], 0.25, 0.0, Units::M).unwrap();
/// let report = analyze(&profile, &Model::default(), &AnalysisOptions::default()).unwrap();
/// assert_eq!(report.modes.len(), 4);
/// assert!(report.iri.m_per_km > 0.0);
/// ```
///
/// # Errors
/// `psd.segment_length_m` or `iri.segment_length_m` that the profile cannot hold (see
/// [`psd::segment_samples`] and [`iri::check_segment_length`]); a profile too short for a PSD.
pub fn analyze(
    profile: &Profile,
    vehicle: &Model,
    options: &AnalysisOptions,
) -> Result<Report, InvalidInput> {
    let dx = profile.spacing_m();
    let samples = profile.samples();
    psd::segment_samples(samples, dx, &options.psd)?;
    let plan = IriPlan::new(profile, &options.iri_options())?;
    let listed = options.speeds.as_ref().map_or(&[][..], Speeds::kmh);
    if let Some(t) = &options.time_domain {
        drive::check(samples, dx, listed, t)?;
    }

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
    if plan.interpolated {
        warnings.push(format!(
            "the IRI is that of the stations' piecewise-linear interpolant, run on a {} m grid{}",
            plan.grid_m,
            if plan.coarsened {
                format!(
                    " (coarser than its rule: at most {} samples per track)",
                    iri::grid::MAX_INTERPOLANT_SAMPLES
                )
            } else {
                String::new()
            }
        ));
    }

    let tracks = profile.tracks();
    let start = profile.start_m();
    // The PSD on one thread, the IRIs on this one: they share nothing but the profile.
    let psd = || tracks_psd(tracks, dx, &options.psd);
    let iri = || iri::profile_iri(profile, &plan);
    let (iri, road_psd) = if options.two_threads {
        std::thread::scope(|scope| {
            let psd = scope.spawn(psd);
            (iri(), psd.join().expect("the PSD thread does not panic"))
        })
    } else {
        (iri(), psd())
    };
    let road_psd = road_psd?;
    let mut iri = summarise_iri(iri, plan.options.segment_length_m, &options.condition);
    iri.set_units(options.iri_units);
    for (name, lr) in std::iter::once(("the profile", &iri.localized_roughness)).chain(
        iri.tracks
            .iter()
            .map(|t| ("a track", &t.localized_roughness)),
    ) {
        if lr.count > lr.areas.len() {
            warnings.push(format!(
                "{name} has {} rough areas: only the first {} are listed (count, total length and percent cover all)",
                lr.count,
                lr.areas.len()
            ));
        }
    }

    let iso = iso8608::classify(&road_psd);
    if iso.is_none() {
        warnings.push(format!(
            "no 1/3-octave band centre lies in [0.011, 2.83] cycles/m within the resolved band [{:.4}, {:.4}] cycles/m: \
             the profile is too short or too coarse for an ISO 8608 class",
            road_psd.resolved_band_cpm[0], road_psd.resolved_band_cpm[1]
        ));
    }
    let system = vehicle.system();
    let modes = models::modal_table(&system)?;
    let model = models::frequency_model(system, &options.frequency.frequencies());
    // A vehicle on axles runs its left wheels on the first track and its right wheels on the
    // second; the half-car, and any vehicle on one track, on the (mean) PSD.
    let two_tracks = (model.system().roll && tracks.len() >= 2)
        .then(|| TwoTracks::new(&tracks[0], &tracks[1], dx, &road_psd));
    if model.system().roll && tracks.len() == 1 {
        warnings.push(
            "one track drives both sides of the vehicle: its roll is not excited (upload two \
             tracks, left then right, for the roll response)"
                .to_string(),
        );
    }
    let road = match &two_tracks {
        Some(t) => Road::TwoTracks(t),
        None => Road::Measured(&road_psd),
    };
    let mut responses = response::responses_on(&model, listed, &road, &options.comfort);
    if let Some(t) = &options.time_domain {
        time_domain(
            &mut responses,
            model.system(),
            profile,
            options,
            t,
            &mut warnings,
        )?;
    }
    let speed_sweep = options
        .speed_sweep
        .as_ref()
        .map(|r| sweep::rows(&model, &road, r.speeds(), &options.comfort));
    if let Some(rows) = &speed_sweep {
        let uncovered: Vec<f64> = rows
            .iter()
            .filter(|r| r.vertical_acceleration_rms_m_s2.is_none())
            .map(|r| r.speed_kmh)
            .collect();
        if let (Some(lo), Some(hi)) = (uncovered.first(), uncovered.last()) {
            warnings.push(format!(
                "at {} of the sweep's {} speeds (the slowest {lo} km/h, the fastest {hi} km/h) the profile's resolved band covers fewer than two grid frequencies: those rows are null",
                uncovered.len(),
                rows.len()
            ));
        }
    }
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
            columns: None,
        },
        psd: road_psd,
        iso8608: iso,
        iri,
        vehicle: vehicle.parameters(),
        modes,
        responses,
        speed_sweep,
        warnings,
    })
}

/// Each listed speed's `time_domain`, and one warning for the speeds whose rate leaves the
/// 100 Hz band limit out.
fn time_domain(
    responses: &mut [SpeedResponse],
    system: &super::vehicle::System,
    profile: &Profile,
    options: &AnalysisOptions,
    t: &TimeDomainOptions,
    warnings: &mut Vec<String>,
) -> Result<(), InvalidInput> {
    let road = TimeRoad {
        tracks: profile.tracks(),
        dx_m: profile.spacing_m(),
        start_m: profile.start_m(),
    };
    let seat = options.comfort.seat();
    // One speed after the other, each on two threads when the report may take two (the
    // simulation and the rest of the run side by side).
    let results: Vec<Result<Option<String>, InvalidInput>> = responses
        .iter_mut()
        .map(|r| {
            let (td, warning) =
                drive::drive(system, road, r.speed_kmh, seat, t, options.two_threads)?;
            r.time_domain = Some(td);
            Ok(warning.map(|_| format!("{} km/h", r.speed_kmh)))
        })
        .collect();
    let mut low = Vec::new();
    for r in results {
        if let Some(speed) = r? {
            low.push(speed);
        }
    }
    if !low.is_empty() {
        warnings.push(format!(
            "the time domain at {} is sampled at 200 Hz or less: the 100 Hz band-limiting \
             low-pass of the weightings cannot be held below the Nyquist frequency and was left \
             out (it is within 3 dB of 1 below the Nyquist frequency)",
            low.join(", ")
        ));
    }
    if profile.tracks().len() >= 2 && !system.roll {
        warnings.push(
            "the time domain drives the half-car on the first track (its spectral figures use \
             the mean of the tracks' PSDs)"
                .to_string(),
        );
    }
    Ok(())
}

/// The PSD of one track, or the mean of the tracks' PSDs (each wheel path is a sample of the same
/// road; the PSD of their mean would halve the power of independent tracks).
fn tracks_psd(tracks: &[Vec<f64>], dx: f64, opts: &PsdOptions) -> Result<RoadPsd, InvalidInput> {
    let mut psd = psd::road_psd(&tracks[0], dx, opts)?;
    if tracks.len() > 1 {
        for z in &tracks[1..] {
            let g = psd::welch(z, dx, psd.segment_samples).gd_m3;
            psd.gd_m3.iter_mut().zip(&g).for_each(|(a, b)| *a += b);
        }
        let scale = 1.0 / tracks.len() as f64;
        psd.gd_m3.iter_mut().for_each(|a| *a *= scale);
        psd.bands = psd::third_octave_bands(&psd.spatial_frequency_cpm, &psd.gd_m3);
    }
    Ok(psd)
}

/// The profile's IRI report from each track's run: with one track, that track's figures; with
/// several, the MRI (mean of the tracks' IRIs and segment IRIs) and the continuous MRI's
/// localized roughness and series.
fn summarise_iri(run: ProfileIri, segment_length_m: f64, scheme: &ConditionScheme) -> IriReport {
    let ProfileIri {
        tracks,
        hri,
        mri_roughness,
        mri_continuous,
    } = run;
    if tracks.len() == 1 {
        let mut segments = tracks[0].segments.clone();
        let conditions = scheme.apply(&mut segments);
        return IriReport {
            m_per_km: tracks[0].m_per_km,
            in_per_mi: None,
            segment_length_m,
            segments,
            conditions,
            localized_roughness: tracks[0].localized_roughness.clone(),
            continuous: tracks[0].continuous.clone(),
            tracks,
            mri_m_per_km: None,
            mri_in_per_mi: None,
            hri,
        };
    }
    let count = tracks.len() as f64;
    let mri = tracks.iter().map(|t| t.m_per_km).sum::<f64>() / count;
    let mut segments: Vec<IriSegment> = (0..tracks[0].segments.len())
        .map(|s| IriSegment {
            m_per_km: tracks.iter().map(|t| t.segments[s].m_per_km).sum::<f64>() / count,
            ..tracks[0].segments[s].clone()
        })
        .collect();
    let conditions = scheme.apply(&mut segments);
    IriReport {
        m_per_km: mri,
        in_per_mi: None,
        segment_length_m,
        segments,
        conditions,
        tracks,
        mri_m_per_km: Some(mri),
        mri_in_per_mi: None,
        hri,
        localized_roughness: mri_roughness.expect("several tracks make a continuous MRI"),
        continuous: mri_continuous,
    }
}
