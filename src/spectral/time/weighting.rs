//! The frequency weightings of ISO 8041-1 Table 3 as digital filters of a sampled record.
//!
//! Each weighting is the cascade H = K Hh Hl Ht Hs of SPEC §1.7 (the band-limiting high-pass
//! Hh at f1 = 0.4 Hz and low-pass Hl at f2 = 100 Hz, the acceleration-velocity transition Ht and
//! the upward step Hs, each of second order). Every section is discretised on its own by the
//! bilinear transform **prewarped at one frequency of the section** (f1, f2, f4, and sqrt(f5 f6)
//! for the step): s = c (z - 1)/(z + 1) with c = 2 pi f_c / tan(pi f_c / fs), so the digital
//! section equals the analogue one at f_c. Measured against the analogue |H| of
//! [`crate::spectral::comfort::Weighting::at`] this was at least as close as prewarping every
//! corner apart, and closer than the plain bilinear and the matched-z transforms, at every sample
//! rate tried (44 Hz to 10 kHz; figures in docs/time-domain.md): within 0.13 dB from 0.5 to 80 Hz
//! at 1 kHz, 0.001 dB at 10 kHz, and within 0.3 dB up to fs/10 at any accepted rate.
//!
//! A record sampled at or below 2 f2 = 200 Hz cannot hold the 100 Hz corner (it would lie at or
//! above the Nyquist frequency): the low-pass Hl is then **left out** and [`Filter::warning`]
//! says so. Below fs/2 <= 100 Hz the analogue Hl is within 3 dB of 1 (at fs = 200 Hz, at the
//! Nyquist frequency itself), and within 0.1 dB up to 47 Hz, so for the slower records met in
//! road vehicles (a profile sampled every 0.25 m driven at 40 km/h is 44 Hz, where Hl would be
//! 0.9988 at the Nyquist frequency) leaving it out changes the weighted figures by far less than
//! the standard's tolerances. Every other corner must lie below the Nyquist frequency: a rate at
//! or below twice the highest of them ([`TimeWeighting::min_sample_rate_hz`]) is refused.

use crate::spectral::comfort::{Weighting, BAND_HIGH_HZ, BAND_LOW_HZ, BAND_Q};
use crate::spectral::InvalidInput;
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;
use utoipa::ToSchema;

/// Lowest accepted sample rate of a record (Hz).
pub const MIN_SAMPLE_RATE_HZ: f64 = 1.0;
/// Highest accepted sample rate of a record (Hz).
pub const MAX_SAMPLE_RATE_HZ: f64 = 100_000.0;

/// The weightings of ISO 8041-1 Table 3 (whole-body and the band-limiting pair alone).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, ToSchema)]
pub enum WeightingName {
    /// Vertical (z) acceleration, seated, standing, recumbent (ISO 2631-1).
    Wk,
    /// Horizontal (x, y) acceleration (ISO 2631-1).
    Wd,
    /// Seat-back x-axis acceleration (ISO 2631-1).
    Wc,
    /// Rotational acceleration on a seat (ISO 2631-1).
    We,
    /// Vertical acceleration under the head, recumbent (ISO 2631-1).
    Wj,
    /// Vertical acceleration in railway vehicles (ISO 2631-4).
    Wb,
    /// The band-limiting pair alone (0.4 and 100 Hz).
    #[serde(rename = "band-limiting")]
    BandLimiting,
}

impl WeightingName {
    /// Every weighting, in the order of ISO 8041-1 Table 3 (band-limiting last).
    pub const ALL: [WeightingName; 7] = [
        Self::Wk,
        Self::Wd,
        Self::Wc,
        Self::We,
        Self::Wj,
        Self::Wb,
        Self::BandLimiting,
    ];

