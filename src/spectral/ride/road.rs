//! A road as one vehicle's wheels see it: its lines, and its spectral matrix between them at any
//! (speed, frequency).

use super::pairs::LinePairs;
use super::MAX_LINES;
use crate::spectral::coherence::Isotropic;
use crate::spectral::psd::{RoadPsd, N0_CPM};
use crate::spectral::response::{
    bin_below, interpolate_logged, logs_within, resolved_bins, Road, TwoTracks,
};
use crate::spectral::vehicle::{Kind, System, Track};
use num_complex::Complex64;
use std::f64::consts::PI;

/// A road ready to be read at many (speed, frequency) pairs by one vehicle: a measured PSD's
/// resolved bins found once, each wheel given its line.
#[derive(Debug, Clone)]
pub struct RoadInput<'a> {
    pub(super) kind: InputKind<'a>,
    /// Each wheel's line.
    pub(super) line_of_wheel: Vec<usize>,
    /// Each line's wheels.
    pub(super) wheels_of_line: Vec<Vec<usize>>,
    /// The lateral position of each line (m), for the model road's coherence.
    pub(super) line_y: Vec<f64>,
    /// The model road's coherence between lines, where there is more than one line: its order's
    /// constants, the distinct lateral distances b between lines (m), and for line pair (i, j)
    /// the index of theirs at `[i * lines + j]`, so that gamma is found once per distinct b and
    /// point, not per pair.
    pub(super) coherence: Option<(Isotropic, Vec<f64>, Vec<usize>)>,
    /// A measured road's logs over its resolved bins: of the bins' spatial frequencies and of
    /// each track's PSD (one or two), taken once rather than at every read.
    pub(super) ln_bins: Vec<f64>,
    pub(super) ln_psd: [Vec<f64>; 2],
    /// A model road read by a vehicle on axles on several lines: per grid point (f, G_d(n0)
    /// (f / n0)^-w), found at the first speed, so that S_u = that times V^(w - 1) costs one
    /// power per speed rather than one per point.
    pub(super) model_su: std::sync::OnceLock<Vec<(f64, f64)>>,
    /// A model road under a vehicle on axles: its lines as mirror pairs.
    pub(super) pairs: Option<LinePairs>,
}

