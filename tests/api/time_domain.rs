//! The time domain of an analysis over every input form (issue 20): a JSON body, an upload with
//! `time_domain=true` / `time_step_m` in the query, multipart options, the CLI's `--time-domain`;
//! its CSV table and its columns in the summary; the refusals naming the field. The numbers
//! themselves are held by tests/time_domain.rs against scipy.

use crate::helpers::*;
use ridespec::cli::AnalyzeArgs;
use serde_json::{json, Value};

const TWO_TRACKS: &str = "examples/profiles/synthetic_class_c.csv";

fn ok(reply: &Reply) -> Value {
    assert_eq!(
        reply.status,
        200,
        "{}",
        String::from_utf8_lossy(&reply.body)
    );
    reply.json()
}

fn time_domains(j: &Value) -> Vec<Value> {
    j["responses"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| r["time_domain"].clone())
        .collect()
}

#[tokio::test]
async fn every_input_form_gives_the_same_time_domain_and_nothing_is_computed_unasked() {
    let app = spawn_app();
    let csv = read(TWO_TRACKS);
    let q = "units=mm&vehicle=eom-full-car&speeds_kmh=60,90";
    let upload = ok(&app
        .post(
            &format!("/v1/analyses?{q}&time_domain=true&time_step_m=25"),
            "text/csv",
            csv.clone(),
        )
        .await);
    let td = time_domains(&upload);
    assert_eq!(td.len(), 2);
    for (t, speed) in td.iter().zip([60.0, 90.0]) {
        // T = (N - 1) dx / V; one point every 25 m over 1999.9 m: 80 points.
        let duration = 19_999.0 * 0.1 / (speed / 3.6);
        assert!((t["duration_s"].as_f64().unwrap() - duration).abs() < 1e-9 * duration);
        assert_eq!(t["series"]["station_m"].as_array().unwrap().len(), 80);
        assert_eq!(t["series"]["step_m"], 25.0);
        let wheels = t["wheels"].as_object().unwrap();
        assert_eq!(
            wheels.keys().collect::<Vec<_>>(),
            ["axle_1_left", "axle_1_right", "axle_2_left", "axle_2_right"]
        );
        for name in t["series"]["tyre_force_n"].as_object().unwrap().keys() {
            assert!(wheels.contains_key(name));
        }
        assert!(t["roll"]["weighted_rms_rad_s2"].as_f64().unwrap() > 0.0);
    }
    // The same request with the options in a multipart part, and as the CLI's flags.
    let options = serde_json::to_vec(&json!({
        "vehicle": {"preset": "eom-full-car"}, "speeds_kmh": [60, 90],
        "time_domain": {"step_m": 25}
    }))
    .unwrap();
    let (ct, body) = multipart(&[
        ("profile", Some("p.csv"), &csv),
        ("options", None, &options),
    ]);
    let multi = ok(&app.post("/v1/analyses?units=mm", &ct, body).await);
    assert_eq!(time_domains(&multi), td);
    let args = AnalyzeArgs {
        files: vec![format!("{MANIFEST}/{TWO_TRACKS}").into()],
        units: Some("mm".into()),
        vehicle: Some("eom-full-car".into()),
        speeds_kmh: Some("60,90".into()),
        time_domain: true,
        time_step_m: Some(25.0),
        max_samples: 1_000_000,
        ..AnalyzeArgs::default()
    };
    let mut out = Vec::new();
    ridespec::cli::analyze(&args, &mut out).unwrap();
    let cli: Value = serde_json::from_slice(&out).unwrap();
    assert_eq!(time_domains(&cli), td);
    // A JSON body of the same tracks (in m) and `time_step_m` alone turning it on.
    let j = ok(&app
        .post(
            &format!("/v1/analyses?{q}&time_step_m=25"),
            "text/csv",
            csv.clone(),
        )
        .await);
    assert_eq!(time_domains(&j), td);
    let tracks: Vec<Vec<f64>> = (0..2)
        .map(|i| {
            let col = format!("{}_mm", ["left", "right"][i]);
            let text = String::from_utf8(csv.clone()).unwrap();
            let mut lines = text.lines().filter(|l| !l.starts_with('#'));
            let header: Vec<&str> = lines.next().unwrap().split(',').collect();
            let at = header.iter().position(|h| *h == col).unwrap();
            lines
                .map(|l| l.split(',').nth(at).unwrap().parse::<f64>().unwrap() * 1e-3)
                .collect()
        })
        .collect();
    let body = json!({
        "profile": {"tracks": tracks, "spacing_m": 0.1},
        "vehicle": {"preset": "eom-full-car"}, "speeds_kmh": [60, 90],
        "time_domain": {"step_m": 25}
    });
    let from_json = ok(&app.post_json("/v1/analyses", &body).await);
    assert_eq!(time_domains(&from_json), td);
    // Unasked, or turned off, there is none.
    for extra in ["", "&time_domain=false"] {
        let plain = ok(&app
            .post(&format!("/v1/analyses?{q}{extra}"), "text/csv", csv.clone())
            .await);
        for r in plain["responses"].as_array().unwrap() {
            assert!(r.get("time_domain").is_none());
        }
    }
}

