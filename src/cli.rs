//! `ridespec analyze`: the same report as `POST /v1/analyses`, through the same code path.

use crate::config::AnalyzeArgs;
use crate::formats::{table_to_profile, TextReader, UploadError};
use crate::request::{run_analysis, AnalysisRequest, UploadQuery, VehicleSpec};
use crate::spectral::{InvalidInput, ProfileError, TooManySamples, Units};
use std::io::{Read, Write};

/// Why `analyze` failed, as one line for stderr.
#[derive(Debug, thiserror::Error)]
pub enum CliError {
    #[error("{0}")]
    Invalid(#[from] InvalidInput),
    #[error("{0}")]
    Upload(#[from] UploadError),
    #[error("{0} (--max-samples)")]
    TooManySamples(TooManySamples),
    #[error("{0}")]
    Io(#[from] std::io::Error),
    #[error("{0}")]
    Json(String),
}

impl From<ProfileError> for CliError {
    fn from(e: ProfileError) -> Self {
        match e {
            ProfileError::Invalid(i) => CliError::Invalid(i),
            ProfileError::TooManySamples(t) => CliError::TooManySamples(t),
        }
    }
}

const CHUNK: usize = 1 << 20;

/// Analyse `args.file` and write the report's JSON to `out`.
pub fn analyze(args: &AnalyzeArgs, out: &mut impl Write) -> Result<(), CliError> {
    let mut input: Box<dyn Read> = if args.file.as_os_str() == "-" {
        Box::new(std::io::stdin().lock())
    } else {
        Box::new(std::fs::File::open(&args.file)?)
    };
    let mut chunk = vec![0u8; CHUNK];
    let first = read_some(&mut input, &mut chunk)?;
    let starts_json = chunk[..first].iter().find(|b| !b.is_ascii_whitespace()) == Some(&b'{');
    let query = query_of(args)?;
    let (profile, settings) = if starts_json {
        let mut bytes = chunk[..first].to_vec();
        input.read_to_end(&mut bytes)?;
        let request: AnalysisRequest =
            serde_json::from_slice(&bytes).map_err(|e| CliError::Json(e.to_string()))?;
        let (profile, mut settings) = request.split();
        if query.has_settings() {
            settings = query.settings()?;
        }
        (profile.into_profile(args.max_samples)?, settings)
    } else {
        let mut reader = TextReader::new(args.max_samples);
        reader.feed(&chunk[..first])?;
        loop {
            let n = read_some(&mut input, &mut chunk)?;
            if n == 0 {
                break;
            }
            reader.feed(&chunk[..n])?;
        }
        (
            table_to_profile(reader.finish()?, &query.table_options(), args.max_samples)?,
            query.settings()?,
        )
    };
    if profile.samples() > args.max_samples {
        return Err(UploadError::TooManySamples {
            limit: args.max_samples,
        }
        .into());
    }
    let mut settings = settings;
    if let Some(v) = &args.vehicle {
        settings.vehicle = Some(vehicle_arg(v)?);
    }
    let report = run_analysis(&profile, &settings)?;
    if args.pretty {
        serde_json::to_writer_pretty(&mut *out, &report)
    } else {
        serde_json::to_writer(&mut *out, &report)
    }
    .map_err(|e| CliError::Json(e.to_string()))?;
    out.write_all(b"\n")?;
    Ok(())
}

fn read_some(input: &mut impl Read, buf: &mut [u8]) -> std::io::Result<usize> {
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
            .map(|u| Units::parse("--units", u))
            .transpose()?,
        speeds_kmh: args.speeds_kmh.clone(),
        iri_segment_m: args.iri_segment_m,
        psd_segment_m: args.psd_segment_m,
        ..UploadQuery::default()
    })
}

/// A preset name, or a JSON file of parameters.
fn vehicle_arg(v: &str) -> Result<VehicleSpec, CliError> {
    if v.ends_with(".json") {
        let text = std::fs::read_to_string(v)?;
        serde_json::from_str(&text).map_err(|e| CliError::Json(format!("{v}: {e}")))
    } else {
        Ok(VehicleSpec::Preset {
            preset: v.to_string(),
        })
    }
}
