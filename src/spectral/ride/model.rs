//! The speed-independent half of the ride response: the receptances of one vehicle on one
//! frequency grid.

use super::one_line::SpeedFactors;
use super::pairs::Mirror;
use super::Seat;
use crate::spectral::comfort::{WE, WK};
use crate::spectral::kept::Kept;
use crate::spectral::recent::Recent;
use crate::spectral::response::Spectrum;
use crate::spectral::vehicle::System;
use nalgebra::DMatrix;
use num_complex::Complex64;
use std::f64::consts::PI;
use std::sync::Arc;

/// Grid points times speeds of inertance spectra one model keeps: the 16 listed speeds at most
/// on the default 400-point grid, one speed on a 6 400-point grid, none on a finer one, and as
/// many speeds' (and seats') factors of a one-line road. With the spectra's JSON text and its
/// gzip and zstd codings, and the factors, about 440 bytes a point and speed (three spectra, two
/// series each, fourteen factors, a vehicle on two axles that rolls): at most about 2.8 MB a
/// model, 23 MB for the [`KEPT_MODELS`] kept.
///
/// [`KEPT_MODELS`]: crate::spectral::models::KEPT_MODELS
pub const KEPT_SPECTRA_POINTS: usize = 6_400;

/// A vehicle's inertance spectra at one speed: the vehicle's alone, the same for every road.
#[derive(Debug)]
pub struct SpeedSpectra {
    speed_bits: u64,
    pub vertical: Kept<Spectrum>,
    pub pitch: Kept<Spectrum>,
    /// Where the model rolls.
    pub roll: Option<Kept<Spectrum>>,
}

/// The spectra and the one-line factors of the last speeds asked of one model.
#[derive(Debug)]
struct PerSpeed {
    spectra: Recent<SpeedSpectra>,
    factors: Recent<SpeedFactors>,
}

/// The speed-independent half of the ride response of one vehicle on one frequency grid.
#[derive(Debug, Clone)]
pub struct FrequencyModel {
    pub(super) system: System,
    /// The grid, shared by the responses of every speed.
    pub(super) freqs: Kept<Vec<f64>>,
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
    /// At most [`KEPT_SPECTRA_POINTS`] / points speeds' spectra and factors (shared by the
    /// model's clones, which have its bits).
    per_speed: Arc<PerSpeed>,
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
            freqs: Kept::new(freqs.to_vec()),
            h,
            tyre,
            per_speed: {
                let speeds = KEPT_SPECTRA_POINTS / freqs.len().max(1);
                Arc::new(PerSpeed {
                    spectra: Recent::new(speeds),
                    factors: Recent::new(speeds),
                })
            },
        }
    }

    /// The grid's frequencies (Hz), as the responses hold them.
    pub fn grid(&self) -> &Kept<Vec<f64>> {
        &self.freqs
    }

    /// The inertance spectra at `speed_kmh`: the ones this model made before at the same speed
    /// (bit for bit), or `make`'s (`vertical`, `pitch`, `roll`), kept while the model keeps fewer
    /// than its share of [`KEPT_SPECTRA_POINTS`]. `make` must give the spectra of this model at
    /// this speed: a kept one stands for it.
    pub fn spectra_at(
        &self,
        speed_kmh: f64,
        make: impl FnOnce() -> (Spectrum, Spectrum, Option<Spectrum>),
    ) -> Arc<SpeedSpectra> {
        let speed_bits = speed_kmh.to_bits();
        let new = || {
            let (vertical, pitch, roll) = make();
            SpeedSpectra {
                speed_bits,
                vertical: Kept::new(vertical),
                pitch: Kept::new(pitch),
                roll: roll.map(Kept::new),
            }
        };
        self.per_speed
            .spectra
            .get_or_make(|s| s.speed_bits == speed_bits, new)
    }

    /// The factors of a road of one line at `speed_kmh` with the seat at `seat`
    /// ([`super::one_line`]): the ones this model made before for the same bits, or `make`'s,
    /// kept as the spectra are. `make` must give this model's factors for them.
    pub(crate) fn factors_at(
        &self,
        speed_kmh: f64,
        seat: Seat,
        make: impl FnOnce() -> SpeedFactors,
    ) -> Arc<SpeedFactors> {
        let key = (
            speed_kmh.to_bits(),
            [seat.x_m.to_bits(), seat.y_m.to_bits()],
        );
        self.per_speed
            .factors
            .get_or_make(|f| (f.speed_bits, f.seat_bits) == key, make)
    }

    /// How many speeds' spectra the model keeps, and how many speeds' (and seats') factors.
    #[cfg(test)]
    pub(crate) fn kept_speeds(&self) -> usize {
        self.per_speed.spectra.kept().len()
    }

    #[cfg(test)]
    pub(crate) fn kept_factors(&self) -> usize {
        self.per_speed.factors.kept().len()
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
