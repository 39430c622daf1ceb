//! Serving: the listener, slow clients, graceful shutdown and the drain.
//!
//! HTTP/1.1 over hyper directly (not `axum::serve`), for the header-read timeout: a client that
//! trickles its request line and headers is disconnected after [`Settings::header_read_timeout`]
//! instead of holding a connection for ever. (A trickled *body* is bounded by the request-timeout
//! middleware, which starts once the headers are in.) The same timer closes keep-alive
//! connections left idle that long.
//!
//! A request answered before its body was read (503 at admission, 413, a timeout) gets
//! `Connection: close`, and the rest of its body is read and discarded for a bounded time and size
//! before the connection closes ("lingering close"): closing a socket with unread data makes the
//! kernel send a reset, which can destroy the answer before the client reads it, and a client
//! that reused the connection would see it vanish under its next request.

use super::{app_with_state, AppState, Settings};
use axum::body::Body;
use axum::extract::Request;
use axum::http::{header, HeaderValue};
use axum::response::Response;
use axum::Router;
use hyper::body::{Body as HttpBody, Bytes, Frame, Incoming, SizeHint};
use hyper::server::conn::http1;
use hyper_util::rt::{TokioIo, TokioTimer};
use hyper_util::server::graceful::GracefulShutdown;
use std::convert::Infallible;
use std::future::Future;
use std::pin::Pin;
use std::sync::atomic::Ordering;
use std::sync::{Arc, Mutex};
use std::task::{Context, Poll};
use std::time::Duration;
use tokio::net::{TcpListener, TcpStream};
use tokio::sync::{OwnedSemaphorePermit, Semaphore};
use tokio::task::JoinSet;
use tower::ServiceExt;

/// Default time a client has to send its request line and headers.
pub const DEFAULT_HEADER_READ_TIMEOUT: Duration = Duration::from_secs(10);

/// Default most connections open at once. With [`READ_BUFFER_BYTES`] each, what open connections
/// can hold is bounded by 64 MiB whatever clients do, on top of what admitted requests use.
pub const DEFAULT_MAX_CONNECTIONS: usize = 1024;

/// A connection's read buffer at most (hyper's default is ~400 KiB): what every open connection may
/// hold whatever the admission limit, so it bounds memory under many connections. Request heads
/// must fit in it.
const READ_BUFFER_BYTES: usize = 64 * 1024;

/// Most of an abandoned request body read and discarded before its connection closes.
const LINGER_BYTES: u64 = 4 * 1024 * 1024;
/// Longest an abandoned request body is read before its connection closes.
const LINGER_TIME: Duration = Duration::from_secs(2);

/// Serve `settings` on `listener` until `shutdown` resolves; then report draining on `/readyz`
/// for the drain delay (still serving), stop accepting, and let in-flight requests finish for at
/// most `drain_timeout`. Connections still open after that are closed.
pub async fn serve(
    listener: TcpListener,
    settings: &Settings,
    shutdown: impl Future<Output = ()> + Send + 'static,
    drain_timeout: Duration,
) -> std::io::Result<()> {
    let state = AppState::new(settings);
    let draining = state.draining.clone();
    let mut server = Server {
        app: app_with_state(settings, state),
        http: http_builder(settings),
        graceful: GracefulShutdown::new(),
        connections: JoinSet::new(),
        slots: Arc::new(Semaphore::new(settings.max_connections.max(1))),
    };

    server.accept_until(&listener, shutdown).await;
    draining.store(true, Ordering::SeqCst);
    let drain_delay = settings.drain_delay;
    tracing::info!(?drain_delay, "shutting down: draining");
    // Load balancers see /readyz go 503 while the listener still answers.
    server
        .accept_until(&listener, tokio::time::sleep(drain_delay))
        .await;
    drop(listener);

    let Server {
        graceful,
        mut connections,
        ..
    } = server;
    tracing::info!(
        connections = graceful.count(),
        ?drain_timeout,
        "listener closed: finishing in-flight requests"
    );
    let finished = tokio::time::timeout(drain_timeout, async {
        graceful.shutdown().await;
        while connections.join_next().await.is_some() {}
    })
    .await;
    if finished.is_err() {
        tracing::warn!(
            ?drain_timeout,
            open = connections.len(),
            "drain timeout: closing connections with requests still in flight"
        );
        connections.shutdown().await;
    }
    Ok(())
}

fn http_builder(settings: &Settings) -> http1::Builder {
    let mut http = http1::Builder::new();
    http.timer(TokioTimer::new())
        .header_read_timeout(settings.header_read_timeout)
        .max_buf_size(READ_BUFFER_BYTES)
        .keep_alive(true);
    http
}

struct Server {
    app: Router,
    http: http1::Builder,
    graceful: GracefulShutdown,
    connections: JoinSet<()>,
    /// One permit per open connection ([`Settings::max_connections`]).
    slots: Arc<Semaphore>,
}

