//! Arbitrary bytes as `Accept-Encoding` header values (split at each 0xff byte into several
//! headers) through [`negotiate`], and the chosen coding through [`Encoded::new`].
//!
//! Asserted: no panic; the same header negotiated twice gives the same coding (no hidden state);
//! a coding other than identity is named in the header (as itself, `x-gzip` for gzip, or `*`);
//! the encoded body of a coding decodes back to the bytes given.

#![no_main]

use axum::http::{header, HeaderMap, HeaderValue};
use libfuzzer_sys::fuzz_target;
use ridespec::http::compress::{negotiate, Coding, Encoded};
use std::io::Read;

fuzz_target!(|data: &[u8]| {
    let mut headers = HeaderMap::new();
    for part in data.split(|b| *b == 0xff) {
        if let Ok(v) = HeaderValue::from_bytes(part) {
            headers.append(header::ACCEPT_ENCODING, v);
        }
    }
    let coding = negotiate(&headers);
    assert_eq!(coding, negotiate(&headers));
    let text: String = headers
        .get_all(header::ACCEPT_ENCODING)
        .iter()
        .map(|v| String::from_utf8_lossy(v.as_bytes()).to_ascii_lowercase())
        .collect::<Vec<_>>()
        .join(",");
    match coding {
        Coding::Identity => {}
        Coding::Gzip => assert!(text.contains("gzip") || text.contains('*'), "{text}"),
        c => assert!(text.contains(c.name()) || text.contains('*'), "{text}"),
    }
    let body = [data, data, data].concat().repeat(8);
    let e = Encoded::new(coding, body.clone()).unwrap();
    let mut back = Vec::new();
    match e.coding {
        Coding::Identity => back = e.body,
        Coding::Gzip => {
            flate2::read::MultiGzDecoder::new(&e.body[..])
                .read_to_end(&mut back)
                .unwrap();
        }
        Coding::Br => {
            brotli::Decompressor::new(&e.body[..], 4096)
                .read_to_end(&mut back)
                .unwrap();
        }
        Coding::Zstd => back = zstd::stream::decode_all(&e.body[..]).unwrap(),
    }
    assert!(back == body);
});
