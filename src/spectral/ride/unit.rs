//! The vehicle at one grid point for a unit road input: each wheel's delayed phase, the roll
//! inertance, and the integrands of one road component of weight 1 (the ride figures' factors).

use super::model::PHASE_RESTART;
use super::{sum_into, FrequencyModel, Layout, Seat};
use crate::spectral::vehicle::{Kind, Track};
use num_complex::Complex64;
use std::f64::consts::PI;

/// Each wheel's phase e^(-i omega d_w / V) at the points of a grid, in order.
pub(super) struct Phases<'m> {
    model: &'m FrequencyModel,
    /// Each wheel's delay d_w / V.
    delays: Vec<f64>,
    /// A vehicle on axles on an equally spaced grid: each delay's rotation from one point to the
    /// next. The half-car finds every phase from its frequency (its answers are the golden files').
    rotation: Option<Vec<Complex64>>,
    /// `None`: exactly 1 (a wheel at the front axle).
    phase: Vec<Option<Complex64>>,
}

impl<'m> Phases<'m> {
    pub(super) fn new(model: &'m FrequencyModel, speed_mps: f64) -> Self {
        let system = &model.system;
        let delays: Vec<f64> = system
            .wheels
            .iter()
            .map(|w| w.behind_front_m / speed_mps)
            .collect();
        let rotation = model
            .step_hz
            .filter(|_| system.kind == Kind::Axles)
            .map(|step| {
                delays
                    .iter()
                    .map(|d| Complex64::from_polar(1.0, -2.0 * PI * step * d))
                    .collect()
            });
        Self {
            model,
            delays,
            rotation,
            phase: vec![None; system.wheels.len()],
        }
    }

    /// The phases at point `p` (angular frequency `omega`), the points taken in order; the
    /// phases shared by wheels at the same distance (an axle's).
    pub(super) fn at(&mut self, p: usize, omega: f64) -> &[Option<Complex64>] {
        let wheels = &self.model.system.wheels;
        let carried = self.rotation.as_ref().filter(|_| p % PHASE_RESTART != 0);
        let (phase, delays) = (&mut self.phase, &self.delays);
        for w in 0..wheels.len() {
            phase[w] = if wheels[w].behind_front_m == 0.0 {
                None
            } else if w > 0 && delays[w] == delays[w - 1] {
                phase[w - 1]
            } else if let (Some(rot), Some(ph)) = (carried, phase[w]) {
                Some(ph * rot[w])
            } else {
                Some(Complex64::from_polar(1.0, -omega * delays[w]))
            };
        }
        &self.phase
    }
}

/// The integrands of one road component of weight 1 at point `p` (in `layout`'s places): the
/// body's, the weighted seat's and pitch's, each tyre force's and each travel's squared
/// magnitude for the DOFs' receptance `response`, each wheel driven by `u(w)` (`None`: exactly
/// 1). The PSDs of a component of weight s are these times s, each product as the sum takes it.
#[allow(clippy::too_many_arguments)]
pub(super) fn unit_factors(
    model: &FrequencyModel,
    layout: &Layout,
    seat: Seat,
    p: usize,
    w2: f64,
    response: &[Complex64],
    u: impl Fn(usize) -> Option<Complex64>,
    out: &mut [f64],
) {
    let system = &model.system;
    let tyre = &model.tyre[p * layout.wheels..(p + 1) * layout.wheels];
    let az = response[0] * -w2;
    let ath = response[1] * -w2;
    out[Layout::VERTICAL] = az.norm_sqr();
    out[Layout::PITCH] = ath.norm_sqr();
    let mut seat_acc = az + ath * seat.x_m;
    if system.roll {
        let aph = response[2] * -w2;
        out[Layout::ROLL] = aph.norm_sqr();
        out[Layout::WEIGHTED_ROLL] = model.we2[p] * aph.norm_sqr();
        if seat.y_m != 0.0 {
            seat_acc += aph * seat.y_m;
        }
    }
    out[Layout::WEIGHTED_SEAT] = model.wk2[p] * seat_acc.norm_sqr();
    out[Layout::WEIGHTED_PITCH] = model.we2[p] * ath.norm_sqr();
    for (w, wheel) in system.wheels.iter().enumerate() {
        let zu = response[wheel.dof];
        let relative = match u(w) {
            None => 1.0 - zu,
            Some(u) => u - zu,
        };
        out[layout.force(w)] = (tyre[w] * relative).norm_sqr();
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
        out[layout.travel(w)] = travel.norm_sqr();
    }
}

/// `g += unit * s` for each integrand (the roll's only where the model rolls).
pub(super) fn add_scaled(g: &mut [f64], unit: &[f64], s: f64, roll: bool) {
    for (k, (g, &c)) in g.iter_mut().zip(unit).enumerate() {
        if roll || (k != Layout::ROLL && k != Layout::WEIGHTED_ROLL) {
            *g += c * s;
        }
    }
}

/// The roll inertance at point `p` for the anti-phase unit input (left +1, right -1, each wheel
/// delayed by `phase`): the receptance of every DOF into `out`, `inputs` as scratch.
pub(super) fn roll_inertance(
    model: &FrequencyModel,
    p: usize,
    w2: f64,
    phase: &[Option<Complex64>],
    inputs: &mut [Option<Complex64>],
    out: &mut [Complex64],
) -> Complex64 {
    let system = &model.system;
    let (n, wheels) = (system.n(), system.wheels.len());
    for (w, u) in inputs.iter_mut().enumerate() {
        let sign = if system.wheels[w].track == Track::Right {
            -1.0
        } else {
            1.0
        };
        *u = Some(phase[w].unwrap_or(Complex64::ONE) * sign);
    }
    let h = &model.h[p * wheels * n..(p + 1) * wheels * n];
    sum_into(inputs.iter().copied().zip(h.chunks_exact(n)), out);
    out[2] * -w2
}
