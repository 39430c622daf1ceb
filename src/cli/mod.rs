//! The command line: `ridespec serve` (the default) runs the service, `ridespec analyze` the
//! same analysis on files, `ridespec vibration` an acceleration record, `ridespec openapi` prints the document. Every flag of `serve` is also
//! a `RIDESPEC_*` variable.

pub mod analyze;
mod batch;
pub mod serve;
pub mod vibration;

pub use analyze::{analyze, AnalyzeArgs, CliError};
pub use serve::{LogFormat, ServeArgs};
pub use vibration::{vibration, VibrationArgs};

use clap::{Parser, Subcommand};

#[derive(Debug, Parser)]
#[command(
    name = "ridespec",
    version,
    about = "Road profile PSD, ISO 8608 class, IRI and half-car ride response"
)]
#[command(args_conflicts_with_subcommands = true)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Option<Command>,
    #[command(flatten)]
    pub serve: ServeArgs,
}

// Parsed once at start-up and matched at once: the variants' sizes cost nothing.
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Run the HTTP service (the default).
    Serve(ServeArgs),
    /// Analyse a profile file (or `-` for standard input) and print the JSON of `POST /v1/analyses`;
    /// several files or a directory: one NDJSON line per input, analysed in parallel.
    Analyze(AnalyzeArgs),
    /// Weight an acceleration record (a file, or `-`) and print the JSON of `POST /v1/vibration`:
    /// a_w, MTVV, VDV, crest factor, ratios, and for x, y, z the vibration total value.
    Vibration(VibrationArgs),
    /// Print the OpenAPI document.
    Openapi,
}
