//! Condition categories (23 CFR 490.313(b)(1)), coordinates and GeoJSON, end to end: over HTTP
//! (plain upload, multipart, query and JSON schemes) and the CLI (one file, a directory).
//!
//! References: the regulation's thresholds (95 and 170 in/mi, 1 m/km = 63.36 in/mi, applied here
//! to each segment's IRI); the coordinates of the example's own rows, interpolated linearly by
//! this test at the segment ends; RFC 7946's shapes (a FeatureCollection of LineStrings in
//! [longitude, latitude] order).

use crate::helpers::*;
use serde_json::{json, Value};
use std::process::Command;

const GEO: &str = "examples/profiles/geo_route.csv";
const SOREL: &str = "examples/profiles/sorel_profile_1.txt";

/// The regulation's category of an IRI in m/km: good < 95 in/mi, fair 95 to 170, poor > 170.
fn fhwa(m_per_km: f64) -> &'static str {
    let in_per_mi = m_per_km * 63.36;
    if in_per_mi < 95.0 {
        "good"
    } else if in_per_mi <= 170.0 {
        "fair"
    } else {
        "poor"
    }
}

/// The example's rows: (station, lat, lon), read here with a plain split.
fn geo_rows() -> Vec<(f64, f64, f64)> {
    String::from_utf8(read(GEO))
        .unwrap()
        .lines()
        .filter(|l| !l.starts_with('#') && !l.starts_with("station"))
        .map(|l| {
            let f: Vec<f64> = l.split(',').map(|v| v.parse().unwrap()).collect();
            (f[0], f[2], f[3])
        })
        .collect()
}

/// [lon, lat] at station `x`, linear between the rows around it.
fn interpolate(rows: &[(f64, f64, f64)], x: f64) -> [f64; 2] {
    let j = rows
        .iter()
        .position(|r| r.0 > x)
        .unwrap_or(rows.len() - 1)
        .max(1);
    let (a, b) = (rows[j - 1], rows[j]);
    let f = ((x - a.0) / (b.0 - a.0)).clamp(0.0, 1.0);
    [a.2 + f * (b.2 - a.2), a.1 + f * (b.1 - a.1)]
}

#[tokio::test]
async fn every_segment_carries_the_regulations_condition_and_the_shares_add_up() {
    let app = spawn_app();
    for (body, query) in [
        (read(SOREL), "iri_segment_m=50"),
        (read(GEO), "units=mm&iri_segment_m=100"),
    ] {
        let r = app
            .post(&format!("/v1/analyses?{query}"), "text/plain", body)
            .await;
        assert_eq!(r.status, 200, "{}", String::from_utf8_lossy(&r.body));
        let iri = &r.json()["iri"];
        let segments = iri["segments"].as_array().unwrap();
        let mut length = [0.0; 3];
        for s in segments {
            let want = fhwa(s["m_per_km"].as_f64().unwrap());
            assert_eq!(s["condition"], want, "{s}");
            let i = ["good", "fair", "poor"]
                .iter()
                .position(|n| *n == want)
                .unwrap();
            length[i] += s["end_m"].as_f64().unwrap() - s["start_m"].as_f64().unwrap();
        }
        let c = &iri["conditions"];
        assert_eq!(c["scheme"]["source"], "23 CFR 490.313(b)(1)");
        assert_eq!(c["scheme"]["thresholds"], json!([95.0, 170.0]));
        assert_eq!(c["scheme"]["unit"], "in_per_mi");
        let total: f64 = length.iter().sum();
        for (i, cat) in c["categories"].as_array().unwrap().iter().enumerate() {
            assert_eq!(cat["name"], ["good", "fair", "poor"][i]);
            assert!((cat["length_m"].as_f64().unwrap() - length[i]).abs() < 1e-9);
            let percent = 100.0 * length[i] / total;
            assert!((cat["percent"].as_f64().unwrap() - percent).abs() < 1e-9);
        }
    }
    // The example is made to hold all three.
    let r = app
        .post("/v1/analyses?units=mm", "text/plain", read(GEO))
        .await;
    let names: Vec<Value> = r.json()["iri"]["segments"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| s["condition"].clone())
        .collect();
    for n in ["good", "fair", "poor"] {
        assert!(names.contains(&json!(n)), "{n} not in {names:?}");
    }
}

