//! The state every handler shares: the settings, the workers, readiness and the metrics.

use super::compress::StaticCache;
use super::compute::Compute;
use super::settings::Settings;
use metrics_exporter_prometheus::{Matcher, PrometheusBuilder, PrometheusHandle};
use std::sync::atomic::AtomicBool;
use std::sync::{Arc, OnceLock};

/// Shared, cheap-to-clone state; nothing in it outlives a request but counters, so replicas are
/// interchangeable behind a load balancer.
#[derive(Clone)]
pub struct AppState {
    pub settings: Arc<Settings>,
    pub compute: Compute,
    pub draining: Arc<AtomicBool>,
    pub metrics: PrometheusHandle,
    /// The static answers compressed once ([`compress::statics`](super::compress::statics)).
    pub statics: StaticCache,
}

impl AppState {
    pub fn new(s: &Settings) -> Self {
        Self {
            settings: Arc::new(s.clone()),
            compute: Compute::new(s.workers, s.queue),
            draining: Arc::new(AtomicBool::new(false)),
            metrics: metrics_handle(),
            statics: StaticCache::default(),
        }
    }
}

/// The process-wide Prometheus recorder (installed once, shared by every app in the process).
fn metrics_handle() -> PrometheusHandle {
    static HANDLE: OnceLock<PrometheusHandle> = OnceLock::new();
    HANDLE
        .get_or_init(|| {
            let recorder = PrometheusBuilder::new()
                .set_buckets_for_metric(
                    Matcher::Full("ridespec_http_request_duration_seconds".into()),
                    &[
                        0.001, 0.0025, 0.005, 0.01, 0.025, 0.05, 0.1, 0.25, 0.5, 1.0, 2.5, 5.0,
                        10.0, 30.0,
                    ],
                )
                .expect("non-empty buckets")
                .build_recorder();
            let handle = recorder.handle();
            // Another recorder may already be installed (an embedding program's); ours still renders.
            let _ = metrics::set_global_recorder(recorder);
            handle
        })
        .clone()
}
