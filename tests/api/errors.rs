use crate::helpers::*;
use axum::body::Body;
use axum::http::Request;
use ridespec::http::Settings;
use serde_json::json;

fn profile(z: serde_json::Value, spacing: serde_json::Value) -> serde_json::Value {
    json!({"profile": {"elevations": z, "spacing_m": spacing}})
}

/// (what, request, status, field the problem must name)
fn catalogue() -> Vec<(&'static str, Request<Body>, u16, Option<&'static str>)> {
    let z: Vec<f64> = class_c(200);
    let post = |path: &str, ct: &str, body: Vec<u8>| {
        Request::post(path)
            .header("content-type", ct)
            .body(Body::from(body))
            .unwrap()
    };
    let json_req = |path: &str, v: serde_json::Value| {
        post(path, "application/json", serde_json::to_vec(&v).unwrap())
    };
    let mut stations: Vec<f64> = (0..200).map(|i| i as f64 * 0.1).collect();
    stations[50] = stations[48];
    let mut nan_csv: String = z.iter().map(|v| format!("{v}\n")).collect();
    nan_csv.push_str("nan\n");
    let mut garbage = vec![0u8; 4096];
    for (i, b) in garbage.iter_mut().enumerate() {
        *b = (i * 7919 % 251) as u8;
    }
    vec![
        (
            "truncated JSON",
            post(
                "/v1/analyses",
                "application/json",
                br#"{"profile": {"elevations": [1, 2"#.to_vec(),
            ),
            400,
            None,
        ),
        (
            "empty profile",
            json_req("/v1/analyses", profile(json!([]), json!(0.25))),
            422,
            Some("profile.elevations"),
        ),
        (
            "one sample",
            json_req("/v1/analyses", profile(json!([1.0]), json!(0.25))),
            422,
            Some("profile.elevations"),
        ),
        (
            "zero spacing",
            json_req("/v1/analyses", profile(json!(z), json!(0.0))),
            422,
            Some("profile.spacing_m"),
        ),
        (
            "negative spacing",
            json_req("/v1/analyses", profile(json!(z), json!(-0.1))),
            422,
            Some("profile.spacing_m"),
        ),
        (
            "NaN in JSON",
            post(
                "/v1/analyses",
                "application/json",
                br#"{"profile": {"elevations": [1, NaN], "spacing_m": 1}}"#.to_vec(),
            ),
            400,
            None,
        ),
        (
            "NaN in CSV",
            post(
                "/v1/analyses?spacing_m=0.1",
                "text/csv",
                nan_csv.into_bytes(),
            ),
            422,
            Some("line 201, column 1"),
        ),
        (
            "1e400",
            post(
                "/v1/analyses",
                "application/json",
                br#"{"profile": {"elevations": [1, 1e400], "spacing_m": 1}}"#.to_vec(),
            ),
            400,
            None,
        ),
        (
            "1e400 in CSV",
            post(
                "/v1/analyses?spacing_m=0.1",
                "text/csv",
                b"1\n1e400\n".to_vec(),
            ),
            422,
            Some("line 2, column 1"),
        ),
        (
            "a string among numbers",
            json_req(
                "/v1/analyses",
                profile(json!([1.0, 2.0, "three"]), json!(0.25)),
            ),
            422,
            Some("profile.elevations[2]"),
        ),
        (
            "non-monotonic stations",
            json_req(
                "/v1/analyses",
                json!({"profile": {"elevations": z, "stations_m": stations}}),
            ),
            422,
            Some("profile.stations_m[50]"),
        ),
        (
            "binary garbage",
            post("/v1/analyses?spacing_m=0.1", "text/csv", garbage),
            422,
            None,
        ),
        (
            "one column without spacing",
            post(
                "/v1/analyses",
                "text/csv",
                z.iter()
                    .map(|v| format!("{v}\n"))
                    .collect::<String>()
                    .into_bytes(),
            ),
            422,
            Some("spacing_m"),
        ),
        (
            "unsupported media type",
            post("/v1/analyses", "application/xml", b"<profile/>".to_vec()),
            415,
            Some("content-type"),
        ),
        (
            "no media type",
            Request::post("/v1/analyses")
                .body(Body::from("1\n2\n"))
                .unwrap(),
            415,
            Some("content-type"),
        ),
        (
            "negative mass",
            json_req(
                "/v1/vehicle/modes",
                json!({"vehicle": {"body_mass_kg": -750.0, "pitch_inertia_kg_m2": 360.0, "cg_to_front_axle_m": 1.0, "cg_to_rear_axle_m": 1.4,
            "front": {"suspension_stiffness_n_m": 18250.0, "suspension_damping_n_s_m": 912.5, "unsprung_mass_kg": 30.0, "tyre_stiffness_n_m": 150000.0},
            "rear": {"suspension_stiffness_n_m": 18250.0, "suspension_damping_n_s_m": 912.5, "unsprung_mass_kg": 30.0, "tyre_stiffness_n_m": 150000.0}}}),
            ),
            422,
            Some("vehicle.body_mass_kg"),
        ),
        (
            "unknown preset",
            json_req(
                "/v1/vehicle/modes",
                json!({"vehicle": {"preset": "lada-1977"}}),
            ),
            422,
            Some("vehicle.preset"),
        ),
        (
            "zero speed",
            json_req("/v1/vehicle/response", json!({"speeds_kmh": [80, 0]})),
            422,
            Some("speeds_kmh[1]"),
        ),
        (
            "no speeds",
            json_req("/v1/vehicle/response", json!({"speeds_kmh": []})),
            422,
            Some("speeds_kmh"),
        ),
        (
            "a 10^9-point grid",
            json_req(
                "/v1/vehicle/response",
                json!({"speeds_kmh": [80], "frequency": {"points": 1_000_000_000u64}}),
            ),
            422,
            Some("frequency.points"),
        ),
        (
            "unknown class",
            json_req(
                "/v1/vehicle/response",
                json!({"speeds_kmh": [80], "road": {"iso_class": "Z"}}),
            ),
            422,
            Some("road.iso_class"),
        ),
        (
            "inverted band",
            json_req(
                "/v1/vehicle/response",
                json!({"speeds_kmh": [80], "frequency": {"min_hz": 30, "max_hz": 3}}),
            ),
            422,
            Some("frequency.max_hz"),
        ),
        (
            "unknown field",
            json_req(
                "/v1/analyses",
                json!({"profile": {"elevations": z, "spacing_m": 0.1}, "speed_kmh": [80]}),
            ),
            422,
            None,
        ),
        (
            "unknown query parameter",
            post("/v1/analyses?spacing=0.1", "text/csv", b"1\n2\n".to_vec()),
            422,
            Some("query"),
        ),
        (
            "speed not a number in the query",
            post(
                "/v1/analyses?spacing_m=0.1&speeds_kmh=80,fast",
                "text/csv",
                b"1\n2\n".to_vec(),
            ),
            422,
            Some("speeds_kmh[1]"),
        ),
        (
            "ragged rows",
            post("/v1/analyses", "text/csv", b"0,1\n0.1,2\n0.2\n".to_vec()),
            422,
            Some("line 3"),
        ),
        (
            "segment longer than the profile",
            json_req(
                "/v1/analyses",
                json!({"profile": {"elevations": z, "spacing_m": 0.1}, "psd": {"segment_length_m": 1000}}),
            ),
            422,
            Some("psd.segment_length_m"),
        ),
        (
            "multipart without a profile",
            {
                let (ct, body) = multipart(&[("options", None, b"{}")]);
                post("/v1/analyses", &ct, body)
            },
            422,
            Some("multipart"),
        ),
        (
            "JSON to a text-only form",
            post("/v1/vehicle/modes", "text/csv", b"1,2".to_vec()),
            415,
            Some("content-type"),
        ),
        (
            "an unknown content coding",
            Request::post("/v1/analyses")
                .header("content-type", "application/json")
                .header("content-encoding", "br")
                .body(Body::from("{}"))
                .unwrap(),
            415,
            Some("content-encoding"),
        ),
        (
            "a corrupt gzip body",
            Request::post("/v1/analyses?spacing_m=0.1")
                .header("content-type", "text/csv")
                .header("content-encoding", "gzip")
                .body(Body::from("0.1\n0.2\n"))
                .unwrap(),
            400,
            Some("content-encoding"),
        ),
        (
            "no such path",
            Request::get("/v2/analyses").body(Body::empty()).unwrap(),
            404,
            Some("path"),
        ),
        (
            "wrong method",
            Request::get("/v1/analyses").body(Body::empty()).unwrap(),
            405,
            None,
        ),
    ]
}

