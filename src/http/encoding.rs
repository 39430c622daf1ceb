//! `Content-Encoding: gzip` request bodies, inflated as they stream, with the body limit held on
//! both sides of the decoder.
//!
//! [`decode`] is a route layer in front of every handler that reads a body:
//! * no coding (or `identity`): the body passes as it is;
//! * `gzip` (any case; `x-gzip` too, RFC 9110 §8.4.1.3): the body is inflated frame by frame
//!   (frames of about [`FRAME_BYTES`]), so the handlers' bounded reads
//!   ([`read_limited`](super::body::read_limited), [`stream_upload`](super::body::stream_upload),
//!   the multipart reader under `DefaultBodyLimit`) count the *inflated* bytes and stop at the
//!   limit: a gzip bomb is a 413 after at most the limit's bytes, never inflated whole. The
//!   compressed bytes are held to the same limit (a declared `Content-Length` at once, the stream
//!   as it arrives), so a stream that inflates to little cannot be sent for ever either. Every
//!   member of the stream is read (RFC 1952 §2.2: `cat a.gz b.gz` is one gzip stream), and bytes
//!   after the last one are an error, however the body was framed;
//! * anything else: a 415 naming the header and its value ([`AppError::UnsupportedEncoding`]).
//!
//! A stream the decoder cannot read is a 400 naming `Content-Encoding`
//! ([`AppError::CorruptEncoding`]): the decoder's errors are marked as [`InflateError`] so that
//! [`body_error`](super::body) can tell them from the client's connection failing or the limit.
//!
//! Why not tower-http's `RequestDecompressionLayer`: its gzip decoder (0.7, since tower-http#621)
//! reads only the first member. A second member that arrives in a later frame is refused ("extra
//! bytes after body has been decompressed"), and one that arrives in the same frame as the end of
//! the first is dropped without a word, so a multi-member body was answered from part of its data,
//! or not, depending on how it was framed (tower-rs/tower-http#737). The decoder here is the one
//! tower-http uses (async-compression), with `multiple_members` on; async-compression 0.4.48 and
//! later refuse trailing bytes that cannot start a member at once instead of waiting for more,
//! which was why tower-http turned it off.

use super::body::check_declared_length;
use super::error::AppError;
use super::AppState;
use async_compression::tokio::bufread::GzipDecoder;
use axum::body::{Body, Bytes, HttpBody};
use axum::extract::{Request, State};
use axum::http::{header, HeaderMap, HeaderValue};
use axum::middleware::Next;
use axum::response::{IntoResponse, Response};
use bytes::BytesMut;
use http_body_util::{BodyExt, Limited};
use hyper::body::Frame;
use std::pin::Pin;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::task::{ready, Context, Poll};
use tokio::io::AsyncRead;
use tokio_util::io::StreamReader;

type BoxError = Box<dyn std::error::Error + Send + Sync>;

/// The room given to the decoder for each frame of a gzip body: a frame holds about this many
/// inflated bytes, never the whole body.
pub const FRAME_BYTES: usize = 16 * 1024;

/// The content codings a request body may have.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Coding {
    Identity,
    Gzip,
}

/// The request's content coding, from its `Content-Encoding` header(s): codings are
/// case-insensitive and `identity` is no coding; only one `gzip` is taken (`gzip, gzip` is not).
///
/// # Errors
/// [`AppError::UnsupportedEncoding`] with the header's value for any other coding.
pub fn coding(headers: &HeaderMap) -> Result<Coding, AppError> {
    let values: Vec<&HeaderValue> = headers.get_all(header::CONTENT_ENCODING).iter().collect();
    let raw = || {
        values
            .iter()
            .map(|v| String::from_utf8_lossy(v.as_bytes()).into_owned())
            .collect::<Vec<_>>()
            .join(", ")
    };
    let mut codings = Vec::new();
    for v in &values {
        let Ok(v) = v.to_str() else {
            return Err(AppError::UnsupportedEncoding(raw()));
        };
        codings.extend(
            v.split(',')
                .map(|c| c.trim().to_ascii_lowercase())
                .filter(|c| !c.is_empty() && c != "identity"),
        );
    }
    match codings.as_slice() {
        [] => Ok(Coding::Identity),
        [c] if c == "gzip" || c == "x-gzip" => Ok(Coding::Gzip),
        _ => Err(AppError::UnsupportedEncoding(raw())),
    }
}

/// A failure of the gzip decoder (a corrupt or truncated stream, bytes after its last member), as
/// the body's error.
#[derive(Debug)]
pub struct InflateError(std::io::Error);

impl std::fmt::Display for InflateError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        self.0.fmt(f)
    }
}

impl std::error::Error for InflateError {}

/// An error of the compressed body (the connection, or the limit), carried through the decoder
/// as an `io::Error` and given back as it was.
#[derive(Debug)]
struct WireError(BoxError);

impl std::fmt::Display for WireError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        self.0.fmt(f)
    }
}

impl std::error::Error for WireError {}

