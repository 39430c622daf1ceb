//! Vehicles on axles over every input form (issue 19): a JSON body, an upload with its options in
//! the query (`left=` / `right=` choosing the wheel paths), multipart, and the CLI; the presets;
//! the refusals naming the field. The numbers themselves are held by tests/axles.rs against numpy.

use crate::helpers::*;
use ridespec::cli::AnalyzeArgs;
use serde_json::{json, Value};

const TWO_TRACKS: &str = "examples/profiles/synthetic_class_c.csv";

fn truck() -> Value {
    let axle = |x: f64, t: f64, k: f64, m: f64, kt: f64| {
        json!({"x_m": x, "track_width_m": t, "suspension_stiffness_n_m": k,
               "suspension_damping_n_s_m": 0.04 * k, "unsprung_mass_kg": m,
               "tyre_stiffness_n_m": kt, "tyre_damping_n_s_m": 500.0})
    };
    json!({"body_mass_kg": 9000.0, "pitch_inertia_kg_m2": 40000.0, "roll_inertia_kg_m2": 6000.0,
           "axles": [axle(2.8, 2.05, 3e5, 350.0, 9e5), axle(-1.6, 1.85, 5e5, 500.0, 1.8e6),
                     axle(-2.95, 1.85, 4.5e5, 480.0, 1.7e6)]})
}

fn wheel_names(r: &Value) -> Vec<String> {
    r["tyre_load"]
        .as_object()
        .unwrap()
        .keys()
        .cloned()
        .collect()
}

#[tokio::test]
async fn a_truck_over_json_has_nine_modes_roll_and_per_wheel_loads() {
    let app = spawn_app();
    let z = class_c(20_000);
    let right: Vec<f64> = class_c(20_001)[1..].to_vec();
    let body = json!({
        "profile": {"tracks": [z, right], "spacing_m": 0.1},
        "vehicle": truck(),
        "speeds_kmh": [60.0],
        "comfort": {"seat_x_m": 2.0, "seat_y_m": 0.5}
    });
    let reply = app.post_json("/v1/analyses", &body).await;
    assert_eq!(
        reply.status,
        200,
        "{}",
        String::from_utf8_lossy(&reply.body)
    );
    let j = reply.json();
    assert_eq!(j["modes"].as_array().unwrap().len(), 9);
    assert_eq!(j["vehicle"]["axles"].as_array().unwrap().len(), 3);
    let r = &j["responses"][0];
    assert!(r["roll_acceleration_rms_rad_s2"].as_f64().unwrap() > 0.0);
    assert_eq!(r["comfort"]["seat_y_m"], 0.5);
    assert!(r["comfort"]["weighted_roll_rms_rad_s2"].as_f64().unwrap() > 0.0);
    assert_eq!(wheel_names(r).len(), 6);
    for name in wheel_names(r) {
        let l = &r["tyre_load"][&name];
        let dlc = l["dlc"].as_f64().unwrap();
        let stress = l["road_stress_factor"].as_f64().unwrap();
        assert!((stress - (1.0 + 6.0 * dlc * dlc + 3.0 * dlc.powi(4))).abs() < 1e-12);
        assert!(r["suspension_travel_rms_m"][&name].as_f64().unwrap() > 0.0);
    }
    assert_eq!(
        r["roll_inertance"]["magnitude"].as_array().unwrap().len(),
        400
    );
}

#[tokio::test]
async fn an_upload_chooses_its_wheel_paths_by_left_and_right_and_a_mirror_rolls_alike() {
    let app = spawn_app();
    let q = |l: &str, r: &str| {
        format!("/v1/analyses?units=mm&vehicle=eom-full-car&speeds_kmh=80&include=summary&left={l}&right={r}")
    };
    let a = app
        .post(&q("left_mm", "right_mm"), "text/csv", read(TWO_TRACKS))
        .await;
    assert_eq!(a.status, 200, "{}", String::from_utf8_lossy(&a.body));
    let b = app.post(&q("3", "2"), "text/csv", read(TWO_TRACKS)).await;
    assert_eq!(b.status, 200);
    let full = app
        .post(
            "/v1/analyses?units=mm&vehicle=eom-full-car&speeds_kmh=80",
            "text/csv",
            read(TWO_TRACKS),
        )
        .await
        .json();
    let roll = full["responses"][0]["roll_acceleration_rms_rad_s2"]
        .as_f64()
        .unwrap();
    assert!(roll > 0.0);
    // The preset is left/right symmetric: the mirrored road (tracks swapped) gives the same RMS.
    let (ja, jb) = (a.json(), b.json());
    let heave = |j: &Value| {
        j["responses"]["vertical_acceleration_rms_m_s2"][0]
            .as_f64()
            .unwrap()
    };
    assert!(
        (heave(&ja) - heave(&jb)).abs() <= 1e-9 * heave(&ja),
        "{ja} {jb}"
    );
    let one = app
        .post(
            "/v1/analyses?units=mm&vehicle=eom-full-car&speeds_kmh=80&tracks=2",
            "text/csv",
            read(TWO_TRACKS),
        )
        .await
        .json();
    let warned = one["warnings"]
        .as_array()
        .unwrap()
        .iter()
        .any(|w| w.as_str().unwrap().contains("roll is not excited"));
    assert!(warned, "{}", one["warnings"]);
    let p = app
        .post(
            "/v1/analyses?units=mm&left=left_mm",
            "text/csv",
            read(TWO_TRACKS),
        )
        .await
        .problem(422);
    assert_eq!(p["field"], "right");
    let p = app
        .post(
            "/v1/analyses?units=mm&left=2&right=3&tracks=2,3",
            "text/csv",
            read(TWO_TRACKS),
        )
        .await
        .problem(422);
    assert_eq!(p["field"], "left");
}

