//! One pass of the Golden Car per track, giving together the IRI, the segment IRIs, the localized
//! roughness and (when asked) the continuous IRI: the car is never run twice over a track.
//!
//! The tracks advance in lockstep, [`BLOCK_STEPS`] steps at a time, so that the mean of their r_i
//! (whose windows are the continuous MRI) is made block by block; memory is a few blocks per
//! track whatever the profile's length.

use super::grid::{interpolant_samples, interpolant_spacing, Source};
use super::windows::{base_steps, check_threshold, Windows, BLOCK_STEPS};
use super::{
    check_segment_length, ContinuousIri, ContinuousOptions, GoldenCar, IriSegment,
    LocalizedRoughness, RoughnessOptions, TrackIri, DEFAULT_SEGMENT_M, MAX_CONTINUOUS_POINTS,
};
use crate::spectral::profile::Stations;
use crate::spectral::{positive, InvalidInput, Profile};
use std::borrow::Cow;

/// What the IRI computes beyond the overall value.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IriOptions {
    /// Segment length for segment IRIs (m).
    pub segment_length_m: f64,
    /// Localized roughness as asked (checked); `None` takes the defaults, fitted to a profile
    /// too short or too coarse for them (the base length then at least one spacing, at most
    /// the profile, and reported as used).
    pub localized_roughness: Option<RoughnessOptions>,
    /// The continuous-IRI series, when asked.
    pub continuous: Option<ContinuousOptions>,
}

impl Default for IriOptions {
    fn default() -> Self {
        Self {
            segment_length_m: DEFAULT_SEGMENT_M,
            localized_roughness: None,
            continuous: None,
        }
    }
}

/// Checked options for one profile: the grid the car runs on and every count in its steps.
#[derive(Debug, Clone, PartialEq)]
pub struct IriPlan {
    pub options: IriOptions,
    car: GoldenCar,
    /// Spacing of the grid the car runs on (m): the profile's, or the interpolant's finer grid
    /// for a profile resampled from irregular stations.
    pub grid_m: f64,
    /// Whether the car runs on the interpolant of the original stations.
    pub interpolated: bool,
    /// Whether [`super::grid::MAX_INTERPOLANT_SAMPLES`] made that grid coarser than its rule.
    pub coarsened: bool,
    samples: usize,
    steps: usize,
    segment_steps: usize,
    roughness_steps: usize,
    /// Window steps and decimation of the series, when asked.
    series: Option<(usize, usize)>,
    start_m: f64,
    length_m: f64,
}