/// A gzip body, inflated as it is read.
struct Inflate {
    decoder: Pin<Box<dyn AsyncRead + Send>>,
    buf: BytesMut,
    /// Whether any compressed byte has arrived: a body with none is an empty body, not a
    /// truncated stream.
    started: Arc<AtomicBool>,
    done: bool,
}

impl Inflate {
    /// `body` inflated, its compressed bytes refused past `limit`.
    fn new(body: Body, limit: usize) -> Self {
        let started = Arc::new(AtomicBool::new(false));
        let seen = started.clone();
        let compressed = Limited::new(body, limit)
            .map_frame(move |frame| {
                if frame.data_ref().is_some_and(|d| !d.is_empty()) {
                    seen.store(true, Ordering::Relaxed);
                }
                frame
            })
            .map_err(|e| std::io::Error::other(WireError(e)))
            .into_data_stream();
        let mut decoder = GzipDecoder::new(StreamReader::new(compressed));
        decoder.multiple_members(true);
        Self {
            decoder: Box::pin(decoder),
            buf: BytesMut::new(),
            started,
            done: false,
        }
    }

    fn error(&self, e: std::io::Error) -> Option<BoxError> {
        if e.get_ref().is_some_and(|inner| inner.is::<WireError>()) {
            let inner = e.into_inner().expect("checked above");
            let wire = inner.downcast::<WireError>().expect("checked above");
            return Some(wire.0);
        }
        if e.kind() == std::io::ErrorKind::UnexpectedEof && !self.started.load(Ordering::Relaxed) {
            return None;
        }
        Some(Box::new(InflateError(e)))
    }
}

impl HttpBody for Inflate {
    type Data = Bytes;
    type Error = BoxError;

    fn poll_frame(
        mut self: Pin<&mut Self>,
        cx: &mut Context<'_>,
    ) -> Poll<Option<Result<Frame<Bytes>, BoxError>>> {
        let this = &mut *self;
        if this.done {
            return Poll::Ready(None);
        }
        // Inflating is work on the runtime that no socket read paces: a few KB of a bomb already
        // received make megabytes. Each frame spends a unit of the task's budget, so a body read
        // in a loop yields to the other tasks every so often (tokio's budget: 128 frames, 2 MiB).
        let coop = ready!(tokio::task::coop::poll_proceed(cx));
        this.buf.reserve(FRAME_BYTES);
        let read = ready!(tokio_util::io::poll_read_buf(
            this.decoder.as_mut(),
            cx,
            &mut this.buf
        ));
        coop.made_progress();
        Poll::Ready(match read {
            Ok(0) => {
                this.done = true;
                None
            }
            Ok(_) => Some(Ok(Frame::data(this.buf.split().freeze()))),
            Err(e) => {
                this.done = true;
                this.error(e).map(Err)
            }
        })
    }

    fn is_end_stream(&self) -> bool {
        self.done
    }
}

/// The route layer: see the module's documentation.
pub(crate) async fn decode(
    State(state): State<AppState>,
    mut req: Request,
    next: Next,
) -> Response {
    let limit = state.settings.body_limit_bytes;
    match coding(req.headers()) {
        Err(e) => e.into_response(),
        Ok(Coding::Identity) => {
            req.headers_mut().remove(header::CONTENT_ENCODING);
            next.run(req).await
        }
        Ok(Coding::Gzip) => {
            // The compressed length, declared; what the handler reads is the inflated body, whose
            // length nobody declared.
            if let Err(e) = check_declared_length(req.headers(), limit) {
                return e.into_response();
            }
            let headers = req.headers_mut();
            headers.remove(header::CONTENT_ENCODING);
            headers.remove(header::CONTENT_LENGTH);
            next.run(req.map(|body| Body::new(Inflate::new(body, limit))))
                .await
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn codings_are_read_as_rfc_9110_says() {
        for (values, want) in [
            (&[][..], Some(Coding::Identity)),
            (&["identity"][..], Some(Coding::Identity)),
            (&["gzip"][..], Some(Coding::Gzip)),
            (&["GZip"][..], Some(Coding::Gzip)),
            (&[" x-gzip "][..], Some(Coding::Gzip)),
            (&["identity, gzip"][..], Some(Coding::Gzip)),
            (&["identity", "gzip"][..], Some(Coding::Gzip)),
            (&["gzip, gzip"][..], None),
            (&["gzip", "gzip"][..], None),
            (&["br"][..], None),
            (&["deflate"][..], None),
            (&["gzip, br"][..], None),
            (&["zstd"][..], None),
        ] {
            let got = coding(&crate::http::header_values(
                header::CONTENT_ENCODING,
                values,
            ));
            match want {
                Some(c) => assert_eq!(got.unwrap(), c, "{values:?}"),
                None => {
                    let e = got.unwrap_err();
                    assert!(
                        matches!(&e, AppError::UnsupportedEncoding(v) if *v == values.join(", ")),
                        "{values:?}: {e:?}"
                    );
                }
            }
        }
    }
}
