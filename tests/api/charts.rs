//! `POST /v1/charts/{kind}` through the API: the continuous IRI and the speed sweep drawn from
//! the report's own fields, one mark per number of the JSON of the same request; a chart of a
//! field the request did not ask for computes it with its defaults.

use crate::helpers::*;
use axum::body::Body;
use axum::http::{header, Request};
use serde_json::{json, Value};

const SOREL: &str = "examples/profiles/sorel_profile_1.txt";

fn hex(i: usize) -> String {
    let c = ridespec::charts::colour(i);
    format!("#{:02X}{:02X}{:02X}", c.0, c.1, c.2)
}

/// Polyline vertices of the `i`-th series colour (the data, plus 2 for its legend sample).
fn vertices(svg: &str, i: usize) -> usize {
    let doc = roxmltree::Document::parse(svg).unwrap();
    let colour = hex(i);
    doc.descendants()
        .filter(|n| n.has_tag_name("polyline") && n.attribute("stroke") == Some(&colour))
        .map(|n| n.attribute("points").unwrap().split_whitespace().count())
        .sum()
}

/// The numbers (not `null`) of `values`.
fn numbers(values: impl IntoIterator<Item = Value>) -> usize {
    values.into_iter().filter(Value::is_f64).count()
}

async fn post(app: &TestApp, path: &str) -> Reply {
    app.post(path, "text/plain", read(SOREL)).await
}

#[tokio::test]
async fn continuous_iri_and_speed_sweep_charts_have_a_mark_per_point_of_the_json() {
    let app = spawn_app();
    let options = "iri_continuous_m=0.5&roughness_threshold_m_per_km=4&speeds=10:160:2.5";
    let report = post(&app, &format!("/v1/analyses?{options}")).await.json();

    let r = post(
        &app,
        &format!("/v1/charts/continuous_iri?{options}&name=sorel"),
    )
    .await;
    assert_eq!(r.status, 200, "{}", String::from_utf8_lossy(&r.body));
    assert_eq!(r.content_type(), "image/svg+xml");
    let svg = std::str::from_utf8(&r.body).unwrap();
    let points = report["iri"]["continuous"]["m_per_km"].as_array().unwrap();
    assert!(points.len() > 1000, "{}", points.len());
    assert_eq!(vertices(svg, 0), numbers(points.clone()) + 2);
    assert!(svg.contains("Threshold 4 m/km"));

    let r = post(&app, &format!("/v1/charts/speed_sweep?{options}")).await;
    assert_eq!(r.status, 200, "{}", String::from_utf8_lossy(&r.body));
    let svg = std::str::from_utf8(&r.body).unwrap();
    let rows = report["speed_sweep"].as_array().unwrap();
    assert_eq!(rows.len(), 61);
    for (i, k) in [
        "vibration_total_value_m_s2",
        "weighted_vertical_rms_m_s2",
        "dlc_front",
        "dlc_rear",
    ]
    .iter()
    .enumerate()
    {
        let want = numbers(rows.iter().map(|r| r[k].clone()));
        assert!(want > 50, "{k}: {want}");
        assert_eq!(vertices(svg, i), want + 2, "{k}");
    }

    // A JSON body asks in its own fields.
    let body = json!({
        "profile": {"elevations": class_c(4000), "spacing_m": 0.1},
        "iri": {"continuous": {"step_m": 2}},
        "speeds": {"from_kmh": 20, "to_kmh": 100, "step_kmh": 20}
    });
    let full = app.post_json("/v1/analyses", &body).await.json();
    for (kind, points) in [
        (
            "continuous_iri",
            full["iri"]["continuous"]["m_per_km"].clone(),
        ),
        (
            "speed_sweep",
            Value::from(
                full["speed_sweep"]
                    .as_array()
                    .unwrap()
                    .iter()
                    .map(|r| r["dlc_front"].clone())
                    .collect::<Vec<_>>(),
            ),
        ),
    ] {
        let r = app.post_json(&format!("/v1/charts/{kind}"), &body).await;
        assert_eq!(r.status, 200, "{kind}");
        let i = if kind == "speed_sweep" { 2 } else { 0 };
        let svg = std::str::from_utf8(&r.body).unwrap();
        assert_eq!(
            vertices(svg, i),
            numbers(points.as_array().unwrap().clone()) + 2,
            "{kind}"
        );
    }
}

