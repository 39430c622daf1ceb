//! The numerical core of ridespec: pure, synchronous, no HTTP types.
//!
//! * [`profile`] — a uniformly spaced longitudinal profile (one or more wheel-path tracks).
//! * [`psd`] — its one-sided displacement PSD by Welch's method, and 1/3-octave band averages.
//! * [`iso8608`] — the ISO 8608 roughness class fitted to those bands.
//! * [`iri`] — the International Roughness Index (ASTM E1926, the Golden Car).
//! * [`vehicle`] — the one vehicle abstraction (a linear [`vehicle::System`]), the half-car of
//!   Barbosa (2011), vehicles on 2 to 5 axles, the presets and the modal table.
//! * [`tracks`] — two measured wheel paths: their PSDs and cross-spectral density.
//! * [`coherence`] — an isotropic model road's coherence between two wheel paths.
//! * [`grid`] — the frequency grid of the responses.
//! * [`speeds`] — the listed speeds of the responses.
//! * [`response`] — speed-dependent inertance with the wheelbase delay, and the ride response to a road.
//! * [`ride`] — the per-speed figures behind every response and sweep row (one solve per frequency).
//! * [`models`] — the frequency models of the last few (vehicle, grid) pairs analysed, kept.
//! * [`kept`] — a value many reports share (a kept model's grid and spectra), its JSON written once.
//! * [`comfort`] — ISO 2631-1 weightings, weighted RMS at a seat, vibration total value, reactions.
//! * [`roadholding`] — dynamic tyre load, DLC, contact-loss probability and suspension travel.
//! * [`route`] — where the profile lies: latitude and longitude along its stations.
//! * [`sweep`] — speed ranges and their compact table of figures.
//! * [`report`] — one function that computes the whole analysis of one profile.
//! * [`synthetic`] — random-phase roads of a given ISO 8608 spectrum, and a small seeded generator
//!   (for tests, benches and examples).
//!
//! Every rejection is an [`InvalidInput`] that names the field and the value, so a caller (the HTTP
//! service, the CLI) can report it without knowing where it came from; the one exception is a
//! resampling to more samples than the caller's limit ([`TooManySamples`], in a [`ProfileError`]),
//! which is a limit exceeded rather than a value refused.

pub mod coherence;
pub mod comfort;
pub mod grid;
pub mod iri;
pub mod iso8608;
pub mod kept;
pub mod models;
pub mod profile;
mod profile_error;
pub mod psd;
mod recent;
pub mod report;
pub mod response;
pub mod ride;
pub mod roadholding;
pub mod route;
pub mod speeds;
pub mod sweep;
pub mod synthetic;
pub mod time;
pub mod tracks;
pub mod units;
pub mod vehicle;

pub use profile::{Profile, ProfileError, TooManySamples, Units};
pub use report::{analyze, AnalysisOptions, Report};
pub use response::{FrequencyGrid, Speeds, TwoTracks};
pub use units::DistanceUnits;
pub use vehicle::halfcar;
pub use vehicle::{Axle, HalfCar, Mode, Model, Vehicle};

use std::fmt::Display;

/// Longest excerpt of an offending value quoted back in an error.
pub const MAX_VALUE_EXCERPT: usize = 64;

/// An input the core cannot accept: which field, what value, and why.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{field}: {message} (got {value})")]
pub struct InvalidInput {
    /// The offending field as the HTTP contract names it, e.g. `profile.spacing_m`.
    pub field: String,
    /// A bounded excerpt of the offending value.
    pub value: String,
    /// What is wrong and what would be accepted.
    pub message: String,
}

impl InvalidInput {
    pub fn new(field: impl Into<String>, value: impl Display, message: impl Into<String>) -> Self {
        Self {
            field: field.into(),
            value: excerpt(&readable(value.to_string())),
            message: message.into(),
        }
    }
}

/// A number written out at length (`f64`'s `Display` never uses an exponent, so 1e300 is 301
/// digits and 1e-300 starts with 300 zeros) in the shortest exponent form that reads back as the
/// same value; anything else as it is.
fn readable(s: String) -> String {
    const LONG: usize = 20;
    match s.parse::<f64>() {
        Ok(x) if s.len() > LONG && x.is_finite() => format!("{x:e}"),
        _ => s,
    }
}

/// The first [`MAX_VALUE_EXCERPT`] characters of `s`, with an ellipsis when cut.
pub fn excerpt(s: &str) -> String {
    match s.char_indices().nth(MAX_VALUE_EXCERPT) {
        None => s.to_string(),
        Some((cut, _)) => format!("{}…", &s[..cut]),
    }
}

/// `Ok(x)` when `x` is finite and strictly positive, else an [`InvalidInput`] for `field`.
pub(crate) fn positive(field: &str, x: f64) -> Result<f64, InvalidInput> {
    if !x.is_finite() {
        Err(InvalidInput::new(field, x, "must be a finite number"))
    } else if x <= 0.0 {
        Err(InvalidInput::new(field, x, "must be greater than zero"))
    } else {
        Ok(x)
    }
}

#[cfg(test)]
mod tests {
    use super::InvalidInput;

    #[test]
    fn extreme_numbers_are_named_as_sent_not_cut_to_a_misleading_excerpt() {
        let value = |v: f64| InvalidInput::new("x", v, "m").value;
        assert_eq!(value(1e300), "1e300");
        assert_eq!(value(1e-300), "1e-300");
        assert_eq!(value(-2.5e-310), "-2.5e-310");
        assert_eq!(value(123456789.125), "123456789.125");
        assert_eq!(value(0.25), "0.25");
        assert_eq!(value(-0.0001), "-0.0001");
        // Every rewritten value reads back as the number it names.
        for v in [1e300, 1e-300, 6.02214076e23, 1.7976931348623157e308, 5e-324] {
            assert_eq!(value(v).parse::<f64>().unwrap(), v);
        }
        assert_eq!(InvalidInput::new("x", "abc", "m").value, "abc");
        let long = "x".repeat(100);
        assert_eq!(InvalidInput::new("x", &long, "m").value.chars().count(), 65);
    }
}
