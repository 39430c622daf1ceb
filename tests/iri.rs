//! Continuous IRI, localized roughness, the IRI of irregular stations and IRI units against
//! independent references: numpy/scipy (tests/fixtures/iri_continuous.json, written by
//! scripts/gen_iri_fixtures.py), WTP-46's published running IRI, and analytic results.

use ridespec::close::{assert_all_close, assert_close};
use ridespec::spectral::iri::{
    self, profile_iri, ContinuousOptions, IriOptions, IriPlan, IriUnits, RoughnessOptions,
};
use ridespec::spectral::{analyze, AnalysisOptions, Model, Profile, Units};
use serde_json::Value;

fn read(path: &str) -> String {
    std::fs::read_to_string(format!("{}/{path}", env!("CARGO_MANIFEST_DIR"))).unwrap()
}

fn columns(text: &str, sep: char, skip: usize) -> (Vec<f64>, Vec<f64>) {
    text.lines()
        .skip(skip)
        .filter(|l| !l.trim().is_empty())
        .map(|l| {
            let mut it = l
                .split(sep)
                .filter(|v| !v.is_empty())
                .map(|v| v.trim().parse::<f64>().unwrap());
            (it.next().unwrap(), it.next().unwrap())
        })
        .unzip()
}

fn fixture() -> Value {
    serde_json::from_str(&read("tests/fixtures/iri_continuous.json")).unwrap()
}

fn floats(v: &Value) -> Vec<f64> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

#[test]
fn continuous_iri_and_localized_roughness_match_numpy_on_the_measured_profile() {
    let (x, z) = columns(&read("examples/profiles/sorel_profile_1.txt"), ' ', 0);
    let profile = Profile::uniform(vec![z], 0.25, x[0], Units::M).unwrap();
    let f = fixture();
    let measured = &f["measured"];
    for case in measured["cases"].as_array().unwrap() {
        let base = case["base_length_m"].as_f64().unwrap();
        let options = IriOptions {
            segment_length_m: 100.0,
            localized_roughness: Some(RoughnessOptions {
                base_length_m: base,
                threshold_m_per_km: case["threshold_m_per_km"].as_f64().unwrap(),
            }),
            continuous: Some(ContinuousOptions {
                base_length_m: base,
                step_m: case["step_m"].as_f64().unwrap(),
            }),
        };
        let out = profile_iri(&profile, &IriPlan::new(&profile, &options).unwrap());
        let t = &out.tracks[0];
        assert_close(
            "IRI",
            t.m_per_km,
            measured["m_per_km"].as_f64().unwrap(),
            1e-9,
            0.0,
        );
        let lr = &t.localized_roughness;
        let areas = case["areas"].as_array().unwrap();
        assert_eq!(lr.count, case["count"].as_u64().unwrap() as usize);
        assert_eq!(lr.areas.len(), areas.len());
        for (i, (got, want)) in lr.areas.iter().zip(areas).enumerate() {
            let w = |k: &str| want[k].as_f64().unwrap();
            assert_close(
                format_args!("area {i} start"),
                got.start_m,
                w("start_m"),
                0.0,
                0.25,
            );
            assert_close(
                format_args!("area {i} end"),
                got.end_m,
                w("end_m"),
                0.0,
                0.25,
            );
            assert_close(
                format_args!("area {i} length"),
                got.length_m,
                w("length_m"),
                0.0,
                0.25,
            );
            assert_close(
                format_args!("area {i} peak"),
                got.max_m_per_km,
                w("max_m_per_km"),
                1e-6,
                0.0,
            );
        }
        assert_close(
            "total",
            lr.total_length_m,
            case["total_length_m"].as_f64().unwrap(),
            1e-9,
            0.0,
        );
        assert_close(
            "percent",
            lr.percent,
            case["percent"].as_f64().unwrap(),
            1e-9,
            0.0,
        );
        let c = t.continuous.as_ref().unwrap();
        assert_all_close("series", &c.m_per_km, &floats(&case["m_per_km"]), 1e-9, 0.0);
        assert_all_close(
            "stations",
            &c.station_m,
            &floats(&case["station_m"]),
            1e-12,
            0.0,
        );
    }
}

