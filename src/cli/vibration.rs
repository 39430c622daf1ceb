//! `ridespec vibration FILE`: the answer of `POST /v1/vibration` for a file (or `-`), through the
//! same request path: a JSON file reads as the JSON body, any other as delimited text with the
//! flags as its query string.

use super::CliError;
use crate::request::vibration::{vibration as evaluate, VibrationBody, VibrationQuery};
use crate::spectral::time::WeightingName;
use clap::Args;
use std::io::{Read, Write};
use std::path::PathBuf;

#[derive(Debug, Clone, Args)]
pub struct VibrationArgs {
    /// The record: a JSON request of `POST /v1/vibration`, or delimited text (one column of
    /// samples, time and samples, or columns x, y, z by header); `-` reads stdin.
    #[arg(value_name = "FILE|-")]
    pub file: PathBuf,
    /// Samples per second (Hz), for text without a time column.
    #[arg(long)]
    pub sample_rate_hz: Option<f64>,
    /// The weighting of a single record: Wk (default), Wd, Wc, We, Wj, Wb or band-limiting.
    #[arg(long, value_parser = parse_weighting)]
    pub weighting: Option<WeightingName>,
    /// The single record is an angular acceleration (rad/s^2; default weighting We).
    #[arg(long)]
    pub angular: bool,
    /// Multiplying factor k of the x axis (default 1).
    #[arg(long)]
    pub factor_x: Option<f64>,
    /// Multiplying factor k of the y axis (default 1).
    #[arg(long)]
    pub factor_y: Option<f64>,
    /// Multiplying factor k of the z axis (default 1).
    #[arg(long)]
    pub factor_z: Option<f64>,
    /// Indent the JSON.
    #[arg(long)]
    pub pretty: bool,
}

fn parse_weighting(s: &str) -> Result<WeightingName, String> {
    WeightingName::parse(s)
        .ok_or_else(|| format!("unknown weighting {s:?}: Wk, Wd, Wc, We, Wj, Wb or band-limiting"))
}

/// Read the file, evaluate it and write the JSON answer with a newline.
///
/// # Errors
/// The file unreadable, or what the request path refuses (as over HTTP).
pub fn vibration(args: &VibrationArgs, out: &mut impl Write) -> Result<(), CliError> {
    let bytes = if args.file.as_os_str() == "-" {
        let mut b = Vec::new();
        std::io::stdin().lock().read_to_end(&mut b)?;
        b
    } else {
        std::fs::read(&args.file)?
    };
    let query = VibrationQuery {
        sample_rate_hz: args.sample_rate_hz,
        weighting: args.weighting,
        angular: args.angular.then_some(true),
        factor_x: args.factor_x,
        factor_y: args.factor_y,
        factor_z: args.factor_z,
    };
    let json = bytes
        .iter()
        .find(|b| !b.is_ascii_whitespace())
        .is_some_and(|&b| b == b'{');
    let report = if json {
        if query != VibrationQuery::default() {
            return Err(CliError::Usage(
                "a JSON file carries its own options: give them in the file, not as flags".into(),
            ));
        }
        evaluate(VibrationBody::Json(&bytes), &query)?
    } else {
        evaluate(VibrationBody::Text(&bytes), &query)?
    };
    let text = if args.pretty {
        serde_json::to_string_pretty(&report)
    } else {
        serde_json::to_string(&report)
    }
    .map_err(|e| CliError::Usage(e.to_string()))?;
    writeln!(out, "{text}")?;
    Ok(())
}
