//! ridespec: wires configuration, logging and serving; the work is in the library.

use clap::Parser;
use ridespec::cli::{Cli, Command, LogFormat, ServeArgs};
use std::process::ExitCode;

fn main() -> ExitCode {
    let cli = Cli::parse();
    match cli.command {
        Some(Command::Analyze(args)) => {
            match ridespec::cli::analyze(&args, &mut std::io::stdout().lock()) {
                Ok(()) => ExitCode::SUCCESS,
                Err(e) => {
                    eprintln!("ridespec analyze: {e}");
                    ExitCode::from(2)
                }
            }
        }
        Some(Command::Vibration(args)) => {
            match ridespec::cli::vibration(&args, &mut std::io::stdout().lock()) {
                Ok(()) => ExitCode::SUCCESS,
                Err(e) => {
                    eprintln!("ridespec vibration: {e}");
                    ExitCode::from(2)
                }
            }
        }
        Some(Command::Openapi) => {
            println!(
                "{}",
                ridespec::http::openapi()
                    .to_pretty_json()
                    .expect("the document serialises")
            );
            ExitCode::SUCCESS
        }
        Some(Command::Serve(args)) => serve(&args),
        None => serve(&cli.serve),
    }
}

fn serve(args: &ServeArgs) -> ExitCode {
    init_logging(args.log_format);
    let settings = match args.settings() {
        Ok(s) => s,
        Err(e) => {
            eprintln!("ridespec: {e}");
            return ExitCode::from(2);
        }
    };
    let drain_timeout = args.drain_timeout;
    let runtime = tokio::runtime::Builder::new_multi_thread()
        .enable_all()
        .build()
        .expect("a tokio runtime");
    let result = runtime.block_on(async {
        let listener = tokio::net::TcpListener::bind(args.addr).await?;
        tracing::info!(addr = %listener.local_addr()?, workers = settings.workers, queue = settings.queue, "serving");
        ridespec::http::serve(listener, &settings, shutdown_signal(), drain_timeout).await
    });
    match result {
        Ok(()) => {
            tracing::info!("stopped");
            ExitCode::SUCCESS
        }
        Err(e) => {
            tracing::error!(error = %e, "server failed");
            eprintln!("ridespec: {e}");
            ExitCode::FAILURE
        }
    }
}

fn init_logging(format: LogFormat) {
    let filter = tracing_subscriber::EnvFilter::try_from_default_env()
        .unwrap_or_else(|_| tracing_subscriber::EnvFilter::new("info,tower_http=info"));
    let builder = tracing_subscriber::fmt()
        .with_env_filter(filter)
        .with_writer(std::io::stderr);
    match format {
        LogFormat::Text => builder.init(),
        LogFormat::Json => builder.json().init(),
    }
}

/// Ctrl-C or SIGTERM.
async fn shutdown_signal() {
    let ctrl_c = async {
        let _ = tokio::signal::ctrl_c().await;
    };
    #[cfg(unix)]
    let term = async {
        match tokio::signal::unix::signal(tokio::signal::unix::SignalKind::terminate()) {
            Ok(mut s) => {
                s.recv().await;
            }
            Err(_) => std::future::pending::<()>().await,
        }
    };
    #[cfg(not(unix))]
    let term = std::future::pending::<()>();
    tokio::select! {
        _ = ctrl_c => {},
        _ = term => {},
    }
}
