//! The vehicle driven along the measured profile at one speed (SPEC §1.15): what
//! `responses[].time_domain` of an analysis answers.
//!
//! * The run: at speed V the step is dt = dx / V, one step per sample of the profile, while the
//!   front axle travels it, T = (N - 1) dx / V. When V / dx is below [`MIN_SAMPLE_RATE_HZ`]
//!   (a coarse profile driven slowly), each step is split into the least number of equal
//!   substeps that brings the rate to it: the input is linear between samples, so the substeps
//!   see the same input and the run stays exact; the rate is then high enough for Wk (above
//!   25 Hz) with the bilinear weighting within 0.07 dB.
//! * Each wheel runs on its track (the half-car and a vehicle on one track on the first; on two
//!   tracks left wheels on the first, right wheels on the second), delayed by its distance
//!   behind the front axle, with the level lead-in and the start at rest of
//!   [`simulate`](super::simulate).
//! * The seat's vertical acceleration z_b'' + x_s theta'' + y_s phi'' weighted by Wk, the pitch
//!   and roll accelerations by We, each with the ISO 2631-1 figures of [`metrics`](super::metrics)
//!   and its [`PEAKS`] largest peaks; each wheel's total tyre force (the static load plus the
//!   dynamic force) with its least and greatest value and the intervals where it is <= 0.
//! * Nothing is held whole: the simulation hands on blocks of samples to the filters, the
//!   figures, the peaks and the intervals, and only the series asked for (one point every
//!   `step_m`) is kept, so memory does not grow with the profile.
//!
//! The model is linear: a tyre force <= 0 is where the wheel would leave the road, and the run
//! goes on as if it stayed in contact (the figures after a loss of contact are the linear
//! model's, not a wheel's in flight).

use super::metrics::{Accumulator, Figures};
use super::peaks::Peaks;
use super::simulate::{elevation, LinearModel, Output};
use super::weighting::{Filter, WeightingName};
use crate::spectral::ride::Seat;
use crate::spectral::vehicle::{System, Track};
use crate::spectral::InvalidInput;
use serde::Serialize;
use std::collections::BTreeMap;
use utoipa::ToSchema;

/// The least sample rate of a run (Hz): slower steps are split into substeps.
pub const MIN_SAMPLE_RATE_HZ: f64 = 50.0;
/// How many of the largest peaks of each weighted acceleration are listed.
pub const PEAKS: usize = 5;
/// A peak is the largest |a_w| within this time either side (s).
pub const PEAK_HALF_WINDOW_S: f64 = 0.5;
/// At most this many intervals of lost contact are listed per wheel (all are counted).
pub const MAX_CONTACT_INTERVALS: usize = 100;
/// At most this many points of a series per speed.
pub const MAX_SERIES_POINTS: usize = 100_000;
/// At most this many simulated samples per analysis, over every speed (a bound on the CPU of one
/// request: about a second).
pub const MAX_TIME_SAMPLES: usize = 32 * 1024 * 1024;

/// What the time domain of an analysis computes beyond its figures.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct TimeDomainOptions {
    /// The series, one point every `step_m` of the front axle's travel (rounded to a whole
    /// number of simulated samples, at least one); no series when `None`.
    step_m: Option<f64>,
}

impl TimeDomainOptions {
    /// # Errors
    /// `time_domain.step_m` when it is not finite and above zero, or above 1e6 m.
    pub fn new(step_m: Option<f64>) -> Result<Self, InvalidInput> {
        if let Some(s) = step_m {
            if !(s.is_finite() && s > 0.0 && s <= 1e6) {
                return Err(InvalidInput::new(
                    "time_domain.step_m",
                    s,
                    "must be a finite number above zero, at most 1e6 m",
                ));
            }
        }
        Ok(Self { step_m })
    }

    /// The series step (m), when a series is asked for.
    pub fn step_m(&self) -> Option<f64> {
        self.step_m
    }
}

/// The substeps per profile sample at `speed_mps` on a profile sampled every `dx_m`, and the
/// simulated samples of a profile of `samples`.
pub fn run_size(samples: usize, dx_m: f64, speed_mps: f64) -> (usize, usize) {
    let rate = speed_mps / dx_m;
    let substeps = if rate >= MIN_SAMPLE_RATE_HZ {
        1
    } else {
        (MIN_SAMPLE_RATE_HZ / rate).ceil() as usize
    };
    (substeps, samples.saturating_sub(1) * substeps + 1)
}

