//! One-sided displacement PSD of a profile by Welch's method, and its 1/3-octave band averages.
//!
//! The estimator is the one `scipy.signal.welch(z, fs=1/dx, window='hann', nperseg=N,
//! noverlap=N//2, detrend='linear', scaling='density')` computes: a periodic Hann window, hop
//! N - N/2, each segment's least-squares line removed, `|rfft|^2 dx / sum(w^2)`, doubled but for
//! the DC (and, for even N, the Nyquist) bin, and the mean over segments. Trailing samples that do
//! not fill a segment are not used.

use super::{positive, InvalidInput};
use bins::serialize_bins;
use num_complex::Complex64;
use serde::Serialize;
use utoipa::ToSchema;

mod bins;
mod setup;

pub use bins::KEPT_BIN_GRIDS;

/// The shortest wavelength band the default segment must resolve: 1/0.011 m (ISO 8608's lowest
/// spatial frequency).
pub const DEFAULT_MIN_SEGMENT_LENGTH_M: f64 = 1.0 / 0.011;
/// Fewest samples in a Welch segment.
pub const MIN_SEGMENT_SAMPLES: usize = 16;
/// Most samples in a Welch segment; bounds the PSD in a response to `MAX_SEGMENT_SAMPLES/2 + 1` bins.
pub const MAX_SEGMENT_SAMPLES: usize = 65_536;
/// Fewest profile samples an analysis needs (four default-size minimum segments).
pub const MIN_PROFILE_SAMPLES: usize = 4 * MIN_SEGMENT_SAMPLES;
/// Centre of the 1/3-octave band series and ISO 8608's reference spatial frequency (cycles/m).
pub const N0_CPM: f64 = 0.1;
/// The upper edge of the resolved band as a fraction of the Nyquist frequency.
pub const NYQUIST_FRACTION: f64 = 0.8;

/// Options for the road PSD.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct PsdOptions {
    /// Welch segment length (m); the default rule of [`default_segment_samples`] when `None`.
    pub segment_length_m: Option<f64>,
}

/// A 1/3-octave band average of the Welch bins.
#[derive(Debug, Clone, PartialEq, Serialize, ToSchema)]
pub struct Band {
    pub center_cpm: f64,
    pub lower_cpm: f64,
    pub upper_cpm: f64,
    /// Mean of the Welch bins with lower <= n < upper (m^3).
    pub gd_m3: f64,
    pub bins: usize,
}

/// The road's displacement PSD and how it was estimated.
#[derive(Debug, Clone, PartialEq, Serialize, ToSchema)]
pub struct RoadPsd {
    /// Always `"welch"`.
    pub method: &'static str,
    /// Always `"hann (periodic)"`.
    pub window: &'static str,
    pub segment_samples: usize,
    pub segment_length_m: f64,
    /// Samples shared by consecutive segments (N/2).
    pub overlap_samples: usize,
    pub segments: usize,
    /// Always `"linear"`.
    pub detrend: &'static str,
    /// [2 / segment length, 0.8 x Nyquist] in cycles/m: where the estimate is trusted.
    pub resolved_band_cpm: [f64; 2],
    /// Bin frequencies k / (N dx), k = 0..N/2 (cycles/m).
    #[serde(serialize_with = "serialize_bins")]
    pub spatial_frequency_cpm: Vec<f64>,
    /// One-sided displacement PSD at each bin (m^3, i.e. m^2 per cycle/m).
    pub gd_m3: Vec<f64>,
    /// 1/3-octave band averages, centres 0.1 x 2^(k/3) cycles/m; bands with no bin left out.
    pub bands: Vec<Band>,
}

/// The default Welch segment: the smallest power of two of samples spanning at least
/// [`DEFAULT_MIN_SEGMENT_LENGTH_M`] (and at least [`MIN_SEGMENT_SAMPLES`], which at a spacing of
/// 91/16 m or more already spans it), but at most the largest power of two <= samples/4.
pub fn default_segment_samples(samples: usize, spacing_m: f64) -> usize {
    let wanted = (DEFAULT_MIN_SEGMENT_LENGTH_M / spacing_m)
        .ceil()
        .max(MIN_SEGMENT_SAMPLES as f64);
    let wanted = if wanted >= MAX_SEGMENT_SAMPLES as f64 {
        MAX_SEGMENT_SAMPLES
    } else {
        (wanted as usize).next_power_of_two()
    };
    let quarter = samples / 4;
    let cap = if quarter == 0 {
        1
    } else {
        1usize << quarter.ilog2()
    };
    wanted.min(cap).min(MAX_SEGMENT_SAMPLES)
}

