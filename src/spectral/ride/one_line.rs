//! The ride figures on a road of one line (a half-car's, or one measured track under a vehicle on
//! axles): one road component of weight S_u, so every integrand at a point is the vehicle's own
//! factor times S_u. The factors are the vehicle's alone at a speed and seat, found once
//! ([`vehicle_factors`]; kept with the model for a listed speed), and a point then costs its
//! S_u and one product an integrand: the same bits as forming each product at the point, since
//! each integrand is `0 + factor * S_u` either way.

use super::integrals::{figures, Trapezoid};
use super::unit::{add_scaled, roll_inertance, unit_factors, Phases};
use super::{sum_into, FrequencyModel, Layout, PointResponse, RoadInput, Seat, SpeedFigures};
use num_complex::Complex64;
use std::f64::consts::PI;

/// A vehicle's factors at one speed and seat on a road of one line, point by point: the
/// integrands of a unit road input ([`unit_factors`], [`Layout::len`] a point) and the
/// inertances the spectra take.
#[derive(Debug)]
pub struct SpeedFactors {
    pub(super) speed_bits: u64,
    pub(super) seat_bits: [u64; 2],
    factors: Vec<f64>,
    /// (heave, pitch, roll where the model rolls) inertance per point.
    inertance: Vec<(Complex64, Complex64, Option<Complex64>)>,
}

/// The factors of `model` at `speed_kmh` with the seat at `seat`, at every grid point: each
/// wheel driven by its delayed unit input, the receptance of every DOF combined once a point.
pub(crate) fn vehicle_factors(model: &FrequencyModel, speed_kmh: f64, seat: Seat) -> SpeedFactors {
    let system = &model.system;
    let n = system.n();
    let wheels = system.wheels.len();
    let layout = Layout { wheels };
    let width = layout.len();
    let points = model.freqs.len();
    let mut phases = Phases::new(model, speed_kmh / 3.6);
    let mut factors = vec![0.0; points * width];
    let mut inertance = Vec::with_capacity(points);
    let mut in_phase = vec![Complex64::ZERO; n];
    let mut anti = vec![Complex64::ZERO; n];
    let mut inputs: Vec<Option<Complex64>> = vec![None; wheels];
    for ((p, &f_hz), unit) in model
        .freqs
        .iter()
        .enumerate()
        .zip(factors.chunks_exact_mut(width))
    {
        let omega = 2.0 * PI * f_hz;
        let w2 = omega * omega;
        let phase = phases.at(p, omega);
        let h = &model.h[p * wheels * n..(p + 1) * wheels * n];
        sum_into(phase.iter().copied().zip(h.chunks_exact(n)), &mut in_phase);
        let roll = system
            .roll
            .then(|| roll_inertance(model, p, w2, phase, &mut inputs, &mut anti));
        inertance.push((in_phase[0] * -w2, in_phase[1] * -w2, roll));
        unit_factors(model, &layout, seat, p, w2, &in_phase, |w| phase[w], unit);
    }
    SpeedFactors {
        speed_bits: speed_kmh.to_bits(),
        seat_bits: [seat.x_m.to_bits(), seat.y_m.to_bits()],
        factors,
        inertance,
    }
}

/// [`super::speed_figures`] on a road of one line with the vehicle's `factors` at this speed
/// and seat.
pub(super) fn one_line(
    model: &FrequencyModel,
    road: &RoadInput,
    speed_kmh: f64,
    seat: Seat,
    factors: &SpeedFactors,
    spectra: bool,
    mut each: impl FnMut(&PointResponse),
) -> SpeedFigures {
    let system = &model.system;
    let roll = system.roll;
    let layout = Layout {
        wheels: system.wheels.len(),
    };
    let speed_mps = speed_kmh / 3.6;
    let mut comps = super::Components::new(1);
    let mut g = vec![0.0; layout.len()];
    let mut sum = Trapezoid::new(layout.len());
    for (p, (&f_hz, unit)) in model
        .freqs
        .iter()
        .zip(factors.factors.chunks_exact(layout.len()))
        .enumerate()
    {
        let inertance = factors.inertance[p];
        let Some(su) = road.at(speed_mps, f_hz, &mut comps, true, None, None) else {
            if spectra {
                each(&PointResponse::new(inertance, None, roll));
            }
            sum.gap();
            continue;
        };
        g.fill(0.0);
        // One component, of weight S_u (a zero weight adds nothing).
        let s = comps.weight[0];
        if s != 0.0 {
            add_scaled(&mut g, unit, s, roll);
        }
        if spectra {
            each(&PointResponse::new(inertance, Some((su, &g)), roll));
        }
        sum.add(f_hz, &g);
    }
    figures(system, &layout, seat, &sum)
}