impl IriPlan {
    /// Check `options` against `profile` before any work. Lengths are held to the profile's own
    /// spacing (`profile.spacing_m`); counts are then taken on the grid the car runs on.
    ///
    /// # Errors
    /// An [`InvalidInput`] naming the field: too few samples (`profile.elevations`), a segment
    /// length refused by [`check_segment_length`], a base length (`iri.localized_roughness.
    /// base_length_m`, `iri.continuous.base_length_m`) below one spacing or beyond the profile,
    /// a threshold (`iri.localized_roughness.threshold_m_per_km`) NaN, infinite or negative, a
    /// step (`iri.continuous.step_m`) not positive, below one spacing or giving more than
    /// [`MAX_CONTINUOUS_POINTS`] values.
    pub fn new(profile: &Profile, options: &IriOptions) -> Result<Self, InvalidInput> {
        let dx = profile.spacing_m();
        let (grid_m, samples, interpolated, coarsened) = match profile.stations() {
            Some(st) => {
                let span = st.stations_m[st.stations_m.len() - 1] - st.stations_m[0];
                let (h, coarsened) = interpolant_spacing(st.median_spacing_m, span);
                (h, interpolant_samples(span, h), true, coarsened)
            }
            None => (dx, profile.samples(), false, false),
        };
        let too_few = |samples: usize, k: usize| {
            InvalidInput::new(
                "profile.elevations",
                format!("{samples} samples"),
                format!("the IRI needs more than {k} samples at this spacing"),
            )
        };
        let profile_car = GoldenCar::new(dx);
        let profile_steps = profile_car.steps(profile.samples());
        if profile_steps == 0 {
            return Err(too_few(profile.samples(), profile_car.base_samples));
        }
        check_segment_length(options.segment_length_m, dx, profile_steps)?;
        let car = GoldenCar::new(grid_m);
        let steps = car.steps(samples);
        if steps == 0 {
            return Err(too_few(profile.samples(), profile_car.base_samples));
        }
        let segment_steps = ((options.segment_length_m / grid_m).round() as usize).max(1);
        let rough = &options.localized_roughness.unwrap_or_else(|| {
            let d = RoughnessOptions::default();
            let k = (d.base_length_m / dx)
                .round()
                .clamp(1.0, profile_steps as f64);
            if d.base_length_m >= dx && (d.base_length_m / dx).round() <= profile_steps as f64 {
                d
            } else {
                RoughnessOptions {
                    base_length_m: k * dx,
                    ..d
                }
            }
        });
        let roughness_steps = base_steps(
            "iri.localized_roughness.base_length_m",
            rough.base_length_m,
            dx,
            profile_steps,
            grid_m,
        )?;
        check_threshold(
            "iri.localized_roughness.threshold_m_per_km",
            rough.threshold_m_per_km,
        )?;
        let series = match &options.continuous {
            None => None,
            Some(c) => {
                let k = base_steps(
                    "iri.continuous.base_length_m",
                    c.base_length_m,
                    dx,
                    profile_steps,
                    grid_m,
                )?;
                let field = "iri.continuous.step_m";
                positive(field, c.step_m)?;
                if c.step_m < dx * (1.0 - 1e-9) {
                    return Err(InvalidInput::new(
                        field,
                        c.step_m,
                        format!("must be at least the spacing ({dx} m)"),
                    ));
                }
                let every = ((c.step_m / grid_m).round().min(usize::MAX as f64) as usize).max(1);
                let windows = (steps + 1).saturating_sub(k);
                if windows.div_ceil(every) > MAX_CONTINUOUS_POINTS {
                    return Err(InvalidInput::new(
                        field,
                        c.step_m,
                        format!(
                            "gives more than {MAX_CONTINUOUS_POINTS} values; use a longer step"
                        ),
                    ));
                }
                Some((k, every))
            }
        };
        Ok(Self {
            options: IriOptions {
                localized_roughness: Some(*rough),
                ..*options
            },
            car,
            grid_m,
            interpolated,
            coarsened,
            samples,
            steps,
            segment_steps,
            roughness_steps,
            series,
            start_m: profile.start_m(),
            length_m: profile.length_m(),
        })
    }

    /// The localized-roughness options used (the defaults fitted when none were asked).
    pub fn roughness(&self) -> RoughnessOptions {
        self.options.localized_roughness.unwrap_or_default()
    }

    fn windows(&self) -> (Windows, Option<Windows>) {
        let threshold = Some(self.roughness().threshold_m_per_km);
        match self.series {
            Some((k, every)) if k == self.roughness_steps => {
                (Windows::new(k, threshold, Some(every)), None)
            }
            Some((k, every)) => (
                Windows::new(self.roughness_steps, threshold, None),
                Some(Windows::new(k, None, Some(every))),
            ),
            None => (Windows::new(self.roughness_steps, threshold, None), None),
        }
    }

    /// The localized roughness and the series from the windows of one run.
    fn finish(
        &self,
        mut rough: Windows,
        series: Option<Windows>,
    ) -> (LocalizedRoughness, Option<ContinuousIri>) {
        let (start, h) = (self.start_m, self.grid_m);
        let lr = rough.roughness(&self.roughness(), start, h, self.length_m);
        let continuous = self.options.continuous.map(|c| match series {
            Some(mut s) => s.series(&c, start, h),
            None => rough.series(&c, start, h),
        });
        (lr, continuous)
    }
}

/// The IRI of every track of a profile, of their mean profile (HRI) when there are several, and
/// the localized roughness (and series) of their continuous MRI.
#[derive(Debug, Clone, PartialEq)]
pub struct ProfileIri {
    pub tracks: Vec<TrackIri>,
    /// The IRI of the point-by-point mean profile; `None` for one track.
    pub hri: Option<TrackIri>,
    /// Localized roughness of the continuous MRI (the mean of the tracks' continuous IRIs, as
    /// FHWA's smoothness specifications judge it); `None` for one track.
    pub mri_roughness: Option<LocalizedRoughness>,
    pub mri_continuous: Option<ContinuousIri>,
}

fn source<'a>(stations: Option<&'a Stations>, z: &'a [f64], grid_m: f64) -> Source<'a> {
    match stations {
        Some(st) => Source::interpolant(&st.stations_m, z, grid_m),
        None => Source::Uniform(z),
    }
}

struct Track<'a> {
    src: Source<'a>,
    x: [f64; 4],
    sums: Vec<f64>,
    r: Vec<f64>,
    rough: Windows,
    series: Option<Windows>,
}