#[tokio::test]
async fn a_request_gives_its_own_scheme_in_json_or_the_query() {
    let app = spawn_app();
    let scheme = json!({"thresholds": [1.0, 2.0, 3.0], "unit": "m_per_km",
                        "names": ["very good", "good", "fair", "poor"]});
    let elevations: Vec<f64> = class_c(8000);
    let body = json!({"profile": {"elevations": elevations, "spacing_m": 0.1},
                      "iri": {"segment_length_m": 20, "condition": scheme}});
    let r = app.post_json("/v1/analyses", &body).await;
    assert_eq!(r.status, 200, "{}", String::from_utf8_lossy(&r.body));
    let iri = &r.json()["iri"];
    let want = |v: f64| match v {
        v if v < 1.0 => "very good",
        v if v <= 2.0 => "good",
        v if v <= 3.0 => "fair",
        _ => "poor",
    };
    for s in iri["segments"].as_array().unwrap() {
        assert_eq!(s["condition"], want(s["m_per_km"].as_f64().unwrap()), "{s}");
    }
    assert_eq!(iri["conditions"]["scheme"]["source"], "request");
    assert_eq!(iri["conditions"]["categories"].as_array().unwrap().len(), 4);
    // The same scheme by the query, on an upload: the same conditions.
    let r = app
        .post(
            "/v1/analyses?iri_segment_m=50&condition_thresholds=80,120&condition_unit=in_per_mi&condition_names=smooth,fair,rough",
            "text/plain",
            read(SOREL),
        )
        .await;
    assert_eq!(r.status, 200, "{}", String::from_utf8_lossy(&r.body));
    for s in r.json()["iri"]["segments"].as_array().unwrap() {
        let v = s["m_per_km"].as_f64().unwrap() * 63.36;
        let want = if v < 80.0 {
            "smooth"
        } else if v <= 120.0 {
            "fair"
        } else {
            "rough"
        };
        assert_eq!(s["condition"], want);
    }
    // The CSV table ends with the condition column.
    let r = app
        .post(
            "/v1/analyses?table=iri_segments&iri_segment_m=50",
            "text/plain",
            read(SOREL),
        )
        .await;
    let text = String::from_utf8(r.body.to_vec()).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("start_m,end_m,m_per_km,condition"));
    for line in lines {
        let f: Vec<&str> = line.split(',').collect();
        assert_eq!(f[3], fhwa(f[2].parse().unwrap()), "{line}");
    }
}

#[tokio::test]
async fn bad_schemes_are_422_naming_the_field() {
    let app = spawn_app();
    let elevations: Vec<f64> = class_c(4000);
    let cases = [
        (
            json!({"thresholds": [170, 95], "unit": "in_per_mi", "names": ["a", "b", "c"]}),
            "iri.condition.thresholds[1]",
        ),
        (
            json!({"thresholds": [95, 95], "unit": "in_per_mi", "names": ["a", "b", "c"]}),
            "iri.condition.thresholds[1]",
        ),
        (
            json!({"thresholds": [95, 170], "unit": "in_per_mi", "names": ["a", "b"]}),
            "iri.condition.names",
        ),
        (
            json!({"thresholds": [95, 170], "unit": "in_per_mi", "names": ["a", "", "c"]}),
            "iri.condition.names[1]",
        ),
        (
            json!({"thresholds": [], "unit": "in_per_mi", "names": ["a"]}),
            "iri.condition.thresholds",
        ),
        (
            json!({"thresholds": [95], "unit": "furlongs", "names": ["a", "b"]}),
            "iri.condition.unit",
        ),
        (
            json!({"thresholds": [95], "names": ["a", "b"]}),
            "iri.condition",
        ),
    ];
    for (scheme, field) in cases {
        let body = json!({"profile": {"elevations": elevations, "spacing_m": 0.1},
                          "iri": {"condition": scheme}});
        let p = app.post_json("/v1/analyses", &body).await.problem(422);
        assert_eq!(p["field"], field, "{p}");
    }
    for (query, field) in [
        (
            "condition_thresholds=170,95&condition_unit=in_per_mi&condition_names=a,b,c",
            "iri.condition.thresholds[1]",
        ),
        (
            "condition_thresholds=95,170&condition_unit=in_per_mi&condition_names=a,b",
            "iri.condition.names",
        ),
        (
            "condition_thresholds=95,x&condition_unit=in_per_mi&condition_names=a,b,c",
            "condition_thresholds[1]",
        ),
        (
            "condition_thresholds=95,170&condition_names=a,b,c",
            "condition_unit",
        ),
    ] {
        let p = app
            .post(&format!("/v1/analyses?{query}"), "text/plain", read(SOREL))
            .await
            .problem(422);
        assert_eq!(p["field"], field, "{query}: {p}");
    }
}

