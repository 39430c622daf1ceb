//! The per-speed ride figures of any vehicle [`System`]: the one computation behind every listed
//! speed and every row of a speed sweep, so that the same speed gives the same numbers, bit for
//! bit, in both.
//!
//! The dynamic stiffness K - omega^2 M + i omega C does not depend on speed, and the receptance
//! is linear in the wheel inputs: [`FrequencyModel`] solves once per frequency for a unit input
//! at each wheel (one LU, one right-hand side per wheel). A speed only sets each wheel's delay
//! e^(-i omega d_w / V) and the road's spectral matrix between the wheel paths at n = f/V
//! (§1.14), factored as S = sum_k s_k e_k e_k^H (LDL^H over the road's lines: one line for one
//! wheel path, left and right for two measured tracks, one per lateral wheel position on an
//! isotropic model road). Each component drives the wheels with e_k(line) e^(-i omega d_w / V)
//! and each output's PSD is sum_k s_k |H_r . u_k|^2 (real, >= 0). A vehicle on axles on more
//! than one line takes instead each output's responses b_l to the lines and its PSD as the
//! quadratic form sum_lm b_l b_m^* S_lm (one pass over the outputs, S not factored), on an
//! isotropic model road split into the halves of its mirror pairs of lines (`pairs`), and on an
//! equally spaced grid carries each delay's phase from point to point by one rotation; the
//! half-car keeps the components and their bits. Every RMS is the sqrt of the
//! trapezoid integral over the covered grid points (the whole grid on a model road, the measured
//! PSD's resolved bins times V on a profile: never extrapolated).

use super::coherence::Isotropic;
use super::comfort::{ComfortFigures, WE, WK};
use super::psd::{RoadPsd, N0_CPM};
use super::response::{bin_below, interpolate_logged, logs_within, resolved_bins, Road, TwoTracks};
use super::roadholding::{AxleLoad, SuspensionTravel, TyreLoad};
use super::vehicle::{Kind, System, Track};
use lines::Lines;
use nalgebra::DMatrix;
use num_complex::Complex64;
use pairs::{LinePairs, Mirror, Pairs};
use std::f64::consts::PI;

mod lines;
mod pairs;

/// Most lines (distinct wheel paths or lateral positions) a road can drive.
pub const MAX_LINES: usize = 10;

/// The speed-independent half of the ride response of one vehicle on one frequency grid.
#[derive(Debug, Clone)]
pub struct FrequencyModel {
    system: System,
    freqs: Vec<f64>,
    /// Receptance of every DOF to a unit input at each wheel: point p, wheel w, DOF j at
    /// `h[(p * wheels + w) * n + j]`.
    h: Vec<Complex64>,
    /// Tyre impedances k_t + i omega c_t: point p, wheel w at `tyre[p * wheels + w]`.
    tyre: Vec<Complex64>,
    /// |Wk|^2 and |We|^2 per point.
    wk2: Vec<f64>,
    we2: Vec<f64>,
    /// A vehicle symmetric about its centre line: its receptances by axle, in phase and in
    /// anti-phase, for the model road's pairs of lines.
    mirror: Option<Mirror>,
    /// The step (Hz) of a grid equally spaced to rounding (every point within
    /// [`LINEAR_GRID_ULPS`] ulps of the highest frequency of f_0 + p step).
    step_hz: Option<f64>,
}

/// How far (in ulps of the highest frequency) a point may sit from f_0 + p step for the grid to
/// count as equally spaced: a phase carried from one point to the next is then as near the
/// phase at the point's own frequency as that frequency's rounding puts the direct one.
const LINEAR_GRID_ULPS: f64 = 16.0;

/// A vehicle on axles carries each delay's phase e^(-i omega tau) along an equally spaced grid
/// by one rotation a point, found afresh from its own frequency every this many points (the
/// rounding of the rotations then adds at most this many ulps).
const PHASE_RESTART: usize = 32;

/// The step of `freqs` where they are equally spaced (see [`LINEAR_GRID_ULPS`]).
fn linear_step(freqs: &[f64]) -> Option<f64> {
    let (&f0, &last) = (freqs.first()?, freqs.last()?);
    if freqs.len() < 2 {
        return None;
    }
    let step = (last - f0) / (freqs.len() - 1) as f64;
    let tol = LINEAR_GRID_ULPS * f64::EPSILON * last.abs();
    freqs
        .iter()
        .enumerate()
        .all(|(p, &f)| (f - (f0 + p as f64 * step)).abs() <= tol)
        .then_some(step)
}

