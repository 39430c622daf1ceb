//! Charts, CSV tables and the summary of the Sorel profile's default analysis, checked against
//! the report's JSON (serde_json, an independent writer of the same numbers), the ISO 8608 class
//! bounds as the standard states them, and synthetic series whose marks are known.

use ridespec::charts::{self, ChartKind, ContinuousIriSeries, Frame, EMPHASIS, REFERENCE};
use ridespec::close::assert_close;
use ridespec::formats::read_text;
use ridespec::request::{AnalysisInputs, QueryOptions, UploadQuery};
use ridespec::spectral::sweep::SweepRow;
use ridespec::spectral::Report;
use ridespec::{summary, tables};
use roxmltree::Document;

const SOURCE: &str = "sorel_profile_1.txt";

fn sorel() -> Report {
    sorel_with(&QueryOptions::default())
}

fn sorel_with(query: &QueryOptions) -> Report {
    let path = format!("{}/examples/profiles/{SOURCE}", env!("CARGO_MANIFEST_DIR"));
    let table = read_text(&std::fs::read(path).unwrap(), 1_000_000).unwrap();
    AnalysisInputs::from_table(table, None, query, 1_000_000)
        .unwrap()
        .analyze()
        .unwrap()
}

/// The Sorel profile with the fields computed only when asked: the continuous IRI every 1 m
/// (in/mi beside it, a 3 m/km threshold) and a sweep from 10 to 150 km/h; 10 km/h is below
/// the profile's covered band, so the sweep's first row is `null`.
fn sorel_asked() -> Report {
    let query = UploadQuery {
        iri_continuous_m: Some(1.0),
        roughness_threshold_m_per_km: Some(3.0),
        iri_units: Some(ridespec::spectral::iri::IriUnits::InPerMi),
        speeds: Some("10:150:5".into()),
        frequency_min_hz: Some(5.0),
        ..UploadQuery::default()
    };
    sorel_with(&query.options().unwrap())
}

/// Keep every chart under target/charts/ for a person to look at.
fn keep(name: &str, svg: &str) {
    let dir = format!("{}/target/charts", env!("CARGO_MANIFEST_DIR"));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(format!("{dir}/{name}.svg"), svg).unwrap();
}

fn hex(c: plotters::style::RGBColor) -> String {
    format!("#{:02X}{:02X}{:02X}", c.0, c.1, c.2)
}

/// Every polyline of a stroke colour, as its vertices in pixels.
fn polylines(doc: &Document, colour: &str) -> Vec<Vec<(f64, f64)>> {
    polylines_of(doc, colour, None)
}

/// The polylines of a stroke colour (and width, if given).
fn polylines_of(doc: &Document, colour: &str, width: Option<&str>) -> Vec<Vec<(f64, f64)>> {
    doc.descendants()
        .filter(|n| n.has_tag_name("polyline") && n.attribute("stroke") == Some(colour))
        .filter(|n| width.is_none() || n.attribute("stroke-width") == width)
        .map(|n| {
            n.attribute("points")
                .unwrap()
                .split_whitespace()
                .map(|p| {
                    let (x, y) = p.split_once(',').unwrap();
                    (x.parse().unwrap(), y.parse().unwrap())
                })
                .collect()
        })
        .collect()
}

fn vertices(doc: &Document, colour: &str) -> usize {
    polylines(doc, colour).iter().map(Vec::len).sum()
}

fn texts(doc: &Document) -> Vec<String> {
    doc.descendants()
        .filter(|n| n.has_tag_name("text"))
        .filter_map(|n| n.text().map(|t| t.trim().to_string()))
        .collect()
}

fn assert_labels(doc: &Document, labels: &[&str]) {
    let t = texts(doc);
    for l in labels {
        assert!(t.iter().any(|x| x == l), "no label {l:?} in {t:?}");
    }
}

/// Pixel of log10 value (x, y) in a frame, by the linear map of the frame's coordinate range
/// onto its pixels (y grows downwards).
fn pixel(f: &Frame, x: f64, y: f64) -> (f64, f64) {
    let tx = (x - f.x_coord[0]) / (f.x_coord[1] - f.x_coord[0]);
    let ty = (y - f.y_coord[0]) / (f.y_coord[1] - f.y_coord[0]);
    (
        f64::from(f.x_px[0]) + tx * f64::from(f.x_px[1] - f.x_px[0]),
        f64::from(f.y_px[1]) - ty * f64::from(f.y_px[1] - f.y_px[0]),
    )
}

/// One legend sample (two vertices) per named line series.
const LEGEND: usize = 2;

