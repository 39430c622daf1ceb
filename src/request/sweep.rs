//! The comfort and speed-sweep options of a request (issue 10): the seat point of the comfort
//! figures, and a range of speeds for the compact `speed_sweep` table; in a JSON body as
//! `"comfort": {"seat_x_m"}` and `"speeds": {"from_kmh", "to_kmh", "step_kmh"}`, in a query
//! string (or the CLI's flags) as `seat_x_m=0.6` and `speeds=20:120:5`.

use super::json::object_only;
use crate::spectral::comfort::{Comfort, MAX_SEAT_X_M};
use crate::spectral::response::{Speeds, MAX_SPEED_KMH, MIN_SPEED_KMH};
use crate::spectral::sweep::{SpeedRange, MAX_SWEEP_SPEEDS};
use crate::spectral::time::TimeDomainOptions;
use crate::spectral::InvalidInput;
use serde::Deserialize;
use utoipa::ToSchema;

/// Where the occupant sits, for the ISO 2631-1 comfort figures.
#[derive(Debug, Clone, Copy, Default, PartialEq, Deserialize, ToSchema)]
#[serde(deny_unknown_fields, default, remote = "Self")]
#[schema(as = ComfortOptions)]
pub struct ComfortInput {
    /// Distance of the seat point ahead of the CG (m; negative is behind), from -100 to 100;
    /// default 0, the CG.
    #[schema(minimum = -100.0, maximum = 100.0)]
    pub seat_x_m: f64,
    /// Distance of the seat point left of the CG (m; negative is right), from -100 to 100;
    /// default 0. It matters to a vehicle on axles, which rolls.
    #[schema(minimum = -100.0, maximum = 100.0)]
    pub seat_y_m: Option<f64>,
}

/// The vehicle driven along the profile at every listed speed (SPEC §1.15): `{}` for the
/// figures, `{"step_m": 1}` also for the series.
#[derive(Debug, Clone, Copy, Default, PartialEq, Deserialize, ToSchema)]
#[serde(deny_unknown_fields, remote = "Self")]
#[schema(as = TimeDomainOptions)]
pub struct TimeDomainInput {
    /// The series, one point every this many metres of the front axle's travel (rounded to a
    /// whole number of simulated samples, at least one): above 0, at most 1e6, and at most
    /// 100000 points over the profile. No series when absent.
    #[schema(exclusive_minimum = 0.0, maximum = 1e6)]
    pub step_m: Option<f64>,
}

impl TimeDomainInput {
    /// The options, checked by the core.
    ///
    /// # Errors
    /// As [`TimeDomainOptions::new`].
    pub fn resolve(&self) -> Result<TimeDomainOptions, InvalidInput> {
        TimeDomainOptions::new(self.step_m)
    }
}

object_only!(TimeDomainInput);

impl ComfortInput {
    /// The seat, checked by the core.
    ///
    /// # Errors
    /// As [`Comfort::at`].
    pub fn resolve(input: Option<&Self>) -> Result<Comfort, InvalidInput> {
        input.map_or(Ok(Comfort::default()), |c| {
            Comfort::at(c.seat_x_m, c.seat_y_m.unwrap_or(0.0))
        })
    }
}

/// A range of speeds: from_kmh, from_kmh + step_kmh, ... up to to_kmh (included when it falls on
/// a step), at most 500 speeds, each from 1 to 500 km/h.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize, ToSchema)]
#[serde(deny_unknown_fields, remote = "Self")]
#[schema(as = SpeedRange)]
pub struct SpeedRangeInput {
    /// The first speed (km/h), from 1 to 500.
    #[schema(minimum = 1.0, maximum = 500.0)]
    pub from_kmh: f64,
    /// The last speed (km/h), from `from_kmh` to 500.
    #[schema(minimum = 1.0, maximum = 500.0)]
    pub to_kmh: f64,
    /// The step (km/h), greater than 0; at most 500 speeds in all.
    #[schema(exclusive_minimum = 0.0)]
    pub step_kmh: f64,
}

impl SpeedRangeInput {
    /// The range a speed sweep takes when a chart, a table or a section asks for one and the
    /// request gives no speeds: 20 to 120 km/h by 5 (21 speeds), from a town street to a
    /// motorway; it holds the default listed speeds' span (25.6 to 120 km/h).
    pub const DEFAULT: SpeedRangeInput = SpeedRangeInput {
        from_kmh: 20.0,
        to_kmh: 120.0,
        step_kmh: 5.0,
    };

    /// The range, checked by the core.
    ///
    /// # Errors
    /// As [`SpeedRange::new`].
    pub fn resolve(&self) -> Result<SpeedRange, InvalidInput> {
        SpeedRange::new(self.from_kmh, self.to_kmh, self.step_kmh)
    }

    /// `from:to:step` in km/h, as the query's `speeds=20:120:5` and the CLI's `--speeds`.
    ///
    /// # Errors
    /// `speeds` when the text is not three numbers separated by colons.
    pub fn parse(text: &str) -> Result<Self, InvalidInput> {
        let parts: Vec<&str> = text.split(':').map(str::trim).collect();
        let numbers: Option<Vec<f64>> = match parts.as_slice() {
            [_, _, _] => parts.iter().map(|p| p.parse::<f64>().ok()).collect(),
            _ => None,
        };
        match numbers.as_deref() {
            Some(&[from_kmh, to_kmh, step_kmh]) => Ok(Self {
                from_kmh,
                to_kmh,
                step_kmh,
            }),
            _ => Err(InvalidInput::new(
                "speeds",
                text,
                "must be from_kmh:to_kmh:step_kmh, e.g. 20:120:5",
            )),
        }
    }
}

/// Why a range and a list of speeds together are refused.
pub const RANGE_WITH_LIST: &str =
    "a range of speeds and a list (speeds_kmh) exclude each other: give one of them";

/// The listed speeds and the range of a request, checked: a range and a list together are
/// refused naming `speeds`; neither gives `default` (the analyses' default speeds, or none).
///
/// # Errors
/// `speeds` for both; whatever [`Speeds::new`] or [`SpeedRange::new`] refuses.
pub fn resolve_speeds(
    list: Option<&Vec<f64>>,
    range: Option<&SpeedRangeInput>,
    default: impl FnOnce() -> Result<Option<Speeds>, InvalidInput>,
) -> Result<(Option<Speeds>, Option<SpeedRange>), InvalidInput> {
    match (list, range) {
        (Some(_), Some(r)) => Err(InvalidInput::new(
            "speeds",
            format!("{}:{}:{} with speeds_kmh", r.from_kmh, r.to_kmh, r.step_kmh),
            RANGE_WITH_LIST,
        )),
        (Some(l), None) => Ok((Some(Speeds::new(l.clone())?), None)),
        (None, Some(r)) => Ok((None, Some(r.resolve()?))),
        (None, None) => Ok((default()?, None)),
    }
}

// The schema's bounds are the core's constants.
const _: () = assert!(MAX_SEAT_X_M == 100.0 && MAX_SPEED_KMH == 500.0 && MIN_SPEED_KMH == 1.0);
const _: () = assert!(MAX_SWEEP_SPEEDS == 500);

object_only!(ComfortInput);
object_only!(SpeedRangeInput);
