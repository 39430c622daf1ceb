//! `POST /v1/vibration` and `ridespec vibration`: ISO 8041-1 Table 8 through the API, every
//! body form, the limits by field, and no 500 for any body.

use crate::helpers::*;
use proptest::prelude::*;
use ridespec::spectral::time::vibration::MAX_RECORD_SAMPLES;
use serde_json::{json, Value};
use std::f64::consts::PI;

/// ISO 8041-1:2017 5.9 Table 8's signal (SPEC §1.15): a bipolar saw-tooth of amplitude 1 m/s^2
/// and 100 rad/s (linear rise, vertical fall), `cycles` cycles from an upward zero crossing to
/// one, bursts at 1 s and every 10 s over 60 s (`None`: continuous from 0), sampled at `fs`.
fn saw_tooth(cycles: Option<u32>, fs: f64) -> Vec<f64> {
    let period = 2.0 * PI / 100.0;
    let tooth = |t: f64| {
        let p = t / period + 0.5;
        2.0 * (p - p.floor()) - 1.0
    };
    (0..(60.0 * fs).round() as usize)
        .map(|k| {
            let t = k as f64 / fs;
            match cycles {
                None => tooth(t),
                Some(c) => {
                    let since = (t - 1.0).rem_euclid(10.0);
                    if t >= 1.0 && since < f64::from(c) * period {
                        tooth(since)
                    } else {
                        0.0
                    }
                }
            }
        })
        .collect()
}

fn close(what: &str, got: &Value, want: f64, rel: f64) {
    let g = got.as_f64().unwrap_or_else(|| panic!("{what}: {got}"));
    assert!(
        (g - want).abs() <= rel * want.abs(),
        "{what}: {g} against {want}"
    );
}

#[tokio::test]
async fn the_iso_8041_table_8_rows_come_back_within_3_percent() {
    let app = spawn_app();
    // (weighting, cycles, rms, VDV, MTVV linear, MTVV exponential), SPEC §1.15; at 10 kHz.
    let rows = [
        ("Wk", Some(1), 0.0299, 0.323, 0.0944, 0.0922),
        ("Wk", None, 0.362, 1.15, 0.364, 0.363),
        ("We", Some(1), 0.00342, 0.0409, 0.0108, 0.00992),
    ];
    for (w, cycles, rms, vdv, lin, exp) in rows {
        let field = if w == "We" {
            "angular_acceleration_rad_s2"
        } else {
            "acceleration_m_s2"
        };
        let body =
            json!({"sample_rate_hz": 10000, field: saw_tooth(cycles, 10_000.0), "weighting": w});
        let r = app.post_json("/v1/vibration", &body).await;
        assert_eq!(r.status, 200, "{}", String::from_utf8_lossy(&r.body));
        let v = r.json();
        let what = |q: &str| format!("{w} {cycles:?} {q}");
        close(&what("weighted_rms"), &v["weighted_rms"], rms, 0.03);
        close(&what("vdv"), &v["vdv"], vdv, 0.03);
        close(&what("mtvv_linear"), &v["mtvv_linear"], lin, 0.03);
        close(&what("mtvv_exponential"), &v["mtvv_exponential"], exp, 0.03);
        assert_eq!(v["weighting"], w);
        assert_eq!(v["samples"], 600_000);
        close("duration", &v["duration_s"], 60.0, 1e-12);
        assert_eq!(v["running_rms_tau_s"], 1.0);
        // One cycle every 10 s: a crest factor far above 9, the basic method not enough.
        if cycles == Some(1) {
            assert_eq!(v["basic_method_sufficient"], false);
            assert!(v["crest_factor"].as_f64().unwrap() > 9.0);
        } else {
            assert_eq!(v["basic_method_sufficient"], true);
        }
    }
}

fn sine_text(fs: f64, secs: f64, hz: f64, amp: f64) -> Vec<f64> {
    (0..(fs * secs) as usize)
        .map(|k| amp * (2.0 * PI * hz * k as f64 / fs).sin())
        .collect()
}

