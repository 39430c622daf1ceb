//! The IRI's options in a request: segment IRIs, the continuous-IRI series and localized
//! roughness (SPEC §1.10), mapped onto the core's [`RoughnessOptions`] and [`ContinuousOptions`].
//! Their bounds depend on the profile (a base length of at least one spacing and at most the
//! profile) and are checked by the core when the analysis is planned.

use super::json::{object_only, present};
use crate::spectral::iri::{ConditionScheme, ContinuousOptions, IriUnits, RoughnessOptions};
use crate::spectral::InvalidInput;
use serde::Deserialize;
use utoipa::ToSchema;

/// The IRI's options: segment IRIs (default 100 m), the continuous series (when given) and
/// localized roughness (always computed; defaults 7.62 m and 2.5 m/km), and the condition
/// scheme of the segments (default 23 CFR 490.313(b)(1)).
#[derive(Debug, Clone, Default, PartialEq, Deserialize, ToSchema)]
#[serde(deny_unknown_fields, remote = "Self")]
pub struct IriInput {
    /// Segment length of segment IRIs (m): at least the spacing.
    #[schema(exclusive_minimum = 0.0)]
    pub segment_length_m: Option<f64>,
    /// Ask for the continuous-IRI series.
    #[serde(default, deserialize_with = "present")]
    #[schema(nullable = false)]
    pub continuous: Option<ContinuousInput>,
    /// Localized roughness: the base length and the threshold.
    #[serde(default, deserialize_with = "present")]
    #[schema(nullable = false)]
    pub localized_roughness: Option<RoughnessInput>,
    /// The condition categories of the segment IRIs, in place of the default FHWA scheme
    /// (23 CFR 490.313(b)(1): good < 95 in/mi <= fair <= 170 in/mi < poor).
    #[serde(default, deserialize_with = "present")]
    #[schema(nullable = false)]
    pub condition: Option<ConditionInput>,
}

/// A condition scheme: `thresholds` in `unit`, strictly increasing, and one more name than
/// thresholds, lowest IRI first. A segment IRI below the lowest threshold takes the first name;
/// one equal to a threshold takes the category below it, except at the lowest threshold, where
/// it takes the category above (as the regulation's "95 <= IRI <= 170" is fair).
#[derive(Debug, Clone, PartialEq, Deserialize, ToSchema)]
#[serde(deny_unknown_fields, remote = "Self")]
pub struct ConditionInput {
    /// 1 to 9 thresholds, each finite and at least 0, strictly increasing, in `unit`.
    #[schema(min_items = 1, max_items = 9)]
    pub thresholds: Vec<f64>,
    /// The unit of `thresholds`: `m_per_km` or `in_per_mi`.
    pub unit: IriUnits,
    /// One more name than thresholds (2 to 10), lowest IRI first: distinct, not blank, at most
    /// 32 characters each.
    #[schema(min_items = 2, max_items = 10)]
    pub names: Vec<String>,
}

impl ConditionInput {
    /// The core's scheme, its fields named under `iri.condition`.
    ///
    /// # Errors
    /// As [`ConditionScheme::new`].
    pub fn resolve(&self) -> Result<ConditionScheme, InvalidInput> {
        ConditionScheme::new(
            "iri.condition",
            self.thresholds.clone(),
            self.unit,
            self.names.clone(),
        )
    }
}

/// The continuous-IRI series: its base length and one value every `step_m`.
#[derive(Debug, Clone, Copy, Default, PartialEq, Deserialize, ToSchema)]
#[serde(deny_unknown_fields, remote = "Self")]
pub struct ContinuousInput {
    /// Base length (m), default 7.62: at least one spacing, at most the profile.
    #[serde(default, deserialize_with = "present")]
    #[schema(nullable = false, exclusive_minimum = 0.0)]
    pub base_length_m: Option<f64>,
    /// One value every `step_m` (m), default 1: at least one spacing, at most 1000000 values.
    #[serde(default, deserialize_with = "present")]
    #[schema(nullable = false, exclusive_minimum = 0.0)]
    pub step_m: Option<f64>,
}

/// Localized roughness: the stretches whose continuous IRI over `base_length_m` is above
/// `threshold_m_per_km`.
#[derive(Debug, Clone, Copy, Default, PartialEq, Deserialize, ToSchema)]
#[serde(deny_unknown_fields, remote = "Self")]
pub struct RoughnessInput {
    /// Base length (m), default 7.62 (25 ft): at least one spacing, at most the profile.
    #[serde(default, deserialize_with = "present")]
    #[schema(nullable = false, exclusive_minimum = 0.0)]
    pub base_length_m: Option<f64>,
    /// Threshold (m/km), default 2.5 (about 160 in/mi): finite, at least 0.
    #[serde(default, deserialize_with = "present")]
    #[schema(nullable = false, minimum = 0.0)]
    pub threshold_m_per_km: Option<f64>,
}

object_only!(IriInput);
object_only!(ContinuousInput);
object_only!(RoughnessInput);
object_only!(ConditionInput);

impl ContinuousInput {
    /// The core's options, an absent field taking its default (checked as a given one).
    pub fn options(&self) -> ContinuousOptions {
        let d = ContinuousOptions::default();
        ContinuousOptions {
            base_length_m: self.base_length_m.unwrap_or(d.base_length_m),
            step_m: self.step_m.unwrap_or(d.step_m),
        }
    }
}

impl RoughnessInput {
    /// The core's options, an absent field taking its default (checked as a given one).
    pub fn options(&self) -> RoughnessOptions {
        let d = RoughnessOptions::default();
        RoughnessOptions {
            base_length_m: self.base_length_m.unwrap_or(d.base_length_m),
            threshold_m_per_km: self.threshold_m_per_km.unwrap_or(d.threshold_m_per_km),
        }
    }
}
