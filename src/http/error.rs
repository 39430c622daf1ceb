//! Every failure as an RFC 9457 `application/problem+json` response: [`AppError::class`] is the one
//! place that gives each failure its status, type and title.

use crate::formats::UploadError;
use crate::request::RequestError;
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
    /// A `Content-Encoding` other than `gzip` or `identity` (415), the header's value.
    #[error("unsupported content encoding {0}")]
    UnsupportedEncoding(String),
    /// A `Content-Encoding: gzip` body the decoder could not read (400), the decoder's message.
    #[error("corrupt gzip body: {0}")]
    CorruptEncoding(String),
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

impl From<RequestError> for AppError {
    fn from(e: RequestError) -> Self {
        match e {
            RequestError::Invalid(i) => AppError::Invalid(i),
            RequestError::MalformedJson(m) => AppError::MalformedJson(m),
            RequestError::TooManySamples { limit } => AppError::TooManySamples { limit },
            RequestError::TooManyResampled(t) => AppError::TooManyResampled(t),
        }
    }
}

/// What a server error was, left in its response's extensions for
/// [`log_errors`](super::middleware::log_errors).
#[derive(Debug, Clone)]
pub struct LoggedError(pub String);

impl AppError {
    /// Each failure's status, problem type (`urn:ridespec:problem:{type}`) and title: the
    /// catalogue README's "Errors" table lists.
    pub fn class(&self) -> (StatusCode, &'static str, &'static str) {
        use StatusCode as S;
        match self {
            AppError::Invalid(_) => (S::UNPROCESSABLE_ENTITY, "invalid-input", "Invalid input"),
            AppError::MalformedJson(_) => (S::BAD_REQUEST, "malformed-json", "Malformed JSON"),
            AppError::BadRequest(_) => (S::BAD_REQUEST, "bad-request", "Bad request"),
            AppError::UnsupportedMediaType(_) => (
                S::UNSUPPORTED_MEDIA_TYPE,
                "unsupported-media-type",
                "Unsupported media type",
            ),
            AppError::UnsupportedEncoding(_) => (
                S::UNSUPPORTED_MEDIA_TYPE,
                "unsupported-content-encoding",
                "Unsupported content encoding",
            ),
            AppError::CorruptEncoding(_) => (
                S::BAD_REQUEST,
                "corrupt-content-encoding",
                "Corrupt compressed body",
            ),
            AppError::BodyTooLarge { .. } => (
                S::PAYLOAD_TOO_LARGE,
                "body-too-large",
                "Request body too large",
            ),
            AppError::TooManySamples { .. } | AppError::TooManyResampled(_) => {
                (S::PAYLOAD_TOO_LARGE, "too-many-samples", "Too many samples")
            }
            AppError::Overloaded => (S::SERVICE_UNAVAILABLE, "overloaded", "Service saturated"),
            AppError::Timeout(_) => (S::SERVICE_UNAVAILABLE, "timeout", "Request timed out"),
            AppError::NotFound(_) => (S::NOT_FOUND, "not-found", "Not found"),
            AppError::MethodNotAllowed => (
                S::METHOD_NOT_ALLOWED,
                "method-not-allowed",
                "Method not allowed",
            ),
            AppError::Unauthorized => (S::UNAUTHORIZED, "unauthorized", "Unauthorized"),
            AppError::Internal(_) => (S::INTERNAL_SERVER_ERROR, "internal", "Internal error"),
        }
    }

    pub fn status(&self) -> StatusCode {
        self.class().0
    }

    pub fn problem(&self) -> Problem {
        let (status, kind, title) = self.class();
        let (detail, field, value) = match self {
            AppError::Invalid(i) => (
                format!("{}: {}", i.field, i.message),
                Some(i.field.clone()),
                Some(i.value.clone()).filter(|v| !v.is_empty()),
            ),
            AppError::MalformedJson(m) => (excerpt(m), None, None),
            AppError::BadRequest(m) => (excerpt(m), None, None),
            AppError::UnsupportedMediaType(t) => (
                "send application/json, text/csv, text/plain, application/octet-stream or multipart/form-data".to_string(),
                Some("content-type".to_string()),
                Some(excerpt(t)),
            ),
            AppError::UnsupportedEncoding(v) => (
                "send Content-Encoding: gzip, or no Content-Encoding".to_string(),
                Some("content-encoding".to_string()),
                Some(excerpt(v)),
            ),
            AppError::CorruptEncoding(m) => (
                format!(
                    "Content-Encoding: gzip, but the body is not a gzip stream ({})",
                    excerpt(m)
                ),
                Some("content-encoding".to_string()),
                Some("gzip".to_string()),
            ),
            AppError::BodyTooLarge { limit } => (
                format!("the body limit is {limit} bytes (RIDESPEC_BODY_LIMIT_BYTES)"),
                Some("body".to_string()),
                None,
            ),
            AppError::TooManySamples { limit } => (
                format!("a profile may have at most {limit} samples (RIDESPEC_MAX_SAMPLES)"),
                Some("profile".to_string()),
                None,
            ),
            AppError::TooManyResampled(t) => (
                format!("{t} (RIDESPEC_MAX_SAMPLES)"),
                Some(t.field.clone()),
                Some(excerpt(&t.spacing_m.to_string())),
            ),
            AppError::Overloaded => (
                format!(
                    "every worker is busy and the queue is full; retry after {RETRY_AFTER_S} s"
                ),
                None,
                None,
            ),
            AppError::Timeout(s) => (
                format!("the request took longer than {s} s (RIDESPEC_REQUEST_TIMEOUT_S)"),
                None,
                None,
            ),
            AppError::NotFound(path) => (
                "no such resource; see /openapi.json".to_string(),
                Some("path".to_string()),
                Some(excerpt(path)),
            ),
            AppError::MethodNotAllowed => (
                "this resource does not accept that method; see /openapi.json".to_string(),
                None,
                None,
            ),
            AppError::Unauthorized => {
                ("send Authorization: Bearer <token>".to_string(), None, None)
            }
            AppError::Internal(_) => ("the error was logged".to_string(), None, None),
        };
        Problem {
            kind: format!("urn:ridespec:problem:{kind}"),
            title: title.to_string(),
            status: status.as_u16(),
            detail,
            field,
            value,
        }
    }
}

impl IntoResponse for AppError {
    fn into_response(self) -> Response {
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
        if matches!(self, AppError::UnsupportedEncoding(_)) {
            // RFC 9110 §12.5.3: the codings this server takes.
            headers.insert(header::ACCEPT_ENCODING, HeaderValue::from_static("gzip"));
        }
        if matches!(self, AppError::Unauthorized) {
            headers.insert(header::WWW_AUTHENTICATE, HeaderValue::from_static("Bearer"));
        }
        if let AppError::Internal(e) = self {
            res.extensions_mut().insert(LoggedError(e));
        }
        res
    }
}
