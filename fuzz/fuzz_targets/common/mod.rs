//! Finiteness checks shared by the fuzz targets and `tests/properties.rs` (which includes this
//! file with `#[path]`), so both hold the service to the same rule: every number a response
//! carries is a finite f64. Also [`chunks`], how the targets split a body as a network would
//! ([`frames`], the same as a stream's items), and the [`fixture`] the router targets share.
//!
//! serde_json writes a NaN or an infinity as `null`, which a client cannot tell from a field that
//! is legitimately absent, so the check is made twice:
//! * on the structs, field by field (`Some(x)` must be finite, a `None` is fine), and
//! * on the serialised JSON, where a `null` may only stand at a path known to be optional — so a
//!   number field added later that turns non-finite is caught even before this file names it.

#![allow(dead_code)]

use ridespec::spectral::response::{Spectrum, SpeedResponse};
use ridespec::spectral::vehicle::{Mode, Parameters, Phasor, Vehicle};
use ridespec::spectral::Report;
use serde_json::Value;

type Check = Result<(), String>;

fn finite(path: &str, x: f64) -> Check {
    if x.is_finite() {
        Ok(())
    } else {
        Err(format!("{path} = {x}"))
    }
}

fn all(path: &str, xs: &[f64]) -> Check {
    match xs.iter().position(|x| !x.is_finite()) {
        None => Ok(()),
        Some(i) => Err(format!("{path}[{i}] = {}", xs[i])),
    }
}

fn opt(path: &str, x: Option<f64>) -> Check {
    x.map_or(Ok(()), |x| finite(path, x))
}

fn opt_all(path: &str, xs: &Option<Vec<Option<f64>>>) -> Check {
    for (i, x) in xs.iter().flatten().enumerate() {
        opt(&format!("{path}[{i}]"), *x)?;
    }
    Ok(())
}

fn phasor(path: &str, p: &Phasor) -> Check {
    finite(&format!("{path}.magnitude"), p.magnitude)?;
    finite(&format!("{path}.phase_deg"), p.phase_deg)
}

fn spectrum(path: &str, s: &Spectrum) -> Check {
    all(&format!("{path}.magnitude"), &s.magnitude)?;
    all(&format!("{path}.phase_deg"), &s.phase_deg)
}

pub fn check_vehicle(path: &str, v: &Vehicle) -> Check {
    finite(&format!("{path}.body_mass_kg"), v.body_mass_kg)?;
    finite(
        &format!("{path}.pitch_inertia_kg_m2"),
        v.pitch_inertia_kg_m2,
    )?;
    finite(&format!("{path}.cg_to_front_axle_m"), v.cg_to_front_axle_m)?;
    finite(&format!("{path}.cg_to_rear_axle_m"), v.cg_to_rear_axle_m)?;
    for (side, a) in [("front", &v.front), ("rear", &v.rear)] {
        let p = format!("{path}.{side}");
        finite(
            &format!("{p}.suspension_stiffness_n_m"),
            a.suspension_stiffness_n_m,
        )?;
        finite(
            &format!("{p}.suspension_damping_n_s_m"),
            a.suspension_damping_n_s_m,
        )?;
        finite(&format!("{p}.unsprung_mass_kg"), a.unsprung_mass_kg)?;
        finite(&format!("{p}.tyre_stiffness_n_m"), a.tyre_stiffness_n_m)?;
        finite(&format!("{p}.tyre_damping_n_s_m"), a.tyre_damping_n_s_m)?;
    }
    Ok(())
}

/// Either model's parameters finite.
pub fn check_parameters(path: &str, v: &Parameters) -> Check {
    match v {
        Parameters::HalfCar(v) => check_vehicle(path, v),
        Parameters::Axles(v) => {
            all(
                path,
                &[v.body_mass_kg, v.pitch_inertia_kg_m2, v.roll_inertia_kg_m2],
            )?;
            for (i, a) in v.axles.iter().enumerate() {
                all(
                    &format!("{path}.axles[{i}]"),
                    &[
                        a.x_m,
                        a.track_width_m,
                        a.suspension_stiffness_n_m,
                        a.suspension_damping_n_s_m,
                        a.unsprung_mass_kg,
                        a.tyre_stiffness_n_m,
                        a.tyre_damping_n_s_m,
                        a.anti_roll_stiffness_n_m_per_rad,
                    ],
                )?;
            }
            Ok(())
        }
    }
}

