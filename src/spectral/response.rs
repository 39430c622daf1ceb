//! Frequency response of a vehicle with its wheels' delays, and its ride response to a road.
//!
//! The front wheel sees u_f = U(omega), the rear u_r = U(omega) e^(-i omega T) with T = L/V. The
//! receptance H solves (K - omega^2 M + i omega C) H = [0, 0, k_tf + i omega c_tf,
//! (k_tr + i omega c_tr) e^(-i omega T)]; the inertance is -omega^2 H. On a road of one-sided
//! displacement PSD G_d(n) the input at speed V is S_u(f) = G_d(f/V) / V (m^2/Hz), and the body's
//! acceleration PSDs are |I|^2 S_u.

use super::comfort::Comfort;
use super::comfort::ComfortFigures;
pub use super::grid::{FrequencyGrid, Scale, MAX_FREQUENCY_HZ, MAX_POINTS, MIN_FREQUENCY_HZ};
use super::iso8608;
use super::kept::Kept;
use super::psd::RoadPsd;
use super::ride::{self, FrequencyModel, RoadInput, SpeedFigures};
use super::roadholding::{SuspensionTravel, TyreLoad};
pub use super::speeds::{Speeds, DEFAULT_SPEEDS_KMH, MAX_SPEEDS, MAX_SPEED_KMH, MIN_SPEED_KMH};
pub use super::tracks::TwoTracks;
use super::vehicle::{Model, System};
use super::{positive, InvalidInput};
use nalgebra::{DMatrix, DVector};
use num_complex::Complex64;
use serde::Serialize;
use std::f64::consts::PI;
use utoipa::ToSchema;

/// Largest G_d(n0) of a model road (m^3): about four times class H's geometric mean.
pub const MAX_GD_N0_M3: f64 = 1.0;
/// Largest waviness w of a model road.
pub const MAX_WAVINESS: f64 = 10.0;

/// The road a response is computed on.
#[derive(Debug, Clone, Copy)]
pub enum Road<'a> {
    /// No road: inertance only.
    None,
    /// The ISO 8608 model G_d(n) = G_d(n0) (n/n0)^(-w) at every frequency.
    Model { gd_n0_m3: f64, waviness: f64 },
    /// A measured PSD, interpolated log-log within its resolved band and not extrapolated.
    Measured(&'a RoadPsd),
    /// Two measured tracks (left, right) with their cross-spectrum, for a vehicle on axles.
    TwoTracks(&'a TwoTracks),
}

impl Road<'_> {
    /// The model road of an ISO 8608 class (its geometric-mean G_d(n0), w = 2).
    pub fn iso_class(name: &str) -> Result<Road<'static>, InvalidInput> {
        let c = iso8608::class_by_name(name).ok_or_else(|| {
            InvalidInput::new(
                "road.iso_class",
                name,
                "must be one of A, B, C, D, E, F, G, H",
            )
        })?;
        Ok(Road::Model {
            gd_n0_m3: c.geometric_mean_m3,
            waviness: iso8608::ISO_WAVINESS,
        })
    }

    /// A model road, checked.
    ///
    /// # Errors
    /// `road.gd_n0_m3` not in (0, [`MAX_GD_N0_M3`]], `road.waviness` not in (0, [`MAX_WAVINESS`]].
    pub fn model(gd_n0_m3: f64, waviness: f64) -> Result<Road<'static>, InvalidInput> {
        positive("road.gd_n0_m3", gd_n0_m3)?;
        positive("road.waviness", waviness)?;
        if waviness > MAX_WAVINESS {
            return Err(InvalidInput::new(
                "road.waviness",
                waviness,
                "must be at most 10",
            ));
        }
        if gd_n0_m3 > MAX_GD_N0_M3 {
            return Err(InvalidInput::new(
                "road.gd_n0_m3",
                gd_n0_m3,
                format!("must be from 0e0 to {MAX_GD_N0_M3:e}"),
            ));
        }
        Ok(Road::Model { gd_n0_m3, waviness })
    }
}

