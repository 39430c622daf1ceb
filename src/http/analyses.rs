//! `POST /v1/analyses`: the full analysis of one profile, as JSON, an upload (delimited text, ERD
//! or OpenCRG, detected from the content) or multipart.
//! The handler only reads the body off the wire; [`AnalysisInputs`] turns it into the core's
//! inputs, as it does for the CLI.

use super::body::{media_type, parse_json, read_limited, stream_upload, MediaType};
use super::compress::{negotiate, Coding, Encoded};
use super::compute::Spare;
use super::docs::UploadProblems;
use super::error::AppError;
use super::{json_bytes, AppState};
use crate::formats::upload::UploadReader;
use crate::geo::GeoJsonCollection;
use crate::output::{Accept, Output, OutputQuery};
use crate::request::{
    split_query, AnalysisInputs, AnalysisRequest, AnalysisSettings, QueryOptions, UploadQuery,
};
use crate::spectral::{InvalidInput, Report};
use crate::summary;
use crate::tables;
use axum::extract::{FromRequest, Multipart, Request, State};
use axum::http::{header, HeaderMap, HeaderValue};
use axum::response::{IntoResponse, Response};
use utoipa::openapi::{schema::Schema, Ref, RefOr};
use utoipa::ToSchema;

/// A multipart upload: the profile as a file, its options as JSON.
#[derive(ToSchema)]
#[allow(dead_code)]
pub struct MultipartUpload {
    /// The profile file, as for `text/csv` or `application/octet-stream`: delimited text, ERD or
    /// OpenCRG, detected from the content.
    #[schema(value_type = String, format = Binary)]
    profile: Vec<u8>,
    /// The analysis settings (JSON); or give them in the query string. How to read the profile
    /// part (`decimal`, `delimiter`, `missing`, `station`, `tracks`, `spacing_m`, `units`,
    /// `start_m`) is given in the query string only: this part may come after the profile.
    options: Option<AnalysisSettings>,
}

/// A profile file of any format (delimited text, ERD or OpenCRG text or binary), detected from
/// its first bytes.
#[derive(ToSchema)]
#[schema(value_type = String, format = Binary)]
#[allow(dead_code)]
pub struct ProfileFile(Vec<u8>);

/// The JSON answer of `POST /v1/analyses`, for the OpenAPI document: the whole report, its
/// summary (`include=summary`) or some of its top-level sections (`include=psd,iri`).
pub struct AnalysisJson;

impl utoipa::PartialSchema for AnalysisJson {
    fn schema() -> RefOr<Schema> {
        use utoipa::openapi::schema::{AdditionalProperties, AnyOfBuilder, ObjectBuilder, Type};
        // Each section's schema is the Report property's own, copied rather than referenced by a
        // pointer into Report (`#/components/schemas/Report/properties/iri`): a valid JSON
        // pointer, but client generators (openapi-python-client) resolve only references to
        // whole components.
        let report = match Report::schema() {
            RefOr::T(Schema::Object(report)) => report.properties,
            _ => unreachable!("Report's schema is an object"),
        };
        let sections = summary::SECTIONS.iter().fold(
            ObjectBuilder::new()
                .schema_type(Type::Object)
                .description(Some(
                    "include=<sections>: the report's sections named, each as in Report",
                ))
                .min_properties(Some(1))
                .additional_properties(Some(AdditionalProperties::FreeForm(false))),
            |o, name| {
                let section = report.get(*name).cloned();
                o.property(
                    *name,
                    section.expect("every section is a property of Report"),
                )
            },
        );
        AnyOfBuilder::new()
            .item(Ref::from_schema_name("Report"))
            .item(Ref::from_schema_name("Summary"))
            .item(sections)
            .description(Some(
                "The report (the default), its summary (include=summary) or some of its sections",
            ))
            .into()
    }
}