pub fn check_modes(modes: &[Mode]) -> Check {
    for (i, m) in modes.iter().enumerate() {
        let p = format!("modes[{i}]");
        finite(&format!("{p}.natural_frequency_hz"), m.natural_frequency_hz)?;
        finite(&format!("{p}.damped_frequency_hz"), m.damped_frequency_hz)?;
        finite(&format!("{p}.damping_ratio"), m.damping_ratio)?;
        finite(&format!("{p}.residual"), m.residual)?;
        for (dof, x) in &m.shape.0 {
            phasor(&format!("{p}.shape.{dof}"), x)?;
        }
    }
    Ok(())
}

pub fn check_responses(responses: &[SpeedResponse]) -> Check {
    for (i, r) in responses.iter().enumerate() {
        let p = format!("responses[{i}]");
        finite(&format!("{p}.speed_kmh"), r.speed_kmh)?;
        finite(&format!("{p}.speed_mps"), r.speed_mps)?;
        finite(&format!("{p}.axle_delay_s"), r.axle_delay_s)?;
        all(&format!("{p}.frequency_hz"), &r.frequency_hz)?;
        spectrum(&format!("{p}.vertical_inertance"), &r.vertical_inertance)?;
        spectrum(&format!("{p}.pitch_inertance"), &r.pitch_inertance)?;
        opt_all(
            &format!("{p}.road_input_psd_m2_hz"),
            &r.road_input_psd_m2_hz,
        )?;
        opt_all(
            &format!("{p}.vertical_acceleration_psd"),
            &r.vertical_acceleration_psd,
        )?;
        opt_all(
            &format!("{p}.pitch_acceleration_psd"),
            &r.pitch_acceleration_psd,
        )?;
        opt(
            &format!("{p}.vertical_acceleration_rms_m_s2"),
            r.vertical_acceleration_rms_m_s2,
        )?;
        opt(
            &format!("{p}.pitch_acceleration_rms_rad_s2"),
            r.pitch_acceleration_rms_rad_s2,
        )?;
        if let Some(b) = r.covered_band_hz {
            all(&format!("{p}.covered_band_hz"), &b)?;
        }
        if let Some(c) = &r.comfort {
            all(
                &format!("{p}.comfort"),
                &[
                    c.seat_x_m,
                    c.weighted_vertical_rms_m_s2,
                    c.weighted_pitch_rms_rad_s2,
                    c.vibration_total_value_m_s2,
                ],
            )?;
        }
        if let Some(l) = &r.tyre_load {
            for (side, a) in &l.0 {
                all(
                    &format!("{p}.tyre_load.{side}"),
                    &[
                        a.dynamic_force_rms_n,
                        a.static_load_n,
                        a.dlc,
                        a.contact_loss_probability,
                    ],
                )?;
            }
        }
        if let Some(t) = &r.suspension_travel_rms_m {
            let travel: Vec<f64> = t.0.iter().map(|(_, x)| *x).collect();
            all(&format!("{p}.suspension_travel_rms_m"), &travel)?;
        }
    }
    Ok(())
}

