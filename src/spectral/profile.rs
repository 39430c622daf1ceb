//! A longitudinal road profile: uniformly spaced elevations in metres, one or more tracks.

use super::{positive, InvalidInput};
use serde::{Deserialize, Serialize};
use std::borrow::Cow;
use utoipa::ToSchema;

/// Most samples a resampling may make, all tracks together, whatever the caller's own limit per
/// track (a library caller may pass `usize::MAX`).
pub const MAX_RESAMPLED_SAMPLES: usize = 20_000_000;
/// Relative tolerance within which station spacings count as uniform.
pub const UNIFORM_TOLERANCE: f64 = 1e-6;
/// Smallest sample spacing (m): 0.1 mm. Finer, the Nyquist frequency and the PSD's bins leave the
/// range in which every intermediate stays finite (1e-320 m makes them infinite).
pub const MIN_SPACING_M: f64 = 1e-4;
/// Largest sample spacing (m).
pub const MAX_SPACING_M: f64 = 100.0;
/// Largest magnitude of a station or a start (m), or of an elevation (in its upload's units).
pub const MAX_ABS_COORDINATE: f64 = 1e9;

use super::profile_error::metres;
pub use super::profile_error::{ProfileError, TooManySamples};

/// Units of the elevations as uploaded.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize, ToSchema)]
#[serde(rename_all = "lowercase")]
pub enum Units {
    #[default]
    M,
    Mm,
    /// Inches (0.0254 m exactly), as US profilers write elevations.
    In,
}

impl Units {
    /// Metres per unit.
    pub fn to_metres(self) -> f64 {
        match self {
            Units::M => 1.0,
            Units::Mm => 1e-3,
            Units::In => super::units::METRES_PER_INCH,
        }
    }

    pub fn parse(field: &str, s: &str) -> Result<Self, InvalidInput> {
        match s.trim().to_ascii_lowercase().as_str() {
            "m" => Ok(Units::M),
            "mm" => Ok(Units::Mm),
            "in" => Ok(Units::In),
            _ => Err(InvalidInput::new(
                field,
                s,
                "must be \"m\", \"mm\" or \"in\"",
            )),
        }
    }
}

/// Uniformly spaced elevations (m) on one or more tracks (wheel paths) of equal length.
#[derive(Debug, Clone, PartialEq)]
pub struct Profile {
    tracks: Vec<Vec<f64>>,
    spacing_m: f64,
    start_m: f64,
    resampled: bool,
    /// The stations and elevations a resampled profile was made from (the IRI is that of their
    /// piecewise-linear interpolant, SPEC §1.11).
    stations: Option<Stations>,
}

/// The original stations of a resampled profile and each track's elevations (m) at them.
///
/// Memory: as much as the upload's own samples (one `f64` per station and per elevation), which
/// the caller bounds as it reads them; kept beside the resampled tracks, never multiplied.
#[derive(Debug, Clone, PartialEq)]
pub struct Stations {
    /// Strictly increasing (m).
    pub stations_m: Vec<f64>,
    /// One per track, each as long as `stations_m` (m).
    pub tracks: Vec<Vec<f64>>,
    /// The median spacing of the stations (m).
    pub median_spacing_m: f64,
}

impl Stations {
    /// The point-by-point mean of the tracks at the stations (the track itself for one).
    pub fn mean_track(&self) -> Cow<'_, [f64]> {
        mean_of(&self.tracks)
    }
}

impl Profile {
    /// A profile from uniformly spaced tracks, converting `units` to metres in place.
    ///
    /// # Errors
    /// Tracks of different lengths, fewer than 2 samples, an elevation not finite or beyond
    /// ±[`MAX_ABS_COORDINATE`] (in `units`), a spacing outside [[`MIN_SPACING_M`],
    /// [`MAX_SPACING_M`]], a start or an end beyond ±[`MAX_ABS_COORDINATE`] m.
    pub fn uniform(
        tracks: Vec<Vec<f64>>,
        spacing_m: f64,
        start_m: f64,
        units: Units,
    ) -> Result<Self, InvalidInput> {
        check_spacing(spacing_m, "the spacing")?;
        Self::build(tracks, spacing_m, start_m, units, false)
    }