impl FrequencyModel {
    /// Solve the system at every frequency of `freqs` (Hz) for a unit input at each wheel. A
    /// singular dynamic stiffness (an undamped resonance hit exactly) gives NaN, never a panic.
    pub fn new(system: System, freqs: &[f64]) -> Self {
        let n = system.n();
        let wheels = system.wheels.len();
        let mut h = Vec::with_capacity(freqs.len() * wheels * n);
        let mut tyre = Vec::with_capacity(freqs.len() * wheels);
        for &f_hz in freqs {
            let omega = 2.0 * PI * f_hz;
            let a = DMatrix::<Complex64>::from_fn(n, n, |i, j| {
                let k = system.stiffness[(i, j)];
                let k = if i == j {
                    k - omega * omega * system.mass[i]
                } else {
                    k
                };
                Complex64::new(k, omega * system.damping[(i, j)])
            });
            let mut rhs = DMatrix::<Complex64>::zeros(n, wheels);
            for (w, wheel) in system.wheels.iter().enumerate() {
                let z = Complex64::new(wheel.tyre_stiffness_n_m, omega * wheel.tyre_damping_n_s_m);
                rhs[(wheel.dof, w)] = z;
                tyre.push(z);
            }
            let x = a
                .lu()
                .solve(&rhs)
                .unwrap_or_else(|| DMatrix::repeat(n, wheels, Complex64::new(f64::NAN, f64::NAN)));
            for w in 0..wheels {
                h.extend((0..n).map(|j| x[(j, w)]));
            }
        }
        Self {
            mirror: Mirror::new(&system, &h),
            step_hz: linear_step(freqs),
            wk2: freqs.iter().map(|&f| WK.at(f).norm_sqr()).collect(),
            we2: freqs.iter().map(|&f| WE.at(f).norm_sqr()).collect(),
            system,
            freqs: freqs.to_vec(),
            h,
            tyre,
        }
    }

    /// The system the model solves.
    pub fn system(&self) -> &System {
        &self.system
    }

    /// Front axle to rear axle (m).
    pub fn wheelbase_m(&self) -> f64 {
        self.system.wheelbase_m
    }

    /// The grid's frequencies (Hz).
    pub fn frequencies(&self) -> impl Iterator<Item = f64> + '_ {
        self.freqs.iter().copied()
    }
}

/// The response at one grid point for one speed.
#[derive(Debug, Clone, Copy)]
pub struct PointResponse {
    /// Heave inertance I_z at the CG for the in-phase unit input ((m/s^2)/m).
    pub vertical_inertance: Complex64,
    /// Pitch inertance I_theta for the in-phase unit input ((rad/s^2)/m).
    pub pitch_inertance: Complex64,
    /// Roll inertance for the anti-phase unit input (left +1, right -1) ((rad/s^2)/m), where
    /// the model rolls.
    pub roll_inertance: Option<Complex64>,
    /// S_u (m^2/Hz; the mean of the two tracks' on two tracks), `None` where the road does not say.
    pub road_input: Option<f64>,
    /// The acceleration PSDs on the road: heave ((m/s^2)^2/Hz), pitch and roll ((rad/s^2)^2/Hz).
    pub vertical_psd: Option<f64>,
    pub pitch_psd: Option<f64>,
    pub roll_psd: Option<f64>,
}

/// The figures of one speed; every RMS `None` without a road or with fewer than two covered points.
#[derive(Debug, Clone, PartialEq)]
pub struct SpeedFigures {
    pub covered_band_hz: Option<[f64; 2]>,
    pub vertical_acceleration_rms_m_s2: Option<f64>,
    pub pitch_acceleration_rms_rad_s2: Option<f64>,
    /// Where the model rolls.
    pub roll_acceleration_rms_rad_s2: Option<f64>,
    pub comfort: Option<ComfortFigures>,
    pub tyre_load: Option<TyreLoad>,
    pub suspension_travel_rms_m: Option<SuspensionTravel>,
}

