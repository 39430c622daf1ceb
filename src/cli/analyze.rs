//! `ridespec analyze`: the same report as `POST /v1/analyses`, through the same request path
//! ([`AnalysisInputs`]): any other file (delimited text, ERD or OpenCRG, detected from the
//! content) reads as an upload with the flags as its query string, a JSON file as a JSON body with
//! the flags beside it (an option in both is refused, as over HTTP).
//!
//! One file (or `-`) and no batch flag prints its report as one JSON document, as it always has;
//! several inputs, a directory, `--ndjson`, `--jobs` or `--summary` run the batch
//! ([`super::batch`]): one NDJSON line per input, each analysed by [`Analysis::report`] as the one
//! file is.

use crate::formats::upload::UploadReader;
use crate::http::DEFAULT_MAX_SAMPLES;
use crate::output::{Accept, Output};
use crate::request::{
    parse_json, AnalysisInputs, QueryOptions, RequestError, UploadQuery, VehicleSpec,
};
use crate::spectral::iri::IriUnits;
use crate::spectral::report::Report;
use crate::spectral::{DistanceUnits, InvalidInput, Units};
use clap::Args;
use std::io::{Read, Write};
use std::path::{Path, PathBuf};

/// Why `analyze` failed, as one line for stderr: the request path's refusal as over HTTP, with
/// the flag that sets a limit where a limit was met.
#[derive(Debug, thiserror::Error)]
pub enum CliError {
    #[error("{}", request_message(.0))]
    Request(RequestError),
    #[error("{0}")]
    Io(#[from] std::io::Error),
    /// Arguments that do not go together (`--pretty` with NDJSON, `-` twice).
    #[error("{0}")]
    Usage(String),
    /// A batch in which some inputs failed: each has its error line in the output, and the batch
    /// went on past it.
    #[error("{failed} of {total} inputs failed (each has an error line in the output, on stderr with --format geojson)")]
    Batch { failed: usize, total: usize },
}

fn request_message(e: &RequestError) -> String {
    match e {
        RequestError::TooManySamples { .. } | RequestError::TooManyResampled(_) => {
            format!("{e} (--max-samples)")
        }
        e => e.to_string(),
    }
}

impl<E: Into<RequestError>> From<E> for CliError {
    fn from(e: E) -> Self {
        CliError::Request(e.into())
    }
}

impl CliError {
    fn from_io(e: std::io::Error) -> Self {
        CliError::Io(e)
    }
}

#[derive(Debug, Clone, Args)]
pub struct AnalyzeArgs {
    /// The profiles: files of delimited text, ERD or OpenCRG (detected from the content) or JSON
    /// analysis requests; directories (their regular files, recursively, in byte order of their
    /// paths, hidden ones skipped); `-` reads stdin. One file prints its report; more, or a
    /// directory, print NDJSON (one line per input, in this order, with its `source`).
    #[arg(required = true, value_name = "FILE|DIR|-")]
    pub files: Vec<PathBuf>,
    /// Print NDJSON, one line per input with its `source`, even for one file (implied by several
    /// inputs, a directory, --jobs and --summary).
    #[arg(long)]
    pub ndjson: bool,
    /// Inputs analysed at once (default: the available cores); implies --ndjson. Memory is about
    /// this many times the largest input's.
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..))]
    pub jobs: Option<u32>,
    /// Each NDJSON line carries the compact summary (profile, ISO 8608 class, IRI figures, modes,
    /// RMS per speed, warnings: no spectra, no segments) instead of the whole report; implies
    /// --ndjson.
    #[arg(long)]
    pub summary: bool,
    /// Sample spacing (in --distance-units): required for one column of text; with stations, the
    /// spacing to resample at.
    #[arg(long)]
    pub spacing_m: Option<f64>,
    /// Units of the elevations (text, and ERD without UNITSNAM): m, mm or in.
    #[arg(long)]
    pub units: Option<String>,
    /// Units of the stations, spacing and start (text, and ERD without XUNITS): m or ft.
    #[arg(long)]
    pub distance_units: Option<String>,
    /// OpenCRG: lateral positions (m) of the long sections to read as tracks, comma-separated,
    /// e.g. -0.75,0.75 (default: the section nearest v = 0).
    #[arg(long, allow_hyphen_values = true)]
    pub crg_v_m: Option<String>,
    /// Station column, by header name or 1-based index (default: the first).
    #[arg(long)]
    pub station: Option<String>,
    /// Track columns, comma-separated header names or 1-based indices (default: all but the
    /// station's).
    #[arg(long)]
    pub tracks: Option<String>,
    /// The left wheel path's column (a vehicle on axles), with --right; instead of --tracks.
    #[arg(long)]
    pub left: Option<String>,
    /// The right wheel path's column, with --left.
    #[arg(long)]
    pub right: Option<String>,
    /// Decimal separator: auto, point or comma.
    #[arg(long)]
    pub decimal: Option<String>,
    /// Field delimiter: comma, semicolon, tab or whitespace (detected when absent).
    #[arg(long)]
    pub delimiter: Option<String>,
    /// A blank or NaN cell: error (default) or interpolate (gaps of at most 1 m).
    #[arg(long)]
    pub missing: Option<String>,
    /// Speeds (km/h), comma-separated.
    #[arg(long)]
    pub speeds_kmh: Option<String>,
    /// A range of speeds `from:to:step` (km/h), e.g. 20:120:5, for the speed_sweep table (at most
    /// 500 speeds; not with --speeds-kmh).
    #[arg(long)]
    pub speeds: Option<String>,
    /// Seat point of the comfort figures ahead of the CG (m; negative is behind).
    #[arg(long, allow_hyphen_values = true)]
    pub seat_x_m: Option<f64>,
    /// Drive the vehicle along the profile at every listed speed: responses[].time_domain
    /// (ISO 2631-1 time-domain figures, peaks, tyre force and contact loss).
    #[arg(long)]
    pub time_domain: bool,
    /// With the time domain, a series one point every this many metres of travel (turns the
    /// time domain on).
    #[arg(long)]
    pub time_step_m: Option<f64>,
    /// Seat point of the comfort figures left of the CG (m; negative is right).
    #[arg(long, allow_hyphen_values = true)]
    pub seat_y_m: Option<f64>,
    /// A vehicle preset name or a JSON file of vehicle parameters.
    #[arg(long)]
    pub vehicle: Option<String>,
    /// Segment length of segment IRIs (m).
    #[arg(long)]
    pub iri_segment_m: Option<f64>,
    /// Ask for the continuous-IRI series, one value every this many metres (base length
    /// `--roughness-base-m`).
    #[arg(long)]
    pub iri_continuous_m: Option<f64>,
    /// Base length of localized roughness and of the continuous IRI (m), default 7.62.
    #[arg(long)]
    pub roughness_base_m: Option<f64>,
    /// Localized-roughness threshold (m/km), default 2.5.
    #[arg(long)]
    pub roughness_threshold_m_per_km: Option<f64>,
    /// IRI units: m_per_km (default) or in_per_mi (adds in/mi beside every m/km).
    #[arg(long)]
    pub iri_units: Option<String>,
    /// Welch segment length (m).
    #[arg(long)]
    pub psd_segment_m: Option<f64>,
    /// Most samples per track (as RIDESPEC_MAX_SAMPLES for the service).
    #[arg(long, default_value_t = DEFAULT_MAX_SAMPLES)]
    pub max_samples: usize,
    /// Pretty-print the JSON of one report (not with NDJSON).
    #[arg(long)]
    pub pretty: bool,
    /// Latitude column (WGS 84 degrees), by header name or 1-based index (default: a header's
    /// lat or latitude, any case).
    #[arg(long)]
    pub lat: Option<String>,
    /// Longitude column (WGS 84 degrees), by header name or 1-based index (default: a header's
    /// lon, lng or longitude, any case).
    #[arg(long)]
    pub lon: Option<String>,
    /// Output: json (default: the report, or NDJSON for a batch) or geojson (one RFC 7946
    /// FeatureCollection of the segments and rough areas of every input, streamed as each input
    /// finishes; inputs need lat and lon columns, and one that fails is reported on stderr).
    #[arg(long, value_enum, default_value_t = CliFormat::Json)]
    pub format: CliFormat,
    /// With --format geojson: positions inside a segment or area at most one every this many
    /// metres (default 10).
    #[arg(long)]
    pub geo_step_m: Option<f64>,
    /// Condition thresholds of the segment IRIs, comma-separated, in --condition-unit (with
    /// --condition-names; default 23 CFR 490.313(b)(1): 95 and 170 in/mi).
    #[arg(long)]
    pub condition_thresholds: Option<String>,
    /// The unit of --condition-thresholds: m_per_km or in_per_mi.
    #[arg(long)]
    pub condition_unit: Option<String>,
    /// Condition names, comma-separated, lowest IRI first (one more than the thresholds).
    #[arg(long)]
    pub condition_names: Option<String>,
}