/// The published WTP-46 running IRI gives the bump's windows: the sum of r over steps [a, b) is
/// R_b - R_a with R_n = n running_n / 1000.
#[test]
fn a_bump_in_a_long_flat_profile_makes_one_rough_area_where_its_windows_see_it() {
    let (_, bump_mm) = columns(&read("tests/fixtures/bump_profile_dx0.25_mm.csv"), ',', 1);
    let (_, running) = columns(&read("tests/fixtures/expected_running_iri.csv"), ',', 1);
    let dx = 0.25;
    let lead = 400; // 100 m of flat road before the bump profile's first sample
    let mut z = vec![0.0; lead];
    z.extend(bump_mm.iter().map(|v| v * 1e-3));
    z.extend(vec![0.0; 680]);
    let profile = Profile::uniform(vec![z], dx, 0.0, Units::M).unwrap();
    let options = IriOptions::default();
    let out = profile_iri(&profile, &IriPlan::new(&profile, &options).unwrap());
    let lr = &out.tracks[0].localized_roughness;
    // Expected from the published running IRI: window j (relative to the bump profile's start)
    // covers relative steps j .. j + K; before the bump profile r is 0.
    let k = (7.62f64 / dx).round() as i64;
    let cum = |n: i64| -> f64 {
        let n = n.clamp(0, running.len() as i64);
        if n == 0 {
            0.0
        } else {
            running[n as usize - 1] * n as f64 / 1000.0
        }
    };
    let c = |j: i64| 1000.0 * (cum(j + k) - cum(j)) / k as f64;
    // Windows end before step 4 (the first slope the bump makes) see nothing: c = 0.
    let first_seen = 4 - k + 1;
    assert_eq!(c(first_seen - 1), 0.0);
    let rough: Vec<i64> = (first_seen..120 - k + 1).filter(|&j| c(j) > 2.5).collect();
    let (first, last) = (rough[0], *rough.last().unwrap());
    assert_eq!(rough.len() as i64, last - first + 1, "one run");
    let peak = rough.iter().map(|&j| c(j)).fold(0.0, f64::max);
    assert_eq!(lr.count, 1);
    let area = &lr.areas[0];
    let centre = |j: i64| (lead as i64 + j) as f64 * dx + k as f64 / 2.0 * dx;
    assert_close("start", area.start_m, centre(first), 0.0, dx);
    assert_close("end", area.end_m, centre(last) + dx, 0.0, dx);
    assert!(area.start_m >= centre(first_seen) - 1e-9);
    // The published running IRI is rounded to 1e-5 m/km: the window mean to about 1e-4.
    assert_close("peak", area.max_m_per_km, peak, 0.0, 1e-4);

    // With a threshold of 0 the area starts exactly at the first window that sees the bump and
    // runs to the end (the car's free response never dies out exactly).
    let options = IriOptions {
        localized_roughness: Some(RoughnessOptions {
            threshold_m_per_km: 0.0,
            ..Default::default()
        }),
        ..IriOptions::default()
    };
    let out = profile_iri(&profile, &IriPlan::new(&profile, &options).unwrap());
    let lr = &out.tracks[0].localized_roughness;
    assert_eq!(lr.count, 1);
    assert_close("start", lr.areas[0].start_m, centre(first_seen), 1e-12, 0.0);
    let steps = profile.samples() as f64 - 1.0;
    assert_close(
        "end",
        lr.areas[0].end_m,
        (steps - k as f64 + 1.0) * dx + k as f64 / 2.0 * dx,
        1e-12,
        0.0,
    );
}

#[test]
fn the_iri_of_irregular_stations_is_that_of_their_interpolant() {
    let (x, z) = columns(
        &read("examples/profiles/sorel_profile_2_irregular.txt"),
        ' ',
        0,
    );
    let profile = Profile::from_stations(&x, vec![z], None, Units::M, usize::MAX).unwrap();
    assert!(profile.resampled());
    let report = analyze(&profile, &Model::default(), &AnalysisOptions::default()).unwrap();
    let fine = fixture()["irregular"]["m_per_km"].as_f64().unwrap();
    // numpy: numpy.interp at 1 mm (converged: 0.5 mm changes it by 6e-6 relative).
    assert_close("IRI", report.iri.m_per_km, fine, 1e-3, 0.0);
    // Segment IRIs come from the same run: their step-weighted mean is the IRI.
    let segs = &report.iri.segments;
    let total: f64 = segs
        .iter()
        .map(|s| s.m_per_km * (s.end_m - s.start_m))
        .sum();
    let span = segs.last().unwrap().end_m - segs[0].start_m;
    assert_close("segments", total / span, report.iri.m_per_km, 1e-9, 0.0);
}

#[test]
fn a_uniform_profile_given_as_stations_gives_the_uniform_numbers_exactly() {
    let (x, z) = columns(&read("examples/profiles/sorel_profile_1.txt"), ' ', 0);
    let a = Profile::from_stations(&x, vec![z.clone()], None, Units::M, usize::MAX).unwrap();
    let b = Profile::uniform(vec![z.clone()], 0.25, x[0], Units::M).unwrap();
    assert!(!a.resampled());
    let opts = AnalysisOptions::default();
    let (ra, rb) = (
        analyze(&a, &Model::default(), &opts).unwrap(),
        analyze(&b, &Model::default(), &opts).unwrap(),
    );
    assert_eq!(ra.iri, rb.iri);
    // And the numbers the IRI had before localized roughness: numpy's (fixture) to 1e-9.
    let want = fixture()["measured"]["m_per_km"].as_f64().unwrap();
    assert_close("IRI", ra.iri.m_per_km, want, 1e-9, 0.0);
    let t = iri::track_iri(&z, 0.25, x[0], 100.0).unwrap();
    assert_eq!(t, ra.iri.tracks[0]);
}