/// Check the time domain's work and its series before any of it is done.
///
/// # Errors
/// `time_domain` when the runs at `speeds_kmh` would simulate more than [`MAX_TIME_SAMPLES`];
/// `time_domain.step_m` when a series would have more than [`MAX_SERIES_POINTS`] points.
pub fn check(
    samples: usize,
    dx_m: f64,
    speeds_kmh: &[f64],
    options: &TimeDomainOptions,
) -> Result<(), InvalidInput> {
    let total: usize = speeds_kmh
        .iter()
        .map(|&v| run_size(samples, dx_m, v / 3.6).1)
        .fold(0usize, usize::saturating_add);
    if total > MAX_TIME_SAMPLES {
        return Err(InvalidInput::new(
            "time_domain",
            format!("{total} samples"),
            format!(
                "would simulate more than {MAX_TIME_SAMPLES} samples over the listed speeds \
                 (each run has one sample per profile sample, more below {MIN_SAMPLE_RATE_HZ} \
                 samples per second): list fewer or faster speeds, or send a shorter profile"
            ),
        ));
    }
    if let Some(step) = options.step_m {
        let length = samples.saturating_sub(1) as f64 * dx_m;
        let points = (length / step.max(dx_m)).floor() + 1.0;
        if points > MAX_SERIES_POINTS as f64 {
            return Err(InvalidInput::new(
                "time_domain.step_m",
                step,
                format!(
                    "makes {points} points of a {length} m profile: at most {MAX_SERIES_POINTS} \
                     (a step of at least {} m)",
                    length / (MAX_SERIES_POINTS - 1) as f64
                ),
            ));
        }
    }
    Ok(())
}

/// The time-domain figures of the vehicle at one speed.
#[derive(Debug, Clone, PartialEq, Serialize, ToSchema)]
pub struct TimeDomain {
    /// T = (N - 1) dx / V, the front axle's travel over the profile (s).
    pub duration_s: f64,
    /// The simulation's sample rate (Hz): V / dx, times `substeps`.
    pub sample_rate_hz: f64,
    /// Simulated samples per profile sample: 1, or more below 50 samples per second.
    pub substeps: usize,
    /// The seat's vertical acceleration z_b'' + x_s theta'' + y_s phi'' weighted by Wk (ISO
    /// 2631-1 6.4, 6.3).
    pub seat: SeatFigures,
    /// The body's pitch acceleration weighted by We.
    pub pitch: RotationFigures,
    /// The body's roll acceleration weighted by We; vehicles on axles only.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub roll: Option<RotationFigures>,
    /// Per wheel (`front`, `rear`; `axle_1_left`, ...): the total tyre force and where it is <= 0.
    pub wheels: BTreeMap<String, WheelTime>,
    /// One point every `time_domain.step_m` of travel, when asked.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub series: Option<TimeSeries>,
}

/// One of the largest peaks of the seat's weighted acceleration: a sample whose |a_w| is the
/// largest within 0.5 s either side (the first, on ties).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, ToSchema)]
pub struct Peak {
    /// The front axle's station at the peak (m).
    pub station_m: f64,
    /// From the start of the run (s).
    pub time_s: f64,
    /// a_w at the peak, with its sign (m/s^2).
    pub weighted_m_s2: f64,
}

/// One of the largest peaks of a weighted rotational acceleration (as [`Peak`]).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, ToSchema)]
pub struct RotationPeak {
    /// The front axle's station at the peak (m).
    pub station_m: f64,
    /// From the start of the run (s).
    pub time_s: f64,
    /// a_w at the peak, with its sign (rad/s^2).
    pub weighted_rad_s2: f64,
}