    /// The name as the contract spells it.
    pub fn as_str(self) -> &'static str {
        match self {
            Self::Wk => "Wk",
            Self::Wd => "Wd",
            Self::Wc => "Wc",
            Self::We => "We",
            Self::Wj => "Wj",
            Self::Wb => "Wb",
            Self::BandLimiting => "band-limiting",
        }
    }

    /// The weighting by its contract name (`Wk`, ..., `band-limiting`).
    pub fn parse(s: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|w| w.as_str() == s)
    }

    /// Its parameters from ISO 8041-1 Table 3.
    pub fn weighting(self) -> TimeWeighting {
        let t = |f: f64, q: f64| Some((f, f, q));
        let (transition, step, gain) = match self {
            Self::Wk => (t(12.5, 0.63), Some((2.37, 0.91, 3.35, 0.91)), 1.0),
            Self::Wd => (t(2.0, 0.63), None, 1.0),
            Self::Wc => (t(8.0, 0.63), None, 1.0),
            Self::We => (t(1.0, 0.63), None, 1.0),
            Self::Wj => (None, Some((3.75, 0.91, 5.32, 0.91)), 1.0),
            Self::Wb => (t(16.0, 0.55), Some((2.5, 0.9, 4.0, 0.95)), 1.024),
            Self::BandLimiting => (None, None, 1.0),
        };
        TimeWeighting {
            name: self,
            transition,
            step,
            gain,
        }
    }
}

/// One weighting's parameters (ISO 8041-1 Table 3), band limits f1 = 0.4 Hz and f2 = 100 Hz
/// (Q = 1/sqrt 2) in all.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TimeWeighting {
    /// Which weighting.
    pub name: WeightingName,
    /// The acceleration-velocity transition (f3 Hz, f4 Hz, Q4), where it has one.
    pub transition: Option<(f64, f64, f64)>,
    /// The upward step (f5 Hz, Q5, f6 Hz, Q6), where it has one.
    pub step: Option<(f64, f64, f64, f64)>,
    /// The gain K.
    pub gain: f64,
}

impl TimeWeighting {
    /// The analogue form of SPEC §1.7 (without K: multiply by [`Self::gain`]); a weighting with
    /// no transition has f3 = f4 = infinity, which makes Ht = 1.
    pub fn analogue(&self) -> Weighting {
        let (f3_hz, f4_hz, q4) = self
            .transition
            .unwrap_or((f64::INFINITY, f64::INFINITY, 1.0));
        Weighting {
            f3_hz,
            f4_hz,
            q4,
            step: self.step,
        }
    }

    /// The analogue |H(f)| including K.
    pub fn analogue_magnitude(&self, f_hz: f64) -> f64 {
        self.gain * self.analogue().at(f_hz).norm()
    }

    /// The lowest sample rate this weighting accepts (exclusive, Hz): twice its highest corner
    /// other than the 100 Hz band limit, and [`MIN_SAMPLE_RATE_HZ`].
    pub fn min_sample_rate_hz(&self) -> f64 {
        let mut top = BAND_LOW_HZ;
        if let Some((f3, f4, _)) = self.transition {
            top = top.max(f3).max(f4);
        }
        if let Some((f5, _, f6, _)) = self.step {
            top = top.max(f5).max(f6);
        }
        (2.0 * top).max(MIN_SAMPLE_RATE_HZ)
    }
}

/// One second-order section in transposed direct form II.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Biquad {
    b: [f64; 3],
    a1: f64,
    a2: f64,
    s1: f64,
    s2: f64,
}

impl Biquad {
    /// The bilinear transform s = c (1 - z^-1)/(1 + z^-1) of
    /// (b2 s^2 + b1 s + b0)/(a2 s^2 + a1 s + a0).
    fn bilinear(num: [f64; 3], den: [f64; 3], c: f64) -> Self {
        let map = |[p2, p1, p0]: [f64; 3]| {
            let (q2, q1) = (p2 * c * c, p1 * c);
            [q2 + q1 + p0, 2.0 * (p0 - q2), q2 - q1 + p0]
        };
        let (n, d) = (map(num), map(den));
        Self {
            b: [n[0] / d[0], n[1] / d[0], n[2] / d[0]],
            a1: d[1] / d[0],
            a2: d[2] / d[0],
            s1: 0.0,
            s2: 0.0,
        }
    }

