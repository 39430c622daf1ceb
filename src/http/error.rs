//! Every failure as an RFC 9457 `application/problem+json` response.

use crate::formats::UploadError;
use crate::spectral::{excerpt, InvalidInput, ProfileError, TooManySamples};
use axum::http::{header, HeaderValue, StatusCode};
use axum::response::{IntoResponse, Response};
use serde::Serialize;
use utoipa::ToSchema;

/// Seconds a client is asked to wait when the service is saturated.
pub const RETRY_AFTER_S: u64 = 1;

/// An RFC 9457 problem document.
#[derive(Debug, Clone, PartialEq, Serialize, ToSchema)]
pub struct Problem {
    /// A URI naming the kind of problem, e.g. `urn:ridespec:problem:invalid-input`.
    #[serde(rename = "type")]
    pub kind: String,
    pub title: String,
    pub status: u16,
    pub detail: String,
    /// The offending field, as the request names it (`profile.spacing_m`, `line 12, column 2`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub field: Option<String>,
    /// A bounded excerpt of the offending value.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub value: Option<String>,
}

/// Why a request failed.
#[derive(Debug, thiserror::Error)]
pub enum AppError {
    /// A value the analysis cannot accept (422).
    #[error(transparent)]
    Invalid(#[from] InvalidInput),
    /// A body that is not well-formed JSON (400).
    #[error("malformed JSON: {0}")]
    MalformedJson(String),
    /// A malformed request other than JSON: multipart framing, an unreadable body (400).
    #[error("bad request: {0}")]
    BadRequest(String),
    #[error("unsupported media type {0}")]
    UnsupportedMediaType(String),
    #[error("request body larger than {limit} bytes")]
    BodyTooLarge { limit: usize },
    #[error("more than {limit} samples")]
    TooManySamples { limit: usize },
    /// Resampling irregular stations would make more samples than the limit (413, as
    /// `TooManySamples`, the field the spacing).
    #[error(transparent)]
    TooManyResampled(TooManySamples),
    #[error("saturated")]
    Overloaded,
    #[error("timed out after {0} s")]
    Timeout(f64),
    #[error("not found")]
    NotFound(String),
    #[error("method not allowed")]
    MethodNotAllowed,
    #[error("unauthorized")]
    Unauthorized,
    #[error("internal error: {0}")]
    Internal(String),
}

impl From<UploadError> for AppError {
    fn from(e: UploadError) -> Self {
        match e {
            UploadError::Invalid(i) => AppError::Invalid(i),
            UploadError::TooManySamples { limit } => AppError::TooManySamples { limit },
        }
    }
}

impl From<ProfileError> for AppError {
    fn from(e: ProfileError) -> Self {
        match e {
            ProfileError::Invalid(i) => AppError::Invalid(i),
            ProfileError::TooManySamples(t) => AppError::TooManyResampled(t),
        }
    }
}

impl AppError {
    pub fn status(&self) -> StatusCode {
        match self {
            AppError::Invalid(_) => StatusCode::UNPROCESSABLE_ENTITY,
            AppError::MalformedJson(_) | AppError::BadRequest(_) => StatusCode::BAD_REQUEST,
            AppError::UnsupportedMediaType(_) => StatusCode::UNSUPPORTED_MEDIA_TYPE,
            AppError::BodyTooLarge { .. }
            | AppError::TooManySamples { .. }
            | AppError::TooManyResampled(_) => StatusCode::PAYLOAD_TOO_LARGE,
            AppError::Overloaded | AppError::Timeout(_) => StatusCode::SERVICE_UNAVAILABLE,
            AppError::NotFound(_) => StatusCode::NOT_FOUND,
            AppError::MethodNotAllowed => StatusCode::METHOD_NOT_ALLOWED,
            AppError::Unauthorized => StatusCode::UNAUTHORIZED,
            AppError::Internal(_) => StatusCode::INTERNAL_SERVER_ERROR,
        }
    }

