//! `/v1/vehicle/*`: the vehicle alone — presets, modal table, inertance and ride response.

use super::body::JsonBody;
use super::compress::{AcceptEncoding, Encoded};
use super::docs::{GetProblems, JsonProblems};
use super::error::AppError;
use super::{json_bytes, AppState};
use crate::request::{ModesRequest, ResponseInputs, ResponseRequest, VehicleSpec};
use crate::spectral::models;
use crate::spectral::response::{self, SpeedResponse, Speeds};
use crate::spectral::sweep::{self, SweepRow};
use crate::spectral::vehicle::{self, modes::modes as modal_table, Mode, Parameters, Preset};
use axum::extract::State;
use axum::response::Response;
use axum::Json;
use serde::Serialize;
use utoipa::ToSchema;

/// The vehicle as resolved and its modes.
#[derive(Debug, Serialize, ToSchema)]
pub struct ModesResponse {
    pub vehicle: Parameters,
    pub modes: Vec<Mode>,
}

/// The vehicle as resolved and its response at each speed.
#[derive(Debug, Serialize, ToSchema)]
pub struct VehicleResponse {
    pub vehicle: Parameters,
    /// One per listed speed; empty when only a range of speeds is given.
    pub responses: Vec<SpeedResponse>,
    /// One compact row per speed of the requested range; absent unless a range was asked for.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub speed_sweep: Option<Vec<SweepRow>>,
}

/// The vehicle presets; the first is the default.
#[utoipa::path(get, path = "/v1/vehicle/presets", tag = "vehicle",
    responses(
        (status = 200, description = "The presets", body = [Preset]),
        GetProblems,
    ))]
pub async fn presets() -> Json<Vec<Preset>> {
    Json(vehicle::presets())
}

/// The vehicle's modal table: natural and damped frequencies, damping ratios, mode shapes.
#[utoipa::path(post, path = "/v1/vehicle/modes", tag = "vehicle",
    request_body(content = Option<ModesRequest>, description = "The vehicle (default `barbosa-2011`); an empty body is the default; may be gzip (`Content-Encoding: gzip`)",
        example = json!({"vehicle": {"preset": "barbosa-2011"}})),
    responses(
        (status = 200, description = "The modal table", body = ModesResponse),
        JsonProblems,
    ))]
pub async fn modes(
    State(state): State<AppState>,
    AcceptEncoding(coding): AcceptEncoding,
    JsonBody(req): JsonBody<Option<ModesRequest>>,
) -> Result<Response, AppError> {
    // No body, `{}` and `null` are all the default vehicle.
    let req = req.unwrap_or_default();
    let admission = state.compute.admit()?;
    let vehicle = VehicleSpec::resolve(req.vehicle.as_ref())?;
    let body = state
        .compute
        .run(&admission, move |_| -> Result<Encoded, AppError> {
            let modes = modal_table(&vehicle.system())?;
            let vehicle = vehicle.parameters();
            let body = crate::json_out::to_vec(&ModesResponse { vehicle, modes })
                .map_err(|e| AppError::Internal(e.to_string()))?;
            Encoded::new(coding, body)
        })
        .await??;
    Ok(json_bytes(body))
}

/// Vertical and pitch inertance at each speed, with the ride response to a model road if given.
#[utoipa::path(post, path = "/v1/vehicle/response", tag = "vehicle",
    request_body(content = ResponseRequest, description = "Vehicle, speeds, grid and an optional model road; may be gzip (`Content-Encoding: gzip`)",
        example = json!({
            "speeds_kmh": [25.6, 120],
            "frequency": {"min_hz": 0.5, "max_hz": 30, "points": 60, "scale": "log"},
            "road": {"iso_class": "C"}
        })),
    responses(
        (status = 200, description = "The response at each speed", body = VehicleResponse),
        JsonProblems,
    ))]
pub async fn response(
    State(state): State<AppState>,
    AcceptEncoding(coding): AcceptEncoding,
    JsonBody(req): JsonBody<ResponseRequest>,
) -> Result<Response, AppError> {
    let admission = state.compute.admit()?;
    let ResponseInputs {
        vehicle,
        speeds,
        grid,
        road,
        comfort,
        sweep,
    } = req.resolve()?;
    let body = state
        .compute
        .run(&admission, move |_| -> Result<Encoded, AppError> {
            // One solve per frequency for the listed speeds and the sweep alike.
            // Kept between requests as the report keeps its own (the same bits either way).
            let model = models::frequency_model(vehicle.system(), &grid.frequencies());
            let listed = speeds.as_ref().map_or(&[][..], Speeds::kmh);
            let responses = response::responses_on(&model, listed, &road, &comfort);
            let speed_sweep = sweep
                .as_ref()
                .map(|r| sweep::rows(&model, &road, r.speeds(), &comfort));
            let vehicle = vehicle.parameters();
            let body = crate::json_out::to_vec(&VehicleResponse {
                vehicle,
                responses,
                speed_sweep,
            })
            .map_err(|e| AppError::Internal(e.to_string()))?;
            Encoded::new(coding, body)
        })
        .await??;
    Ok(json_bytes(body))
}
