//! The time domain (SPEC §1.15): weighting filters of a sampled record, the ISO 2631-1 figures of
//! a weighted record (running RMS, MTVV, VDV, crest factor, the basic-method test), and the exact
//! discretisation of a linear vehicle driven along a profile.
//!
//! * [`weighting`] — ISO 8041-1 Table 3 weightings as digital filters (bilinear, corners prewarped).
//! * [`drive`] — the vehicle driven along a measured profile at one speed: the figures of an
//!   analysis's `responses[].time_domain`.
//! * [`metrics`] — a_w, running RMS, MTVV, VDV, crest factor, ratios and the flag.
//! * [`simulate`] — the exact discretisation (matrix exponential, input linear between samples) of
//!   a linear vehicle given as M, C, K and its wheels, and each wheel's delayed input.
//! * [`vibration`] — a measured record (or several axes) through both: what `/v1/vibration` answers.

pub mod drive;
pub mod metrics;
mod peaks;
pub mod simulate;
pub mod vibration;

pub mod weighting;

#[cfg(test)]
mod simulate_tests;
#[cfg(test)]
mod tests;

pub use drive::{drive, TimeDomain, TimeDomainOptions, TimeRoad};
pub use metrics::{figures, Figures, Ratios, RUNNING_RMS_TAU_S};
pub use weighting::{weight, Filter, TimeWeighting, WeightingName};
