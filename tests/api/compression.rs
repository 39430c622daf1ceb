//! Compressed answers (`Accept-Encoding`): each coding decompresses, by that coding's reference
//! decoder (flate2, brotli, zstd), to exactly the bytes of the answer without coding, for the
//! report, a CSV table, an SVG chart, the vehicle's response, the page and its assets and the
//! OpenAPI document; the coding follows the client's q-values (zstd, br, gzip in that order
//! where equal); `Vary: Accept-Encoding` is on every answer of these resources; problems, health,
//! readiness, metrics and other small answers go out as they are. Under a compressed load that
//! saturates the workers, `/healthz`, `/readyz` and `/metrics` are answered, and the compressed
//! requests get only 200 or 503 + Retry-After.

use crate::helpers::*;
use axum::body::Body;
use axum::http::{header, Request};
use ridespec::http::compress::MIN_COMPRESS_BYTES;
use ridespec::http::{app_with_state, AppState, Settings};
use std::io::Read;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

const SOREL: &str = "examples/profiles/sorel_profile_1.txt";
const CLASS_C: &str = "examples/profiles/synthetic_class_c.csv";

/// `body` decoded from `coding` by that coding's own reference decoder.
fn decode(coding: &str, body: &[u8]) -> Vec<u8> {
    let mut out = Vec::new();
    match coding {
        "gzip" => {
            flate2::read::MultiGzDecoder::new(body)
                .read_to_end(&mut out)
                .unwrap();
        }
        "br" => {
            brotli::Decompressor::new(body, 4096)
                .read_to_end(&mut out)
                .unwrap();
        }
        "zstd" => out = zstd::stream::decode_all(body).unwrap(),
        other => panic!("no decoder for {other}"),
    }
    out
}

/// A request, as a function of its `Accept-Encoding` (None: no such header).
type MakeRequest<'a> = &'a dyn Fn(Option<&str>) -> Request<Body>;

/// A resource to test, by name, and how to ask it.
type Case<'a> = (
    &'static str,
    Box<dyn Fn(Option<&str>) -> Request<Body> + 'a>,
);

fn post(path: &str, content_type: &str, body: &[u8], accept: Option<&str>) -> Request<Body> {
    let mut r = Request::post(path).header(header::CONTENT_TYPE, content_type);
    if let Some(a) = accept {
        r = r.header(header::ACCEPT, a);
    }
    r.body(Body::from(body.to_vec())).unwrap()
}

fn with_encoding(mut req: Request<Body>, encoding: Option<&str>) -> Request<Body> {
    if let Some(e) = encoding {
        req.headers_mut()
            .insert(header::ACCEPT_ENCODING, e.parse().unwrap());
    }
    req
}

fn vary(r: &Reply) -> Vec<String> {
    r.headers
        .get_all(header::VARY)
        .iter()
        .map(|v| v.to_str().unwrap().to_ascii_lowercase())
        .collect()
}

/// The answer with no `Accept-Encoding`, then with each coding alone: the same status, type
/// and, decoded, the same bytes; the coding named in `Content-Encoding`; `Vary` on each.
async fn assert_each_coding_gives_the_same_bytes(app: &TestApp, what: &str, make: MakeRequest<'_>) {
    let plain = app.send(make(None)).await;
    assert_eq!(
        plain.status,
        200,
        "{what}: {}",
        String::from_utf8_lossy(&plain.body)
    );
    assert!(
        plain.body.len() >= MIN_COMPRESS_BYTES,
        "{what}: {} bytes, too small to test",
        plain.body.len()
    );
    assert_eq!(plain.headers.get(header::CONTENT_ENCODING), None, "{what}");
    assert!(vary(&plain).contains(&"accept-encoding".into()), "{what}");
    for coding in ["zstd", "br", "gzip"] {
        let r = app.send(with_encoding(make(None), Some(coding))).await;
        assert_eq!(r.status, 200, "{what} {coding}");
        assert_eq!(r.headers[header::CONTENT_ENCODING], coding, "{what}");
        assert_eq!(r.content_type(), plain.content_type(), "{what} {coding}");
        assert!(
            vary(&r).contains(&"accept-encoding".into()),
            "{what} {coding}"
        );
        assert!(
            r.body.len() < plain.body.len(),
            "{what} {coding}: {} bytes from {}",
            r.body.len(),
            plain.body.len()
        );
        let decoded = decode(coding, &r.body);
        assert!(
            decoded == plain.body,
            "{what} {coding}: other bytes once decoded"
        );
    }
}