/// A complex spectrum as magnitude and phase (degrees) per frequency.
#[derive(Debug, Clone, PartialEq, Serialize, ToSchema)]
pub struct Spectrum {
    pub magnitude: Vec<f64>,
    pub phase_deg: Vec<f64>,
}

/// The response at one speed.
#[derive(Debug, Clone, PartialEq, Serialize, ToSchema)]
pub struct SpeedResponse {
    pub speed_kmh: f64,
    pub speed_mps: f64,
    /// T = L / V (s), L front axle to rear axle.
    pub axle_delay_s: f64,
    // The grid and the vehicle's spectra below are the vehicle's alone, the same for every road:
    // shared by the reports of a kept model ([`Kept`]).
    #[schema(value_type = Vec<f64>)]
    pub frequency_hz: Kept<Vec<f64>>,
    /// Body heave acceleration at the CG per unit in-phase input at the front axle ((m/s^2)/m).
    #[schema(value_type = Spectrum)]
    pub vertical_inertance: Kept<Spectrum>,
    /// Body pitch acceleration per unit in-phase input at the front axle ((rad/s^2)/m).
    #[schema(value_type = Spectrum)]
    pub pitch_inertance: Kept<Spectrum>,
    /// Body roll acceleration per unit anti-phase input (left +1, right -1) at the front axle
    /// ((rad/s^2)/m); vehicles on axles only.
    #[serde(skip_serializing_if = "Option::is_none")]
    #[schema(value_type = Option<Spectrum>)]
    pub roll_inertance: Option<Kept<Spectrum>>,
    /// S_u(f) = G_d(f/V)/V (m^2/Hz; on two tracks the mean of theirs); `null` without a road,
    /// and outside the covered band.
    pub road_input_psd_m2_hz: Option<Vec<Option<f64>>>,
    /// The heave acceleration PSD on the road ((m/s^2)^2/Hz): |I_z|^2 S_u on one wheel path.
    pub vertical_acceleration_psd: Option<Vec<Option<f64>>>,
    /// The pitch acceleration PSD on the road ((rad/s^2)^2/Hz).
    pub pitch_acceleration_psd: Option<Vec<Option<f64>>>,
    /// The roll acceleration PSD on the road ((rad/s^2)^2/Hz); vehicles on axles only.
    #[serde(skip_serializing_if = "Option::is_none")]
    #[schema(value_type = Option<Vec<Option<f64>>>)]
    pub roll_acceleration_psd: Option<Option<Vec<Option<f64>>>>,
    /// sqrt of the trapezoid integral of the vertical PSD over the covered grid points.
    pub vertical_acceleration_rms_m_s2: Option<f64>,
    pub pitch_acceleration_rms_rad_s2: Option<f64>,
    /// Vehicles on axles only.
    #[serde(skip_serializing_if = "Option::is_none")]
    #[schema(value_type = Option<f64>)]
    pub roll_acceleration_rms_rad_s2: Option<Option<f64>>,
    /// The grid band where the road input is known: all of it for a model road, the measured PSD's
    /// resolved bins times V for a profile; `null` without a road or when no grid point is covered.
    pub covered_band_hz: Option<[f64; 2]>,
    /// ISO 2631-1 comfort at the seat point, over the covered band; `null` where the RMS values are.
    pub comfort: Option<ComfortFigures>,
    /// Dynamic tyre force, static load, DLC and contact-loss probability per wheel (`front`,
    /// `rear` for the half-car; `axle_1_left`, ... with the road stress factor on axles); `null`
    /// where the RMS values are.
    pub tyre_load: Option<TyreLoad>,
    /// RMS suspension travel per wheel (m); `null` where the RMS values are.
    pub suspension_travel_rms_m: Option<SuspensionTravel>,
    /// The vehicle driven along the profile at this speed (ISO 2631-1 time-domain figures, peaks,
    /// tyre force and contact loss), when the analysis asks for `time_domain`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub time_domain: Option<crate::spectral::time::TimeDomain>,
}

