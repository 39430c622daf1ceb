//! ISO 2631-1 time-domain figures of a weighted acceleration a_w(t) sampled every dt over the
//! run of duration T = n dt (SPEC §1.15).
//!
//! * a_w: the RMS, sqrt(sum a_k^2 / n).
//! * Running RMS with integration time tau (ISO 2631-1 6.3.2, ISO 8041-1 5.6.3):
//!   - linear (ISO 2631-1 eq. 2): sqrt(1/tau int_{t - tau}^{t} a_w^2), here the mean square of
//!     the last N = round(tau / dt) samples, with a_w = 0 before the record (the filter starts at
//!     rest);
//!   - exponential (ISO 2631-1 eq. 3): sqrt(1/tau int_{-inf}^{t} a_w^2(s) e^{(s - t)/tau} ds),
//!     the first-order low-pass m_k = e^{-dt/tau} m_{k-1} + (1 - e^{-dt/tau}) a_k^2 from m = 0
//!     (exact for a_w^2 held over each step).
//! * MTVV: the maximum of each running RMS.
//! * VDV = (sum a_k^4 dt)^(1/4) (m/s^1.75; ISO 2631-1 eq. 4).
//! * Crest factor max |a_w| / a_w (ISO 2631-1 6.2.2), the ratios MTVV / a_w (with the linear
//!   MTVV, the standard's eq. 2) and VDV / (a_w T^(1/4)) (6.3.3), and the basic method judged
//!   sufficient when the crest factor is at most 9 and the ratios at most 1.5 and 1.75.

use serde::Serialize;
use utoipa::ToSchema;

/// The running RMS integration time tau of ISO 2631-1 6.3.2 (s).
pub const RUNNING_RMS_TAU_S: f64 = 1.0;
/// Crest factor above which ISO 2631-1 6.2.2 says the basic method may underestimate.
pub const CREST_FACTOR_LIMIT: f64 = 9.0;
/// MTVV / a_w above which ISO 2631-1 6.3.3 asks for the additional method.
pub const MTVV_RATIO_LIMIT: f64 = 1.5;
/// VDV / (a_w T^(1/4)) above which ISO 2631-1 6.3.3 asks for the additional method.
pub const VDV_RATIO_LIMIT: f64 = 1.75;

/// The two ISO 2631-1 6.3.3 ratios.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, ToSchema)]
pub struct Ratios {
    /// MTVV (linear) / a_w; null for a record whose a_w is zero.
    pub mtvv: Option<f64>,
    /// VDV / (a_w T^(1/4)); null for a record whose a_w is zero.
    pub vdv: Option<f64>,
}

/// The ISO 2631-1 figures of one weighted record.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Figures {
    /// T (s).
    pub duration_s: f64,
    /// a_w, the RMS of the weighted record.
    pub weighted_rms: f64,
    /// The largest linear running RMS (tau = 1 s).
    pub mtvv_linear: f64,
    /// The largest exponential running RMS (tau = 1 s).
    pub mtvv_exponential: f64,
    /// (int a_w^4 dt)^(1/4).
    pub vdv: f64,
    /// max |a_w|.
    pub peak: f64,
    /// max |a_w| / a_w; None for a zero record.
    pub crest_factor: Option<f64>,
    /// The two ratios.
    pub ratios: Ratios,
    /// Crest factor <= 9, MTVV / a_w <= 1.5 and VDV / (a_w T^(1/4)) <= 1.75.
    pub basic_method_sufficient: bool,
}

/// The root mean square of `x` (0 for an empty slice).
pub fn rms(x: &[f64]) -> f64 {
    if x.is_empty() {
        return 0.0;
    }
    (x.iter().map(|v| v * v).sum::<f64>() / x.len() as f64).sqrt()
}

/// The linear running RMS of `a` (sampled every `dt`) over the last `tau` at every sample:
/// the mean square of the last round(tau / dt) samples (at least one), zeros before the start.
pub fn running_rms_linear(a: &[f64], dt: f64, tau: f64) -> Vec<f64> {
    let n = ((tau / dt).round() as usize).max(1);
    let sq: Vec<f64> = a.iter().map(|v| v * v).collect();
    let mut out = Vec::with_capacity(a.len());
    let mut sum = 0.0;
    for (k, &now) in sq.iter().enumerate() {
        sum += now;
        if k >= n {
            sum -= sq[k - n];
        }
        // Summed afresh once per window so that rounding does not accumulate over a long record.
        if k % n == n - 1 {
            sum = sq[(k + 1).saturating_sub(n)..=k].iter().sum();
        }
        out.push((sum.max(0.0) / n as f64).sqrt());
    }
    out
}

/// The exponential running RMS of `a` (sampled every `dt`), time constant `tau`, from rest.
pub fn running_rms_exponential(a: &[f64], dt: f64, tau: f64) -> Vec<f64> {
    let decay = (-dt / tau).exp();
    let gain = -(-dt / tau).exp_m1();
    let mut m = 0.0;
    a.iter()
        .map(|v| {
            m = decay * m + gain * v * v;
            m.sqrt()
        })
        .collect()
}