#[tokio::test]
async fn the_time_domain_table_is_the_series_and_the_summary_carries_its_figures() {
    let app = spawn_app();
    let csv = read(TWO_TRACKS);
    let q = "units=mm&speeds_kmh=80&time_step_m=10";
    let full = ok(&app
        .post(&format!("/v1/analyses?{q}"), "text/csv", csv.clone())
        .await);
    let series = &full["responses"][0]["time_domain"]["series"];
    let table = app
        .post(
            &format!("/v1/analyses?{q}&table=time_domain"),
            "text/csv",
            csv.clone(),
        )
        .await;
    assert_eq!(table.status, 200);
    let text = String::from_utf8(table.body.to_vec()).unwrap();
    let mut lines = text.lines();
    assert_eq!(
        lines.next().unwrap(),
        "speed_kmh,station_m,time_s,seat_weighted_m_s2,pitch_weighted_rad_s2,tyre_force_n_front,tyre_force_n_rear"
    );
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|c| c.parse().unwrap()).collect())
        .collect();
    let col = |k: &str| -> Vec<f64> {
        series[k]
            .as_array()
            .unwrap()
            .iter()
            .map(|v| v.as_f64().unwrap())
            .collect()
    };
    let force = |w: &str| -> Vec<f64> {
        series["tyre_force_n"][w]
            .as_array()
            .unwrap()
            .iter()
            .map(|v| v.as_f64().unwrap())
            .collect()
    };
    assert_eq!(rows.len(), col("station_m").len());
    for (i, row) in rows.iter().enumerate() {
        // Every cell is the JSON's value to the last bit.
        assert_eq!(
            row[..],
            [
                80.0,
                col("station_m")[i],
                col("time_s")[i],
                col("seat_weighted_m_s2")[i],
                col("pitch_weighted_rad_s2")[i],
                force("front")[i],
                force("rear")[i]
            ]
        );
    }
    // Asked by name without a series, the table turns the series on at 1 m.
    let implied = app
        .post(
            "/v1/analyses?units=mm&speeds_kmh=80&table=time_domain",
            "text/csv",
            csv.clone(),
        )
        .await;
    assert_eq!(implied.status, 200);
    let body = String::from_utf8(implied.body.to_vec()).unwrap();
    // 1999.9 m every 1 m: 2000 points, and the header.
    assert_eq!(body.lines().count(), 2001);
    // The summary: the time-domain columns are the report's, under 6 KB at 16 speeds on axles.
    let sixteen = "speeds_kmh=10,20,30,40,50,60,70,80,90,100,110,120,130,140,150,160";
    let q = format!("units=mm&vehicle=eom-full-car&{sixteen}&time_domain=true");
    let full = ok(&app
        .post(&format!("/v1/analyses?{q}"), "text/csv", csv.clone())
        .await);
    let s = app
        .post(
            &format!("/v1/analyses?{q}&include=summary"),
            "text/csv",
            csv.clone(),
        )
        .await;
    assert_eq!(s.status, 200);
    assert!(
        s.body.len() < ridespec::summary::SUMMARY_TIME_DOMAIN_MAX_BYTES,
        "{} bytes",
        s.body.len()
    );
    let cols = &s.json()["responses"]["time_domain"];
    for (i, r) in full["responses"].as_array().unwrap().iter().enumerate() {
        let t = &r["time_domain"];
        assert_eq!(cols["seat_mtvv_m_s2"][i], t["seat"]["mtvv_m_s2"]);
        assert_eq!(cols["seat_vdv_m_s1_75"][i], t["seat"]["vdv_m_s1_75"]);
        assert_eq!(cols["seat_crest_factor"][i], t["seat"]["crest_factor"]);
        assert_eq!(
            cols["basic_method_sufficient"][i],
            t["seat"]["basic_method_sufficient"]
        );
        let lost: u64 = t["wheels"]
            .as_object()
            .unwrap()
            .values()
            .map(|w| w["contact_lost_count"].as_u64().unwrap())
            .sum();
        assert_eq!(cols["contact_lost_count"][i], lost);
    }
}