#[tokio::test]
async fn every_upload_form_gives_the_json_answer() {
    let app = spawn_app();
    let (fs, x) = (500.0, sine_text(500.0, 20.0, 4.0, 0.8));
    let want = app
        .post_json(
            "/v1/vibration",
            &json!({"sample_rate_hz": fs, "acceleration_m_s2": x}),
        )
        .await
        .json();
    // Analogue |Wk(4 Hz)| A / sqrt 2, within the start-up transient.
    let wk = ridespec::spectral::time::WeightingName::Wk
        .weighting()
        .analogue_magnitude(4.0);
    close("a_w", &want["weighted_rms"], wk * 0.8 / 2f64.sqrt(), 0.01);
    assert_eq!(want["unit"], "m/s^2");
    assert_eq!(want["vibration_total_value_m_s2"], want["weighted_rms"]);
    // One column with sample_rate_hz.
    let one: String = x.iter().map(|v| format!("{v}\n")).collect();
    let r = app
        .post("/v1/vibration?sample_rate_hz=500", "text/csv", one.clone())
        .await;
    assert_eq!(r.status, 200, "{}", String::from_utf8_lossy(&r.body));
    assert_eq!(r.json(), want);
    // Time and acceleration, with a header.
    let two: String = std::iter::once("time_s,accel\n".to_string())
        .chain(
            x.iter()
                .enumerate()
                .map(|(k, v)| format!("{},{v}\n", k as f64 / fs)),
        )
        .collect();
    let r = app.post("/v1/vibration", "text/csv", two).await.json();
    for key in ["weighted_rms", "vdv", "mtvv_linear", "crest_factor"] {
        close(key, &r[key], want[key].as_f64().unwrap(), 1e-9);
    }
    // x, y, z by header, with a time column: the vibration total value with factors.
    let xyz: String = std::iter::once("t;x;y;z\n".to_string())
        .chain(
            x.iter()
                .enumerate()
                .map(|(k, v)| format!("{};{};{};{v}\n", k as f64 / fs, v / 2.0, -v)),
        )
        .collect();
    let r = app
        .post("/v1/vibration?factor_x=1.4&factor_y=1.4", "text/plain", xyz)
        .await;
    assert_eq!(r.status, 200, "{}", String::from_utf8_lossy(&r.body));
    let v = r.json();
    let aw = |a: &str| v["axes"][a]["weighted_rms"].as_f64().unwrap();
    let a_v = ((1.4 * aw("x")).powi(2) + (1.4 * aw("y")).powi(2) + aw("z").powi(2)).sqrt();
    close("a_v", &v["vibration_total_value_m_s2"], a_v, 1e-12);
    assert_eq!(v["axes"]["x"]["weighting"], "Wd");
    assert_eq!(v["axes"]["z"]["weighting"], "Wk");
    assert_eq!(v["axes"]["x"]["factor"], 1.4);
    close(
        "z",
        &v["axes"]["z"]["weighted_rms"],
        want["weighted_rms"].as_f64().unwrap(),
        1e-9,
    );
    assert!(v["reactions"].as_array().is_some_and(|r| !r.is_empty()));
    // At 500 Hz nothing to warn of; at 100 Hz the 100 Hz corner is left out, and said.
    assert_eq!(v["warnings"], json!([]));
    let slow = app
        .post_json(
            "/v1/vibration",
            &json!({"sample_rate_hz": 100, "acceleration_m_s2": sine_text(100.0, 5.0, 2.0, 1.0)}),
        )
        .await
        .json();
    assert!(
        slow["warnings"][0].as_str().unwrap().contains("left out"),
        "{slow}"
    );
}

