//! `Accept: text/csv` with `table=` and `include=` on `POST /v1/analyses`: every table, read
//! back with the `csv` crate, holds the numbers of the JSON report of the same request to the
//! last bit; the JSON's shapes hold exactly the report's values; bad output options are 422s
//! naming the field and the value.

use crate::helpers::*;
use axum::body::Body;
use axum::http::{header, Request};
use serde_json::{json, Value};

const SOREL: &str = "examples/profiles/sorel_profile_1.txt";

/// What a table's columns are in the JSON: the column name and its values, one per row.
type Columns = Vec<(&'static str, Vec<Value>)>;

/// A bad request: its query, Accept, and the problem's field, value and words of its detail.
type Case<'a> = (
    &'a str,
    Option<&'a str>,
    &'a str,
    Option<&'a str>,
    &'a [&'a str],
);

/// A summary column's name and where each of its values is in a `responses[]` entry.
type Column<'a> = (&'a str, &'a dyn Fn(&Value) -> Value);

async fn post_with(app: &TestApp, query: &str, accept: Option<&str>, body: Vec<u8>) -> Reply {
    let mut req =
        Request::post(format!("/v1/analyses?{query}")).header(header::CONTENT_TYPE, "text/plain");
    if let Some(a) = accept {
        req = req.header(header::ACCEPT, a);
    }
    app.send(req.body(Body::from(body)).unwrap()).await
}

async fn csv_of(app: &TestApp, query: &str) -> Reply {
    post_with(app, query, Some("text/csv"), read(SOREL)).await
}

/// `key` of every object of `rows`.
fn field(rows: &Value, key: &str) -> Vec<Value> {
    rows.as_array()
        .unwrap_or_else(|| panic!("not an array: {rows}"))
        .iter()
        .map(|r| r[key].clone())
        .collect()
}

fn array(v: &Value) -> Vec<Value> {
    v.as_array()
        .unwrap_or_else(|| panic!("not an array: {v}"))
        .clone()
}

/// The JSON report's values of each column of table `name`, in the table's column order.
fn json_columns(name: &str, report: &Value) -> Columns {
    let iri = &report["iri"];
    match name {
        "psd" => vec![
            (
                "spatial_frequency_cpm",
                array(&report["psd"]["spatial_frequency_cpm"]),
            ),
            ("gd_m3", array(&report["psd"]["gd_m3"])),
        ],
        "bands" => ["center_cpm", "lower_cpm", "upper_cpm", "gd_m3", "bins"]
            .map(|k| (k, field(&report["psd"]["bands"], k)))
            .to_vec(),
        "iri_segments" => ["start_m", "end_m", "m_per_km", "in_per_mi", "condition"]
            .map(|k| (k, field(&iri["segments"], k)))
            .to_vec(),
        "continuous_iri" => ["station_m", "m_per_km", "in_per_mi"]
            .map(|k| (k, array(&iri["continuous"][k])))
            .to_vec(),
        "localized_roughness" => [
            "start_m",
            "end_m",
            "length_m",
            "max_m_per_km",
            "max_in_per_mi",
        ]
        .map(|k| (k, field(&iri["localized_roughness"]["areas"], k)))
        .to_vec(),
        "responses" => {
            let speeds = array(&report["responses"]);
            let flat = |f: &dyn Fn(&Value) -> Vec<Value>| speeds.iter().flat_map(f).collect();
            vec![
                (
                    "speed_kmh",
                    flat(&|s| vec![s["speed_kmh"].clone(); array(&s["frequency_hz"]).len()]),
                ),
                ("frequency_hz", flat(&|s| array(&s["frequency_hz"]))),
                (
                    "vertical_inertance_magnitude_m_s2_per_m",
                    flat(&|s| array(&s["vertical_inertance"]["magnitude"])),
                ),
                (
                    "vertical_inertance_phase_deg",
                    flat(&|s| array(&s["vertical_inertance"]["phase_deg"])),
                ),
                (
                    "pitch_inertance_magnitude_rad_s2_per_m",
                    flat(&|s| array(&s["pitch_inertance"]["magnitude"])),
                ),
                (
                    "pitch_inertance_phase_deg",
                    flat(&|s| array(&s["pitch_inertance"]["phase_deg"])),
                ),
                (
                    "road_input_psd_m2_hz",
                    flat(&|s| array(&s["road_input_psd_m2_hz"])),
                ),
                (
                    "vertical_acceleration_psd_m2_s4_hz",
                    flat(&|s| array(&s["vertical_acceleration_psd"])),
                ),
                (
                    "pitch_acceleration_psd_rad2_s4_hz",
                    flat(&|s| array(&s["pitch_acceleration_psd"])),
                ),
            ]
        }
        "speed_sweep" => [
            "speed_kmh",
            "vertical_acceleration_rms_m_s2",
            "pitch_acceleration_rms_rad_s2",
            "weighted_vertical_rms_m_s2",
            "vibration_total_value_m_s2",
            "dlc_front",
            "dlc_rear",
            "contact_loss_probability_front",
            "contact_loss_probability_rear",
        ]
        .map(|k| (k, field(&report["speed_sweep"], k)))
        .to_vec(),
        other => panic!("no table {other}"),
    }
}

