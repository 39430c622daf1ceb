//! Condition categories of segment IRIs (SPEC §1.16): by default the FHWA's, 23 CFR
//! 490.313(b)(1) — good < 95 in/mi, fair 95 to 170 in/mi, poor > 170 in/mi — or a scheme a request
//! gives (its own thresholds, unit and names).
//!
//! Boundaries follow the regulation's wording: its table reads "IRI < 95" for good,
//! "95 ≤ IRI ≤ 170" for fair and "IRI > 170" for poor, so a value equal to a threshold belongs to
//! the category below it, except at the lowest threshold, where it belongs to the category above
//! (with two thresholds the middle category is closed at both ends, as the regulation's).
//! Thresholds are compared in m/km (a threshold in in/mi divided by 63.36 once), so a segment of
//! exactly 95 / 63.36 m/km is fair.

use super::units::{IriUnits, IN_PER_MI_PER_M_PER_KM};
use super::IriSegment;
use crate::spectral::InvalidInput;
use serde::Serialize;
use utoipa::ToSchema;

/// The FHWA's thresholds (23 CFR 490.313(b)(1)), in/mi.
pub const FHWA_THRESHOLDS_IN_PER_MI: [f64; 2] = [95.0, 170.0];
/// The FHWA's category names, lowest IRI first.
pub const FHWA_NAMES: [&str; 3] = ["good", "fair", "poor"];
/// The name of the default scheme in the report.
pub const FHWA_SCHEME: &str = "23 CFR 490.313(b)(1)";
/// Most categories of a scheme (so at most 9 thresholds); bounds the request and the report.
pub const MAX_CONDITION_CATEGORIES: usize = 10;
/// Longest category name, in characters.
pub const MAX_CONDITION_NAME_CHARS: usize = 32;

/// A threshold in `unit`, in m/km.
fn to_m_per_km(unit: IriUnits, v: f64) -> f64 {
    match unit {
        IriUnits::MPerKm => v,
        IriUnits::InPerMi => v / IN_PER_MI_PER_M_PER_KM,
    }
}

/// A checked scheme: thresholds strictly increasing, one more name than thresholds.
#[derive(Debug, Clone, PartialEq, Serialize, ToSchema)]
pub struct ConditionScheme {
    /// `23 CFR 490.313(b)(1)` for the default, `request` for a scheme the request gave.
    pub source: String,
    /// The thresholds as given, in `unit`, lowest first.
    pub thresholds: Vec<f64>,
    pub unit: IriUnits,
    /// One name per category, lowest IRI first (one more than the thresholds).
    pub names: Vec<String>,
    #[serde(skip)]
    #[schema(ignore)]
    thresholds_m_per_km: Vec<f64>,
}

impl Default for ConditionScheme {
    /// The FHWA's: good < 95 in/mi <= fair <= 170 in/mi < poor.
    fn default() -> Self {
        Self::checked(
            FHWA_SCHEME,
            FHWA_THRESHOLDS_IN_PER_MI.to_vec(),
            IriUnits::InPerMi,
            FHWA_NAMES.iter().map(|s| s.to_string()).collect(),
        )
    }
}

impl ConditionScheme {
    fn checked(source: &str, thresholds: Vec<f64>, unit: IriUnits, names: Vec<String>) -> Self {
        Self {
            source: source.into(),
            thresholds_m_per_km: thresholds.iter().map(|t| to_m_per_km(unit, *t)).collect(),
            thresholds,
            unit,
            names,
        }
    }

