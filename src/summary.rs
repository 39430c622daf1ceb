//! Shapes of the report for `include=`: the compact summary a dashboard tile shows, or a chosen
//! list of its sections. Both are views of the one report, never a second computation.

use crate::json_out::Json;
use crate::spectral::comfort::ComfortReaction;
use crate::spectral::iso8608::{FreeFit, Iso8608, RoughnessClass};
use crate::spectral::report::{ProfileSummary, Report};
use crate::spectral::response::SpeedResponse;
use crate::spectral::vehicle::Mode;
use crate::spectral::InvalidInput;
use serde::Serialize;
use utoipa::ToSchema;

/// The size the summary stays under (bytes of JSON): its figures take about 2.3 KB at the
/// default 3 speeds and 3.8 KB at 16 (one track), and its warnings are cut to fit.
pub const SUMMARY_MAX_BYTES: usize = 4096;

/// The size the summary of a report with the time domain stays under (bytes of JSON): its five
/// time-domain columns add about 1.2 KB at 16 speeds.
pub const SUMMARY_TIME_DOMAIN_MAX_BYTES: usize = 6144;

/// The ISO 8608 figures without the bands the fit used.
#[derive(Debug, Clone, PartialEq, Serialize, ToSchema)]
pub struct IsoSummary<'a> {
    pub class: &'static str,
    pub gd_n0_m3: f64,
    pub waviness: f64,
    pub n0_cpm: f64,
    #[schema(value_type = RoughnessClass)]
    pub class_bounds: &'a RoughnessClass,
    pub fit_band_cpm: [f64; 2],
    #[schema(value_type = Option<FreeFit>)]
    pub free_fit: Option<&'a FreeFit>,
}

/// The IRI figures without the segments.
#[derive(Debug, Clone, PartialEq, Serialize, ToSchema)]
pub struct IriSummary {
    pub m_per_km: f64,
    pub segment_length_m: f64,
    /// Each track's IRI, in upload order.
    pub tracks_m_per_km: Vec<f64>,
    pub mri_m_per_km: Option<f64>,
    pub hri_m_per_km: Option<f64>,
}

/// A mode without its shape.
#[derive(Debug, Clone, PartialEq, Serialize, ToSchema)]
pub struct ModeSummary<'a> {
    pub index: usize,
    pub label: &'a str,
    pub natural_frequency_hz: f64,
    pub damped_frequency_hz: f64,
    pub damping_ratio: f64,
}

/// The per-speed figures of the listed speeds, as columns: one value per speed in each, in the
/// order of `speed_kmh` (columns, as rows would repeat each name per speed and 16 speeds would
/// not fit in [`SUMMARY_MAX_BYTES`]). A figure is `null` where the report's is (no road
/// input at that speed).
#[derive(Debug, Clone, PartialEq, Serialize, ToSchema)]
pub struct SpeedColumns {
    pub speed_kmh: Vec<f64>,
    pub vertical_acceleration_rms_m_s2: Vec<Option<f64>>,
    pub pitch_acceleration_rms_rad_s2: Vec<Option<f64>>,
    /// a_wz, ISO 2631-1 (`comfort.weighted_vertical_rms_m_s2`).
    pub weighted_vertical_rms_m_s2: Vec<Option<f64>>,
    /// a_v, ISO 2631-1 (`comfort.vibration_total_value_m_s2`).
    pub vibration_total_value_m_s2: Vec<Option<f64>>,
    /// The Annex C reactions to a_v (`comfort.reactions`).
    pub reactions: Vec<Option<Vec<ComfortReaction>>>,
    /// `tyre_load.front.dlc` (on axles the first axle's larger).
    pub dlc_front: Vec<Option<f64>>,
    /// `tyre_load.rear.dlc` (on axles the last axle's larger).
    pub dlc_rear: Vec<Option<f64>>,
    /// The time domain's figures, when the analysis asked for it.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub time_domain: Option<TimeColumns>,
}

/// The time domain's figures per listed speed (`responses[].time_domain`), as columns.
#[derive(Debug, Clone, PartialEq, Serialize, ToSchema)]
pub struct TimeColumns {
    /// `seat.mtvv_m_s2` (ISO 2631-1 6.3.2).
    pub seat_mtvv_m_s2: Vec<f64>,
    /// `seat.vdv_m_s1_75`.
    pub seat_vdv_m_s1_75: Vec<f64>,
    /// `seat.crest_factor`.
    pub seat_crest_factor: Vec<Option<f64>>,
    /// `seat.basic_method_sufficient` (ISO 2631-1 6.2.2, 6.3.3).
    pub basic_method_sufficient: Vec<bool>,
    /// The intervals of lost contact of every wheel (`wheels[].contact_lost_count`, summed).
    pub contact_lost_count: Vec<usize>,
}