fn walk(v: &Value, path: &str, pairs: &mut usize) {
    match v {
        Value::Object(m) => {
            for (key, val) in m {
                if let Some(stem) = key.strip_suffix("m_per_km") {
                    let other = m
                        .get(&format!("{stem}in_per_mi"))
                        .unwrap_or_else(|| panic!("{path}.{key} has no {stem}in_per_mi beside it"));
                    match (val, other) {
                        (Value::Array(a), Value::Array(b)) => {
                            for (x, y) in a.iter().zip(b) {
                                assert_eq!(y.as_f64().unwrap(), x.as_f64().unwrap() * 63.36);
                                *pairs += 1;
                            }
                        }
                        (Value::Null, Value::Null) => {}
                        _ if val.is_null() => panic!("{path}.{key} is null but in/mi is not"),
                        _ => {
                            assert_eq!(
                                other.as_f64().unwrap(),
                                val.as_f64().unwrap() * 63.36,
                                "{path}.{key}"
                            );
                            *pairs += 1;
                        }
                    }
                }
                walk(val, &format!("{path}.{key}"), pairs);
            }
        }
        Value::Array(a) => a.iter().for_each(|x| walk(x, path, pairs)),
        _ => {}
    }
}

#[test]
fn in_per_mi_is_every_m_per_km_times_63_36_and_absent_by_default() {
    let (x, z) = columns(&read("examples/profiles/sorel_profile_1.txt"), ' ', 0);
    let z2: Vec<f64> = z
        .iter()
        .enumerate()
        .map(|(i, v)| v + 1e-3 * (i as f64 * 0.3).sin())
        .collect();
    let profile = Profile::uniform(vec![z, z2], 0.25, x[0], Units::M).unwrap();
    let mut opts = AnalysisOptions {
        iri_continuous: Some(ContinuousOptions::default()),
        ..AnalysisOptions::default()
    };
    let plain =
        serde_json::to_value(analyze(&profile, &Model::default(), &opts).unwrap().iri).unwrap();
    // No in/mi figure (the condition scheme's unit may say "in_per_mi": a value, not a figure).
    assert!(!plain.to_string().contains("in_per_mi\":"));
    opts.iri_units = IriUnits::InPerMi;
    let report = analyze(&profile, &Model::default(), &opts).unwrap();
    let v = serde_json::to_value(&report.iri).unwrap();
    let mut pairs = 0;
    walk(&v, "iri", &mut pairs);
    assert!(v["localized_roughness"]["count"].as_u64().unwrap() > 0);
    assert!(pairs > 100, "{pairs}");
    // 1 m/km = 1.609344 km/mi / 0.0254 m/in / 1000 in/mi, exactly.
    assert_close(
        "factor",
        iri::IN_PER_MI_PER_M_PER_KM,
        1.609344 / 0.0254,
        1e-15,
        0.0,
    );
}

#[test]
fn bad_roughness_and_continuous_options_name_their_field() {
    let z: Vec<f64> = (0..400).map(|i| 1e-3 * (0.1 * i as f64).sin()).collect();
    let profile = Profile::uniform(vec![z], 0.25, 0.0, Units::M).unwrap();
    let err = |o: IriOptions| IriPlan::new(&profile, &o).unwrap_err().field;
    let rough = |base_length_m, threshold_m_per_km| IriOptions {
        localized_roughness: Some(RoughnessOptions {
            base_length_m,
            threshold_m_per_km,
        }),
        ..IriOptions::default()
    };
    let cont = |base_length_m, step_m| IriOptions {
        continuous: Some(ContinuousOptions {
            base_length_m,
            step_m,
        }),
        ..IriOptions::default()
    };
    let base = "iri.localized_roughness.base_length_m";
    let thr = "iri.localized_roughness.threshold_m_per_km";
    assert_eq!(err(rough(0.1, 2.5)), base);
    assert_eq!(err(rough(1000.0, 2.5)), base);
    assert_eq!(err(rough(f64::NAN, 2.5)), base);
    assert_eq!(err(rough(7.62, -1.0)), thr);
    assert_eq!(err(rough(7.62, f64::NAN)), thr);
    assert_eq!(err(rough(7.62, f64::INFINITY)), thr);
    assert_eq!(err(cont(7.62, 0.0)), "iri.continuous.step_m");
    assert_eq!(err(cont(7.62, -1.0)), "iri.continuous.step_m");
    assert_eq!(err(cont(7.62, 0.1)), "iri.continuous.step_m");
    assert_eq!(err(cont(0.0, 1.0)), "iri.continuous.base_length_m");
    // At the bounds: one spacing, and the whole IRI length (400 - 1 steps).
    assert!(IriPlan::new(&profile, &rough(0.25, 0.0)).is_ok());
    assert!(IriPlan::new(&profile, &rough(399.0 * 0.25, 0.0)).is_ok());
    assert!(IriPlan::new(&profile, &cont(0.25, 0.25)).is_ok());
}
