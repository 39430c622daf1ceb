//! `POST /v1/analyses`: the full analysis of one profile, as JSON, delimited text or multipart.

use super::body::{media_type, parse_json, read_limited, stream_text, MediaType};
use super::error::{AppError, Problem};
use super::{json_bytes, AppState};
use crate::formats::{table_to_profile, Table, TableOptions, TextReader};
use crate::request::{run_analysis, AnalysisRequest, AnalysisSettings, UploadQuery};
use crate::spectral::Report;
use axum::extract::{FromRequest, Multipart, Request, State};
use axum::response::Response;
use utoipa::ToSchema;

/// A multipart upload: the profile as a file, its options as JSON.
#[derive(ToSchema)]
#[allow(dead_code)]
pub struct MultipartUpload {
    /// Delimited text, as for `text/csv`.
    #[schema(value_type = String, format = Binary)]
    profile: Vec<u8>,
    /// The analysis settings (JSON); or give them in the query string.
    options: Option<AnalysisSettings>,
}

/// Analyse a profile: PSD, ISO 8608 class, IRI, modes and ride response.
///
/// The body is `application/json` (an `AnalysisRequest`), delimited text (`text/csv` or
/// `text/plain`: one column of elevations, station and elevation, or station then one column per
/// track; options in the query string) or `multipart/form-data` (a `profile` file part and an
/// optional `options` JSON part).
#[utoipa::path(
    post,
    path = "/v1/analyses",
    tag = "analyses",
    params(UploadQuery),
    request_body(
        description = "The profile and the analysis settings",
        content(
            (AnalysisRequest = "application/json", example = json!({
                "profile": {
                    "elevations": [0.0, 0.004, -0.002, 0.003, 0.001, -0.001],
                    "stations_m": [0, 20, 40, 60, 80, 100],
                    "spacing_m": 0.25
                },
                "speeds_kmh": [25.6, 120]
            })),
            (String = "text/csv"),
            (String = "text/plain"),
            (MultipartUpload = "multipart/form-data"),
        )
    ),
    responses(
        (status = 200, description = "The analysis", body = Report),
        (status = 400, description = "Malformed JSON or multipart", body = Problem, content_type = "application/problem+json"),
        (status = 401, description = "Missing or wrong bearer token", body = Problem, content_type = "application/problem+json"),
        (status = 413, description = "Body or sample count over the limit", body = Problem, content_type = "application/problem+json"),
        (status = 415, description = "Unsupported media type", body = Problem, content_type = "application/problem+json"),
        (status = 422, description = "A value the analysis cannot accept", body = Problem, content_type = "application/problem+json"),
        (status = 503, description = "Saturated or timed out; see Retry-After", body = Problem, content_type = "application/problem+json"),
    )
)]
pub async fn create(State(state): State<AppState>, req: Request) -> Result<Response, AppError> {
    let admission = state.compute.admit()?;
    let limit = state.limits.body_limit_bytes;
    let max_samples = state.limits.max_samples;
    let query: UploadQuery = parse_query(req.uri().query())?;
    // Reading the body is I/O and stays here (text is parsed as it streams, 64 KiB at a time);
    // what costs CPU in proportion to the whole upload — parsing a JSON body, resampling — runs
    // with the analysis on the blocking pool, so a large request never stalls the runtime.
    let upload = match media_type(req.headers()) {
        MediaType::Json => {
            if query != UploadQuery::default() {
                return Err(query_not_for_json());
            }
            let (parts, body) = req.into_parts();
            Upload::Json(read_limited(&parts.headers, body, limit).await?)
        }
        MediaType::Text => {
            let settings = query.settings()?;
            let (parts, body) = req.into_parts();
            let mut reader = TextReader::new(max_samples);
            stream_text(&parts.headers, body, limit, &mut reader).await?;
            Upload::Table(reader.finish()?, query.table_options(), Box::new(settings))
        }
        MediaType::Multipart => read_multipart(&state, req, &query).await?,
        MediaType::Missing => return Err(AppError::UnsupportedMediaType("(none)".into())),
        MediaType::Other(t) => return Err(AppError::UnsupportedMediaType(t)),
    };
    let (body, samples) = state
        .compute
        .run(&admission, move || analyse_to_json(upload, max_samples))
        .await??;
    metrics::counter!("ridespec_samples_analysed_total").increment(samples as u64);
    Ok(json_bytes(body))
}