impl TimeColumns {
    /// `None` unless every listed speed has its time domain.
    fn of(responses: &[SpeedResponse]) -> Option<Self> {
        let runs: Vec<_> = responses
            .iter()
            .map(|r| r.time_domain.as_ref())
            .collect::<Option<_>>()?;
        if runs.is_empty() {
            return None;
        }
        Some(Self {
            seat_mtvv_m_s2: runs.iter().map(|t| t.seat.mtvv_m_s2).collect(),
            seat_vdv_m_s1_75: runs.iter().map(|t| t.seat.vdv_m_s1_75).collect(),
            seat_crest_factor: runs.iter().map(|t| t.seat.crest_factor).collect(),
            basic_method_sufficient: runs
                .iter()
                .map(|t| t.seat.basic_method_sufficient)
                .collect(),
            contact_lost_count: runs
                .iter()
                .map(|t| t.wheels.values().map(|w| w.contact_lost_count).sum())
                .collect(),
        })
    }
}

impl SpeedColumns {
    fn of(responses: &[SpeedResponse]) -> Self {
        // One value per speed, in their order.
        fn each<T>(responses: &[SpeedResponse], f: impl Fn(&SpeedResponse) -> T) -> Vec<T> {
            responses.iter().map(f).collect()
        }
        Self {
            speed_kmh: each(responses, |r| r.speed_kmh),
            vertical_acceleration_rms_m_s2: each(responses, |r| r.vertical_acceleration_rms_m_s2),
            pitch_acceleration_rms_rad_s2: each(responses, |r| r.pitch_acceleration_rms_rad_s2),
            weighted_vertical_rms_m_s2: each(responses, |r| {
                r.comfort.as_ref().map(|c| c.weighted_vertical_rms_m_s2)
            }),
            vibration_total_value_m_s2: each(responses, |r| {
                r.comfort.as_ref().map(|c| c.vibration_total_value_m_s2)
            }),
            reactions: each(responses, |r| {
                r.comfort.as_ref().map(|c| c.reactions.clone())
            }),
            dlc_front: each(responses, |r| r.tyre_load.as_ref().map(|l| l.front().dlc)),
            dlc_rear: each(responses, |r| r.tyre_load.as_ref().map(|l| l.rear().dlc)),
            time_domain: TimeColumns::of(responses),
        }
    }
}

/// The summary of a report (`include=summary`).
#[derive(Debug, Clone, PartialEq, Serialize, ToSchema)]
pub struct Summary<'a> {
    #[schema(value_type = ProfileSummary)]
    pub profile: &'a ProfileSummary,
    pub iso8608: Option<IsoSummary<'a>>,
    pub iri: IriSummary,
    pub modes: Vec<ModeSummary<'a>>,
    /// The listed speeds' figures, as columns.
    pub responses: SpeedColumns,
    /// How many warnings the report has.
    pub warning_count: usize,
    /// The report's first warnings, as many as keep the summary under [`SUMMARY_MAX_BYTES`]
    /// (all of them, unless `warning_count` says more).
    #[schema(value_type = Vec<String>)]
    pub warnings: &'a [String],
}

/// The summary of `report`: borrowed from it, nothing recomputed; the warnings cut to the
/// first that fit in [`SUMMARY_MAX_BYTES`] ([`SUMMARY_TIME_DOMAIN_MAX_BYTES`] with the time
/// domain).
pub fn summary(report: &Report) -> Summary<'_> {
    let iso = report.iso8608.as_ref().map(|i: &Iso8608| IsoSummary {
        class: i.class,
        gd_n0_m3: i.gd_n0_m3,
        waviness: i.waviness,
        n0_cpm: i.n0_cpm,
        class_bounds: &i.class_bounds,
        fit_band_cpm: i.fit_band_cpm,
        free_fit: i.free_fit.as_ref(),
    });
    let iri = &report.iri;
    let mut s = Summary {
        profile: &report.profile,
        iso8608: iso,
        iri: IriSummary {
            m_per_km: iri.m_per_km,
            segment_length_m: iri.segment_length_m,
            tracks_m_per_km: iri.tracks.iter().map(|t| t.m_per_km).collect(),
            mri_m_per_km: iri.mri_m_per_km,
            hri_m_per_km: iri.hri.as_ref().map(|h| h.m_per_km),
        },
        modes: report.modes.iter().map(mode).collect(),
        responses: SpeedColumns::of(&report.responses),
        warning_count: report.warnings.len(),
        warnings: &[],
    };
    let max_bytes = if s.responses.time_domain.is_some() {
        SUMMARY_TIME_DOMAIN_MAX_BYTES
    } else {
        SUMMARY_MAX_BYTES
    };
    // Each warning adds its JSON string and a comma to the summary without any.
    let mut size = serde_json::to_vec(&s).map_or(usize::MAX, |v| v.len());
    let mut fit = 0;
    for (i, w) in report.warnings.iter().enumerate() {
        let grows = serde_json::to_vec(w).map_or(usize::MAX, |v| v.len()) + usize::from(i > 0);
        if size.saturating_add(grows) >= max_bytes {
            break;
        }
        size += grows;
        fit += 1;
    }
    s.warnings = &report.warnings[..fit];
    s
}