#[test]
fn psd_chart_draws_every_bin_of_the_band_and_the_class_bounds_where_iso_8608_puts_them() {
    let report = sorel();
    let out = charts::psd_chart(&report, SOURCE).unwrap();
    keep("psd", &out.svg);
    let doc = Document::parse(&out.svg).unwrap();
    assert_labels(
        &doc,
        &[
            "Spatial frequency n (cycles/m)",
            "Displacement PSD G_d(n) (m³)",
        ],
    );
    let [lo, hi] = report.psd.resolved_band_cpm;
    let json = serde_json::to_value(&report).unwrap();
    let n = json["psd"]["spatial_frequency_cpm"].as_array().unwrap();
    let g = json["psd"]["gd_m3"].as_array().unwrap();
    let in_band = n
        .iter()
        .zip(g)
        .filter(|(n, g)| {
            let (n, g) = (n.as_f64().unwrap(), g.as_f64().unwrap());
            n >= lo && n <= hi && g > 0.0
        })
        .count();
    assert!(in_band > 50);
    assert_eq!(vertices(&doc, &hex(charts::colour(0))), in_band + LEGEND);

    // ISO 8608: the bounds between A..H are 32e-6 * 4^i m^3 at n0 = 0.1 cycles/m, w = 2.
    let frame = out.frames[0];
    let lines = polylines(&doc, &hex(REFERENCE));
    let bounds: Vec<f64> = (0..7).map(|i| 32e-6 * 4f64.powi(i)).collect();
    let mut matched = 0;
    // (The legend's sample line is 18 px long; every longer 2-vertex grey line is a bound.)
    for line in lines
        .iter()
        .filter(|l| l.len() == 2 && l[1].0 - l[0].0 > 30.0)
    {
        // Which bound this line is: the one whose line passes nearest its first vertex.
        let (px, py) = line[0];
        let x = frame.x_coord[0]
            + (px - f64::from(frame.x_px[0])) / f64::from(frame.x_px[1] - frame.x_px[0])
                * (frame.x_coord[1] - frame.x_coord[0]);
        let Some(bound) = bounds.iter().min_by(|a, b| {
            let d = |g: f64| (pixel(&frame, x, g.log10() - 2.0 * (x + 1.0)).1 - py).abs();
            d(**a).total_cmp(&d(**b))
        }) else {
            continue;
        };
        for &(px, py) in line {
            let x = frame.x_coord[0]
                + (px - f64::from(frame.x_px[0])) / f64::from(frame.x_px[1] - frame.x_px[0])
                    * (frame.x_coord[1] - frame.x_coord[0]);
            let want = pixel(&frame, x, bound.log10() - 2.0 * (x - 0.1f64.log10()));
            assert_close(
                format_args!("class line {bound:e} at x {px}"),
                py,
                want.1,
                0.0,
                1.0,
            );
        }
        matched += 1;
    }
    assert!(matched >= 4, "only {matched} class lines");
    assert_labels(&doc, &["A", "B", "C"]);
    // The fit line: G_d(n0) (n/n0)^-2 at the fit band's ends.
    let iso = report.iso8608.as_ref().unwrap();
    let fit = polylines_of(&doc, &hex(EMPHASIS), Some("3"));
    let fit = fit
        .iter()
        .find(|l| l.len() == 2 && l[1].0 - l[0].0 > 30.0)
        .unwrap();
    for (k, n) in iso.fit_band_cpm.iter().enumerate() {
        let want = pixel(
            &frame,
            n.log10(),
            (iso.gd_n0_m3 * (n / 0.1).powi(-2)).log10(),
        );
        assert_close("fit x", fit[k].0, want.0, 0.0, 1.0);
        assert_close("fit y", fit[k].1, want.1, 0.0, 1.0);
    }
}

