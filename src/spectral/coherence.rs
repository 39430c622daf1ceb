//! The coherence of an isotropic road between two wheel paths (§1.14).
//!
//! An isotropic surface whose two-dimensional spectrum falls as kappa^-(w+1) has, between two
//! parallel lines a lateral distance b apart, the cross-spectrum G_d(n) gamma(2 pi n b) with
//! gamma(x) = 2^(1 - nu) / Gamma(nu) x^nu K_nu(x), nu = w / 2 (Dodds and Robson 1973; K_nu the
//! modified Bessel function of the second kind). gamma(0) = 1; for w = 2, gamma(x) = x K_1(x).

/// Beyond this argument gamma is below 1e-300 for every accepted waviness (x^nu e^-x with
/// nu <= 5): taken as 0, where K_nu underflows and I_nu overflows.
pub const NEGLIGIBLE_ARGUMENT: f64 = 700.0;

/// gamma(x) = 2^(1 - nu) / Gamma(nu) x^nu K_nu(x) for nu > 0, x >= 0.
///
/// K_nu of fractional order from `puruspe` (Temme's series and Steed's continued fraction, as
/// Numerical Recipes' `bessik`); near 0 the product x^nu K_nu(x) tends to 2^(nu-1) Gamma(nu), so
/// gamma tends to 1 (rounding above 1 is clipped).
pub fn isotropic(nu: f64, x: f64) -> f64 {
    if x <= 0.0 {
        return 1.0;
    }
    if x >= NEGLIGIBLE_ARGUMENT {
        return 0.0;
    }
    // x^nu K_nu(x) stays finite down to x ~ 1e-60 for nu <= 5; below it gamma is 1 to double
    // precision for nu >= 1 (1 - gamma ~ x^2 ln x), and for nu < 1 K_nu(x) ~ x^-nu cannot overflow.
    let x = if nu >= 1.0 { x.max(1e-60) } else { x };
    let (_, k, _, _) = puruspe::besselik(nu, x);
    (2f64.powf(1.0 - nu) / puruspe::gamma(nu) * x.powf(nu) * k).min(1.0)
}