#[tokio::test]
async fn bad_records_are_422s_naming_the_field() {
    let app = spawn_app();
    let cases = [
        (
            json!({"sample_rate_hz": 20, "acceleration_m_s2": [0, 1, 2]}),
            "sample_rate_hz",
        ),
        (
            json!({"sample_rate_hz": 100001, "acceleration_m_s2": [0, 1, 2]}),
            "sample_rate_hz",
        ),
        (
            json!({"sample_rate_hz": 0.5, "acceleration_m_s2": [0, 1, 2], "weighting": "band-limiting"}),
            "sample_rate_hz",
        ),
        (
            json!({"sample_rate_hz": 1000, "acceleration_m_s2": [1]}),
            "acceleration_m_s2",
        ),
        (json!({"sample_rate_hz": 1000}), "acceleration_m_s2"),
        (
            json!({"sample_rate_hz": 1000, "acceleration_m_s2": [0, 1], "angular_acceleration_rad_s2": [0, 1]}),
            "acceleration_m_s2",
        ),
        (
            json!({"sample_rate_hz": 1000, "acceleration_m_s2": [0, 1], "weighting": "Wq"}),
            "weighting",
        ),
        (
            json!({"sample_rate_hz": 1000, "axes": {"x": [0, 1, 2], "z": [0, 1]}}),
            "axes.z",
        ),
        (
            json!({"sample_rate_hz": 1000, "axes": {"x": [0, 1, 2]}, "factors": {"x": -1}}),
            "factors.x",
        ),
        (
            json!({"sample_rate_hz": 1000, "axes": {"x": [0, 1, 2]}, "weighting": "Wk"}),
            "weighting",
        ),
        (
            json!({"sample_rate_hz": "fast", "acceleration_m_s2": [0, 1]}),
            "sample_rate_hz",
        ),
    ];
    for (body, field) in cases {
        let p = app.post_json("/v1/vibration", &body).await.problem(422);
        assert_eq!(p["field"], field, "{body}: {p}");
    }
    let text = [
        ("/v1/vibration", "0\n1\n2\n", "sample_rate_hz"),
        (
            "/v1/vibration?sample_rate_hz=1000",
            "0,0\n0.001,1\n0.002,2\n",
            "sample_rate_hz",
        ),
        (
            "/v1/vibration",
            "0,0\n0.001,1\n0.0025,2\n0.003,1\n",
            "time[2]",
        ),
        (
            "/v1/vibration?sample_rate_hz=1000",
            "x,q\n0,1\n1,2\n",
            "header",
        ),
        (
            "/v1/vibration?sample_rate_hz=1000&speed=3",
            "0\n1\n",
            "query",
        ),
        ("/v1/vibration?sample_rate_hz=1000", "", "body"),
    ];
    for (uri, body, field) in text {
        let p = app.post(uri, "text/csv", body).await.problem(422);
        assert_eq!(p["field"], field, "{uri} {body:?}: {p}");
    }
    // More samples than the limit: a 422 naming them, as JSON and as text.
    let many = vec![0.0; MAX_RECORD_SAMPLES + 1];
    let p = app
        .post_json(
            "/v1/vibration",
            &json!({"sample_rate_hz": 1000, "acceleration_m_s2": many}),
        )
        .await
        .problem(422);
    assert_eq!(p["field"], "acceleration_m_s2");
    let text = "0\n".repeat(MAX_RECORD_SAMPLES + 1);
    let p = app
        .post("/v1/vibration?sample_rate_hz=1000", "text/csv", text)
        .await
        .problem(422);
    assert_eq!(p["field"], "samples");
    app.post("/v1/vibration", "image/png", "x")
        .await
        .problem(415);
    app.post("/v1/vibration", "application/json", "{")
        .await
        .problem(400);
}