    pub fn problem(&self) -> Problem {
        let (kind, title, detail, field, value) = match self {
            AppError::Invalid(i) => (
                "invalid-input",
                "Invalid input",
                format!("{}: {}", i.field, i.message),
                Some(i.field.clone()),
                Some(i.value.clone()).filter(|v| !v.is_empty()),
            ),
            AppError::MalformedJson(m) => {
                ("malformed-json", "Malformed JSON", excerpt(m), None, None)
            }
            AppError::BadRequest(m) => ("bad-request", "Bad request", excerpt(m), None, None),
            AppError::UnsupportedMediaType(t) => (
                "unsupported-media-type",
                "Unsupported media type",
                "send application/json, text/csv, text/plain or multipart/form-data".to_string(),
                Some("content-type".to_string()),
                Some(excerpt(t)),
            ),
            AppError::BodyTooLarge { limit } => (
                "body-too-large",
                "Request body too large",
                format!("the body limit is {limit} bytes (RIDESPEC_BODY_LIMIT_BYTES)"),
                Some("body".to_string()),
                None,
            ),
            AppError::TooManySamples { limit } => (
                "too-many-samples",
                "Too many samples",
                format!("a profile may have at most {limit} samples (RIDESPEC_MAX_SAMPLES)"),
                Some("profile".to_string()),
                None,
            ),
            AppError::TooManyResampled(t) => (
                "too-many-samples",
                "Too many samples",
                format!("{t} (RIDESPEC_MAX_SAMPLES)"),
                Some(t.field.clone()),
                Some(excerpt(&t.spacing_m.to_string())),
            ),
            AppError::Overloaded => (
                "overloaded",
                "Service saturated",
                format!(
                    "every worker is busy and the queue is full; retry after {RETRY_AFTER_S} s"
                ),
                None,
                None,
            ),
            AppError::Timeout(s) => (
                "timeout",
                "Request timed out",
                format!("the request took longer than {s} s (RIDESPEC_REQUEST_TIMEOUT_S)"),
                None,
                None,
            ),
            AppError::NotFound(path) => (
                "not-found",
                "Not found",
                "no such resource; see /openapi.json".to_string(),
                Some("path".to_string()),
                Some(excerpt(path)),
            ),
            AppError::MethodNotAllowed => (
                "method-not-allowed",
                "Method not allowed",
                "this resource does not accept that method; see /openapi.json".to_string(),
                None,
                None,
            ),
            AppError::Unauthorized => (
                "unauthorized",
                "Unauthorized",
                "send Authorization: Bearer <token>".to_string(),
                None,
                None,
            ),
            AppError::Internal(_) => (
                "internal",
                "Internal error",
                "the error was logged".to_string(),
                None,
                None,
            ),
        };
        Problem {
            kind: format!("urn:ridespec:problem:{kind}"),
            title: title.to_string(),
            status: self.status().as_u16(),
            detail,
            field,
            value,
        }
    }
}

impl IntoResponse for AppError {
    fn into_response(self) -> Response {
        if let AppError::Internal(e) = &self {
            tracing::error!(error = %e, "internal error");
        }
        let status = self.status();
        let body = serde_json::to_vec(&self.problem()).expect("a problem serialises");
        let mut res = (status, body).into_response();
        let headers = res.headers_mut();
        headers.insert(
            header::CONTENT_TYPE,
            HeaderValue::from_static("application/problem+json"),
        );
        if matches!(self, AppError::Overloaded | AppError::Timeout(_)) {
            headers.insert(header::RETRY_AFTER, HeaderValue::from(RETRY_AFTER_S));
        }
        if matches!(self, AppError::Unauthorized) {
            headers.insert(header::WWW_AUTHENTICATE, HeaderValue::from_static("Bearer"));
        }
        res
    }
}

/// A serde_json error: 400 when the text is not JSON, 422 when it is JSON of the wrong shape.
pub fn json_error(e: serde_path_to_error::Error<serde_json::Error>) -> AppError {
    use serde_json::error::Category;
    let path = e.path().to_string();
    let inner = e.into_inner();
    match inner.classify() {
        Category::Data => {
            let field = if path == "." {
                "body".to_string()
            } else {
                path
            };
            AppError::Invalid(InvalidInput::new(
                field,
                "",
                strip_position(&inner.to_string()),
            ))
        }
        _ => AppError::MalformedJson(inner.to_string()),
    }
}

/// serde_json's "... at line 1 column 42" suffix, which means nothing once the field is named.
fn strip_position(msg: &str) -> String {
    match msg.rfind(" at line ") {
        Some(i) => msg[..i].to_string(),
        None => msg.to_string(),
    }
}