/// An upload read off the wire, not yet a profile.
enum Upload {
    Json(axum::body::Bytes),
    Table(Table, TableOptions, Box<AnalysisSettings>),
}

/// The profile, its report as JSON, and the samples analysed (all tracks).
fn analyse_to_json(upload: Upload, max_samples: usize) -> Result<(Vec<u8>, usize), AppError> {
    let (profile, settings) = match upload {
        Upload::Json(bytes) => {
            let request: AnalysisRequest = parse_json(&bytes)?;
            drop(bytes);
            if request.profile.samples() > max_samples {
                return Err(AppError::TooManySamples { limit: max_samples });
            }
            let (profile, settings) = request.split();
            (profile.into_profile(max_samples)?, settings)
        }
        Upload::Table(table, options, settings) => {
            (table_to_profile(table, &options, max_samples)?, *settings)
        }
    };
    // The limit holds for the profile analysed, resampled or not, not only for the rows read
    // (a resampling is held to it before it allocates, in `Profile::from_stations`).
    if profile.samples() > max_samples {
        return Err(AppError::TooManySamples { limit: max_samples });
    }
    let samples = profile.samples() * profile.tracks().len();
    let report = run_analysis(&profile, &settings)?;
    let json = serde_json::to_vec(&report).map_err(|e| AppError::Internal(e.to_string()))?;
    Ok((json, samples))
}

fn query_not_for_json() -> AppError {
    AppError::Invalid(crate::spectral::InvalidInput::new(
        "query",
        "given with a JSON body",
        "query parameters are for text and multipart uploads; a JSON body carries its own options",
    ))
}

fn parse_query(query: Option<&str>) -> Result<UploadQuery, AppError> {
    serde_urlencoded::from_str(query.unwrap_or("")).map_err(|e| {
        AppError::Invalid(crate::spectral::InvalidInput::new(
            "query",
            query.unwrap_or(""),
            e.to_string(),
        ))
    })
}

async fn read_multipart(
    state: &AppState,
    req: Request,
    query: &UploadQuery,
) -> Result<Upload, AppError> {
    let limit = state.limits.body_limit_bytes;
    super::body::check_declared_length(req.headers(), limit)?;
    let multipart_error = |e: axum::extract::multipart::MultipartError| {
        if e.status() == axum::http::StatusCode::PAYLOAD_TOO_LARGE {
            AppError::BodyTooLarge { limit }
        } else {
            AppError::BadRequest(e.body_text())
        }
    };
    let mut multipart = Multipart::from_request(req, state)
        .await
        .map_err(|e| AppError::BadRequest(e.body_text()))?;
    let mut table = None;
    let mut options: Option<AnalysisSettings> = None;
    while let Some(mut field) = multipart.next_field().await.map_err(multipart_error)? {
        match field.name().unwrap_or("") {
            "profile" => {
                let mut reader = TextReader::new(state.limits.max_samples);
                while let Some(chunk) = field.chunk().await.map_err(multipart_error)? {
                    reader.feed(&chunk)?;
                }
                table = Some(reader.finish()?);
            }
            "options" => {
                let bytes = field.bytes().await.map_err(multipart_error)?;
                // `null`, as for any optional JSON field, is no options.
                options = parse_json::<Option<AnalysisSettings>>(&bytes)?;
            }
            other => {
                return Err(AppError::Invalid(crate::spectral::InvalidInput::new(
                    "multipart",
                    other,
                    "is not a part of this upload (parts: profile, options)",
                )))
            }
        }
    }
    let Some(table) = table else {
        return Err(AppError::Invalid(crate::spectral::InvalidInput::new(
            "multipart",
            "no profile part",
            "a multipart upload needs a `profile` file part",
        )));
    };
    let settings = match options {
        Some(_) if query.has_settings() => {
            return Err(AppError::Invalid(crate::spectral::InvalidInput::new(
                "query",
                "given with an options part",
                "give the analysis settings in the options part or in the query, not both",
            )))
        }
        Some(o) => o,
        None => query.settings()?,
    };
    Ok(Upload::Table(
        table,
        query.table_options(),
        Box::new(settings),
    ))
}