#[test]
fn iri_chart_has_one_bar_per_segment_and_the_overall_line() {
    let report = sorel();
    let out = charts::iri_chart(&report, SOURCE).unwrap();
    keep("iri", &out.svg);
    let doc = Document::parse(&out.svg).unwrap();
    assert_labels(
        &doc,
        &["Station (m)", "IRI (m/km)", "Overall IRI 3.34 m/km"],
    );
    // The bars are drawn at 0.85 opacity of their condition's colour (the legend sample at 0.6):
    // as many of each colour as segments the regulation's thresholds put in that category (good
    // < 95 in/mi, fair 95 to 170, poor > 170; 1 m/km = 63.36 in/mi).
    let bars = |c: usize| {
        doc.descendants()
            .filter(|n| {
                n.has_tag_name("rect")
                    && n.attribute("fill") == Some(&hex(charts::condition_colour(c, 3)))
                    && n.attribute("opacity") == Some("0.85")
            })
            .count()
    };
    let category = |m_per_km: f64| match m_per_km * 63.36 {
        v if v < 95.0 => 0,
        v if v <= 170.0 => 1,
        _ => 2,
    };
    for c in 0..3 {
        let want = report
            .iri
            .segments
            .iter()
            .filter(|s| category(s.m_per_km) == c)
            .count();
        assert_eq!(bars(c), want, "category {c}");
    }
    // The overall line sits at the report's IRI through the y mapping.
    let frame = out.frames[0];
    let line = polylines_of(&doc, &hex(EMPHASIS), Some("2"))
        .into_iter()
        .find(|l| l.len() == 2 && l[1].0 - l[0].0 > 100.0)
        .unwrap();
    let want = pixel(&frame, 0.0, report.iri.m_per_km).1;
    assert_close("overall IRI y", line[0].1, want, 0.0, 1.0);
}

/// The geo-referenced example holds good, fair and poor segments: each category its colour (the
/// Okabe-Ito bluish green, orange and vermillion) and its legend entry with the regulation's range.
#[test]
fn iri_chart_colours_each_condition_with_its_range_in_the_legend() {
    let path = format!(
        "{}/examples/profiles/geo_route.csv",
        env!("CARGO_MANIFEST_DIR")
    );
    let table = read_text(&std::fs::read(path).unwrap(), 1_000_000).unwrap();
    let query = UploadQuery {
        units: Some(ridespec::spectral::Units::Mm),
        ..UploadQuery::default()
    }
    .options()
    .unwrap();
    let report = AnalysisInputs::from_table(table, None, &query, 1_000_000)
        .unwrap()
        .analyze()
        .unwrap();
    let out = charts::iri_chart(&report, "geo_route.csv").unwrap();
    keep("iri-conditions", &out.svg);
    let doc = Document::parse(&out.svg).unwrap();
    assert_labels(
        &doc,
        &[
            "good (< 95 in/mi)",
            "fair (95–170 in/mi)",
            "poor (> 170 in/mi)",
        ],
    );
    for (c, rgb) in [(0, "#009E73"), (1, "#E69F00"), (2, "#D55E00")] {
        assert_eq!(hex(charts::condition_colour(c, 3)).to_uppercase(), rgb);
        let n = doc
            .descendants()
            .filter(|n| {
                n.has_tag_name("rect")
                    && n.attribute("fill") == Some(&hex(charts::condition_colour(c, 3)))
                    && n.attribute("opacity") == Some("0.85")
            })
            .count();
        let name = ["good", "fair", "poor"][c];
        let want = report
            .iri
            .segments
            .iter()
            .filter(|s| s.condition.as_deref() == Some(name))
            .count();
        assert!(want > 0, "{name}");
        assert_eq!(n, want, "{name}");
    }
}

#[test]
fn inertance_and_acceleration_charts_draw_one_line_per_speed_and_panel() {
    let report = sorel();
    for (kind, name) in [
        (ChartKind::Inertance, "inertance"),
        (ChartKind::Acceleration, "acceleration"),
    ] {
        let out = charts::chart(kind, &report, SOURCE).unwrap();
        keep(name, &out.svg);
        let doc = Document::parse(&out.svg).unwrap();
        assert_eq!(out.frames.len(), 2);
        assert_labels(&doc, &["Frequency f (Hz)"]);
        for (i, r) in report.responses.iter().enumerate() {
            let drawn = match kind {
                ChartKind::Inertance => 2 * r.frequency_hz.len(),
                _ => {
                    let some = |v: &Option<Vec<Option<f64>>>| {
                        v.as_ref()
                            .unwrap()
                            .iter()
                            .filter(|x| x.is_some_and(|x| x > 0.0))
                            .count()
                    };
                    some(&r.vertical_acceleration_psd) + some(&r.pitch_acceleration_psd)
                }
            };
            assert_eq!(
                vertices(&doc, &hex(charts::colour(i))),
                drawn + 2 * LEGEND,
                "{name} speed {i}"
            );
        }
    }
    let out = charts::inertance_chart(&report, SOURCE).unwrap();
    let doc = Document::parse(&out.svg).unwrap();
    assert_labels(
        &doc,
        &["|I_z| ((m/s²)/m)", "|I_θ| ((rad/s²)/m)", "25.6 km/h"],
    );
}

