//! The REST transport: one file per resource, and the router that merges them.
//!
//! * [`analyses`] — `POST /v1/analyses`; [`charts`] — `POST /v1/charts/{kind}`; [`vehicle`] —
//!   `/v1/vehicle/*`; [`iso8608`] — the classes; [`ops`] — health, readiness, metrics; [`page`] —
//!   `GET /`, the page for a person, with its assets beside it; [`vibration`] — `POST /v1/vibration`.
//! * [`body`] — media types, bounded and streamed bodies, the JSON extractor; [`encoding`] —
//!   `Content-Encoding: gzip` bodies, inflated within the body limit; [`compress`] — answers in
//!   the coding `Accept-Encoding` asks, compressed in the bounded work.
//! * [`error`] — every failure as a problem document; [`docs`] — the OpenAPI document.
//! * [`settings`], [`state`], [`middleware`], [`compute`] (the workers), [`server`] (the socket).

pub mod analyses;
pub mod body;
pub mod charts;
pub mod compress;
pub mod compute;
pub mod docs;
pub mod encoding;
pub mod error;
pub mod iso8608;
pub mod middleware;
pub mod ops;
pub mod page;
pub mod server;
pub mod settings;
pub mod state;
pub mod vehicle;
pub mod vibration;

pub use docs::openapi;
pub use server::serve;
pub use settings::{
    ApiTokens, Protected, Settings, DEFAULT_BODY_LIMIT_BYTES, DEFAULT_DRAIN_DELAY,
    DEFAULT_DRAIN_TIMEOUT, DEFAULT_MAX_SAMPLES, DEFAULT_TIMEOUT, QUEUE_PER_WORKER,
};
pub use state::AppState;

use error::AppError;

use axum::extract::{DefaultBodyLimit, Request};
use axum::http::{header, HeaderValue, Method};
use axum::middleware as mw;
use axum::response::Response;
use axum::Router;
use tower_http::cors::{AllowOrigin, CorsLayer};
use tower_http::request_id::{MakeRequestUuid, PropagateRequestIdLayer, SetRequestIdLayer};
use tower_http::trace::TraceLayer;
use utoipa_swagger_ui::SwaggerUi;

/// A JSON body already serialised and encoded (off the runtime, with the computation).
pub(crate) fn json_bytes(body: compress::Encoded) -> Response {
    body.into_response([(
        header::CONTENT_TYPE,
        HeaderValue::from_static("application/json"),
    )])
}

/// The whole service: routes, docs and middleware.
pub fn app(settings: &Settings) -> Router {
    app_with_state(settings, AppState::new(settings))
}

fn cors(origins: &[String]) -> Option<CorsLayer> {
    if origins.is_empty() {
        return None;
    }
    let allow = if origins.iter().any(|o| o == "*") {
        AllowOrigin::any()
    } else {
        AllowOrigin::list(origins.iter().filter_map(|o| HeaderValue::from_str(o).ok()))
    };
    Some(
        CorsLayer::new()
            .allow_origin(allow)
            .allow_methods([Method::GET, Method::POST])
            .allow_headers([
                header::CONTENT_TYPE,
                header::CONTENT_ENCODING,
                header::AUTHORIZATION,
            ])
            .expose_headers([
                header::HeaderName::from_static("x-request-id"),
                header::RETRY_AFTER,
            ]),
    )
}

async fn not_found(req: Request) -> AppError {
    AppError::NotFound(req.uri().path().to_string())
}

async fn method_not_allowed() -> AppError {
    AppError::MethodNotAllowed
}

/// [`app`] for a given state (so a caller can keep a handle on readiness and the workers).
pub fn app_with_state(settings: &Settings, state: AppState) -> Router {
    let (routes, api) = docs::api_router().split_for_parts();
    // The answers that are the same bytes every time, compressed once per coding.
    let statics = Router::new()
        .merge(SwaggerUi::new("/docs").url("/openapi.json", api))
        .route("/", axum::routing::get(page::index))
        .route("/page/{name}", axum::routing::get(page::asset))
        .route_layer(mw::from_fn_with_state(state.clone(), compress::statics));
    let router = routes
        .merge(statics)
        .fallback(not_found)
        .method_not_allowed_fallback(method_not_allowed)
        // Inside the routes (an unknown path stays a 404) and behind the bearer tokens.
        .route_layer(mw::from_fn_with_state(state.clone(), encoding::decode))
        .layer(mw::from_fn_with_state(state.clone(), middleware::authorize))
        .layer(mw::from_fn_with_state(state.clone(), middleware::timeout))
        .layer(DefaultBodyLimit::max(settings.body_limit_bytes))
        .with_state(state);
    let router = match cors(&settings.cors_origins) {
        Some(cors) => router.layer(cors),
        None => router,
    };
    router
        .layer(mw::from_fn(middleware::log_errors))
        .layer(mw::from_fn(middleware::track))
        .layer(PropagateRequestIdLayer::x_request_id())
        .layer(TraceLayer::new_for_http().make_span_with(|req: &Request| {
            let id = req.headers().get("x-request-id").and_then(|v| v.to_str().ok()).unwrap_or("");
            tracing::info_span!("request", method = %req.method(), uri = %req.uri(), request_id = %id)
        }))
        .layer(SetRequestIdLayer::x_request_id(MakeRequestUuid))
}

/// A header map with `name` once for each of `values`, in order: the request the tests of a
/// header's reader ([`encoding`], [`compress`]'s negotiation) hand it.
#[cfg(test)]
pub(crate) fn header_values(name: header::HeaderName, values: &[&str]) -> axum::http::HeaderMap {
    let mut h = axum::http::HeaderMap::new();
    for v in values {
        h.append(&name, HeaderValue::from_str(v).unwrap());
    }
    h
}
