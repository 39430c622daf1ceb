//! Comfort and speed sweeps through the one request path (issue 10): the seat and the range in a
//! JSON body, a query string and the CLI's flags; the refusals the issue names, over HTTP and
//! the CLI alike; a sweep row is the listed speed's figures.

use crate::helpers::*;
use ridespec::cli::AnalyzeArgs;
use serde_json::{json, Value};

const SOREL: &str = "examples/profiles/sorel_profile_1.txt";

/// A list of speeds, a range and a seat, as a query string or CLI flags give them.
type Flags<'a> = (Option<&'a str>, Option<&'a str>, Option<f64>);

fn args(speeds_kmh: Option<&str>, speeds: Option<&str>, seat_x_m: Option<f64>) -> AnalyzeArgs {
    AnalyzeArgs {
        files: vec![format!("{MANIFEST}/{SOREL}").into()],
        speeds_kmh: speeds_kmh.map(Into::into),
        speeds: speeds.map(Into::into),
        seat_x_m,
        max_samples: 1_000_000,
        ..AnalyzeArgs::default()
    }
}

/// The query string of the same options as [`args`].
fn query(speeds_kmh: Option<&str>, speeds: Option<&str>, seat_x_m: Option<f64>) -> String {
    let mut q = Vec::new();
    if let Some(s) = speeds_kmh {
        q.push(format!("speeds_kmh={s}"));
    }
    if let Some(s) = speeds {
        q.push(format!("speeds={s}"));
    }
    if let Some(x) = seat_x_m {
        q.push(format!("seat_x_m={x}"));
    }
    q.join("&")
}

#[tokio::test]
async fn bad_seats_and_ranges_are_422s_naming_the_field_over_http_and_the_cli_alike() {
    let app = spawn_app();
    // (list, range, seat, the field named)
    let cases: [(Flags, &str); 7] = [
        ((None, None, Some(100.5)), "comfort.seat_x_m"),
        ((None, None, Some(-101.0)), "comfort.seat_x_m"),
        ((None, Some("20:120:0"), None), "speeds.step_kmh"),
        ((None, Some("130:120:5"), None), "speeds.to_kmh"),
        ((None, Some("1:500:0.5"), None), "speeds"),
        ((Some("80"), Some("20:120:5"), None), "speeds"),
        ((None, Some("20:120"), None), "speeds"),
    ];
    for ((list, range, seat), field) in cases {
        let q = query(list, range, seat);
        let p = app
            .post(&format!("/v1/analyses?{q}"), "text/plain", read(SOREL))
            .await
            .problem(422);
        assert_eq!(p["field"], field, "{q}: {p}");
        let e = ridespec::cli::analyze(&args(list, range, seat), &mut Vec::new()).unwrap_err();
        let detail = p["detail"].as_str().unwrap();
        let value = p["value"].as_str().unwrap();
        assert_eq!(e.to_string(), format!("{detail} (got {value})"), "{q}");
    }
}

#[tokio::test]
async fn json_bodies_refuse_the_same_options_by_the_same_fields() {
    let app = spawn_app();
    let profile = json!({"elevations": class_c(4000), "spacing_m": 0.1});
    let road = json!({"iso_class": "C"});
    let range =
        |from: f64, to: f64, step: f64| json!({"from_kmh": from, "to_kmh": to, "step_kmh": step});
    let cases = [
        (json!({"comfort": {"seat_x_m": 100.01}}), "comfort.seat_x_m"),
        (
            json!({"speeds": range(20.0, 120.0, 0.0)}),
            "speeds.step_kmh",
        ),
        (json!({"speeds": range(130.0, 120.0, 5.0)}), "speeds.to_kmh"),
        (json!({"speeds": range(1.0, 500.0, 0.5)}), "speeds"),
        (
            json!({"speeds": range(20.0, 120.0, 5.0), "speeds_kmh": [80]}),
            "speeds",
        ),
    ];
    for (options, field) in cases {
        let mut analysis = options.clone();
        analysis["profile"] = profile.clone();
        let p = app.post_json("/v1/analyses", &analysis).await.problem(422);
        assert_eq!(p["field"], field, "analyses {options}: {p}");
        let mut response = options.clone();
        response["road"] = road.clone();
        if response.get("speeds").is_none() {
            response["speeds_kmh"] = json!([80]);
        }
        let p = app
            .post_json("/v1/vehicle/response", &response)
            .await
            .problem(422);
        assert_eq!(p["field"], field, "vehicle/response {options}: {p}");
    }
    // A sweep is RMS values on a road: without one it is refused naming the road.
    let p = app
        .post_json(
            "/v1/vehicle/response",
            &json!({"speeds": range(20.0, 120.0, 5.0)}),
        )
        .await
        .problem(422);
    assert_eq!(p["field"], "road");
    // Neither a list nor a range.
    let p = app
        .post_json("/v1/vehicle/response", &json!({"road": road}))
        .await
        .problem(422);
    assert_eq!(p["field"], "speeds_kmh");
    // An option in the body and the query: the rule of every option given twice.
    let p = app
        .post(
            "/v1/analyses?seat_x_m=0.6",
            "application/json",
            serde_json::to_vec(&json!({"profile": profile, "comfort": {"seat_x_m": 0.6}})).unwrap(),
        )
        .await
        .problem(422);
    assert_eq!(p["field"], "comfort");
    let p = app
        .post(
            "/v1/analyses?speeds=20:120:5",
            "application/json",
            serde_json::to_vec(&json!({"profile": profile, "speeds_kmh": [80]})).unwrap(),
        )
        .await
        .problem(422);
    assert_eq!(p["field"], "speeds");
}

