//! The coherence of an isotropic road between two wheel paths (§1.14).
//!
//! An isotropic surface whose two-dimensional spectrum falls as kappa^-(w+1) has, between two
//! parallel lines a lateral distance b apart, the cross-spectrum G_d(n) gamma(2 pi n b) with
//! gamma(x) = 2^(1 - nu) / Gamma(nu) x^nu K_nu(x), nu = w / 2 (Dodds and Robson 1973; K_nu the
//! modified Bessel function of the second kind). gamma(0) = 1; for w = 2, gamma(x) = x K_1(x).

mod k1;

/// Beyond this argument gamma is below 1e-300 for every accepted waviness (x^nu e^-x with
/// nu <= 5): taken as 0, where K_nu underflows and I_nu overflows.
pub const NEGLIGIBLE_ARGUMENT: f64 = 700.0;

/// gamma(x) = 2^(1 - nu) / Gamma(nu) x^nu K_nu(x) for nu > 0, x >= 0 (see [`Isotropic`]).
pub fn isotropic(nu: f64, x: f64) -> f64 {
    Isotropic::new(nu).at(x)
}

/// The coherence of one order nu, with what depends on nu alone found once: a model road's
/// sweep reads it at every (speed, frequency) and lateral distance.
///
/// K_nu is `puruspe::besselik`'s (Temme's series below x = 2, Steed's continued fraction CF2
/// above, then the upward recurrence in order; Numerical Recipes' `bessik`) with the same
/// arithmetic, so the same bits, but without its I_nu: that needs the continued fraction CF1,
/// whose iterations grow as x (hundreds at a slow speed's short wavelengths), and gamma does not
/// use it. Near 0 the product x^nu K_nu(x) tends to 2^(nu-1) Gamma(nu), so gamma tends to 1
/// (rounding above 1 is clipped). The default waviness (nu = 1) has an evaluation of its own,
/// [`gamma_1`], several times faster.
#[derive(Debug, Clone, Copy)]
pub struct Isotropic {
    nu: f64,
    /// 2^(1 - nu) / Gamma(nu).
    scale: f64,
    /// nu = nl + xmu, |xmu| <= 1/2.
    nl: usize,
    xmu: f64,
    /// Temme's series constants (x < 2): pi xmu / sin(pi xmu), Gamma_1, Gamma_2 and
    /// 1/Gamma(1 + xmu), 1/Gamma(1 - xmu) as NR's `beschb` gives them.
    fact: f64,
    gam1: f64,
    gam2: f64,
    gampl: f64,
    gammi: f64,
}

const MAXIT: usize = 10000;
const EPS: f64 = f64::EPSILON;

impl Isotropic {
    /// The coherence of order `nu` (> 0; `nu` = w / 2).
    pub fn new(nu: f64) -> Self {
        let nl = (nu + 0.5) as usize;
        let xmu = nu - nl as f64;
        let pimu = std::f64::consts::PI * xmu;
        let fact = if pimu.abs() < EPS {
            1f64
        } else {
            pimu / pimu.sin()
        };
        let xx = 8.0 * xmu.powi(2) - 1f64;
        let gam1 = chebev(xx, &C1, 7);
        let gam2 = chebev(xx, &C2, 8);
        Self {
            nu,
            scale: 2f64.powf(1.0 - nu) / puruspe::gamma(nu),
            nl,
            xmu,
            fact,
            gam1,
            gam2,
            gampl: gam2 - xmu * gam1,
            gammi: gam2 + xmu * gam1,
        }
    }

    /// gamma(x) for x >= 0.
    pub fn at(&self, x: f64) -> f64 {
        let nu = self.nu;
        if x <= 0.0 {
            return 1.0;
        }
        if x >= NEGLIGIBLE_ARGUMENT {
            return 0.0;
        }
        // x^nu K_nu(x) stays finite down to x ~ 1e-60 for nu <= 5; below it gamma is 1 to
        // double precision for nu >= 1 (1 - gamma ~ x^2 ln x), and for nu < 1 K_nu(x) ~ x^-nu
        // cannot overflow.
        let x = if nu >= 1.0 { x.max(1e-60) } else { x };
        if nu == 1.0 {
            return gamma_1(x);
        }
        (self.scale * x.powf(nu) * self.k(x)).min(1.0)
    }

