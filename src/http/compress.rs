//! Compressed answers: the coding negotiated from `Accept-Encoding`, the bytes compressed on the
//! blocking pool inside the same bounded work as the analysis.
//!
//! * [`negotiate`] reads the client's `Accept-Encoding` (RFC 9110 §12.5.3, q-values §12.4.2) and
//!   picks zstd, br or gzip by its q-values, zstd before br before gzip where they are equal
//!   (a third of br's CPU for 3 % more bytes at the levels below, see docs/compression.md); `identity` when
//!   the header is absent or empty, when the client prefers `identity` by its q-value, or when no
//!   coding it accepts is one of these three. RFC 9110 lets a server answer without coding even
//!   when `identity;q=0` (or `*;q=0`) refuses it and nothing else is acceptable, and that is what
//!   this service does: an answer the client may decline beats a 406 it cannot.
//! * [`Encoded::new`] compresses a body at the levels [`ZSTD_LEVEL`], [`BROTLI_QUALITY`] and
//!   [`GZIP_LEVEL`], gzip as literals only ([`gzip`]) and zstd at [`ZSTD_LARGE_LEVEL`] from
//!   [`GZIP_LITERALS_FROM_BYTES`]
//!   (chosen by measuring ratio against CPU on the 201 KB answer of a 20 k-sample
//!   profile: docs/compression.md), or leaves it as it is under [`MIN_COMPRESS_BYTES`]. Handlers
//!   call it inside [`Compute::run`](super::compute::Compute::run), with the analysis: the
//!   compression is CPU work behind the same semaphore and admission queue, so the async workers
//!   (and with them `/healthz`, `/readyz`, `/metrics`) never wait on it, and a saturated server
//!   sheds compressed work with 503 + Retry-After like any other.
//! * [`statics`] is the route layer for answers that are the same bytes every time (the page,
//!   its assets, the OpenAPI document and its viewer): each is compressed once per coding, in the
//!   same bounded work, and kept ([`STATIC_ENTRIES`] at most).
//!
//! Every answer of a resource that negotiates carries `Vary: Accept-Encoding`, whatever coding
//! it got; problem documents and the health, readiness and metrics answers are small, never
//! compressed and carry no such `Vary`.

use super::error::AppError;
use super::AppState;
use crate::json_out::{Json, Span};
use axum::body::{Body, Bytes};
use axum::extract::{Request, State};
use axum::http::{header, HeaderMap, HeaderValue, StatusCode};
use axum::middleware::Next;
use axum::response::{IntoResponse, Response};
use http_body_util::BodyExt;
use std::cell::RefCell;
use std::collections::HashMap;
use std::io::Write;
use std::sync::{Arc, Mutex};

pub mod gzip;
mod negotiate;

pub use negotiate::{negotiate, AcceptEncoding, Coding};

/// Answers shorter than this are sent as they are: the coding's frame and the client's work
/// would cost more than the bytes saved (problem documents, summaries, health).
pub const MIN_COMPRESS_BYTES: usize = 1024;

/// zstd's level (its fast levels are negative) for answers under [`GZIP_LITERALS_FROM_BYTES`]
/// and the static answers. See docs/compression.md for the measurement behind each level.
pub const ZSTD_LEVEL: i32 = -7;

/// zstd's level for an answer computed per request from [`GZIP_LITERALS_FROM_BYTES`] on (a
/// report): two thirds of -7's CPU for 7 % more bytes there, where the coding is a quarter of
/// the request (docs/compression.md); on a table or a chart it loses a sixth to a quarter of the
/// ratio for a few hundredths of a millisecond, so they keep [`ZSTD_LEVEL`].
pub const ZSTD_LARGE_LEVEL: i32 = -20;

/// Whether zstd Huffman-codes the literals whatever the level (its fast levels otherwise leave
/// them as they are, and a report is mostly literals: digits).
pub const ZSTD_HUFFMAN_LITERALS: bool = true;

/// log2 of zstd's match-finding hash table's entries: 4 096, 16 KiB, within a core's L1 data
/// cache (the analysis before it has run through the caches). The report's ratio stays level
/// -7's (2.31, against 2.30 at zstd's choice for its size, 2^14 entries; docs/compression.md).
pub const ZSTD_HASH_LOG: u32 = 12;

/// Brotli's quality (0..=11).
pub const BROTLI_QUALITY: u32 = 1;

/// Brotli's window, as log2 of its bytes (10..=24): 4 MiB, past the largest answer.
pub const BROTLI_WINDOW_LOG2: u32 = 22;

/// deflate's level (0..=9) for gzip answers under [`GZIP_LITERALS_FROM_BYTES`] (and every static
/// answer, compressed once): where the matches of markup (a chart's SVG, the page) pay.
pub const GZIP_LEVEL: u32 = 1;