    /// Every check of a profile but the spacing's (its message depends on where it came from).
    fn build(
        tracks: Vec<Vec<f64>>,
        spacing_m: f64,
        start_m: f64,
        units: Units,
        resampled: bool,
    ) -> Result<Self, InvalidInput> {
        check_coordinate("profile.start_m", start_m)?;
        check_tracks(&tracks)?;
        Self::build_checked(tracks, spacing_m, start_m, units, resampled)
    }

    /// [`Self::build`] of tracks [`check_tracks`] has passed (the start is checked again: one
    /// comparison).
    fn build_checked(
        mut tracks: Vec<Vec<f64>>,
        spacing_m: f64,
        start_m: f64,
        units: Units,
        resampled: bool,
    ) -> Result<Self, InvalidInput> {
        check_coordinate("profile.start_m", start_m)?;
        let end = start_m + (tracks[0].len() - 1) as f64 * spacing_m;
        if !is_coordinate(end) {
            return Err(InvalidInput::new(
                "profile",
                format!("ends at {end} m"),
                format!("every station must be within ±{MAX_ABS_COORDINATE:e} m"),
            ));
        }
        let factor = units.to_metres();
        if factor != 1.0 {
            tracks.iter_mut().flatten().for_each(|z| *z *= factor);
        }
        Ok(Self {
            tracks,
            spacing_m,
            start_m,
            resampled,
            stations: None,
        })
    }

    /// A profile from elevations at given stations (m).
    ///
    /// Stations must increase strictly. Uniform stations (every spacing within
    /// [`UNIFORM_TOLERANCE`] of the mean) are taken as they are; otherwise each track is linearly
    /// resampled at `spacing_m`, or at the median station spacing when none is given.
    ///
    /// `max_samples` is the caller's limit on the samples per track a resampling may make: more
    /// is refused as [`ProfileError::TooManySamples`] before anything is allocated, and so is
    /// more than [`MAX_RESAMPLED_SAMPLES`] in all tracks together, whatever the limit (as an
    /// [`InvalidInput`]). Stations taken as they are make no new samples; the caller bounds
    /// those as it reads them.
    ///
    /// # Errors
    /// As [`Profile::uniform`], and stations that are not one per elevation, not finite, beyond
    /// ±[`MAX_ABS_COORDINATE`] or not strictly increasing; a resampling as above.
    pub fn from_stations(
        stations: &[f64],
        tracks: Vec<Vec<f64>>,
        spacing_m: Option<f64>,
        units: Units,
        max_samples: usize,
    ) -> Result<Self, ProfileError> {
        check_tracks(&tracks)?;
        if stations.len() != tracks[0].len() {
            return Err(InvalidInput::new(
                "profile.stations_m",
                format!("{} stations", stations.len()),
                format!(
                    "must have one station per elevation ({} elevations)",
                    tracks[0].len()
                ),
            )
            .into());
        }
        // At least 2 stations: as many as the elevations, which check_tracks holds to 2 or more.
        let n = stations.len();
        let start = stations[0];
        let span = stations[n - 1] - start;
        let mean = span / (n - 1) as f64;
        // One branch-free pass (the compiler vectorises it) for what the stations must be and
        // whether their spacing is uniform; the loop naming the refusal runs only when one is due.
        let (valid, uniform) = station_pass(stations, mean);
        if !valid {
            refuse_stations(stations)?;
        }
        if let Some(dx) = spacing_m {
            positive("profile.spacing_m", dx)?;
        }
        let requested_differs =
            spacing_m.is_some_and(|dx| (dx - mean).abs() > UNIFORM_TOLERANCE * mean);
        if uniform && !requested_differs {
            check_spacing(mean, "the stations' spacing")?;
            return Ok(Self::build_checked(tracks, mean, start, units, false)?);
        }
        let median = median_spacing(stations);
        let dx = spacing_m.unwrap_or(median);
        // Counted as a float and refused before any allocation: a tiny (median) spacing must not
        // ask for more samples than memory holds, nor overflow the count.
        let steps = (span / dx + 1e-9).floor();
        if steps.is_nan() || steps < 1.0 {
            return Err(InvalidInput::new(
                "profile.spacing_m",
                dx,
                format!("is longer than the profile ({span} m)"),
            )
            .into());
        }
        if steps + 1.0 > max_samples as f64 {
            return Err(TooManySamples {
                field: "profile.spacing_m".into(),
                spacing_m: dx,
                median: spacing_m.is_none(),
                span_m: span,
                samples: steps + 1.0,
                limit: max_samples,
            }
            .into());
        }
        if (steps + 1.0) * tracks.len() as f64 > MAX_RESAMPLED_SAMPLES as f64 {
            return Err(InvalidInput::new(
                "profile.spacing_m",
                dx,
                format!(
                    "resampling {} m at this spacing makes {:.3e} samples in all tracks, at most {MAX_RESAMPLED_SAMPLES}",
                    metres(span),
                    (steps + 1.0) * tracks.len() as f64
                ),
            )
            .into());
        }
        let samples = steps as usize + 1;
        let resampled: Vec<Vec<f64>> = tracks
            .iter()
            .map(|z| resample_linear(stations, z, start, dx, samples))
            .collect();
        check_spacing(dx, "the spacing (as given, or the stations' median)")?;
        let mut p = Self::build(resampled, dx, start, units, true)?;
        let mut tracks = tracks;
        let factor = units.to_metres();
        if factor != 1.0 {
            tracks.iter_mut().flatten().for_each(|z| *z *= factor);
        }
        p.stations = Some(Stations {
            stations_m: stations.to_vec(),
            tracks,
            median_spacing_m: median,
        });
        Ok(p)
    }