#[test]
fn continuous_iri_chart_shades_each_rough_area_and_draws_the_threshold() {
    // A synthetic series: 2 m/km with two bumps above a 2.5 m/km threshold.
    let station: Vec<f64> = (0..200).map(|i| i as f64).collect();
    let values: Vec<f64> = station
        .iter()
        .map(|x| {
            if (40.0..60.0).contains(x) || (120.0..130.0).contains(x) {
                4.0
            } else {
                2.0
            }
        })
        .collect();
    let areas = [[40.0, 60.0], [120.0, 130.0]];
    let c = ContinuousIriSeries {
        base_length_m: 7.62,
        station_m: &station,
        m_per_km: &values,
        threshold_m_per_km: 2.5,
        areas_base_length_m: 7.62,
        areas: &areas,
    };
    let out = charts::continuous_iri_chart(&c, "synthetic").unwrap();
    keep("continuous_iri_synthetic", &out.svg);
    let doc = Document::parse(&out.svg).unwrap();
    assert_labels(
        &doc,
        &["Station (m)", "Continuous IRI (m/km)", "Threshold 2.5 m/km"],
    );
    assert_eq!(
        vertices(&doc, &hex(charts::colour(0))),
        station.len() + LEGEND
    );
    // Two shaded areas and the legend sample; their x edges at the areas' stations.
    let frame = out.frames[0];
    let shaded: Vec<_> = doc
        .descendants()
        .filter(|n| n.has_tag_name("rect") && n.attribute("opacity") == Some("0.25"))
        .collect();
    assert_eq!(shaded.len(), areas.len());
    for (r, a) in shaded.iter().zip(&areas) {
        let x: f64 = r.attribute("x").unwrap().parse().unwrap();
        let w: f64 = r.attribute("width").unwrap().parse().unwrap();
        assert_close("area start", x, pixel(&frame, a[0], 0.0).0, 0.0, 1.0);
        assert_close("area end", x + w, pixel(&frame, a[1], 0.0).0, 0.0, 1.5);
    }
    let bad = ContinuousIriSeries {
        m_per_km: &values[..3],
        ..c
    };
    assert!(matches!(
        charts::continuous_iri_chart(&bad, "x"),
        Err(charts::ChartError::Invalid(_))
    ));
}

fn sweep() -> Vec<SweepRow> {
    (1..=12)
        .map(|i| {
            let v = 10.0 * i as f64;
            SweepRow {
                speed_kmh: v,
                vertical_acceleration_rms_m_s2: Some(0.01 * v),
                pitch_acceleration_rms_rad_s2: Some(0.002 * v),
                weighted_vertical_rms_m_s2: Some(0.008 * v),
                vibration_total_value_m_s2: Some(0.012 * v),
                dlc_front: Some(0.001 * v),
                dlc_rear: Some(0.0012 * v),
                contact_loss_probability_front: Some(0.0),
                contact_loss_probability_rear: Some(1e-300),
                roll_acceleration_rms_rad_s2: None,
                wheels: None,
            }
        })
        .collect()
}

#[test]
fn speed_sweep_chart_draws_a_point_per_speed_for_each_figure() {
    let rows = sweep();
    let out = charts::speed_sweep_chart(&rows, "synthetic").unwrap();
    let doc = Document::parse(&out.svg).unwrap();
    assert_labels(&doc, &["Speed (km/h)", "Acceleration (m/s²)", "DLC (–)"]);
    for i in 0..4 {
        assert_eq!(vertices(&doc, &hex(charts::colour(i))), rows.len() + LEGEND);
    }
    assert!(charts::speed_sweep_chart(&[], "x").is_err());
}

/// The JSON's numbers (not `null`) of `values`.
fn numbers(values: &serde_json::Value) -> usize {
    values
        .as_array()
        .unwrap()
        .iter()
        .filter(|v| v.is_f64())
        .count()
}