    /// K_nu(x), x > 0: `puruspe::besselik(nu, x).1`, bit for bit (a series or continued
    /// fraction that does not converge in [`MAXIT`] terms gives its last partial value, never a
    /// panic).
    pub fn k(&self, x: f64) -> f64 {
        let xmu = self.xmu;
        let xmu2 = xmu.powi(2);
        let xi = 1.0 / x;
        let xi2 = 2.0 * xi;
        let mut rkmu: f64;
        let mut rk1: f64;
        if x < 2.0 {
            let x2 = 0.5 * x;
            let d = -x2.ln();
            let e = xmu * d;
            let fact2 = if e.abs() < EPS { 1f64 } else { e.sinh() / e };
            let mut ff = self.fact * (self.gam1 * e.cosh() + self.gam2 * fact2 * d);
            let mut sum = ff;
            let e = e.exp();
            let mut p = 0.5 * e / self.gampl;
            let mut q = 0.5 / (e * self.gammi);
            let mut c = 1f64;
            let d = x2.powi(2);
            let mut sum1 = p;
            for i in 1..=MAXIT {
                let i_f64 = i as f64;
                ff = (i_f64 * ff + p + q) / (i_f64 * i_f64 - xmu2);
                c *= d / i_f64;
                p /= i_f64 - xmu;
                q /= i_f64 + xmu;
                let del = c * ff;
                sum += del;
                let del1 = c * (p - i_f64 * ff);
                sum1 += del1;
                if del.abs() < sum.abs() * EPS {
                    break;
                }
            }
            rkmu = sum;
            rk1 = sum1 * xi2;
        } else {
            let mut b = 2.0 * (1.0 + x);
            let mut d = 1f64 / b;
            let mut h = d;
            let mut delh = d;
            let mut q1 = 0f64;
            let mut q2 = 1f64;
            let a1 = 0.25 - xmu2;
            let mut q = a1;
            let mut c = a1;
            let mut a = -a1;
            let mut s = 1.0 + q * delh;
            for i in 1..MAXIT {
                let i_f64 = i as f64;
                a -= 2.0 * i_f64;
                c = -a * c / (i_f64 + 1.0);
                let q_new = (q1 - b * q2) / a;
                q1 = q2;
                q2 = q_new;
                q += c * q_new;
                b += 2.0;
                d = 1.0 / (b + a * d);
                delh *= b * d - 1.0;
                h += delh;
                let dels = q * delh;
                s += dels;
                if (dels / s).abs() <= EPS {
                    break;
                }
            }
            h *= a1;
            rkmu = (std::f64::consts::PI / (2.0 * x)).sqrt() * (-x).exp() / s;
            rk1 = rkmu * (xmu + x + 0.5 - h) * xi;
        }
        for i in 1..=self.nl {
            let i_f64 = i as f64;
            let rktemp = (xmu + i_f64) * xi2 * rk1 + rkmu;
            rkmu = rk1;
            rk1 = rktemp;
        }
        rkmu
    }
}

/// gamma(x) = x K_1(x) for 0 < x < [`NEGLIGIBLE_ARGUMENT`], the default waviness w = 2 (nu = 1),
/// to within 2 ulp of the exact value on 1e-60 to 700 (the generator's check against mpmath).
///
/// Written here because a model road's sweep on several wheel paths reads gamma at every
/// (speed, frequency) and lateral distance, and the general order's K_nu (Temme's series, Steed's
/// continued fraction: tens of iterations with a division each) was half of such a sweep; no
/// maintained pure-Rust crate has K_1 of its own. Below x = 2 the power series of
/// x K_1(x) = 1 + y (2 ln(x/2) S_I(y) - S_P(y)), y = x^2/4 (I_1(x) = (x/2) S_I(y); Abramowitz and
/// Stegun 9.6.11), above it sqrt(x) e^-x times a Chebyshev series in 1/x of sqrt(x) e^x K_1(x) on
/// three pieces; the coefficients are generated by scripts/gen_k1_chebyshev.py (mpmath) into
/// `k1.rs`. Near 0 the value tends to 1 (rounding above 1 is clipped).
fn gamma_1(x: f64) -> f64 {
    if x <= 2.0 {
        let y = 0.25 * x * x;
        let (si, sp) = (horner(&k1::S_I, y), horner(&k1::S_P, y));
        return (1.0 + y * (2.0 * (0.5 * x).ln() * si - sp)).min(1.0);
    }
    let g = if x < 4.0 {
        clenshaw(&k1::NEAR, 8.0 / x - 3.0)
    } else if x < 12.0 {
        clenshaw(&k1::MID, 12.0 / x - 2.0)
    } else {
        clenshaw(&k1::FAR, 24.0 / x - 1.0)
    };
    x.sqrt() * (-x).exp() * g
}

/// sum_k c_k y^k.
#[inline]
fn horner(c: &[f64], y: f64) -> f64 {
    c.iter().rev().fold(0.0, |s, &a| s * y + a)
}