/// ISO 2631-1 figures of the seat's Wk-weighted vertical acceleration (m/s^2).
#[derive(Debug, Clone, PartialEq, Serialize, ToSchema)]
pub struct SeatFigures {
    /// a_w, the RMS (m/s^2).
    pub weighted_rms_m_s2: f64,
    /// The largest linear running RMS, tau = 1 s (ISO 2631-1 6.3.2 eq. 2; m/s^2).
    pub mtvv_m_s2: f64,
    /// The largest exponential running RMS, tau = 1 s (eq. 3; m/s^2).
    pub mtvv_exponential_m_s2: f64,
    /// (int a_w^4 dt)^(1/4) (6.3.2 eq. 4; m/s^1.75).
    pub vdv_m_s1_75: f64,
    /// max |a_w| / a_w (6.2.2); null when a_w is zero.
    pub crest_factor: Option<f64>,
    /// MTVV / a_w (6.3.3); null when a_w is zero.
    pub mtvv_ratio: Option<f64>,
    /// VDV / (a_w T^(1/4)) (6.3.3); null when a_w is zero.
    pub vdv_ratio: Option<f64>,
    /// Crest factor <= 9, MTVV / a_w <= 1.5 and VDV / (a_w T^(1/4)) <= 1.75.
    pub basic_method_sufficient: bool,
    /// The 5 largest peaks, largest first.
    pub peaks: Vec<Peak>,
}

/// ISO 2631-1 figures of a We-weighted rotational acceleration (rad/s^2).
#[derive(Debug, Clone, PartialEq, Serialize, ToSchema)]
pub struct RotationFigures {
    /// a_w, the RMS (rad/s^2).
    pub weighted_rms_rad_s2: f64,
    /// The largest linear running RMS, tau = 1 s (rad/s^2).
    pub mtvv_rad_s2: f64,
    /// The largest exponential running RMS, tau = 1 s (rad/s^2).
    pub mtvv_exponential_rad_s2: f64,
    /// (int a_w^4 dt)^(1/4) (rad/s^1.75).
    pub vdv_rad_s1_75: f64,
    pub crest_factor: Option<f64>,
    pub mtvv_ratio: Option<f64>,
    pub vdv_ratio: Option<f64>,
    pub basic_method_sufficient: bool,
    /// The 5 largest peaks, largest first.
    pub peaks: Vec<RotationPeak>,
}

/// One wheel's total tyre force (static load plus dynamic force, compressive positive).
#[derive(Debug, Clone, PartialEq, Serialize, ToSchema)]
pub struct WheelTime {
    /// The static load (N).
    pub static_load_n: f64,
    /// The least total force (N).
    pub min_force_n: f64,
    /// The greatest total force (N).
    pub max_force_n: f64,
    /// Where the force is <= 0 (the wheel leaves the road): the wheel's own stations (m) of the
    /// first and the last sample of each run of such samples, the first 100 in order.
    pub contact_lost: Vec<ContactLost>,
    /// How many such intervals there are, all listed or not.
    pub contact_lost_count: usize,
    /// Their total length, each its end minus its start plus one sample spacing of the run (m).
    pub contact_lost_length_m: f64,
}

/// An interval of the wheel's stations where its tyre force is <= 0.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, ToSchema)]
pub struct ContactLost {
    pub start_m: f64,
    pub end_m: f64,
}

/// Series every `step_m` of the front axle's travel.
#[derive(Debug, Clone, PartialEq, Serialize, ToSchema)]
pub struct TimeSeries {
    /// The step between points (m), a whole number of simulated samples.
    pub step_m: f64,
    /// The front axle's station (m).
    pub station_m: Vec<f64>,
    pub time_s: Vec<f64>,
    /// The seat's Wk-weighted vertical acceleration (m/s^2).
    pub seat_weighted_m_s2: Vec<f64>,
    /// The We-weighted pitch acceleration (rad/s^2).
    pub pitch_weighted_rad_s2: Vec<f64>,
    /// The We-weighted roll acceleration (rad/s^2); vehicles on axles only.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub roll_weighted_rad_s2: Option<Vec<f64>>,
    /// Each wheel's total tyre force (N).
    pub tyre_force_n: BTreeMap<String, Vec<f64>>,
}

/// An output's row over the sample vector with its zeros left out (a tyre force has 4 terms of
/// 20, the half-car's body accelerations 8): the same sum in the same order as the dense row's.
struct Sparse(Vec<(usize, f64)>);

impl Sparse {
    fn of(row: &[f64]) -> Self {
        Self(
            row.iter()
                .enumerate()
                .filter(|&(_, &c)| c != 0.0)
                .map(|(i, &c)| (i, c))
                .collect(),
        )
    }

    /// The output at each of `count` samples of a block of sample vectors (component j of
    /// sample k at j BLOCK + k), into `out`: an axpy over the samples per term, which
    /// vectorises, the terms added in the row's order.
    fn eval(&self, block: &[f64], count: usize, out: &mut Vec<f64>) {
        out.clear();
        out.resize(count, 0.0);
        for &(j, c) in &self.0 {
            for (o, x) in out.iter_mut().zip(&block[j * BLOCK..j * BLOCK + count]) {
                *o += c * x;
            }
        }
    }
}