#[tokio::test]
async fn each_coding_decodes_to_the_bytes_of_the_answer_without_coding() {
    let app = spawn_app();
    let sorel = read(SOREL);
    let cases: Vec<Case> = vec![
        (
            "the report",
            Box::new(|_| post("/v1/analyses", "text/csv", &sorel, None)),
        ),
        (
            "a CSV table",
            Box::new(|_| {
                post(
                    "/v1/analyses?table=psd",
                    "text/csv",
                    &sorel,
                    Some("text/csv"),
                )
            }),
        ),
        (
            "an SVG chart",
            Box::new(|_| post("/v1/charts/psd", "text/csv", &sorel, None)),
        ),
        (
            "the vehicle's response",
            Box::new(|_| {
                post(
                    "/v1/vehicle/response",
                    "application/json",
                    br#"{"speeds_kmh": [50, 100], "road": {"iso_class": "C"}}"#,
                    None,
                )
            }),
        ),
        (
            "the page",
            Box::new(|_| Request::get("/").body(Body::empty()).unwrap()),
        ),
        (
            "the page's script",
            Box::new(|_| Request::get("/page/app.js").body(Body::empty()).unwrap()),
        ),
        (
            "the OpenAPI document",
            Box::new(|_| Request::get("/openapi.json").body(Body::empty()).unwrap()),
        ),
    ];
    for (what, make) in &cases {
        assert_each_coding_gives_the_same_bytes(&app, what, make.as_ref()).await;
        // Twice: a static answer comes from what was kept the first time.
        if what.starts_with("the page") || what.contains("OpenAPI") {
            assert_each_coding_gives_the_same_bytes(&app, what, make.as_ref()).await;
        }
    }
}

#[tokio::test]
async fn the_coding_follows_the_clients_q_values() {
    let app = spawn_app();
    let sorel = read(SOREL);
    for (accept, want) in [
        (None, None),
        (Some(""), None),
        (Some("gzip, deflate"), Some("gzip")),
        (Some("gzip, deflate, br"), Some("br")),
        (Some("gzip, deflate, br, zstd"), Some("zstd")),
        (Some("br;q=0.9, gzip"), Some("gzip")),
        (Some("zstd;q=0.5, br;q=0.5, gzip;q=0.4"), Some("zstd")),
        (Some("*"), Some("zstd")),
        (Some("*;q=0.5, zstd;q=0"), Some("br")),
        (Some("deflate"), None),
        (Some("gzip;q=0"), None),
        (Some("gzip;q=0.5, identity"), None),
        (Some("identity;q=0"), None),
        (Some("*;q=0"), None),
        (Some("gzip, identity;q=0"), Some("gzip")),
    ] {
        let req = with_encoding(post("/v1/analyses", "text/csv", &sorel, None), accept);
        let r = app.send(req).await;
        assert_eq!(r.status, 200, "{accept:?}");
        assert_eq!(
            r.headers
                .get(header::CONTENT_ENCODING)
                .map(|v| v.to_str().unwrap()),
            want,
            "{accept:?}"
        );
        assert!(vary(&r).contains(&"accept-encoding".into()), "{accept:?}");
    }
}

/// gzip is literals only from `GZIP_LITERALS_FROM_BYTES` (the report: its bytes are the
/// literal-only coder's), deflate at `GZIP_LEVEL` below it (a chart: flate2's bytes at that
/// level) and for the static answers whatever their size (the OpenAPI document).
#[tokio::test]
async fn gzip_codes_a_large_answer_as_literals_and_markup_with_matches() {
    use ridespec::http::compress::{gzip, GZIP_LEVEL, GZIP_LITERALS_FROM_BYTES};
    use std::io::Write;
    let app = spawn_app();
    let sorel = read(SOREL);
    let deflated = |body: &[u8]| {
        let mut e = flate2::write::GzEncoder::new(Vec::new(), flate2::Compression::new(GZIP_LEVEL));
        e.write_all(body).unwrap();
        e.finish().unwrap()
    };
    let report = || post("/v1/analyses", "text/csv", &sorel, None);
    let chart = || post("/v1/charts/psd", "text/csv", &sorel, None);
    let openapi = || Request::get("/openapi.json").body(Body::empty()).unwrap();
    for (what, make, literals) in [
        ("the report", &report as &dyn Fn() -> Request<Body>, true),
        ("an SVG chart", &chart, false),
        ("the OpenAPI document", &openapi, false),
    ] {
        let plain = app.send(make()).await.body;
        let coded = app.send(with_encoding(make(), Some("gzip"))).await.body;
        assert_eq!(
            plain.len() >= GZIP_LITERALS_FROM_BYTES,
            literals || what.contains("OpenAPI"),
            "{what}: {} bytes",
            plain.len()
        );
        let want = if literals {
            let kept = kept_in(&plain);
            let parts: Vec<_> = kept.iter().map(|(at, n, c)| (*at, *n, &c[..])).collect();
            gzip::gzip_with_kept(&plain, &parts)
        } else {
            deflated(&plain)
        };
        assert!(coded == want, "{what}: not the bytes of its gzip coder");
    }
}

