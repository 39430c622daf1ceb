//! Ride comfort of a seated occupant (ISO 2631-1:1997): the frequency weightings Wk and We, the
//! seat point, the weighted RMS values, the vibration total value and the Annex C reactions.
//!
//! The weightings are the band-limited transfer functions of ISO 2631-1 Annex A (as ISO 8041-1
//! writes them), with p = i 2 pi f and omega_k = 2 pi f_k:
//! H = Hh Hl Ht Hs, Hh = p^2/(p^2 + omega1 p/Q1 + omega1^2), Hl = omega2^2/(p^2 + omega2 p/Q2 +
//! omega2^2), Ht = (1 + p/omega3)/(1 + p/(Q4 omega4) + p^2/omega4^2), Hs = (p^2 + omega5 p/Q5 +
//! omega5^2)/(p^2 + omega6 p/Q6 + omega6^2) (omega5^2/omega6^2 is the gain below the step, 1 above).
//! The seat's vertical inertance is I_s = I_z + seat_x_m I_theta (pitch front-up positive), and
//! a_v = sqrt(a_wz^2 + (k a_wtheta)^2) with k = 0.4 m/rad for pitch on a seat.

use super::ride::Seat;
use super::InvalidInput;
use num_complex::Complex64;
use serde::Serialize;
use std::f64::consts::{FRAC_1_SQRT_2, PI};
use utoipa::ToSchema;

/// Largest accepted distance of the seat point from the CG, ahead or behind (m).
pub const MAX_SEAT_X_M: f64 = 100.0;
/// The multiplying factor k of the pitch weighted RMS in the vibration total value (m/rad:
/// ISO 2631-1 Table 1, rotational vibration on a seat surface).
pub const PITCH_FACTOR_M_RAD: f64 = 0.4;
/// The multiplying factor k of the roll weighted RMS in the vibration total value (m/rad:
/// ISO 2631-1 Table 1, rotational vibration on a seat surface).
pub const ROLL_FACTOR_M_RAD: f64 = 0.63;
/// High-pass band limit f1 of every weighting (Hz).
pub const BAND_LOW_HZ: f64 = 0.4;
/// Low-pass band limit f2 of every weighting (Hz).
pub const BAND_HIGH_HZ: f64 = 100.0;
/// Quality factor Q1 = Q2 of the band-limiting filters.
pub const BAND_Q: f64 = FRAC_1_SQRT_2;

/// One frequency weighting of ISO 2631-1 Annex A.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Weighting {
    /// f3 (Hz) of the acceleration-velocity transition.
    pub f3_hz: f64,
    /// f4 (Hz) of the acceleration-velocity transition.
    pub f4_hz: f64,
    /// Q4 of the acceleration-velocity transition.
    pub q4: f64,
    /// The upward step (f5 Hz, Q5, f6 Hz, Q6), where the weighting has one.
    pub step: Option<(f64, f64, f64, f64)>,
}

/// Wk, vertical (z-axis) acceleration on a seat.
pub const WK: Weighting = Weighting {
    f3_hz: 12.5,
    f4_hz: 12.5,
    q4: 0.63,
    step: Some((2.37, 0.91, 3.35, 0.91)),
};

/// We, rotational (pitch, roll, yaw) acceleration on a seat.
pub const WE: Weighting = Weighting {
    f3_hz: 1.0,
    f4_hz: 1.0,
    q4: 0.63,
    step: None,
};

impl Weighting {
    /// The complex weighting at `f_hz` (dimensionless).
    pub fn at(&self, f_hz: f64) -> Complex64 {
        let p = Complex64::new(0.0, 2.0 * PI * f_hz);
        let w = |f: f64| 2.0 * PI * f;
        let second = |wk: f64, q: f64| p * p + p * (wk / q) + wk * wk;
        let (w1, w2) = (w(BAND_LOW_HZ), w(BAND_HIGH_HZ));
        let high_pass = p * p / second(w1, BAND_Q);
        let low_pass = w2 * w2 / second(w2, BAND_Q);
        let (w3, w4) = (w(self.f3_hz), w(self.f4_hz));
        let transition = (1.0 + p / w3) / (1.0 + p / (self.q4 * w4) + p * p / (w4 * w4));
        let step = match self.step {
            Some((f5, q5, f6, q6)) => second(w(f5), q5) / second(w(f6), q6),
            None => Complex64::ONE,
        };
        high_pass * low_pass * transition * step
    }
}

/// Where the occupant sits: checked when made, so the seat is a finite distance of at most
/// [`MAX_SEAT_X_M`] from the CG ahead or behind, and to either side. The default is the CG.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Comfort {
    seat_x_m: f64,
    seat_y_m: f64,
}