/// The row figures of a listed response, in the sweep row's names.
fn row_of(r: &Value) -> Value {
    json!({
        "speed_kmh": r["speed_kmh"],
        "vertical_acceleration_rms_m_s2": r["vertical_acceleration_rms_m_s2"],
        "pitch_acceleration_rms_rad_s2": r["pitch_acceleration_rms_rad_s2"],
        "weighted_vertical_rms_m_s2": r["comfort"]["weighted_vertical_rms_m_s2"],
        "vibration_total_value_m_s2": r["comfort"]["vibration_total_value_m_s2"],
        "dlc_front": r["tyre_load"]["front"]["dlc"],
        "dlc_rear": r["tyre_load"]["rear"]["dlc"],
        "contact_loss_probability_front": r["tyre_load"]["front"]["contact_loss_probability"],
        "contact_loss_probability_rear": r["tyre_load"]["rear"]["contact_loss_probability"],
    })
}

#[tokio::test]
async fn a_sweep_speed_gives_the_listed_speeds_figures_through_the_api() {
    let app = spawn_app();
    let road = json!({"gd_n0_m3": 64e-6, "waviness": 2.0});
    let seat = json!({"seat_x_m": 0.6});
    let listed = app
        .post_json(
            "/v1/vehicle/response",
            &json!({"speeds_kmh": [25, 80, 120], "road": road, "comfort": seat}),
        )
        .await;
    assert_eq!(
        listed.status,
        200,
        "{}",
        String::from_utf8_lossy(&listed.body)
    );
    let listed = listed.json();
    assert!(listed.get("speed_sweep").is_none());
    let sweep = app
        .post_json(
            "/v1/vehicle/response",
            &json!({"speeds": {"from_kmh": 20, "to_kmh": 120, "step_kmh": 5}, "road": road, "comfort": seat}),
        )
        .await
        .json();
    assert_eq!(sweep["responses"], json!([]));
    let rows = sweep["speed_sweep"].as_array().unwrap();
    assert_eq!(rows.len(), 21);
    for r in listed["responses"].as_array().unwrap() {
        assert_eq!(r["comfort"]["seat_x_m"], 0.6);
        let row = rows
            .iter()
            .find(|row| row["speed_kmh"] == r["speed_kmh"])
            .unwrap();
        assert_eq!(*row, row_of(r));
        assert!(row["weighted_vertical_rms_m_s2"].is_f64());
    }
    // The same on a measured profile, through /v1/analyses.
    let listed = app
        .post(
            "/v1/analyses?speeds_kmh=40,80&seat_x_m=-0.5",
            "text/plain",
            read(SOREL),
        )
        .await
        .json();
    let sweep = app
        .post(
            "/v1/analyses?speeds=20:120:20&seat_x_m=-0.5",
            "text/plain",
            read(SOREL),
        )
        .await
        .json();
    let rows = sweep["speed_sweep"].as_array().unwrap();
    assert_eq!(rows.len(), 6);
    for r in listed["responses"].as_array().unwrap() {
        let row = rows
            .iter()
            .find(|row| row["speed_kmh"] == r["speed_kmh"])
            .unwrap();
        assert_eq!(*row, row_of(r));
    }
}

#[tokio::test]
async fn the_clis_speeds_and_seat_flags_are_the_querys_parameters() {
    let app = spawn_app();
    let http = app
        .post(
            "/v1/analyses?speeds=20:120:10&seat_x_m=0.6",
            "text/plain",
            read(SOREL),
        )
        .await
        .json();
    let mut out = Vec::new();
    ridespec::cli::analyze(&args(None, Some("20:120:10"), Some(0.6)), &mut out).unwrap();
    let cli: Value = serde_json::from_slice(&out).unwrap();
    assert_eq!(cli, http);
    assert_eq!(cli["speed_sweep"].as_array().unwrap().len(), 11);
    assert_eq!(cli["responses"], json!([]));
}