/// From this size a gzip answer computed per request is literals only, Huffman-coded per block
/// ([`gzip::gzip`]): a report's digits compress by their entropy coding, and deflate's match
/// search at level 1 cost six times as much for 5 % fewer bytes (docs/compression.md). A zstd
/// one is coded at [`ZSTD_LARGE_LEVEL`] from the same size.
pub const GZIP_LITERALS_FROM_BYTES: usize = 64 * 1024;

/// How many compressed static answers (path and coding) are kept at most; past it, one is
/// compressed for each request (still in the bounded work) and not kept.
pub const STATIC_ENTRIES: usize = 64;

/// `body` in `coding` at this service's level for it.
///
/// # Errors
/// The codec's error, which for a body in memory is a bug of the codec (an `io::Error`).
pub fn compress(coding: Coding, body: &[u8]) -> std::io::Result<Vec<u8>> {
    encode(coding, body, body.len() >= GZIP_LITERALS_FROM_BYTES)
}

/// `body` in `coding`; when `large`, gzip as literals only and zstd at [`ZSTD_LARGE_LEVEL`].
fn encode(coding: Coding, body: &[u8], large: bool) -> std::io::Result<Vec<u8>> {
    match coding {
        Coding::Identity => Ok(body.to_vec()),
        Coding::Zstd => zstd_compress(body, large),
        Coding::Br => {
            let mut out = Vec::with_capacity(body.len() / 4);
            {
                let mut w = brotli::CompressorWriter::new(
                    &mut out,
                    64 * 1024,
                    BROTLI_QUALITY,
                    BROTLI_WINDOW_LOG2,
                );
                w.write_all(body)?;
                w.flush()?;
            }
            Ok(out)
        }
        Coding::Gzip if large => Ok(gzip::gzip(body)),
        Coding::Gzip => {
            let mut e = flate2::write::GzEncoder::new(
                Vec::with_capacity(body.len() / 4),
                flate2::Compression::new(GZIP_LEVEL),
            );
            e.write_all(body)?;
            e.finish()
        }
    }
}

thread_local! {
    /// This thread's zstd contexts, at [`ZSTD_LEVEL`] and [`ZSTD_LARGE_LEVEL`], each made at its
    /// first answer and kept: `zstd::bulk::compress` allocated and cleared one (its match
    /// tables) for every answer.
    static ZSTD_CONTEXTS: RefCell<[Option<zstd::bulk::Compressor<'static>>; 2]> =
        const { RefCell::new([None, None]) };
}

/// `body` as one zstd frame at [`ZSTD_LARGE_LEVEL`] when `large`, else [`ZSTD_LEVEL`], literals
/// Huffman-coded as [`ZSTD_HUFFMAN_LITERALS`] says, on this thread's context for the level.
fn zstd_compress(body: &[u8], large: bool) -> std::io::Result<Vec<u8>> {
    ZSTD_CONTEXTS.with_borrow_mut(|contexts| {
        let (context, level) = if large {
            (&mut contexts[1], ZSTD_LARGE_LEVEL)
        } else {
            (&mut contexts[0], ZSTD_LEVEL)
        };
        let context = match context {
            Some(c) => c,
            None => context.insert(zstd_context(level)?),
        };
        context.compress(body)
    })
}

/// Which of a kept text's derived forms ([`crate::spectral::kept::Text::derived`]) holds its
/// gzip blocks, and which its zstd frame.
const GZIP_FORM: usize = 0;
const ZSTD_FORM: usize = 1;

/// `body` as zstd frames at [`ZSTD_LARGE_LEVEL`]: each kept text's frame made once and kept
/// with it, the bytes between in frames of their own.
fn zstd_with_kept(body: &[u8], kept: &[Span]) -> std::io::Result<Vec<u8>> {
    let mut out = Vec::with_capacity(body.len() / 2);
    let mut at = 0;
    for span in kept {
        // A failure leaves the form empty (never kept as a frame): the whole body in one.
        let frame = span.text.derived(ZSTD_FORM, |text| {
            zstd_compress(text, true).map_or_else(|_| Box::default(), Vec::into_boxed_slice)
        });
        if frame.is_empty() {
            return zstd_compress(body, true);
        }
        if span.at > at {
            out.extend_from_slice(&zstd_compress(&body[at..span.at], true)?);
        }
        out.extend_from_slice(frame);
        at = span.at + span.text.as_bytes().len();
    }
    if at < body.len() {
        out.extend_from_slice(&zstd_compress(&body[at..], true)?);
    }
    Ok(out)
}

fn zstd_context(level: i32) -> std::io::Result<zstd::bulk::Compressor<'static>> {
    use zstd::zstd_safe::{CParameter, ParamSwitch};
    let mut c = zstd::bulk::Compressor::new(level)?;
    if ZSTD_HUFFMAN_LITERALS {
        c.set_parameter(CParameter::LiteralCompressionMode(ParamSwitch::Enable))?;
    }
    c.set_parameter(CParameter::HashLog(ZSTD_HASH_LOG))?;
    Ok(c)
}

