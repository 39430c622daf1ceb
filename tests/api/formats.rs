//! ERD and OpenCRG uploads through the API: the content decides the format whatever the content
//! type, and every form (text/plain, application/octet-stream, multipart) gives the report the
//! CLI prints for the same file; the ERD gives its published IRI; a malformed ERD names its line.

use crate::helpers::*;
use ridespec::cli::AnalyzeArgs;
use ridespec::close::assert_close;
use serde_json::Value;

/// Published: the IRI of sorel_profile_1 is 3.3355 m/km (tests/fixtures/README.md's source).
const SOREL_IRI: f64 = 3.3355;

fn cli(file: &str, crg_v_m: Option<&str>) -> Value {
    let args = AnalyzeArgs {
        files: vec![format!("{MANIFEST}/{file}").into()],
        crg_v_m: crg_v_m.map(Into::into),
        max_samples: 1_000_000,
        ..AnalyzeArgs::default()
    };
    let mut out = Vec::new();
    ridespec::cli::analyze(&args, &mut out).unwrap();
    serde_json::from_slice(&out).unwrap()
}

/// The report of `file` posted as text/plain, as application/octet-stream and as a multipart
/// file part, each asserted equal to the CLI's.
async fn every_form_as_the_cli(file: &str, crg_v_m: Option<&str>) -> Value {
    let app = spawn_app();
    let bytes = read(file);
    let path = match crg_v_m {
        Some(v) => format!("/v1/analyses?crg_v_m={v}"),
        None => "/v1/analyses".to_string(),
    };
    let want = cli(file, crg_v_m);
    for ct in ["text/plain", "application/octet-stream"] {
        let r = app.post(&path, ct, bytes.clone()).await;
        assert_eq!(
            r.status,
            200,
            "{file} as {ct}: {}",
            String::from_utf8_lossy(&r.body)
        );
        assert_eq!(r.json(), want, "{file} as {ct}");
    }
    let (ct, body) = multipart(&[("profile", Some("upload.bin"), &bytes)]);
    let r = app.post(&path, &ct, body).await;
    assert_eq!(
        r.status,
        200,
        "{file} multipart: {}",
        String::from_utf8_lossy(&r.body)
    );
    assert_eq!(r.json(), want, "{file} as multipart");
    want
}

#[tokio::test]
async fn erd_files_in_every_form_give_the_cli_report_and_the_published_iri() {
    let mm = every_form_as_the_cli("tests/fixtures/sorel_profile_1_mm.erd", None).await;
    assert_eq!(mm["profile"]["samples"], 2177);
    assert_close(
        "IRI (mm ERD)",
        mm["iri"]["m_per_km"].as_f64().unwrap(),
        SOREL_IRI,
        0.0,
        5e-5,
    );
    let ft =
        every_form_as_the_cli("tests/fixtures/sorel_profile_1_two_tracks_in_ft.erd", None).await;
    assert_eq!(ft["profile"]["tracks"], 2);
    assert_close(
        "IRI (in/ft ERD)",
        ft["iri"]["m_per_km"].as_f64().unwrap(),
        SOREL_IRI,
        0.0,
        5e-5,
    );
}

#[tokio::test]
async fn the_belgian_block_in_every_form_gives_the_cli_report() {
    let centre = every_form_as_the_cli("tests/fixtures/belgian_block.crg", None).await;
    // 10 m of road at 0.01 m from u = 730 m (its header), the section at v = 0.
    assert_eq!(centre["profile"]["samples"], 1001);
    assert_eq!(centre["profile"]["tracks"], 1);
    assert_eq!(centre["profile"]["start_m"], 730.0);
    let two = every_form_as_the_cli("tests/fixtures/belgian_block.crg", Some("-0.75,0.75")).await;
    assert_eq!(two["profile"]["tracks"], 2);
    // v = -1.54 m has NaN at its start: trimmed, and the reader's warning leads the report's.
    let trimmed = every_form_as_the_cli("tests/fixtures/belgian_block.crg", Some("-1.54,0")).await;
    let first = trimmed["warnings"][0].as_str().unwrap();
    assert!(first.contains("trimmed"), "{first}");
}

#[tokio::test]
async fn inches_and_feet_in_the_query_give_the_metric_answer() {
    let app = spawn_app();
    let metric = app
        .post(
            "/v1/analyses",
            "text/plain",
            read("examples/profiles/sorel_profile_1.txt"),
        )
        .await
        .json();
    // The same profile written in feet and inches (0.3048 and 0.0254 m exactly).
    let text = String::from_utf8(read("examples/profiles/sorel_profile_1.txt")).unwrap();
    let imperial: String = text
        .lines()
        .filter(|l| !l.trim().is_empty())
        .map(|l| {
            let mut it = l.split_whitespace().map(|v| v.parse::<f64>().unwrap());
            let (x, z) = (it.next().unwrap(), it.next().unwrap());
            format!("{} {}\n", x / 0.3048, z / 0.0254)
        })
        .collect();
    let r = app
        .post(
            "/v1/analyses?units=in&distance_units=ft&spacing_m=0.8202099737532808",
            "text/plain",
            imperial,
        )
        .await;
    assert_eq!(r.status, 200, "{}", String::from_utf8_lossy(&r.body));
    let got = r.json();
    assert_close(
        "IRI",
        got["iri"]["m_per_km"].as_f64().unwrap(),
        metric["iri"]["m_per_km"].as_f64().unwrap(),
        1e-9,
        0.0,
    );
    assert_close(
        "spacing",
        got["profile"]["spacing_m"].as_f64().unwrap(),
        0.25,
        1e-12,
        0.0,
    );
}

#[tokio::test]
async fn malformed_erd_and_bad_options_are_422_naming_the_line_or_the_field() {
    let app = spawn_app();
    let good = String::from_utf8(read("tests/fixtures/sorel_profile_1_mm.erd")).unwrap();
    let bad_count = good.replacen("   2177,", "   many,", 1);
    let lines: Vec<&str> = good.lines().collect();
    let short = lines[..lines.len() - 1].join("\n") + "\n";
    for (body, field) in [(bad_count, "line 2, field 2"), (short, "line 2183")] {
        for ct in ["text/plain", "application/octet-stream"] {
            let p = app
                .post("/v1/analyses", ct, body.clone())
                .await
                .problem(422);
            assert_eq!(p["field"], field, "{ct}: {p}");
        }
        let (ct, mp) = multipart(&[("profile", Some("bad.erd"), body.as_bytes())]);
        let p = app.post("/v1/analyses", &ct, mp).await.problem(422);
        assert_eq!(p["field"], field, "multipart: {p}");
    }
    let crg = read("tests/fixtures/handmade_straight.crg");
    let p = app
        .post(
            "/v1/analyses?crg_v_m=0,abc",
            "application/octet-stream",
            crg,
        )
        .await
        .problem(422);
    assert_eq!(p["field"], "crg_v_m[1]", "{p}");
    // A JSON profile carries its own units and positions.
    let p = app
        .post_json(
            "/v1/analyses?crg_v_m=0",
            &serde_json::json!({"profile": {"elevations": class_c(200), "spacing_m": 0.1}}),
        )
        .await
        .problem(422);
    assert_eq!(p["field"], "crg_v_m", "{p}");
}