#[derive(Debug, Clone, Copy)]
pub(super) enum InputKind<'a> {
    None,
    Model { gd_n0_m3: f64, waviness: f64 },
    Measured(&'a RoadPsd, Option<(usize, usize)>),
    Pair(&'a TwoTracks, Option<(usize, usize)>),
}

/// The road's spectral matrix at one (speed, frequency), factored: component k has weight
/// `weight[k]` (m^2/Hz) and coefficient `coef[k][line]` on each line (`None`: exactly 1).
/// `s` and `l` are the spectral matrix and its factor (lines x lines, row-major), scratch kept
/// across the points of one speed: each point writes what it reads.
#[derive(Debug, Clone)]
pub(super) struct Components {
    pub(super) count: usize,
    pub(super) weight: [f64; MAX_LINES],
    pub(super) coef: [[Option<Complex64>; MAX_LINES]; MAX_LINES],
    pub(super) s: Vec<Complex64>,
    pub(super) l: Vec<Complex64>,
}

impl Components {
    pub(super) fn new(lines: usize) -> Self {
        Self {
            count: 1,
            weight: [0.0; MAX_LINES],
            coef: [[None; MAX_LINES]; MAX_LINES],
            s: vec![Complex64::ZERO; lines * lines],
            l: vec![Complex64::ZERO; lines * lines],
        }
    }
}

impl<'a> RoadInput<'a> {
    /// `road` as `system`'s wheels see it: a half-car, or any vehicle on one measured track, has
    /// one line; two measured tracks give the left and the right line; an isotropic model road
    /// gives a line per lateral wheel position.
    pub fn new(road: &Road<'a>, system: &System) -> Self {
        let kind = match *road {
            Road::None => InputKind::None,
            Road::Model { gd_n0_m3, waviness } => InputKind::Model { gd_n0_m3, waviness },
            Road::Measured(psd) => InputKind::Measured(psd, resolved_bins(psd)),
            Road::TwoTracks(t) => InputKind::Pair(t, resolved_bins(&t.left)),
        };
        let wheels = system.wheels.len();
        let (line_of_wheel, line_y) = match kind {
            InputKind::Pair(..) => (
                system
                    .wheels
                    .iter()
                    .map(|w| usize::from(w.track == Track::Right))
                    .collect(),
                vec![0.0, 0.0],
            ),
            InputKind::Model { .. } if system.kind == Kind::Axles => {
                let mut ys: Vec<f64> = Vec::new();
                let of: Vec<usize> = system
                    .wheels
                    .iter()
                    .map(|w| match ys.iter().position(|&y| y == w.y_m) {
                        Some(i) => i,
                        None => {
                            ys.push(w.y_m);
                            ys.len() - 1
                        }
                    })
                    .collect();
                (of, ys)
            }
            _ => (vec![0; wheels], vec![0.0]),
        };
        let coherence = match kind {
            InputKind::Model { waviness, .. } if line_y.len() > 1 => {
                let lines = line_y.len();
                let mut distances: Vec<f64> = Vec::new();
                let mut index = Vec::with_capacity(lines * lines);
                for yi in &line_y {
                    for yj in &line_y {
                        let b: f64 = (yi - yj).abs();
                        index.push(
                            match distances.iter().position(|d| d.to_bits() == b.to_bits()) {
                                Some(k) => k,
                                None => {
                                    distances.push(b);
                                    distances.len() - 1
                                }
                            },
                        );
                    }
                }
                Some((Isotropic::new(0.5 * waviness), distances, index))
            }
            _ => None,
        };
        let (ln_bins, ln_psd) = match kind {
            InputKind::Measured(psd, Some(bins)) => (
                logs_within(&psd.spatial_frequency_cpm, bins),
                [logs_within(&psd.gd_m3, bins), Vec::new()],
            ),
            InputKind::Pair(t, Some(bins)) => (
                logs_within(&t.left.spatial_frequency_cpm, bins),
                [
                    logs_within(&t.left.gd_m3, bins),
                    logs_within(&t.right_m3, bins),
                ],
            ),
            _ => (Vec::new(), [Vec::new(), Vec::new()]),
        };
        let pairs = match kind {
            InputKind::Model { .. } if system.kind == Kind::Axles && line_y.len() > 1 => {
                LinePairs::new(&line_of_wheel, &line_y)
            }
            _ => None,
        };
        let wheels_of_line = (0..line_y.len())
            .map(|line| (0..wheels).filter(|&w| line_of_wheel[w] == line).collect())
            .collect();
        Self {
            pairs,
            kind,
            wheels_of_line,
            line_of_wheel,
            line_y,
            coherence,
            ln_bins,
            ln_psd,
            model_su: std::sync::OnceLock::new(),
        }
    }

    /// For a model road, the per-point factors (f, G_d(n0) (f / n0)^-w) of `freqs` (Hz), found at
    /// the first call, and the power w - 1: S_u at point p and speed V is factor p times
    /// V^(w - 1) (see [`Self::model_su`]).
    pub(super) fn model_su_factors(&self, freqs: &[f64]) -> Option<(&[(f64, f64)], f64)> {
        let InputKind::Model { gd_n0_m3, waviness } = self.kind else {
            return None;
        };
        let factors = self.model_su.get_or_init(|| {
            freqs
                .iter()
                .map(|&f| (f, gd_n0_m3 * (f / N0_CPM).powf(-waviness)))
                .collect()
        });
        Some((factors, waviness - 1.0))
    }

    /// A model road on several lines: gamma at every distinct lateral distance for each of
    /// `freqs` (Hz) at speed V (m/s), point p's at `[p * distances..(p + 1) * distances]`. One
    /// pass over the grid whose points do not wait on each other, so the evaluations of
    /// neighbouring points overlap (at one point the few distances' polynomials are chains
    /// of dependent steps); [`Self::at`] then reads them. `None` on any other road.
    pub(super) fn coherence_along(&self, speed_mps: f64, freqs: &[f64]) -> Option<Vec<f64>> {
        let (gamma, distances, _) = self.coherence.as_ref()?;
        let mut out = Vec::with_capacity(freqs.len() * distances.len());
        for &f_hz in freqs {
            let n = f_hz / speed_mps;
            out.extend(distances.iter().map(|b| gamma.at(2.0 * PI * n * b)));
        }
        Some(out)
    }

    /// Whether there is no road.
    pub fn is_none(&self) -> bool {
        matches!(self.kind, InputKind::None)
    }

    /// The reported S_u(f) at speed V (m/s), with the spectral matrix written into `c` (reused
    /// across points: a one-line road writes one weight, not the whole table), and factored into
    /// components where `factor`; `None` where the road does not say. `su`, where given, is the
    /// model road's S_u as the caller found it; `gamma_here`, on a model road of several lines,
    /// its coherence at each distinct distance (this point's of [`Self::coherence_along`]).
    pub(super) fn at(
        &self,
        speed_mps: f64,
        f_hz: f64,
        c: &mut Components,
        factor: bool,
        su: Option<f64>,
        gamma_here: Option<&[f64]>,
    ) -> Option<f64> {
        let n = f_hz / speed_mps;
        let lines = self.line_y.len();
        c.count = 1;
        match self.kind {
            InputKind::None => None,
            InputKind::Model { gd_n0_m3, waviness } => {
                let su = su.unwrap_or_else(|| gd_n0_m3 * (n / N0_CPM).powf(-waviness) / speed_mps);
                if lines == 1 {
                    c.weight[0] = su;
                    return Some(su);
                }
                let (Some((_, _, index)), Some(gamma)) = (&self.coherence, gamma_here) else {
                    unreachable!(
                        "a model road on more than one line has its coherence over the grid"
                    )
                };
                for (cell, &k) in c.s.iter_mut().zip(index) {
                    *cell = Complex64::from(su * gamma[k]);
                }
                if factor {
                    ldl(lines, c);
                }
                Some(su)
            }
            InputKind::Measured(psd, bins) => {
                let bins = bins?;
                let freqs = &psd.spatial_frequency_cpm;
                let j = bin_below(freqs, bins, n)?;
                let at = |values, ln_values| {
                    let (ln_bins, first) = (&self.ln_bins, bins.0);
                    interpolate_logged(freqs, values, ln_bins, ln_values, first, j, n, n.ln())
                };
                let su = at(&psd.gd_m3, &self.ln_psd[0]) / speed_mps;
                c.weight[0] = su;
                Some(su)
            }
            InputKind::Pair(t, bins) => {
                let bins = bins?;
                let freqs = &t.left.spatial_frequency_cpm;
                let j = bin_below(freqs, bins, n)?;
                let ln_n = n.ln();
                let at = |values, ln_values| {
                    let (ln_bins, first) = (&self.ln_bins, bins.0);
                    interpolate_logged(freqs, values, ln_bins, ln_values, first, j, n, ln_n)
                };
                let gl = at(&t.left.gd_m3, &self.ln_psd[0]);
                let gr = at(&t.right_m3, &self.ln_psd[1]);
                let coh = t.coherency_at(j, n);
                let (gl, gr) = (gl / speed_mps, gr / speed_mps);
                let cross = coh * (gl * gr).sqrt();
                c.s[0] = gl.into();
                c.s[3] = gr.into();
                c.s[1] = cross;
                c.s[2] = cross.conj();
                if factor {
                    ldl(2, c);
                }
                Some(0.5 * (gl + gr))
            }
        }
    }
}

/// S = L D L^H over `lines` lines (S Hermitian, positive semi-definite): component k is column k
/// of L (unit on its own line, `None` there) with weight D_k. A pivot that rounding takes to zero
/// or below (a line fully coherent with the lines before it) is a component of weight 0.
fn ldl(lines: usize, c: &mut Components) {
    let Components {
        count,
        weight,
        coef,
        s,
        l,
        ..
    } = c;
    let mut d = [0.0f64; MAX_LINES];
    for j in 0..lines {
        let mut dj = s[j * lines + j].re;
        for k in 0..j {
            dj -= l[j * lines + k].norm_sqr() * d[k];
        }
        let tiny = 1e-12 * s[j * lines + j].re.abs();
        d[j] = if dj > tiny { dj } else { 0.0 };
        l[j * lines + j] = Complex64::ONE;
        for i in j + 1..lines {
            if d[j] == 0.0 {
                l[i * lines + j] = Complex64::ZERO;
                continue;
            }
            let mut x = s[i * lines + j];
            for k in 0..j {
                x -= l[i * lines + k] * l[j * lines + k].conj() * d[k];
            }
            l[i * lines + j] = x / d[j];
        }
    }
    *count = lines;
    for k in 0..lines {
        weight[k] = d[k];
        for (line, coef) in coef[k].iter_mut().enumerate().take(lines) {
            *coef = match line.cmp(&k) {
                std::cmp::Ordering::Less => Some(Complex64::ZERO),
                std::cmp::Ordering::Equal => None,
                std::cmp::Ordering::Greater => Some(l[line * lines + k]),
            };
        }
    }
}
