//! One grid point of a vehicle on axles on several lines: each output's PSD as the quadratic
//! form of its responses to the road's lines, one pass over the outputs, S not factored.

use super::{Layout, Seat, MAX_LINES};
use crate::spectral::vehicle::System;
use num_complex::Complex64;

/// One grid point of a vehicle on axles on several lines, for [`Lines::outputs`].
pub(super) struct Lines<'a> {
    /// Each line's receptance of every DOF (its wheels driven with their delays), line l at
    /// `by_line[l * n..(l + 1) * n]`.
    pub(super) by_line: &'a [Complex64],
    pub(super) n: usize,
    /// The road's spectral matrix between the lines (row-major); `real`: a model road's, whose
    /// coherence is real.
    pub(super) s: &'a [Complex64],
    pub(super) real: bool,
    pub(super) line_of_wheel: &'a [usize],
    pub(super) phase: &'a [Option<Complex64>],
    pub(super) tyre: &'a [Complex64],
    pub(super) w2: f64,
    pub(super) wk2: f64,
    pub(super) we2: f64,
}

impl Lines<'_> {
    /// sum_ij b_i b_j^* S_ij: the PSD of an output whose response to a unit input on line i is
    /// b_i, clipped at 0 where rounding takes it below (S is positive semi-definite).
    #[inline(always)]
    fn form<const L: usize>(&self, b: &[Complex64; L]) -> f64 {
        let s = &self.s[..L * L];
        let mut q = 0.0;
        for i in 0..L {
            let mut off = 0.0;
            for j in i + 1..L {
                let (re, im) = (
                    b[i].re * b[j].re + b[i].im * b[j].im,
                    b[i].im * b[j].re - b[i].re * b[j].im,
                );
                let sij = s[i * L + j];
                off += if self.real {
                    sij.re * re
                } else {
                    sij.re * re - sij.im * im
                };
            }
            q += s[i * L + i].re * b[i].norm_sqr() + 2.0 * off;
        }
        q.max(0.0)
    }

    /// Every output's PSD at this point into `g`, the road on `lines` (2 to [`MAX_LINES`]) lines,
    /// with `by_dof` scratch of at least n `lines` values: [`Self::outputs_on`] with the line
    /// count a constant, so that each form is unrolled.
    pub(super) fn outputs(
        &self,
        lines: usize,
        system: &System,
        layout: &Layout,
        seat: Seat,
        by_dof: &mut [Complex64],
        g: &mut [f64],
    ) {
        match lines {
            2 => self.outputs_on::<2>(system, layout, seat, by_dof, g),
            3 => self.outputs_on::<3>(system, layout, seat, by_dof, g),
            4 => self.outputs_on::<4>(system, layout, seat, by_dof, g),
            5 => self.outputs_on::<5>(system, layout, seat, by_dof, g),
            6 => self.outputs_on::<6>(system, layout, seat, by_dof, g),
            7 => self.outputs_on::<7>(system, layout, seat, by_dof, g),
            8 => self.outputs_on::<8>(system, layout, seat, by_dof, g),
            9 => self.outputs_on::<9>(system, layout, seat, by_dof, g),
            MAX_LINES => self.outputs_on::<MAX_LINES>(system, layout, seat, by_dof, g),
            _ => unreachable!("a road drives 2 to MAX_LINES lines here"),
        }
    }

    /// Every output's PSD at this point into `g` (`L` lines: the road's), with `by_dof` scratch
    /// of at least n L values: each output's responses to the lines and their quadratic form,
    /// one pass over the outputs, no factorisation of S.
    fn outputs_on<const L: usize>(
        &self,
        system: &System,
        layout: &Layout,
        seat: Seat,
        by_dof: &mut [Complex64],
        g: &mut [f64],
    ) {
        // The receptances line by line of each DOF in turn, so that an output's responses to the
        // lines are a combination of whole rows.
        let n = self.n;
        let by_dof = &mut by_dof[..n * L];
        for (l, r) in self.by_line.chunks_exact(n).enumerate() {
            for (j, &x) in r.iter().enumerate() {
                by_dof[j * L + l] = x;
            }
        }
        let row = |j: usize| -> [Complex64; L] { by_dof[j * L..(j + 1) * L].try_into().unwrap() };
        let (z, th, ph) = (row(0), row(1), row(2));
        let mut bseat = [Complex64::ZERO; L];
        for l in 0..L {
            bseat[l] = z[l] + th[l] * seat.x_m + ph[l] * seat.y_m;
        }
        // Each acceleration is -omega^2 times its displacement: omega^4 times the form.
        let w4 = self.w2 * self.w2;
        let (qz, qth, qph) = (w4 * self.form(&z), w4 * self.form(&th), w4 * self.form(&ph));
        g[Layout::VERTICAL] = qz;
        g[Layout::PITCH] = qth;
        g[Layout::ROLL] = qph;
        g[Layout::WEIGHTED_SEAT] = self.wk2 * w4 * self.form(&bseat);
        g[Layout::WEIGHTED_PITCH] = self.we2 * qth;
        g[Layout::WEIGHTED_ROLL] = self.we2 * qph;
        for (w, wheel) in system.wheels.iter().enumerate() {
            // The tyre's force: its impedance times the road under the wheel less the wheel's
            // motion (|impedance|^2 times the form of the deflection).
            let mut b = row(wheel.dof);
            for b in &mut b {
                *b = -*b;
            }
            b[self.line_of_wheel[w]] += self.phase[w].unwrap_or(Complex64::ONE);
            g[layout.force(w)] = self.tyre[w].norm_sqr() * self.form(&b);
            let mut b = [Complex64::ZERO; L];
            for &(dof, c) in &wheel.travel {
                let r = row(dof);
                for l in 0..L {
                    b[l] += r[l] * c;
                }
            }
            g[layout.travel(w)] = self.form(&b);
        }
    }
}
