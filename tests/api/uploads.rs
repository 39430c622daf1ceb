use crate::helpers::*;
use ridespec::cli::AnalyzeArgs;
use ridespec::close::assert_close;
use serde_json::{json, Value};

fn sorel() -> Vec<u8> {
    read("examples/profiles/sorel_profile_1.txt")
}

/// (stations, elevations) of the Sorel profile.
fn sorel_columns() -> (Vec<f64>, Vec<f64>) {
    String::from_utf8(sorel())
        .unwrap()
        .lines()
        .map(|l| {
            let mut it = l.split_whitespace().map(|v| v.parse::<f64>().unwrap());
            (it.next().unwrap(), it.next().unwrap())
        })
        .unzip()
}

/// A report without `profile.columns`, which only a table upload has.
fn without_columns(mut report: Value) -> Value {
    report["profile"].as_object_mut().unwrap().remove("columns");
    report
}

#[tokio::test]
async fn json_text_and_multipart_give_the_same_report() {
    let app = spawn_app();
    let text = app
        .post("/v1/analyses?speeds_kmh=25.6,120", "text/plain", sorel())
        .await;
    assert_eq!(text.status, 200, "{}", String::from_utf8_lossy(&text.body));
    let text = text.json();
    assert_eq!(
        text["profile"]["columns"],
        json!({"station": "column 1", "tracks": ["column 2"]})
    );

    let (stations, z) = sorel_columns();
    let body = json!({"profile": {"elevations": z, "spacing_m": 0.25, "start_m": stations[0]}, "speeds_kmh": [25.6, 120]});
    let from_json = app.post_json("/v1/analyses", &body).await.json();
    assert!(from_json["profile"].get("columns").is_none());
    assert_eq!(from_json, without_columns(text.clone()));
    let with_stations =
        json!({"profile": {"elevations": z, "stations_m": stations}, "speeds_kmh": [25.6, 120]});
    assert_eq!(
        app.post_json("/v1/analyses", &with_stations).await.json(),
        without_columns(text.clone())
    );

    let (ct, body) = multipart(&[
        ("profile", Some("sorel.txt"), &sorel()),
        ("options", None, br#"{"speeds_kmh":[25.6,120]}"#),
    ]);
    let from_multipart = app.post("/v1/analyses", &ct, body).await;
    assert_eq!(
        from_multipart.status,
        200,
        "{}",
        String::from_utf8_lossy(&from_multipart.body)
    );
    assert_eq!(from_multipart.json(), text);

    // The report has every part of the contract.
    for key in [
        "profile",
        "psd",
        "iso8608",
        "iri",
        "vehicle",
        "modes",
        "responses",
        "warnings",
    ] {
        assert!(!text[key].is_null(), "no {key}");
    }
    assert_eq!(text["profile"]["samples"], 2177);
    assert_eq!(text["profile"]["start_m"], 478.0);
    assert_eq!(text["responses"].as_array().unwrap().len(), 2);
}

#[tokio::test]
async fn every_delimiter_header_and_comments_read_alike() {
    let app = spawn_app();
    let (stations, z) = sorel_columns();
    let rows = |sep: &str| -> String {
        stations
            .iter()
            .zip(&z)
            .map(|(s, v)| format!("{s}{sep}{v}\n"))
            .collect()
    };
    let reference = app
        .post("/v1/analyses?speeds_kmh=80", "text/csv", rows(","))
        .await
        .json();
    for (ct, body) in [
        ("text/csv", format!("station_m,elevation_m\n{}", rows(","))),
        (
            "text/csv",
            format!("# measured 2021\nstation;elevation\n{}", rows(";")),
        ),
        ("text/plain", rows("\t")),
        (
            "text/plain; charset=utf-8",
            rows("   ").replace('\n', "\r\n"),
        ),
    ] {
        let r = app.post("/v1/analyses?speeds_kmh=80", ct, body).await;
        assert_eq!(r.status, 200, "{}", String::from_utf8_lossy(&r.body));
        // The same numbers; the columns are named as the header names them.
        assert_eq!(
            without_columns(r.json()),
            without_columns(reference.clone())
        );
    }
}

#[tokio::test]
async fn one_column_with_spacing_and_millimetres() {
    let app = spawn_app();
    let z = class_c(4000);
    let metres: String = z.iter().map(|v| format!("{v}\n")).collect();
    let millimetres: String = z.iter().map(|v| format!("{}\n", v * 1000.0)).collect();
    let a = app
        .post(
            "/v1/analyses?spacing_m=0.1&speeds_kmh=80",
            "text/csv",
            metres,
        )
        .await
        .json();
    let b = app
        .post(
            "/v1/analyses?spacing_m=0.1&units=mm&speeds_kmh=80",
            "text/csv",
            millimetres,
        )
        .await
        .json();
    let (ia, ib) = (
        a["iri"]["m_per_km"].as_f64().unwrap(),
        b["iri"]["m_per_km"].as_f64().unwrap(),
    );
    assert_close("IRI in mm vs in m", ib, ia, 1e-9, 0.0);
    let (ga, gb) = (
        a["iso8608"]["gd_n0_m3"].as_f64().unwrap(),
        b["iso8608"]["gd_n0_m3"].as_f64().unwrap(),
    );
    assert_close("G_d(n0) in mm vs in m", gb, ga, 1e-9, 0.0);
    assert_eq!(a["iso8608"]["class"], "C");
}

#[tokio::test]
async fn irregular_stations_are_resampled_and_flagged() {
    let app = spawn_app();
    let r = app
        .post(
            "/v1/analyses?speeds_kmh=80",
            "text/plain",
            read("examples/profiles/sorel_profile_2_irregular.txt"),
        )
        .await;
    assert_eq!(r.status, 200);
    let r = r.json();
    assert_eq!(r["profile"]["resampled"], true);
    assert!(r["warnings"]
        .as_array()
        .unwrap()
        .iter()
        .any(|w| w.as_str().unwrap().contains("resampled")));
    // At a requested 0.25 m the resampled road is the measured one to within the interpolation:
    // the IRI of profile 1 and of its irregular copy resampled at 0.25 m agree to a few percent.
    let at_quarter = app
        .post(
            "/v1/analyses?speeds_kmh=80&spacing_m=0.25",
            "text/plain",
            read("examples/profiles/sorel_profile_2_irregular.txt"),
        )
        .await
        .json();
    let uniform = app
        .post("/v1/analyses?speeds_kmh=80", "text/plain", sorel())
        .await
        .json();
    let (a, b) = (
        at_quarter["iri"]["m_per_km"].as_f64().unwrap(),
        uniform["iri"]["m_per_km"].as_f64().unwrap(),
    );
    assert_eq!(at_quarter["profile"]["spacing_m"], 0.25);
    assert_close(
        format_args!("resampled IRI {a} / uniform IRI {b}"),
        a / b,
        1.0,
        0.0,
        0.1,
    );
}

#[tokio::test]
async fn two_tracks_give_each_iri_the_mri_and_the_hri() {
    let app = spawn_app();
    let left = class_c(6000);
    let right = ridespec::spectral::synthetic::iso_profile(6000, 0.1, 256e-6, 2.0, 43);
    let csv: String = (0..6000)
        .map(|i| format!("{},{},{}\n", i as f64 * 0.1, left[i], right[i]))
        .collect();
    let two = app
        .post("/v1/analyses?speeds_kmh=80", "text/csv", csv)
        .await
        .json();
    let single =
        |z: Vec<f64>| json!({"profile": {"elevations": z, "spacing_m": 0.1}, "speeds_kmh": [80]});
    let l = app
        .post_json("/v1/analyses", &single(left.clone()))
        .await
        .json();
    let r = app
        .post_json("/v1/analyses", &single(right.clone()))
        .await
        .json();
    let mean: Vec<f64> = left
        .iter()
        .zip(&right)
        .map(|(a, b)| 0.5 * (a + b))
        .collect();
    let m = app.post_json("/v1/analyses", &single(mean)).await.json();
    let iri = &two["iri"];
    let f = |v: &Value| v.as_f64().unwrap();
    assert_eq!(two["profile"]["tracks"], 2);
    assert_close(
        "left track IRI",
        f(&iri["tracks"][0]["m_per_km"]),
        f(&l["iri"]["m_per_km"]),
        0.0,
        1e-12,
    );
    assert_close(
        "right track IRI",
        f(&iri["tracks"][1]["m_per_km"]),
        f(&r["iri"]["m_per_km"]),
        0.0,
        1e-12,
    );
    let mri = 0.5 * (f(&l["iri"]["m_per_km"]) + f(&r["iri"]["m_per_km"]));
    assert_close("MRI", f(&iri["mri_m_per_km"]), mri, 0.0, 1e-12);
    assert_close(
        "headline IRI (the MRI)",
        f(&iri["m_per_km"]),
        mri,
        0.0,
        1e-12,
    );
    assert_close(
        "HRI vs the mean track's IRI",
        f(&iri["hri"]["m_per_km"]),
        f(&m["iri"]["m_per_km"]),
        0.0,
        1e-9,
    );
    // Averaging two independent tracks smooths the profile: HRI < MRI.
    assert!(f(&iri["hri"]["m_per_km"]) < mri);
    // The PSD is the mean of the tracks' PSDs (the stations give the spacing to within rounding).
    let g = |r: &Value| {
        r["psd"]["gd_m3"]
            .as_array()
            .unwrap()
            .iter()
            .map(f)
            .collect::<Vec<f64>>()
    };
    let (both, gl, gr) = (g(&two), g(&l), g(&r));
    assert_eq!(both.len(), gl.len());
    for k in 0..both.len() {
        let mean = 0.5 * (gl[k] + gr[k]);
        assert_close(
            format_args!("bin {k} vs the tracks' mean"),
            both[k],
            mean,
            1e-9,
            0.0,
        );
    }
    assert_eq!(two["iso8608"]["class"], "C");
}

#[tokio::test]
async fn the_cli_prints_what_the_api_returns() {
    let app = spawn_app();
    let http = app
        .post(
            "/v1/analyses?speeds_kmh=25.6,120&iri_segment_m=50",
            "text/plain",
            sorel(),
        )
        .await
        .json();
    let args = AnalyzeArgs {
        files: vec![format!("{MANIFEST}/examples/profiles/sorel_profile_1.txt").into()],
        station: None,
        tracks: None,
        decimal: None,
        delimiter: None,
        missing: None,
        spacing_m: None,
        units: None,
        speeds_kmh: Some("25.6,120".into()),
        vehicle: Some("barbosa-2011".into()),
        iri_segment_m: Some(50.0),
        max_samples: 1_000_000,
        ..AnalyzeArgs::default()
    };
    let mut out = Vec::new();
    ridespec::cli::analyze(&args, &mut out).unwrap();
    let cli: Value = serde_json::from_slice(&out).unwrap();
    assert_eq!(cli, http);
    assert_eq!(cli["iri"]["segments"].as_array().unwrap().len(), 11);
}

#[test]
fn the_cli_holds_a_resampling_to_max_samples() {
    let file = std::env::temp_dir().join(format!(
        "ridespec-cli-resampling-{}.csv",
        std::process::id()
    ));
    std::fs::write(&file, "0 0\n0.1 0\n0.3 0\n100 0\n").unwrap();
    let args = AnalyzeArgs {
        files: vec![file.clone()],
        station: None,
        tracks: None,
        decimal: None,
        delimiter: None,
        missing: None,
        spacing_m: Some(0.1),
        max_samples: 500,
        ..AnalyzeArgs::default()
    };
    let e = ridespec::cli::analyze(&args, &mut Vec::new()).unwrap_err();
    std::fs::remove_file(&file).unwrap();
    assert_eq!(
        e.to_string(),
        "spacing_m: resampling 100 m at 0.1 m makes 1001 samples per track, at most 500 \
         (--max-samples)"
    );
}

#[tokio::test]
async fn a_coarse_spacing_gets_the_minimum_segment_not_a_panic() {
    // At 10 m the 91 m rule alone would ask for a 16-sample-or-less segment; the minimum (16) holds.
    let app = spawn_app();
    let z = class_c(200);
    let r = app
        .post_json(
            "/v1/analyses",
            &json!({"profile": {"elevations": z, "spacing_m": 10.0}, "speeds_kmh": [80]}),
        )
        .await;
    assert_eq!(r.status, 200, "{}", String::from_utf8_lossy(&r.body));
    assert_eq!(r.json()["psd"]["segment_samples"], 16);
}

/// Issue 14 through the API: the Sorel profile as spreadsheets and profilers write it gives the
/// plain upload's IRI (the reference: the plain file, read by the verified path).
#[tokio::test]
async fn spreadsheet_and_profiler_exports_give_the_plain_iri() {
    let app = spawn_app();
    let iri = |r: &Reply| r.json()["iri"]["m_per_km"].as_f64().unwrap();
    let plain = app.post("/v1/analyses", "text/plain", sorel()).await;
    assert_eq!(plain.status, 200);
    let reference = iri(&plain);
    let (stations, z) = sorel_columns();
    let rows = |f: &dyn Fn(f64, f64) -> String| -> String {
        stations.iter().zip(&z).map(|(s, v)| f(*s, *v)).collect()
    };
    let quoted = format!(
        "\"station\",\"elev\"\n{}",
        rows(&|s, v| format!("\"{s}\",\"{v}\"\n"))
    );
    let comma = |x: f64| x.to_string().replace('.', ",");
    let semicolon = rows(&|s, v| format!("{};{}\n", comma(s), comma(v)));
    let profiler = format!(
        "distance_m,left_m,right_m,speed_kmh,gps_lat\n{}",
        rows(&|s, v| format!("{s},{v},{v},80,46.0\n"))
    );
    for (query, body) in [
        ("", quoted),
        ("", semicolon.clone()),
        ("?decimal=comma&delimiter=semicolon", semicolon),
        ("?tracks=left_m", profiler.clone()),
        ("?station=1&tracks=2,3", profiler.clone()),
    ] {
        let r = app
            .post(&format!("/v1/analyses{query}"), "text/csv", body)
            .await;
        assert_eq!(
            r.status,
            200,
            "{query}: {}",
            String::from_utf8_lossy(&r.body)
        );
        ridespec::close::assert_close(query, iri(&r), reference, 1e-12, 0.0);
    }
    let r = app.post("/v1/analyses", "text/csv", profiler).await;
    assert_eq!(r.status, 422);
    assert!(String::from_utf8_lossy(&r.body).contains("tracks"));
}

/// `missing=interpolate` through the API and the CLI: a blank cell filled as the straight line
/// between its neighbours (the reference: the plain upload with that value written in), with the
/// warning; the CLI's flags giving the API's JSON.
#[tokio::test]
async fn missing_interpolate_through_the_api_and_the_cli() {
    let app = spawn_app();
    let (stations, mut z) = sorel_columns();
    let k = 1000;
    let t = (stations[k] - stations[k - 1]) / (stations[k + 1] - stations[k - 1]);
    z[k] = z[k - 1] + t * (z[k + 1] - z[k - 1]);
    let table = |blank: bool| -> String {
        let rows: String = stations
            .iter()
            .zip(&z)
            .enumerate()
            .map(|(i, (s, v))| match blank && i == k {
                true => format!("{s},,80\n"),
                false => format!("{s},{v},80\n"),
            })
            .collect();
        format!("distance_m,elev_m,speed_kmh\n{rows}")
    };
    let q = "/v1/analyses?tracks=elev_m";
    let reference = app.post(q, "text/csv", table(false)).await.json();
    let refused = app.post(q, "text/csv", table(true)).await;
    assert_eq!(refused.status, 422);
    let r = app
        .post(&format!("{q}&missing=interpolate"), "text/csv", table(true))
        .await;
    assert_eq!(r.status, 200, "{}", String::from_utf8_lossy(&r.body));
    let r = r.json();
    ridespec::close::assert_close(
        "iri",
        r["iri"]["m_per_km"].as_f64().unwrap(),
        reference["iri"]["m_per_km"].as_f64().unwrap(),
        1e-12,
        0.0,
    );
    assert!(
        r["warnings"][0]
            .as_str()
            .unwrap()
            .starts_with("1 missing values"),
        "{}",
        r["warnings"]
    );

    let file =
        std::env::temp_dir().join(format!("ridespec-cli-missing-{}.csv", std::process::id()));
    std::fs::write(&file, table(true)).unwrap();
    let args = AnalyzeArgs {
        files: vec![file.clone()],
        station: Some("1".into()),
        tracks: Some("elev_m".into()),
        decimal: Some("point".into()),
        delimiter: Some("comma".into()),
        missing: Some("interpolate".into()),
        max_samples: 1_000_000,
        ..AnalyzeArgs::default()
    };
    let mut out = Vec::new();
    let result = ridespec::cli::analyze(&args, &mut out);
    std::fs::remove_file(&file).unwrap();
    result.unwrap();
    let http = app
        .post(
            "/v1/analyses?station=1&tracks=elev_m&decimal=point&delimiter=comma&missing=interpolate",
            "text/csv",
            table(true),
        )
        .await
        .json();
    assert_eq!(serde_json::from_slice::<Value>(&out).unwrap(), http);
}