impl utoipa::ToSchema for AnalysisJson {
    fn schemas(schemas: &mut Vec<(String, RefOr<Schema>)>) {
        use utoipa::PartialSchema;
        schemas.push(("Report".into(), Report::schema()));
        <Report as utoipa::ToSchema>::schemas(schemas);
        schemas.push(("Summary".into(), summary::Summary::schema()));
        <summary::Summary as utoipa::ToSchema>::schemas(schemas);
    }
}

/// Analyse a profile: PSD, ISO 8608 class, IRI, modes and ride response.
///
/// The body is `application/json` (an `AnalysisRequest`), an upload (`text/csv`, `text/plain` or
/// `application/octet-stream`; options in the query string) or `multipart/form-data` (a `profile`
/// file part and an optional `options` JSON part of analysis settings; how to read the profile
/// part is given in the query string only, as the options part may come after it). An upload's
/// format is detected from its first bytes, whatever its content type: an UMTRI ERD file
/// (`ERDFILEV2.00`; channels as tracks), an OpenCRG file (`$CT` or `$ROAD_CRG`; text or binary,
/// long sections picked by `crg_v_m`), else delimited text (one column of elevations, station and
/// elevation, or station then one column per track; quoted fields as RFC 4180 writes them;
/// decimal commas with `;` or tab delimiters; the columns chosen with `station` and `tracks`). An
/// option may be given in the body or in the query, not both. The report of a text upload names
/// the columns it used in `profile.columns`. Any form may be sent with `Content-Encoding: gzip`;
/// the body limit holds for the inflated bytes too.
///
/// The answer is the report as JSON; `include=summary` (under 4 KB) or `include=<sections>`
/// shapes it, and `table=<name>` with `Accept: text/csv` answers one of its tables as CSV
/// instead, for any body form (these two are query parameters only). An answer of 1 KiB or more
/// is compressed as `Accept-Encoding` asks (zstd, br or gzip, by its q-values; zstd first where
/// they are equal).
#[utoipa::path(
    post,
    path = "/v1/analyses",
    tag = "analyses",
    params(OutputQuery, UploadQuery),
    request_body(
        description = "The profile and the analysis settings; any form may be gzip (`Content-Encoding: gzip`)",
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
            (ProfileFile = "application/octet-stream"),
            (MultipartUpload = "multipart/form-data"),
        )
    ),
    responses(
        (status = 200, description = "The analysis: the report as JSON (`include=` shapes it: \
            `summary`, or a list of sections), or with `table=` and `Accept: text/csv` one of its \
            tables as CSV (a header row with the unit in each column name), or with \
            `format=geojson` or `Accept: application/geo+json` (a text upload with `lat` and `lon` \
            columns) an RFC 7946 FeatureCollection: a LineString per IRI segment (properties \
            `kind`: `iri_segment`, `source`, `start_m`, `end_m`, `m_per_km`, `in_per_mi`, \
            `condition`) and per localized-roughness area (`kind`: `localized_roughness`, \
            `start_m`, `end_m`, `length_m`, `max_m_per_km`, `max_in_per_mi`, \
            `threshold_m_per_km`, `base_length_m`), positions `[longitude, latitude]` in WGS 84 \
            degrees",
            content(
                (AnalysisJson = "application/json"),
                (GeoJsonCollection = "application/geo+json"),
                (String = "text/csv", example = json!("spatial_frequency_cpm,gd_m3\n0.0,1.2e-9\n0.0078125,0.00034\n")),
            )
        ),
        UploadProblems,
    )
)]
pub async fn create(State(state): State<AppState>, req: Request) -> Result<Response, AppError> {
    let admission = state.compute.admit()?;
    let max_samples = state.settings.max_samples;
    let (output, query) = parse_query(req.uri().query(), req.headers())?;
    let coding = negotiate(req.headers());
    let mut query = query.options()?;
    query.implied = output.needs();
    let upload = read_upload(&state, req, &query).await?;
    let answer = state
        .compute
        .run(&admission, move |spare| {
            analyse(upload, &query, &output, max_samples, coding, spare)
        })
        .await??;
    metrics::counter!("ridespec_samples_analysed_total").increment(answer.samples as u64);
    Ok(answer.into_response())
}