    #[inline]
    fn step(&mut self, x: f64) -> f64 {
        let y = self.b[0] * x + self.s1;
        self.s1 = self.b[1] * x - self.a1 * y + self.s2;
        self.s2 = self.b[2] * x - self.a2 * y;
        y
    }

    /// The section's complex response at `f_hz` for sample rate `fs`.
    fn response(&self, f_hz: f64, fs: f64) -> num_complex::Complex64 {
        let z1 = num_complex::Complex64::from_polar(1.0, -2.0 * PI * f_hz / fs);
        let num = self.b[0] + z1 * (self.b[1] + z1 * self.b[2]);
        let den = 1.0 + z1 * (self.a1 + z1 * self.a2);
        num / den
    }
}

/// A weighting as a digital filter at one sample rate, starting from rest.
#[derive(Debug, Clone, PartialEq)]
pub struct Filter {
    weighting: TimeWeighting,
    sample_rate_hz: f64,
    sections: Vec<Biquad>,
    band_high_left_out: bool,
}

impl Filter {
    /// The weighting `name` at `sample_rate_hz`, at rest.
    ///
    /// # Errors
    /// `sample_rate_hz` when it is not finite, outside [`MIN_SAMPLE_RATE_HZ`] to
    /// [`MAX_SAMPLE_RATE_HZ`], or at or below the weighting's
    /// [`TimeWeighting::min_sample_rate_hz`].
    pub fn new(name: WeightingName, sample_rate_hz: f64) -> Result<Self, InvalidInput> {
        let fs = sample_rate_hz;
        let field = "sample_rate_hz";
        if !fs.is_finite() {
            return Err(InvalidInput::new(field, fs, "must be a finite number"));
        }
        if !(MIN_SAMPLE_RATE_HZ..=MAX_SAMPLE_RATE_HZ).contains(&fs) {
            return Err(InvalidInput::new(
                field,
                fs,
                format!("must be from {MIN_SAMPLE_RATE_HZ} to {MAX_SAMPLE_RATE_HZ} Hz"),
            ));
        }
        let weighting = name.weighting();
        let min = weighting.min_sample_rate_hz();
        if fs <= min {
            return Err(InvalidInput::new(
                field,
                fs,
                format!(
                    "must be above {min} Hz for {}: twice its highest corner frequency, so that \
                     every corner lies below the Nyquist frequency",
                    name.as_str()
                ),
            ));
        }
        // Each section prewarped at one frequency f_c (f1, f2, f4 and sqrt(f5 f6)): s is mapped
        // by s = c (z - 1)/(z + 1) with c = 2 pi f_c / tan(pi f_c / fs), so the section has its
        // analogue gain and phase at f_c, and a step keeps its low-frequency gain (f5/f6)^2 (which
        // prewarping f5 and f6 apart would change).
        let c = |f: f64| 2.0 * PI * f / (PI * f / fs).tan();
        let w = |f: f64| 2.0 * PI * f;
        let mut sections = Vec::with_capacity(4);
        let w1 = w(BAND_LOW_HZ);
        sections.push(Biquad::bilinear(
            [1.0, 0.0, 0.0],
            [1.0, w1 / BAND_Q, w1 * w1],
            c(BAND_LOW_HZ),
        ));
        let band_high_left_out = fs <= 2.0 * BAND_HIGH_HZ;
        if !band_high_left_out {
            let w2 = w(BAND_HIGH_HZ);
            sections.push(Biquad::bilinear(
                [0.0, 0.0, w2 * w2],
                [1.0, w2 / BAND_Q, w2 * w2],
                c(BAND_HIGH_HZ),
            ));
        }
        if let Some((f3, f4, q4)) = weighting.transition {
            let (w3, w4) = (w(f3), w(f4));
            sections.push(Biquad::bilinear(
                [0.0, 1.0 / w3, 1.0],
                [1.0 / (w4 * w4), 1.0 / (q4 * w4), 1.0],
                c(f4),
            ));
        }
        if let Some((f5, q5, f6, q6)) = weighting.step {
            let (w5, w6) = (w(f5), w(f6));
            sections.push(Biquad::bilinear(
                [1.0, w5 / q5, w5 * w5],
                [1.0, w6 / q6, w6 * w6],
                c((f5 * f6).sqrt()),
            ));
        }
        Ok(Self {
            weighting,
            sample_rate_hz: fs,
            sections,
            band_high_left_out,
        })
    }

