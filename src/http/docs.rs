//! The OpenAPI document: generated from the handlers' annotations, served at `/openapi.json`
//! and committed as `openapi/openapi.json` (a test keeps the two equal).

use super::error::Problem;
use super::state::AppState;
use super::{analyses, charts, iso8608, ops, vehicle, vibration};
use crate::formats::{Decimal, FieldDelimiter, Missing};
use crate::spectral::DistanceUnits;
use std::collections::BTreeMap;
use utoipa::openapi::{self, ContentBuilder, Ref, RefOr, ResponseBuilder};
use utoipa::OpenApi;
use utoipa_axum::router::OpenApiRouter;
use utoipa_axum::routes;

#[derive(OpenApi)]
#[openapi(
    info(
        title = "ridespec",
        description = "Road profile PSD (Welch), ISO 8608 class, IRI (ASTM E1926) and the ride response of a \
                       4-DOF half-car with wheelbase delay (Barbosa 2011, corrected), as JSON. Errors are \
                       RFC 9457 application/problem+json. Every request body (JSON, text, octet-stream or \
                       multipart) may be sent with `Content-Encoding: gzip` (also `x-gzip`; a stream of \
                       several members is read whole); the body limit (RIDESPEC_BODY_LIMIT_BYTES) holds \
                       for the compressed and for the inflated bytes, so a body inflating past it is a 413 \
                       while it streams. A corrupt gzip stream is a 400 and any other coding a 415, each \
                       with `field: content-encoding`.",
        license(name = "MIT")
    ),
    tags(
        (name = "analyses", description = "The full analysis of a measured profile"),
        (name = "vehicle", description = "The half-car alone"),
        (name = "iso8608", description = "ISO 8608 roughness classes"),
        (name = "vibration", description = "Measured acceleration records (ISO 2631-1, ISO 8041-1)"),
        (name = "operations", description = "Health, readiness and metrics")
    ),
    // Schemas only query parameters name (the upload's units and its CSV dialect), which no body
    // schema brings in: without them the parameters' `$ref`s would dangle.
    components(schemas(Problem, DistanceUnits, Decimal, FieldDelimiter, Missing))
)]
struct ApiDoc;

pub(crate) fn api_router() -> OpenApiRouter<AppState> {
    OpenApiRouter::with_openapi(ApiDoc::openapi())
        .routes(routes!(analyses::create))
        .routes(routes!(charts::chart))
        .routes(routes!(vehicle::modes))
        .routes(routes!(vehicle::response))
        .routes(routes!(vehicle::presets))
        .routes(routes!(iso8608::classes))
        .routes(routes!(vibration::create))
        .routes(routes!(ops::healthz))
        .routes(routes!(ops::readyz))
        .routes(routes!(ops::metrics))
}

/// The OpenAPI document, generated from the handlers' annotations.
pub fn openapi() -> utoipa::openapi::OpenApi {
    api_router().split_for_parts().1
}

/// The problem responses of a route, documented once: `(status, description)` each with the
/// `Problem` schema as `application/problem+json`.
fn problems(list: &[(&str, &str)]) -> BTreeMap<String, RefOr<openapi::Response>> {
    list.iter()
        .map(|(status, description)| {
            let problem = ContentBuilder::new()
                .schema(Some(Ref::from_schema_name("Problem")))
                .build();
            let response = ResponseBuilder::new()
                .description(*description)
                .content("application/problem+json", problem)
                .build();
            (status.to_string(), RefOr::T(response))
        })
        .collect()
}

/// The problems `POST /v1/analyses` (any body form) can answer with.
pub(crate) struct UploadProblems;

impl utoipa::IntoResponses for UploadProblems {
    fn responses() -> BTreeMap<String, RefOr<openapi::Response>> {
        problems(&[
            (
                "400",
                "Malformed JSON or multipart, or a corrupt gzip body (`field: content-encoding`)",
            ),
            ("401", "Missing or wrong bearer token"),
            (
                "413",
                "Body (compressed or inflated) or sample count over the limit",
            ),
            (
                "415",
                "Unsupported media type, or a Content-Encoding other than gzip (`field: content-encoding`)",
            ),
            ("422", "A value the analysis cannot accept"),
            ("503", "Saturated or timed out; see Retry-After"),
        ])
    }
}

/// The problems a JSON `POST /v1/vehicle/*` can answer with.
pub(crate) struct JsonProblems;

impl utoipa::IntoResponses for JsonProblems {
    fn responses() -> BTreeMap<String, RefOr<openapi::Response>> {
        problems(&[
            (
                "400",
                "Malformed JSON, or a corrupt gzip body (`field: content-encoding`)",
            ),
            ("401", "Missing or wrong bearer token"),
            ("413", "Body (compressed or inflated) over the limit"),
            (
                "415",
                "Not JSON, or a Content-Encoding other than gzip (`field: content-encoding`)",
            ),
            ("422", "Invalid parameters"),
            ("503", "Saturated or timed out; see Retry-After"),
        ])
    }
}

/// The problem a `GET /v1/*` can answer with.
pub(crate) struct GetProblems;

impl utoipa::IntoResponses for GetProblems {
    fn responses() -> BTreeMap<String, RefOr<openapi::Response>> {
        problems(&[("401", "Missing or wrong bearer token")])
    }
}

/// The problem an operations endpoint can answer with.
pub(crate) struct OperationsProblems;

impl utoipa::IntoResponses for OperationsProblems {
    fn responses() -> BTreeMap<String, RefOr<openapi::Response>> {
        problems(&[(
            "401",
            "Missing or wrong bearer token, when RIDESPEC_PROTECT_OPERATIONS covers this endpoint",
        )])
    }
}