#[test]
fn the_reports_continuous_iri_and_sweep_are_drawn_a_mark_per_json_point() {
    let report = sorel_asked();
    let json = serde_json::to_value(&report).unwrap();

    let out = charts::chart(ChartKind::ContinuousIri, &report, SOURCE).unwrap();
    keep("continuous_iri", &out.svg);
    let doc = Document::parse(&out.svg).unwrap();
    assert_labels(
        &doc,
        &["Station (m)", "Continuous IRI (m/km)", "Threshold 3 m/km"],
    );
    let points = numbers(&json["iri"]["continuous"]["m_per_km"]);
    assert!(points > 500, "{points}");
    assert_eq!(vertices(&doc, &hex(charts::colour(0))), points + LEGEND);
    let shaded = doc
        .descendants()
        .filter(|n| n.has_tag_name("rect") && n.attribute("opacity") == Some("0.25"))
        .count();
    let areas = json["iri"]["localized_roughness"]["areas"]
        .as_array()
        .unwrap();
    assert!(!areas.is_empty());
    assert_eq!(shaded, areas.len());

    let out = charts::chart(ChartKind::SpeedSweep, &report, SOURCE).unwrap();
    keep("speed_sweep", &out.svg);
    let doc = Document::parse(&out.svg).unwrap();
    let rows = json["speed_sweep"].as_array().unwrap();
    assert_eq!(rows.len(), 29);
    assert!(
        rows[0]["vibration_total_value_m_s2"].is_null(),
        "{}",
        rows[0]
    );
    for (i, field) in [
        "vibration_total_value_m_s2",
        "weighted_vertical_rms_m_s2",
        "dlc_front",
        "dlc_rear",
    ]
    .iter()
    .enumerate()
    {
        let column: serde_json::Value = rows.iter().map(|r| r[field].clone()).collect();
        assert_eq!(
            vertices(&doc, &hex(charts::colour(i))),
            numbers(&column) + LEGEND,
            "{field}"
        );
    }

    // Not asked for: nothing to draw, saying which option to set.
    let plain = sorel();
    for (kind, option) in [
        (ChartKind::ContinuousIri, "iri_continuous_m"),
        (ChartKind::SpeedSweep, "speeds="),
    ] {
        match charts::chart(kind, &plain, SOURCE) {
            Err(charts::ChartError::NoData(why)) => assert!(why.contains(option), "{why}"),
            other => panic!("{kind:?}: {other:?}"),
        }
    }
}

/// Each CSV cell, read back, has the bits of the JSON's number, and the JSON's text.
fn assert_column(csv: &str, column: &str, json: &[serde_json::Value]) {
    let mut r = csv::Reader::from_reader(csv.as_bytes());
    let idx = r
        .headers()
        .unwrap()
        .iter()
        .position(|h| h == column)
        .unwrap();
    let cells: Vec<String> = r
        .records()
        .map(|rec| rec.unwrap()[idx].to_string())
        .collect();
    assert_eq!(cells.len(), json.len(), "{column}");
    for (cell, want) in cells.iter().zip(json) {
        match want.as_f64() {
            Some(w) => {
                assert_eq!(
                    cell.parse::<f64>().unwrap().to_bits(),
                    w.to_bits(),
                    "{column}"
                );
                assert_eq!(*cell, want.to_string(), "{column}");
            }
            None => assert_eq!(cell, "", "{column}: null is an empty cell"),
        }
    }
}

#[test]
fn csv_tables_equal_the_json_to_the_last_bit() {
    let report = sorel();
    let json = serde_json::to_value(&report).unwrap();
    let psd = tables::psd(&report);
    assert_column(
        &psd,
        "spatial_frequency_cpm",
        json["psd"]["spatial_frequency_cpm"].as_array().unwrap(),
    );
    assert_column(&psd, "gd_m3", json["psd"]["gd_m3"].as_array().unwrap());
    let bands = tables::bands(&report);
    let col = |k: &str| -> Vec<serde_json::Value> {
        json["psd"]["bands"]
            .as_array()
            .unwrap()
            .iter()
            .map(|b| b[k].clone())
            .collect()
    };
    for k in ["center_cpm", "lower_cpm", "upper_cpm", "gd_m3"] {
        assert_column(&bands, k, &col(k));
    }
    let seg = tables::iri_segments(&report);
    let segs = json["iri"]["segments"].as_array().unwrap();
    for k in ["start_m", "end_m", "m_per_km"] {
        assert_column(
            &seg,
            k,
            &segs.iter().map(|s| s[k].clone()).collect::<Vec<_>>(),
        );
    }
    let resp = tables::responses(&report);
    let speeds = json["responses"].as_array().unwrap();
    let flat = |f: &dyn Fn(&serde_json::Value) -> &serde_json::Value| -> Vec<serde_json::Value> {
        speeds
            .iter()
            .flat_map(|s| f(s).as_array().unwrap().clone())
            .collect()
    };
    assert_column(&resp, "frequency_hz", &flat(&|s| &s["frequency_hz"]));
    assert_column(
        &resp,
        "vertical_inertance_magnitude_m_s2_per_m",
        &flat(&|s| &s["vertical_inertance"]["magnitude"]),
    );
    assert_column(
        &resp,
        "pitch_inertance_phase_deg",
        &flat(&|s| &s["pitch_inertance"]["phase_deg"]),
    );
    assert_column(
        &resp,
        "vertical_acceleration_psd_m2_s4_hz",
        &flat(&|s| &s["vertical_acceleration_psd"]),
    );
    assert_column(
        &resp,
        "road_input_psd_m2_hz",
        &flat(&|s| &s["road_input_psd_m2_hz"]),
    );
    let speed_col: Vec<serde_json::Value> = speeds
        .iter()
        .flat_map(|s| vec![s["speed_kmh"].clone(); s["frequency_hz"].as_array().unwrap().len()])
        .collect();
    assert_column(&resp, "speed_kmh", &speed_col);
    assert!(tables::table(tables::TableKind::SpeedSweep, &report).is_err());
    assert_eq!(tables::TableKind::parse("nope").unwrap_err().field, "table");
}

