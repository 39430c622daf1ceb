//! Command line and environment: every flag of `serve` is also a `RIDESPEC_*` variable.

use crate::http::server::{DEFAULT_HEADER_READ_TIMEOUT, DEFAULT_MAX_CONNECTIONS};
use crate::http::{Protected, Settings, DEFAULT_BODY_LIMIT_BYTES, DEFAULT_MAX_SAMPLES};
use clap::{Args, Parser, Subcommand, ValueEnum};
use std::net::SocketAddr;
use std::path::PathBuf;
use std::time::Duration;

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

#[derive(Debug, Subcommand)]
pub enum Command {
    /// Run the HTTP service (the default).
    Serve(ServeArgs),
    /// Analyse a profile file (or `-` for standard input) and print the JSON of `POST /v1/analyses`.
    Analyze(AnalyzeArgs),
    /// Print the OpenAPI document.
    Openapi,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum LogFormat {
    Text,
    Json,
}

/// Groups of operations endpoints that `--protect-operations` can put behind the tokens.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Operations {
    Health,
    Metrics,
    Docs,
}

#[derive(Debug, Clone, Args)]
pub struct ServeArgs {
    /// Address to listen on.
    #[arg(long, env = "RIDESPEC_ADDR", default_value = "127.0.0.1:8080")]
    pub addr: SocketAddr,
    /// Largest request body (bytes).
    #[arg(long, env = "RIDESPEC_BODY_LIMIT_BYTES", default_value_t = DEFAULT_BODY_LIMIT_BYTES)]
    pub body_limit_bytes: usize,
    /// Most samples per track in one profile.
    #[arg(long, env = "RIDESPEC_MAX_SAMPLES", default_value_t = DEFAULT_MAX_SAMPLES)]
    pub max_samples: usize,
    /// Analyses at once (default: the number of cores).
    #[arg(long, env = "RIDESPEC_WORKERS")]
    pub workers: Option<usize>,
    /// Requests admitted beyond the workers (default: 8 per worker); past it, 503 with Retry-After.
    #[arg(long, env = "RIDESPEC_QUEUE")]
    pub queue: Option<usize>,
    /// Time for one request, body and analysis (seconds).
    #[arg(long, env = "RIDESPEC_REQUEST_TIMEOUT_S", default_value_t = 30.0)]
    pub request_timeout_s: f64,
    /// Time a client has to send its request line and headers, and the longest a keep-alive
    /// connection may sit idle (seconds). Slow-header clients are disconnected after it.
    #[arg(long, env = "RIDESPEC_HEADER_TIMEOUT_S", default_value_t = DEFAULT_HEADER_READ_TIMEOUT.as_secs_f64())]
    pub header_timeout_s: f64,
    /// Origins allowed by CORS, comma-separated (`*` for any); none by default.
    #[arg(long, env = "RIDESPEC_CORS_ORIGINS", value_delimiter = ',')]
    pub cors_origins: Vec<String>,
    /// Bearer tokens accepted for /v1/*, comma-separated; none (no authentication) by default.
    #[arg(
        long,
        env = "RIDESPEC_API_TOKENS",
        value_delimiter = ',',
        hide_env_values = true
    )]
    pub api_tokens: Vec<String>,
    /// Operations endpoints that need a token too, comma-separated: `health` (/healthz, /readyz),
    /// `metrics` (/metrics), `docs` (/docs, /openapi.json). None by default; needs --api-tokens.
    #[arg(
        long,
        env = "RIDESPEC_PROTECT_OPERATIONS",
        value_enum,
        value_delimiter = ','
    )]
    pub protect_operations: Vec<Operations>,
    /// Most connections open at once; past it new connections wait in the listen backlog.
    #[arg(long, env = "RIDESPEC_MAX_CONNECTIONS", default_value_t = DEFAULT_MAX_CONNECTIONS)]
    pub max_connections: usize,
    /// Seconds /readyz reports draining before the listener closes on SIGTERM.
    #[arg(long, env = "RIDESPEC_DRAIN_DELAY_S", default_value_t = 0.0)]
    pub drain_delay_s: f64,
    /// Seconds in-flight requests get to finish after the listener closes.
    #[arg(long, env = "RIDESPEC_DRAIN_TIMEOUT_S", default_value_t = 30.0)]
    pub drain_timeout_s: f64,
    /// Log format.
    #[arg(long, env = "RIDESPEC_LOG_FORMAT", value_enum, default_value_t = LogFormat::Text)]
    pub log_format: LogFormat,
}