/// `--format`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum CliFormat {
    Json,
    Geojson,
}

impl Default for AnalyzeArgs {
    /// Every flag at its default, reading standard input: what `ridespec analyze -` parses to.
    fn default() -> Self {
        use clap::Parser;
        match super::Cli::parse_from(["ridespec", "analyze", "-"]).command {
            Some(super::Command::Analyze(args)) => args,
            _ => unreachable!("`ridespec analyze -` parses as analyze"),
        }
    }
}

const CHUNK: usize = 1 << 20;

/// Analyse `args.files` and write to `out` the report's JSON (one file or `-`, no batch flag), or
/// one NDJSON line per input (see [`super::batch`]).
///
/// # Errors
/// One input: it cannot be read; any refusal of the request path, with the same field and text as
/// over HTTP (a resampling over `--max-samples` names `spacing_m`). A batch: flags refused before
/// any input is read; writing the output; [`CliError::Batch`] when an input failed (its error line
/// written, the batch gone on).
pub fn analyze(args: &AnalyzeArgs, out: &mut impl Write) -> Result<(), CliError> {
    if args.is_batch() {
        return super::batch::run(args, out);
    }
    let (mut input, len) = open(&args.files[0])?;
    let analysis = Analysis::new(args, true)?;
    if let Some(step_m) = analysis.geo_step_m {
        if args.pretty {
            return Err(CliError::Usage("--pretty is for the JSON report".into()));
        }
        let source = args.files[0].to_string_lossy();
        let features = analysis.features(&mut input, len, step_m, &source)?;
        let mut collection = crate::geo::Collection::new(&mut *out);
        collection.write(&features)?;
        collection.finish()?;
        out.write_all(b"\n")?;
        return Ok(());
    }
    let report = analysis.report(&mut input, len)?;
    let json = if args.pretty {
        serde_json::to_vec_pretty(&report)
    } else {
        serde_json::to_vec(&report)
    }
    .map_err(|e| CliError::Io(e.into()))?;
    out.write_all(&json)?;
    out.write_all(b"\n")?;
    Ok(())
}