#[test]
fn the_asked_for_tables_equal_the_json_to_the_last_bit() {
    let report = sorel_asked();
    let json = serde_json::to_value(&report).unwrap();
    let column = |rows: &serde_json::Value, k: &str| -> Vec<serde_json::Value> {
        rows.as_array()
            .unwrap()
            .iter()
            .map(|r| r[k].clone())
            .collect()
    };
    let c = tables::table(tables::TableKind::ContinuousIri, &report).unwrap();
    assert!(
        c.starts_with("station_m,m_per_km,in_per_mi\n"),
        "{}",
        &c[..40]
    );
    for k in ["station_m", "m_per_km", "in_per_mi"] {
        assert_column(&c, k, json["iri"]["continuous"][k].as_array().unwrap());
    }
    let lr = tables::table(tables::TableKind::LocalizedRoughness, &report).unwrap();
    let areas = &json["iri"]["localized_roughness"]["areas"];
    for k in [
        "start_m",
        "end_m",
        "length_m",
        "max_m_per_km",
        "max_in_per_mi",
    ] {
        assert_column(&lr, k, &column(areas, k));
    }
    let sweep = tables::table(tables::TableKind::SpeedSweep, &report).unwrap();
    let rows = &json["speed_sweep"];
    for k in rows[0].as_object().unwrap().keys() {
        assert_column(&sweep, k, &column(rows, k));
    }
    // The first speed is below the covered band: its figures are empty cells.
    assert!(
        sweep.lines().nth(1).unwrap().starts_with("10.0,,"),
        "{sweep}"
    );
    let seg = tables::table(tables::TableKind::IriSegments, &report).unwrap();
    assert_column(
        &seg,
        "in_per_mi",
        &column(&json["iri"]["segments"], "in_per_mi"),
    );
}

#[test]
fn summary_is_small_and_carries_the_reports_figures() {
    let report = sorel();
    let full = serde_json::to_value(&report).unwrap();
    let json = summary::to_json(&report, &summary::Include::Summary).unwrap();
    let bytes = json.len();
    let s: serde_json::Value = serde_json::from_slice(&json).unwrap();
    assert!(
        bytes < summary::SUMMARY_MAX_BYTES,
        "summary is {bytes} bytes"
    );
    assert_eq!(s["iri"]["m_per_km"], full["iri"]["m_per_km"]);
    assert_eq!(s["iso8608"]["class"], "B");
    assert_eq!(s["iso8608"]["gd_n0_m3"], full["iso8608"]["gd_n0_m3"]);
    assert!(s["iso8608"].get("bands_used").is_none());
    assert_eq!(
        s["modes"][0]["natural_frequency_hz"],
        full["modes"][0]["natural_frequency_hz"]
    );
    assert_eq!(
        s["responses"]["vertical_acceleration_rms_m_s2"][2],
        full["responses"][2]["vertical_acceleration_rms_m_s2"]
    );
    let parts = summary::Include::parse("iri, profile,iri").unwrap();
    // Parsed into a `Value`, the sections' keys are sorted.
    let v: serde_json::Value =
        serde_json::from_slice(&summary::to_json(&report, &parts).unwrap()).unwrap();
    assert_eq!(
        v.as_object().unwrap().keys().collect::<Vec<_>>(),
        ["iri", "profile"]
    );
    assert_eq!(v["iri"], full["iri"]);
    assert_eq!(
        summary::Include::parse("psd,nope").unwrap_err().field,
        "include"
    );
}

/// The class C example (mm) on the full car at 80 and 120 km/h with the time domain's series
/// every 1 m: the chart draws the first speed.
fn class_c_full_car() -> Report {
    let path = format!(
        "{}/examples/profiles/synthetic_class_c.csv",
        env!("CARGO_MANIFEST_DIR")
    );
    let table = read_text(&std::fs::read(path).unwrap(), 1_000_000).unwrap();
    let query = UploadQuery {
        units: Some(ridespec::spectral::Units::Mm),
        speeds_kmh: Some("80,120".into()),
        vehicle: Some("eom-full-car".into()),
        time_step_m: Some(1.0),
        ..UploadQuery::default()
    };
    AnalysisInputs::from_table(table, None, &query.options().unwrap(), 1_000_000)
        .unwrap()
        .analyze()
        .unwrap()
}

