//! What every Welch segment of one length uses, whatever the profile: the detrend's abscissae,
//! the window, their products, two sums and the FFT's plan. Built once a length and kept for the
//! requests after (planning the transform and computing the window were 0.3 M of the 14 M
//! instructions of a request of the load bench's 20 k-sample profile); the values are those a
//! fresh build gives, so the estimate is the same to the bit.
//!
//! The last [`KEPT`] lengths asked for are kept, each at most [`MAX_SEGMENT_SAMPLES`] long
//! (about 2.6 MB for the longest: three windows' worth of doubles and the plan's twiddles).
//!
//! [`MAX_SEGMENT_SAMPLES`]: super::MAX_SEGMENT_SAMPLES

use crate::spectral::recent::Recent;
use realfft::{RealFftPlanner, RealToComplex};
use std::sync::Arc;

/// Segment lengths kept.
pub(super) const KEPT: usize = 4;

/// The segment-independent part of a Welch estimate with segments of `n` samples.
pub(super) struct Setup {
    pub n: usize,
    /// t_j = j - (N-1)/2, the detrend's abscissae.
    pub t: Vec<f64>,
    /// The periodic Hann window w_j = 0.5 - 0.5 cos(2 pi j / N).
    pub window: Vec<f64>,
    /// w_j t_j.
    pub wt: Vec<f64>,
    pub sum_t2: f64,
    pub sum_w2: f64,
    pub fft: Arc<dyn RealToComplex<f64>>,
}

impl Setup {
    fn new(n: usize) -> Self {
        let centre = 0.5 * (n as f64 - 1.0);
        let t: Vec<f64> = (0..n).map(|j| j as f64 - centre).collect();
        let window: Vec<f64> = (0..n)
            .map(|j| 0.5 - 0.5 * (2.0 * std::f64::consts::PI * j as f64 / n as f64).cos())
            .collect();
        let wt = window.iter().zip(&t).map(|(w, tj)| w * tj).collect();
        let sum_t2 = t.iter().map(|tj| tj.powi(2)).sum();
        let sum_w2 = window.iter().map(|w| w * w).sum();
        let fft = RealFftPlanner::<f64>::new().plan_fft_forward(n);
        Self {
            n,
            t,
            window,
            wt,
            sum_t2,
            sum_w2,
            fft,
        }
    }
}

/// The service's setups.
static KEPT_SETUPS: Recent<Setup> = Recent::new(KEPT);

/// The setup for segments of `n` samples: a kept one, or a new one (then kept in place of the
/// least recently used).
pub(super) fn for_length(n: usize) -> Arc<Setup> {
    for_length_in(&KEPT_SETUPS, n)
}

/// [`for_length`] with the setups kept in `kept` (the tests' own, apart from the service's).
fn for_length_in(kept: &Recent<Setup>, n: usize) -> Arc<Setup> {
    kept.get_or_make(|s| s.n == n, || Setup::new(n))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn at_most_kept_lengths_are_kept_and_a_kept_one_is_shared() {
        let kept = Recent::new(KEPT);
        let for_length = |n: usize| for_length_in(&kept, n);
        let a = for_length(48);
        assert!(Arc::ptr_eq(&a, &for_length(48)), "a kept setup is shared");
        for n in 49..49 + KEPT - 1 {
            for_length(n);
        }
        assert!(Arc::ptr_eq(&a, &for_length(48)), "still kept: 4 lengths");
        for_length(100);
        for_length(101);
        assert_eq!(kept.kept().len(), KEPT);
        // 48, used again after 51, outlived 49 and 50, the least recently used.
        let lengths: Vec<usize> = kept.kept().iter().map(|s| s.n).collect();
        assert_eq!(lengths, [51, 48, 100, 101]);
        assert_eq!(for_length(49).n, 49);
    }

    #[test]
    fn the_window_and_detrend_sums_are_the_closed_forms() {
        // Periodic Hann: sum w^2 = 3N/8; sum t^2 = (N^3 - N)/12; w_0 = 0, w_{N/2} = 1.
        for n in [16usize, 1000, 1024] {
            let s = Setup::new(n);
            let nf = n as f64;
            assert!((s.sum_w2 - 3.0 * nf / 8.0).abs() < 1e-12 * nf);
            assert!((s.sum_t2 - (nf.powi(3) - nf) / 12.0).abs() < 1e-12 * nf.powi(3));
            assert_eq!(s.window[0], 0.0);
            assert!((s.window[n / 2] - 1.0).abs() < 1e-15);
            assert_eq!(s.fft.len(), n);
        }
    }
}
