//! `Content-Encoding: gzip` request bodies, each held to the same body sent plain: every POST
//! resource, in every body form, answers a gzip body exactly as it answers the plain one (status,
//! content type, every byte; errors too); a body whose inflated size passes the limit (the
//! 100 MiB-of-zeros bomb, or a small stream) gets the plain body's 413; the compressed bytes are
//! held to the limit as well ([`limits`]); a corrupt stream is a 400 and an unknown coding a 415, each naming
//! `Content-Encoding` ([`errors`]). Over a real socket, the bomb leaves the server's peak RSS
//! within 32 MiB of what it was before (inflating it whole would take 100 MiB) ([`socket`]).

mod errors;
mod limits;
mod socket;

use crate::helpers::*;
use axum::body::{Body, Bytes, HttpBody};
use axum::http::{header, Request};
use flate2::write::GzEncoder;
use flate2::Compression;
use hyper::body::Frame;
use ridespec::http::{Settings, DEFAULT_BODY_LIMIT_BYTES};
use serde_json::{json, Value};
use std::convert::Infallible;
use std::io::Write;
use std::pin::Pin;
use std::task::{Context, Poll};

fn gzip(bytes: &[u8]) -> Vec<u8> {
    let mut e = GzEncoder::new(Vec::new(), Compression::default());
    e.write_all(bytes).unwrap();
    e.finish().unwrap()
}

/// A body of the frames an iterator makes, made as they are asked for (so a 100 MiB body needs
/// no 100 MiB), its length not declared.
struct Frames<I>(I);

impl<I: Iterator<Item = Bytes> + Unpin> HttpBody for Frames<I> {
    type Data = Bytes;
    type Error = Infallible;

    fn poll_frame(
        mut self: Pin<&mut Self>,
        _: &mut Context<'_>,
    ) -> Poll<Option<Result<Frame<Bytes>, Infallible>>> {
        Poll::Ready(self.0.next().map(|b| Ok(Frame::data(b))))
    }
}

/// How a body goes on the wire.
#[derive(Clone, Copy, Debug)]
enum Framing {
    /// In one piece, its (sent, so compressed) length declared.
    Declared,
    /// In frames of this many bytes, no length declared (as chunked transfer coding arrives).
    Frames(usize),
}

const FRAMINGS: [Framing; 3] = [Framing::Declared, Framing::Frames(7), Framing::Frames(4096)];

fn request(
    path: &str,
    content_type: &str,
    coding: Option<&str>,
    body: &[u8],
    framing: Framing,
) -> Request<Body> {
    let mut r = Request::post(path).header(header::CONTENT_TYPE, content_type);
    if let Some(c) = coding {
        r = r.header(header::CONTENT_ENCODING, c);
    }
    let body = match framing {
        Framing::Declared => {
            r = r.header(header::CONTENT_LENGTH, body.len());
            Body::from(body.to_vec())
        }
        Framing::Frames(n) => {
            let frames: Vec<Bytes> = body.chunks(n).map(Bytes::copy_from_slice).collect();
            Body::new(Frames(frames.into_iter()))
        }
    };
    r.body(body).unwrap()
}

/// Assert two answers the same: status, content type and the body, byte for byte.
fn assert_same(what: &str, got: &Reply, want: &Reply) {
    assert_eq!(
        got.status,
        want.status,
        "{what}: {}",
        String::from_utf8_lossy(&got.body)
    );
    assert_eq!(got.content_type(), want.content_type(), "{what}");
    if got.body != want.body {
        panic!(
            "{what}: the gzip body's answer differs from the plain body's\n gzip: {}\nplain: {}",
            String::from_utf8_lossy(&got.body[..got.body.len().min(400)]),
            String::from_utf8_lossy(&want.body[..want.body.len().min(400)]),
        );
    }
}