impl AnalyzeArgs {
    /// Whether the output is NDJSON (or, with `--format geojson`, one streamed FeatureCollection):
    /// several inputs, a directory, or a batch flag. `--jobs` is one, so that a survey shard of a
    /// single file (`--jobs N FILE`) still writes its line with its `source`.
    pub fn is_batch(&self) -> bool {
        self.ndjson
            || self.summary
            || self.jobs.is_some()
            || self.files.len() != 1
            || (self.files[0].as_os_str() != "-" && self.files[0].is_dir())
    }
}

/// A file, or standard input for `-`, and its length when it is a regular file (the reader's
/// [`UploadReader::size_hint`]).
pub(crate) fn open(path: &Path) -> Result<(Box<dyn Read + '_>, Option<u64>), CliError> {
    Ok(if path.as_os_str() == "-" {
        (Box::new(std::io::stdin().lock()), None)
    } else {
        let file = std::fs::File::open(path).map_err(CliError::from_io)?;
        let len = file
            .metadata()
            .ok()
            .filter(|m| m.is_file())
            .map(|m| m.len());
        (Box::new(file), len)
    })
}

/// The flags, checked once, as the query string (and vehicle) every input is analysed with.
#[derive(Debug)]
pub(crate) struct Analysis {
    query: QueryOptions,
    max_samples: usize,
    /// Each report on two threads (one input), or on its caller's alone (a batch worker, so
    /// that `--jobs N` keeps N cores busy, not N plus the PSD threads).
    two_threads: bool,
    /// `Some(step)` for `--format geojson`.
    pub(crate) geo_step_m: Option<f64>,
}