#[test]
fn the_cli_prints_what_the_service_answers() {
    let dir = std::env::temp_dir().join(format!("ridespec-vibration-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let x = sine_text(1000.0, 10.0, 5.0, 1.0);
    let file = dir.join("seat.csv");
    std::fs::write(
        &file,
        x.iter().map(|v| format!("{v}\n")).collect::<String>(),
    )
    .unwrap();
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_ridespec"))
        .args([
            "vibration",
            file.to_str().unwrap(),
            "--sample-rate-hz",
            "1000",
        ])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let cli: Value = serde_json::from_slice(&out.stdout).unwrap();
    let rt = tokio::runtime::Runtime::new().unwrap();
    let http = rt.block_on(async {
        spawn_app()
            .post_json(
                "/v1/vibration",
                &json!({"sample_rate_hz": 1000, "acceleration_m_s2": x}),
            )
            .await
            .json()
    });
    assert_eq!(cli, http);
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_ridespec"))
        .args(["vibration", file.to_str().unwrap()])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("sample_rate_hz"));
    std::fs::remove_dir_all(&dir).ok();
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, ..ProptestConfig::default() })]
    /// Whatever the body and query, the service answers 2xx or 4xx, never a 5xx.
    #[test]
    fn no_body_is_a_500(
        body in prop::collection::vec(any::<u8>(), 0..200),
        numbers in prop::collection::vec(-1e6f64..1e6, 0..300),
        rate in prop_oneof![Just(-1.0), Just(0.0), 1.0f64..1e6, Just(f64::MAX)],
        json_body in any::<bool>(),
        weighting in prop_oneof![Just("Wk"), Just("We"), Just("Wb"), Just("band-limiting"), Just("bad")],
    ) {
        let rt = tokio::runtime::Runtime::new().unwrap();
        let app = spawn_app();
        let r = rt.block_on(async {
            if json_body {
                app.post_json("/v1/vibration", &json!({"sample_rate_hz": rate, "acceleration_m_s2": numbers, "weighting": weighting})).await
            } else {
                let mut text: Vec<u8> = numbers.iter().map(|v| format!("{v}\n")).collect::<String>().into_bytes();
                text.extend_from_slice(&body);
                app.post(&format!("/v1/vibration?sample_rate_hz={rate}&weighting={weighting}"), "text/csv", text).await
            }
        });
        prop_assert!(r.status.as_u16() < 500, "{}: {}", r.status, String::from_utf8_lossy(&r.body));
    }
}

/// Every property name of a schema, through `allOf` and `$ref`s in `components.schemas`.
fn properties(doc: &Value, schema: &Value, out: &mut Vec<String>) {
    if let Some(r) = schema["$ref"].as_str() {
        let name = r.rsplit('/').next().unwrap();
        return properties(doc, &doc["components"]["schemas"][name], out);
    }
    if let Some(p) = schema["properties"].as_object() {
        out.extend(p.keys().cloned());
    }
    for key in ["allOf", "oneOf"] {
        for s in schema[key].as_array().into_iter().flatten() {
            properties(doc, s, out);
        }
    }
}

#[tokio::test]
async fn the_documented_answers_are_the_answers() {
    let app = spawn_app();
    let doc = app.get("/openapi.json").await.json();
    let x = sine_text(500.0, 4.0, 3.0, 1.0);
    for (schema, body) in [
        (
            "OneRecordReport",
            json!({"sample_rate_hz": 500, "acceleration_m_s2": x}),
        ),
        (
            "AxesReport",
            json!({"sample_rate_hz": 500, "axes": {"x": x, "z": x}}),
        ),
    ] {
        let answer = app.post_json("/v1/vibration", &body).await.json();
        let mut want = Vec::new();
        properties(&doc, &doc["components"]["schemas"][schema], &mut want);
        want.sort();
        let mut got: Vec<String> = answer.as_object().unwrap().keys().cloned().collect();
        got.sort();
        assert_eq!(got, want, "{schema}");
        if schema == "AxesReport" {
            let mut axis = Vec::new();
            properties(
                &doc,
                &doc["components"]["schemas"]["AxisFigures"],
                &mut axis,
            );
            axis.sort();
            let mut got: Vec<String> = answer["axes"]["x"]
                .as_object()
                .unwrap()
                .keys()
                .cloned()
                .collect();
            got.sort();
            assert_eq!(got, axis, "AxisFigures");
        }
    }
}