#[tokio::test]
async fn coordinates_are_read_by_header_or_by_name_and_never_as_tracks() {
    let app = spawn_app();
    let r = app
        .post("/v1/analyses?units=mm", "text/csv", read(GEO))
        .await;
    assert_eq!(r.status, 200, "{}", String::from_utf8_lossy(&r.body));
    let j = r.json();
    assert_eq!(j["profile"]["tracks"], 1);
    assert_eq!(
        j["profile"]["columns"],
        json!({"station": "station_m", "tracks": ["elevation_mm"], "lat": "lat", "lon": "lon"})
    );
    // Any case, quoted, decimal commas with semicolons, a missing cell filled.
    let mut text = String::from("\"Station\";\"Z\";\"LATITUDE\";\"Lng\"\n");
    for i in 0..400 {
        let lat = if i == 7 {
            String::new()
        } else {
            format!("{:.6}", 45.0 + i as f64 * 1e-6).replace('.', ",")
        };
        let z = format!("{:.6}", (i as f64 * 0.3).sin() * 1e-3).replace('.', ",");
        text.push_str(&format!(
            "{},{};{z};{lat};7,{:06}\n",
            i / 4,
            (i % 4) * 25,
            i
        ));
    }
    let r = app
        .post(
            "/v1/analyses?missing=interpolate&station=Station&tracks=Z",
            "text/csv",
            text.clone().into_bytes(),
        )
        .await;
    assert_eq!(r.status, 200, "{}", String::from_utf8_lossy(&r.body));
    assert_eq!(r.json()["profile"]["columns"]["lat"], "LATITUDE");
    // By index: lat=3, lon=4 on a header that does not name them.
    let plain = text
        .replace("\"LATITUDE\"", "\"a\"")
        .replace("\"Lng\"", "\"b\"");
    let r = app
        .post(
            "/v1/analyses?missing=interpolate&tracks=Z&lat=3&lon=4",
            "text/csv",
            plain.into_bytes(),
        )
        .await;
    assert_eq!(r.status, 200, "{}", String::from_utf8_lossy(&r.body));
    assert_eq!(r.json()["profile"]["columns"]["lon"], "b");
    // A latitude out of range names its line and column; a latitude alone names `lon`.
    let bad = "station,z,lat,lon\n0,0,45,7\n1,0.001,45,7\n2,0,95.5,7\n3,0,45,7\n";
    let p = app.post("/v1/analyses", "text/csv", bad).await.problem(422);
    assert_eq!(p["field"], "line 4, column 3", "{p}");
    let bad = "station,z,lat,lon\n0,0,45,7\n\n# note\n1,0.001,45,-181\n2,0,45,7\n";
    let p = app.post("/v1/analyses", "text/csv", bad).await.problem(422);
    assert_eq!(p["field"], "line 5, column 4", "{p}");
    let p = app
        .post(
            "/v1/analyses",
            "text/csv",
            "station,z,lat\n0,0,45\n1,0,45\n",
        )
        .await
        .problem(422);
    assert_eq!(p["field"], "lon", "{p}");
    let p = app
        .post("/v1/analyses?tracks=lat", "text/csv", read(GEO))
        .await
        .problem(422);
    assert_eq!(p["field"], "tracks[0]", "{p}");
}