fn mode(m: &Mode) -> ModeSummary<'_> {
    ModeSummary {
        index: m.index,
        label: &m.label,
        natural_frequency_hz: m.natural_frequency_hz,
        damped_frequency_hz: m.damped_frequency_hz,
        damping_ratio: m.damping_ratio,
    }
}

/// The top-level sections of the report, by their JSON names.
pub const SECTIONS: [&str; 9] = [
    "profile",
    "psd",
    "iso8608",
    "iri",
    "vehicle",
    "modes",
    "responses",
    "speed_sweep",
    "warnings",
];

/// What `include=` asks for.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub enum Include {
    /// The whole report (the default).
    #[default]
    Full,
    /// [`Summary`].
    Summary,
    /// These sections, in the report's order.
    Sections(Vec<&'static str>),
}

impl Include {
    /// `summary`, or a comma-separated list of [`SECTIONS`]; empty is the full report.
    ///
    /// # Errors
    /// An [`InvalidInput`] for field `include` naming an unknown section.
    pub fn parse(text: &str) -> Result<Self, InvalidInput> {
        let text = text.trim();
        if text.is_empty() {
            return Ok(Include::Full);
        }
        if text == "summary" {
            return Ok(Include::Summary);
        }
        let mut chosen = Vec::new();
        for name in text.split(',').map(str::trim) {
            let Some(s) = SECTIONS.iter().find(|s| **s == name) else {
                return Err(InvalidInput::new(
                    "include",
                    name,
                    format!(
                        "is not a section (summary, or any of {})",
                        SECTIONS.join(", ")
                    ),
                ));
            };
            if !chosen.contains(s) {
                chosen.push(*s);
            }
        }
        chosen.sort_by_key(|s| SECTIONS.iter().position(|t| t == s));
        Ok(Include::Sections(chosen))
    }
}

/// The chosen sections of a report, serialised in the report's order.
struct Sections<'a> {
    report: &'a Report,
    names: &'a [&'static str],
}

impl Serialize for Sections<'_> {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeMap;
        let r = self.report;
        let mut map = serializer.serialize_map(Some(self.names.len()))?;
        for name in self.names {
            match *name {
                "profile" => map.serialize_entry(name, &r.profile)?,
                "psd" => map.serialize_entry(name, &r.psd)?,
                "iso8608" => map.serialize_entry(name, &r.iso8608)?,
                "iri" => map.serialize_entry(name, &r.iri)?,
                "vehicle" => map.serialize_entry(name, &r.vehicle)?,
                "modes" => map.serialize_entry(name, &r.modes)?,
                "responses" => map.serialize_entry(name, &r.responses)?,
                // `null` when no range was asked (`Output::check` refuses that first).
                "speed_sweep" => map.serialize_entry(name, &r.speed_sweep)?,
                _ => map.serialize_entry(name, &r.warnings)?,
            }
        }
        map.end()
    }
}

/// `report` shaped as `include` asks, as JSON text, its fields in the report's order.
///
/// # Errors
/// A serialisation error (not expected: every field of the report serialises).
pub fn to_json(report: &Report, include: &Include) -> Result<Vec<u8>, serde_json::Error> {
    Ok(to_json_kept(report, include)?.bytes)
}

/// [`to_json`]'s text with its kept texts marked, for a coder to copy in coded form.
///
/// # Errors
/// As [`to_json`].
pub fn to_json_kept(report: &Report, include: &Include) -> Result<Json, serde_json::Error> {
    match include {
        Include::Full => crate::json_out::to_json(report),
        Include::Summary => crate::json_out::to_json(&summary(report)),
        Include::Sections(names) => crate::json_out::to_json(&Sections { report, names }),
    }
}