/// The body of an analysis request (any of its forms) read off the wire.
///
/// Reading the body is I/O and stays on the runtime (text and ERD are parsed as they stream, 64 KiB
/// at a time; an OpenCRG file is buffered); what costs CPU in proportion to the whole upload —
/// parsing a JSON body or an OpenCRG file, resampling — is left to [`Upload::into_inputs`], which
/// callers run with the analysis on the blocking pool, so a large request never stalls the runtime.
pub(crate) async fn read_upload(
    state: &AppState,
    req: Request,
    query: &QueryOptions,
) -> Result<Upload, AppError> {
    let limit = state.settings.body_limit_bytes;
    let max_samples = state.settings.max_samples;
    Ok(match media_type(req.headers()) {
        MediaType::Json => {
            let (parts, body) = req.into_parts();
            Upload::Json(read_limited(&parts.headers, body, limit).await?)
        }
        MediaType::Text | MediaType::OctetStream => {
            let (parts, body) = req.into_parts();
            let mut reader = UploadReader::with_options(max_samples, query.upload_options())?;
            stream_upload(&parts.headers, body, limit, &mut reader).await?;
            Upload::File(Box::new(reader), Box::new(None))
        }
        MediaType::Multipart => read_multipart(state, req, query).await?,
        MediaType::Missing => return Err(AppError::UnsupportedMediaType("(none)".into())),
        MediaType::Other(t) => return Err(AppError::UnsupportedMediaType(t)),
    })
}

/// An upload read off the wire, not yet a profile.
pub(crate) enum Upload {
    Json(axum::body::Bytes),
    /// A profile file fed to its reader, not finished, and the settings of a multipart `options`
    /// part.
    File(Box<UploadReader>, Box<Option<AnalysisSettings>>),
}

impl Upload {
    /// The core's inputs, through the one request path ([`AnalysisInputs`]).
    pub(crate) fn into_inputs(
        self,
        query: &QueryOptions,
        max_samples: usize,
    ) -> Result<AnalysisInputs, AppError> {
        Ok(match self {
            Upload::Json(bytes) => AnalysisInputs::from_json(&bytes, query, max_samples)?,
            Upload::File(reader, options) => {
                AnalysisInputs::from_upload(*reader, *options, query, max_samples)?
            }
        })
    }
}

/// The answer of an analysis: its body, as `output` asked, and the samples analysed (all tracks).
struct Answer {
    body: Encoded,
    /// `None` for JSON.
    kind: Option<Kind>,
    samples: usize,
}

/// An answer other than the JSON report.
enum Kind {
    Table(tables::TableKind),
    GeoJson,
}

impl IntoResponse for Answer {
    fn into_response(self) -> Response {
        let mut res = match self.kind {
            None => json_bytes(self.body),
            Some(Kind::GeoJson) => self.body.into_response([(
                header::CONTENT_TYPE,
                HeaderValue::from_static("application/geo+json"),
            )]),
            Some(Kind::Table(kind)) => {
                let file = format!("attachment; filename=\"{}.csv\"", kind.name());
                self.body.into_response([
                    (
                        header::CONTENT_TYPE,
                        HeaderValue::from_static("text/csv; charset=utf-8"),
                    ),
                    (
                        header::CONTENT_DISPOSITION,
                        HeaderValue::from_str(&file).expect("a table name is ASCII"),
                    ),
                ])
            }
        };
        // The same URL answers JSON, CSV or GeoJSON by the Accept header: caches must know
        // (beside the `Vary: accept-encoding` of the coding).
        res.headers_mut()
            .append(header::VARY, HeaderValue::from_static("accept"));
        res
    }
}