impl Comfort {
    /// The seat point `seat_x_m` ahead of the CG (m; negative is behind).
    ///
    /// # Errors
    /// `comfort.seat_x_m` when it is not finite or farther than [`MAX_SEAT_X_M`] from the CG.
    pub fn new(seat_x_m: f64) -> Result<Self, InvalidInput> {
        let x = seat_x_m;
        if !x.is_finite() {
            return Err(InvalidInput::new(
                "comfort.seat_x_m",
                x,
                "must be a finite number",
            ));
        }
        if x.abs() > MAX_SEAT_X_M {
            return Err(InvalidInput::new(
                "comfort.seat_x_m",
                x,
                format!(
                    "must be within {MAX_SEAT_X_M} m of the CG (ahead positive, behind negative)"
                ),
            ));
        }
        Ok(Self {
            seat_x_m,
            seat_y_m: 0.0,
        })
    }

    /// The seat point `seat_x_m` ahead of the CG and `seat_y_m` to its left (m; the lateral
    /// position matters to a vehicle that rolls).
    ///
    /// # Errors
    /// As [`Comfort::new`], and `comfort.seat_y_m` likewise.
    pub fn at(seat_x_m: f64, seat_y_m: f64) -> Result<Self, InvalidInput> {
        let mut c = Self::new(seat_x_m)?;
        let y = seat_y_m;
        if !y.is_finite() {
            return Err(InvalidInput::new(
                "comfort.seat_y_m",
                y,
                "must be a finite number",
            ));
        }
        if y.abs() > MAX_SEAT_X_M {
            return Err(InvalidInput::new(
                "comfort.seat_y_m",
                y,
                format!(
                    "must be within {MAX_SEAT_X_M} m of the CG (left positive, right negative)"
                ),
            ));
        }
        c.seat_y_m = y;
        Ok(c)
    }

    /// The seat point ahead of the CG (m).
    pub fn seat_x_m(&self) -> f64 {
        self.seat_x_m
    }

    /// The seat point left of the CG (m).
    pub fn seat_y_m(&self) -> f64 {
        self.seat_y_m
    }

    /// The seat point.
    pub fn seat(&self) -> Seat {
        Seat {
            x_m: self.seat_x_m,
            y_m: self.seat_y_m,
        }
    }
}

/// The likely reaction to a vibration total value, ISO 2631-1 Annex C (public transport). The
/// ranges overlap on purpose; serialised as snake_case of the standard's wording.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, ToSchema)]
#[serde(rename_all = "snake_case")]
pub enum ComfortReaction {
    /// "Not uncomfortable": below 0.315 m/s^2.
    NotUncomfortable,
    /// "A little uncomfortable": 0.315 to 0.63 m/s^2.
    ALittleUncomfortable,
    /// "Fairly uncomfortable": 0.5 to 1 m/s^2.
    FairlyUncomfortable,
    /// "Uncomfortable": 0.8 to 1.6 m/s^2.
    Uncomfortable,
    /// "Very uncomfortable": 1.25 to 2.5 m/s^2.
    VeryUncomfortable,
    /// "Extremely uncomfortable": above 2 m/s^2.
    ExtremelyUncomfortable,
}

/// Annex C: each reaction with its range of a_v (m/s^2). A range holds its ends, but for the
/// open ends of the first (below 0.315) and of the last (above 2).
pub const REACTIONS: [(ComfortReaction, f64, f64); 6] = [
    (ComfortReaction::NotUncomfortable, 0.0, 0.315),
    (ComfortReaction::ALittleUncomfortable, 0.315, 0.63),
    (ComfortReaction::FairlyUncomfortable, 0.5, 1.0),
    (ComfortReaction::Uncomfortable, 0.8, 1.6),
    (ComfortReaction::VeryUncomfortable, 1.25, 2.5),
    (ComfortReaction::ExtremelyUncomfortable, 2.0, f64::INFINITY),
];

/// Every reaction whose range holds `a_v` (m/s^2), mildest first; none for a NaN.
pub fn reactions(a_v: f64) -> Vec<ComfortReaction> {
    let last = REACTIONS.len() - 1;
    REACTIONS
        .iter()
        .enumerate()
        .filter(|&(i, &(_, lo, hi))| match i {
            0 => a_v >= lo && a_v < hi,
            _ if i == last => a_v > lo,
            _ => a_v >= lo && a_v <= hi,
        })
        .map(|(_, &(r, _, _))| r)
        .collect()
}

/// a_v = sqrt(a_wz^2 + (k a_wtheta)^2), k = [`PITCH_FACTOR_M_RAD`].
pub fn vibration_total_value(a_wz: f64, a_wtheta: f64) -> f64 {
    a_wz.hypot(PITCH_FACTOR_M_RAD * a_wtheta)
}