#[tokio::test]
async fn geojson_is_a_feature_collection_of_the_segments_and_areas_in_lon_lat() {
    let app = spawn_app();
    let json = app
        .post("/v1/analyses?units=mm", "text/csv", read(GEO))
        .await
        .json();
    let rows = geo_rows();
    for (path, accept) in [
        ("/v1/analyses?units=mm&format=geojson", None),
        ("/v1/analyses?units=mm", Some("application/geo+json")),
    ] {
        let mut req = axum::http::Request::post(path).header("content-type", "text/csv");
        if let Some(a) = accept {
            req = req.header("accept", a);
        }
        let r = app
            .send(req.body(axum::body::Body::from(read(GEO))).unwrap())
            .await;
        assert_eq!(r.status, 200, "{}", String::from_utf8_lossy(&r.body));
        assert_eq!(r.content_type(), "application/geo+json");
        let g = r.json();
        assert_eq!(g["type"], "FeatureCollection");
        let features = g["features"].as_array().unwrap();
        let segments = json["iri"]["segments"].as_array().unwrap();
        let areas = json["iri"]["localized_roughness"]["areas"]
            .as_array()
            .unwrap();
        assert_eq!(features.len(), segments.len() + areas.len());
        for (f, s) in features.iter().zip(segments) {
            assert_eq!(f["type"], "Feature");
            assert_eq!(f["geometry"]["type"], "LineString");
            let p = &f["properties"];
            assert_eq!(p["kind"], "iri_segment");
            assert_eq!(p["source"], "upload");
            assert_eq!(p["m_per_km"], s["m_per_km"]);
            assert_eq!(p["condition"], s["condition"]);
            let c = f["geometry"]["coordinates"].as_array().unwrap();
            let (start, end) = (s["start_m"].as_f64().unwrap(), s["end_m"].as_f64().unwrap());
            for (got, x) in [(&c[0], start), (c.last().unwrap(), end)] {
                let want = interpolate(&rows, x);
                assert!(
                    (got[0].as_f64().unwrap() - want[0]).abs() < 1e-9,
                    "lon {got} {want:?}"
                );
                assert!(
                    (got[1].as_f64().unwrap() - want[1]).abs() < 1e-9,
                    "lat {got} {want:?}"
                );
            }
            // At most one position every 10 m inside, the rows' own.
            let inside = c.len() - 2;
            assert!(
                inside as f64 <= (end - start) / 10.0,
                "{inside} inside {start}..{end}"
            );
            assert!(inside > 0);
        }
        for f in &features[segments.len()..] {
            assert_eq!(f["properties"]["kind"], "localized_roughness");
        }
    }
    // A finer step keeps more positions; the same profile without coordinates is a 422 on `lat`.
    let fine = app
        .post(
            "/v1/analyses?units=mm&format=geojson&geo_step_m=1",
            "text/csv",
            read(GEO),
        )
        .await
        .json();
    let n = fine["features"][0]["geometry"]["coordinates"]
        .as_array()
        .unwrap()
        .len();
    assert!(n > 90, "{n}");
    let p = app
        .post("/v1/analyses?format=geojson", "text/plain", read(SOREL))
        .await
        .problem(422);
    assert_eq!(p["field"], "lat", "{p}");
    let p = app
        .post(
            "/v1/analyses?units=mm&format=geojson&geo_step_m=0",
            "text/csv",
            read(GEO),
        )
        .await
        .problem(422);
    assert_eq!(p["field"], "geo_step_m", "{p}");
    let p = app
        .post("/v1/analyses?units=mm&geo_step_m=5", "text/csv", read(GEO))
        .await
        .problem(422);
    assert_eq!(p["field"], "geo_step_m", "{p}");
    let p = app
        .post(
            "/v1/analyses?units=mm&format=geojson&table=psd",
            "text/csv",
            read(GEO),
        )
        .await
        .problem(422);
    assert_eq!(p["field"], "table", "{p}");
    // Multipart: the same collection.
    let (ty, body) = multipart(&[("profile", Some("geo_route.csv"), &read(GEO))]);
    let r = app
        .post("/v1/analyses?units=mm&format=geojson", &ty, body)
        .await;
    assert_eq!(r.status, 200);
    assert_eq!(
        r.json()["features"].as_array().unwrap().len(),
        fine["features"].as_array().unwrap().len()
    );
}