    pub fn spacing_m(&self) -> f64 {
        self.spacing_m
    }
    pub fn start_m(&self) -> f64 {
        self.start_m
    }
    /// Samples per track.
    pub fn samples(&self) -> usize {
        self.tracks[0].len()
    }
    /// Distance from the first to the last sample (m).
    pub fn length_m(&self) -> f64 {
        (self.samples() - 1) as f64 * self.spacing_m
    }
    pub fn tracks(&self) -> &[Vec<f64>] {
        &self.tracks
    }
    /// Whether the elevations were resampled from irregular stations.
    pub fn resampled(&self) -> bool {
        self.resampled
    }
    /// The stations a resampled profile was made from (`None` for a uniform one).
    pub fn stations(&self) -> Option<&Stations> {
        self.stations.as_ref()
    }

    /// The point-by-point mean of the tracks (the track itself when there is one): the profile a
    /// pitch-plane model drives on, and the one the HRI is computed from.
    pub fn mean_track(&self) -> Cow<'_, [f64]> {
        mean_of(&self.tracks)
    }
}

fn mean_of(tracks: &[Vec<f64>]) -> Cow<'_, [f64]> {
    if tracks.len() == 1 {
        return Cow::Borrowed(&tracks[0]);
    }
    let scale = 1.0 / tracks.len() as f64;
    let mut mean = tracks[0].clone();
    for t in &tracks[1..] {
        mean.iter_mut().zip(t).for_each(|(m, z)| *m += z);
    }
    mean.iter_mut().for_each(|m| *m *= scale);
    Cow::Owned(mean)
}

fn check_tracks(tracks: &[Vec<f64>]) -> Result<(), InvalidInput> {
    let Some(first) = tracks.first() else {
        return Err(InvalidInput::new(
            "profile.elevations",
            "no tracks",
            "needs at least one track",
        ));
    };
    if first.len() < 2 {
        return Err(InvalidInput::new(
            "profile.elevations",
            format!("{} samples", first.len()),
            "needs at least 2 samples",
        ));
    }
    for (t, z) in tracks.iter().enumerate() {
        // Named only for a refusal.
        let name = || {
            if tracks.len() == 1 {
                "profile.elevations".to_string()
            } else {
                format!("profile.tracks[{t}]")
            }
        };
        if z.len() != first.len() {
            return Err(InvalidInput::new(
                name(),
                format!("{} samples", z.len()),
                format!(
                    "every track needs the same number of samples ({})",
                    first.len()
                ),
            ));
        }
        if !all_coordinates(z) {
            if let Some(i) = z.iter().position(|&v| !is_coordinate(v)) {
                check_coordinate(&format!("{}[{i}]", name()), z[i])?;
            }
        }
    }
    Ok(())
}

/// Whether every value [`is_coordinate`], without a branch a value: `v.abs() <= 1e9` is false
/// for NaN and for the infinities, so it is `is_coordinate` itself, and the fold over blocks
/// vectorises where `position` stops at each value.
fn all_coordinates(z: &[f64]) -> bool {
    z.chunks(64).all(|block| {
        block
            .iter()
            .fold(true, |ok, &v| ok & (v.abs() <= MAX_ABS_COORDINATE))
    })
}