impl ServeArgs {
    pub fn settings(&self) -> Result<Settings, String> {
        let seconds = |name: &str, s: f64| {
            if s.is_finite() && s >= 0.0 {
                Ok(Duration::from_secs_f64(s))
            } else {
                Err(format!(
                    "{name} must be a non-negative number of seconds, got {s}"
                ))
            }
        };
        let defaults = Settings::default();
        let workers = self.workers.unwrap_or(defaults.workers).max(1);
        let timeout = seconds("--request-timeout-s", self.request_timeout_s)?;
        if timeout.is_zero() {
            return Err("--request-timeout-s must be greater than zero".into());
        }
        let header_timeout = seconds("--header-timeout-s", self.header_timeout_s)?;
        if header_timeout.is_zero() {
            return Err("--header-timeout-s must be greater than zero".into());
        }
        let api_tokens: Vec<String> = self
            .api_tokens
            .iter()
            .map(|t| t.trim().to_string())
            .filter(|t| !t.is_empty())
            .collect();
        if !self.protect_operations.is_empty() && api_tokens.is_empty() {
            return Err("--protect-operations needs --api-tokens (RIDESPEC_API_TOKENS)".into());
        }
        if self.max_connections == 0 {
            return Err("--max-connections must be at least 1".into());
        }
        let protects = |o| self.protect_operations.contains(&o);
        Ok(Settings {
            body_limit_bytes: self.body_limit_bytes,
            max_samples: self.max_samples,
            workers,
            queue: self
                .queue
                .unwrap_or(crate::http::QUEUE_PER_WORKER * workers),
            request_timeout: timeout,
            cors_origins: self
                .cors_origins
                .iter()
                .map(|o| o.trim().to_string())
                .filter(|o| !o.is_empty())
                .collect(),
            api_tokens,
            protected: Protected {
                health: protects(Operations::Health),
                metrics: protects(Operations::Metrics),
                docs: protects(Operations::Docs),
            },
            max_connections: self.max_connections,
            drain_delay: seconds("--drain-delay-s", self.drain_delay_s)?,
            header_read_timeout: header_timeout,
        })
    }

    pub fn drain_timeout(&self) -> Result<Duration, String> {
        if self.drain_timeout_s.is_finite() && self.drain_timeout_s >= 0.0 {
            Ok(Duration::from_secs_f64(self.drain_timeout_s))
        } else {
            Err(format!(
                "--drain-timeout-s must be a non-negative number of seconds, got {}",
                self.drain_timeout_s
            ))
        }
    }
}

#[derive(Debug, Clone, Args)]
pub struct AnalyzeArgs {
    /// The profile: delimited text as for text/csv, or a JSON analysis request; `-` reads stdin.
    pub file: PathBuf,
    /// Sample spacing (m): required for one column; with stations, the spacing to resample at.
    #[arg(long)]
    pub spacing_m: Option<f64>,
    /// Units of the elevations: m or mm.
    #[arg(long)]
    pub units: Option<String>,
    /// Speeds (km/h), comma-separated.
    #[arg(long)]
    pub speeds_kmh: Option<String>,
    /// A vehicle preset name or a JSON file of vehicle parameters.
    #[arg(long)]
    pub vehicle: Option<String>,
    /// Segment length of segment IRIs (m).
    #[arg(long)]
    pub iri_segment_m: Option<f64>,
    /// Welch segment length (m).
    #[arg(long)]
    pub psd_segment_m: Option<f64>,
    /// Most samples per track.
    #[arg(long, default_value_t = DEFAULT_MAX_SAMPLES)]
    pub max_samples: usize,
    /// Pretty-print the JSON.
    #[arg(long)]
    pub pretty: bool,
}

#[cfg(test)]
mod tests {
    use super::*;

    fn settings(args: &[&str]) -> Result<Settings, String> {
        let cli = Cli::try_parse_from(std::iter::once("ridespec").chain(args.iter().copied()))
            .map_err(|e| e.to_string())?;
        cli.serve.settings()
    }

    #[test]
    fn the_header_timeout_defaults_to_ten_seconds_and_is_configurable() {
        assert_eq!(
            settings(&[]).unwrap().header_read_timeout,
            DEFAULT_HEADER_READ_TIMEOUT
        );
        assert_eq!(DEFAULT_HEADER_READ_TIMEOUT, Duration::from_secs(10));
        assert_eq!(
            settings(&["--header-timeout-s", "2.5"])
                .unwrap()
                .header_read_timeout,
            Duration::from_millis(2500)
        );
        for bad in ["0", "-1", "NaN", "inf"] {
            assert!(
                settings(&["--header-timeout-s", bad]).is_err(),
                "accepted {bad}"
            );
        }
    }

    #[test]
    fn operations_are_open_unless_protected_and_protecting_needs_tokens() {
        assert_eq!(settings(&[]).unwrap().protected, Protected::default());
        let s = settings(&["--api-tokens", "t", "--protect-operations", "metrics,docs"]).unwrap();
        assert_eq!(
            s.protected,
            Protected {
                health: false,
                metrics: true,
                docs: true
            }
        );
        let e = settings(&["--protect-operations", "health"]).unwrap_err();
        assert!(e.contains("--api-tokens"), "{e}");
        assert!(settings(&["--api-tokens", "t", "--protect-operations", "status"]).is_err());
    }

    #[test]
    fn the_connection_limit_defaults_to_1024_and_is_at_least_one() {
        assert_eq!(settings(&[]).unwrap().max_connections, 1024);
        assert_eq!(
            settings(&["--max-connections", "8"])
                .unwrap()
                .max_connections,
            8
        );
        assert!(settings(&["--max-connections", "0"]).is_err());
    }
}