/// Samples handed on to the filters, figures and wheels at a time: the simulation's own chain
/// (each step needs the last) and the filters' chains (each sample needs the last) are run one
/// after the other over a block rather than interleaved sample by sample, so that each runs at
/// the speed of its own dependencies.
const BLOCK: usize = 1024;

/// One weighted output: its row, filter, figures and peaks, and the block of raw and weighted
/// values being handed on.
struct Weighted {
    row: Sparse,
    filter: Filter,
    figures: Accumulator,
    peaks: Peaks,
    raw: Vec<f64>,
    weighted: Vec<f64>,
}

impl Weighted {
    fn new(row: &[f64], filter: Filter, dt: f64) -> Self {
        let half = (PEAK_HALF_WINDOW_S / dt).round() as usize;
        Self {
            row: Sparse::of(row),
            filter,
            figures: Accumulator::new(dt),
            peaks: Peaks::new(half.max(1)),
            raw: Vec::with_capacity(BLOCK),
            weighted: Vec::with_capacity(BLOCK),
        }
    }

    /// The block's `count` samples of the sample vectors `block` (component j of sample k at
    /// j BLOCK + k) through the filter, the figures and the peaks, into `weighted`.
    fn flush(&mut self, block: &[f64], count: usize) {
        self.row.eval(block, count, &mut self.raw);
        self.filter.apply_into(&self.raw, &mut self.weighted);
        self.figures.push_block(&self.weighted);
        for &a in &self.weighted {
            self.peaks.push(a);
        }
    }
}

/// A wheel's total force, its extremes and its runs <= 0.
struct WheelForce {
    row: Sparse,
    /// The block's total forces.
    block: Vec<f64>,
    static_load_n: f64,
    /// The wheel's station at sample 0 and per sample (m).
    start_m: f64,
    spacing_m: f64,
    min: f64,
    max: f64,
    /// The first sample of the current run <= 0.
    open: Option<usize>,
    intervals: Vec<ContactLost>,
    count: usize,
    lost_samples: usize,
    /// Whether every force was finite.
    finite: bool,
}

impl WheelForce {
    /// The block (as [`Weighted::flush`]), its first sample `base`, into the extremes and the
    /// intervals.
    fn flush(&mut self, block: &[f64], count: usize, base: usize) {
        self.row.eval(block, count, &mut self.block);
        for f in &mut self.block {
            *f += self.static_load_n;
        }
        // The extremes and finiteness in one pass the compiler vectorises; the runs <= 0 looked
        // for only when the block has one or one is open.
        let (mut min, mut max, mut finite) = (self.min, self.max, self.finite);
        for &f in &self.block {
            min = min.min(f);
            max = max.max(f);
            finite &= f.is_finite();
        }
        (self.min, self.max, self.finite) = (min, max, finite);
        if min <= 0.0 || self.open.is_some() {
            for i in 0..self.block.len() {
                self.push(base + i, self.block[i]);
            }
        }
    }

    /// Sample k's force into the runs <= 0 (the extremes are the block's).
    #[inline]
    fn push(&mut self, k: usize, f: f64) {
        if f <= 0.0 {
            self.lost_samples += 1;
            if self.open.is_none() {
                self.open = Some(k);
            }
        } else if let Some(first) = self.open.take() {
            self.close(first, k - 1);
        }
    }

    fn close(&mut self, first: usize, last: usize) {
        self.count += 1;
        if self.intervals.len() < MAX_CONTACT_INTERVALS {
            let at = |k: usize| self.start_m + k as f64 * self.spacing_m;
            self.intervals.push(ContactLost {
                start_m: at(first),
                end_m: at(last),
            });
        }
    }

    fn finish(mut self, len: usize) -> WheelTime {
        if let Some(first) = self.open.take() {
            self.close(first, len - 1);
        }
        WheelTime {
            static_load_n: self.static_load_n,
            min_force_n: self.min,
            max_force_n: self.max,
            contact_lost: self.intervals,
            contact_lost_count: self.count,
            contact_lost_length_m: self.lost_samples as f64 * self.spacing_m,
        }
    }
}