/// Resolve the segment size for a profile of `samples` at `spacing_m`.
pub fn segment_samples(
    samples: usize,
    spacing_m: f64,
    opts: &PsdOptions,
) -> Result<usize, InvalidInput> {
    if samples < MIN_PROFILE_SAMPLES {
        return Err(InvalidInput::new(
            "profile.elevations",
            format!("{samples} samples"),
            format!("a PSD needs at least {MIN_PROFILE_SAMPLES} samples"),
        ));
    }
    let Some(len) = opts.segment_length_m else {
        return Ok(default_segment_samples(samples, spacing_m));
    };
    let field = "psd.segment_length_m";
    positive(field, len)?;
    let n = (len / spacing_m).round();
    if n < MIN_SEGMENT_SAMPLES as f64 {
        return Err(InvalidInput::new(
            field,
            len,
            format!(
                "must span at least {MIN_SEGMENT_SAMPLES} samples ({} m)",
                MIN_SEGMENT_SAMPLES as f64 * spacing_m
            ),
        ));
    }
    let most = samples.min(MAX_SEGMENT_SAMPLES);
    if n > most as f64 {
        return Err(InvalidInput::new(
            field,
            len,
            format!(
                "must span at most {most} samples ({} m: the profile, or {MAX_SEGMENT_SAMPLES} samples)",
                most as f64 * spacing_m
            ),
        ));
    }
    Ok(n as usize)
}

/// A Welch estimate: the bins and the segments averaged.
#[derive(Debug, Clone, PartialEq)]
pub struct Welch {
    /// Bin frequencies (cycles/m), 0 to Nyquist.
    pub spatial_frequency_cpm: Vec<f64>,
    /// One-sided displacement PSD (m^3) at each bin.
    pub gd_m3: Vec<f64>,
    /// Segments averaged.
    pub segments: usize,
}

/// Welch's one-sided density PSD of `z` at spacing `dx` with `nperseg`-sample segments, as
/// `scipy.signal.welch` with a periodic Hann window, 50 % overlap and linear detrend.
///
/// The FFT is planned once a segment length ([`setup`]) and every buffer reused across segments.
///
/// # Panics
/// When `nperseg` is below 2 or above `z.len()` ([`road_psd`] checks the segment first).
///
/// ```
/// use ridespec::spectral::psd::welch;
/// // A pure cosine of amplitude 1 mm at 0.5 cycles/m: its power (A^2/2) sits in the 0.5 cycles/m bin,
/// // spread by the Hann window over the bin's neighbours.
/// let dx = 0.25;
/// let z: Vec<f64> = (0..4096).map(|i| 1e-3 * (2.0 * std::f64::consts::PI * 0.5 * i as f64 * dx).cos()).collect();
/// let w = welch(&z, dx, 256);
/// let df = w.spatial_frequency_cpm[1];
/// let power: f64 = w.gd_m3.iter().sum::<f64>() * df;
/// assert!((power - 0.5e-6).abs() < 1e-9);
/// ```
pub fn welch(z: &[f64], dx: f64, nperseg: usize) -> Welch {
    let bins = nperseg / 2 + 1;
    let mut acc = vec![0.0f64; bins];
    let (segments, sum_w2) = segment_spectra(z, nperseg, |_, spectrum| {
        for (a, c) in acc.iter_mut().zip(spectrum) {
            *a += c.norm_sqr();
        }
    });
    density_scale(&mut acc, dx, nperseg, sum_w2, segments);
    let df = 1.0 / (nperseg as f64 * dx);
    Welch {
        spatial_frequency_cpm: (0..bins).map(|k| k as f64 * df).collect(),
        gd_m3: acc,
        segments,
    }
}

