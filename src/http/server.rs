//! Serving: the listener, graceful shutdown and the drain.

use super::{app_with_state, AppState, Settings};
use std::future::Future;
use std::sync::atomic::Ordering;
use std::sync::Arc;
use std::time::Duration;

/// Serve `settings` on `listener` until `shutdown` resolves; then report draining on `/readyz`
/// for the drain delay, stop accepting, and let in-flight requests finish for at most
/// `drain_timeout`.
pub async fn serve(
    listener: tokio::net::TcpListener,
    settings: &Settings,
    shutdown: impl Future<Output = ()> + Send + 'static,
    drain_timeout: Duration,
) -> std::io::Result<()> {
    let state = AppState::new(settings);
    let draining = state.draining.clone();
    let drain_delay = settings.drain_delay;
    let app = app_with_state(settings, state);
    let stopping = Arc::new(tokio::sync::Notify::new());
    let notify = stopping.clone();
    let graceful = async move {
        shutdown.await;
        draining.store(true, Ordering::SeqCst);
        tracing::info!(?drain_delay, "shutting down: draining");
        tokio::time::sleep(drain_delay).await;
        notify.notify_one();
    };
    let server = axum::serve(listener, app).with_graceful_shutdown(graceful);
    let server = std::pin::pin!(std::future::IntoFuture::into_future(server));
    tokio::select! {
        res = server => res,
        _ = async { stopping.notified().await; tokio::time::sleep(drain_timeout).await } => {
            tracing::warn!(?drain_timeout, "drain timeout: exiting with requests still in flight");
            Ok(())
        }
    }
}