fn seat_figures(f: &Figures, peaks: Vec<Peak>) -> SeatFigures {
    SeatFigures {
        weighted_rms_m_s2: f.weighted_rms,
        mtvv_m_s2: f.mtvv_linear,
        mtvv_exponential_m_s2: f.mtvv_exponential,
        vdv_m_s1_75: f.vdv,
        crest_factor: f.crest_factor,
        mtvv_ratio: f.ratios.mtvv,
        vdv_ratio: f.ratios.vdv,
        basic_method_sufficient: f.basic_method_sufficient,
        peaks,
    }
}

fn rotation_figures(f: &Figures, peaks: Vec<Peak>) -> RotationFigures {
    let peaks = peaks
        .into_iter()
        .map(|p| RotationPeak {
            station_m: p.station_m,
            time_s: p.time_s,
            weighted_rad_s2: p.weighted_m_s2,
        })
        .collect();
    RotationFigures {
        weighted_rms_rad_s2: f.weighted_rms,
        mtvv_rad_s2: f.mtvv_linear,
        mtvv_exponential_rad_s2: f.mtvv_exponential,
        vdv_rad_s1_75: f.vdv,
        crest_factor: f.crest_factor,
        mtvv_ratio: f.ratios.mtvv,
        vdv_ratio: f.ratios.vdv,
        basic_method_sufficient: f.basic_method_sufficient,
        peaks,
    }
}

/// The profile a run drives on: its tracks (one or two are used), spacing and first station.
#[derive(Debug, Clone, Copy)]
pub struct TimeRoad<'a> {
    pub tracks: &'a [Vec<f64>],
    pub dx_m: f64,
    pub start_m: f64,
}