/// A Welch cross-spectral estimate of two tracks (same segments, window, overlap, detrend).
#[derive(Debug, Clone, PartialEq)]
pub struct CrossWelch {
    /// Bin frequencies (cycles/m), 0 to Nyquist.
    pub spatial_frequency_cpm: Vec<f64>,
    /// One-sided PSD of the left track (m^3).
    pub left_m3: Vec<f64>,
    /// One-sided PSD of the right track (m^3).
    pub right_m3: Vec<f64>,
    /// One-sided cross-spectral density G_LR = E[Z_L conj(Z_R)] (m^3): in scipy's convention
    /// `scipy.signal.csd(right, left)`.
    pub cross_m3: Vec<Complex64>,
    pub segments: usize,
}

/// Welch's PSDs of `left` and `right` and their cross-spectral density G_LR = E[Z_L conj(Z_R)],
/// each segment detrended and windowed as [`welch`] does; `left_m3` and `right_m3` are bit for
/// bit [`welch`]'s.
///
/// # Panics
/// When the tracks' lengths differ, or as [`welch`].
pub fn cross_welch(left: &[f64], right: &[f64], dx: f64, nperseg: usize) -> CrossWelch {
    assert_eq!(left.len(), right.len(), "tracks of one profile");
    let bins = nperseg / 2 + 1;
    // The left segments' spectra kept (segments x bins), then the right pass pairs with them.
    let mut kept: Vec<Complex64> = Vec::new();
    let mut left_acc = vec![0.0f64; bins];
    let (segments, sum_w2) = segment_spectra(left, nperseg, |_, spectrum| {
        for (a, c) in left_acc.iter_mut().zip(spectrum) {
            *a += c.norm_sqr();
        }
        kept.extend_from_slice(spectrum);
    });
    let mut right_acc = vec![0.0f64; bins];
    let mut cross = vec![Complex64::ZERO; bins];
    segment_spectra(right, nperseg, |s, spectrum| {
        let zl = &kept[s * bins..(s + 1) * bins];
        for (((a, x), c), l) in right_acc
            .iter_mut()
            .zip(cross.iter_mut())
            .zip(spectrum)
            .zip(zl)
        {
            *a += c.norm_sqr();
            *x += l * c.conj();
        }
    });
    density_scale(&mut left_acc, dx, nperseg, sum_w2, segments);
    density_scale(&mut right_acc, dx, nperseg, sum_w2, segments);
    let scale = density_factors(dx, nperseg, sum_w2, segments);
    for (k, x) in cross.iter_mut().enumerate() {
        *x *= scale(k);
    }
    let df = 1.0 / (nperseg as f64 * dx);
    CrossWelch {
        spatial_frequency_cpm: (0..bins).map(|k| k as f64 * df).collect(),
        left_m3: left_acc,
        right_m3: right_acc,
        cross_m3: cross,
        segments,
    }
}

/// The density scaling of bin k: dx / (sum w^2 segments), doubled but for DC (and an even N's
/// Nyquist bin).
fn density_factors(dx: f64, n: usize, sum_w2: f64, segments: usize) -> impl Fn(usize) -> f64 {
    let scale = dx / (sum_w2 * segments as f64);
    let bins = n / 2 + 1;
    let last_doubled = if n % 2 == 0 { bins - 1 } else { bins };
    move |k| {
        if k == 0 || k >= last_doubled {
            scale
        } else {
            2.0 * scale
        }
    }
}

/// Scale summed |Z|^2 to the one-sided density.
fn density_scale(acc: &mut [f64], dx: f64, n: usize, sum_w2: f64, segments: usize) {
    let scale = density_factors(dx, n, sum_w2, segments);
    for (k, a) in acc.iter_mut().enumerate() {
        *a *= scale(k);
    }
}