/// The comfort figures at one speed (JSON `comfort`).
#[derive(Debug, Clone, PartialEq, Serialize, ToSchema)]
pub struct ComfortFigures {
    /// The seat point ahead of the CG (m) the vertical figure is for.
    pub seat_x_m: f64,
    /// The seat point left of the CG (m); vehicles on axles only.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub seat_y_m: Option<f64>,
    /// a_wz: Wk-weighted RMS of the seat point's vertical acceleration (m/s^2).
    pub weighted_vertical_rms_m_s2: f64,
    /// a_wtheta: We-weighted RMS of the body's pitch acceleration (rad/s^2).
    pub weighted_pitch_rms_rad_s2: f64,
    /// a_wphi: We-weighted RMS of the body's roll acceleration (rad/s^2); vehicles on axles only.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub weighted_roll_rms_rad_s2: Option<f64>,
    /// a_v = sqrt(a_wz^2 + (0.4 m/rad a_wtheta)^2 [+ (0.63 m/rad a_wphi)^2 on axles]) (m/s^2).
    pub vibration_total_value_m_s2: f64,
    /// Every ISO 2631-1 Annex C reaction whose range holds a_v, mildest first.
    pub reactions: Vec<ComfortReaction>,
}

impl ComfortFigures {
    /// The figures from the two weighted RMS values.
    pub fn new(seat_x_m: f64, a_wz: f64, a_wtheta: f64) -> Self {
        let a_v = vibration_total_value(a_wz, a_wtheta);
        Self {
            seat_x_m,
            seat_y_m: None,
            weighted_vertical_rms_m_s2: a_wz,
            weighted_pitch_rms_rad_s2: a_wtheta,
            weighted_roll_rms_rad_s2: None,
            vibration_total_value_m_s2: a_v,
            reactions: reactions(a_v),
        }
    }

    /// The figures of a vehicle that rolls: a_v = sqrt(a_wz^2 + (0.4 a_wtheta)^2 + (0.63 a_wphi)^2).
    pub fn with_roll(seat: Seat, a_wz: f64, a_wtheta: f64, a_wphi: f64) -> Self {
        let a_v = vibration_total_value(a_wz, a_wtheta).hypot(ROLL_FACTOR_M_RAD * a_wphi);
        Self {
            seat_x_m: seat.x_m,
            seat_y_m: Some(seat.y_m),
            weighted_vertical_rms_m_s2: a_wz,
            weighted_pitch_rms_rad_s2: a_wtheta,
            weighted_roll_rms_rad_s2: Some(a_wphi),
            vibration_total_value_m_s2: a_v,
            reactions: reactions(a_v),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::close::assert_close;

    #[test]
    fn weightings_meet_the_iso_8041_check_values() {
        // ISO 8041-1 Annex B (as SPEC §1.7 quotes them, four significant figures).
        let checks = [
            (1.0, 0.4825, 0.8798),
            (3.981, 0.9648, 0.2543),
            (7.943, 1.037, 0.1263),
            (15.85, 0.7743, 0.06314),
        ];
        for (f, wk, we) in checks {
            assert_close(format_args!("|Wk({f})|"), WK.at(f).norm(), wk, 1e-3, 0.0);
            assert_close(format_args!("|We({f})|"), WE.at(f).norm(), we, 1e-3, 0.0);
        }
    }

    #[test]
    fn reactions_are_every_overlapping_range_that_holds_the_value() {
        use ComfortReaction::*;
        assert_eq!(reactions(0.0), [NotUncomfortable]);
        assert_eq!(reactions(0.315), [ALittleUncomfortable]);
        assert_eq!(reactions(0.55), [ALittleUncomfortable, FairlyUncomfortable]);
        assert_eq!(reactions(0.9), [FairlyUncomfortable, Uncomfortable]);
        assert_eq!(reactions(1.3), [Uncomfortable, VeryUncomfortable]);
        assert_eq!(reactions(2.0), [VeryUncomfortable]);
        assert_eq!(reactions(2.2), [VeryUncomfortable, ExtremelyUncomfortable]);
        assert_eq!(reactions(30.0), [ExtremelyUncomfortable]);
        assert!(reactions(f64::NAN).is_empty());
        // Every non-negative value has a reaction.
        for i in 0..1000 {
            assert!(!reactions(i as f64 * 0.004).is_empty());
        }
        let json = serde_json::to_string(&ALittleUncomfortable).unwrap();
        assert_eq!(json, "\"a_little_uncomfortable\"");
    }

    #[test]
    fn a_seat_beyond_the_bound_is_refused_by_name() {
        for x in [100.5, -101.0, f64::NAN, f64::INFINITY] {
            let e = Comfort::new(x).unwrap_err();
            assert_eq!(e.field, "comfort.seat_x_m");
        }
        for x in [0.0, 100.0, -100.0, 0.6] {
            Comfort::new(x).unwrap();
        }
    }
}