/// One report, answered as `output` asks: the JSON (whole, summary or sections) or one CSV
/// table, in `coding`, on a second thread where a worker is `spare`. A table or section of a
/// field the request did not ask for is refused before the analysis.
fn analyse(
    upload: Upload,
    query: &QueryOptions,
    output: &Output,
    max_samples: usize,
    coding: Coding,
    spare: Spare,
) -> Result<Answer, AppError> {
    let mut inputs = upload.into_inputs(query, max_samples)?;
    inputs.options.two_threads = spare.0;
    output.check(&inputs.options)?;
    output.check_route(inputs.route.as_ref())?;
    let report = inputs.analyze()?;
    let internal = |e: serde_json::Error| AppError::Internal(e.to_string());
    let (body, kind) = match output {
        Output::Json(include) => {
            let json = summary::to_json_kept(&report, include).map_err(internal)?;
            (Encoded::with_kept(coding, json)?, None)
        }
        Output::Table(kind) => (
            Encoded::new(coding, tables::table(*kind, &report)?.into_bytes())?,
            Some(Kind::Table(*kind)),
        ),
        Output::GeoJson { step_m } => {
            let route = inputs.route.as_ref().expect("checked by check_route");
            let body = crate::geo::to_bytes(&report, route, *step_m, "upload")
                .map_err(|e| AppError::Internal(e.to_string()))?;
            (Encoded::new(coding, body)?, Some(Kind::GeoJson))
        }
    };
    Ok(Answer {
        body,
        kind,
        samples: inputs.samples(),
    })
}

/// The query string: the output options (`table`, `include`) with the Accept header, and the
/// rest as an upload query (analysis settings and how to read an upload).
pub(crate) fn parse_query(
    query: Option<&str>,
    headers: &HeaderMap,
) -> Result<(Output, UploadQuery), AppError> {
    let (output, rest): (OutputQuery, _) =
        split_query(query, &["table", "include", "format", "geo_step_m"])?;
    let accept = headers
        .get(header::ACCEPT)
        .map(|v| v.to_str().unwrap_or("*/*"));
    Ok((Output::resolve(&output, &Accept::parse(accept))?, rest))
}

/// The parts of a multipart upload. The profile part is read as it streams, with the read options
/// (`decimal`, `delimiter`, `missing`, `station`, `tracks`) of the query string only: the options
/// part may come after it.
async fn read_multipart(
    state: &AppState,
    req: Request,
    query: &QueryOptions,
) -> Result<Upload, AppError> {
    let limit = state.settings.body_limit_bytes;
    super::body::check_declared_length(req.headers(), limit)?;
    let multipart_error = |e: axum::extract::multipart::MultipartError| {
        if e.status() == axum::http::StatusCode::PAYLOAD_TOO_LARGE {
            return AppError::BodyTooLarge { limit };
        }
        // Under the multipart reader: the limit (past a layer of wrapping axum does not look
        // through), a corrupt gzip stream, or else the framing.
        super::body::body_cause(&e, limit).unwrap_or_else(|| AppError::BadRequest(e.body_text()))
    };
    let mut multipart = Multipart::from_request(req, state)
        .await
        .map_err(|e| AppError::BadRequest(e.body_text()))?;
    let mut file = None;
    let mut options: Option<AnalysisSettings> = None;
    while let Some(mut field) = multipart.next_field().await.map_err(multipart_error)? {
        match field.name().unwrap_or("") {
            "profile" => {
                let mut reader =
                    UploadReader::with_options(state.settings.max_samples, query.upload_options())?;
                while let Some(chunk) = field.chunk().await.map_err(multipart_error)? {
                    reader.feed(&chunk)?;
                }
                file = Some(reader);
            }
            "options" => {
                let bytes = field.bytes().await.map_err(multipart_error)?;
                // `null`, as for any optional JSON field, is no options.
                options = parse_json::<Option<AnalysisSettings>>(&bytes)?;
            }
            other => {
                return Err(InvalidInput::new(
                    "multipart",
                    other,
                    "is not a part of this upload (parts: profile, options)",
                )
                .into())
            }
        }
    }
    let Some(reader) = file else {
        return Err(InvalidInput::new(
            "multipart",
            "no profile part",
            "a multipart upload needs a `profile` file part",
        )
        .into());
    };
    Ok(Upload::File(Box::new(reader), Box::new(options)))
}