/// sum_k c_k T_k(t) (Clenshaw's recurrence), `c[0]` already halved.
#[inline]
fn clenshaw(c: &[f64], t: f64) -> f64 {
    let (mut b1, mut b2) = (0.0, 0.0);
    for &a in c[1..].iter().rev() {
        (b1, b2) = (a + 2.0 * t * b1 - b2, b1);
    }
    c[0] + t * b1 - b2
}

/// Chebyshev evaluation (NR's `chebev`, as `puruspe` has it).
fn chebev(x: f64, c: &[f64], m: usize) -> f64 {
    let mut d = 0f64;
    let mut dd = 0f64;
    for j in (1..m).rev() {
        let sv = d;
        d = 2f64 * x * d - dd + c[j];
        dd = sv;
    }
    x * d - dd + 0.5 * c[0]
}

/// NR's `beschb` coefficients of Gamma_1 and Gamma_2 (as `puruspe` has them).
#[allow(clippy::excessive_precision)]
const C1: [f64; 7] = [
    -1.142022680371168e0,
    6.5165112670737e-3,
    3.087090173086e-4,
    -3.4706269649e-6,
    6.9437664e-9,
    3.67795e-11,
    -1.356e-13,
];

#[allow(clippy::excessive_precision)]
const C2: [f64; 8] = [
    1.843740587300905e0,
    -7.68528408447867e-2,
    1.2719271366546e-3,
    -4.9717367042e-6,
    -3.31261198e-8,
    2.423096e-10,
    -1.702e-13,
    -1.49e-15,
];

#[cfg(test)]
mod tests {
    use super::*;

    /// The K_nu without I_nu is puruspe's, bit for bit, on both branches and across the orders a
    /// waviness in (0, 10] gives (the values themselves are held against scipy.special.kv in
    /// tests/axles.rs).
    #[test]
    fn k_is_puruspe_s_bit_for_bit() {
        for nu in [
            0.05, 0.25, 0.5, 0.7, 1.0, 1.25, 1.5, 2.0, 2.5, 3.3, 4.5, 5.0,
        ] {
            let c = Isotropic::new(nu);
            for i in 0..=400 {
                // 1e-60 to 700, log-spaced, and both sides of the branch at 2.
                let x = 1e-60 * (700e60f64).powf(f64::from(i) / 400.0);
                for x in [x, 2.0, 2.0 - 1e-15, 2.0 + 1e-15] {
                    let (_, k, _, _) = puruspe::besselik(nu, x);
                    assert_eq!(c.k(x).to_bits(), k.to_bits(), "K_{nu}({x})");
                }
            }
        }
    }

    /// The precomputed factor gives the product the one-call formula gives (nu = 1 has its own
    /// evaluation, below).
    #[test]
    fn gamma_is_the_formula_bit_for_bit() {
        for nu in [0.5, 1.5, 2.5] {
            let c = Isotropic::new(nu);
            for x in [1e-70, 1e-3, 0.5, 1.2572, 1.999, 2.0, 7.5, 60.0, 699.0] {
                let xc = if nu >= 1.0 { f64::max(x, 1e-60) } else { x };
                let (_, k, _, _) = puruspe::besselik(nu, xc);
                let want = (2f64.powf(1.0 - nu) / puruspe::gamma(nu) * xc.powf(nu) * k).min(1.0);
                assert_eq!(c.at(x).to_bits(), want.to_bits(), "gamma_{nu}({x})");
            }
            assert_eq!((c.at(0.0), c.at(700.0)), (1.0, 0.0));
        }
    }

    /// x K_1(x) of the default waviness is puruspe's general order's to 1e-14 relative, from
    /// 1e-60 to 700 and at the pieces' ends (the values themselves are held against scipy.special.k1
    /// in tests/axles.rs).
    #[test]
    fn gamma_1_is_puruspe_s_to_1e_14() {
        let c = Isotropic::new(1.0);
        let mut xs: Vec<f64> = (0..=4000)
            .map(|i| 1e-60 * (699.9e60f64).powf(f64::from(i) / 4000.0))
            .collect();
        for edge in [2.0f64, 4.0, 12.0] {
            xs.extend([
                edge,
                f64::from_bits(edge.to_bits() - 1),
                f64::from_bits(edge.to_bits() + 1),
            ]);
        }
        xs.push(699.999);
        for x in xs {
            let (_, k, _, _) = puruspe::besselik(1.0, x.max(1e-60));
            let want = (x.max(1e-60) * k).min(1.0);
            let got = c.at(x);
            assert!(
                (got - want).abs() <= 1e-14 * want,
                "gamma_1({x}) = {got}, puruspe {want}"
            );
        }
        assert_eq!((c.at(0.0), c.at(5e-324), c.at(700.0)), (1.0, 1.0, 0.0));
    }
}