/// An answer's body in the coding it goes out in.
#[derive(Debug)]
pub struct Encoded {
    pub body: Vec<u8>,
    pub coding: Coding,
}

impl Encoded {
    /// `body` compressed in `coding`, or as it is when shorter than [`MIN_COMPRESS_BYTES`] (or
    /// `coding` is identity). CPU work: call it on the blocking pool.
    ///
    /// # Errors
    /// [`AppError::Internal`] if the codec fails (see [`compress`]).
    pub fn new(coding: Coding, body: Vec<u8>) -> Result<Self, AppError> {
        if coding == Coding::Identity || body.len() < MIN_COMPRESS_BYTES {
            return Ok(Self {
                body,
                coding: Coding::Identity,
            });
        }
        let body = compress(coding, &body)
            .map_err(|e| AppError::Internal(format!("{} compression: {e}", coding.name())))?;
        Ok(Self { body, coding })
    }

    /// [`Encoded::new`] for a JSON answer with kept texts in it ([`Json::kept`]): in gzip or
    /// zstd from [`GZIP_LITERALS_FROM_BYTES`], each kept text's coding is made once, kept with
    /// the text and copied in ([`gzip::gzip_with_kept`]; for zstd a frame of its own, between
    /// frames of the bytes around it: RFC 8878 §3.1, a zstd stream is one or more frames, whose
    /// contents follow each other); anything else as [`Encoded::new`] codes it.
    ///
    /// # Errors
    /// As [`Encoded::new`].
    pub fn with_kept(coding: Coding, json: Json) -> Result<Self, AppError> {
        let Json { bytes: body, kept } = json;
        if kept.is_empty() || body.len() < GZIP_LITERALS_FROM_BYTES {
            return Self::new(coding, body);
        }
        let coded = match coding {
            Coding::Gzip => {
                let parts: Vec<(usize, usize, &[u8])> = kept
                    .iter()
                    .map(|s| {
                        let coded = s.text.derived(GZIP_FORM, gzip::kept_blocks);
                        (s.at, s.text.as_bytes().len(), coded)
                    })
                    .collect();
                Ok(gzip::gzip_with_kept(&body, &parts))
            }
            Coding::Zstd => zstd_with_kept(&body, &kept),
            _ => return Self::new(coding, body),
        };
        let body =
            coded.map_err(|e| AppError::Internal(format!("{} compression: {e}", coding.name())))?;
        Ok(Self { body, coding })
    }

    /// The answer with this body and these headers, marked with its coding.
    pub fn into_response(self, headers: impl axum::response::IntoResponseParts) -> Response {
        let coding = self.coding;
        let mut res = (headers, self.body).into_response();
        mark(res.headers_mut(), coding);
        res
    }
}

/// `Content-Encoding` for a coded answer, and `Vary: Accept-Encoding` for every answer of a
/// resource that negotiates.
pub fn mark(headers: &mut HeaderMap, coding: Coding) {
    if coding != Coding::Identity {
        headers.insert(
            header::CONTENT_ENCODING,
            HeaderValue::from_static(coding.name()),
        );
    }
    headers.append(header::VARY, HeaderValue::from_static("accept-encoding"));
}

/// The compressed static answers kept, by path and coding.
#[derive(Debug, Clone, Default)]
pub struct StaticCache(Arc<Mutex<HashMap<(String, Coding), Bytes>>>);

impl StaticCache {
    fn get(&self, key: &(String, Coding)) -> Option<Bytes> {
        self.0.lock().ok()?.get(key).cloned()
    }

    fn put(&self, key: (String, Coding), body: Bytes) {
        if let Ok(mut map) = self.0.lock() {
            if map.len() < STATIC_ENTRIES {
                map.insert(key, body);
            }
        }
    }
}