impl Server {
    /// Accept and serve connections until `until` resolves. At the connection limit it stops
    /// accepting until a connection closes: new clients wait in the kernel's backlog (and time
    /// out there if it lasts) rather than each costing a buffer here.
    async fn accept_until(&mut self, listener: &TcpListener, until: impl Future<Output = ()>) {
        let mut until = std::pin::pin!(until);
        let mut slot: Option<OwnedSemaphorePermit> = None;
        loop {
            tokio::select! {
                () = &mut until => return,
                permit = self.slots.clone().acquire_owned(), if slot.is_none() => {
                    slot = permit.ok();
                }
                accepted = listener.accept(), if slot.is_some() => match accepted {
                    Ok((tcp, _peer)) => {
                        let permit = slot.take().expect("a slot is held while accepting");
                        self.spawn(tcp, permit);
                    }
                    Err(e) => accept_error(e).await,
                },
                // Reap finished connections so the set holds only live ones.
                Some(_) = self.connections.join_next(), if !self.connections.is_empty() => {}
            }
        }
    }

    fn spawn(&mut self, tcp: TcpStream, permit: OwnedSemaphorePermit) {
        // Answers are written whole; do not hold their last segment back.
        let _ = tcp.set_nodelay(true);
        let service = Lingering {
            app: self.app.clone(),
        };
        let conn = self.http.serve_connection(TokioIo::new(tcp), service);
        let conn = self.graceful.watch(conn);
        self.connections.spawn(async move {
            let open = metrics::gauge!("ridespec_http_connections_open");
            open.increment(1.0);
            if let Err(e) = conn.await {
                // Header timeouts, resets, clients that leave mid-request: theirs, not ours.
                tracing::debug!(error = %e, "connection ended with an error");
            }
            open.decrement(1.0);
            drop(permit);
        });
    }
}

/// Errors of `accept`: a connection that failed before we took it is skipped; anything else
/// (out of file descriptors, say) is logged and waited out, as `axum::serve` does.
async fn accept_error(e: std::io::Error) {
    use std::io::ErrorKind::{ConnectionAborted, ConnectionRefused, ConnectionReset};
    if matches!(
        e.kind(),
        ConnectionAborted | ConnectionRefused | ConnectionReset
    ) {
        return;
    }
    tracing::error!(error = %e, "accept failed; retrying in 1 s");
    tokio::time::sleep(Duration::from_secs(1)).await;
}

/// The router as a hyper service that lingers on request bodies its handlers left unread.
#[derive(Clone)]
struct Lingering {
    app: Router,
}

impl hyper::service::Service<Request<Incoming>> for Lingering {
    type Response = Response;
    type Error = Infallible;
    type Future = Pin<Box<dyn Future<Output = Result<Response, Infallible>> + Send>>;

    fn call(&self, req: Request<Incoming>) -> Self::Future {
        let abandoned = Arc::new(Mutex::new(None));
        // A client waiting for `100 Continue` has not sent a body nobody asked for: nothing to
        // linger on (and polling its body would invite it to send).
        let expects_continue = req
            .headers()
            .get(header::EXPECT)
            .is_some_and(|v| v.as_bytes().eq_ignore_ascii_case(b"100-continue"));
        let req = req.map(|body| {
            Body::new(Tracked {
                inner: Some(body),
                abandoned: abandoned.clone(),
                expects_continue,
                polled: false,
            })
        });
        let app = self.app.clone();
        Box::pin(async move {
            let mut res = app.oneshot(req).await?;
            let left = abandoned.lock().map(|mut a| a.take()).unwrap_or(None);
            if let Some(body) = left {
                res.headers_mut()
                    .insert(header::CONNECTION, HeaderValue::from_static("close"));
                tokio::spawn(linger(body));
            }
            Ok(res)
        })
    }
}

/// Read and discard what is left of a body, within [`LINGER_BYTES`] and [`LINGER_TIME`]; dropping
/// it then lets the connection close.
async fn linger(mut body: Incoming) {
    use http_body_util::BodyExt;
    let mut read = 0u64;
    let _ = tokio::time::timeout(LINGER_TIME, async {
        while let Some(Ok(frame)) = body.frame().await {
            if let Some(data) = frame.data_ref() {
                read += data.len() as u64;
                if read > LINGER_BYTES {
                    break;
                }
            }
        }
    })
    .await;
}

/// A request body that, dropped before its end, hands itself back to [`Lingering`].
struct Tracked {
    inner: Option<Incoming>,
    abandoned: Arc<Mutex<Option<Incoming>>>,
    expects_continue: bool,
    polled: bool,
}

impl HttpBody for Tracked {
    type Data = Bytes;
    type Error = hyper::Error;

    fn poll_frame(
        mut self: Pin<&mut Self>,
        cx: &mut Context<'_>,
    ) -> Poll<Option<Result<Frame<Bytes>, hyper::Error>>> {
        let Some(inner) = self.inner.as_mut() else {
            return Poll::Ready(None);
        };
        let frame = Pin::new(inner).poll_frame(cx);
        if matches!(frame, Poll::Ready(None | Some(Err(_)))) {
            self.inner = None;
        }
        self.polled = true;
        frame
    }

    fn is_end_stream(&self) -> bool {
        self.inner.as_ref().is_none_or(HttpBody::is_end_stream)
    }

    fn size_hint(&self) -> SizeHint {
        self.inner
            .as_ref()
            .map_or_else(|| SizeHint::with_exact(0), HttpBody::size_hint)
    }
}

impl Drop for Tracked {
    fn drop(&mut self) {
        let unsent = self.expects_continue && !self.polled;
        if let Some(body) = self.inner.take().filter(|b| !b.is_end_stream() && !unsent) {
            if let Ok(mut slot) = self.abandoned.lock() {
                *slot = Some(body);
            }
        }
    }
}
