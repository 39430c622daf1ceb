//! One grid point of a vehicle symmetric about its centre line on an isotropic model road: the
//! quadratic form of [`super::lines`] split into the lines' in-phase and anti-phase halves.
//!
//! The road's lines pair as mirror images (an axle's left wheel at y, its right wheel at -y), so
//! its spectral matrix over (left lines, right lines) is [[A, B], [B, A]], with
//! A_lm = S_u gamma(|y_l - y_m|) and B_lm = S_u gamma(y_l + y_m), both real and symmetric. With sigma = b_L + b_R and
//! delta = b_L - b_R of an output's responses b to the lines, its PSD b^H S b is
//! `sigma^H (A + B) sigma / 2 + delta^H (A - B) delta / 2`: two forms over P pairs in place of
//! one over 2P lines. A symmetric vehicle's heave and pitch do not respond to the anti-phase half
//! nor its roll to the in-phase half (their other form is zero), and its right wheel's force and
//! travel mirror the left's (sigma the same, delta negated: the same forms), so only the left
//! wheels are formed. The receptances to an axle's two wheels together and in anti-phase do not
//! depend on the speed: [`Mirror`] keeps them per point (half the DOFs each), so a point sums
//! one term per axle rather than one per wheel.

use super::{times, Layout, Seat};
use crate::spectral::vehicle::axles::MAX_AXLES;
use crate::spectral::vehicle::{Kind, System, Track};
use num_complex::Complex64;

/// The most in-phase DOFs (heave, pitch, each axle's left wheel) and anti-phase ones (roll and
/// each left wheel).
const MAX_SYM: usize = 2 + MAX_AXLES;
const MAX_ANTI: usize = 1 + MAX_AXLES;

/// A vehicle on axles symmetric about its centre line, its receptances by axle: at point p, axle
/// a, `sym[(p * axles + a) * (2 + axles) + k]` is the response of in-phase DOF k (heave, pitch,
/// then the left wheel of each axle) to the axle's two wheels driven together, and
/// `anti[(p * axles + a) * (1 + axles) + k]` that of anti-phase DOF k (roll, then each left
/// wheel) to its left wheel up and its right wheel down.
#[derive(Debug, Clone)]
pub(super) struct Mirror {
    axles: usize,
    sym: Vec<Complex64>,
    anti: Vec<Complex64>,
}

impl Mirror {
    /// The mirror form of `system`'s receptances `h` (point p, wheel w, DOF j at
    /// `h[(p * wheels + w) * n + j]`), where the system is a vehicle on axles (DOFs heave, pitch,
    /// roll, then each axle's left and right wheel; wheels axle by axle, left then right) whose
    /// M, C, K and wheels are exactly unchanged by the mirror (left and right wheel swapped, roll
    /// negated); `None` otherwise.
    pub(super) fn new(system: &System, h: &[Complex64]) -> Option<Self> {
        if system.kind != Kind::Axles || !symmetric(system) {
            return None;
        }
        let n = system.n();
        let axles = system.wheels.len() / 2;
        let sym_dofs: Vec<usize> = [0, 1].into_iter().chain(left_dofs(axles)).collect();
        let anti_dofs: Vec<usize> = [2].into_iter().chain(left_dofs(axles)).collect();
        let points = h.len() / (2 * axles * n);
        let mut sym = Vec::with_capacity(points * axles * sym_dofs.len());
        let mut anti = Vec::with_capacity(points * axles * anti_dofs.len());
        for pair in h.chunks_exact(2 * n) {
            let (left, right) = pair.split_at(n);
            sym.extend(sym_dofs.iter().map(|&j| left[j] + right[j]));
            anti.extend(anti_dofs.iter().map(|&j| left[j] - right[j]));
        }
        Some(Self { axles, sym, anti })
    }

    /// Point p's in-phase and anti-phase receptances.
    pub(super) fn at(&self, p: usize) -> (&[Complex64], &[Complex64]) {
        let (a, s, d) = (self.axles, 2 + self.axles, 1 + self.axles);
        (
            &self.sym[p * a * s..(p + 1) * a * s],
            &self.anti[p * a * d..(p + 1) * a * d],
        )
    }
}

/// The left wheels' DOFs of a vehicle on `axles` axles.
fn left_dofs(axles: usize) -> impl Iterator<Item = usize> {
    (0..axles).map(|a| 3 + 2 * a)
}