/// A road ready to be read at many (speed, frequency) pairs by one vehicle: a measured PSD's
/// resolved bins found once, each wheel given its line.
#[derive(Debug, Clone)]
pub struct RoadInput<'a> {
    kind: InputKind<'a>,
    /// Each wheel's line.
    line_of_wheel: Vec<usize>,
    /// The lateral position of each line (m), for the model road's coherence.
    line_y: Vec<f64>,
    /// The model road's coherence between lines, where there is more than one line: its order's
    /// constants, the distinct lateral distances b between lines (m), and for line pair (i, j)
    /// the index of theirs at `[i * lines + j]`, so that gamma is found once per distinct b and
    /// point, not per pair.
    coherence: Option<(Isotropic, Vec<f64>, Vec<usize>)>,
    /// A measured road's logs over its resolved bins: of the bins' spatial frequencies and of
    /// each track's PSD (one or two), taken once rather than at every read.
    ln_bins: Vec<f64>,
    ln_psd: [Vec<f64>; 2],
    /// A model road read by a vehicle on axles on several lines: per grid point (f, G_d(n0)
    /// (f / n0)^-w), found at the first speed, so that S_u = that times V^(w - 1) costs one
    /// power per speed rather than one per point.
    model_su: std::sync::OnceLock<Vec<(f64, f64)>>,
    /// A model road under a vehicle on axles: its lines as mirror pairs.
    pairs: Option<LinePairs>,
}