/// The receptance of every DOF of `system` at `omega` (rad/s) for the wheel inputs `u` (one per
/// wheel), by a direct solve of (K - omega^2 M + i omega C) H = sum_w e_w (k_t + i omega c_t) u_w.
/// NaN for a singular dynamic stiffness, never a panic.
pub fn receptance(system: &System, omega: f64, u: &[Complex64]) -> Vec<Complex64> {
    let n = system.n();
    let a = DMatrix::<Complex64>::from_fn(n, n, |i, j| {
        let m = if i == j { system.mass[i] } else { 0.0 };
        Complex64::new(
            system.stiffness[(i, j)] - omega * omega * m,
            omega * system.damping[(i, j)],
        )
    });
    let mut rhs = DVector::<Complex64>::zeros(n);
    for (w, u) in system.wheels.iter().zip(u) {
        rhs[w.dof] += Complex64::new(w.tyre_stiffness_n_m, omega * w.tyre_damping_n_s_m) * u;
    }
    a.lu()
        .solve(&rhs)
        .map(|h| h.iter().copied().collect())
        .unwrap_or_else(|| vec![Complex64::new(f64::NAN, f64::NAN); n])
}

/// (vertical, pitch) inertance at `f_hz` for an in-phase unit input delayed to each wheel at
/// `speed_mps`.
pub fn inertance(system: &System, speed_mps: f64, f_hz: f64) -> (Complex64, Complex64) {
    let omega = 2.0 * PI * f_hz;
    let u: Vec<Complex64> = system
        .wheels
        .iter()
        .map(|w| Complex64::from_polar(1.0, -omega * w.behind_front_m / speed_mps))
        .collect();
    let h = receptance(system, omega, &u);
    (h[0] * -(omega * omega), h[1] * -(omega * omega))
}

/// The bins of a measured PSD inside its resolved band: (first index, last index).
pub(crate) fn resolved_bins(psd: &RoadPsd) -> Option<(usize, usize)> {
    let [lo, hi] = psd.resolved_band_cpm;
    let n = &psd.spatial_frequency_cpm;
    let first = n.iter().position(|&x| x >= lo && x > 0.0)?;
    let last = n.iter().rposition(|&x| x <= hi)?;
    (last > first).then_some((first, last))
}

/// G_d at spatial frequency `n`, log-log between the two neighbouring bins (linear where a bin is
/// zero); `None` outside the resolved bins.
pub fn interpolate_psd(psd: &RoadPsd, n: f64) -> Option<f64> {
    interpolate_within(psd, resolved_bins(psd)?, n)
}

/// [`interpolate_psd`] with the resolved bins already found.
pub(crate) fn interpolate_within(psd: &RoadPsd, bins: (usize, usize), n: f64) -> Option<f64> {
    interpolate_bins(&psd.spatial_frequency_cpm, &psd.gd_m3, bins, n).map(|(g, _)| g)
}

/// `values` at `n`, log-log between the two neighbouring bins of `freqs` (uniform bins from 0),
/// and the lower bin's index; `None` outside the bins `first..=last`.
pub(crate) fn interpolate_bins(
    freqs: &[f64],
    values: &[f64],
    (first, last): (usize, usize),
    n: f64,
) -> Option<(f64, usize)> {
    let j = bin_below(freqs, (first, last), n)?;
    let (n0, n1, g0, g1) = (freqs[j], freqs[j + 1], values[j], values[j + 1]);
    Some((log_log(n, (n0, g0), (n1, g1)), j))
}

/// The natural logs of `xs` over the bins `first..=last`, for reading a PSD at many spatial
/// frequencies with [`interpolate_logged`] (the logs a read would take, taken once).
pub(crate) fn logs_within(xs: &[f64], (first, last): (usize, usize)) -> Vec<f64> {
    xs[first..=last].iter().map(|x| x.ln()).collect()
}

/// The lower bin of the two around `n` among `first..=last` of `freqs` (uniform bins from 0);
/// `None` outside them.
pub(crate) fn bin_below(freqs: &[f64], (first, last): (usize, usize), n: f64) -> Option<usize> {
    if !(n >= freqs[first] && n <= freqs[last]) {
        return None;
    }
    let df = freqs[1] - freqs[0];
    // n / df is at least 0 here, so the truncation of `as` is its floor (without the call to
    // libm's `floor` that x86-64's baseline, with no rounding instruction, compiles `floor` to).
    Some(((n / df) as usize).clamp(first, last - 1))
}