/// The route layer of the answers that are the same bytes each time (the page and its assets,
/// `/openapi.json`, `/docs`): a 200 of at least [`MIN_COMPRESS_BYTES`] not already coded is
/// compressed in the negotiated coding, once per path and coding, in the bounded work (so the
/// first request for it may be refused 503 when the server is saturated, as any other).
pub(crate) async fn statics(State(state): State<AppState>, req: Request, next: Next) -> Response {
    let coding = negotiate(req.headers());
    let path = req.uri().path().to_string();
    let res = next.run(req).await;
    if res.status() != StatusCode::OK || res.headers().contains_key(header::CONTENT_ENCODING) {
        return res;
    }
    let (mut parts, body) = res.into_parts();
    // These bodies are in memory already (embedded files, the document serialised once).
    let bytes = match body.collect().await {
        Ok(b) => b.to_bytes(),
        Err(e) => return AppError::Internal(format!("static answer: {e}")).into_response(),
    };
    parts.headers.remove(header::CONTENT_LENGTH);
    if coding == Coding::Identity || bytes.len() < MIN_COMPRESS_BYTES {
        if bytes.len() >= MIN_COMPRESS_BYTES {
            mark(&mut parts.headers, Coding::Identity);
        }
        return Response::from_parts(parts, Body::from(bytes));
    }
    let key = (path, coding);
    let coded = match state.statics.get(&key) {
        Some(c) => c,
        None => {
            let admission = match state.compute.admit() {
                Ok(a) => a,
                Err(e) => return e.into_response(),
            };
            let ran = state
                .compute
                // Kept once made: gzip with deflate's matches whatever the size (the OpenAPI
                // document is markup, which literals alone compress poorly).
                .run(&admission, move |_| encode(coding, &bytes, false))
                .await;
            let coded = match ran {
                Ok(Ok(c)) => Bytes::from(c),
                Ok(Err(e)) => {
                    return AppError::Internal(format!("{} compression: {e}", coding.name()))
                        .into_response()
                }
                Err(e) => return e.into_response(),
            };
            state.statics.put(key, coded.clone());
            coded
        }
    };
    mark(&mut parts.headers, coding);
    Response::from_parts(parts, Body::from(coded))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn small_bodies_stay_as_they_are() {
        let small = vec![b'a'; MIN_COMPRESS_BYTES - 1];
        let e = Encoded::new(Coding::Zstd, small.clone()).unwrap();
        assert_eq!((e.coding, e.body), (Coding::Identity, small));
        let e = Encoded::new(Coding::Zstd, vec![b'a'; MIN_COMPRESS_BYTES]).unwrap();
        assert_eq!(e.coding, Coding::Zstd);
    }

    /// A report's JSON with its kept texts marked: each span is its text, and in every coding
    /// the answer decodes (flate2's gzip, zstd's reference decoder across frames, brotli) to the
    /// JSON's bytes, on the first answer, when the kept codings are made, and on the ones after,
    /// which copy them; gzip stays one member.
    #[test]
    fn answers_with_kept_texts_decode_to_their_json() {
        use crate::spectral::synthetic::iso_profile;
        use crate::spectral::vehicle::preset;
        use crate::spectral::{analyze, AnalysisOptions, Model, Profile, Units};
        use std::io::Read;
        let z = iso_profile(8000, 0.25, 64e-6, 2.0, 32);
        let profile = Profile::uniform(vec![z], 0.25, 0.0, Units::M).unwrap();
        for vehicle in [Model::default(), preset("eom-full-car").unwrap()] {
            let report = analyze(&profile, &vehicle, &AnalysisOptions::default()).unwrap();
            for round in 0..2 {
                let json = crate::summary::to_json_kept(&report, &Default::default()).unwrap();
                assert!(json.bytes.len() >= GZIP_LITERALS_FROM_BYTES);
                // The grid and two spectra a speed (three with roll), of the default 3 speeds.
                assert!(json.kept.len() >= 9, "{} kept", json.kept.len());
                let mut end = 0;
                for span in &json.kept {
                    let t = span.text.as_bytes();
                    assert!(span.at >= end && t.len() >= crate::json_out::MIN_SPAN_BYTES);
                    assert!(json.bytes[span.at..span.at + t.len()] == *t);
                    end = span.at + t.len();
                }
                let plain = json.bytes.clone();
                for coding in [Coding::Gzip, Coding::Zstd, Coding::Br, Coding::Identity] {
                    let json = crate::summary::to_json_kept(&report, &Default::default()).unwrap();
                    let e = Encoded::with_kept(coding, json).unwrap();
                    assert_eq!(e.coding, coding);
                    let mut back = Vec::new();
                    match coding {
                        Coding::Gzip => {
                            let mut d = flate2::read::GzDecoder::new(&e.body[..]);
                            d.read_to_end(&mut back).unwrap();
                            assert!(d.into_inner().is_empty(), "one gzip member");
                        }
                        Coding::Zstd => back = zstd::stream::decode_all(&e.body[..]).unwrap(),
                        Coding::Br => {
                            brotli::Decompressor::new(&e.body[..], 4096)
                                .read_to_end(&mut back)
                                .unwrap();
                        }
                        Coding::Identity => back = e.body,
                    }
                    assert!(back == plain, "{round}: {coding:?} decodes to other bytes");
                }
            }
        }
    }
}
