//! Localized roughness, the continuous IRI and IRI units through the API and the CLI: the same
//! options in JSON, in the query string and as flags give the same report, and the same refusal.

use crate::helpers::*;
use ridespec::cli::AnalyzeArgs;
use serde_json::{json, Value};

const SOREL: &str = "examples/profiles/sorel_profile_1.txt";

/// The CLI's flags, all absent but the file's.
fn args(file: &str) -> AnalyzeArgs {
    AnalyzeArgs {
        files: vec![format!("{MANIFEST}/{file}").into()],
        max_samples: 1_000_000,
        ..AnalyzeArgs::default()
    }
}

/// The Sorel profile as a JSON request with `extra` options beside it.
fn sorel_json(extra: Value) -> Value {
    let (stations, z): (Vec<f64>, Vec<f64>) = String::from_utf8(read(SOREL))
        .unwrap()
        .lines()
        .map(|l| {
            let mut it = l.split_whitespace().map(|v| v.parse::<f64>().unwrap());
            (it.next().unwrap(), it.next().unwrap())
        })
        .unzip();
    let mut body = json!({"profile": {"stations_m": stations, "elevations": z}});
    body.as_object_mut()
        .unwrap()
        .extend(extra.as_object().unwrap().clone());
    body
}

/// The report of the Sorel upload without `profile.columns` (which a JSON profile has not), having
/// checked it names the file's two columns.
fn as_from_json(mut upload: Value) -> Value {
    let columns = upload["profile"]
        .as_object_mut()
        .unwrap()
        .remove("columns")
        .unwrap();
    assert_eq!(
        columns,
        json!({"station": "column 1", "tracks": ["column 2"]})
    );
    upload
}

/// (query, JSON options, the CLI flag, the field refused).
type Case = (&'static str, Value, fn(&mut AnalyzeArgs), &'static str);

#[tokio::test]
async fn bad_roughness_and_continuous_options_name_their_field_over_http_and_the_cli() {
    let app = spawn_app();
    // Sorel is at 0.25 m: a base length of 0.1 m is below one spacing.
    let cases: [Case; 3] = [
        (
            "roughness_base_m=0.1",
            json!({"iri": {"localized_roughness": {"base_length_m": 0.1}}}),
            |a| a.roughness_base_m = Some(0.1),
            "iri.localized_roughness.base_length_m",
        ),
        (
            "roughness_threshold_m_per_km=-1",
            json!({"iri": {"localized_roughness": {"threshold_m_per_km": -1.0}}}),
            |a| a.roughness_threshold_m_per_km = Some(-1.0),
            "iri.localized_roughness.threshold_m_per_km",
        ),
        (
            "iri_continuous_m=0",
            json!({"iri": {"continuous": {"step_m": 0.0}}}),
            |a| a.iri_continuous_m = Some(0.0),
            "iri.continuous.step_m",
        ),
    ];
    for (query, body, flag, field) in cases {
        let by_query = app
            .post(&format!("/v1/analyses?{query}"), "text/plain", read(SOREL))
            .await
            .problem(422);
        assert_eq!(by_query["field"], field, "{query}: {by_query}");
        let by_json = app
            .post_json("/v1/analyses", &sorel_json(body))
            .await
            .problem(422);
        assert_eq!(by_json["field"], field, "{query}: {by_json}");
        assert_eq!(by_json["detail"], by_query["detail"], "{query}");
        let mut a = args(SOREL);
        flag(&mut a);
        let e = ridespec::cli::analyze(&a, &mut Vec::new()).unwrap_err();
        // The same field, text and value as the problem document's.
        let over_http = format!(
            "{} (got {})",
            by_query["detail"].as_str().unwrap(),
            by_query["value"].as_str().unwrap()
        );
        assert_eq!(e.to_string(), over_http, "{query}");
        assert!(e.to_string().starts_with(&format!("{field}: ")), "{e}");
    }
}

