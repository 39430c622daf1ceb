//! A longitudinal road profile: uniformly spaced elevations in metres, one or more tracks.

use super::{positive, InvalidInput};
use serde::{Deserialize, Serialize};
use std::borrow::Cow;
use utoipa::ToSchema;

/// Most samples a resampling may make, all tracks together; the service's own limit applies after.
pub const MAX_RESAMPLED_SAMPLES: usize = 20_000_000;
/// Relative tolerance within which station spacings count as uniform.
pub const UNIFORM_TOLERANCE: f64 = 1e-6;

/// Units of the elevations as uploaded.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize, ToSchema)]
#[serde(rename_all = "lowercase")]
pub enum Units {
    #[default]
    M,
    Mm,
}

impl Units {
    /// Metres per unit.
    pub fn to_metres(self) -> f64 {
        match self {
            Units::M => 1.0,
            Units::Mm => 1e-3,
        }
    }

    pub fn parse(field: &str, s: &str) -> Result<Self, InvalidInput> {
        match s.trim().to_ascii_lowercase().as_str() {
            "m" => Ok(Units::M),
            "mm" => Ok(Units::Mm),
            _ => Err(InvalidInput::new(field, s, "must be \"m\" or \"mm\"")),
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
}

impl Profile {
    /// A profile from uniformly spaced tracks, converting `units` to metres in place.
    ///
    /// Every track must have the same length (at least 2 samples) and only finite values.
    pub fn uniform(
        mut tracks: Vec<Vec<f64>>,
        spacing_m: f64,
        start_m: f64,
        units: Units,
    ) -> Result<Self, InvalidInput> {
        positive("profile.spacing_m", spacing_m)?;
        if !start_m.is_finite() {
            return Err(InvalidInput::new(
                "profile.start_m",
                start_m,
                "must be a finite number",
            ));
        }
        check_tracks(&tracks)?;
        let factor = units.to_metres();
        if factor != 1.0 {
            tracks.iter_mut().flatten().for_each(|z| *z *= factor);
        }
        Ok(Self {
            tracks,
            spacing_m,
            start_m,
            resampled: false,
        })
    }

    /// A profile from elevations at given stations (m).
    ///
    /// Stations must increase strictly. Uniform stations (every spacing within
    /// [`UNIFORM_TOLERANCE`] of the mean) are taken as they are; otherwise each track is linearly
    /// resampled at `spacing_m`, or at the median station spacing when none is given.
    pub fn from_stations(
        stations: &[f64],
        tracks: Vec<Vec<f64>>,
        spacing_m: Option<f64>,
        units: Units,
    ) -> Result<Self, InvalidInput> {
        check_tracks(&tracks)?;
        if stations.len() != tracks[0].len() {
            return Err(InvalidInput::new(
                "profile.stations_m",
                format!("{} stations", stations.len()),
                format!(
                    "must have one station per elevation ({} elevations)",
                    tracks[0].len()
                ),
            ));
        }
        for (i, &s) in stations.iter().enumerate() {
            if !s.is_finite() {
                return Err(InvalidInput::new(
                    format!("profile.stations_m[{i}]"),
                    s,
                    "must be a finite number",
                ));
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
        if let Some(dx) = spacing_m {
            positive("profile.spacing_m", dx)?;
        }
        let n = stations.len();
        let start = stations[0];
        let span = stations[n - 1] - start;
        let mean = span / (n - 1) as f64;
        let uniform = stations
            .windows(2)
            .all(|w| ((w[1] - w[0]) - mean).abs() <= UNIFORM_TOLERANCE * mean);
        let requested_differs =
            spacing_m.is_some_and(|dx| (dx - mean).abs() > UNIFORM_TOLERANCE * mean);
        if uniform && !requested_differs {
            return Self::uniform(tracks, mean, start, units);
        }
        let dx = match spacing_m {
            Some(dx) => dx,
            None => median_spacing(stations),
        };
        // Counted as a float and refused before any allocation: a tiny (median) spacing must not
        // ask for more samples than memory holds, nor overflow the count.
        let steps = (span / dx + 1e-9).floor();
        if steps.is_nan() || steps < 1.0 {
            return Err(InvalidInput::new(
                "profile.spacing_m",
                dx,
                format!("is longer than the profile ({span} m)"),
            ));
        }
        if (steps + 1.0) * tracks.len() as f64 > MAX_RESAMPLED_SAMPLES as f64 {
            return Err(InvalidInput::new(
                "profile.spacing_m",
                dx,
                format!(
                    "resampling {span} m at this spacing makes {:.3e} samples in all tracks, at most {MAX_RESAMPLED_SAMPLES}",
                    (steps + 1.0) * tracks.len() as f64
                ),
            ));
        }
        let samples = steps as usize + 1;
        let resampled: Vec<Vec<f64>> = tracks
            .iter()
            .map(|z| resample_linear(stations, z, start, dx, samples))
            .collect();
        let mut p = Self::uniform(resampled, dx, start, units)?;
        p.resampled = true;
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

    /// The point-by-point mean of the tracks (the track itself when there is one): the profile a
    /// pitch-plane model drives on, and the one the HRI is computed from.
    pub fn mean_track(&self) -> Cow<'_, [f64]> {
        if self.tracks.len() == 1 {
            return Cow::Borrowed(&self.tracks[0]);
        }
        let scale = 1.0 / self.tracks.len() as f64;
        let mut mean = self.tracks[0].clone();
        for t in &self.tracks[1..] {
            mean.iter_mut().zip(t).for_each(|(m, z)| *m += z);
        }
        mean.iter_mut().for_each(|m| *m *= scale);
        Cow::Owned(mean)
    }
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
        let name = if tracks.len() == 1 {
            "profile.elevations".to_string()
        } else {
            format!("profile.tracks[{t}]")
        };
        if z.len() != first.len() {
            return Err(InvalidInput::new(
                name,
                format!("{} samples", z.len()),
                format!(
                    "every track needs the same number of samples ({})",
                    first.len()
                ),
            ));
        }
        if let Some(i) = z.iter().position(|v| !v.is_finite()) {
            return Err(InvalidInput::new(
                format!("{name}[{i}]"),
                z[i],
                "must be a finite number",
            ));
        }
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
mod tests {
    use super::*;

    #[test]
    fn irregular_stations_are_interpolated_linearly() {
        // z = 2 x + 1 is reproduced exactly by linear interpolation at any station.
        let s = [0.0, 0.1, 0.35, 0.4, 0.9, 1.0];
        let z: Vec<f64> = s.iter().map(|x| 2.0 * x + 1.0).collect();
        let p = Profile::from_stations(&s, vec![z], Some(0.25), Units::M).unwrap();
        assert!(p.resampled());
        assert_eq!(p.samples(), 5);
        for (i, v) in p.tracks()[0].iter().enumerate() {
            assert!((v - (2.0 * 0.25 * i as f64 + 1.0)).abs() < 1e-12);
        }
    }

    #[test]
    fn median_of_even_and_odd_counts() {
        assert_eq!(median_spacing(&[0.0, 1.0, 3.0, 6.0]), 2.0);
        assert_eq!(median_spacing(&[0.0, 1.0, 3.0, 6.0, 10.0]), 2.5);
    }

    #[test]
    fn rejections_name_the_field() {
        let e = Profile::uniform(vec![vec![0.0, f64::NAN]], 0.25, 0.0, Units::M).unwrap_err();
        assert_eq!(e.field, "profile.elevations[1]");
        let e = Profile::uniform(vec![vec![0.0, 1.0]], -0.25, 0.0, Units::M).unwrap_err();
        assert_eq!(e.field, "profile.spacing_m");
        let e = Profile::from_stations(&[0.0, 1.0, 1.0], vec![vec![0.0; 3]], None, Units::M)
            .unwrap_err();
        assert_eq!(e.field, "profile.stations_m[2]");
    }
}
