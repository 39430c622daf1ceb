//! `POST /v1/charts/{kind}`: a chart of the analysis of one profile, as SVG.
//!
//! The body is read as for `/v1/analyses` (JSON, or delimited text with the options in the
//! query string); the chart is drawn from the same report, on the blocking pool with it, and
//! compressed there in the coding `Accept-Encoding` asks ([`super::compress`]).

use super::analyses::{read_upload, MultipartUpload, Upload};
use super::compress::{negotiate, Encoded};
use super::compute::Spare;
use super::docs::UploadProblems;
use super::error::AppError;
use super::AppState;
use crate::charts::{self, ChartError, ChartKind};
use crate::output::Needs;
use crate::request::{split_query, AnalysisRequest, QueryOptions, UploadQuery};
use crate::spectral::InvalidInput;
use axum::extract::{Path, Request, State};
use axum::http::{header, HeaderValue};
use axum::response::Response;

/// Longest input name a chart title carries (characters).
pub const MAX_NAME_CHARS: usize = 80;

/// A chart of the analysis: `psd`, `iri`, `continuous_iri`, `inertance`, `acceleration`,
/// `speed_sweep` or `time_domain`.
///
/// Takes the bodies of `/v1/analyses` (JSON, `text/csv` / `text/plain` with the options in the
/// query string, or multipart), and `name`, the input's name for the title; an unknown chart, or
/// one with nothing to draw, is a 422 naming `kind`. `continuous_iri` draws the report's
/// `iri.continuous` with the localized-roughness threshold and areas, `speed_sweep` its
/// `speed_sweep`; a request that does not ask for them gets them with their defaults (the
/// series every 1 m, as `iri_continuous_m=1`, over the roughness base length; the speeds 20 to
/// 120 km/h by 5, as `speeds=20:120:5`). `time_domain` draws the first listed speed's
/// `time_domain`: the seat's Wk-weighted acceleration along the road with its largest peaks
/// ringed, and each wheel's total tyre force with the intervals where it leaves the road
/// shaded; a request without `time_step_m` gets the series every 1 m (as `time_domain=true&
/// time_step_m=1`). A `speed_sweep` chart beside listed speeds (`speeds_kmh`) is a 422 naming
/// `kind` and the option to set.
#[utoipa::path(
    post,
    path = "/v1/charts/{kind}",
    tag = "analyses",
    params(
        ("kind" = String, Path, description = "psd, iri, continuous_iri, inertance, acceleration, speed_sweep or time_domain"),
        ("name" = Option<String>, Query, description = "The input's name, for the chart's title (text uploads)"),
        UploadQuery
    ),
    request_body(
        description = "The profile and the analysis settings, as for /v1/analyses; any form may be gzip (`Content-Encoding: gzip`)",
        content(
            (AnalysisRequest = "application/json"),
            (String = "text/csv"),
            (String = "text/plain"),
            (MultipartUpload = "multipart/form-data"),
        )
    ),
    responses(
        (status = 200, description = "The chart", body = String, content_type = "image/svg+xml"),
        UploadProblems,
    )
)]
pub async fn chart(
    State(state): State<AppState>,
    Path(kind): Path<String>,
    req: Request,
) -> Result<Response, AppError> {
    let kind = ChartKind::parse(&kind)?;
    let admission = state.compute.admit()?;
    let max_samples = state.settings.max_samples;
    let coding = negotiate(req.headers());
    let (name, query) = split_name(req.uri().query())?;
    let mut query = query.options()?;
    query.implied = kind.needs();
    let upload = read_upload(&state, req, &query).await?;
    let svg = state
        .compute
        .run(&admission, move |spare| {
            Encoded::new(
                coding,
                draw(kind, upload, &query, max_samples, &name, spare)?.into_bytes(),
            )
        })
        .await??;
    Ok(svg.into_response([(
        header::CONTENT_TYPE,
        HeaderValue::from_static("image/svg+xml"),
    )]))
}

/// The report, through the one request path, and its chart.
fn draw(
    kind: ChartKind,
    upload: Upload,
    query: &QueryOptions,
    max_samples: usize,
    name: &str,
    spare: Spare,
) -> Result<String, AppError> {
    let mut inputs = upload.into_inputs(query, max_samples)?;
    inputs.options.two_threads = spare.0;
    Needs::require(kind.needs(), &inputs.options, "kind", kind.name())?;
    let report = inputs.analyze()?;
    match charts::chart(kind, &report, name) {
        Ok(r) => Ok(r.svg),
        Err(ChartError::NoData(why)) => {
            Err(InvalidInput::new("kind", kind.name(), format!("nothing to draw: {why}")).into())
        }
        Err(ChartError::Invalid(e)) => Err(e.into()),
        Err(ChartError::Draw(e)) => Err(AppError::Internal(e)),
    }
}

/// The `name` parameter (default "uploaded profile", cut to [`MAX_NAME_CHARS`]) and the rest of
/// the query as an upload query.
fn split_name(query: Option<&str>) -> Result<(String, UploadQuery), AppError> {
    #[derive(serde::Deserialize)]
    struct Name {
        name: Option<String>,
    }
    let (name, rest): (Name, _) = split_query(query, &["name"])?;
    let name = name.name.map(|n| n.chars().take(MAX_NAME_CHARS).collect());
    Ok((name.unwrap_or_else(|| "uploaded profile".into()), rest))
}