/// A column name carries its unit, or is a count or a ratio.
fn has_unit(column: &str) -> bool {
    const UNITS: [&str; 14] = [
        "_m",
        "_cpm",
        "_m3",
        "m_per_km",
        "in_per_mi",
        "_hz",
        "_kmh",
        "_deg",
        "_m_s2",
        "_rad_s2",
        "_per_m",
        "_m2_hz",
        "_s4_hz",
        "_n",
    ];
    const NO_UNIT: [&str; 6] = [
        "bins",
        "condition",
        "dlc_front",
        "dlc_rear",
        "contact_loss_probability_front",
        "contact_loss_probability_rear",
    ];
    UNITS.iter().any(|u| column.ends_with(u)) || NO_UNIT.contains(&column)
}

/// The CSV's header is exactly the columns, each with its unit, and every cell is the JSON's
/// number to the last bit (parsed as f64 both), or empty where the JSON has `null`.
fn assert_table_equals_json(name: &str, csv_text: &str, report: &Value) -> usize {
    let want = json_columns(name, report);
    let mut reader = csv::Reader::from_reader(csv_text.as_bytes());
    let header: Vec<String> = reader.headers().unwrap().iter().map(String::from).collect();
    assert_eq!(
        header,
        want.iter().map(|(c, _)| *c).collect::<Vec<_>>(),
        "{name}: header"
    );
    for h in &header {
        assert!(has_unit(h), "{name}: column {h} has no unit in its name");
    }
    let rows: Vec<csv::StringRecord> = reader.records().map(Result::unwrap).collect();
    for (c, (column, values)) in want.iter().enumerate() {
        assert_eq!(rows.len(), values.len(), "{name}.{column}: rows");
        for (i, (row, v)) in rows.iter().zip(values).enumerate() {
            let cell = &row[c];
            // A text column (the segments' condition) is the JSON's string.
            if let Some(text) = v.as_str() {
                assert_eq!(cell, text, "{name}.{column}[{i}]");
                continue;
            }
            match v.as_f64() {
                Some(v) => assert_eq!(
                    cell.parse::<f64>()
                        .unwrap_or_else(|e| panic!("{name}.{column}[{i}] {cell:?}: {e}"))
                        .to_bits(),
                    v.to_bits(),
                    "{name}.{column}[{i}]: {cell} against {v}"
                ),
                None => {
                    assert!(v.is_null(), "{name}.{column}[{i}]: {v}");
                    assert_eq!(cell, "", "{name}.{column}[{i}]: null is an empty cell");
                }
            }
        }
    }
    rows.len()
}

#[tokio::test]
async fn every_table_equals_the_json_report_of_the_same_request_to_the_last_bit() {
    let app = spawn_app();
    // Listed speeds (for `responses`), and a sweep (for `speed_sweep`; a range replaces the
    // list): each with the continuous IRI and in/mi, so every optional column is there. 5 km/h
    // is below the profile's covered band: the sweep's first row is null.
    let listed = "iri_continuous_m=1&iri_units=in_per_mi&roughness_threshold_m_per_km=3";
    let sweep = "speeds=5:120:5&iri_continuous_m=2&iri_units=in_per_mi&frequency_min_hz=3";
    for (options, tables) in [
        (
            listed,
            &[
                "psd",
                "bands",
                "iri_segments",
                "continuous_iri",
                "localized_roughness",
                "responses",
            ][..],
        ),
        (sweep, &["speed_sweep", "continuous_iri"][..]),
    ] {
        let report = post_with(&app, options, None, read(SOREL)).await;
        assert_eq!(report.status, 200);
        let report = report.json();
        for name in tables {
            let r = csv_of(&app, &format!("{options}&table={name}")).await;
            assert_eq!(
                r.status,
                200,
                "{name}: {}",
                String::from_utf8_lossy(&r.body)
            );
            assert_eq!(r.content_type(), "text/csv; charset=utf-8");
            assert_eq!(
                r.headers[header::CONTENT_DISPOSITION],
                format!("attachment; filename=\"{name}.csv\"")
            );
            let vary: Vec<_> = r.headers.get_all(header::VARY).iter().collect();
            assert_eq!(vary, ["accept-encoding", "accept"]);
            let text = std::str::from_utf8(&r.body).unwrap();
            let rows = assert_table_equals_json(name, text, &report);
            assert!(rows > 0, "{name} is empty");
        }
    }
    // The sweep's first speed has no figures: empty cells, as the JSON's nulls.
    let r = csv_of(&app, &format!("{sweep}&table=speed_sweep")).await;
    let text = String::from_utf8(r.body.to_vec()).unwrap();
    assert!(text.lines().nth(1).unwrap().starts_with("5.0,,"), "{text}");
}