/// Run `plan` (made by [`IriPlan::new`] for this `profile`) over every track.
pub fn profile_iri(profile: &Profile, plan: &IriPlan) -> ProfileIri {
    let several = profile.tracks().len() > 1;
    let stations = profile.stations().filter(|_| plan.interpolated);
    let mean: Option<Cow<'_, [f64]>> = several.then(|| match stations {
        Some(st) => st.mean_track(),
        None => profile.mean_track(),
    });
    let h = plan.grid_m;
    let mut sources: Vec<Source<'_>> = match stations {
        Some(st) => st.tracks.iter().map(|z| source(stations, z, h)).collect(),
        None => profile
            .tracks()
            .iter()
            .map(|z| source(None, z, h))
            .collect(),
    };
    let count = sources.len();
    if let Some(m) = &mean {
        sources.push(source(stations, m, h));
    }
    let (mut tracks, mri) = run(plan, sources, count);
    let hri = several.then(|| tracks.pop().expect("the mean profile was run"));
    let (mri_roughness, mri_continuous) = match mri {
        Some((lr, c)) => (Some(lr), c),
        None => (None, None),
    };
    ProfileIri {
        tracks,
        hri,
        mri_roughness,
        mri_continuous,
    }
}

/// Run the car over `sources` in lockstep; the first `count` of them make the continuous MRI
/// when there are several.
#[allow(clippy::type_complexity)]
fn run(
    plan: &IriPlan,
    sources: Vec<Source<'_>>,
    count: usize,
) -> (
    Vec<TrackIri>,
    Option<(LocalizedRoughness, Option<ContinuousIri>)>,
) {
    let (car, steps, per) = (&plan.car, plan.steps, plan.segment_steps);
    let k = car.base_samples;
    let segments = steps.div_ceil(per);
    let i11 = car.init_sample(plan.samples);
    let mut tracks: Vec<Track<'_>> = sources
        .into_iter()
        .map(|mut src| {
            let (z0, z11) = (src.sample(0), src.sample(i11));
            let (rough, series) = plan.windows();
            Track {
                src,
                x: car.initial_state_from(z0, z11, i11),
                sums: vec![0.0; segments],
                r: vec![0.0; BLOCK_STEPS.min(steps)],
                rough,
                series,
            }
        })
        .collect();
    let mut mri = (count > 1).then(|| (plan.windows(), vec![0.0; BLOCK_STEPS.min(steps)]));
    for a in (0..steps).step_by(BLOCK_STEPS) {
        let b = (a + BLOCK_STEPS).min(steps);
        let n = b - a;
        for t in tracks.iter_mut() {
            let Track {
                src,
                x,
                sums,
                r,
                rough,
                series,
            } = t;
            let z = src.block(a, n + k);
            let mut i = a;
            while i < b {
                let seg = i / per;
                let end = ((seg + 1) * per).min(b);
                car.run_into(x, &z[i - a..], &mut r[i - a..end - a], &mut sums[seg]);
                i = end;
            }
            rough.push(&r[..n]);
            if let Some(s) = series {
                s.push(&r[..n]);
            }
        }
        if let Some(((rough, series), mean)) = &mut mri {
            let scale = 1.0 / count as f64;
            mean[..n].copy_from_slice(&tracks[0].r[..n]);
            for t in &tracks[1..count] {
                mean[..n]
                    .iter_mut()
                    .zip(&t.r[..n])
                    .for_each(|(m, v)| *m += v);
            }
            mean[..n].iter_mut().for_each(|m| *m *= scale);
            rough.push(&mean[..n]);
            if let Some(s) = series {
                s.push(&mean[..n]);
            }
        }
    }
    let (start, h) = (plan.start_m, plan.grid_m);
    let out = tracks
        .into_iter()
        .map(|t| {
            let total = t.sums.iter().fold(0.0, |acc, s| acc + s);
            let segments = t
                .sums
                .iter()
                .enumerate()
                .map(|(j, sum)| {
                    let first = j * per;
                    let last = (first + per).min(steps);
                    IriSegment {
                        start_m: start + first as f64 * h,
                        end_m: start + last as f64 * h,
                        m_per_km: 1000.0 * sum / (last - first) as f64,
                        in_per_mi: None,
                        condition: None,
                    }
                })
                .collect();
            let (localized_roughness, continuous) = plan.finish(t.rough, t.series);
            TrackIri {
                m_per_km: 1000.0 * total / steps as f64,
                in_per_mi: None,
                segments,
                localized_roughness,
                continuous,
            }
        })
        .collect();
    let mri = mri.map(|((rough, series), _)| plan.finish(rough, series));
    (out, mri)
}
