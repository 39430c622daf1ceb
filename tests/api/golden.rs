//! Golden outputs of the examples of README.md and docs/ (docs_examples.rs holds this list to
//! them), byte for byte: they guard refactors of the request
//! path (the numbers themselves are held to independent references elsewhere). A change that
//! means to change a response regenerates them with `RIDESPEC_BLESS=1 cargo test --test api
//! golden` and says why in its commit.

use crate::helpers::*;
use serde_json::json;

/// The examples with a golden file: (file name, method path, content type, body).
pub(crate) fn examples() -> Vec<(&'static str, &'static str, String, Vec<u8>)> {
    let vehicle = json!({"vehicle": {
        "body_mass_kg": 1210, "pitch_inertia_kg_m2": 1830, "cg_to_front_axle_m": 1.17, "cg_to_rear_axle_m": 1.63,
        "front": {"suspension_stiffness_n_m": 26500, "suspension_damping_n_s_m": 1520, "unsprung_mass_kg": 41,
                  "tyre_stiffness_n_m": 205000, "tyre_damping_n_s_m": 140},
        "rear":  {"suspension_stiffness_n_m": 21800, "suspension_damping_n_s_m": 1290, "unsprung_mass_kg": 46.5,
                  "tyre_stiffness_n_m": 198000}}});
    // The README makes this one with Python's math.sin; Rust's gives the same profile here, which
    // is all a golden file needs (the same input every run).
    let elevations: Vec<f64> = (0..4000)
        .map(|i| 0.004 * (0.07 * i as f64).sin() + 0.001 * (1.3 * i as f64).sin())
        .collect();
    let (multipart_type, multipart_body) = multipart(&[
        (
            "profile",
            Some("sorel_profile_2_irregular.txt"),
            &read("examples/profiles/sorel_profile_2_irregular.txt"),
        ),
        (
            "options",
            None,
            br#"{"speeds_kmh":[80],"iri":{"segment_length_m":50}}"#,
        ),
    ]);
    let json = |v: serde_json::Value| serde_json::to_vec(&v).unwrap();
    vec![
        (
            "analyses-text.json",
            "/v1/analyses?speeds_kmh=25.6,120",
            "text/plain".into(),
            read("examples/profiles/sorel_profile_1.txt"),
        ),
        (
            "analyses-table-iri-segments.csv",
            "/v1/analyses?table=iri_segments",
            "text/plain".into(),
            read("examples/profiles/sorel_profile_1.txt"),
        ),
        (
            "charts-psd.svg",
            "/v1/charts/psd?name=sorel_profile_1.txt",
            "text/plain".into(),
            read("examples/profiles/sorel_profile_1.txt"),
        ),
        (
            "analyses-summary.json",
            "/v1/analyses?include=summary",
            "text/plain".into(),
            read("examples/profiles/sorel_profile_1.txt"),
        ),
        (
            "analyses-csv-two-tracks.json",
            "/v1/analyses?units=mm&speeds_kmh=80&iri_segment_m=200",
            "text/csv".into(),
            read("examples/profiles/synthetic_class_c.csv"),
        ),
        (
            "analyses-multipart.json",
            "/v1/analyses",
            multipart_type,
            multipart_body,
        ),
        (
            "analyses-json.json",
            "/v1/analyses",
            "application/json".into(),
            json(
                json!({"profile": {"elevations": elevations, "spacing_m": 0.25}, "speeds_kmh": [60]}),
            ),
        ),
        (
            "analyses-json-422.json",
            "/v1/analyses",
            "application/json".into(),
            json(json!({"profile": {"elevations": [0.0, 0.001, 0.003], "spacing_m": 0}})),
        ),
        (
            "modes-default.json",
            "/v1/vehicle/modes",
            "application/json".into(),
            Vec::new(),
        ),
        (
            "modes-parameters.json",
            "/v1/vehicle/modes",
            "application/json".into(),
            json(vehicle),
        ),
        (
            "response-class-c.json",
            "/v1/vehicle/response",
            "application/json".into(),
            json(
                json!({"speeds_kmh": [25.6, 120], "road": {"iso_class": "C"}, "frequency": {"points": 200, "scale": "log"}}),
            ),
        ),
    ]
}

fn check_or_bless(name: &str, got: &[u8]) {
    let path = format!("{MANIFEST}/tests/golden/{name}");
    if std::env::var_os("RIDESPEC_BLESS").is_some() {
        std::fs::write(&path, got).unwrap();
        return;
    }
    let want = std::fs::read(&path).unwrap_or_else(|e| panic!("{path}: {e}"));
    assert!(
        got == want.as_slice(),
        "{name} differs from its golden file ({} bytes now, {} in the file)",
        got.len(),
        want.len()
    );
}

#[tokio::test]
async fn the_readme_examples_answer_as_their_golden_files() {
    let app = spawn_app();
    for (name, path, content_type, body) in examples() {
        let reply = app.post(path, &content_type, body).await;
        let mut got = format!("{} {}\n", reply.status.as_u16(), reply.content_type()).into_bytes();
        got.extend_from_slice(&reply.body);
        check_or_bless(name, &got);
    }
}

#[test]
fn the_readme_cli_example_prints_its_golden_file() {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_ridespec"))
        .current_dir(MANIFEST)
        .args([
            "analyze",
            "examples/profiles/sorel_profile_1.txt",
            "--speeds-kmh",
            "25.6,120",
            "--pretty",
        ])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    check_or_bless("cli-analyze.json", &out.stdout);
}