    /// The weighting's parameters.
    pub fn weighting(&self) -> &TimeWeighting {
        &self.weighting
    }

    /// The sample rate (Hz).
    pub fn sample_rate_hz(&self) -> f64 {
        self.sample_rate_hz
    }

    /// Whether the 100 Hz band-limiting low-pass was left out (a rate at or below 200 Hz).
    pub fn band_high_left_out(&self) -> bool {
        self.band_high_left_out
    }

    /// What the answer should say about this filter, if anything.
    pub fn warning(&self) -> Option<String> {
        self.band_high_left_out.then(|| {
            format!(
                "sample_rate_hz {} is at or below 200 Hz: the {BAND_HIGH_HZ} Hz band-limiting \
                 low-pass of {} cannot be held below the Nyquist frequency and was left out \
                 (it is within 3 dB of 1 below {} Hz)",
                self.sample_rate_hz,
                self.weighting.name.as_str(),
                self.sample_rate_hz / 2.0
            )
        })
    }

    /// |H| of the digital filter at `f_hz` (K included).
    pub fn magnitude(&self, f_hz: f64) -> f64 {
        let h: num_complex::Complex64 = self
            .sections
            .iter()
            .map(|s| s.response(f_hz, self.sample_rate_hz))
            .product();
        self.weighting.gain * h.norm()
    }

    /// The weighted record of `x`, filtered from rest (the filter's state is left as the last
    /// sample left it, so a record may be filtered in pieces).
    pub fn apply(&mut self, x: &[f64]) -> Vec<f64> {
        let mut out = Vec::with_capacity(x.len());
        self.apply_into(x, &mut out);
        out
    }

    /// The weighted values of the next samples `x` into `out` (cleared first), as [`Filter::step`]
    /// gives them one by one: the sections' states held in registers over the block (a filter
    /// of 2, 3 or 4 sections, every weighting's, gets a loop of its own length).
    pub fn apply_into(&mut self, x: &[f64], out: &mut Vec<f64>) {
        out.clear();
        let k = self.weighting.gain;
        fn run<const N: usize>(sections: &mut [Biquad], k: f64, x: &[f64], out: &mut Vec<f64>) {
            let mut s: [Biquad; N] = sections.try_into().expect("N sections");
            out.extend(x.iter().map(|&v| {
                let mut y = v;
                for b in &mut s {
                    y = b.step(y);
                }
                k * y
            }));
            sections.copy_from_slice(&s);
        }
        match self.sections.len() {
            2 => run::<2>(&mut self.sections, k, x, out),
            3 => run::<3>(&mut self.sections, k, x, out),
            4 => run::<4>(&mut self.sections, k, x, out),
            _ => out.extend(x.iter().map(|&v| self.step(v))),
        }
    }

    /// The weighted value of the next sample `x` (a record filtered one sample at a time, as a
    /// simulation produces it).
    #[inline]
    pub fn step(&mut self, x: f64) -> f64 {
        let mut y = x;
        for s in &mut self.sections {
            y = s.step(y);
        }
        self.weighting.gain * y
    }
}

/// `x` weighted by `name` at `sample_rate_hz`, from rest, with the filter's warning if any.
///
/// # Errors
/// As [`Filter::new`].
pub fn weight(
    name: WeightingName,
    sample_rate_hz: f64,
    x: &[f64],
) -> Result<(Vec<f64>, Option<String>), InvalidInput> {
    let mut f = Filter::new(name, sample_rate_hz)?;
    Ok((f.apply(x), f.warning()))
}