impl Analysis {
    /// # Errors
    /// A flag the request path refuses; a `--vehicle` file that cannot be read.
    pub(crate) fn new(args: &AnalyzeArgs, two_threads: bool) -> Result<Self, CliError> {
        let mut query = query_of(args)?.options()?;
        if let Some(v) = &args.vehicle {
            query.settings.vehicle = Some(vehicle_arg(v)?);
        }
        // The same output rule as over HTTP: geo_step_m only with GeoJSON, checked once.
        let output = crate::output::OutputQuery {
            format: (args.format == CliFormat::Geojson)
                .then_some(crate::output::OutputFormat::Geojson),
            geo_step_m: args.geo_step_m,
            ..Default::default()
        };
        let geo_step_m = match Output::resolve(&output, &Accept::parse(None))? {
            Output::GeoJson { step_m } => Some(step_m),
            _ => None,
        };
        Ok(Self {
            query,
            max_samples: args.max_samples,
            two_threads,
            geo_step_m,
        })
    }

    /// The GeoJSON features of one input (see [`Analysis::report`]), named by `source`.
    ///
    /// # Errors
    /// As [`Analysis::report`]; an input without coordinates, naming `lat`.
    pub(crate) fn features(
        &self,
        input: &mut dyn Read,
        len: Option<u64>,
        step_m: f64,
        source: &str,
    ) -> Result<Vec<geojson::Feature>, CliError> {
        let inputs = self.inputs(input, len)?;
        let output = Output::GeoJson { step_m };
        output.check_route(inputs.route.as_ref())?;
        let report = inputs.analyze()?;
        let route = inputs.route.as_ref().expect("checked above");
        Ok(crate::geo::features(&report, route, step_m, source))
    }

    /// The report of one input (`len` bytes long, when known), through the one request path: a
    /// JSON request when its first non-blank byte is `{`, else an upload streamed into the reader
    /// a chunk at a time.
    ///
    /// # Errors
    /// The input cannot be read; any refusal of the request path.
    pub(crate) fn report(
        &self,
        input: &mut dyn Read,
        len: Option<u64>,
    ) -> Result<Report, CliError> {
        Ok(self.inputs(input, len)?.analyze()?)
    }

    /// One input read through the one request path, not yet analysed.
    fn inputs(&self, input: &mut dyn Read, len: Option<u64>) -> Result<AnalysisInputs, CliError> {
        let (query, max_samples) = (&self.query, self.max_samples);
        let mut chunk = vec![0u8; CHUNK];
        let first = read_some(input, &mut chunk).map_err(CliError::from_io)?;
        let starts_json = chunk[..first].iter().find(|b| !b.is_ascii_whitespace()) == Some(&b'{');
        let mut inputs = if starts_json {
            let mut bytes = chunk[..first].to_vec();
            input.read_to_end(&mut bytes).map_err(CliError::from_io)?;
            AnalysisInputs::from_json(&bytes, query, max_samples)?
        } else {
            let mut reader = UploadReader::with_options(max_samples, query.upload_options())
                .map_err(RequestError::from)?;
            if let Some(len) = len.and_then(|l| usize::try_from(l).ok()) {
                reader.size_hint(len);
            }
            reader.feed(&chunk[..first])?;
            loop {
                let n = read_some(input, &mut chunk).map_err(CliError::from_io)?;
                if n == 0 {
                    break;
                }
                reader.feed(&chunk[..n])?;
            }
            AnalysisInputs::from_upload(reader, None, query, max_samples)?
        };
        inputs.options.two_threads = self.two_threads;
        Ok(inputs)
    }
}