#[tokio::test]
async fn a_table_without_accept_or_with_any_is_csv_and_json_bodies_take_the_output_options_too() {
    let app = spawn_app();
    for accept in [
        None,
        Some("*/*"),
        Some("text/*"),
        Some("text/csv;q=0.5, */*;q=0.1"),
    ] {
        let r = post_with(&app, "table=bands", accept, read(SOREL)).await;
        assert_eq!(r.status, 200, "{accept:?}");
        assert!(r.content_type().starts_with("text/csv"), "{accept:?}");
    }
    // A JSON body reads `table` and `include` from its query string too.
    let profile: Vec<f64> = class_c(4000);
    let body =
        json!({"profile": {"elevations": profile, "spacing_m": 0.1}, "iri": {"continuous": {}}});
    let send = |query: &str, accept: &str| {
        app.send(
            Request::post(format!("/v1/analyses?{query}"))
                .header(header::CONTENT_TYPE, "application/json")
                .header(header::ACCEPT, accept)
                .body(Body::from(serde_json::to_vec(&body).unwrap()))
                .unwrap(),
        )
    };
    let full = send("", "application/json").await;
    assert_eq!(full.status, 200);
    let full = full.json();
    let r = send("table=continuous_iri", "text/csv").await;
    assert_eq!(r.status, 200, "{}", String::from_utf8_lossy(&r.body));
    let text = std::str::from_utf8(&r.body).unwrap();
    assert!(text.starts_with("station_m,m_per_km\n"), "{}", &text[..40]);
    let mut reader = csv::Reader::from_reader(text.as_bytes());
    let cells: Vec<f64> = reader
        .records()
        .map(|r| r.unwrap()[1].parse().unwrap())
        .collect();
    let want: Vec<f64> = array(&full["iri"]["continuous"]["m_per_km"])
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect();
    assert_eq!(
        cells.iter().map(|v| v.to_bits()).collect::<Vec<_>>(),
        want.iter().map(|v| v.to_bits()).collect::<Vec<_>>()
    );
    let r = send("include=iri,modes", "application/json").await;
    assert_eq!(r.status, 200);
    let v = r.json();
    assert_eq!(v.as_object().unwrap().len(), 2);
    assert_eq!(v["iri"], full["iri"]);
    assert_eq!(v["modes"], full["modes"]);

    // Multipart: output options in the query, the analysis options in the `options` part.
    let (ct, body) = multipart(&[
        ("profile", Some("sorel.txt"), &read(SOREL)),
        ("options", None, br#"{"speeds_kmh": [80]}"#),
    ]);
    let r = app
        .send(
            Request::post("/v1/analyses?table=responses")
                .header(header::CONTENT_TYPE, ct)
                .header(header::ACCEPT, "text/csv")
                .body(Body::from(body))
                .unwrap(),
        )
        .await;
    assert_eq!(r.status, 200, "{}", String::from_utf8_lossy(&r.body));
    let text = std::str::from_utf8(&r.body).unwrap();
    assert_eq!(
        text.lines().count(),
        1 + 400,
        "one row per grid frequency at one speed"
    );
}

#[tokio::test]
async fn include_gives_exactly_the_sections_asked_for() {
    let app = spawn_app();
    let full = post_with(&app, "", None, read(SOREL)).await.json();
    for (include, keys) in [
        ("psd,iri", &["psd", "iri"][..]),
        ("iri,psd,iri", &["psd", "iri"][..]),
        ("warnings,profile", &["profile", "warnings"][..]),
        (
            "vehicle,modes,responses,iso8608",
            &["iso8608", "vehicle", "modes", "responses"][..],
        ),
    ] {
        let r = post_with(&app, &format!("include={include}"), None, read(SOREL)).await;
        assert_eq!(r.status, 200, "{include}");
        assert_eq!(r.content_type(), "application/json");
        let v = r.json();
        let got: Vec<&str> = v.as_object().unwrap().keys().map(String::as_str).collect();
        let mut want = keys.to_vec();
        want.sort_unstable();
        let mut sorted = got.clone();
        sorted.sort_unstable();
        assert_eq!(sorted, want, "{include}");
        for k in keys {
            assert_eq!(v[k], full[k], "{include}: {k}");
        }
    }
    let r = post_with(
        &app,
        "include=speed_sweep&speeds=20:40:10",
        None,
        read(SOREL),
    )
    .await;
    assert_eq!(r.status, 200);
    assert_eq!(r.json()["speed_sweep"].as_array().unwrap().len(), 3);
    // Empty is the full report.
    let r = post_with(&app, "include=", None, read(SOREL)).await;
    assert_eq!(r.json(), full);
}

#[tokio::test]
async fn bad_output_options_are_422s_naming_the_field_and_value() {
    let app = spawn_app();
    let cases: &[Case] = &[
        // (query, accept, field, value, words of the detail)
        (
            "",
            Some("text/csv"),
            "table",
            None,
            &["psd", "speed_sweep", "table="],
        ),
        (
            "table=nope",
            Some("text/csv"),
            "table",
            Some("nope"),
            &["iri_segments"],
        ),
        (
            "table=psd",
            Some("application/json"),
            "table",
            Some("psd"),
            &["Accept: text/csv"],
        ),
        (
            "table=psd&include=summary",
            Some("text/csv"),
            "include",
            Some("summary"),
            &["table="],
        ),
        (
            "table=speed_sweep&speeds_kmh=80",
            Some("text/csv"),
            "table",
            Some("speed_sweep"),
            &["speeds_kmh", "speeds=20:120:5"],
        ),
        (
            "include=psd,nope",
            None,
            "include",
            Some("nope"),
            &["summary", "responses"],
        ),
        (
            "include=speed_sweep&speeds_kmh=80,120",
            None,
            "include",
            Some("speed_sweep"),
            &["speeds=", "speeds_kmh"],
        ),
        (
            "table=psd&table=bands",
            Some("text/csv"),
            "query",
            None,
            &["table"],
        ),
    ];
    for (query, accept, field, value, words) in cases {
        let p = post_with(&app, query, *accept, read(SOREL))
            .await
            .problem(422);
        assert_eq!(p["field"], *field, "{query}: {p}");
        if let Some(v) = value {
            assert_eq!(p["value"], *v, "{query}: {p}");
        }
        let detail = p["detail"].as_str().unwrap();
        for w in *words {
            assert!(detail.contains(w), "{query}: {detail:?} lacks {w:?}");
        }
    }
    // They are output options, not analysis settings: not in a JSON body or an options part.
    let p = app
        .post_json(
            "/v1/analyses",
            &json!({"profile": {"elevations": class_c(4000), "spacing_m": 0.1}, "include": "summary"}),
        )
        .await
        .problem(422);
    assert_eq!(p["field"], "include", "{p}");
    let (ct, body) = multipart(&[
        ("profile", Some("sorel.txt"), &read(SOREL)),
        ("options", None, br#"{"table": "psd"}"#),
    ]);
    let p = app.post("/v1/analyses", &ct, body).await.problem(422);
    assert_eq!(p["field"], "table", "{p}");
}

/// Every figure of the summary is the full report's, bit for bit (both read with serde_json's
/// exact float parser, so `==` on the values compares the doubles).
fn assert_summary_is_of(s: &Value, full: &Value) {
    assert_eq!(s["profile"], full["profile"]);
    let iso = s["iso8608"].as_object().unwrap();
    assert!(!iso.contains_key("bands_used"));
    for (k, v) in iso {
        assert_eq!(*v, full["iso8608"][k], "iso8608.{k}");
    }
    let iri = &s["iri"];
    for k in ["m_per_km", "segment_length_m", "mri_m_per_km"] {
        assert_eq!(iri[k], full["iri"][k], "iri.{k}");
    }
    assert_eq!(iri["hri_m_per_km"], full["iri"]["hri"]["m_per_km"]);
    assert_eq!(
        iri["tracks_m_per_km"],
        Value::from(field(&full["iri"]["tracks"], "m_per_km"))
    );
    let modes = array(&s["modes"]);
    assert_eq!(modes.len(), 4);
    for (m, f) in modes.iter().zip(array(&full["modes"])) {
        for (k, v) in m.as_object().unwrap() {
            assert_eq!(*v, f[k], "modes.{k}");
        }
    }
    let r = &s["responses"];
    let speeds = array(&full["responses"]);
    let columns: [Column; 8] = [
        ("speed_kmh", &|f| f["speed_kmh"].clone()),
        ("vertical_acceleration_rms_m_s2", &|f| {
            f["vertical_acceleration_rms_m_s2"].clone()
        }),
        ("pitch_acceleration_rms_rad_s2", &|f| {
            f["pitch_acceleration_rms_rad_s2"].clone()
        }),
        ("weighted_vertical_rms_m_s2", &|f| {
            f["comfort"]["weighted_vertical_rms_m_s2"].clone()
        }),
        ("vibration_total_value_m_s2", &|f| {
            f["comfort"]["vibration_total_value_m_s2"].clone()
        }),
        ("reactions", &|f| f["comfort"]["reactions"].clone()),
        ("dlc_front", &|f| f["tyre_load"]["front"]["dlc"].clone()),
        ("dlc_rear", &|f| f["tyre_load"]["rear"]["dlc"].clone()),
    ];
    assert_eq!(r.as_object().unwrap().len(), columns.len());
    for (k, of) in columns {
        let got = array(&r[k]);
        assert_eq!(got.len(), speeds.len(), "responses.{k}");
        for (i, (g, f)) in got.iter().zip(&speeds).enumerate() {
            assert_eq!(*g, of(f), "responses.{k}[{i}]");
            assert!(!g.is_null(), "responses.{k}[{i}] is null");
        }
    }
    let warnings = array(&full["warnings"]);
    assert_eq!(s["warning_count"], warnings.len());
    let shown = array(&s["warnings"]);
    assert_eq!(shown[..], warnings[..shown.len()]);
}

#[tokio::test]
async fn the_summary_is_under_4_kb_with_16_speeds_and_holds_the_reports_figures() {
    let app = spawn_app();
    let sixteen = "speeds_kmh=10,20,30,40,50,60,70,80,90,100,110,120,130,140,150,160";
    let odd = "speeds_kmh=25.6,33.3,41.1,57.9,66.6,77.7,88.8,99.9,111.1,122.2,133.3,144.4,155.5,166.6,177.7,188.8&seat_x_m=0.6";
    for (options, speeds) in [("", 3), (sixteen, 16), (odd, 16)] {
        let full = post_with(&app, options, None, read(SOREL)).await.json();
        let sep = if options.is_empty() { "" } else { "&" };
        let r = post_with(
            &app,
            &format!("{options}{sep}include=summary"),
            None,
            read(SOREL),
        )
        .await;
        assert_eq!(r.status, 200);
        assert!(
            r.body.len() < ridespec::summary::SUMMARY_MAX_BYTES,
            "{options}: the summary is {} bytes",
            r.body.len()
        );
        let s = r.json();
        assert_eq!(array(&s["responses"]["speed_kmh"]).len(), speeds);
        assert_summary_is_of(&s, &full);
    }
}

/// A table (or the `speed_sweep` section) asked for by name computes what it needs with its
/// defaults: on a plain upload the answer is that of the request with the defaults spelled out
/// (the continuous IRI every 1 m over 7.62 m; the speeds 20 to 120 km/h by 5), byte for byte.
#[tokio::test]
async fn a_table_turns_on_what_it_needs_with_its_defaults() {
    let app = spawn_app();
    for (implied, spelled) in [
        (
            "table=continuous_iri",
            "table=continuous_iri&iri_continuous_m=1&roughness_base_m=7.62",
        ),
        ("table=speed_sweep", "table=speed_sweep&speeds=20:120:5"),
    ] {
        let got = csv_of(&app, implied).await;
        assert_eq!(
            got.status,
            200,
            "{implied}: {}",
            String::from_utf8_lossy(&got.body)
        );
        let want = csv_of(&app, spelled).await;
        assert_eq!(want.status, 200, "{spelled}");
        assert!(got.body == want.body, "{implied} differs from {spelled}");
    }
    // One row a speed of the default range.
    let sweep = csv_of(&app, "table=speed_sweep").await;
    let text = std::str::from_utf8(&sweep.body).unwrap();
    let speeds: Vec<f64> = csv::Reader::from_reader(text.as_bytes())
        .records()
        .map(|r| r.unwrap()[0].parse().unwrap())
        .collect();
    let range: Vec<f64> = (0..=20).map(|i| 20.0 + 5.0 * f64::from(i)).collect();
    assert_eq!(speeds, range);
    let got = post_with(&app, "include=speed_sweep", None, read(SOREL)).await;
    assert_eq!(got.status, 200);
    let want = post_with(
        &app,
        "include=speed_sweep&speeds=20:120:5",
        None,
        read(SOREL),
    )
    .await;
    assert_eq!(got.json(), want.json());
}