#[tokio::test]
async fn every_bad_input_is_a_problem_naming_the_field_and_the_service_goes_on() {
    let app = spawn_app();
    let cases = catalogue();
    assert!(cases.len() >= 15);
    for (what, req, status, field) in cases {
        let r = app.send(req).await;
        assert_eq!(
            r.status.as_u16(),
            status,
            "{what}: {}",
            String::from_utf8_lossy(&r.body)
        );
        let p = r.problem(status);
        if let Some(field) = field {
            assert_eq!(p["field"], field, "{what}: {p}");
        }
        // Never a stack trace, never more than a bounded excerpt of the input.
        assert!(r.body.len() < 2048, "{what}: {} bytes", r.body.len());
        assert_eq!(app.get("/healthz").await.status, 200, "after {what}");
    }
    // And it still analyses.
    let ok = app
        .post_json("/v1/analyses", &profile(json!(class_c(2000)), json!(0.1)))
        .await;
    assert_eq!(ok.status, 200);
}

#[tokio::test]
async fn bodies_and_profiles_over_the_limits_are_413() {
    let app = spawn_app_with(Settings {
        body_limit_bytes: 10_000,
        max_samples: 500,
        ..Settings::default()
    });
    let big: String = class_c(2000).iter().map(|v| format!("{v}\n")).collect();
    app.post("/v1/analyses?spacing_m=0.1", "text/csv", big.clone())
        .await
        .problem(413);
    let (ct, body) = multipart(&[("profile", Some("p.txt"), big.as_bytes())]);
    app.post("/v1/analyses?spacing_m=0.1", &ct, body)
        .await
        .problem(413);
    app.post_json("/v1/vehicle/modes", &json!({"pad": "x".repeat(20_000)}))
        .await
        .problem(413);
    let many: String = class_c(600).iter().map(|v| format!("{v:.5}\n")).collect();
    assert!(many.len() < 10_000);
    let p = app
        .post("/v1/analyses?spacing_m=0.1", "text/csv", many)
        .await
        .problem(413);
    assert_eq!(p["type"], "urn:ridespec:problem:too-many-samples");
    let p = app
        .post_json("/v1/analyses", &profile(json!(vec![0.0; 600]), json!(0.1)))
        .await
        .problem(413);
    assert_eq!(p["field"], "profile");

    // Few rows, resampled to more than the limit: refused before the resampling, naming the
    // spacing as each body form does.
    let stations = [0.0, 0.0625, 0.1875, 100.0];
    let rows: String = stations.iter().map(|x| format!("{x},0,0\n")).collect();
    let detail = |field: &str| {
        format!(
            "{field}: resampling 100 m at 0.1 m makes 1001 samples per track, at most 500 \
             (RIDESPEC_MAX_SAMPLES)"
        )
    };
    let p = app
        .post("/v1/analyses?spacing_m=0.1", "text/csv", rows.clone())
        .await
        .problem(413);
    assert_eq!(p["type"], "urn:ridespec:problem:too-many-samples");
    assert_eq!(p["field"], "spacing_m");
    assert_eq!(p["value"], "0.1");
    assert_eq!(p["detail"], detail("spacing_m"));
    let (ct, body) = multipart(&[("profile", Some("p.csv"), rows.as_bytes())]);
    let p = app
        .post("/v1/analyses?spacing_m=0.1", &ct, body)
        .await
        .problem(413);
    assert_eq!(p["detail"], detail("spacing_m"));
    let p = app
        .post_json(
            "/v1/analyses",
            &json!({"profile": {"tracks": [[0, 0, 0, 0], [0, 0, 0, 0]],
                                "stations_m": stations, "spacing_m": 0.1}}),
        )
        .await
        .problem(413);
    assert_eq!(p["type"], "urn:ridespec:problem:too-many-samples");
    assert_eq!(p["field"], "profile.spacing_m");
    assert_eq!(p["detail"], detail("profile.spacing_m"));
    // At the stations' median spacing (0.125 m here), said so.
    let p = app
        .post("/v1/analyses", "text/csv", rows)
        .await
        .problem(413);
    assert_eq!(
        p["detail"],
        "spacing_m: resampling 100 m at 0.125 m (the stations' median spacing) makes 801 samples \
         per track, at most 500 (RIDESPEC_MAX_SAMPLES)"
    );
}