/// Each Welch segment of `z` detrended, windowed and transformed, passed in order to `visit`
/// (its index and its rfft); returns the segment count and sum w^2.
///
/// The FFT is planned once a segment length ([`setup`]) and every buffer reused across segments.
fn segment_spectra(
    z: &[f64],
    nperseg: usize,
    mut visit: impl FnMut(usize, &[Complex64]),
) -> (usize, f64) {
    assert!(
        nperseg >= 2 && nperseg <= z.len(),
        "segment of {nperseg} samples for {} samples",
        z.len()
    );
    let n = nperseg;
    let hop = n - n / 2;
    let segments = (z.len() - n) / hop + 1;

    // The periodic Hann window w_j and w_j t_j with t_j = j - (N-1)/2 for the detrend:
    // y_j - mean - beta t_j, beta = sum(t y) / sum(t^2), is the least-squares residual.
    let setup = setup::for_length(n);
    let setup::Setup {
        t,
        window,
        wt,
        sum_t2,
        sum_w2,
        fft,
        ..
    } = &*setup;
    let (sum_t2, sum_w2) = (*sum_t2, *sum_w2);
    let mut input = fft.make_input_vec();
    let mut spectrum = fft.make_output_vec();
    let mut scratch = fft.make_scratch_vec();

    let mut one_segment = |index: usize, seg: &[f64], (sum_y, sum_ty): (f64, f64)| {
        let origin = seg[0];
        let mean = sum_y / n as f64;
        let beta = sum_ty / sum_t2;
        for (((x, &y), &w), &wtj) in input.iter_mut().zip(seg).zip(window).zip(wt) {
            *x = w * ((y - origin) - mean) - beta * wtj;
        }
        fft.process_with_scratch(&mut input, &mut spectrum, &mut scratch)
            .expect("buffers sized by the plan");
        visit(index, &spectrum);
    };
    // The detrend sums are two serial chains of N additions per segment (their order fixes the
    // result's rounding), so they are latency-bound: run SUM_LANES segments' chains side by side,
    // each in its own order, then window, transform and accumulate the segments in order.
    let mut s = 0;
    while s + SUM_LANES <= segments {
        let starts: [usize; SUM_LANES] = std::array::from_fn(|l| (s + l) * hop);
        let sums = detrend_sums(z, starts, t);
        for (l, (start, sum)) in starts.into_iter().zip(sums).enumerate() {
            one_segment(s + l, &z[start..start + n], sum);
        }
        s += SUM_LANES;
    }
    for s in s..segments {
        let [sum] = detrend_sums(z, [s * hop], t);
        one_segment(s, &z[s * hop..s * hop + n], sum);
    }
    (segments, sum_w2)
}

/// Segments whose detrend sums [`detrend_sums`] computes side by side.
const SUM_LANES: usize = 4;

/// For each segment `z[start..start + t.len()]`, the sums of y_j - y_0 and of t_j (y_j - y_0), each
/// accumulated in order j = 0, 1, ... (so exactly as one segment at a time would), the `L`
/// segments' chains interleaved so that they overlap in the pipeline.
///
/// Sums of y - y_0 rather than y: absolute elevations (hundreds of metres) would otherwise cost
/// their magnitude's rounding in the mean of every segment.
#[inline]
fn detrend_sums<const L: usize>(z: &[f64], starts: [usize; L], t: &[f64]) -> [(f64, f64); L] {
    let n = t.len();
    let segs: [&[f64]; L] = starts.map(|s| &z[s..s + n]);
    let origin: [f64; L] = std::array::from_fn(|l| segs[l][0]);
    let mut sum_y = [0.0f64; L];
    let mut sum_ty = [0.0f64; L];
    for (j, &tj) in t.iter().enumerate() {
        for l in 0..L {
            let d = segs[l][j] - origin[l];
            sum_y[l] += d;
            sum_ty[l] += tj * d;
        }
    }
    std::array::from_fn(|l| (sum_y[l], sum_ty[l]))
}

/// 1/3-octave band averages of the bins (freqs ascending), centres 0.1 x 2^(k/3) cycles/m,
/// band k holding the bins with n in [n_k 2^(-1/6), n_k 2^(1/6)); bands with no bin left out.
pub fn third_octave_bands(freqs: &[f64], gd: &[f64]) -> Vec<Band> {
    let first = freqs.iter().position(|&n| n > 0.0);
    let (Some(first), Some(&top)) = (first, freqs.last()) else {
        return Vec::new();
    };
    let half = 2f64.powf(1.0 / 6.0);
    let index_of = |n: f64| (3.0 * (n / N0_CPM).log2()).round() as i32;
    let (k_lo, k_hi) = (index_of(freqs[first]) - 1, index_of(top) + 1);
    let mut bands = Vec::new();
    let mut i = first;
    for k in k_lo..=k_hi {
        let center = N0_CPM * 2f64.powf(k as f64 / 3.0);
        let (lo, hi) = (center / half, center * half);
        while i < freqs.len() && freqs[i] < lo {
            i += 1;
        }
        let start = i;
        let mut sum = 0.0;
        while i < freqs.len() && freqs[i] < hi {
            sum += gd[i];
            i += 1;
        }
        if i > start {
            bands.push(Band {
                center_cpm: center,
                lower_cpm: lo,
                upper_cpm: hi,
                gd_m3: sum / (i - start) as f64,
                bins: i - start,
            });
        }
    }
    bands
}