/// [`interpolate_bins`]'s value between bins `j` and `j + 1` of `freqs`, with `ln_n` = ln(n) and
/// the logs of the bins and values from [`logs_within`] over bins from `first`: the same
/// arithmetic on the same logs, so the same bits.
#[allow(clippy::too_many_arguments)]
pub(crate) fn interpolate_logged(
    freqs: &[f64],
    values: &[f64],
    ln_freqs: &[f64],
    ln_values: &[f64],
    first: usize,
    j: usize,
    n: f64,
    ln_n: f64,
) -> f64 {
    let (n0, n1, g0, g1) = (freqs[j], freqs[j + 1], values[j], values[j + 1]);
    if g0 > 0.0 && g1 > 0.0 {
        let (a0, a1) = (ln_freqs[j - first], ln_freqs[j + 1 - first]);
        let (b0, b1) = (ln_values[j - first], ln_values[j + 1 - first]);
        let t = (ln_n - a0) / (a1 - a0);
        (b0 + t * (b1 - b0)).exp()
    } else {
        g0 + (n - n0) / (n1 - n0) * (g1 - g0)
    }
}

/// `g` at `n` on the straight line through two points in log-log axes (a power law between
/// them); linear where a value is zero. Differences of logs, not logs of ratios: `g1 / g0`
/// overflows when `g0` is subnormal.
fn log_log(n: f64, (n0, g0): (f64, f64), (n1, g1): (f64, f64)) -> f64 {
    if g0 > 0.0 && g1 > 0.0 {
        let t = (n.ln() - n0.ln()) / (n1.ln() - n0.ln());
        (g0.ln() + t * (g1.ln() - g0.ln())).exp()
    } else {
        g0 + (n - n0) / (n1 - n0) * (g1 - g0)
    }
}

/// The response at one speed on the given frequencies, the seat at the CG (see [`responses`]
/// for another seat). The vehicle and speed are taken as they are; [`responses`] checks them.
pub fn speed_response(v: &Model, speed_kmh: f64, freqs: &[f64], road: &Road) -> SpeedResponse {
    let model = FrequencyModel::new(v.system(), freqs);
    response_on(
        &model,
        &RoadInput::new(road, model.system()),
        speed_kmh,
        &Comfort::default(),
    )
}

/// The response at one speed on a solved model: the figures of [`ride::speed_figures`] (the
/// same a sweep row takes) with the spectra it passes by.
fn response_on(
    model: &FrequencyModel,
    road: &RoadInput,
    speed_kmh: f64,
    comfort: &Comfort,
) -> SpeedResponse {
    let speed_mps = speed_kmh / 3.6;
    let points = model.frequencies().count();
    let rolls = model.system().roll;
    let mut iz = Vec::with_capacity(points);
    let mut ith = Vec::with_capacity(points);
    let mut iph = Vec::with_capacity(if rolls { points } else { 0 });
    let mut su = Vec::with_capacity(points);
    let (mut gz, mut gth, mut gph) = (
        Vec::with_capacity(points),
        Vec::with_capacity(points),
        Vec::with_capacity(points),
    );
    let figures = ride::speed_figures(model, road, speed_kmh, comfort.seat(), true, |p| {
        iz.push(p.vertical_inertance);
        ith.push(p.pitch_inertance);
        if let Some(r) = p.roll_inertance {
            iph.push(r);
        }
        su.push(p.road_input);
        gz.push(p.vertical_psd);
        gth.push(p.pitch_psd);
        gph.push(p.roll_psd);
    });
    let spectrum = |xs: &[Complex64]| Spectrum {
        magnitude: xs.iter().map(|x| x.norm()).collect(),
        phase_deg: xs.iter().map(|x| x.arg().to_degrees()).collect(),
    };
    // The same vehicle at the same speed: the same spectra, whatever the road.
    let spectra = model.spectra_at(speed_kmh, || {
        (spectrum(&iz), spectrum(&ith), rolls.then(|| spectrum(&iph)))
    });
    let with_road = !road.is_none();
    let SpeedFigures {
        covered_band_hz,
        vertical_acceleration_rms_m_s2,
        pitch_acceleration_rms_rad_s2,
        roll_acceleration_rms_rad_s2,
        comfort,
        tyre_load,
        suspension_travel_rms_m,
    } = figures;
    SpeedResponse {
        speed_kmh,
        speed_mps,
        axle_delay_s: model.wheelbase_m() / speed_mps,
        frequency_hz: model.grid().clone(),
        vertical_inertance: spectra.vertical.clone(),
        pitch_inertance: spectra.pitch.clone(),
        roll_inertance: spectra.roll.clone(),
        vertical_acceleration_psd: with_road.then_some(gz),
        pitch_acceleration_psd: with_road.then_some(gth),
        roll_acceleration_psd: rolls.then(|| with_road.then_some(gph)),
        road_input_psd_m2_hz: with_road.then_some(su),
        vertical_acceleration_rms_m_s2,
        pitch_acceleration_rms_rad_s2,
        roll_acceleration_rms_rad_s2: rolls.then_some(roll_acceleration_rms_rad_s2),
        covered_band_hz,
        comfort,
        tyre_load,
        suspension_travel_rms_m,
        time_domain: None,
    }
}