    /// A request's scheme. Fields are named under `field` (e.g. `iri.condition`).
    ///
    /// # Errors
    /// No threshold, or more than [`MAX_CONDITION_CATEGORIES`] - 1; a threshold not finite or
    /// below 0, or not above the one before it (`{field}.thresholds[i]`); a count of names other
    /// than the thresholds' plus one (`{field}.names`); a name empty or blank, longer than
    /// [`MAX_CONDITION_NAME_CHARS`], or given twice (`{field}.names[i]`).
    pub fn new(
        field: &str,
        thresholds: Vec<f64>,
        unit: IriUnits,
        names: Vec<String>,
    ) -> Result<Self, InvalidInput> {
        let tf = format!("{field}.thresholds");
        if thresholds.is_empty() || thresholds.len() >= MAX_CONDITION_CATEGORIES {
            return Err(InvalidInput::new(
                &tf,
                format!("{} thresholds", thresholds.len()),
                format!(
                    "must hold 1 to {} thresholds, lowest first",
                    MAX_CONDITION_CATEGORIES - 1
                ),
            ));
        }
        for (i, t) in thresholds.iter().enumerate() {
            let here = format!("{tf}[{i}]");
            if !t.is_finite() || *t < 0.0 {
                return Err(InvalidInput::new(
                    here,
                    t,
                    "must be a finite number, at least 0",
                ));
            }
            if i > 0 && *t <= thresholds[i - 1] {
                return Err(InvalidInput::new(
                    here,
                    t,
                    format!(
                        "must be above the threshold before it ({}): thresholds are strictly increasing, lowest first",
                        thresholds[i - 1]
                    ),
                ));
            }
        }
        if names.len() != thresholds.len() + 1 {
            return Err(InvalidInput::new(
                format!("{field}.names"),
                format!("{} names", names.len()),
                format!(
                    "must hold one name per category: {} for {} thresholds",
                    thresholds.len() + 1,
                    thresholds.len()
                ),
            ));
        }
        for (i, n) in names.iter().enumerate() {
            let here = format!("{field}.names[{i}]");
            if n.trim().is_empty() {
                return Err(InvalidInput::new(
                    here,
                    format!("{n:?}"),
                    "is empty: give the category a name",
                ));
            }
            if n.chars().count() > MAX_CONDITION_NAME_CHARS {
                return Err(InvalidInput::new(
                    here,
                    n,
                    format!("is longer than {MAX_CONDITION_NAME_CHARS} characters"),
                ));
            }
            if names[..i].contains(n) {
                return Err(InvalidInput::new(
                    here,
                    n,
                    "is given twice: names are distinct",
                ));
            }
        }
        Ok(Self::checked("request", thresholds, unit, names))
    }

    /// The index of the category of an IRI of `m_per_km` (see the module's boundary rule).
    pub fn category(&self, m_per_km: f64) -> usize {
        let t = &self.thresholds_m_per_km;
        if m_per_km < t[0] {
            return 0;
        }
        // At or above the lowest threshold: one past every higher threshold the value exceeds.
        1 + t[1..].iter().filter(|th| m_per_km > **th).count()
    }

    /// The name of the category of `m_per_km`.
    pub fn name_of(&self, m_per_km: f64) -> &str {
        &self.names[self.category(m_per_km)]
    }

    /// Every segment's `condition` set, and the length and percent of the segments' total in
    /// each category.
    pub fn apply(&self, segments: &mut [IriSegment]) -> Conditions {
        let mut length = vec![0.0; self.names.len()];
        for s in segments.iter_mut() {
            let c = self.category(s.m_per_km);
            length[c] += s.end_m - s.start_m;
            s.condition = Some(self.names[c].clone());
        }
        let total: f64 = length.iter().sum();
        Conditions {
            scheme: self.clone(),
            categories: self
                .names
                .iter()
                .zip(length)
                .map(|(name, length_m)| ConditionShare {
                    name: name.clone(),
                    length_m,
                    percent: if total > 0.0 {
                        100.0 * length_m / total
                    } else {
                        0.0
                    },
                })
                .collect(),
        }
    }
}

/// The profile's length in each condition category, from its segments.
#[derive(Debug, Clone, PartialEq, Serialize, ToSchema)]
pub struct Conditions {
    pub scheme: ConditionScheme,
    /// One per category of the scheme, lowest IRI first.
    pub categories: Vec<ConditionShare>,
}

/// One category's share of the profile.
#[derive(Debug, Clone, PartialEq, Serialize, ToSchema)]
pub struct ConditionShare {
    pub name: String,
    /// Total length of the segments in this category (m).
    pub length_m: f64,
    /// `length_m` as a percent of the segments' total length.
    pub percent: f64,
}

#[cfg(test)]
mod tests {
    use super::*;

    fn seg(start_m: f64, end_m: f64, m_per_km: f64) -> IriSegment {
        IriSegment {
            start_m,
            end_m,
            m_per_km,
            in_per_mi: None,
            condition: None,
        }
    }

    /// 23 CFR 490.313(b)(1): 95 and 170 in/mi are 1.4994 and 2.6831 m/km (1 m/km = 63.36 in/mi);
    /// good below 95, fair from 95 to 170 inclusive, poor above 170.
    #[test]
    fn fhwa_thresholds_in_m_per_km() {
        let s = ConditionScheme::default();
        assert_eq!(s.name_of(1.4993), "good");
        assert_eq!(s.name_of(1.4995), "fair");
        assert_eq!(s.name_of(2.6830), "fair");
        assert_eq!(s.name_of(2.6832), "poor");
        assert_eq!(s.name_of(0.0), "good");
        assert_eq!(s.name_of(95.0 / 63.36), "fair");
        assert_eq!(s.name_of(170.0 / 63.36), "fair");
        assert_eq!(
            s.name_of(f64::from_bits((170.0f64 / 63.36).to_bits() + 1)),
            "poor"
        );
        assert_eq!(
            s.name_of(f64::from_bits((95.0f64 / 63.36).to_bits() - 1)),
            "good"
        );
    }