/// `ridespec analyze DIR --format geojson`: one collection, every feature with its `source`, the
/// input without coordinates on stderr and in the exit code.
#[test]
fn a_directory_is_one_feature_collection() {
    let dir = std::env::temp_dir().join(format!("ridespec-geo-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("a.csv"), read(GEO)).unwrap();
    std::fs::write(dir.join("b.txt"), read(SOREL)).unwrap();
    std::fs::write(dir.join("c.csv"), read(GEO)).unwrap();
    let run = |args: &[&str]| {
        let out = Command::new(env!("CARGO_BIN_EXE_ridespec"))
            .arg("analyze")
            .args(args)
            .output()
            .unwrap();
        (
            out.status.code().unwrap(),
            String::from_utf8(out.stdout).unwrap(),
            String::from_utf8(out.stderr).unwrap(),
        )
    };
    let d = dir.to_str().unwrap();
    let (code, out, err) = run(&[d, "--format", "geojson", "--units", "mm", "--jobs", "2"]);
    assert_eq!(code, 2, "{err}");
    let g: Value = serde_json::from_str(&out).unwrap();
    assert_eq!(g["type"], "FeatureCollection");
    let one = run(&[
        &format!("{d}/a.csv"),
        "--format",
        "geojson",
        "--units",
        "mm",
    ]);
    assert_eq!(one.0, 0, "{}", one.2);
    let single: Value = serde_json::from_str(&one.1).unwrap();
    let per_file = single["features"].as_array().unwrap().len();
    let features = g["features"].as_array().unwrap();
    assert_eq!(features.len(), 2 * per_file);
    for (i, f) in features.iter().enumerate() {
        let name = if i < per_file { "a.csv" } else { "c.csv" };
        assert!(
            f["properties"]["source"].as_str().unwrap().ends_with(name),
            "{f}"
        );
    }
    // The single file's features are the directory's first ones, but for the source.
    assert_eq!(features[0]["geometry"], single["features"][0]["geometry"]);
    let line: Value =
        serde_json::from_str(err.lines().find(|l| l.starts_with('{')).unwrap()).unwrap();
    assert!(line["source"].as_str().unwrap().ends_with("b.txt"));
    assert_eq!(line["error"]["field"], "lat");
    assert!(err.contains("1 of 3 inputs failed"), "{err}");
    std::fs::remove_dir_all(&dir).unwrap();
}

/// With `time_domain=true` the collection adds, per speed, a Point per seat peak at its station
/// and a LineString per interval a wheel leaves the road, over its samples (half a simulated
/// sample's spacing either side), positions interpolated here from the example's rows. The
/// example's millimetres read as metres make a road rough enough for the wheels to leave it.
#[tokio::test]
async fn the_time_domain_puts_its_peaks_and_contact_losses_on_the_map() {
    let app = spawn_app();
    let query = "speeds_kmh=60,90&time_domain=true";
    let json = app
        .post(&format!("/v1/analyses?{query}"), "text/csv", read(GEO))
        .await
        .json();
    let g = app
        .post(
            &format!("/v1/analyses?{query}&format=geojson"),
            "text/csv",
            read(GEO),
        )
        .await
        .json();
    let rows = geo_rows();
    let features = g["features"].as_array().unwrap();
    let of = |kind: &str| -> Vec<&Value> {
        features
            .iter()
            .filter(|f| f["properties"]["kind"] == kind)
            .collect()
    };
    let close = |got: &Value, want: [f64; 2], what: &str| {
        for k in 0..2 {
            assert!(
                (got[k].as_f64().unwrap() - want[k]).abs() < 1e-9,
                "{what}: {got} {want:?}"
            );
        }
    };
    let (peaks, lost) = (of("time_domain_peak"), of("contact_lost"));
    let (mut p, mut l) = (peaks.iter(), lost.iter());
    let mut lost_total = 0;
    for r in json["responses"].as_array().unwrap() {
        let td = &r["time_domain"];
        for want in td["seat"]["peaks"].as_array().unwrap() {
            let f = p.next().expect("a peak feature");
            assert_eq!(f["geometry"]["type"], "Point");
            let props = &f["properties"];
            assert_eq!(props["speed_kmh"], r["speed_kmh"]);
            for k in ["station_m", "time_s", "weighted_m_s2"] {
                assert_eq!(props[k], want[k], "{k}");
            }
            let x = want["station_m"].as_f64().unwrap();
            close(&f["geometry"]["coordinates"], interpolate(&rows, x), "peak");
        }
        let half = r["speed_mps"].as_f64().unwrap() / td["sample_rate_hz"].as_f64().unwrap() / 2.0;
        for (wheel, w) in td["wheels"].as_object().unwrap() {
            for c in w["contact_lost"].as_array().unwrap() {
                let f = l.next().expect("a contact-lost feature");
                assert_eq!(f["geometry"]["type"], "LineString");
                let props = &f["properties"];
                assert_eq!(props["wheel"], wheel.as_str());
                assert_eq!(props["speed_kmh"], r["speed_kmh"]);
                assert_eq!(props["start_m"], c["start_m"]);
                assert_eq!(props["end_m"], c["end_m"]);
                let pos = f["geometry"]["coordinates"].as_array().unwrap();
                assert!(pos.len() >= 2);
                let (a, b) = (c["start_m"].as_f64().unwrap(), c["end_m"].as_f64().unwrap());
                close(&pos[0], interpolate(&rows, a - half), "start");
                close(pos.last().unwrap(), interpolate(&rows, b + half), "end");
                lost_total += 1;
            }
        }
    }
    assert!(p.next().is_none() && l.next().is_none());
    assert_eq!(peaks.len(), 2 * 5);
    assert!(lost_total > 0, "no wheel left the road");
    // Without the time domain: none of them.
    let plain = app
        .post(
            "/v1/analyses?speeds_kmh=60,90&format=geojson",
            "text/csv",
            read(GEO),
        )
        .await
        .json();
    assert!(plain["features"]
        .as_array()
        .unwrap()
        .iter()
        .all(|f| f["geometry"]["type"] == "LineString"
            && !f["properties"]["kind"]
                .as_str()
                .unwrap()
                .contains("contact")));
}
