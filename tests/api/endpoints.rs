use crate::helpers::*;
use axum::body::Body;
use axum::http::{header, Request};
use ridespec::close::assert_close;
use ridespec::http::{ApiTokens, Protected, Settings};
use serde_json::json;

#[tokio::test]
async fn health_ready_and_metrics() {
    let app = spawn_app();
    let r = app.get("/healthz").await;
    assert_eq!(r.status, 200);
    assert_eq!(r.json()["status"], "ok");
    assert_eq!(app.get("/readyz").await.json()["status"], "ready");
    app.post_json("/v1/vehicle/modes", &json!({})).await;
    let m = app.get("/metrics").await;
    assert_eq!(m.status, 200);
    assert!(m.content_type().starts_with("text/plain"));
    let text = String::from_utf8(m.body.to_vec()).unwrap();
    assert!(text.contains("ridespec_http_requests_total{route=\"/v1/vehicle/modes\",method=\"POST\",status=\"200\"}"), "{text}");
    assert!(text.contains("ridespec_http_request_duration_seconds_bucket"));
}

#[tokio::test]
async fn presets_and_classes() {
    let app = spawn_app();
    let p = app.get("/v1/vehicle/presets").await.json();
    assert_eq!(p[0]["name"], "barbosa-2011");
    assert_eq!(p[0]["vehicle"]["body_mass_kg"], 750.0);
    let c = app.get("/v1/iso8608/classes").await.json();
    assert_eq!(c.as_array().unwrap().len(), 8);
    assert_eq!(c[2]["class"], "C");
    assert_close(
        "class C geometric mean",
        c[2]["geometric_mean_m3"].as_f64().unwrap(),
        256e-6,
        0.0,
        1e-18,
    );
    assert!(c[7]["upper_m3"].is_null());
}

#[tokio::test]
async fn modes_of_the_default_and_of_given_parameters() {
    let app = spawn_app();
    // No body at all is the default vehicle.
    let r = app
        .send(
            Request::post("/v1/vehicle/modes")
                .body(Body::empty())
                .unwrap(),
        )
        .await;
    assert_eq!(r.status, 200);
    let default = r.json();
    let mut v = default["vehicle"].clone();
    v["body_mass_kg"] = json!(900.0);
    let heavier = app
        .post_json("/v1/vehicle/modes", &json!({ "vehicle": v }))
        .await
        .json();
    // A heavier body bounces slower: f ~ 1/sqrt(m) to first order.
    let f0 = default["modes"][0]["natural_frequency_hz"]
        .as_f64()
        .unwrap();
    let f1 = heavier["modes"][0]["natural_frequency_hz"]
        .as_f64()
        .unwrap();
    assert!(
        f1 < f0 && f1 > f0 * (750.0f64 / 900.0).sqrt() * 0.95,
        "{f0} -> {f1}"
    );
    let preset = app
        .post_json(
            "/v1/vehicle/modes",
            &json!({"vehicle": {"preset": "barbosa-2011"}}),
        )
        .await
        .json();
    assert_eq!(preset, default);
}

#[tokio::test]
async fn vehicle_response_with_and_without_a_road() {
    let app = spawn_app();
    let bare = app
        .post_json(
            "/v1/vehicle/response",
            &json!({"speeds_kmh": [25.6, 120], "frequency": {"points": 50, "scale": "log"}}),
        )
        .await;
    assert_eq!(bare.status, 200, "{}", String::from_utf8_lossy(&bare.body));
    let bare = bare.json();
    let r = &bare["responses"];
    assert_eq!(r.as_array().unwrap().len(), 2);
    assert_eq!(r[0]["frequency_hz"].as_array().unwrap().len(), 50);
    assert!(r[0]["vertical_acceleration_psd"].is_null());
    // T = L / V = 2.4 m / (120/3.6 m/s).
    assert_close(
        "axle delay at 120 km/h",
        r[1]["axle_delay_s"].as_f64().unwrap(),
        2.4 / (120.0 / 3.6),
        0.0,
        1e-12,
    );

    let road = app
        .post_json(
            "/v1/vehicle/response",
            &json!({"speeds_kmh": [80], "road": {"iso_class": "C"}}),
        )
        .await
        .json();
    let by_g0 = app
        .post_json(
            "/v1/vehicle/response",
            &json!({"speeds_kmh": [80], "road": {"gd_n0_m3": 256e-6, "waviness": 2}}),
        )
        .await
        .json();
    assert_eq!(road, by_g0);
    let rms = road["responses"][0]["vertical_acceleration_rms_m_s2"]
        .as_f64()
        .unwrap();
    assert!(rms > 0.0);
    // The PSD scales with G_d(n0): class D (4x) gives twice the RMS.
    let d = app
        .post_json(
            "/v1/vehicle/response",
            &json!({"speeds_kmh": [80], "road": {"iso_class": "d"}}),
        )
        .await
        .json();
    let rms_d = d["responses"][0]["vertical_acceleration_rms_m_s2"]
        .as_f64()
        .unwrap();
    assert_close("class D / class C RMS", rms_d / rms, 2.0, 0.0, 1e-12);
}