#[derive(Debug, Clone, Copy)]
enum InputKind<'a> {
    None,
    Model { gd_n0_m3: f64, waviness: f64 },
    Measured(&'a RoadPsd, Option<(usize, usize)>),
    Pair(&'a TwoTracks, Option<(usize, usize)>),
}

/// The road's spectral matrix at one (speed, frequency), factored: component k has weight
/// `weight[k]` (m^2/Hz) and coefficient `coef[k][line]` on each line (`None`: exactly 1).
/// `s` and `l` are the spectral matrix and its factor (lines x lines, row-major), scratch kept
/// across the points of one speed: each point writes what it reads.
#[derive(Debug, Clone)]
struct Components {
    count: usize,
    weight: [f64; MAX_LINES],
    coef: [[Option<Complex64>; MAX_LINES]; MAX_LINES],
    s: Vec<Complex64>,
    l: Vec<Complex64>,
    /// The model road's coherence at each distinct lateral distance.
    gamma: Vec<f64>,
}

impl Components {
    fn new(lines: usize) -> Self {
        Self {
            count: 1,
            weight: [0.0; MAX_LINES],
            coef: [[None; MAX_LINES]; MAX_LINES],
            s: vec![Complex64::ZERO; lines * lines],
            l: vec![Complex64::ZERO; lines * lines],
            gamma: vec![0.0; lines * lines],
        }
    }
}

impl<'a> RoadInput<'a> {
    /// `road` as `system`'s wheels see it: a half-car, or any vehicle on one measured track, has
    /// one line; two measured tracks give the left and the right line; an isotropic model road
    /// gives a line per lateral wheel position.
    pub fn new(road: &Road<'a>, system: &System) -> Self {
        let kind = match *road {
            Road::None => InputKind::None,
            Road::Model { gd_n0_m3, waviness } => InputKind::Model { gd_n0_m3, waviness },
            Road::Measured(psd) => InputKind::Measured(psd, resolved_bins(psd)),
            Road::TwoTracks(t) => InputKind::Pair(t, resolved_bins(&t.left)),
        };
        let wheels = system.wheels.len();
        let (line_of_wheel, line_y) = match kind {
            InputKind::Pair(..) => (
                system
                    .wheels
                    .iter()
                    .map(|w| usize::from(w.track == Track::Right))
                    .collect(),
                vec![0.0, 0.0],
            ),
            InputKind::Model { .. } if system.kind == Kind::Axles => {
                let mut ys: Vec<f64> = Vec::new();
                let of: Vec<usize> = system
                    .wheels
                    .iter()
                    .map(|w| match ys.iter().position(|&y| y == w.y_m) {
                        Some(i) => i,
                        None => {
                            ys.push(w.y_m);
                            ys.len() - 1
                        }
                    })
                    .collect();
                (of, ys)
            }
            _ => (vec![0; wheels], vec![0.0]),
        };
        let coherence = match kind {
            InputKind::Model { waviness, .. } if line_y.len() > 1 => {
                let lines = line_y.len();
                let mut distances: Vec<f64> = Vec::new();
                let mut index = Vec::with_capacity(lines * lines);
                for yi in &line_y {
                    for yj in &line_y {
                        let b: f64 = (yi - yj).abs();
                        index.push(
                            match distances.iter().position(|d| d.to_bits() == b.to_bits()) {
                                Some(k) => k,
                                None => {
                                    distances.push(b);
                                    distances.len() - 1
                                }
                            },
                        );
                    }
                }
                Some((Isotropic::new(0.5 * waviness), distances, index))
            }
            _ => None,
        };
        let (ln_bins, ln_psd) = match kind {
            InputKind::Measured(psd, Some(bins)) => (
                logs_within(&psd.spatial_frequency_cpm, bins),
                [logs_within(&psd.gd_m3, bins), Vec::new()],
            ),
            InputKind::Pair(t, Some(bins)) => (
                logs_within(&t.left.spatial_frequency_cpm, bins),
                [
                    logs_within(&t.left.gd_m3, bins),
                    logs_within(&t.right_m3, bins),
                ],
            ),
            _ => (Vec::new(), [Vec::new(), Vec::new()]),
        };
        let pairs = match kind {
            InputKind::Model { .. } if system.kind == Kind::Axles && line_y.len() > 1 => {
                LinePairs::new(&line_of_wheel, &line_y)
            }
            _ => None,
        };
        Self {
            pairs,
            kind,
            line_of_wheel,
            line_y,
            coherence,
            ln_bins,
            ln_psd,
            model_su: std::sync::OnceLock::new(),
        }
    }

    /// For a model road, the per-point factors (f, G_d(n0) (f / n0)^-w) of `freqs` (Hz), found at
    /// the first call, and the power w - 1: S_u at point p and speed V is factor p times
    /// V^(w - 1) (see [`Self::model_su`]).
    fn model_su_factors(&self, freqs: &[f64]) -> Option<(&[(f64, f64)], f64)> {
        let InputKind::Model { gd_n0_m3, waviness } = self.kind else {
            return None;
        };
        let factors = self.model_su.get_or_init(|| {
            freqs
                .iter()
                .map(|&f| (f, gd_n0_m3 * (f / N0_CPM).powf(-waviness)))
                .collect()
        });
        Some((factors, waviness - 1.0))
    }

    /// A model road on several lines: gamma at every distinct lateral distance for each of
    /// `freqs` (Hz) at speed V (m/s), point p's at `[p * distances..(p + 1) * distances]`. One
    /// pass over the grid whose points do not wait on each other, so the evaluations of
    /// neighbouring points overlap (at one point the few distances' polynomials are chains
    /// of dependent steps); [`Self::at`] then reads them. `None` on any other road.
    fn coherence_along(&self, speed_mps: f64, freqs: &[f64]) -> Option<Vec<f64>> {
        let (gamma, distances, _) = self.coherence.as_ref()?;
        let mut out = Vec::with_capacity(freqs.len() * distances.len());
        for &f_hz in freqs {
            let n = f_hz / speed_mps;
            out.extend(distances.iter().map(|b| gamma.at(2.0 * PI * n * b)));
        }
        Some(out)
    }

    /// Whether there is no road.
    pub fn is_none(&self) -> bool {
        matches!(self.kind, InputKind::None)
    }

    /// The reported S_u(f) at speed V (m/s), with the spectral matrix written into `c` (reused
    /// across points: a one-line road writes one weight, not the whole table), and factored into
    /// components where `factor`; `None` where the road does not say. `su` and `gamma`, where
    /// given, are the model road's S_u and coherence at each distance (of
    /// [`Self::coherence_along`]) as the caller found them.
    fn at(
        &self,
        speed_mps: f64,
        f_hz: f64,
        c: &mut Components,
        factor: bool,
        su: Option<f64>,
        gamma_here: Option<&[f64]>,
    ) -> Option<f64> {
        let n = f_hz / speed_mps;
        let lines = self.line_y.len();
        c.count = 1;
        match self.kind {
            InputKind::None => None,
            InputKind::Model { gd_n0_m3, waviness } => {
                let su = su.unwrap_or_else(|| gd_n0_m3 * (n / N0_CPM).powf(-waviness) / speed_mps);
                if lines == 1 {
                    c.weight[0] = su;
                    return Some(su);
                }
                let Some((gamma, distances, index)) = &self.coherence else {
                    unreachable!("a model road on more than one line has its coherence")
                };
                match gamma_here {
                    Some(found) => c.gamma[..found.len()].copy_from_slice(found),
                    None => {
                        for (g, b) in c.gamma.iter_mut().zip(distances) {
                            *g = gamma.at(2.0 * PI * n * b);
                        }
                    }
                }
                for (cell, &k) in c.s.iter_mut().zip(index) {
                    *cell = Complex64::from(su * c.gamma[k]);
                }
                if factor {
                    ldl(lines, c);
                }
                Some(su)
            }
            InputKind::Measured(psd, bins) => {
                let bins = bins?;
                let freqs = &psd.spatial_frequency_cpm;
                let j = bin_below(freqs, bins, n)?;
                let at = |values, ln_values| {
                    let (ln_bins, first) = (&self.ln_bins, bins.0);
                    interpolate_logged(freqs, values, ln_bins, ln_values, first, j, n, n.ln())
                };
                let su = at(&psd.gd_m3, &self.ln_psd[0]) / speed_mps;
                c.weight[0] = su;
                Some(su)
            }
            InputKind::Pair(t, bins) => {
                let bins = bins?;
                let freqs = &t.left.spatial_frequency_cpm;
                let j = bin_below(freqs, bins, n)?;
                let ln_n = n.ln();
                let at = |values, ln_values| {
                    let (ln_bins, first) = (&self.ln_bins, bins.0);
                    interpolate_logged(freqs, values, ln_bins, ln_values, first, j, n, ln_n)
                };
                let gl = at(&t.left.gd_m3, &self.ln_psd[0]);
                let gr = at(&t.right_m3, &self.ln_psd[1]);
                let coh = t.coherency_at(j, n);
                let (gl, gr) = (gl / speed_mps, gr / speed_mps);
                let cross = coh * (gl * gr).sqrt();
                c.s[0] = gl.into();
                c.s[3] = gr.into();
                c.s[1] = cross;
                c.s[2] = cross.conj();
                if factor {
                    ldl(2, c);
                }
                Some(0.5 * (gl + gr))
            }
        }
    }
}

/// S = L D L^H over `lines` lines (S Hermitian, positive semi-definite): component k is column k
/// of L (unit on its own line, `None` there) with weight D_k. A pivot that rounding takes to zero
/// or below (a line fully coherent with the lines before it) is a component of weight 0.
fn ldl(lines: usize, c: &mut Components) {
    let Components {
        count,
        weight,
        coef,
        s,
        l,
        ..
    } = c;
    let mut d = [0.0f64; MAX_LINES];
    for j in 0..lines {
        let mut dj = s[j * lines + j].re;
        for k in 0..j {
            dj -= l[j * lines + k].norm_sqr() * d[k];
        }
        let tiny = 1e-12 * s[j * lines + j].re.abs();
        d[j] = if dj > tiny { dj } else { 0.0 };
        l[j * lines + j] = Complex64::ONE;
        for i in j + 1..lines {
            if d[j] == 0.0 {
                l[i * lines + j] = Complex64::ZERO;
                continue;
            }
            let mut x = s[i * lines + j];
            for k in 0..j {
                x -= l[i * lines + k] * l[j * lines + k].conj() * d[k];
            }
            l[i * lines + j] = x / d[j];
        }
    }
    *count = lines;
    for k in 0..lines {
        weight[k] = d[k];
        for (line, coef) in coef[k].iter_mut().enumerate().take(lines) {
            *coef = match line.cmp(&k) {
                std::cmp::Ordering::Less => Some(Complex64::ZERO),
                std::cmp::Ordering::Equal => None,
                std::cmp::Ordering::Greater => Some(l[line * lines + k]),
            };
        }
    }
}

/// `x * c`, or `x` itself where `c` is exactly one (`None`), so a one-line road adds no rounding.
#[inline]
fn times(x: Complex64, c: Option<Complex64>) -> Complex64 {
    match c {
        None => x,
        Some(c) => x * c,
    }
}

/// sum_i c_i x_i into `out` over the `(c_i, x_i)` of `terms` (`None`: exactly 1, adding no
/// rounding; an exact zero skipped); zero when every term is.
fn sum_into<'x>(
    terms: impl Iterator<Item = (Option<Complex64>, &'x [Complex64])>,
    out: &mut [Complex64],
) {
    let mut started = false;
    for (c, col) in terms {
        match (c, started) {
            (Some(c), _) if c == Complex64::ZERO => continue,
            (None, false) => out.copy_from_slice(col),
            (Some(c), false) => out.iter_mut().zip(col).for_each(|(o, x)| *o = c * x),
            (None, true) => out.iter_mut().zip(col).for_each(|(o, x)| *o += x),
            (Some(c), true) => out.iter_mut().zip(col).for_each(|(o, x)| *o += c * x),
        }
        started = true;
    }
    if !started {
        out.fill(Complex64::ZERO);
    }
}

/// Where each integrand sits in the per-point array: three body RMS values, three weighted, then
/// one tyre force and one travel per wheel.
struct Layout {
    wheels: usize,
}

impl Layout {
    const VERTICAL: usize = 0;
    const PITCH: usize = 1;
    const ROLL: usize = 2;
    const WEIGHTED_SEAT: usize = 3;
    const WEIGHTED_PITCH: usize = 4;
    const WEIGHTED_ROLL: usize = 5;
    fn force(&self, w: usize) -> usize {
        6 + w
    }
    fn travel(&self, w: usize) -> usize {
        6 + self.wheels + w
    }
    fn len(&self) -> usize {
        6 + 2 * self.wheels
    }
}

/// The seat point of the comfort figures: ahead of the CG and to its left (m).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Seat {
    pub x_m: f64,
    pub y_m: f64,
}