/// Where the default car's kept texts (its grid and spectra at the default speeds, the same for
/// every road) lie in `report`, with their literal blocks: found by searching for the texts of
/// a report of another road, made here.
fn kept_in(report: &[u8]) -> Vec<(usize, usize, Box<[u8]>)> {
    use ridespec::http::compress::gzip;
    use ridespec::spectral::synthetic::iso_profile;
    use ridespec::spectral::{analyze, AnalysisOptions, Model, Profile, Units};
    let z = iso_profile(4000, 0.25, 64e-6, 2.0, 7);
    let profile = Profile::uniform(vec![z], 0.25, 0.0, Units::M).unwrap();
    let other = analyze(&profile, &Model::default(), &AnalysisOptions::default()).unwrap();
    let json = ridespec::summary::to_json_kept(&other, &Default::default()).unwrap();
    assert!(
        json.kept.len() >= 9,
        "the grid and two spectra at each of 3 speeds"
    );
    let mut kept = Vec::new();
    let mut from = 0;
    for span in &json.kept {
        let text = span.text.as_bytes();
        let at = from
            + memchr::memmem::find(&report[from..], text)
                .unwrap_or_else(|| panic!("a kept text of {} bytes not in the report", text.len()));
        kept.push((at, text.len(), gzip::kept_blocks(text)));
        from = at + text.len();
    }
    kept
}

#[tokio::test]
async fn problems_health_and_small_answers_go_out_as_they_are() {
    let app = spawn_app();
    let all = Some("gzip, deflate, br, zstd");
    // A problem document (a 422 naming the field).
    let r = app
        .send(with_encoding(
            post(
                "/v1/analyses",
                "text/csv",
                b"station,elevation\n0,1\n",
                None,
            ),
            all,
        ))
        .await;
    assert!(r.status.is_client_error(), "{}", r.status);
    assert_eq!(r.content_type(), "application/problem+json");
    assert_eq!(r.headers.get(header::CONTENT_ENCODING), None);
    assert!(!vary(&r).contains(&"accept-encoding".into()));
    // Health, readiness, metrics (the metrics text is over 1 KiB once requests were counted:
    // kept as it is whatever its size, a scraper's probe is no place for CPU work).
    for path in ["/healthz", "/readyz", "/metrics", "/v1/iso8608/classes"] {
        let r = app
            .send(with_encoding(
                Request::get(path).body(Body::empty()).unwrap(),
                all,
            ))
            .await;
        assert_eq!(r.status, 200, "{path}");
        assert_eq!(r.headers.get(header::CONTENT_ENCODING), None, "{path}");
    }
}

/// One worker and a queue of one: a few concurrent compressed analyses of the 20 k-sample
/// profile saturate it. While they run, the probes answer; each analysis is a 200 whose body
/// decodes to the plain answer's bytes, or a 503 with Retry-After; and some were shed.
#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn probes_answer_while_compressed_work_saturates_the_workers() {
    let settings = Settings {
        workers: 1,
        queue: 1,
        ..Settings::default()
    };
    let state = AppState::new(&settings);
    let app = Arc::new(TestApp::from_router(app_with_state(
        &settings,
        state.clone(),
    )));
    let csv = Arc::new(read(CLASS_C));
    let path = "/v1/analyses?units=mm";
    let plain = app.send(post(path, "text/csv", &csv, None)).await;
    assert_eq!(plain.status, 200);
    let plain = Arc::new(plain.body);

    let done = Arc::new(AtomicBool::new(false));
    let mut load = Vec::new();
    for i in 0..6 {
        let (app, csv, plain) = (app.clone(), csv.clone(), plain.clone());
        let coding = ["zstd", "br", "gzip"][i % 3];
        load.push(tokio::spawn(async move {
            let mut statuses = Vec::new();
            for _ in 0..3 {
                let req = with_encoding(post(path, "text/csv", &csv, None), Some(coding));
                let r = app.send(req).await;
                match r.status.as_u16() {
                    200 => {
                        assert_eq!(r.headers[header::CONTENT_ENCODING], coding);
                        assert!(decode(coding, &r.body) == *plain, "{coding}: other bytes");
                    }
                    503 => {
                        assert!(r.headers.contains_key(header::RETRY_AFTER));
                        r.problem(503);
                    }
                    s => panic!("{coding}: {s} {}", String::from_utf8_lossy(&r.body)),
                }
                statuses.push(r.status.as_u16());
            }
            statuses
        }));
    }
    let probes = {
        let (app, state, done) = (app.clone(), state.clone(), done.clone());
        tokio::spawn(async move {
            let mut answered_saturated = 0;
            while !done.load(Ordering::Relaxed) {
                let busy_before = state.compute.admitted();
                for path in ["/healthz", "/readyz", "/metrics"] {
                    let r = app.get(path).await;
                    assert_eq!(r.status, 200, "{path}");
                }
                if busy_before == 2 && state.compute.admitted() == 2 {
                    answered_saturated += 1;
                }
                tokio::time::sleep(std::time::Duration::from_millis(2)).await;
            }
            answered_saturated
        })
    };
    let mut statuses = Vec::new();
    for l in load {
        statuses.extend(l.await.unwrap());
    }
    done.store(true, Ordering::Relaxed);
    let answered_saturated = probes.await.unwrap();
    assert!(statuses.contains(&200), "{statuses:?}");
    assert!(statuses.contains(&503), "nothing shed: {statuses:?}");
    assert!(
        answered_saturated > 0,
        "no probe was answered while both places were taken"
    );
}