/// 400 m of an ISO 8608 class F road (G_d(n0) = 4096e-6 m³) under the half-car at 110 km/h:
/// the wheels leave the road.
fn class_f_half_car() -> Report {
    use ridespec::spectral::response::Speeds;
    use ridespec::spectral::time::TimeDomainOptions;
    use ridespec::spectral::{analyze, vehicle::preset, AnalysisOptions, Profile, Units};
    let dx = 0.1;
    let z = ridespec::spectral::synthetic::iso_profile(4000, dx, 4096e-6, 2.0, 7);
    let profile = Profile::uniform(vec![z], dx, 0.0, Units::M).unwrap();
    let options = AnalysisOptions {
        speeds: Some(Speeds::new(vec![110.0]).unwrap()),
        time_domain: Some(TimeDomainOptions::new(Some(0.5)).unwrap()),
        ..AnalysisOptions::default()
    };
    analyze(&profile, &preset("barbosa-2011").unwrap(), &options).unwrap()
}

/// The circles of a stroke colour, as their centres in pixels.
fn rings(doc: &Document, colour: &str) -> Vec<(f64, f64)> {
    doc.descendants()
        .filter(|n| n.has_tag_name("circle") && n.attribute("stroke") == Some(colour))
        .map(|n| {
            let c = |a| n.attribute(a).unwrap().parse::<f64>().unwrap();
            (c("cx"), c("cy"))
        })
        .collect()
}

/// The polylines of a colour lying inside a frame's plotting area (a legend sample of a panel
/// lies inside it too: two vertices).
fn polylines_in(doc: &Document, colour: &str, f: &Frame) -> Vec<Vec<(f64, f64)>> {
    let inside = |&(x, y): &(f64, f64)| {
        x >= f64::from(f.x_px[0]) - 0.5
            && x <= f64::from(f.x_px[1]) + 0.5
            && y >= f64::from(f.y_px[0]) - 0.5
            && y <= f64::from(f.y_px[1]) + 0.5
    };
    polylines(doc, colour)
        .into_iter()
        .filter(|l| l.iter().all(inside))
        .collect()
}

/// The seat panel rings each of the report's peaks where the frame's axis arithmetic puts its
/// station and value, and draws a vertex per series point; the force panel a line per wheel, a
/// vertex per point at the wheel's own station (the front axle's minus its distance behind),
/// and no shade when no wheel leaves the road.
#[test]
fn time_domain_chart_rings_each_peak_and_draws_each_wheels_force() {
    let report = class_c_full_car();
    let out = charts::chart(ChartKind::TimeDomain, &report, "synthetic_class_c.csv").unwrap();
    keep("time_domain_class_c", &out.svg);
    let doc = Document::parse(&out.svg).unwrap();
    assert_eq!(out.frames.len(), 2);
    let td = report.responses[0].time_domain.as_ref().unwrap();
    let series = td.series.as_ref().unwrap();
    assert_labels(
        &doc,
        &[
            "Station of the front axle (m)",
            "Station of the wheel (m)",
            "Weighted acceleration a_wz (m/s²)",
            "Tyre force (N)",
            "a_wz, a point every 1 m",
        ],
    );
    assert!(texts(&doc)
        .iter()
        .any(|t| t.starts_with("Time domain at 80 km/h (the first of 2 listed speeds)")));

    // One ring per peak (and the legend's), at the peak's station and a_w.
    let seat = out.frames[0];
    let peaks = &td.seat.peaks;
    assert_eq!(peaks.len(), ridespec::spectral::time::drive::PEAKS);
    let drawn = rings(&doc, &hex(charts::colour(1)));
    assert_eq!(drawn.len(), peaks.len() + 1);
    for (p, (x, y)) in peaks.iter().zip(&drawn) {
        let (px, py) = pixel(&seat, p.station_m, p.weighted_m_s2);
        assert_close("peak x", *x, px, 0.0, 1.0);
        assert_close("peak y", *y, py, 0.0, 1.0);
    }
    // The series: a vertex per point of the report's.
    let line: usize = polylines_in(&doc, &hex(charts::colour(0)), &seat)
        .iter()
        .map(Vec::len)
        .sum();
    assert_eq!(line, series.station_m.len() + LEGEND);

    // The force panel: each wheel's line at its own station.
    let force = out.frames[1];
    let wheels = [
        ("axle_1_left", 0.0),
        ("axle_1_right", 0.0),
        ("axle_2_left", 1.189 + 1.696),
        ("axle_2_right", 1.189 + 1.696),
    ];
    assert_eq!(
        series.tyre_force_n.keys().collect::<Vec<_>>(),
        wheels.iter().map(|w| w.0).collect::<Vec<_>>()
    );
    for (i, (name, behind)) in wheels.iter().enumerate() {
        let f = &series.tyre_force_n[*name];
        let lines = polylines_in(&doc, &hex(charts::colour(i)), &force);
        let data = lines.iter().max_by_key(|l| l.len()).unwrap();
        let on_road: Vec<(f64, f64)> = series
            .station_m
            .iter()
            .zip(f)
            .map(|(x, f)| (x - behind, *f))
            .filter(|p| p.0 >= series.station_m[0] - 1e-9)
            .collect();
        assert_eq!(data.len(), on_road.len(), "{name}");
        for (got, want) in [
            (data[0], on_road[0]),
            (data[data.len() - 1], on_road[on_road.len() - 1]),
        ] {
            let (px, py) = pixel(&force, want.0, want.1);
            assert_close(format_args!("{name} x"), got.0, px, 0.0, 1.0);
            assert_close(format_args!("{name} y"), got.1, py, 0.0, 1.0);
        }
        assert!(td.wheels[*name].contact_lost.is_empty());
    }
    // The zero line across the panel.
    let zero = polylines_in(&doc, &hex(EMPHASIS), &force);
    let y0 = pixel(&force, 0.0, 0.0).1;
    assert!(
        zero.iter()
            .any(|l| l.len() == 2 && (l[0].1 - y0).abs() <= 1.0 && (l[1].0 - l[0].0) > 700.0),
        "{zero:?}"
    );
    let shaded = doc
        .descendants()
        .filter(|n| n.has_tag_name("rect") && n.attribute("opacity") == Some("0.25"))
        .count();
    assert_eq!(shaded, 0);

    // Without the series: nothing to draw, naming the option.
    match charts::chart(ChartKind::TimeDomain, &sorel(), SOURCE) {
        Err(charts::ChartError::NoData(why)) => assert!(why.contains("time_step_m"), "{why}"),
        other => panic!("{other:?}"),
    }
}