#[tokio::test]
async fn multipart_options_and_the_cli_take_a_vehicle_on_axles() {
    let app = spawn_app();
    let options = serde_json::to_vec(&json!({"vehicle": truck(), "speeds_kmh": [50]})).unwrap();
    let profile = read(TWO_TRACKS);
    let (ct, body) = multipart(&[
        ("profile", Some("p.csv"), &profile),
        ("options", None, &options),
    ]);
    let reply = app.post("/v1/analyses?units=mm", &ct, body).await;
    assert_eq!(
        reply.status,
        200,
        "{}",
        String::from_utf8_lossy(&reply.body)
    );
    let http = reply.json();
    assert_eq!(http["modes"].as_array().unwrap().len(), 9);

    let dir = std::env::temp_dir().join(format!("ridespec-axles-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("truck.json");
    std::fs::write(&file, serde_json::to_vec(&truck()).unwrap()).unwrap();
    let args = AnalyzeArgs {
        files: vec![format!("{MANIFEST}/{TWO_TRACKS}").into()],
        units: Some("mm".into()),
        vehicle: Some(file.to_string_lossy().into()),
        speeds_kmh: Some("50".into()),
        max_samples: 1_000_000,
        ..AnalyzeArgs::default()
    };
    let mut out = Vec::new();
    ridespec::cli::analyze(&args, &mut out).unwrap();
    let cli: Value = serde_json::from_slice(&out).unwrap();
    assert_eq!(cli["responses"], http["responses"]);
    assert_eq!(cli["modes"], http["modes"]);
    std::fs::remove_dir_all(dir).ok();
}

#[tokio::test]
async fn bad_axles_are_422s_naming_the_field_and_the_presets_say_their_model() {
    let app = spawn_app();
    let mut v = truck();
    v["axles"][1]["x_m"] = json!(5.0);
    let p = app
        .post_json("/v1/vehicle/modes", &json!({"vehicle": v}))
        .await
        .problem(422);
    assert_eq!(p["field"], "vehicle.axles[1].x_m", "{p}");
    let mut v = truck();
    v["axles"] = json!([truck()["axles"][0]]);
    let p = app
        .post_json("/v1/vehicle/modes", &json!({"vehicle": v}))
        .await
        .problem(422);
    assert_eq!(p["field"], "vehicle.axles", "{p}");
    let mut v = truck();
    v["axles"][0]["track_width_m"] = json!(0.0);
    let p = app
        .post_json(
            "/v1/vehicle/response",
            &json!({"vehicle": v, "speeds_kmh": [50]}),
        )
        .await
        .problem(422);
    assert_eq!(p["field"], "vehicle.axles[0].track_width_m", "{p}");

    let presets = app.get("/v1/vehicle/presets").await.json();
    let eom = presets
        .as_array()
        .unwrap()
        .iter()
        .find(|p| p["name"] == "eom-full-car")
        .unwrap();
    assert_eq!(
        (eom["model"].as_str(), eom["dofs"].as_u64()),
        (Some("axles"), Some(7))
    );
    assert!(eom["source"].as_str().unwrap().contains("EoM.jl"));
    assert_eq!(presets[0]["name"], "barbosa-2011");
    assert_eq!(
        (presets[0]["model"].as_str(), presets[0]["dofs"].as_u64()),
        (Some("half-car"), Some(4))
    );
    // The preset's modes over HTTP: seven, the undamped values of tests/axles.rs within damping's shift.
    let modes = app
        .post_json(
            "/v1/vehicle/modes",
            &json!({"vehicle": {"preset": "eom-full-car"}}),
        )
        .await;
    assert_eq!(modes.json()["modes"].as_array().unwrap().len(), 7);
    // The shape's DOFs in DOF order, as written (a JSON object's order is the answer's own).
    let text = String::from_utf8(modes.body.to_vec()).unwrap();
    let shape = &text[text.find("\"shape\":{").unwrap()..];
    let at = |k: &str| shape.find(&format!("\"{k}\":")).unwrap();
    let order = [
        "z_body",
        "pitch",
        "roll",
        "axle_1_left",
        "axle_1_right",
        "axle_2_left",
        "axle_2_right",
    ];
    assert!(order.windows(2).all(|w| at(w[0]) < at(w[1])), "{shape}");
    // A model road's sweep for the truck has per-wheel rows.
    let sweep = app
        .post_json(
            "/v1/vehicle/response",
            &json!({"vehicle": truck(), "speeds": {"from_kmh": 40, "to_kmh": 100, "step_kmh": 20}, "road": {"iso_class": "C"}}),
        )
        .await
        .json();
    let rows = sweep["speed_sweep"].as_array().unwrap();
    assert_eq!(rows.len(), 4);
    assert_eq!(rows[0]["wheels"].as_object().unwrap().len(), 6);
    assert!(rows[0]["roll_acceleration_rms_rad_s2"].as_f64().unwrap() > 0.0);
}
