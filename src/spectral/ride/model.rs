//! The speed-independent half of the ride response: the receptances of one vehicle on one
//! frequency grid.

use super::pairs::Mirror;
use crate::spectral::comfort::{WE, WK};
use crate::spectral::vehicle::System;
use nalgebra::DMatrix;
use num_complex::Complex64;
use std::f64::consts::PI;

/// The speed-independent half of the ride response of one vehicle on one frequency grid.
#[derive(Debug, Clone)]
pub struct FrequencyModel {
    pub(super) system: System,
    pub(super) freqs: Vec<f64>,
    /// Receptance of every DOF to a unit input at each wheel: point p, wheel w, DOF j at
    /// `h[(p * wheels + w) * n + j]`.
    pub(super) h: Vec<Complex64>,
    /// Tyre impedances k_t + i omega c_t: point p, wheel w at `tyre[p * wheels + w]`.
    pub(super) tyre: Vec<Complex64>,
    /// |Wk|^2 and |We|^2 per point.
    pub(super) wk2: Vec<f64>,
    pub(super) we2: Vec<f64>,
    /// A vehicle symmetric about its centre line: its receptances by axle, in phase and in
    /// anti-phase, for the model road's pairs of lines.
    pub(super) mirror: Option<Mirror>,
    /// The step (Hz) of a grid equally spaced to rounding (every point within
    /// [`LINEAR_GRID_ULPS`] ulps of the highest frequency of f_0 + p step).
    pub(super) step_hz: Option<f64>,
}

/// How far (in ulps of the highest frequency) a point may sit from f_0 + p step for the grid to
/// count as equally spaced. A carried phase is the phase at f_0 + p step (from the last restart),
/// so it is off the point's own by at most 2 pi tau times that distance and the rotations'
/// rounding: about 1e-11 rad at 1 km/h on the default grid, where the figures are held to the
/// direct phases at 1e-13.
const LINEAR_GRID_ULPS: f64 = 16.0;

/// A vehicle on axles carries each delay's phase e^(-i omega tau) along an equally spaced grid
/// by one rotation a point, found afresh from its own frequency every this many points (the
/// rounding of the rotations then adds at most this many ulps).
pub(super) const PHASE_RESTART: usize = 32;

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