/// For `n >= 2` stations: whether every one is a coordinate and each is past the one before it
/// (`valid`), and whether every spacing is within [`UNIFORM_TOLERANCE`] of `mean` (`uniform`,
/// meaningful only when valid). One pass, branch-free, as [`all_coordinates`].
fn station_pass(stations: &[f64], mean: f64) -> (bool, bool) {
    let tolerance = UNIFORM_TOLERANCE * mean;
    let mut valid = stations[0].abs() <= MAX_ABS_COORDINATE;
    let mut uniform = true;
    for (&a, &b) in stations.iter().zip(&stations[1..]) {
        valid &= (b.abs() <= MAX_ABS_COORDINATE) & (b > a);
        uniform &= ((b - a) - mean).abs() <= tolerance;
    }
    (valid, uniform)
}

/// The refusal of the first station that is not a coordinate or not past the one before it
/// (`Ok` when there is none, which [`station_pass`] has then told).
fn refuse_stations(stations: &[f64]) -> Result<(), InvalidInput> {
    for (i, &s) in stations.iter().enumerate() {
        // The field is named only for a refusal: formatted for every station, it was 2 M
        // strings made and dropped, nearly half of `ridespec analyze` on 2 M samples.
        if !is_coordinate(s) {
            check_coordinate(&format!("profile.stations_m[{i}]"), s)?;
        }
        if i > 0 && s <= stations[i - 1] {
            return Err(InvalidInput::new(
                format!("profile.stations_m[{i}]"),
                s,
                format!(
                    "stations must increase strictly (previous {})",
                    stations[i - 1]
                ),
            ));
        }
    }
    Ok(())
}

/// Finite and of magnitude at most [`MAX_ABS_COORDINATE`].
fn is_coordinate(v: f64) -> bool {
    v.is_finite() && v.abs() <= MAX_ABS_COORDINATE
}

fn check_coordinate(field: &str, v: f64) -> Result<(), InvalidInput> {
    if !v.is_finite() {
        Err(InvalidInput::new(field, v, "must be a finite number"))
    } else if v.abs() > MAX_ABS_COORDINATE {
        Err(InvalidInput::new(
            field,
            v,
            format!(
                "must be from {:e} to {MAX_ABS_COORDINATE:e}",
                -MAX_ABS_COORDINATE
            ),
        ))
    } else {
        Ok(())
    }
}

/// `profile.spacing_m` positive and within [[`MIN_SPACING_M`], [`MAX_SPACING_M`]]; `what` says
/// where it came from.
fn check_spacing(dx: f64, what: &str) -> Result<(), InvalidInput> {
    positive("profile.spacing_m", dx)?;
    if !(MIN_SPACING_M..=MAX_SPACING_M).contains(&dx) {
        return Err(InvalidInput::new(
            "profile.spacing_m",
            dx,
            format!("{what} must be from {MIN_SPACING_M:e} to {MAX_SPACING_M} m"),
        ));
    }
    Ok(())
}

fn median_spacing(stations: &[f64]) -> f64 {
    let mut d: Vec<f64> = stations.windows(2).map(|w| w[1] - w[0]).collect();
    let mid = d.len() / 2;
    let (_, m, _) = d.select_nth_unstable_by(mid, f64::total_cmp);
    let upper = *m;
    if d.len() % 2 == 1 {
        upper
    } else {
        let lower = d[..mid].iter().copied().fold(f64::NEG_INFINITY, f64::max);
        0.5 * (lower + upper)
    }
}

/// Linear interpolation of (stations, z) at start + i dx, i < samples (stations increase strictly).
fn resample_linear(stations: &[f64], z: &[f64], start: f64, dx: f64, samples: usize) -> Vec<f64> {
    let mut out = Vec::with_capacity(samples);
    let mut j = 0;
    let last = stations.len() - 1;
    for i in 0..samples {
        let x = (start + i as f64 * dx).min(stations[last]);
        while j + 1 < last && stations[j + 1] < x {
            j += 1;
        }
        let (x0, x1) = (stations[j], stations[j + 1]);
        let t = ((x - x0) / (x1 - x0)).clamp(0.0, 1.0);
        out.push(z[j] + t * (z[j + 1] - z[j]));
    }
    out
}

#[cfg(test)]
#[path = "profile_tests.rs"]
mod tests;