/// Every number of a report finite, on the structs and in its JSON.
pub fn check_report(r: &Report) -> Check {
    finite("profile.length_m", r.profile.length_m)?;
    finite("profile.spacing_m", r.profile.spacing_m)?;
    finite("profile.start_m", r.profile.start_m)?;

    let psd = &r.psd;
    finite("psd.segment_length_m", psd.segment_length_m)?;
    all("psd.resolved_band_cpm", &psd.resolved_band_cpm)?;
    all("psd.spatial_frequency_cpm", &psd.spatial_frequency_cpm)?;
    all("psd.gd_m3", &psd.gd_m3)?;
    for (i, b) in psd.bands.iter().enumerate() {
        let p = format!("psd.bands[{i}]");
        all(&p, &[b.center_cpm, b.lower_cpm, b.upper_cpm, b.gd_m3])?;
    }

    if let Some(iso) = &r.iso8608 {
        finite("iso8608.gd_n0_m3", iso.gd_n0_m3)?;
        finite("iso8608.waviness", iso.waviness)?;
        finite("iso8608.n0_cpm", iso.n0_cpm)?;
        finite("iso8608.class_bounds.lower_m3", iso.class_bounds.lower_m3)?;
        opt("iso8608.class_bounds.upper_m3", iso.class_bounds.upper_m3)?;
        all("iso8608.fit_band_cpm", &iso.fit_band_cpm)?;
        for (i, b) in iso.bands_used.iter().enumerate() {
            all(
                &format!("iso8608.bands_used[{i}]"),
                &[b.center_cpm, b.gd_m3],
            )?;
        }
        if let Some(f) = &iso.free_fit {
            all("iso8608.free_fit", &[f.gd_n0_m3, f.waviness, f.r_squared])?;
        }
    }

    let iri = &r.iri;
    finite("iri.m_per_km", iri.m_per_km)?;
    finite("iri.segment_length_m", iri.segment_length_m)?;
    opt("iri.mri_m_per_km", iri.mri_m_per_km)?;
    let tracks = iri
        .tracks
        .iter()
        .enumerate()
        .map(|(i, t)| (format!("iri.tracks[{i}]"), t))
        .chain(iri.hri.iter().map(|t| ("iri.hri".to_string(), t)));
    for (p, t) in tracks {
        finite(&format!("{p}.m_per_km"), t.m_per_km)?;
        for (i, s) in t.segments.iter().enumerate() {
            all(
                &format!("{p}.segments[{i}]"),
                &[s.start_m, s.end_m, s.m_per_km],
            )?;
        }
    }
    for (i, s) in iri.segments.iter().enumerate() {
        all(
            &format!("iri.segments[{i}]"),
            &[s.start_m, s.end_m, s.m_per_km],
        )?;
    }

    check_parameters("vehicle", &r.vehicle)?;
    check_modes(&r.modes)?;
    check_responses(&r.responses)?;

    let json = serde_json::to_value(r).map_err(|e| format!("report does not serialise: {e}"))?;
    check_json_nulls(&json, "", REPORT_NULLABLE)?;
    check_responses_json(&json["responses"])
}

/// Paths (array indices written `*`) where a report's JSON may hold `null`.
pub const REPORT_NULLABLE: &[&str] = &[
    // The station column of an upload of elevations only (uniform spacing, no stations).
    "profile.columns.station",
    "iso8608",
    "iso8608.class_bounds.upper_m3",
    "iso8608.free_fit",
    "iri.mri_m_per_km",
    "iri.hri",
    "responses.*.road_input_psd_m2_hz",
    "responses.*.road_input_psd_m2_hz.*",
    "responses.*.vertical_acceleration_psd",
    "responses.*.vertical_acceleration_psd.*",
    "responses.*.pitch_acceleration_psd",
    "responses.*.pitch_acceleration_psd.*",
    "responses.*.vertical_acceleration_rms_m_s2",
    "responses.*.pitch_acceleration_rms_rad_s2",
    "responses.*.covered_band_hz",
    "responses.*.comfort",
    "responses.*.tyre_load",
    "responses.*.suspension_travel_rms_m",
    "speed_sweep.*.vertical_acceleration_rms_m_s2",
    "speed_sweep.*.pitch_acceleration_rms_rad_s2",
    "speed_sweep.*.weighted_vertical_rms_m_s2",
    "speed_sweep.*.vibration_total_value_m_s2",
    "speed_sweep.*.dlc_front",
    "speed_sweep.*.dlc_rear",
    "speed_sweep.*.contact_loss_probability_front",
    "speed_sweep.*.contact_loss_probability_rear",
];

/// The same for a `responses` array on its own (`POST /v1/vehicle/response`).
pub const RESPONSES_NULLABLE: &[&str] = &[
    "*.road_input_psd_m2_hz",
    "*.road_input_psd_m2_hz.*",
    "*.vertical_acceleration_psd",
    "*.vertical_acceleration_psd.*",
    "*.pitch_acceleration_psd",
    "*.pitch_acceleration_psd.*",
    "*.vertical_acceleration_rms_m_s2",
    "*.pitch_acceleration_rms_rad_s2",
    "*.covered_band_hz",
    "*.comfort",
    "*.tyre_load",
    "*.suspension_travel_rms_m",
];

/// A `null` anywhere in `v` but at one of `nullable` is an error naming its path.
pub fn check_json_nulls(v: &Value, path: &str, nullable: &[&str]) -> Check {
    let join = |key: &str| {
        if path.is_empty() {
            key.to_string()
        } else {
            format!("{path}.{key}")
        }
    };
    match v {
        Value::Null if !nullable.contains(&path) => Err(format!("null at {path}")),
        Value::Array(xs) => {
            let p = join("*");
            xs.iter()
                .try_for_each(|x| check_json_nulls(x, &p, nullable))
        }
        Value::Object(m) => m
            .iter()
            .try_for_each(|(k, x)| check_json_nulls(x, &join(k), nullable)),
        _ => Ok(()),
    }
}