/// The responses at every speed with the seat of `comfort` (every input is checked when it is
/// made).
pub fn responses(
    v: &Model,
    speeds: &Speeds,
    grid: &FrequencyGrid,
    road: &Road,
    comfort: &Comfort,
) -> Vec<SpeedResponse> {
    let model = FrequencyModel::new(v.system(), &grid.frequencies());
    responses_on(&model, speeds.kmh(), road, comfort)
}

/// The responses at `speeds_kmh` (checked by [`Speeds`] or a sweep's range) on a solved model.
pub fn responses_on(
    model: &FrequencyModel,
    speeds_kmh: &[f64],
    road: &Road,
    comfort: &Comfort,
) -> Vec<SpeedResponse> {
    let input = RoadInput::new(road, model.system());
    speeds_kmh
        .iter()
        .map(|&s| response_on(model, &input, s, comfort))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::log_log;
    use crate::close::assert_close;

    #[test]
    fn log_log_interpolation_follows_a_power_law_even_from_subnormal_values() {
        // g = 1e-6 n^-2 is a straight line in log-log axes: exact at any n between the points.
        let g = |n: f64| 1e-6 * n.powi(-2);
        for n in [0.11, 0.15, 0.2] {
            let got = log_log(n, (0.1, g(0.1)), (0.2, g(0.2)));
            assert_close(
                format_args!("{n}: {got} / {}", g(n)),
                got / g(n),
                1.0,
                0.0,
                1e-12,
            );
        }
        // From a subnormal value to a normal one, g1 / g0 would overflow to inf.
        let (g0, g1): (f64, f64) = (1e-310, 1.0);
        assert!((g1 / g0).is_infinite());
        let at_n0 = log_log(0.1, (0.1, g0), (0.2, g1));
        assert_close(format_args!("{at_n0} / g0"), at_n0 / g0, 1.0, 0.0, 1e-6);
        let mid = log_log(0.15, (0.1, g0), (0.2, g1));
        let t = (0.15f64.ln() - 0.1f64.ln()) / (0.2f64.ln() - 0.1f64.ln());
        let expected = 10f64.powf(-310.0 + t * 310.0);
        assert!(mid.is_finite(), "{mid} vs {expected}");
        assert_close(
            format_args!("{mid} / {expected}"),
            mid / expected,
            1.0,
            0.0,
            1e-6,
        );
        // A zero ends the log axis: linear.
        assert_close(
            "linear from a zero",
            log_log(0.15, (0.1, 0.0), (0.2, 2.0)),
            1.0,
            0.0,
            1e-12,
        );
    }
}