/// Whether `system` (a vehicle on axles) is its own mirror image, exactly: DOF j's image is j
/// with each axle's left and right wheel swapped, roll's sign reversed.
fn symmetric(system: &System) -> bool {
    let n = system.n();
    let wheels = &system.wheels;
    if !(wheels.len() % 2 == 0 && n == 3 + wheels.len() && system.roll) {
        return false;
    }
    let image = |j: usize| -> (usize, f64) {
        match j {
            0 | 1 => (j, 1.0),
            2 => (2, -1.0),
            _ => (if (j - 3) % 2 == 0 { j + 1 } else { j - 1 }, 1.0),
        }
    };
    let wheels_mirror = wheels.chunks_exact(2).enumerate().all(|(a, pair)| {
        let (l, r) = (&pair[0], &pair[1]);
        l.track == Track::Left
            && r.track == Track::Right
            && (l.dof, r.dof) == (3 + 2 * a, 4 + 2 * a)
            && r.y_m == -l.y_m
            && (r.x_m, r.behind_front_m) == (l.x_m, l.behind_front_m)
            && (r.tyre_stiffness_n_m, r.tyre_damping_n_s_m)
                == (l.tyre_stiffness_n_m, l.tyre_damping_n_s_m)
    });
    wheels_mirror
        && (0..n).all(|i| {
            let (pi, si) = image(i);
            system.mass[pi] == system.mass[i]
                && (0..n).all(|j| {
                    let (pj, sj) = image(j);
                    system.stiffness[(pi, pj)] * si * sj == system.stiffness[(i, j)]
                        && system.damping[(pi, pj)] * si * sj == system.damping[(i, j)]
                })
        })
}

/// The model road's lines as mirror pairs: pair l is line `left[l]` (at y > 0) and line
/// `right[l]` (at -y), and axle a's wheels run on pair `of_axle[a]`.
#[derive(Debug, Clone)]
pub(super) struct LinePairs {
    left: Vec<usize>,
    right: Vec<usize>,
    of_axle: Vec<usize>,
}

impl LinePairs {
    /// The pairs of a vehicle on axles whose wheels (axle by axle, left then right) run on
    /// `line_of_wheel` at lateral positions `line_y`; `None` unless every line pairs with its
    /// mirror image.
    pub(super) fn new(line_of_wheel: &[usize], line_y: &[f64]) -> Option<Self> {
        let (mut left, mut right, mut of_axle) = (Vec::new(), Vec::new(), Vec::new());
        for wheels in line_of_wheel.chunks(2) {
            let &[l, r] = wheels else { return None };
            if !(line_y[l] > 0.0 && line_y[r] == -line_y[l]) {
                return None;
            }
            of_axle.push(match left.iter().position(|&x| x == l) {
                Some(k) if right[k] == r => k,
                Some(_) => return None,
                None => {
                    left.push(l);
                    right.push(r);
                    left.len() - 1
                }
            });
        }
        Some(Self {
            left,
            right,
            of_axle,
        })
    }

    /// Number of pairs.
    pub(super) fn len(&self) -> usize {
        self.left.len()
    }
}

/// One grid point of a symmetric vehicle on an isotropic model road, for [`Pairs::outputs`].
pub(super) struct Pairs<'a> {
    /// [`Mirror::at`] of this point.
    pub(super) sym: &'a [Complex64],
    pub(super) anti: &'a [Complex64],
    pub(super) pairs: &'a LinePairs,
    /// The road's spectral matrix between its `lines` lines (row-major, real).
    pub(super) s: &'a [Complex64],
    pub(super) lines: usize,
    /// Each wheel's delay phase (`None`: exactly 1).
    pub(super) phase: &'a [Option<Complex64>],
    pub(super) tyre: &'a [Complex64],
    pub(super) w2: f64,
    pub(super) wk2: f64,
    pub(super) we2: f64,
}

/// sum_ij m_ij b_i b_j^* for a real symmetric `m` (P x P, row-major), clipped at 0 where
/// rounding takes it below (m is positive semi-definite).
#[inline(always)]
fn form<const P: usize>(m: &[f64; MAX_AXLES * MAX_AXLES], b: &[Complex64; P]) -> f64 {
    let mut q = 0.0;
    for i in 0..P {
        let mut off = 0.0;
        for j in i + 1..P {
            off += m[i * P + j] * (b[i].re * b[j].re + b[i].im * b[j].im);
        }
        q += m[i * P + i] * b[i].norm_sqr() + 2.0 * off;
    }
    q.max(0.0)
}

