//! Request bodies: media types, bounded reads, streamed uploads, and a JSON extractor whose every
//! rejection is a problem document.

use super::encoding::InflateError;
use super::error::AppError;
use super::AppState;
use crate::formats::upload::UploadReader;
use axum::body::{Body, Bytes};
use axum::extract::{FromRequest, Request};
use axum::http::{header, HeaderMap};
use http_body_util::{BodyExt, LengthLimitError, Limited};
use serde::de::DeserializeOwned;

/// What a request body claims to be.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum MediaType {
    Json,
    /// `text/csv`, `text/plain`, `text/tab-separated-values`.
    Text,
    /// `application/octet-stream`: an upload of any format (an OpenCRG binary file, say); as
    /// for text, the content decides the format.
    OctetStream,
    Multipart,
    Missing,
    Other(String),
}

pub fn media_type(headers: &HeaderMap) -> MediaType {
    let Some(value) = headers.get(header::CONTENT_TYPE) else {
        return MediaType::Missing;
    };
    let raw = String::from_utf8_lossy(value.as_bytes()).to_string();
    let essence = raw
        .split(';')
        .next()
        .unwrap_or("")
        .trim()
        .to_ascii_lowercase();
    match essence.as_str() {
        "application/json" => MediaType::Json,
        e if e.starts_with("application/") && e.ends_with("+json") => MediaType::Json,
        "text/csv" | "text/plain" | "text/tab-separated-values" => MediaType::Text,
        "application/octet-stream" => MediaType::OctetStream,
        "multipart/form-data" => MediaType::Multipart,
        _ => MediaType::Other(raw),
    }
}

/// Refuse at once a body whose declared length is over the limit.
pub fn check_declared_length(headers: &HeaderMap, limit: usize) -> Result<(), AppError> {
    let declared = headers
        .get(header::CONTENT_LENGTH)
        .and_then(|v| v.to_str().ok())
        .and_then(|v| v.parse::<u64>().ok());
    match declared {
        Some(n) if n > limit as u64 => Err(AppError::BodyTooLarge { limit }),
        _ => Ok(()),
    }
}

/// What a failed read of the body was: over the limit (the inflated bytes or, for a gzip body,
/// the compressed ones), a gzip stream the decoder could not read, or the connection failing. The
/// cause may sit under layers of wrapping (`axum::Error`, multipart), so the chain is searched.
pub(crate) fn body_error(e: &(dyn std::error::Error + 'static), limit: usize) -> AppError {
    body_cause(e, limit)
        .unwrap_or_else(|| AppError::BadRequest(format!("the request body could not be read: {e}")))
}

/// The limit or the gzip stream, when either is somewhere in `e`'s chain of causes: the answer
/// of [`body_error`] but for a failing connection, which each reader words its own way.
pub(crate) fn body_cause(e: &(dyn std::error::Error + 'static), limit: usize) -> Option<AppError> {
    let mut cause = Some(e);
    while let Some(c) = cause {
        if c.is::<LengthLimitError>() {
            return Some(AppError::BodyTooLarge { limit });
        }
        if let Some(inflate) = c.downcast_ref::<InflateError>() {
            return Some(AppError::CorruptEncoding(inflate.to_string()));
        }
        cause = c.source();
    }
    None
}

/// The whole body, refused past `limit` bytes without reading further.
pub async fn read_limited(
    headers: &HeaderMap,
    body: Body,
    limit: usize,
) -> Result<Bytes, AppError> {
    check_declared_length(headers, limit)?;
    Limited::new(body, limit)
        .collect()
        .await
        .map(|c| c.to_bytes())
        .map_err(|e| body_error(&*e, limit))
}

/// Feed the body to `reader` frame by frame as it arrives (text and ERD are parsed as they
/// stream, an OpenCRG file is buffered), refused past `limit` bytes.
pub async fn stream_upload(
    headers: &HeaderMap,
    body: Body,
    limit: usize,
    reader: &mut UploadReader,
) -> Result<(), AppError> {
    check_declared_length(headers, limit)?;
    // The length hyper knows (a `Content-Length`, within the limit just checked; none for a body
    // inflated from gzip): the text's columns are then sized once.
    if let Some(len) = axum::body::HttpBody::size_hint(&body).exact() {
        reader.size_hint(usize::try_from(len).unwrap_or(limit).min(limit));
    }
    let mut body = Limited::new(body, limit);
    while let Some(frame) = body.frame().await {
        let frame = frame.map_err(|e| body_error(&*e, limit))?;
        if let Ok(data) = frame.into_data() {
            reader.feed(&data)?;
        }
    }
    Ok(())
}

/// Parse JSON as the request layer does ([`crate::request::parse_json`]).
pub fn parse_json<T: DeserializeOwned>(bytes: &[u8]) -> Result<T, AppError> {
    Ok(crate::request::parse_json(bytes)?)
}

/// A JSON body (an empty body reads as `{}`), every rejection a problem document.
#[derive(Debug)]
pub struct JsonBody<T>(pub T);

impl<T: DeserializeOwned> FromRequest<AppState> for JsonBody<T> {
    type Rejection = AppError;

    async fn from_request(req: Request, state: &AppState) -> Result<Self, Self::Rejection> {
        let (parts, body) = req.into_parts();
        let kind = media_type(&parts.headers);
        let bytes = read_limited(&parts.headers, body, state.settings.body_limit_bytes).await?;
        if bytes.iter().all(u8::is_ascii_whitespace)
            && matches!(kind, MediaType::Missing | MediaType::Json)
        {
            return parse_json(b"{}").map(JsonBody);
        }
        match kind {
            MediaType::Json => parse_json(&bytes).map(JsonBody),
            MediaType::Missing => Err(AppError::UnsupportedMediaType("(none)".into())),
            MediaType::Text => Err(AppError::UnsupportedMediaType(
                "text/*: this resource takes application/json".into(),
            )),
            MediaType::OctetStream => Err(AppError::UnsupportedMediaType(
                "application/octet-stream: this resource takes application/json".into(),
            )),
            MediaType::Multipart => Err(AppError::UnsupportedMediaType(
                "multipart/form-data: this resource takes application/json".into(),
            )),
            MediaType::Other(t) => Err(AppError::UnsupportedMediaType(t)),
        }
    }
}
