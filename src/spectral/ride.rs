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
//! half-car keeps the components and their bits. On a road of one line (one component, of
//! weight S_u) each output's PSD is the vehicle's own factor times S_u, the factors found once a
//! speed (`one_line`). Every RMS is the sqrt of the
//! trapezoid integral over the covered grid points (the whole grid on a model road, the measured
//! PSD's resolved bins times V on a profile: never extrapolated).

use super::comfort::ComfortFigures;
use super::roadholding::{SuspensionTravel, TyreLoad};
use super::vehicle::Kind;
use integrals::{figures, Trapezoid};
use lines::Lines;
pub use model::{FrequencyModel, SpeedSpectra, KEPT_SPECTRA_POINTS};
use num_complex::Complex64;
pub use one_line::SpeedFactors;
use one_line::{one_line, vehicle_factors};
use pairs::Pairs;
pub use road::RoadInput;
use road::{Components, InputKind};
use std::f64::consts::PI;
use unit::{add_scaled, roll_inertance, unit_factors, Phases};

mod integrals;
mod lines;
mod model;
mod one_line;
mod pairs;
mod road;
mod unit;

/// Most lines (distinct wheel paths or lateral positions) a road can drive.
pub const MAX_LINES: usize = 10;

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

impl PointResponse {
    /// The inertances at a point, and the road's S_u there with the PSDs among the integrands
    /// `g` where the road covers it (`None` otherwise).
    fn new(
        (vertical_inertance, pitch_inertance, roll_inertance): (
            Complex64,
            Complex64,
            Option<Complex64>,
        ),
        covered: Option<(f64, &[f64])>,
        rolls: bool,
    ) -> Self {
        Self {
            vertical_inertance,
            pitch_inertance,
            roll_inertance,
            road_input: covered.map(|(su, _)| su),
            vertical_psd: covered.map(|(_, g)| g[Layout::VERTICAL]),
            pitch_psd: covered.map(|(_, g)| g[Layout::PITCH]),
            roll_psd: covered.filter(|_| rolls).map(|(_, g)| g[Layout::ROLL]),
        }
    }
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
///
/// On a road of one line (a half-car's, or one measured track) the road is one component of
/// weight S_u, so every integrand at a point is the vehicle's own factor ([`unit_factors`], at
/// this speed and seat) times S_u: the factors are found once for the speed ([`one_line`]; kept
/// with the model for a listed speed) and a point costs its S_u and the products, the same bits
/// as forming each product at the point.
pub fn speed_figures(
    model: &FrequencyModel,
    road: &RoadInput,
    speed_kmh: f64,
    seat: Seat,
    spectra: bool,
    mut each: impl FnMut(&PointResponse),
) -> SpeedFigures {
    if road.line_y.len() == 1 {
        let factors = if spectra {
            model.factors_at(speed_kmh, seat, || vehicle_factors(model, speed_kmh, seat))
        } else {
            std::sync::Arc::new(vehicle_factors(model, speed_kmh, seat))
        };
        return one_line(model, road, speed_kmh, seat, &factors, spectra, each);
    }
    let system = &model.system;
    let n = system.n();
    let wheels = system.wheels.len();
    let roll = system.roll;
    let layout = Layout { wheels };
    let speed_mps = speed_kmh / 3.6;
    let mut phases = Phases::new(model, speed_mps);
    let mut g = vec![0.0; layout.len()];
    let mut unit = vec![0.0; layout.len()];
    let mut sum = Trapezoid::new(layout.len());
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
    let by_form = system.kind == Kind::Axles;
    let lines = road.line_y.len();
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
        let phase = phases.at(p, omega);
        let h = &model.h[p * wheels * n..(p + 1) * wheels * n];
        let tyre = &model.tyre[p * wheels..(p + 1) * wheels];
        // The receptance of every DOF to the wheels driven by `inputs`, into `out`.
        let combine = |inputs: &[Option<Complex64>], out: &mut [Complex64]| {
            sum_into(inputs.iter().copied().zip(h.chunks_exact(n)), out)
        };
        let su = model_su.and_then(|(factors, v)| {
            let (f, a) = factors.get(p)?;
            (*f == f_hz).then_some(a * v)
        });
        let gamma_here = coherence
            .as_ref()
            .map(|c| &c[p * distances..(p + 1) * distances]);
        let road_here = road.at(speed_mps, f_hz, &mut comps, !by_form, su, gamma_here);
        // The in-phase unit input: the inertance.
        if spectra {
            combine(phase, &mut in_phase);
        }
        let inertance = (
            in_phase[0] * -w2,
            in_phase[1] * -w2,
            (spectra && roll).then(|| roll_inertance(model, p, w2, phase, &mut inputs, &mut r)),
        );
        let Some(su) = road_here else {
            if spectra {
                each(&PointResponse::new(inertance, None, roll));
            }
            sum.gap();
            continue;
        };
        // Each line's receptance: the wheels on it driven with their delays, summed once, so
        // that a component is a combination of lines, not of wheels.
        if mirror.is_none() {
            for (on_line, out) in road.wheels_of_line.iter().zip(by_line.chunks_exact_mut(n)) {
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
                phase,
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
                phase,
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
            for w in 0..wheels {
                let c = comps.coef[k][road.line_of_wheel[w]];
                inputs[w] = match (phase[w], c) {
                    (None, c) => c,
                    (Some(ph), c) => Some(times(ph, c)),
                };
            }
            let coef = &comps.coef[k][..by_line.len() / n];
            sum_into(coef.iter().copied().zip(by_line.chunks_exact(n)), &mut r);
            unit_factors(model, &layout, seat, p, w2, &r, |w| inputs[w], &mut unit);
            add_scaled(&mut g, &unit, s, roll);
        }
        if spectra {
            each(&PointResponse::new(inertance, Some((su, &g)), roll));
        }
        sum.add(f_hz, &g);
    }
    figures(system, &layout, seat, &sum)
}