    /// A constructed profile: 100 m good (1.0), 100 m fair (2.0), 100 m poor (3.0), 50 m fair
    /// (2.5): good 100 m of 350 (28.571... %), fair 150 m (42.857... %), poor 100 m.
    #[test]
    fn length_and_percent_by_hand() {
        let mut segs = vec![
            seg(0.0, 100.0, 1.0),
            seg(100.0, 200.0, 2.0),
            seg(200.0, 300.0, 3.0),
            seg(300.0, 350.0, 2.5),
        ];
        let c = ConditionScheme::default().apply(&mut segs);
        let names: Vec<_> = segs.iter().map(|s| s.condition.clone().unwrap()).collect();
        assert_eq!(names, ["good", "fair", "poor", "fair"]);
        let got: Vec<(f64, f64)> = c
            .categories
            .iter()
            .map(|c| (c.length_m, c.percent))
            .collect();
        let want = [
            (100.0, 100.0 / 3.5),
            (150.0, 150.0 / 3.5),
            (100.0, 100.0 / 3.5),
        ];
        for (g, w) in got.iter().zip(want) {
            assert_eq!(g.0, w.0);
            assert!((g.1 - w.1).abs() < 1e-12, "{g:?} {w:?}");
        }
    }

    #[test]
    fn four_categories_in_m_per_km() {
        let names = ["very good", "good", "fair", "poor"]
            .map(String::from)
            .to_vec();
        let s = ConditionScheme::new(
            "iri.condition",
            vec![1.0, 2.0, 3.0],
            IriUnits::MPerKm,
            names,
        )
        .unwrap();
        let at = |v| s.name_of(v).to_string();
        assert_eq!(
            [
                at(0.5),
                at(1.0),
                at(1.5),
                at(2.0),
                at(2.5),
                at(3.0),
                at(3.5)
            ],
            ["very good", "good", "good", "good", "fair", "fair", "poor"]
        );
    }

    #[test]
    fn bad_schemes_name_the_field() {
        let n = |v: &[&str]| v.iter().map(|s| s.to_string()).collect::<Vec<_>>();
        let err = |t: Vec<f64>, names: Vec<String>| {
            ConditionScheme::new("iri.condition", t, IriUnits::InPerMi, names)
                .unwrap_err()
                .field
        };
        assert_eq!(
            err(vec![170.0, 95.0], n(&["a", "b", "c"])),
            "iri.condition.thresholds[1]"
        );
        assert_eq!(
            err(vec![95.0, 95.0], n(&["a", "b", "c"])),
            "iri.condition.thresholds[1]"
        );
        assert_eq!(
            err(vec![f64::NAN], n(&["a", "b"])),
            "iri.condition.thresholds[0]"
        );
        assert_eq!(
            err(vec![-1.0], n(&["a", "b"])),
            "iri.condition.thresholds[0]"
        );
        assert_eq!(err(vec![], n(&["a"])), "iri.condition.thresholds");
        assert_eq!(
            err(vec![1.0; 10], n(&["a"; 11])),
            "iri.condition.thresholds"
        );
        assert_eq!(
            err(vec![95.0, 170.0], n(&["a", "b"])),
            "iri.condition.names"
        );
        assert_eq!(
            err(vec![95.0, 170.0], n(&["a", " ", "c"])),
            "iri.condition.names[1]"
        );
        assert_eq!(
            err(vec![95.0, 170.0], n(&["a", "b", "a"])),
            "iri.condition.names[2]"
        );
        let long = "x".repeat(MAX_CONDITION_NAME_CHARS + 1);
        assert_eq!(
            err(vec![95.0], vec!["a".into(), long]),
            "iri.condition.names[1]"
        );
        let ok = "x".repeat(MAX_CONDITION_NAME_CHARS);
        assert!(
            ConditionScheme::new("f", vec![95.0], IriUnits::InPerMi, vec!["a".into(), ok]).is_ok()
        );
        let most: Vec<f64> = (1..MAX_CONDITION_CATEGORIES).map(|i| i as f64).collect();
        let names: Vec<String> = (0..MAX_CONDITION_CATEGORIES)
            .map(|i| format!("c{i}"))
            .collect();
        assert!(ConditionScheme::new("f", most, IriUnits::MPerKm, names).is_ok());
    }
}