#[tokio::test]
async fn the_query_the_json_and_the_flags_give_the_same_report() {
    let app = spawn_app();
    let by_query = app
        .post(
            "/v1/analyses?iri_continuous_m=2&roughness_base_m=10&roughness_threshold_m_per_km=3&iri_units=in_per_mi",
            "text/plain",
            read(SOREL),
        )
        .await;
    assert_eq!(
        by_query.status,
        200,
        "{}",
        String::from_utf8_lossy(&by_query.body)
    );
    let by_query = by_query.json();
    let by_json = app
        .post_json(
            "/v1/analyses",
            &sorel_json(json!({
                "iri": {
                    "continuous": {"base_length_m": 10.0, "step_m": 2.0},
                    "localized_roughness": {"base_length_m": 10.0, "threshold_m_per_km": 3.0}
                },
                "iri_units": "in_per_mi"
            })),
        )
        .await
        .json();
    assert_eq!(by_json, as_from_json(by_query.clone()));
    let mut a = args(SOREL);
    a.iri_continuous_m = Some(2.0);
    a.roughness_base_m = Some(10.0);
    a.roughness_threshold_m_per_km = Some(3.0);
    a.iri_units = Some("in_per_mi".into());
    let mut out = Vec::new();
    ridespec::cli::analyze(&a, &mut out).unwrap();
    assert_eq!(serde_json::from_slice::<Value>(&out).unwrap(), by_query);

    let iri = &by_query["iri"];
    let lr = &iri["localized_roughness"];
    assert_eq!(lr["base_length_m"], 10.0);
    assert_eq!(lr["threshold_m_per_km"], 3.0);
    let c = &iri["continuous"];
    assert_eq!(c["base_length_m"], 10.0);
    assert_eq!(c["step_m"], 2.0);
    let stations = c["station_m"].as_array().unwrap();
    assert!(stations.len() > 100, "{}", stations.len());
    // One value every 2 m (analytic: the decimation step).
    for w in stations.windows(2) {
        ridespec::close::assert_close(
            "series step",
            w[1].as_f64().unwrap() - w[0].as_f64().unwrap(),
            2.0,
            1e-9,
            0.0,
        );
    }
}

#[tokio::test]
async fn in_per_mi_is_63_36_times_every_m_per_km() {
    let app = spawn_app();
    let plain = app
        .post("/v1/analyses?iri_continuous_m=1", "text/plain", read(SOREL))
        .await
        .json();
    let both = app
        .post(
            "/v1/analyses?iri_continuous_m=1&iri_units=in_per_mi",
            "text/plain",
            read(SOREL),
        )
        .await
        .json();
    // Without the option no in/mi anywhere; with it, every m/km beside its in/mi.
    // No in/mi figure (the condition scheme's unit may say "in_per_mi": a value, not a figure).
    assert!(!plain.to_string().contains("in_per_mi\":"));
    let (p, b) = (&plain["iri"], &both["iri"]);
    let k = 63.36; // 1 m/km in in/mi: 1.609344 km/mi / 0.0254 m/in / 1000, exactly.
    let near = |x: &Value, y: f64| {
        ridespec::close::assert_close("in/mi", x.as_f64().unwrap(), y, 1e-12, 0.0)
    };
    near(&b["in_per_mi"], k * p["m_per_km"].as_f64().unwrap());
    assert_eq!(b["m_per_km"], p["m_per_km"]);
    let segments = b["segments"].as_array().unwrap();
    assert!(!segments.is_empty());
    for (s, ps) in segments.iter().zip(p["segments"].as_array().unwrap()) {
        near(&s["in_per_mi"], k * ps["m_per_km"].as_f64().unwrap());
    }
    near(
        &b["tracks"][0]["in_per_mi"],
        k * p["tracks"][0]["m_per_km"].as_f64().unwrap(),
    );
    let (lr, plr) = (&b["localized_roughness"], &p["localized_roughness"]);
    near(
        &lr["threshold_in_per_mi"],
        k * plr["threshold_m_per_km"].as_f64().unwrap(),
    );
    for (a, pa) in lr["areas"]
        .as_array()
        .unwrap()
        .iter()
        .zip(plr["areas"].as_array().unwrap())
    {
        near(
            &a["max_in_per_mi"],
            k * pa["max_m_per_km"].as_f64().unwrap(),
        );
    }
    let series = b["continuous"]["in_per_mi"].as_array().unwrap();
    let plain_series = p["continuous"]["m_per_km"].as_array().unwrap();
    assert_eq!(series.len(), plain_series.len());
    for (v, pv) in series.iter().zip(plain_series) {
        near(v, k * pv.as_f64().unwrap());
    }
    // Asked in JSON, the same.
    let by_json = app
        .post_json(
            "/v1/analyses",
            &sorel_json(json!({"iri": {"continuous": {}}, "iri_units": "in_per_mi"})),
        )
        .await
        .json();
    assert_eq!(by_json, as_from_json(both));
}

#[tokio::test]
async fn an_iri_option_in_the_body_and_the_query_is_refused() {
    let app = spawn_app();
    let p = app
        .post_json(
            "/v1/analyses?iri_units=in_per_mi",
            &sorel_json(json!({"iri_units": "m_per_km"})),
        )
        .await
        .problem(422);
    assert_eq!(p["field"], "iri_units");
    let p = app
        .post_json(
            "/v1/analyses?roughness_base_m=10",
            &sorel_json(json!({"iri": {"segment_length_m": 50.0}})),
        )
        .await
        .problem(422);
    assert_eq!(p["field"], "iri");
}
