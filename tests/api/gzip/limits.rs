//! The body limit on the inflated bytes and on the compressed ones: the bomb, a small body that
//! inflates past the limit, and a stream that inflates to nothing.

use super::*;

/// The bomb inflated, sent plain: 100 MiB of zeros made a frame at a time, never held.
fn zeros_plain(path: &str, content_type: &str) -> Request<Body> {
    static ZEROS: [u8; 64 << 10] = [0; 64 << 10];
    let frames = (0..BOMB_INFLATED / ZEROS.len()).map(|_| Bytes::from_static(&ZEROS));
    Request::post(path)
        .header(header::CONTENT_TYPE, content_type)
        .body(Body::new(Frames(frames)))
        .unwrap()
}

#[tokio::test]
async fn a_gzip_bomb_is_the_413_of_the_same_zeros_plain() {
    let app = spawn_app();
    let bomb = bomb_of(0);
    assert!(bomb.len() < DEFAULT_BODY_LIMIT_BYTES && BOMB_INFLATED > DEFAULT_BODY_LIMIT_BYTES);
    // JSON bodies are read whole, so the zeros reach the limit: 413.
    for path in ["/v1/analyses", "/v1/vehicle/modes", "/v1/charts/psd"] {
        let plain = app.send(zeros_plain(path, "application/json")).await;
        let p = plain.problem(413);
        assert_eq!(p["type"], "urn:ridespec:problem:body-too-large");
        assert_eq!(
            p["detail"],
            format!(
                "the body limit is {DEFAULT_BODY_LIMIT_BYTES} bytes (RIDESPEC_BODY_LIMIT_BYTES)"
            )
        );
        for framing in [Framing::Declared, Framing::Frames(1 << 10)] {
            let got = app
                .send(request(
                    path,
                    "application/json",
                    Some("gzip"),
                    &bomb,
                    framing,
                ))
                .await;
            assert_same(&format!("bomb to {path}, {framing:?}"), &got, &plain);
        }
    }
    // An upload is parsed as it streams, so zeros are refused as a line too long, early: the same
    // 422 either way.
    let plain = app
        .send(zeros_plain("/v1/analyses?spacing_m=0.1", "text/csv"))
        .await;
    plain.problem(422);
    let got = app
        .send(request(
            "/v1/analyses?spacing_m=0.1",
            "text/csv",
            Some("gzip"),
            &bomb,
            Framing::Declared,
        ))
        .await;
    assert_same("bomb as text/csv", &got, &plain);
}

#[tokio::test]
async fn a_small_gzip_body_inflating_past_the_limit_is_413_in_every_form() {
    const LIMIT: usize = 100_000;
    let app = spawn_app_with(Settings {
        body_limit_bytes: LIMIT,
        ..Settings::default()
    });
    // Each body is valid, and padded (blanks, blank lines) to 1 MB, which gzip makes almost nothing.
    let pad = vec![b'\n'; 1_000_000];
    let bump = read("tests/fixtures/bump_profile_dx0.25_mm.csv");
    let csv = [bump.as_slice(), &pad].concat();
    let json = [
        br#"{"profile": {"elevations": [0, 1, 2, 3], "spacing_m": 1}"#.as_slice(),
        &pad,
        b"}",
    ]
    .concat();
    let (multipart_ct, multipart_body) = multipart(&[("profile", Some("p.csv"), &csv)]);
    let cases = [
        ("JSON", "/v1/analyses", "application/json", json.clone()),
        (
            "vehicle JSON",
            "/v1/vehicle/modes",
            "application/json",
            json,
        ),
        ("CSV", "/v1/analyses?units=mm", "text/csv", csv.clone()),
        (
            "octet-stream",
            "/v1/analyses?units=mm",
            "application/octet-stream",
            csv,
        ),
        (
            "multipart",
            "/v1/analyses?units=mm",
            multipart_ct.as_str(),
            multipart_body,
        ),
    ];
    for (what, path, ct, body) in cases {
        let gz = gzip(&body);
        assert!(
            gz.len() < LIMIT && body.len() > LIMIT,
            "{what}: {} -> {}",
            body.len(),
            gz.len()
        );
        // The reference: the same body plain, streamed, refused at the limit.
        let plain = app
            .send(request(path, ct, None, &body, Framing::Frames(8192)))
            .await;
        plain.problem(413);
        for framing in FRAMINGS {
            let got = app
                .send(request(path, ct, Some("gzip"), &gz, framing))
                .await;
            assert_same(&format!("{what}, {framing:?}"), &got, &plain);
        }
    }
}

/// `n` empty gzip members, one after another: a valid gzip stream of 20 n bytes that inflates to
/// nothing.
fn empty_members(n: usize) -> Vec<u8> {
    let one = gzip(b"");
    assert_eq!(one.len(), 20);
    one.repeat(n)
}

#[tokio::test]
async fn the_compressed_bytes_are_held_to_the_limit_too() {
    const LIMIT: usize = 10_000;
    let stream = empty_members(1_000);
    assert!(stream.len() > LIMIT);
    let path = "/v1/vehicle/modes";
    // The reference: the stream is good, and inflates to the empty body (the default vehicle).
    let roomy = spawn_app_with(Settings {
        body_limit_bytes: 100_000,
        ..Settings::default()
    });
    let plain = roomy
        .send(request(
            path,
            "application/json",
            None,
            b"",
            Framing::Declared,
        ))
        .await;
    assert_eq!(plain.status, 200);
    let got = roomy
        .send(request(
            path,
            "application/json",
            Some("gzip"),
            &stream,
            Framing::Frames(500),
        ))
        .await;
    assert_same("empty members within the limit", &got, &plain);
    // Under a limit it passes, it is refused, declared or not, though it would inflate to nothing.
    let app = spawn_app_with(Settings {
        body_limit_bytes: LIMIT,
        ..Settings::default()
    });
    let over = app
        .send(request(
            path,
            "application/json",
            None,
            &vec![b' '; LIMIT + 1],
            Framing::Frames(500),
        ))
        .await;
    over.problem(413);
    for framing in FRAMINGS {
        let got = app
            .send(request(
                path,
                "application/json",
                Some("gzip"),
                &stream,
                framing,
            ))
            .await;
        assert_same(
            &format!("empty members over the limit, {framing:?}"),
            &got,
            &over,
        );
    }
}