/// The vehicle `system` driven along `road` at `speed_kmh` with the seat at `seat`: the figures,
/// and the warning of the weighting (the 100 Hz band limit left out at 200 samples per second or
/// fewer), if any. `pipelined` runs the simulation and the rest on two threads.
///
/// # Errors
/// `speeds_kmh` when the run's rate is outside what the weightings take (not for a speed and a
/// profile that [`check`] and the core's bounds let through).
pub fn drive(
    system: &System,
    road: TimeRoad,
    speed_kmh: f64,
    seat: Seat,
    options: &TimeDomainOptions,
    pipelined: bool,
) -> Result<(TimeDomain, Option<String>), InvalidInput> {
    if let Some(w) = system.wheels.iter().find(|w| !w.static_load_n.is_finite()) {
        return Err(InvalidInput::new(
            "vehicle",
            format!("static load of {} {}", w.name, w.static_load_n),
            "has no static equilibrium (its stiffness matrix is singular to working precision): \
             the time domain needs each wheel's static load",
        ));
    }
    let speed_mps = speed_kmh / 3.6;
    let samples = road.tracks[0].len();
    let (substeps, len) = run_size(samples, road.dx_m, speed_mps);
    let dx_run = road.dx_m / substeps as f64;
    let dt = dx_run / speed_mps;
    let rate = 1.0 / dt;
    let model = LinearModel::of(system)?;
    let d = model.discretise(dt)?;
    let named = |e: InvalidInput| InvalidInput::new("speeds_kmh", speed_kmh, e.message);
    let wk = Filter::new(WeightingName::Wk, rate).map_err(named)?;
    let warning = wk.warning();
    let we = || Filter::new(WeightingName::We, rate).map_err(named);
    let row = |o: Output| d.row(o, "outputs").expect("a DOF and a wheel of the model");
    let mut seat_row = row(Output::Acceleration(0));
    let pitch_row = row(Output::Acceleration(1));
    let axpy =
        |y: &mut [f64], a: f64, x: &[f64]| y.iter_mut().zip(x).for_each(|(y, x)| *y += a * x);
    axpy(&mut seat_row, seat.x_m, &pitch_row);
    let roll_row = system.roll.then(|| row(Output::Acceleration(2)));
    if let Some(r) = &roll_row {
        axpy(&mut seat_row, seat.y_m, r);
    }
    let mut seat_w = Weighted::new(&seat_row, wk, dt);
    let mut pitch_w = Weighted::new(&pitch_row, we()?, dt);
    let mut roll_w = match roll_row {
        Some(r) => Some(Weighted::new(&r, we()?, dt)),
        None => None,
    };
    let mut wheels: Vec<WheelForce> = system
        .wheels
        .iter()
        .enumerate()
        .map(|(w, wheel)| WheelForce {
            row: Sparse::of(&row(Output::TyreForce(w))),
            block: Vec::with_capacity(BLOCK),
            static_load_n: wheel.static_load_n,
            start_m: road.start_m - wheel.behind_front_m,
            spacing_m: dx_run,
            min: f64::INFINITY,
            max: f64::NEG_INFINITY,
            open: None,
            intervals: Vec::new(),
            count: 0,
            lost_samples: 0,
            finite: true,
        })
        .collect();
    // Each wheel's track and delay in run samples; the input linear between profile samples.
    let two = road.tracks.len() >= 2;
    let paths: Vec<(&[f64], f64)> = system
        .wheels
        .iter()
        .map(|w| {
            let t = if two && w.track == Track::Right { 1 } else { 0 };
            (&road.tracks[t][..], w.behind_front_m / road.dx_m)
        })
        .collect();
    let per = 1.0 / substeps as f64;
    let input = |k: usize, u: &mut [f64]| {
        let front = k as f64 * per;
        for (slot, &(z, shift)) in u.iter_mut().zip(&paths) {
            *slot = elevation(z, front - shift);
        }
    };
    let every = options
        .step_m
        .map(|s| ((s / dx_run).round() as usize).max(1));
    let mut series = every.map(|every| {
        let points = (len - 1) / every + 1;
        let v = || Vec::with_capacity(points);
        TimeSeries {
            step_m: every as f64 * dx_run,
            station_m: v(),
            time_s: v(),
            seat_weighted_m_s2: v(),
            pitch_weighted_rad_s2: v(),
            roll_weighted_rad_s2: roll_w.as_ref().map(|_| v()),
            // Named when the run is done; `force_series` holds them in wheel order meanwhile.
            tyre_force_n: BTreeMap::new(),
        }
    });
    // Each wheel's force series in wheel order, named when the run is done.
    let mut force_series: Vec<Vec<f64>> = match every {
        Some(every) => vec![Vec::with_capacity((len - 1) / every + 1); system.wheels.len()],
        None => Vec::new(),
    };
    // A block of sample vectors: component j of sample base + k at j BLOCK + k.
    let width = 2 * system.n() + 2 * system.wheels.len();
    let mut flush = |block: &[f64], count: usize, base: usize| {
        seat_w.flush(block, count);
        pitch_w.flush(block, count);
        if let Some(r) = roll_w.as_mut() {
            r.flush(block, count);
        }
        for w in wheels.iter_mut() {
            w.flush(block, count, base);
        }
        if let (Some(s), Some(every)) = (series.as_mut(), every) {
            let first = base.div_ceil(every) * every;
            for k in (first..base + count).step_by(every) {
                let i = k - base;
                s.station_m.push(road.start_m + k as f64 * dx_run);
                s.time_s.push(k as f64 * dt);
                s.seat_weighted_m_s2.push(seat_w.weighted[i]);
                s.pitch_weighted_rad_s2.push(pitch_w.weighted[i]);
                if let (Some(r), Some(w)) = (s.roll_weighted_rad_s2.as_mut(), roll_w.as_ref()) {
                    r.push(w.weighted[i]);
                }
                for (series, w) in force_series.iter_mut().zip(wheels.iter()) {
                    series.push(w.block[i]);
                }
            }
        }
    };
    // The simulation writes sample k of the block; `hand_on` gets each full block (and the last).
    let simulate = |hand_on: &mut dyn FnMut(&mut Vec<f64>, usize, usize)| {
        let mut block = vec![0.0; width * BLOCK];
        let mut base = 0;
        d.run(len, input, |k, v| {
            let i = k - base;
            for (column, &x) in block.chunks_exact_mut(BLOCK).zip(v) {
                if let Some(slot) = column.get_mut(i) {
                    *slot = x;
                }
            }
            if i + 1 == BLOCK || k + 1 == len {
                hand_on(&mut block, i + 1, base);
                base = k + 1;
            }
        });
    };
    if pipelined {
        // The simulation on this thread, the filters, figures, peaks and wheels on another, a
        // block behind: each is a chain of its own, and two cores run them side by side.
        std::thread::scope(|scope| {
            let (full, blocks) = std::sync::mpsc::sync_channel::<(Vec<f64>, usize, usize)>(2);
            let (give_back, spare) = std::sync::mpsc::channel::<Vec<f64>>();
            let consumer = scope.spawn(move || {
                for (block, count, base) in blocks {
                    flush(&block, count, base);
                    // The simulation may have finished and gone: the block is then dropped.
                    let _ = give_back.send(block);
                }
            });
            simulate(&mut |block, count, base| {
                let next = spare
                    .try_recv()
                    .unwrap_or_else(|_| vec![0.0; width * BLOCK]);
                let done = std::mem::replace(block, next);
                full.send((done, count, base))
                    .expect("the time-domain consumer runs until the blocks end");
            });
            drop(full);
            consumer
                .join()
                .expect("the time-domain consumer does not panic");
        });
    } else {
        simulate(&mut |block, count, base| flush(block, count, base));
    }
    let duration_s = (samples - 1) as f64 * road.dx_m / speed_mps;
    let peaks = |w: Weighted| -> (Figures, Vec<Peak>) {
        let f = w.figures.finish(duration_s);
        let p = w
            .peaks
            .finish()
            .into_iter()
            .map(|(k, a)| Peak {
                station_m: road.start_m + k as f64 * dx_run,
                time_s: k as f64 * dt,
                weighted_m_s2: a,
            })
            .collect();
        (f, p)
    };
    let overflowed = || {
        InvalidInput::new(
            "time_domain",
            format!("{speed_kmh} km/h"),
            "the run left the range of double precision (a value not finite): the vehicle or the \
             profile is beyond what a simulation can hold",
        )
    };
    if wheels.iter().any(|w| !w.finite) {
        return Err(overflowed());
    }
    let (sf, sp) = peaks(seat_w);
    let (pf, pp) = peaks(pitch_w);
    let (roll_figures, roll_peaks) = match roll_w.map(peaks) {
        Some((f, p)) => (Some(f), Some(p)),
        None => (None, None),
    };
    let finite = |f: &Figures| {
        [
            f.weighted_rms,
            f.mtvv_linear,
            f.mtvv_exponential,
            f.vdv,
            f.peak,
        ]
        .into_iter()
        .chain(
            [f.crest_factor, f.ratios.mtvv, f.ratios.vdv]
                .into_iter()
                .flatten(),
        )
        .all(f64::is_finite)
    };
    if !(finite(&sf) && finite(&pf) && roll_figures.as_ref().is_none_or(finite)) {
        return Err(overflowed());
    }
    let roll = roll_figures
        .zip(roll_peaks)
        .map(|(f, p)| rotation_figures(&f, p));
    Ok((
        TimeDomain {
            duration_s,
            sample_rate_hz: rate,
            substeps,
            seat: seat_figures(&sf, sp),
            pitch: rotation_figures(&pf, pp),
            roll,
            wheels: system
                .wheels
                .iter()
                .zip(wheels)
                .map(|(w, f)| (w.name.clone(), f.finish(len)))
                .collect(),
            series: series.map(|s| TimeSeries {
                tyre_force_n: system
                    .wheels
                    .iter()
                    .map(|w| w.name.clone())
                    .zip(force_series)
                    .collect(),
                ..s
            }),
        },
        warning,
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_work_and_the_series_are_bounded_before_anything_runs() {
        // 1 km/h on 1 m: 0.278 samples a second, 180 substeps a sample.
        assert_eq!(run_size(1001, 1.0, 1.0 / 3.6), (180, 180_001));
        assert_eq!(run_size(1001, 0.1, 80.0 / 3.6), (1, 1001));
        // At the bound and one sample above it: 32 Mi samples in one run of one step a sample.
        let ok = TimeDomainOptions::default();
        assert!(check(MAX_TIME_SAMPLES, 0.1, &[80.0], &ok).is_ok());
        let e = check(MAX_TIME_SAMPLES + 1, 0.1, &[80.0], &ok).unwrap_err();
        assert_eq!(e.field, "time_domain");
        // A series of 100 000 points passes, 100 001 does not (99 999 m every 1 m, then 100 000).
        let one = TimeDomainOptions::new(Some(1.0)).unwrap();
        assert!(check(99_999 * 4 + 1, 0.25, &[80.0], &one).is_ok());
        let e = check(100_000 * 4 + 1, 0.25, &[80.0], &one).unwrap_err();
        assert_eq!(e.field, "time_domain.step_m");
        for bad in [0.0, -1.0, f64::NAN, f64::INFINITY, 1.0000001e6] {
            assert_eq!(
                TimeDomainOptions::new(Some(bad)).unwrap_err().field,
                "time_domain.step_m"
            );
        }
    }
}