#[tokio::test]
async fn bad_time_domain_options_are_422s_naming_the_field() {
    let app = spawn_app();
    let csv = read(TWO_TRACKS);
    for (query, field) in [
        ("time_step_m=0", "time_domain.step_m"),
        ("time_step_m=-1", "time_domain.step_m"),
        ("time_step_m=1e7", "time_domain.step_m"),
        ("time_step_m=NaN", "time_domain.step_m"),
        ("time_domain=false&time_step_m=1", "time_step_m"),
    ] {
        let p = app
            .post(
                &format!("/v1/analyses?units=mm&{query}"),
                "text/csv",
                csv.clone(),
            )
            .await
            .problem(422);
        assert_eq!(p["field"], field, "{query}: {p}");
    }
    let p = app
        .post(
            "/v1/analyses?units=mm&time_domain=yes",
            "text/csv",
            csv.clone(),
        )
        .await
        .problem(422);
    assert_eq!(p["field"], "query", "{p}");
    // JSON: a step that is not a number, an unknown field.
    let z = class_c(4_000);
    for (td, field) in [
        (json!({"step_m": "1"}), "time_domain.step_m"),
        (json!({"step": 1}), "time_domain.step"),
        (json!(true), "time_domain"),
    ] {
        let body =
            json!({"profile": {"tracks": [z.clone()], "spacing_m": 0.25}, "time_domain": td});
        let p = app.post_json("/v1/analyses", &body).await.problem(422);
        assert_eq!(p["field"], field, "{td}: {p}");
    }
    // More simulated samples than a request may cost: 1 km/h on 0.25 m is 1.1 samples a second,
    // so 45 substeps a sample; the 16 speeds of 1 to 16 km/h take 158 substeps a sample between
    // them, 63 M samples on 400 000, over the 32 Mi a request may simulate: refused before any
    // work.
    let z = class_c(400_000);
    let speeds: Vec<f64> = (1..=16).map(f64::from).collect();
    let body = json!({"profile": {"tracks": [z], "spacing_m": 0.25}, "speeds_kmh": speeds, "time_domain": {}});
    let p = app.post_json("/v1/analyses", &body).await.problem(422);
    assert_eq!(p["field"], "time_domain", "{p}");
    // A series of more than 100 000 points: 100 km at 0.25 m every 0.5 m is 200 001.
    let body = json!({"profile": {"tracks": [class_c(400_001)], "spacing_m": 0.25},
                      "speeds_kmh": [80], "time_domain": {"step_m": 0.5}});
    let p = app.post_json("/v1/analyses", &body).await.problem(422);
    assert_eq!(p["field"], "time_domain.step_m", "{p}");
    // A vehicle the bounds let through whose stiffness is singular to working precision (two
    // axles 6e-63 m apart, a suspension of 2e-313 N/m: contract fuzzing found it): the spectral
    // analysis answers, the time domain has no static loads and says so.
    let vehicle = json!({
        "body_mass_kg": 159671550.99507448, "pitch_inertia_kg_m2": 530149520.00777465,
        "roll_inertia_kg_m2": 552669812.5177497,
        "axles": [
            {"x_m": 2.821173562885081e-83, "track_width_m": 1.1796510384924688,
             "suspension_stiffness_n_m": 1.5, "suspension_damping_n_s_m": 5.960464477539063e-08,
             "unsprung_mass_kg": 315599594.4221198, "tyre_stiffness_n_m": 299933742.8400997,
             "tyre_damping_n_s_m": 0.0, "anti_roll_stiffness_n_m_per_rad": 20531697.675569396},
            {"x_m": -5.712522454670655e-63, "track_width_m": 12.41005842263885,
             "suspension_stiffness_n_m": 2.2250738585e-313, "suspension_damping_n_s_m": 815856208.603115,
             "unsprung_mass_kg": 999999999.9999999, "tyre_stiffness_n_m": 223121079.1475549,
             "anti_roll_stiffness_n_m_per_rad": 647936912.2600539}
        ]
    });
    let profile = json!({"tracks": [class_c(4_000)], "spacing_m": 0.25});
    let spectral = app
        .post_json(
            "/v1/analyses",
            &json!({"profile": profile, "vehicle": vehicle}),
        )
        .await;
    assert_eq!(spectral.status, 200);
    let body = json!({"profile": profile, "vehicle": vehicle, "time_domain": {}});
    let p = app.post_json("/v1/analyses", &body).await.problem(422);
    assert_eq!(p["field"], "vehicle", "{p}");
}
