//! Arbitrary bytes as a `multipart/form-data` body (boundary `FUZZ`) through the real router,
//! `POST /v1/analyses`, on one current-thread runtime made once.
//!
//! Input layout (so that a seed is a multipart body with two bytes in front):
//! * byte 0: the query string — see `QUERIES`;
//! * byte 1: how the body arrives: 0 = one frame, else frames of 1..=byte1 bytes;
//! * the rest: the body.
//!
//! Asserted: never a 5xx; every answer is JSON; a 200's JSON holds `null` only where the report
//! has an optional field (a NaN or an infinity is serialised as `null`).

#![no_main]

mod common;

use axum::body::Body;
use axum::http::{header, Request};
use http_body_util::BodyExt;
use libfuzzer_sys::fuzz_target;
use tower::ServiceExt;

const QUERIES: [&str; 8] = [
    "",
    "?spacing_m=0.25",
    "?spacing_m=0.1&units=mm",
    "?spacing_m=1&speeds_kmh=25.6,120",
    "?iri_segment_m=10&psd_segment_m=20",
    "?spacing_m=0.25&frequency_scale=log&frequency_points=50",
    "?vehicle=barbosa-2011&start_m=100&spacing_m=0.05",
    "?spacing_m=0.3",
];

fuzz_target!(|data: &[u8]| {
    let [query, split, body @ ..] = data else {
        return;
    };
    let f = common::fixture();
    let query = QUERIES[(query & 7) as usize];
    let req = Request::post(format!("/v1/analyses{query}"))
        .header(header::CONTENT_TYPE, "multipart/form-data; boundary=FUZZ")
        .body(Body::from_stream(futures_util::stream::iter(
            common::frames(body, *split),
        )))
        .expect("a request");
    let (status, bytes) = f.runtime.block_on(async {
        let res = f.router.clone().oneshot(req).await.expect("infallible");
        let status = res.status();
        let bytes = res
            .into_body()
            .collect()
            .await
            .expect("a response body")
            .to_bytes();
        (status, bytes)
    });
    let text = String::from_utf8_lossy(&bytes);
    assert!(!status.is_server_error(), "{status}: {text}");
    let json: serde_json::Value = serde_json::from_slice(&bytes)
        .unwrap_or_else(|e| panic!("{status}, not JSON ({e}): {text}"));
    if status.is_success() {
        if let Err(e) = common::check_json_nulls(&json, "", common::REPORT_NULLABLE)
            .and_then(|()| common::check_responses_json(&json["responses"]))
        {
            panic!("non-finite output: {e}");
        }
    }
});