/// The ISO 2631-1 figures of the weighted record `a_w` sampled every `dt` s, over T = n dt.
pub fn figures(a_w: &[f64], dt: f64) -> Figures {
    let mut acc = Accumulator::new(dt);
    acc.push_block(a_w);
    acc.finish(a_w.len() as f64 * dt)
}

/// The figures of a weighted record fed one sample at a time (a simulation's, which is never held
/// whole): the sums of a_w^2 and a_w^4, the peak, both running mean squares and their maxima, in
/// memory of one running-RMS window (round(tau / dt) samples).
#[derive(Debug, Clone)]
pub struct Accumulator {
    dt: f64,
    count: usize,
    sum_sq: f64,
    sum_4: f64,
    peak: f64,
    /// The last round(tau/dt) squares (zeros before the start), `next` the oldest.
    window: Vec<f64>,
    next: usize,
    window_sum: f64,
    mtvv_linear_sq: f64,
    decay: f64,
    gain: f64,
    exponential: f64,
    mtvv_exponential_sq: f64,
}

impl Accumulator {
    /// For a record sampled every `dt` s, tau = [`RUNNING_RMS_TAU_S`].
    pub fn new(dt: f64) -> Self {
        let tau = RUNNING_RMS_TAU_S;
        let n = ((tau / dt).round() as usize).max(1);
        Self {
            dt,
            count: 0,
            sum_sq: 0.0,
            sum_4: 0.0,
            peak: 0.0,
            window: vec![0.0; n],
            next: 0,
            window_sum: 0.0,
            mtvv_linear_sq: 0.0,
            decay: (-dt / tau).exp(),
            gain: -(-dt / tau).exp_m1(),
            exponential: 0.0,
            mtvv_exponential_sq: 0.0,
        }
    }

    /// The next samples, in order, the running sums held in registers over the block.
    pub fn push_block(&mut self, a: &[f64]) {
        let n = self.window.len();
        let (mut sum_sq, mut sum_4, mut peak) = (self.sum_sq, self.sum_4, self.peak);
        let (mut next, mut window_sum) = (self.next, self.window_sum);
        let (mut lin, mut exp, mut exp_max) = (
            self.mtvv_linear_sq,
            self.exponential,
            self.mtvv_exponential_sq,
        );
        let (decay, gain) = (self.decay, self.gain);
        let window = &mut self.window[..];
        for &v in a {
            let sq = v * v;
            sum_sq += sq;
            sum_4 += sq * sq;
            peak = peak.max(v.abs());
            window_sum += sq - window[next];
            window[next] = sq;
            next += 1;
            if next == n {
                next = 0;
                window_sum = window.iter().sum();
            }
            lin = lin.max(window_sum.max(0.0) / n as f64);
            exp = decay * exp + gain * sq;
            exp_max = exp_max.max(exp);
        }
        self.count += a.len();
        (self.sum_sq, self.sum_4, self.peak) = (sum_sq, sum_4, peak);
        (self.next, self.window_sum) = (next, window_sum);
        (
            self.mtvv_linear_sq,
            self.exponential,
            self.mtvv_exponential_sq,
        ) = (lin, exp, exp_max);
    }

    /// The samples pushed.
    pub fn count(&self) -> usize {
        self.count
    }

    /// The figures of the samples pushed, over a run of `duration_s` (T of the VDV ratio).
    pub fn finish(&self, duration_s: f64) -> Figures {
        let weighted_rms = if self.count == 0 {
            0.0
        } else {
            (self.sum_sq / self.count as f64).sqrt()
        };
        let mtvv_linear = self.mtvv_linear_sq.sqrt();
        let mtvv_exponential = self.mtvv_exponential_sq.sqrt();
        let vdv = (self.sum_4 * self.dt).powf(0.25);
        let peak = self.peak;
        let (crest_factor, ratios) = if weighted_rms > 0.0 {
            (
                Some(peak / weighted_rms),
                Ratios {
                    mtvv: Some(mtvv_linear / weighted_rms),
                    vdv: Some(vdv / (weighted_rms * duration_s.powf(0.25))),
                },
            )
        } else {
            (
                None,
                Ratios {
                    mtvv: None,
                    vdv: None,
                },
            )
        };
        let within = |x: Option<f64>, limit: f64| x.is_none_or(|x| x <= limit);
        let basic_method_sufficient = within(crest_factor, CREST_FACTOR_LIMIT)
            && within(ratios.mtvv, MTVV_RATIO_LIMIT)
            && within(ratios.vdv, VDV_RATIO_LIMIT);
        Figures {
            duration_s,
            weighted_rms,
            mtvv_linear,
            mtvv_exponential,
            vdv,
            peak,
            crest_factor,
            ratios,
            basic_method_sufficient,
        }
    }
}
