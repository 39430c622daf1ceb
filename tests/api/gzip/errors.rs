//! Bodies that are not gzip streams, and codings that are not gzip.

use super::*;
use ridespec::http::ApiTokens;

/// The ways a gzip stream can be broken, each applied to `body` gzipped.
fn corruptions(body: &[u8]) -> Vec<(&'static str, Vec<u8>)> {
    let good = gzip(body);
    // The first block's type (bits 1-2 of the byte after the 10-byte header) set to 3, reserved.
    let mut bad_block = good.clone();
    bad_block[10] |= 0x06;
    let mut bad_crc = good.clone();
    let crc = bad_crc.len() - 8;
    bad_crc[crc] ^= 1;
    let mut bad_length = good.clone();
    let isize = bad_length.len() - 4;
    bad_length[isize] ^= 1;
    vec![
        ("not gzip at all", body.to_vec()),
        (
            "a bad magic number",
            [b"\x1f\x8c".as_slice(), &good[2..]].concat(),
        ),
        ("a reserved block type", bad_block),
        ("cut in the middle", good[..good.len() / 2].to_vec()),
        ("cut before its trailer", good[..good.len() - 8].to_vec()),
        ("a wrong CRC", bad_crc),
        ("a wrong length", bad_length),
        (
            "bytes after the stream",
            [good.as_slice(), b"trailing"].concat(),
        ),
    ]
}

#[tokio::test]
async fn a_corrupt_gzip_stream_is_a_400_naming_content_encoding() {
    let app = spawn_app();
    let forms = bodies();
    let mut wrong = Vec::new();
    for (form, path, ct, body) in &forms {
        for (what, corrupt) in corruptions(body) {
            for framing in [Framing::Declared, Framing::Frames(100)] {
                let r = app
                    .send(request(path, ct, Some("gzip"), &corrupt, framing))
                    .await;
                let case = format!("{form}, {what}, {framing:?}");
                if r.status != 400 {
                    wrong.push(format!("{case}: {}", r.status));
                    continue;
                }
                let p = r.problem(400);
                assert_eq!(
                    p["type"], "urn:ridespec:problem:corrupt-content-encoding",
                    "{case}: {p}"
                );
                assert_eq!(p["field"], "content-encoding", "{case}: {p}");
                assert_eq!(p["value"], "gzip", "{case}: {p}");
                let detail = p["detail"].as_str().unwrap();
                assert!(
                    detail.starts_with("Content-Encoding: gzip, but"),
                    "{case}: {p}"
                );
            }
        }
    }
    assert!(wrong.is_empty(), "not a 400:\n{}", wrong.join("\n"));
    // And the service goes on.
    let (_, path, ct, body) = &forms[1];
    let r = app
        .send(request(
            path,
            ct,
            Some("gzip"),
            &gzip(body),
            Framing::Declared,
        ))
        .await;
    assert_eq!(r.status, 200);
}

#[tokio::test]
async fn an_unknown_coding_is_a_415_naming_the_header_and_its_value() {
    let app = spawn_app();
    let body = read("tests/fixtures/bump_profile_dx0.25_mm.csv");
    let routes = [
        ("/v1/analyses?units=mm", "text/csv"),
        ("/v1/analyses", "application/json"),
        ("/v1/charts/psd?units=mm", "text/csv"),
        ("/v1/vehicle/modes", "application/json"),
        ("/v1/vehicle/response", "application/json"),
    ];
    for coding in [
        "br",
        "deflate",
        "zstd",
        "compress",
        "gzip, gzip",
        "gzip, br",
        "x-custom",
    ] {
        for (path, ct) in routes {
            let r = app
                .send(request(
                    path,
                    ct,
                    Some(coding),
                    &gzip(&body),
                    Framing::Declared,
                ))
                .await;
            let p = r.problem(415);
            assert_eq!(
                p["type"], "urn:ridespec:problem:unsupported-content-encoding",
                "{p}"
            );
            assert_eq!(p["field"], "content-encoding", "{coding} to {path}: {p}");
            assert_eq!(p["value"], coding, "{p}");
            assert_eq!(
                r.headers[header::ACCEPT_ENCODING],
                "gzip",
                "{coding} to {path}"
            );
        }
    }
    // Behind the tokens: without one, 401 whatever the coding; an unknown path stays a 404.
    let guarded = spawn_app_with(Settings {
        api_tokens: ApiTokens::new(["t0ken"]),
        ..Settings::default()
    });
    let r = guarded
        .send(request(
            "/v1/vehicle/modes",
            "application/json",
            Some("br"),
            b"{}",
            Framing::Declared,
        ))
        .await;
    r.problem(401);
    let r = app
        .send(request(
            "/v2/analyses",
            "application/json",
            Some("br"),
            b"{}",
            Framing::Declared,
        ))
        .await;
    r.problem(404);
}