/// On a class F road at 110 km/h the half-car's wheels leave the road: one shaded rectangle per
/// listed interval in its wheel's colour, its edges where the frame's axis arithmetic puts the
/// interval's first and last sample's stations, half a simulated sample's spacing out (at least
/// a pixel wide).
#[test]
fn time_domain_chart_shades_each_interval_a_wheel_leaves_the_road() {
    let report = class_f_half_car();
    let out = charts::chart(ChartKind::TimeDomain, &report, "class F").unwrap();
    keep("time_domain_class_f", &out.svg);
    let doc = Document::parse(&out.svg).unwrap();
    let r = &report.responses[0];
    let td = r.time_domain.as_ref().unwrap();
    let half = r.speed_mps / td.sample_rate_hz / 2.0;
    let force = out.frames[1];
    let (mut listed, mut total) = (0, 0);
    for (i, name) in ["front", "rear"].iter().enumerate() {
        let w = &td.wheels[*name];
        let fill = hex(charts::colour(i));
        let shaded: Vec<_> = doc
            .descendants()
            .filter(|n| {
                n.has_tag_name("rect")
                    && n.attribute("opacity") == Some("0.25")
                    && n.attribute("fill") == Some(fill.as_str())
            })
            .collect();
        assert_eq!(shaded.len(), w.contact_lost.len(), "{name}");
        for (r, c) in shaded.iter().zip(&w.contact_lost) {
            let a = |k| r.attribute(k).unwrap().parse::<f64>().unwrap();
            let (x0, x1) = (
                pixel(&force, c.start_m - half, 0.0).0,
                pixel(&force, c.end_m + half, 0.0).0,
            );
            assert_close("start", a("x"), x0, 0.0, 1.0);
            assert_close("end", a("x") + a("width"), x1.max(x0 + 1.0), 0.0, 1.5);
            assert_close("top", a("y"), f64::from(force.y_px[0]), 0.0, 1.0);
        }
        listed += w.contact_lost.len();
        total += w.contact_lost_count;
    }
    assert!(td.wheels["front"].contact_lost_count > 0);
    assert!(listed > 0);
    let caption = if listed == total {
        format!("shaded: {total} intervals")
    } else {
        format!("{listed} of {total} intervals")
    };
    assert!(
        texts(&doc).iter().any(|t| t.contains(&caption)),
        "{caption} in {:?}",
        texts(&doc)
    );
}