impl Pairs<'_> {
    /// Every output's PSD at this point into `g` (laid out by `layout`), the seat at `seat`:
    /// [`Self::outputs_on`] with the pair count a constant, so that each form is unrolled.
    pub(super) fn outputs(&self, system: &System, layout: &Layout, seat: Seat, g: &mut [f64]) {
        match self.pairs.len() {
            1 => self.outputs_on::<1>(system, layout, seat, g),
            2 => self.outputs_on::<2>(system, layout, seat, g),
            3 => self.outputs_on::<3>(system, layout, seat, g),
            4 => self.outputs_on::<4>(system, layout, seat, g),
            MAX_AXLES => self.outputs_on::<MAX_AXLES>(system, layout, seat, g),
            _ => unreachable!("a vehicle on axles runs on 1 to MAX_AXLES line pairs"),
        }
    }

    fn outputs_on<const P: usize>(
        &self,
        system: &System,
        layout: &Layout,
        seat: Seat,
        g: &mut [f64],
    ) {
        let pairs = self.pairs;
        let axles = pairs.of_axle.len();
        let (ns, na) = (2 + axles, 1 + axles);
        // (A + B) / 2 and (A - B) / 2 from the lines' matrix.
        let (mut ms, mut md) = ([0.0; MAX_AXLES * MAX_AXLES], [0.0; MAX_AXLES * MAX_AXLES]);
        for i in 0..P {
            for j in 0..P {
                let a = self.s[pairs.left[i] * self.lines + pairs.left[j]].re;
                let b = self.s[pairs.left[i] * self.lines + pairs.right[j]].re;
                ms[i * P + j] = 0.5 * (a + b);
                md[i * P + j] = 0.5 * (a - b);
            }
        }
        // Each in-phase and anti-phase DOF's responses to the pairs: its axles' receptances with
        // their delays.
        let mut sig = [[Complex64::ZERO; P]; MAX_SYM];
        let mut del = [[Complex64::ZERO; P]; MAX_ANTI];
        for (a, &l) in pairs.of_axle.iter().enumerate() {
            let ph = self.phase[2 * a];
            for (k, &x) in self.sym[a * ns..(a + 1) * ns].iter().enumerate() {
                sig[k][l] += times(x, ph);
            }
            for (k, &x) in self.anti[a * na..(a + 1) * na].iter().enumerate() {
                del[k][l] += times(x, ph);
            }
        }
        // Each acceleration is -omega^2 times its displacement: omega^4 times the form.
        let w4 = self.w2 * self.w2;
        let (qz, qth, qph) = (
            w4 * form(&ms, &sig[0]),
            w4 * form(&ms, &sig[1]),
            w4 * form(&md, &del[0]),
        );
        g[Layout::VERTICAL] = qz;
        g[Layout::PITCH] = qth;
        g[Layout::ROLL] = qph;
        let mut bseat = sig[0];
        for l in 0..P {
            bseat[l] += sig[1][l] * seat.x_m;
        }
        let mut seat_q = form(&ms, &bseat);
        if seat.y_m != 0.0 {
            seat_q += seat.y_m * seat.y_m * form(&md, &del[0]);
        }
        g[Layout::WEIGHTED_SEAT] = self.wk2 * w4 * seat_q;
        g[Layout::WEIGHTED_PITCH] = self.we2 * qth;
        g[Layout::WEIGHTED_ROLL] = self.we2 * qph;
        for (a, &l) in pairs.of_axle.iter().enumerate() {
            let (w, wheel) = (2 * a, &system.wheels[2 * a]);
            // The tyre's force: its impedance times the road under the wheel less the wheel's
            // motion; the road under a left wheel is the pair's in-phase and anti-phase unit.
            let ph = self.phase[w].unwrap_or(Complex64::ONE);
            let (mut bs, mut bd) = (sig[2 + a], del[1 + a]);
            for b in bs.iter_mut().chain(&mut bd) {
                *b = -*b;
            }
            bs[l] += ph;
            bd[l] += ph;
            let force = self.tyre[w].norm_sqr() * (form(&ms, &bs) + form(&md, &bd));
            // The travel: body point minus the wheel, as the wheel's (DOF, coefficient) list.
            let (mut bs, mut bd) = ([Complex64::ZERO; P], [Complex64::ZERO; P]);
            for &(dof, c) in &wheel.travel {
                let (s, d) = match dof {
                    0 | 1 => (Some(&sig[dof]), None),
                    2 => (None, Some(&del[0])),
                    d => {
                        // A wheel's travel reads the body and its own unsprung DOF only.
                        debug_assert_eq!(d, wheel.dof);
                        (Some(&sig[2 + a]), Some(&del[1 + a]))
                    }
                };
                for l in 0..P {
                    if let Some(s) = s {
                        bs[l] += s[l] * c;
                    }
                    if let Some(d) = d {
                        bd[l] += d[l] * c;
                    }
                }
            }
            let travel = form(&ms, &bs) + form(&md, &bd);
            for w in [w, w + 1] {
                g[layout.force(w)] = force;
                g[layout.travel(w)] = travel;
            }
        }
    }
}

#[cfg(test)]
mod tests;