/// The road PSD of `z` (m) at spacing `dx` (m): Welch, resolved band and band averages.
pub fn road_psd(z: &[f64], dx: f64, opts: &PsdOptions) -> Result<RoadPsd, InvalidInput> {
    let n = segment_samples(z.len(), dx, opts)?;
    let Welch {
        spatial_frequency_cpm,
        gd_m3,
        segments,
    } = welch(z, dx, n);
    let bands = third_octave_bands(&spatial_frequency_cpm, &gd_m3);
    let segment_length_m = n as f64 * dx;
    Ok(RoadPsd {
        method: "welch",
        window: "hann (periodic)",
        segment_samples: n,
        segment_length_m,
        overlap_samples: n / 2,
        segments,
        detrend: "linear",
        resolved_band_cpm: [2.0 / segment_length_m, NYQUIST_FRACTION * 0.5 / dx],
        spatial_frequency_cpm,
        gd_m3,
        bands,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::close::{assert_close, is_close};

    #[test]
    fn default_segment_rule() {
        // 91 m at 0.25 m is 364 samples: the next power of two is 512.
        assert_eq!(default_segment_samples(100_000, 0.25), 512);
        // At 0.05 m, 1819 samples: 2048.
        assert_eq!(default_segment_samples(2_000_000, 0.05), 2048);
        // Capped at the largest power of two <= N/4.
        assert_eq!(default_segment_samples(1000, 0.25), 128);
        assert_eq!(default_segment_samples(121, 0.25), 16);
        // Coarse spacings still get a segment a PSD can be made of.
        assert_eq!(default_segment_samples(1000, 10.0), 16);
        assert_eq!(default_segment_samples(64, 100.0), 16);
    }

    #[test]
    fn white_noise_level_is_two_sigma2_dx() {
        // A one-sided density of white noise of variance s^2 sampled at dx is 2 s^2 dx. A
        // deterministic +-1 alternation has all its power at Nyquist, so use a linear congruential
        // sequence instead, whose mean PSD level over the bins must match within the estimator's
        // own scatter.
        let mut state = 12345u64;
        let z: Vec<f64> = (0..1 << 16)
            .map(|_| {
                state = state
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                ((state >> 11) as f64 / (1u64 << 53) as f64) - 0.5
            })
            .collect();
        let var = 1.0 / 12.0;
        let g = welch(&z, 0.1, 1024).gd_m3;
        let mean: f64 = g[10..500].iter().sum::<f64>() / 490.0;
        assert_close(
            format_args!("mean level {mean} / 2 s^2 dx"),
            mean / (2.0 * var * 0.1),
            1.0,
            0.0,
            0.02,
        );
    }

    #[test]
    fn bands_average_the_bins_in_their_edges() {
        let freqs: Vec<f64> = (0..64).map(|k| k as f64 * 0.01).collect();
        let gd: Vec<f64> = freqs.iter().map(|n| 1.0 + n).collect();
        let bands = third_octave_bands(&freqs, &gd);
        for b in &bands {
            let inside: Vec<f64> = freqs
                .iter()
                .zip(&gd)
                .filter(|(n, _)| **n >= b.lower_cpm && **n < b.upper_cpm)
                .map(|(_, g)| *g)
                .collect();
            assert_eq!(inside.len(), b.bins);
            let mean = inside.iter().sum::<f64>() / inside.len() as f64;
            assert_close(
                format_args!("band at {} cycles/m", b.center_cpm),
                b.gd_m3,
                mean,
                0.0,
                1e-15,
            );
        }
        // 0.1 cycles/m is a centre.
        assert!(bands
            .iter()
            .any(|b| is_close(b.center_cpm, 0.1, 0.0, 1e-15)));
        // Every positive bin is in exactly one band.
        assert_eq!(bands.iter().map(|b| b.bins).sum::<usize>(), 63);
    }
}