fn read_some(input: &mut (impl Read + ?Sized), buf: &mut [u8]) -> std::io::Result<usize> {
    loop {
        match input.read(buf) {
            Err(e) if e.kind() == std::io::ErrorKind::Interrupted => continue,
            r => return r,
        }
    }
}

/// The flags as the query string of a text upload (less the vehicle, which may be a file).
fn query_of(args: &AnalyzeArgs) -> Result<UploadQuery, InvalidInput> {
    Ok(UploadQuery {
        spacing_m: args.spacing_m,
        units: args
            .units
            .as_deref()
            .map(|u| Units::parse("units", u))
            .transpose()?,
        distance_units: args
            .distance_units
            .as_deref()
            .map(|u| DistanceUnits::parse("distance_units", u))
            .transpose()?,
        crg_v_m: args.crg_v_m.clone(),
        decimal: args
            .decimal
            .as_deref()
            .map(|v| flag("decimal", v))
            .transpose()?,
        delimiter: args
            .delimiter
            .as_deref()
            .map(|v| flag("delimiter", v))
            .transpose()?,
        missing: args
            .missing
            .as_deref()
            .map(|v| flag("missing", v))
            .transpose()?,
        station: args.station.clone(),
        tracks: args.tracks.clone(),
        left: args.left.clone(),
        right: args.right.clone(),
        speeds_kmh: args.speeds_kmh.clone(),
        speeds: args.speeds.clone(),
        seat_x_m: args.seat_x_m,
        seat_y_m: args.seat_y_m,
        time_domain: args.time_domain.then_some(true),
        time_step_m: args.time_step_m,
        iri_segment_m: args.iri_segment_m,
        iri_continuous_m: args.iri_continuous_m,
        roughness_base_m: args.roughness_base_m,
        roughness_threshold_m_per_km: args.roughness_threshold_m_per_km,
        iri_units: args
            .iri_units
            .as_deref()
            .map(|u| IriUnits::parse("iri_units", u))
            .transpose()?,
        psd_segment_m: args.psd_segment_m,
        lat: args.lat.clone(),
        lon: args.lon.clone(),
        condition_thresholds: args.condition_thresholds.clone(),
        condition_unit: args
            .condition_unit
            .as_deref()
            .map(|u| IriUnits::parse("condition_unit", u))
            .transpose()?,
        condition_names: args.condition_names.clone(),
        ..UploadQuery::default()
    })
}

/// A flag's value read as the query string's parameter of the same name reads it (`--decimal
/// comma` as `decimal=comma`), refused with the values it may take.
fn flag<T: serde::de::DeserializeOwned>(name: &str, value: &str) -> Result<T, InvalidInput> {
    serde_json::from_value(serde_json::Value::String(value.to_owned()))
        .map_err(|e| InvalidInput::new(name, value, e.to_string()))
}

/// A preset name, or a JSON file of parameters (read as the `vehicle` of a JSON request).
fn vehicle_arg(v: &str) -> Result<VehicleSpec, CliError> {
    if v.ends_with(".json") {
        let text = std::fs::read(v).map_err(CliError::from_io)?;
        Ok(parse_json::<VehicleSpec>(&text).map_err(|e| match e {
            RequestError::Invalid(i) => RequestError::Invalid(InvalidInput {
                field: match i.field.as_str() {
                    "body" => "vehicle".to_string(),
                    f => format!("vehicle.{f}"),
                },
                ..i
            }),
            e => e,
        })?)
    } else {
        Ok(VehicleSpec::Preset {
            preset: v.to_string(),
        })
    }
}