/// A chart asked for by name computes what it draws: on a plain upload (and a JSON body without
/// the option) `continuous_iri` and `speed_sweep` answer 200, the same bytes as the request with
/// the defaults spelled out (the series every 1 m over 7.62 m, or over the roughness base length
/// given; the speeds 20 to 120 km/h by 5).
#[tokio::test]
async fn a_chart_turns_on_what_it_draws_with_its_defaults() {
    let app = spawn_app();
    for (kind, implied, spelled) in [
        (
            "continuous_iri",
            "",
            "iri_continuous_m=1&roughness_base_m=7.62",
        ),
        (
            "continuous_iri",
            "roughness_base_m=10",
            "iri_continuous_m=1&roughness_base_m=10",
        ),
        ("speed_sweep", "", "speeds=20:120:5"),
        (
            "speed_sweep",
            "seat_x_m=0.6",
            "speeds=20:120:5&seat_x_m=0.6",
        ),
    ] {
        let got = post(&app, &format!("/v1/charts/{kind}?{implied}")).await;
        assert_eq!(got.status.as_u16(), 200, "{kind}?{implied}: {:?}", got.body);
        assert_eq!(got.content_type(), "image/svg+xml");
        let want = post(&app, &format!("/v1/charts/{kind}?{spelled}")).await;
        assert_eq!(want.status.as_u16(), 200, "{kind}?{spelled}");
        assert!(
            got.body == want.body,
            "{kind}?{implied} differs from {kind}?{spelled}"
        );
    }
    // The sweep drawn has the 21 speeds of the default range: one mark per row's a_v.
    let report = post(&app, "/v1/analyses?speeds=20:120:5").await.json();
    let rows = report["speed_sweep"].as_array().unwrap();
    assert_eq!(rows.len(), 21);
    assert_eq!(rows[20]["speed_kmh"], 120.0);
    // A JSON body without the option, and the same body with the defaults spelled out.
    let body = |iri: Value| {
        let mut v = json!({"profile": {"elevations": class_c(4000), "spacing_m": 0.1}});
        if !iri.is_null() {
            v["iri"] = iri;
        }
        serde_json::to_vec(&v).unwrap()
    };
    let chart = |bytes: Vec<u8>| {
        app.send(
            Request::post("/v1/charts/continuous_iri")
                .header(header::CONTENT_TYPE, "application/json")
                .body(Body::from(bytes))
                .unwrap(),
        )
    };
    let got = chart(body(Value::Null)).await;
    assert_eq!(got.status.as_u16(), 200, "{:?}", got.body);
    let want = chart(body(
        json!({"continuous": {"base_length_m": 7.62, "step_m": 1}}),
    ))
    .await;
    assert!(got.body == want.body);
    // A sweep chart beside listed speeds is refused: a range would replace the list.
    let p = post(&app, "/v1/charts/speed_sweep?speeds_kmh=80")
        .await
        .problem(422);
    assert_eq!(p["field"], "kind", "{p}");
    assert_eq!(p["value"], "speed_sweep", "{p}");
    let detail = p["detail"].as_str().unwrap();
    assert!(
        detail.contains("speeds_kmh") && detail.contains("speeds=20:120:5"),
        "{p}"
    );
}

#[tokio::test]
async fn a_chart_refuses_what_is_not_a_charts() {
    let app = spawn_app();
    // Output options of /v1/analyses are not a chart's.
    let p = post(&app, "/v1/charts/psd?table=psd").await.problem(422);
    assert_eq!(p["field"], "query", "{p}");
    let p = post(&app, "/v1/charts/nope").await.problem(422);
    assert_eq!(
        (p["field"].as_str(), p["value"].as_str()),
        (Some("kind"), Some("nope"))
    );
}
