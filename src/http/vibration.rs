//! `POST /v1/vibration`: an acceleration record (JSON, or delimited text with its options in the
//! query string) weighted and evaluated by ISO 2631-1 / ISO 8041-1. The handler reads the body
//! off the wire; [`crate::request::vibration::vibration`] does the rest, as for the CLI.

use super::body::{media_type, read_limited, MediaType};
use super::docs::UploadProblems;
use super::error::AppError;
use super::{json_bytes, AppState};
use crate::request::vibration::{vibration, VibrationBody, VibrationQuery, VibrationRequest};
use crate::spectral::comfort::ComfortReaction;
use crate::spectral::time::vibration::{Axis, AxisFigures, RecordFigures};
use axum::extract::{Request, State};
use axum::response::Response;
use serde::Serialize;
use std::collections::BTreeMap;
use utoipa::ToSchema;

/// The answer of `POST /v1/vibration` for one record (the schema of
/// [`crate::spectral::time::vibration::VibrationReport`] in this form).
#[derive(Serialize, ToSchema)]
pub struct OneRecordReport {
    /// Samples per second (Hz).
    sample_rate_hz: f64,
    /// Samples in the record.
    samples: usize,
    /// T = samples / sample_rate_hz (s).
    duration_s: f64,
    /// The running RMS integration time tau (s): 1.
    running_rms_tau_s: f64,
    /// `m/s^2`, or `rad/s^2` for a rotational record.
    #[schema(example = "m/s^2")]
    unit: String,
    #[schema(inline)]
    #[serde(flatten)]
    figures: RecordFigures,
    /// a_w of a translational record (m/s^2; ISO 2631-1 8.2 with k = 1); absent for a rotational
    /// one.
    vibration_total_value_m_s2: Option<f64>,
    /// Every ISO 2631-1 Annex C reaction whose range holds a_v, mildest first (empty for a
    /// rotational record).
    reactions: Vec<ComfortReaction>,
    /// What the figures should be read with (the 100 Hz corner left out at or below 200 Hz).
    warnings: Vec<String>,
}

/// The answer of `POST /v1/vibration` for several axes.
#[derive(Serialize, ToSchema)]
pub struct AxesReport {
    /// Samples per second (Hz).
    sample_rate_hz: f64,
    /// Samples per axis.
    samples: usize,
    /// T = samples / sample_rate_hz (s).
    duration_s: f64,
    /// The running RMS integration time tau (s): 1.
    running_rms_tau_s: f64,
    /// `m/s^2`.
    #[schema(example = "m/s^2")]
    unit: String,
    /// The figures of each axis given (`x`, `y`, `z`), with its multiplying factor k.
    axes: BTreeMap<Axis, AxisFigures>,
    /// a_v = sqrt(sum k^2 a_w^2) (m/s^2; ISO 2631-1 8.2 eq. 9).
    vibration_total_value_m_s2: f64,
    /// Every ISO 2631-1 Annex C reaction whose range holds a_v, mildest first.
    reactions: Vec<ComfortReaction>,
    /// What the figures should be read with (the 100 Hz corner left out at or below 200 Hz).
    warnings: Vec<String>,
}

/// The answer of `POST /v1/vibration`: one record, or several axes.
#[derive(Serialize, ToSchema)]
#[serde(untagged)]
pub enum VibrationAnswer {
    OneRecord(OneRecordReport),
    Axes(AxesReport),
}

/// Weight an acceleration record and give its ISO 2631-1 figures.
///
/// The body is `application/json` (a `VibrationRequest`: `sample_rate_hz` and one of
/// `acceleration_m_s2`, `angular_acceleration_rad_s2`, `axes`) or delimited text (`text/csv`,
/// `text/plain`, `application/octet-stream`; options in the query string): one column of samples
/// (with `sample_rate_hz`), a time column (s, uniform) then one column of samples, or by header
/// columns `x`, `y`, `z` (after an optional time column). The record is filtered from rest by the
/// weighting of ISO 8041-1 Table 3 (bilinear, prewarped; at or below 200 Hz the 100 Hz corner is
/// left out, with a warning), and the answer gives a_w, the running RMS maxima (MTVV, tau = 1 s,
/// linear and exponential), VDV, the crest factor, the ratios of ISO 2631-1 6.3.3 and whether the
/// basic method suffices; several axes also give the vibration total value (ISO 2631-1 8.2,
/// factors of Table 1 for seated comfort unless named) and the Annex C reactions. Limits: 2 to
/// 4000000 samples per axis (a 422 naming the field), 1 to 100000 Hz.
#[utoipa::path(
    post,
    path = "/v1/vibration",
    operation_id = "vibration",
    tag = "vibration",
    params(VibrationQuery),
    request_body(
        description = "The record; any form may be gzip (`Content-Encoding: gzip`)",
        content(
            (VibrationRequest = "application/json", example = json!({
                "sample_rate_hz": 1000,
                "acceleration_m_s2": [0.0, 0.1, 0.3, 0.2, -0.1, -0.3, -0.2, 0.0],
                "weighting": "Wk"
            })),
            (String = "text/csv"),
            (String = "text/plain"),
        )
    ),
    responses(
        (status = 200, description = "The ISO 2631-1 figures of the record", body = VibrationAnswer),
        UploadProblems,
    )
)]
pub async fn create(State(state): State<AppState>, req: Request) -> Result<Response, AppError> {
    let admission = state.compute.admit()?;
    let coding = super::compress::negotiate(req.headers());
    let query = VibrationQuery::parse(req.uri().query())?;
    let kind = media_type(req.headers());
    let text = match kind {
        MediaType::Json => false,
        MediaType::Text | MediaType::OctetStream => true,
        MediaType::Multipart => {
            return Err(AppError::UnsupportedMediaType(
                "multipart/form-data: this resource takes application/json or text".into(),
            ))
        }
        MediaType::Missing => return Err(AppError::UnsupportedMediaType("(none)".into())),
        MediaType::Other(t) => return Err(AppError::UnsupportedMediaType(t)),
    };
    let (parts, body) = req.into_parts();
    let bytes = read_limited(&parts.headers, body, state.settings.body_limit_bytes).await?;
    let body = state
        .compute
        .run(
            &admission,
            move |_| -> Result<super::compress::Encoded, AppError> {
                let form = if text {
                    VibrationBody::Text(&bytes)
                } else {
                    VibrationBody::Json(&bytes)
                };
                let report = vibration(form, &query)?;
                let body = crate::json_out::to_vec(&report)
                    .map_err(|e| AppError::Internal(e.to_string()))?;
                super::compress::Encoded::new(coding, body)
            },
        )
        .await??;
    Ok(json_bytes(body))
}