/// Whether to step around known bugs, so that a run can find the next one: a target skips an
/// input that would hit one (each has an ignored regression test in tests/properties.rs) while
/// this is true. `RIDESPEC_FUZZ_NO_GATES=1` turns the gates off; once a bug is fixed its gate goes.
/// No bug is gated today.
pub fn gates_on() -> bool {
    static ON: std::sync::OnceLock<bool> = std::sync::OnceLock::new();
    *ON.get_or_init(|| std::env::var_os("RIDESPEC_FUZZ_NO_GATES").is_none())
}

/// A `responses` array as JSON (`POST /v1/vehicle/response`'s, or a report's): beyond the nulls
/// [`check_json_nulls`] allows, the PSD arrays may hold `null` only outside `covered_band_hz`
/// (inside it `null` is a NaN or an infinity), and the RMS values are numbers whenever two grid
/// points or more are covered.
pub fn check_responses_json(responses: &Value) -> Check {
    let Some(responses) = responses.as_array() else {
        return Err(format!("responses is not an array: {responses}"));
    };
    for (i, r) in responses.iter().enumerate() {
        let freqs: Vec<f64> = r["frequency_hz"]
            .as_array()
            .ok_or_else(|| format!("responses[{i}].frequency_hz is not an array"))?
            .iter()
            .map(|f| f.as_f64().unwrap_or(f64::NAN))
            .collect();
        let band = match &r["covered_band_hz"] {
            Value::Null => None,
            b => Some([b[0].as_f64(), b[1].as_f64()]),
        };
        let covered = |f: f64| matches!(band, Some([Some(lo), Some(hi)]) if f >= lo && f <= hi);
        for key in [
            "road_input_psd_m2_hz",
            "vertical_acceleration_psd",
            "pitch_acceleration_psd",
        ] {
            let Some(xs) = r[key].as_array() else {
                continue;
            };
            for (j, x) in xs.iter().enumerate() {
                if x.is_null() && freqs.get(j).is_some_and(|&f| covered(f)) {
                    return Err(format!(
                        "responses[{i}].{key}[{j}] is null inside the covered band {band:?}"
                    ));
                }
            }
        }
        let points = freqs.iter().filter(|&&f| covered(f)).count();
        for key in [
            "vertical_acceleration_rms_m_s2",
            "pitch_acceleration_rms_rad_s2",
        ] {
            if points >= 2 && !r[key].is_number() {
                return Err(format!(
                    "responses[{i}].{key} is {} with {points} grid points covered",
                    r[key]
                ));
            }
        }
    }
    Ok(())
}

/// `bytes` cut into pieces of 1 to `seed` bytes (pseudo-random, from `seed`), as a network might
/// deliver a body; whole for seed 0.
pub fn chunks(bytes: &[u8], seed: u8) -> Vec<&[u8]> {
    if seed == 0 {
        return vec![bytes];
    }
    let mut out = Vec::new();
    let mut state = u32::from(seed).wrapping_mul(2_654_435_761) | 1;
    let mut rest = bytes;
    while !rest.is_empty() {
        state ^= state << 13;
        state ^= state >> 17;
        state ^= state << 5;
        let n = (1 + state % u32::from(seed)) as usize;
        let (a, b) = rest.split_at(n.min(rest.len()));
        out.push(a);
        rest = b;
    }
    out
}

/// `bytes` cut as [`chunks`] cuts them, as the items of a body stream.
pub fn frames(bytes: &[u8], seed: u8) -> Vec<Result<axum::body::Bytes, std::io::Error>> {
    chunks(bytes, seed)
        .into_iter()
        .map(|c| Ok(axum::body::Bytes::copy_from_slice(c)))
        .collect()
}

/// The real router (body limit 1 MiB, `max_samples` 20 000) and one current-thread runtime to
/// drive it, made once.
pub struct Fixture {
    pub runtime: tokio::runtime::Runtime,
    pub router: axum::Router,
}

pub fn fixture() -> &'static Fixture {
    static FIXTURE: std::sync::OnceLock<Fixture> = std::sync::OnceLock::new();
    FIXTURE.get_or_init(|| Fixture {
        runtime: tokio::runtime::Builder::new_current_thread()
            .enable_time()
            .build()
            .expect("a runtime"),
        router: ridespec::http::app(&ridespec::http::Settings {
            body_limit_bytes: 1 << 20,
            max_samples: 20_000,
            ..Default::default()
        }),
    })
}