#[tokio::test]
async fn every_response_has_a_request_id_and_gzip_on_request() {
    let app = spawn_app();
    let r = app.get("/v1/vehicle/presets").await;
    assert!(r.headers.get("x-request-id").is_some());
    let gzip = |path| {
        Request::get(path)
            .header(header::ACCEPT_ENCODING, "gzip")
            .body(Body::empty())
            .unwrap()
    };
    let r = app.send(gzip("/openapi.json")).await;
    assert_eq!(r.headers.get(header::CONTENT_ENCODING).unwrap(), "gzip");
    // Under 1 KiB (compress::MIN_COMPRESS_BYTES): as it is.
    let r = app.send(gzip("/v1/iso8608/classes")).await;
    assert!(r.body.len() < ridespec::http::compress::MIN_COMPRESS_BYTES);
    assert_eq!(r.headers.get(header::CONTENT_ENCODING), None);
    // A caller's own id is echoed.
    let r = app
        .send(
            Request::get("/healthz")
                .header("x-request-id", "abc-123")
                .body(Body::empty())
                .unwrap(),
        )
        .await;
    assert_eq!(r.headers.get("x-request-id").unwrap(), "abc-123");
}

#[tokio::test]
async fn cors_is_closed_unless_configured() {
    let preflight = || {
        Request::builder()
            .method("OPTIONS")
            .uri("/v1/analyses")
            .header(header::ORIGIN, "https://dash.example")
            .header(header::ACCESS_CONTROL_REQUEST_METHOD, "POST")
            .body(Body::empty())
            .unwrap()
    };
    let closed = spawn_app().send(preflight()).await;
    assert!(closed
        .headers
        .get(header::ACCESS_CONTROL_ALLOW_ORIGIN)
        .is_none());
    let open = spawn_app_with(Settings {
        cors_origins: vec!["https://dash.example".into()],
        ..Settings::default()
    })
    .send(preflight())
    .await;
    assert_eq!(
        open.headers
            .get(header::ACCESS_CONTROL_ALLOW_ORIGIN)
            .unwrap(),
        "https://dash.example"
    );
}

#[tokio::test]
async fn bearer_tokens_guard_v1_when_configured() {
    let app = spawn_app_with(Settings {
        api_tokens: ApiTokens::new(["s3cret", "other"]),
        ..Settings::default()
    });
    app.get("/v1/vehicle/presets").await.problem(401);
    let r = app
        .send(
            Request::get("/v1/vehicle/presets")
                .header(header::AUTHORIZATION, "Bearer wrong")
                .body(Body::empty())
                .unwrap(),
        )
        .await;
    r.problem(401);
    let r = app
        .send(
            Request::get("/v1/vehicle/presets")
                .header(header::AUTHORIZATION, "Bearer other")
                .body(Body::empty())
                .unwrap(),
        )
        .await;
    assert_eq!(r.status, 200);
    // Health, metrics and docs stay open for probes and scrapers unless protected.
    for path in ["/healthz", "/readyz", "/metrics", "/openapi.json", "/docs/"] {
        assert_eq!(app.get(path).await.status, 200, "{path}");
    }
}

#[tokio::test]
async fn protected_operations_need_a_token_and_the_rest_stay_open() {
    let app = spawn_app_with(Settings {
        api_tokens: ApiTokens::new(["s3cret"]),
        protected: Protected {
            health: false,
            metrics: true,
            docs: true,
        },
        ..Settings::default()
    });
    let with_token = |path: &str| {
        Request::get(path)
            .header(header::AUTHORIZATION, "Bearer s3cret")
            .body(Body::empty())
            .unwrap()
    };
    for path in ["/metrics", "/openapi.json", "/docs/"] {
        let r = app.get(path).await;
        assert_eq!(
            r.headers.get(header::WWW_AUTHENTICATE).unwrap(),
            "Bearer",
            "{path}"
        );
        r.problem(401);
        assert_eq!(app.send(with_token(path)).await.status, 200, "{path}");
    }
    for path in ["/healthz", "/readyz"] {
        assert_eq!(app.get(path).await.status, 200, "{path}");
    }
    let health = spawn_app_with(Settings {
        api_tokens: ApiTokens::new(["s3cret"]),
        protected: Protected {
            health: true,
            ..Protected::default()
        },
        ..Settings::default()
    });
    health.get("/healthz").await.problem(401);
    health.get("/readyz").await.problem(401);
    assert_eq!(health.send(with_token("/readyz")).await.status, 200);
    assert_eq!(health.get("/metrics").await.status, 200);
}

#[tokio::test]
async fn docs_are_served_without_the_network() {
    let app = spawn_app();
    let r = app.get("/docs/").await;
    assert_eq!(r.status, 200);
    let html = String::from_utf8_lossy(&r.body);
    assert!(html.contains("swagger"), "{html}");
    assert!(
        !html.contains("cdn."),
        "the docs page must not load from a CDN"
    );
    let js = app.get("/docs/swagger-ui-bundle.js").await;
    assert_eq!(js.status, 200);
    assert!(js.body.len() > 100_000);
}