/// One request of each body form of each POST resource: (what, path, content type, body).
fn bodies() -> Vec<(&'static str, String, String, Vec<u8>)> {
    let analysis = json!({
        "profile": {"elevations": class_c(2000), "spacing_m": 0.1},
        "speeds_kmh": [25.6, 120],
        "iri": {"segment_length_m": 50}
    });
    let json = |v: &Value| serde_json::to_vec(v).unwrap();
    let bump = read("tests/fixtures/bump_profile_dx0.25_mm.csv");
    let (multipart_ct, multipart_body) = multipart(&[
        ("profile", Some("bump.csv"), &bump),
        ("options", None, br#"{"speeds_kmh": [80]}"#),
    ]);
    vec![
        (
            "analysis JSON",
            "/v1/analyses".into(),
            "application/json".into(),
            json(&analysis),
        ),
        (
            "CSV upload",
            "/v1/analyses?units=mm&speeds_kmh=80".into(),
            "text/csv".into(),
            bump.clone(),
        ),
        (
            "ERD upload",
            "/v1/analyses".into(),
            "text/plain".into(),
            read("tests/fixtures/sorel_profile_1_mm.erd"),
        ),
        (
            "OpenCRG (binary) octet-stream upload",
            "/v1/analyses?crg_v_m=-0.75,0.75".into(),
            "application/octet-stream".into(),
            read("tests/fixtures/belgian_block.crg"),
        ),
        (
            "multipart upload",
            "/v1/analyses?units=mm".into(),
            multipart_ct,
            multipart_body,
        ),
        (
            "chart of a CSV upload",
            "/v1/charts/psd?units=mm".into(),
            "text/csv".into(),
            bump,
        ),
        (
            "vehicle modes JSON",
            "/v1/vehicle/modes".into(),
            "application/json".into(),
            json(&json!({"vehicle": {"preset": "barbosa-2011"}})),
        ),
        (
            "vehicle response JSON",
            "/v1/vehicle/response".into(),
            "application/json".into(),
            json(&json!({"speeds_kmh": [80], "road": {"iso_class": "C"}})),
        ),
    ]
}

#[tokio::test]
async fn every_gzip_body_is_answered_as_the_same_body_plain() {
    let app = spawn_app();
    for (what, path, ct, body) in bodies() {
        let plain = app
            .send(request(&path, &ct, None, &body, Framing::Declared))
            .await;
        assert_eq!(
            plain.status,
            200,
            "{what} plain: {}",
            String::from_utf8_lossy(&plain.body)
        );
        let gz = gzip(&body);
        for framing in FRAMINGS {
            let got = app
                .send(request(&path, &ct, Some("gzip"), &gz, framing))
                .await;
            assert_same(&format!("{what}, gzip, {framing:?}"), &got, &plain);
        }
    }
    // A JSON report compared whole, as JSON too: the analysis really ran on the inflated body.
    let (what, path, ct, body) = bodies().swap_remove(0);
    let r = app
        .send(request(
            &path,
            &ct,
            Some("gzip"),
            &gzip(&body),
            Framing::Declared,
        ))
        .await;
    assert_eq!(r.json()["profile"]["samples"], 2000, "{what}");
}

#[tokio::test]
async fn a_stream_of_several_members_is_read_whole() {
    // RFC 1952 §2.2: a gzip stream is a series of members (`cat a.gz b.gz`, pigz, a client that
    // gzips as it goes); the body is all of them, one after another.
    let app = spawn_app();
    for (what, path, ct, body) in bodies() {
        let plain = app
            .send(request(&path, &ct, None, &body, Framing::Declared))
            .await;
        let third = body.len() / 3;
        let members = [
            gzip(&body[..third]),
            gzip(b""),
            gzip(&body[third..2 * third]),
            gzip(&body[2 * third..]),
        ]
        .concat();
        for framing in FRAMINGS {
            let got = app
                .send(request(&path, &ct, Some("gzip"), &members, framing))
                .await;
            assert_same(
                &format!("{what} in four members, {framing:?}"),
                &got,
                &plain,
            );
        }
    }
}

#[tokio::test]
async fn the_coding_is_read_case_blind_with_x_gzip_and_identity() {
    let app = spawn_app();
    let (_, path, ct, body) = bodies().swap_remove(1);
    let plain = app
        .send(request(&path, &ct, None, &body, Framing::Declared))
        .await;
    for coding in ["GZIP", "x-gzip", " gzip ", "identity, gzip"] {
        let got = app
            .send(request(
                &path,
                &ct,
                Some(coding),
                &gzip(&body),
                Framing::Declared,
            ))
            .await;
        assert_same(&format!("Content-Encoding: {coding:?}"), &got, &plain);
    }
    for coding in ["identity", "Identity", ""] {
        let got = app
            .send(request(&path, &ct, Some(coding), &body, Framing::Declared))
            .await;
        assert_same(
            &format!("Content-Encoding: {coding:?}, plain body"),
            &got,
            &plain,
        );
    }
}

#[tokio::test]
async fn a_bad_body_gzipped_is_the_same_problem_as_plain() {
    let app = spawn_app();
    let cases: [(&str, &str, &str, &[u8]); 5] = [
        (
            "truncated JSON",
            "/v1/analyses",
            "application/json",
            br#"{"profile": {"elevations": [1, 2"#,
        ),
        (
            "zero spacing",
            "/v1/analyses",
            "application/json",
            br#"{"profile": {"elevations": [1, 2, 3], "spacing_m": 0}}"#,
        ),
        (
            "a word in a CSV",
            "/v1/analyses?spacing_m=0.1",
            "text/csv",
            b"0.1\n0.2\nabc\n",
        ),
        (
            "broken multipart",
            "/v1/analyses",
            "multipart/form-data; boundary=X",
            b"--X\r\nnot a part",
        ),
        ("XML", "/v1/vehicle/modes", "application/xml", b"<vehicle/>"),
    ];
    for (what, path, ct, body) in cases {
        let plain = app
            .send(request(path, ct, None, body, Framing::Declared))
            .await;
        assert!(plain.status.is_client_error(), "{what}: {}", plain.status);
        plain.problem(plain.status.as_u16());
        let got = app
            .send(request(
                path,
                ct,
                Some("gzip"),
                &gzip(body),
                Framing::Frames(5),
            ))
            .await;
        assert_same(what, &got, &plain);
    }
}

/// What the bombs inflate to: 100 MiB.
const BOMB_INFLATED: usize = 100 << 20;

/// [`BOMB_INFLATED`] bytes of `byte`, gzipped (about 100 KB), made a MiB at a time.
fn bomb_of(byte: u8) -> Vec<u8> {
    let mut e = GzEncoder::new(Vec::new(), Compression::best());
    let mib = vec![byte; 1 << 20];
    for _ in 0..BOMB_INFLATED >> 20 {
        e.write_all(&mib).unwrap();
    }
    let bomb = e.finish().unwrap();
    assert!(bomb.len() < 200 << 10, "{} bytes", bomb.len());
    bomb
}