/// The figures at `speed_kmh` with the seat at `seat`, calling `each` with the response at every
/// grid point in order (the listed speeds keep the spectra; a sweep passes `spectra = false` and
/// ignores them).
pub fn speed_figures(
    model: &FrequencyModel,
    road: &RoadInput,
    speed_kmh: f64,
    seat: Seat,
    spectra: bool,
    mut each: impl FnMut(&PointResponse),
) -> SpeedFigures {
    let system = &model.system;
    let n = system.n();
    let wheels = system.wheels.len();
    let roll = system.roll;
    let layout = Layout { wheels };
    let speed_mps = speed_kmh / 3.6;
    // Each wheel's delay d_w / V, the phases shared by wheels at the same distance (an axle's).
    let delays: Vec<f64> = system
        .wheels
        .iter()
        .map(|w| w.behind_front_m / speed_mps)
        .collect();
    // A vehicle on axles on an equally spaced grid: each delay's rotation from one point to the
    // next. The half-car finds every phase from its frequency (its answers are the golden files').
    let rotation: Option<Vec<Complex64>> = model
        .step_hz
        .filter(|_| system.kind == Kind::Axles)
        .map(|step| {
            delays
                .iter()
                .map(|d| Complex64::from_polar(1.0, -2.0 * PI * step * d))
                .collect()
        });
    let mut area = vec![0.0; layout.len()];
    let mut g = vec![0.0; layout.len()];
    let mut previous: Option<(f64, Vec<f64>)> = None;
    let (mut first, mut last, mut covered) = (f64::NAN, f64::NAN, 0usize);
    let mut phase: Vec<Option<Complex64>> = vec![None; wheels];
    let mut inputs: Vec<Option<Complex64>> = vec![None; wheels];
    let mut r = vec![Complex64::ZERO; n];
    let mut in_phase = vec![Complex64::ZERO; n];
    let mut by_line = vec![Complex64::ZERO; road.line_y.len() * n];
    let mut comps = Components::new(road.line_y.len());
    let mut by_dof = vec![Complex64::ZERO; road.line_y.len() * n];
    // A vehicle on axles on more than one line: each output's PSD as the quadratic form of its
    // responses to the lines (one pass over the outputs, no factorisation), rather than a pass
    // per component of the factored matrix. The half-car keeps the components (its answers are
    // the golden files').
    let by_form = system.kind == Kind::Axles && road.line_y.len() > 1;
    let lines = road.line_y.len();
    let wheels_of_line: Vec<Vec<usize>> = (0..lines)
        .map(|line| {
            (0..wheels)
                .filter(|&w| road.line_of_wheel[w] == line)
                .collect()
        })
        .collect();
    let model_su = by_form
        .then(|| road.model_su_factors(&model.freqs))
        .flatten()
        .map(|(factors, power)| (factors, speed_mps.powf(power)));
    let real = matches!(road.kind, InputKind::Model { .. });
    let coherence = road.coherence_along(speed_mps, &model.freqs);
    let distances = road.coherence.as_ref().map_or(0, |(_, d, _)| d.len());
    // A symmetric vehicle on a model road whose lines pair as mirror images: the form split
    // into its in-phase and anti-phase halves (see `pairs`).
    let mirror = match (&model.mirror, &road.pairs) {
        (Some(m), Some(lp)) if by_form && real => Some((m, lp)),
        _ => None,
    };
    for (p, &f_hz) in model.freqs.iter().enumerate() {
        let omega = 2.0 * PI * f_hz;
        let w2 = omega * omega;
        let carried = rotation.as_ref().filter(|_| p % PHASE_RESTART != 0);
        for w in 0..wheels {
            phase[w] = if system.wheels[w].behind_front_m == 0.0 {
                None
            } else if w > 0 && delays[w] == delays[w - 1] {
                phase[w - 1]
            } else if let (Some(rot), Some(ph)) = (carried, phase[w]) {
                Some(ph * rot[w])
            } else {
                Some(Complex64::from_polar(1.0, -omega * delays[w]))
            };
        }
        let h = &model.h[p * wheels * n..(p + 1) * wheels * n];
        let tyre = &model.tyre[p * wheels..(p + 1) * wheels];
        // The receptance of every DOF to the wheels driven by `inputs`, into `out`.
        let combine = |inputs: &[Option<Complex64>], out: &mut [Complex64]| {
            sum_into(inputs.iter().copied().zip(h.chunks_exact(n)), out)
        };
        let single_line = road.line_y.len() == 1;
        let su = model_su.and_then(|(factors, v)| {
            let (f, a) = factors.get(p)?;
            (*f == f_hz).then_some(a * v)
        });
        let gamma_here = coherence
            .as_ref()
            .map(|c| &c[p * distances..(p + 1) * distances]);
        let road_here = road.at(speed_mps, f_hz, &mut comps, !by_form, su, gamma_here);
        // The in-phase unit input: the inertance, and the one road component of a one-line road.
        if spectra || single_line {
            combine(&phase, &mut in_phase);
        }
        let (iz, ith) = (in_phase[0] * -w2, in_phase[1] * -w2);
        let roll_inertance = (spectra && roll).then(|| {
            for (w, u) in inputs.iter_mut().enumerate() {
                let sign = if system.wheels[w].track == Track::Right {
                    -1.0
                } else {
                    1.0
                };
                *u = Some(phase[w].unwrap_or(Complex64::ONE) * sign);
            }
            combine(&inputs, &mut r);
            r[2] * -w2
        });
        let Some(su) = road_here else {
            if spectra {
                each(&PointResponse {
                    vertical_inertance: iz,
                    pitch_inertance: ith,
                    roll_inertance,
                    road_input: None,
                    vertical_psd: None,
                    pitch_psd: None,
                    roll_psd: None,
                });
            }
            previous = None;
            continue;
        };
        // Each line's receptance: the wheels on it driven with their delays, summed once, so
        // that a component is a combination of lines, not of wheels.
        if !single_line && mirror.is_none() {
            for (on_line, out) in wheels_of_line.iter().zip(by_line.chunks_exact_mut(n)) {
                let on_line = on_line.iter().map(|&w| (phase[w], &h[w * n..(w + 1) * n]));
                sum_into(on_line, out);
            }
        }
        g.fill(0.0);
        if let Some((m, pairs)) = mirror {
            let (sym, anti) = m.at(p);
            let at = Pairs {
                sym,
                anti,
                pairs,
                s: &comps.s,
                lines,
                phase: &phase,
                tyre,
                w2,
                wk2: model.wk2[p],
                we2: model.we2[p],
            };
            at.outputs(system, &layout, seat, &mut g);
        } else if by_form {
            let at = Lines {
                by_line: &by_line,
                n,
                s: &comps.s,
                real,
                line_of_wheel: &road.line_of_wheel,
                phase: &phase,
                tyre,
                w2,
                wk2: model.wk2[p],
                we2: model.we2[p],
            };
            at.outputs(lines, system, &layout, seat, &mut by_dof, &mut g);
        }
        let components = if by_form { 0 } else { comps.count };
        for k in 0..components {
            let s = comps.weight[k];
            if s == 0.0 {
                continue;
            }
            let response: &[Complex64] = if single_line {
                &in_phase
            } else {
                for w in 0..wheels {
                    let c = comps.coef[k][road.line_of_wheel[w]];
                    inputs[w] = match (phase[w], c) {
                        (None, c) => c,
                        (Some(ph), c) => Some(times(ph, c)),
                    };
                }
                let coef = &comps.coef[k][..by_line.len() / n];
                sum_into(coef.iter().copied().zip(by_line.chunks_exact(n)), &mut r);
                &r
            };
            let az = response[0] * -w2;
            let ath = response[1] * -w2;
            g[Layout::VERTICAL] += az.norm_sqr() * s;
            g[Layout::PITCH] += ath.norm_sqr() * s;
            let mut seat_acc = az + ath * seat.x_m;
            if roll {
                let aph = response[2] * -w2;
                g[Layout::ROLL] += aph.norm_sqr() * s;
                g[Layout::WEIGHTED_ROLL] += model.we2[p] * aph.norm_sqr() * s;
                if seat.y_m != 0.0 {
                    seat_acc += aph * seat.y_m;
                }
            }
            g[Layout::WEIGHTED_SEAT] += model.wk2[p] * seat_acc.norm_sqr() * s;
            g[Layout::WEIGHTED_PITCH] += model.we2[p] * ath.norm_sqr() * s;
            for (w, wheel) in system.wheels.iter().enumerate() {
                let u = if single_line { phase[w] } else { inputs[w] };
                let zu = response[wheel.dof];
                let relative = match u {
                    None => 1.0 - zu,
                    Some(u) => u - zu,
                };
                g[layout.force(w)] += (tyre[w] * relative).norm_sqr() * s;
                let mut travel = Complex64::ZERO;
                for (i, &(dof, coef)) in wheel.travel.iter().enumerate() {
                    travel = if i == 0 {
                        response[dof] * coef
                    } else if coef == -1.0 {
                        travel - response[dof]
                    } else {
                        travel + response[dof] * coef
                    };
                }
                g[layout.travel(w)] += travel.norm_sqr() * s;
            }
        }
        if spectra {
            each(&PointResponse {
                vertical_inertance: iz,
                pitch_inertance: ith,
                roll_inertance,
                road_input: Some(su),
                vertical_psd: Some(g[Layout::VERTICAL]),
                pitch_psd: Some(g[Layout::PITCH]),
                roll_psd: roll.then_some(g[Layout::ROLL]),
            });
        }
        if let Some((f0, g0)) = &previous {
            for ((area, g0), g) in area.iter_mut().zip(g0).zip(&g) {
                *area += 0.5 * (f_hz - f0) * (g0 + g);
            }
        }
        if covered == 0 {
            first = f_hz;
        }
        last = f_hz;
        covered += 1;
        match &mut previous {
            Some((f0, g0)) => {
                *f0 = f_hz;
                g0.copy_from_slice(&g);
            }
            None => previous = Some((f_hz, g.clone())),
        }
    }
    let mut out = SpeedFigures {
        covered_band_hz: (covered > 0).then_some([first, last]),
        vertical_acceleration_rms_m_s2: None,
        pitch_acceleration_rms_rad_s2: None,
        roll_acceleration_rms_rad_s2: None,
        comfort: None,
        tyre_load: None,
        suspension_travel_rms_m: None,
    };
    if covered < 2 {
        return out;
    }
    let rms: Vec<f64> = area.iter().map(|a| a.sqrt()).collect();
    out.vertical_acceleration_rms_m_s2 = Some(rms[Layout::VERTICAL]);
    out.pitch_acceleration_rms_rad_s2 = Some(rms[Layout::PITCH]);
    let axles = system.kind == Kind::Axles;
    if roll {
        out.roll_acceleration_rms_rad_s2 = Some(rms[Layout::ROLL]);
    }
    out.comfort = Some(if roll {
        ComfortFigures::with_roll(
            seat,
            rms[Layout::WEIGHTED_SEAT],
            rms[Layout::WEIGHTED_PITCH],
            rms[Layout::WEIGHTED_ROLL],
        )
    } else {
        ComfortFigures::new(
            seat.x_m,
            rms[Layout::WEIGHTED_SEAT],
            rms[Layout::WEIGHTED_PITCH],
        )
    });
    out.tyre_load = Some(TyreLoad(
        system
            .wheels
            .iter()
            .enumerate()
            .map(|(w, wheel)| {
                let load = AxleLoad::new(rms[layout.force(w)], wheel.static_load_n);
                (
                    wheel.name.clone(),
                    if axles { load.with_road_stress() } else { load },
                )
            })
            .collect(),
    ));
    out.suspension_travel_rms_m = Some(SuspensionTravel(
        system
            .wheels
            .iter()
            .enumerate()
            .map(|(w, wheel)| (wheel.name.clone(), rms[layout.travel(w)]))
            .collect(),
    ));
    out
}
