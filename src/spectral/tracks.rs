//! Two measured wheel paths as a two-dimensional road (§1.14): each track's Welch PSD and their
//! cross-spectral density, read at any spatial frequency of the resolved band.

use super::psd::{self, RoadPsd};
use super::response::{interpolate_bins, resolved_bins};
use num_complex::Complex64;

/// The left and right tracks' spectra on the same bins: G_LL, G_RR and G_LR = E[Z_L conj(Z_R)].
#[derive(Debug, Clone, PartialEq)]
pub struct TwoTracks {
    /// The left track's PSD, as a report's PSD (bins, resolved band) with its own values.
    pub left: RoadPsd,
    /// G_RR at the same bins (m^3).
    pub right_m3: Vec<f64>,
    /// The complex coherency G_LR / sqrt(G_LL G_RR) at each bin (0 where a PSD is 0).
    pub coherency: Vec<Complex64>,
}

impl TwoTracks {
    /// The spectra of `left` and `right` (m) at spacing `dx` with the segments of `like` (the
    /// report's PSD, whose band and bins they share).
    ///
    /// # Panics
    /// When the tracks' lengths differ or cannot hold `like`'s segment.
    pub fn new(left: &[f64], right: &[f64], dx: f64, like: &RoadPsd) -> Self {
        let w = psd::cross_welch(left, right, dx, like.segment_samples);
        let coherency = w
            .left_m3
            .iter()
            .zip(&w.right_m3)
            .zip(&w.cross_m3)
            .map(|((&l, &r), &x)| {
                if l > 0.0 && r > 0.0 {
                    x / (l * r).sqrt()
                } else {
                    Complex64::ZERO
                }
            })
            .collect();
        let mut left_psd = like.clone();
        left_psd.bands = psd::third_octave_bands(&w.spatial_frequency_cpm, &w.left_m3);
        left_psd.gd_m3 = w.left_m3;
        Self {
            left: left_psd,
            right_m3: w.right_m3,
            coherency,
        }
    }

    /// The bins inside the resolved band.
    pub fn resolved_bins(&self) -> Option<(usize, usize)> {
        resolved_bins(&self.left)
    }

    /// (G_LL, G_RR, coherency) at `n` (cycles/m): the PSDs log-log between the neighbouring bins,
    /// the coherency's real and imaginary parts linearly; `None` outside the resolved bins.
    pub fn at(&self, bins: (usize, usize), n: f64) -> Option<(f64, f64, Complex64)> {
        let f = &self.left.spatial_frequency_cpm;
        let (gl, j) = interpolate_bins(f, &self.left.gd_m3, bins, n)?;
        let (gr, _) = interpolate_bins(f, &self.right_m3, bins, n)?;
        Some((gl, gr, self.coherency_at(j, n)))
    }

    /// The coherency at `n` between bins `j` and `j + 1`, its real and imaginary parts linearly.
    pub(crate) fn coherency_at(&self, j: usize, n: f64) -> Complex64 {
        let f = &self.left.spatial_frequency_cpm;
        let t = (n - f[j]) / (f[j + 1] - f[j]);
        self.coherency[j] + (self.coherency[j + 1] - self.coherency[j]) * t
    }
}
