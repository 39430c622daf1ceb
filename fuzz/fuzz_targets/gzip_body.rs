//! `Content-Encoding: gzip` bodies through the real router (`ridespec::http::app`, body limit
//! 1 MiB, `max_samples` 20 000), driven by `tower::ServiceExt::oneshot` on one current-thread
//! runtime made once.
//!
//! Input layout (so that a seed is a body with three bytes in front):
//! * byte 0: bits 0-2 the resource and body form — see `FORMS`; bits 3-4 what is sent:
//!   0 = the rest as it is, as the gzip stream (arbitrary, mostly corrupt streams);
//!   1 = the rest gzipped here (a valid stream), and its answer compared with the rest sent plain;
//!   2 = the rest gzipped, then one byte of the stream changed (at byte 2's share of its length);
//!   3 = the rest gzipped, then the stream cut (at byte 2's share of its length);
//! * byte 1: how the body arrives: 0 = one frame, else frames of 1..=byte1 bytes;
//! * byte 2: the position for modes 2 and 3;
//! * the rest: the body.
//!
//! Asserted: never a 5xx; every error is an `application/problem+json` document; a valid gzip
//! stream is answered exactly as the same body plain (status, content type, every byte).

#![no_main]

mod common;

use axum::body::{Body, Bytes};
use axum::http::{header, Request, StatusCode};
use flate2::write::GzEncoder;
use flate2::Compression;
use http_body_util::BodyExt;
use libfuzzer_sys::fuzz_target;
use std::io::Write;
use tower::ServiceExt;

/// (path, content type)
const FORMS: [(&str, &str); 8] = [
    ("/v1/analyses", "application/json"),
    ("/v1/analyses?spacing_m=0.25", "text/csv"),
    ("/v1/analyses?spacing_m=0.25", "application/octet-stream"),
    (
        "/v1/analyses?spacing_m=0.25",
        "multipart/form-data; boundary=FUZZ",
    ),
    ("/v1/vehicle/modes", "application/json"),
    ("/v1/vehicle/response", "application/json"),
    ("/v1/charts/psd?spacing_m=0.25", "text/csv"),
    ("/v1/charts/iri", "application/json"),
];

fn gzip(bytes: &[u8]) -> Vec<u8> {
    let mut e = GzEncoder::new(Vec::new(), Compression::fast());
    e.write_all(bytes).expect("writes to a Vec");
    e.finish().expect("writes to a Vec")
}

/// The status, content type and body of `body` sent to `form`, with `Content-Encoding: gzip` or
/// without.
fn send(
    form: (&str, &str),
    coding: Option<&str>,
    body: &[u8],
    split: u8,
) -> (StatusCode, String, Bytes) {
    let f = common::fixture();
    let frames = common::frames(body, split);
    let mut req = Request::post(form.0).header(header::CONTENT_TYPE, form.1);
    if let Some(c) = coding {
        req = req.header(header::CONTENT_ENCODING, c);
    }
    let req = req
        .body(Body::from_stream(futures_util::stream::iter(frames)))
        .expect("a request");
    f.runtime.block_on(async {
        let res = f.router.clone().oneshot(req).await.expect("infallible");
        let status = res.status();
        let content_type = res
            .headers()
            .get(header::CONTENT_TYPE)
            .and_then(|v| v.to_str().ok())
            .unwrap_or("")
            .to_string();
        let bytes = res
            .into_body()
            .collect()
            .await
            .expect("a response body")
            .to_bytes();
        (status, content_type, bytes)
    })
}

fuzz_target!(|data: &[u8]| {
    let [select, split, at, body @ ..] = data else {
        return;
    };
    let form = FORMS[(select & 7) as usize];
    let mode = (select >> 3) & 3;
    let position = |len: usize| len * *at as usize / 256;
    let stream = match mode {
        0 => body.to_vec(),
        1 => gzip(body),
        2 => {
            let mut s = gzip(body);
            let i = position(s.len());
            s[i] ^= 0xA5;
            s
        }
        _ => {
            let s = gzip(body);
            s[..position(s.len())].to_vec()
        }
    };
    let (status, content_type, bytes) = send(form, Some("gzip"), &stream, *split);
    let text = String::from_utf8_lossy(&bytes);
    assert!(!status.is_server_error(), "{status}: {text}");
    if !status.is_success() {
        assert_eq!(content_type, "application/problem+json", "{status}: {text}");
        let problem: serde_json::Value = serde_json::from_slice(&bytes)
            .unwrap_or_else(|e| panic!("{status}, not JSON ({e}): {text}"));
        assert_eq!(problem["status"], status.as_u16(), "{text}");
    }
    if mode == 1 {
        let plain = send(form, None, body, *split);
        assert_eq!(
            (status, content_type.as_str(), &bytes),
            (plain.0, plain.1.as_str(), &plain.2),
            "the gzip body's answer differs from the plain body's ({})",
            String::from_utf8_lossy(&plain.2)
        );
    }
});
