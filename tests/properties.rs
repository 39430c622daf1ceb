//! Properties of the request path, with proptest, and the regression tests of what the fuzz
//! targets in fuzz/ found:
//! * the text reader never panics on arbitrary bytes, and the chunks a body arrives in never change
//!   what it reads;
//! * numeric tables (any delimiter, header, comments, CRLF, uniform or irregular stations) read
//!   back exactly, and their analysis has only finite numbers;
//! * JSON requests built from random values, extreme but finite ones included, are either refused
//!   with an `InvalidInput` (a 4xx through the service) or answered with finite numbers only.
//!
//! The finiteness checks are shared with the fuzz targets (fuzz/fuzz_targets/common/mod.rs).
//! Each regression test's doc says what the bug was and what fixed it. A test that holds an input
//! failing today is marked `#[ignore = "bug: ..."]`, its doc saying where and how to fix it, and
//! loses its `ignore` when the fix lands (`cargo test --test properties -- --ignored` runs them);
//! none is, today. The tests whose failure would be an abort or an out-of-memory run in a child
//! process.

#[path = "../fuzz/fuzz_targets/common/mod.rs"]
mod common;

use axum::body::Body;
use axum::http::{header, Request, StatusCode};
use http_body_util::BodyExt;
use proptest::prelude::*;
use proptest::test_runner::Config;
use ridespec::formats::{
    read_text, table_to_profile, Table, TableOptions, TextReader, UploadError,
};
use ridespec::request::VehicleSpec;
use ridespec::request::{
    AnalysisInputs, AnalysisRequest, AnalysisSettings, ModesRequest, QueryOptions,
};
use ridespec::spectral::synthetic::SplitMix64;
use ridespec::spectral::vehicle::modes;
use ridespec::spectral::{analyze, InvalidInput, Report};
use ridespec::spectral::{Profile, ProfileError, Units};
use serde_json::{json, Value};
use std::sync::OnceLock;
use tower::ServiceExt;

/// The analysis of a profile with these settings, as the request path resolves them.
fn run_analysis(profile: &Profile, settings: &AnalysisSettings) -> Result<Report, InvalidInput> {
    let (vehicle, options) = settings.resolve()?;
    analyze(profile, &vehicle, &options)
}

/// The sample limit the properties run under (as the service's `max_samples`); resampling is
/// held to it too.
const MAX_SAMPLES: usize = 20_000;

fn read_chunked(
    text: &[u8],
    sizes: &[usize],
    empty_feeds: bool,
    max_rows: usize,
) -> Result<Table, UploadError> {
    let mut reader = TextReader::new(max_rows);
    let mut rest = text;
    let mut i = 0;
    while !rest.is_empty() {
        let n = sizes[i % sizes.len()].clamp(1, rest.len());
        reader.feed(&rest[..n])?;
        if empty_feeds {
            reader.feed(&[])?;
        }
        rest = &rest[n..];
        i += 1;
    }
    reader.finish()
}

// ---------------------------------------------------------------- the reader on arbitrary bytes

/// Bytes biased towards what a delimited profile is made of, with any byte now and then.
fn upload_bytes() -> impl Strategy<Value = Vec<u8>> {
    let alphabet: &[u8] = b"0123456789.-+eE,; \t\r\n#xnaifINF";
    prop::collection::vec(
        prop_oneof![
            6 => prop::sample::select(alphabet),
            1 => any::<u8>(),
        ],
        0..400,
    )
}

proptest! {
    #![proptest_config(Config { cases: 512, ..Config::default() })]

    #[test]
    fn reader_never_panics_and_chunking_never_changes_the_result(
        text in upload_bytes(),
        sizes in prop::collection::vec(1usize..24, 1..8),
        empty_feeds in any::<bool>(),
        max_rows in 1usize..40,
    ) {
        let whole = read_text(&text, max_rows);
        let chunked = read_chunked(&text, &sizes, empty_feeds, max_rows);
        prop_assert_eq!(&whole, &chunked, "{:?}", String::from_utf8_lossy(&text));
        let bytewise = read_chunked(&text, &[1], false, max_rows);
        prop_assert_eq!(&whole, &bytewise);
        if let Ok(table) = whole {
            prop_assert!(!table.columns.is_empty());
            let rows = table.columns[0].len();
            prop_assert!(rows <= max_rows);
            prop_assert!(table.columns.iter().all(|c| c.len() == rows));
            prop_assert!(table.columns.iter().flatten().all(|v| v.is_finite()));
        }
    }
}

proptest! {
    #![proptest_config(Config { cases: 512, ..Config::default() })]

    /// Every number reads as `str::parse` reads it, bit for bit (the reader's own fast path for
    /// short decimals included), or the row is refused.
    #[test]
    fn numbers_read_as_str_parse_reads_them(
        tokens in prop::collection::vec(
            "[-+]?[0-9]{0,18}(\\.[0-9]{0,18})?([eE][-+]?[0-9]{1,3})?",
            1..40,
        ),
    ) {
        let mut text = String::new();
        for t in &tokens {
            text.push_str(t);
            text.push('\n');
        }
        let expected: Result<Vec<f64>, ()> = tokens
            .iter()
            .filter(|t| !t.is_empty())
            .map(|t| t.parse::<f64>().ok().filter(|v| v.is_finite()).ok_or(()))
            .collect();
        match (read_text(text.as_bytes(), 100), expected) {
            (Ok(table), Ok(values)) => {
                prop_assert!(!table.header);
                let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
                prop_assert_eq!(bits(&table.columns[0]), bits(&values), "{:?}", tokens);
            }
            // A token std does not take is refused (or, first, taken as a header).
            (Ok(table), Err(())) => prop_assert!(table.header, "{:?} read as {:?}", tokens, table),
            (Err(_), Ok(values)) => prop_assert!(values.is_empty(), "{:?} refused", tokens),
            (Err(_), Err(())) => {}
        }
    }
}

// ---------------------------------------------------------------- numeric tables

/// A table as uploaded: its values, and how it is written.
#[derive(Debug, Clone)]
struct TableText {
    /// Station (when more than one column) then one column per track, exactly as written.
    columns: Vec<Vec<f64>>,
    delimiter: &'static str,
    header: bool,
    crlf: bool,
    /// A comment line before every n-th row (0: none).
    comment_every: usize,
    /// A blank line before every n-th row (0: none).
    blank_every: usize,
    trailing_comments: bool,
    final_newline: bool,
    exponent: bool,
    opts: TableOptions,
}

impl TableText {
    fn render(&self) -> Vec<u8> {
        let eol = if self.crlf { "\r\n" } else { "\n" };
        let mut out = String::new();
        out.push_str(&format!("# a profile, as a profiler exports it{eol}"));
        if self.header {
            let names: Vec<String> = (0..self.columns.len())
                .map(|c| match (c, self.columns.len()) {
                    (0, 1) => "elevation".to_string(),
                    (0, _) => "station_m".to_string(),
                    (c, _) => format!("track{c}_z"),
                })
                .collect();
            out.push_str(&names.join(self.delimiter));
            out.push_str(eol);
        }
        let rows = self.columns[0].len();
        for r in 0..rows {
            if self.comment_every > 0 && r % self.comment_every == 0 {
                out.push_str(&format!("  # row {r}, with, delimiters; inside{eol}"));
            }
            if self.blank_every > 0 && r % self.blank_every == 0 {
                out.push_str(" \t");
                out.push_str(eol);
            }
            let fields: Vec<String> = self
                .columns
                .iter()
                .map(|c| {
                    if self.exponent {
                        format!("{:e}", c[r])
                    } else {
                        format!("{}", c[r])
                    }
                })
                .collect();
            out.push_str(&fields.join(self.delimiter));
            if self.trailing_comments && r % 3 == 1 {
                out.push_str(" # note");
            }
            if r + 1 < rows || self.final_newline {
                out.push_str(eol);
            }
        }
        out.into_bytes()
    }
}

fn log_uniform(lo: f64, hi: f64) -> impl Strategy<Value = f64> {
    (lo.ln()..hi.ln()).prop_map(f64::exp)
}

prop_compose! {
    fn table_text()(
        tracks in 0usize..4,
        rows in 64usize..320,
        dx in log_uniform(0.01, 2.0),
        start in -1e4..1e4f64,
        irregular in any::<bool>(),
        spacing_factor in prop::option::of(0.7..1.6f64),
        amplitude in log_uniform(1e-5, 10.0),
        offset in -1e3..1e3f64,
        seed in any::<u64>(),
        delimiter in prop::sample::select(vec![",", ";", "\t", " ", "   ", " \t ", ", ", " ; "]),
        header in any::<bool>(),
        crlf in any::<bool>(),
        comment_every in prop::sample::select(vec![0usize, 1, 7, 50]),
        blank_every in prop::sample::select(vec![0usize, 1, 13]),
        trailing_comments in any::<bool>(),
        final_newline in any::<bool>(),
        exponent in any::<bool>(),
        mm in any::<bool>(),
        one_column_start in prop::option::of(-1e4..1e4f64),
    ) -> TableText {
        let mut rng = SplitMix64::new(seed);
        let elevations = |rng: &mut SplitMix64| -> Vec<f64> {
            let k = 0.05 + rng.next_f64();
            (0..rows)
                .map(|i| {
                    let noise = rng.next_f64() - 0.5;
                    offset + amplitude * ((k * i as f64).sin() + noise)
                })
                .collect()
        };
        let units = if mm { Units::Mm } else { Units::M };
        let mut columns = Vec::new();
        let opts = if tracks == 0 {
            columns.push(elevations(&mut rng));
            TableOptions {
                spacing_m: Some(dx),
                units,
                start_m: one_column_start,
                ..TableOptions::default()
            }
        } else {
            let mut x = start;
            let stations: Vec<f64> = (0..rows)
                .map(|i| {
                    if irregular {
                        x += dx * (0.4 + 1.2 * rng.next_f64());
                        x
                    } else {
                        start + i as f64 * dx
                    }
                })
                .collect();
            columns.push(stations);
            for _ in 0..tracks {
                columns.push(elevations(&mut rng));
            }
            TableOptions {
                spacing_m: spacing_factor.map(|f| f * dx),
                units,
                start_m: None,
                ..TableOptions::default()
            }
        };
        TableText {
            columns,
            delimiter,
            header,
            crlf,
            comment_every,
            blank_every,
            trailing_comments,
            final_newline,
            exponent,
            opts,
        }
    }
}

proptest! {
    #![proptest_config(Config { cases: 96, ..Config::default() })]

    #[test]
    fn numeric_tables_read_back_exactly_and_analyse_to_finite_numbers(
        t in table_text(),
        sizes in prop::collection::vec(1usize..200, 1..6),
    ) {
        let text = t.render();
        let table = read_text(&text, MAX_SAMPLES)
            .map_err(|e| TestCaseError::fail(format!("{e}\n{}", String::from_utf8_lossy(&text))))?;
        prop_assert_eq!(&table.columns, &t.columns);
        prop_assert_eq!(table.header, t.header);
        prop_assert_eq!(&read_chunked(&text, &sizes, false, MAX_SAMPLES), &Ok(table.clone()));

        let profile = table_to_profile(table, &t.opts, MAX_SAMPLES)
            .map_err(|e| TestCaseError::fail(format!("table_to_profile: {e}")))?;
        let dx = profile.spacing_m();
        match run_analysis(&profile, &AnalysisSettings::default()) {
            Ok(report) => {
                if let Err(e) = common::check_report(&report) {
                    return Err(TestCaseError::fail(format!("non-finite report: {e}")));
                }
                prop_assert_eq!(report.profile.samples, profile.samples());
                prop_assert_eq!(report.profile.tracks, t.columns.len().max(2) - 1);
            }
            // Refusals are fine where the analysis cannot run: a Welch estimate needs 64
            // samples, the IRI's 250 mm base more than its own span.
            Err(e) => prop_assert!(
                profile.samples() < 128 || dx < 0.02,
                "a profile of {} samples at {dx} m refused: {e}",
                profile.samples()
            ),
        }
    }
}

// ---------------------------------------------------------------- JSON requests, extreme values

/// Finite values, with the extremes a client may send.
fn wild() -> impl Strategy<Value = f64> {
    prop_oneof![
        3 => -10.0..10.0f64,
        2 => prop::sample::select(vec![
            0.0, -0.0, 1e300, -1e300, 1e-300, -1e-300, 5e-324, f64::MAX, f64::MIN,
            f64::MIN_POSITIVE, 1e9, 1e10, -1e10, 1e-3, 1e-4, 1e-5, 100.0, 101.0, 0.25, 500.0,
            501.0, 1.0, 0.999, 1e4, 1e5,
        ]),
        1 => any::<f64>().prop_filter("finite", |x| x.is_finite()),
        1 => (-320.0..308.0f64, any::<bool>())
            .prop_map(|(e, neg)| if neg { -(10f64.powf(e)) } else { 10f64.powf(e) }),
    ]
}

fn opt<T: std::fmt::Debug + Clone>(
    s: impl Strategy<Value = T>,
) -> impl Strategy<Value = Option<T>> {
    prop::option::weighted(0.4, s)
}

fn elevations() -> impl Strategy<Value = Vec<f64>> {
    prop_oneof![
        4 => prop::collection::vec(-0.05..0.05f64, 60..200),
        1 => prop::collection::vec(prop_oneof![20 => -0.05..0.05f64, 1 => wild()], 0..200),
    ]
}

prop_compose! {
    /// Stations for `n` samples: uniform from any start at any spacing, or irregular.
    fn stations(n: usize)(
        start in prop_oneof![3 => -100.0..100.0f64, 1 => wild()],
        dx in prop_oneof![3 => log_uniform(0.01, 1.0), 1 => wild()],
        irregular in any::<bool>(),
        seed in any::<u64>(),
    ) -> Vec<f64> {
        let mut rng = SplitMix64::new(seed);
        let mut x = start;
        (0..n)
            .map(|i| {
                if irregular {
                    x += dx * (0.4 + 1.2 * rng.next_f64());
                    x
                } else {
                    start + i as f64 * dx
                }
            })
            .collect()
    }
}

fn profile_json() -> impl Strategy<Value = Value> {
    (
        elevations(),
        1usize..4,
        any::<bool>(),
        prop::option::weighted(0.85, prop_oneof![3 => log_uniform(0.01, 1.0), 1 => wild()]),
        any::<bool>(),
        prop::sample::select(vec!["m", "mm"]),
        opt(wild()),
    )
        .prop_flat_map(
            |(z, tracks, as_tracks, spacing, at_stations, units, start)| {
                let n = z.len();
                (
                    Just((z, tracks, as_tracks, spacing, units, start)),
                    if at_stations {
                        stations(n).prop_map(Some).boxed()
                    } else {
                        Just(None).boxed()
                    },
                )
            },
        )
        .prop_map(
            |((z, tracks, as_tracks, spacing, units, start), stations)| {
                let mut p = serde_json::Map::new();
                if as_tracks {
                    let t: Vec<Vec<f64>> = (0..tracks)
                        .map(|k| z.iter().map(|v| v * (1.0 + k as f64 * 0.1)).collect())
                        .collect();
                    p.insert("tracks".into(), json!(t));
                } else {
                    p.insert("elevations".into(), json!(z));
                }
                if let Some(dx) = spacing {
                    p.insert("spacing_m".into(), json!(dx));
                }
                p.insert("units".into(), json!(units));
                match stations {
                    Some(s) => {
                        p.insert("stations_m".into(), json!(s));
                    }
                    None => {
                        if let Some(s) = start {
                            p.insert("start_m".into(), json!(s));
                        }
                    }
                }
                Value::Object(p)
            },
        )
}

fn axle_json() -> impl Strategy<Value = Value> {
    let near = |v: f64| prop_oneof![19 => (0.5 * v)..(2.0 * v), 1 => wild()];
    (
        near(18_250.0),
        near(912.5),
        near(30.0),
        near(150_000.0),
        prop::option::weighted(0.2, wild()),
    )
        .prop_map(|(ks, cs, mu, kt, ct)| {
            let mut a = json!({
                "suspension_stiffness_n_m": ks,
                "suspension_damping_n_s_m": cs,
                "unsprung_mass_kg": mu,
                "tyre_stiffness_n_m": kt,
            });
            if let Some(ct) = ct {
                a["tyre_damping_n_s_m"] = json!(ct);
            }
            a
        })
}

fn vehicle_json() -> impl Strategy<Value = Value> {
    let near = |v: f64| prop_oneof![19 => (0.5 * v)..(2.0 * v), 1 => wild()];
    prop_oneof![
        1 => Just(json!({"preset": "barbosa-2011"})),
        1 => Just(json!({"preset": "no-such-car"})),
        4 => (near(750.0), near(360.0), near(1.0), near(1.4), axle_json(), axle_json()).prop_map(
            |(mb, j, a, b, front, rear)| json!({
                "body_mass_kg": mb,
                "pitch_inertia_kg_m2": j,
                "cg_to_front_axle_m": a,
                "cg_to_rear_axle_m": b,
                "front": front,
                "rear": rear,
            })
        ),
    ]
}

fn frequency_json() -> impl Strategy<Value = Value> {
    (
        opt(prop_oneof![2 => log_uniform(0.01, 5.0), 1 => wild()]),
        opt(prop_oneof![2 => log_uniform(5.0, 100.0), 1 => wild()]),
        opt(prop_oneof![
            4 => 2usize..64,
            1 => prop::sample::select(vec![0usize, 1, 10_000, 10_001, usize::MAX]),
        ]),
        opt(prop::sample::select(vec!["linear", "log"])),
    )
        .prop_map(|(lo, hi, points, scale)| {
            let mut f = serde_json::Map::new();
            if let Some(v) = lo {
                f.insert("min_hz".into(), json!(v));
            }
            if let Some(v) = hi {
                f.insert("max_hz".into(), json!(v));
            }
            if let Some(v) = points {
                f.insert("points".into(), json!(v));
            }
            if let Some(v) = scale {
                f.insert("scale".into(), json!(v));
            }
            Value::Object(f)
        })
}

fn speeds_json() -> impl Strategy<Value = Vec<f64>> {
    prop_oneof![
        4 => prop::collection::vec(1.0..200.0f64, 1..4),
        1 => prop::collection::vec(wild(), 0..20),
    ]
}

/// `{"segment_length_m": ...}` around `typical` metres, or wild.
fn segment_json(typical: f64) -> impl Strategy<Value = Value> {
    prop_oneof![3 => log_uniform(0.1 * typical, 10.0 * typical), 1 => wild()]
        .prop_map(|l| json!({ "segment_length_m": l }))
}

prop_compose! {
    fn analysis_json()(
        profile in profile_json(),
        vehicle in opt(vehicle_json()),
        speeds in opt(speeds_json()),
        iri in opt(segment_json(30.0)),
        psd in opt(segment_json(2.0)),
        frequency in opt(frequency_json()),
    ) -> Value {
        let mut body = json!({ "profile": profile });
        for (key, v) in [
            ("vehicle", vehicle),
            ("speeds_kmh", speeds.map(|s| json!(s))),
            ("iri", iri),
            ("psd", psd),
            ("frequency", frequency),
        ] {
            if let Some(v) = v {
                body[key] = v;
            }
        }
        body
    }
}

/// An analysis request as `POST /v1/analyses` takes it: refused with an `InvalidInput` (or by
/// serde) or as too many samples, or answered with finite numbers only; and no profile it
/// analyses, resampled or not, has more than `MAX_SAMPLES` samples per track.
fn analyse_json(body: &[u8]) -> Result<(), TestCaseError> {
    // The request path of the handler and the CLI: refused (400, 413, 422) or the inputs.
    let Ok(inputs) = AnalysisInputs::from_json(body, &QueryOptions::default(), MAX_SAMPLES) else {
        return Ok(());
    };
    prop_assert!(
        inputs.profile.samples() <= MAX_SAMPLES,
        "{} samples per track from AnalysisInputs::from_json(.., {MAX_SAMPLES})",
        inputs.profile.samples()
    );
    if let Ok(report) = inputs.analyze() {
        if let Err(e) = common::check_report(&report) {
            return Err(TestCaseError::fail(format!("non-finite report: {e}")));
        }
    }
    Ok(())
}

proptest! {
    #![proptest_config(Config { cases: 320, ..Config::default() })]

    #[test]
    fn json_analysis_requests_are_refused_or_finite(body in analysis_json()) {
        analyse_json(&serde_json::to_vec(&body).unwrap())?;
    }

    #[test]
    fn json_vehicle_requests_are_refused_or_finite(
        vehicle in opt(vehicle_json()),
        speeds in speeds_json(),
        frequency in opt(frequency_json()),
        road in opt(prop_oneof![
            Just(json!({"iso_class": "C"})),
            Just(json!({"iso_class": "h"})),
            Just(json!({"iso_class": "Z"})),
            (wild(), opt(wild())).prop_map(|(g, w)| match w {
                Some(w) => json!({"gd_n0_m3": g, "waviness": w}),
                None => json!({"gd_n0_m3": g}),
            }),
            (log_uniform(1e-8, 1e-2), 0.5..4.0f64)
                .prop_map(|(g, w)| json!({"gd_n0_m3": g, "waviness": w})),
        ]),
    ) {
        let mut body = json!({ "speeds_kmh": speeds });
        if let Some(v) = vehicle {
            body["vehicle"] = v;
        }
        if let Some(f) = frequency {
            body["frequency"] = f;
        }
        if let Some(r) = road {
            body["road"] = r;
        }
        let bytes = serde_json::to_vec(&body).unwrap();

        // POST /v1/vehicle/modes
        if let Ok(request) = ridespec::request::parse_json::<ModesRequest>(
            &serde_json::to_vec(&json!({ "vehicle": body.get("vehicle") })).unwrap(),
        ) {
            if let Ok(vehicle) = VehicleSpec::resolve(request.vehicle.as_ref()) {
                if let Ok(modes) = modes::modes(&vehicle.system()) {
                    if let Err(e) = common::check_modes(&modes) {
                        return Err(TestCaseError::fail(format!("{vehicle:?}: {e}")));
                    }
                }
            }
        }

        // POST /v1/vehicle/response, through the router (the handler's own resolve and limits).
        let (status, json) = post_json("/v1/vehicle/response", bytes);
        prop_assert!(!status.is_server_error(), "{}: {} for {}", status, json, body);
        if status.is_success() {
            if let Err(e) = common::check_json_nulls(&json["responses"], "", common::RESPONSES_NULLABLE)
                .and_then(|()| common::check_responses_json(&json["responses"]))
            {
                return Err(TestCaseError::fail(format!("{body}: {e}")));
            }
        } else {
            prop_assert_eq!(json["status"].as_u64(), Some(u64::from(status.as_u16())));
        }
    }
}

/// The service in process, made once, and a runtime to drive it.
fn service() -> &'static (tokio::runtime::Runtime, axum::Router) {
    static SERVICE: OnceLock<(tokio::runtime::Runtime, axum::Router)> = OnceLock::new();
    SERVICE.get_or_init(|| {
        let runtime = tokio::runtime::Builder::new_current_thread()
            .enable_time()
            .build()
            .unwrap();
        let router = ridespec::http::app(&ridespec::http::Settings {
            body_limit_bytes: 1 << 20,
            max_samples: MAX_SAMPLES,
            ..Default::default()
        });
        (runtime, router)
    })
}

/// POST a JSON body; the status and the JSON answer.
fn post_json(path: &str, body: Vec<u8>) -> (StatusCode, Value) {
    let (status, json) = post(path, "application/json", body);
    assert!(
        json.is_object(),
        "{status}: the answer is not a JSON object"
    );
    (status, json)
}

// ---------------------------------------------------------------- the checker itself

#[test]
fn the_checker_sees_a_nan_however_it_is_serialised() {
    let z: Vec<f64> = (0..400).map(|i| 1e-3 * (0.1 * i as f64).sin()).collect();
    let profile = Profile::uniform(vec![z], 0.25, 0.0, Units::M).unwrap();
    let mut report = run_analysis(&profile, &AnalysisSettings::default()).unwrap();
    common::check_report(&report).unwrap();
    report.psd.gd_m3[3] = f64::NAN;
    assert!(common::check_report(&report)
        .unwrap_err()
        .contains("psd.gd_m3[3]"));
    report.psd.gd_m3[3] = 0.0;
    // An Option<f64> that is Some(inf) is serialised as null like a None: the struct walk sees it,
    // and so does the JSON check (a covered band with no RMS).
    let rms = report.responses[0].vertical_acceleration_rms_m_s2;
    report.responses[0].vertical_acceleration_rms_m_s2 = Some(f64::INFINITY);
    assert!(common::check_report(&report).is_err());
    let json = serde_json::to_value(&report).unwrap();
    assert!(common::check_responses_json(&json["responses"]).is_err());
    report.responses[0].vertical_acceleration_rms_m_s2 = rms;
    common::check_report(&report).unwrap();
    // A NaN in a PSD inside the covered band, where a null would otherwise be allowed.
    let psd = report.responses[1]
        .vertical_acceleration_psd
        .as_mut()
        .unwrap();
    let inside = psd.iter().position(Option::is_some).unwrap();
    psd[inside] = Some(f64::NAN);
    let json = serde_json::to_value(&report).unwrap();
    assert!(common::check_json_nulls(&json, "", common::REPORT_NULLABLE).is_ok());
    assert!(common::check_responses_json(&json["responses"]).is_err());
    // A null in the JSON where no field is optional.
    let json = json!({"psd": {"gd_m3": [1.0, null]}});
    assert!(common::check_json_nulls(&json, "", common::REPORT_NULLABLE).is_err());
}

// ---------------------------------------------------------------- regression tests

/// Run `body` in a child process (this test binary, filtered to the test `name`), so that an
/// abort — a failed allocation — fails the test rather than killing the whole run.
fn in_child_process(name: &str, body: impl FnOnce()) {
    in_child_process_with_memory(name, None, body)
}

/// [`in_child_process`], the child's address space limited to `limit_kib` (`ulimit -v`) when
/// given, so that an allocation beyond it fails at once instead of taking the machine's memory.
fn in_child_process_with_memory(name: &str, limit_kib: Option<u64>, body: impl FnOnce()) {
    const CHILD: &str = "RIDESPEC_PROPERTIES_CHILD";
    if std::env::var_os(CHILD).is_some() {
        body();
        return;
    }
    let exe = std::env::current_exe().unwrap();
    let mut command = match limit_kib {
        None => std::process::Command::new(&exe),
        Some(kib) => {
            let mut sh = std::process::Command::new("sh");
            sh.arg("-c")
                .arg(format!("ulimit -v {kib} && exec \"$0\" \"$@\""))
                .arg(&exe);
            sh
        }
    };
    let out = command
        .args([name, "--exact", "--include-ignored", "--test-threads=1"])
        .env(CHILD, "1")
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{name} in a child process: {}\n{}{}",
        out.status,
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
}

/// Known bug 1, found by the `text_reader` fuzz target in seconds; fixed.
///
/// `Profile::from_stations` resampled irregular stations (or uniform ones at a `spacing_m` that
/// differs from theirs) to `span / dx + 1` samples with no limit, and allocated them before
/// anything could refuse the profile. Four rows `0,0 / 1,0 / 2,0 / 3,0` sent as text/csv with
/// `?spacing_m=1e-12` asked for 3e12 samples: the allocation failed and the process aborted (every
/// request in flight with it). Through JSON the range checks on `spacing_m` do not help: stations
/// `[0, 1e-4, 2e-4, 1e9]` (all within bounds) have a median spacing of 1e-4 m and resample to 1e13
/// samples. The debug build met `as usize + 1` overflowing first when the median was 1e-300.
///
/// The fix (src/spectral/profile.rs, `Profile::from_stations`): the count is computed as a float
/// and refused before any allocation — over the caller's `max_samples` per track as
/// `ProfileError::TooManySamples` (a 413 through the service), and over `MAX_RESAMPLED_SAMPLES` in
/// all tracks together, whatever the caller's limit, as an `InvalidInput` on `profile.spacing_m`.
#[test]
fn irregular_stations_cannot_ask_for_unbounded_samples() {
    in_child_process(
        "irregular_stations_cannot_ask_for_unbounded_samples",
        || {
            let table = || Table {
                columns: vec![vec![0.0, 1.0, 2.0, 3.0], vec![0.0; 4]],
                ..Table::default()
            };
            let opts = TableOptions {
                spacing_m: Some(1e-12),
                ..TableOptions::default()
            };
            let e = table_to_profile(table(), &opts, MAX_SAMPLES).unwrap_err();
            assert!(
                matches!(e, ProfileError::TooManySamples(ref t) if t.field == "spacing_m"),
                "{e}"
            );
            let e = table_to_profile(table(), &opts, usize::MAX).unwrap_err();
            assert!(matches!(e, ProfileError::Invalid(_)), "{e}");

            let body = br#"{"profile": {"elevations": [0, 0.001, 0.002, 0.003],
                                    "stations_m": [0, 1e-4, 2e-4, 1e9]}}"#;
            let request: AnalysisRequest = serde_json::from_slice(body).unwrap();
            let profile = request.split().0;
            let e = profile.clone().into_profile(MAX_SAMPLES).unwrap_err();
            assert!(
                matches!(e, ProfileError::TooManySamples(ref t) if t.field == "profile.spacing_m"),
                "{e}"
            );
            let e = profile.into_profile(usize::MAX).unwrap_err();
            assert!(matches!(e, ProfileError::Invalid(_)), "{e}");
        },
    );
}

/// Known bug 1 again, where the debug build panicked rather than aborting: a median station
/// spacing of 1e-300 m made `(span / dx + 1e-9).floor() as usize` saturate and the `+ 1` after it
/// overflow (`attempt to add with overflow`, src/spectral/profile.rs, `Profile::from_stations`). A
/// release build wrapped to 0 samples and answered "spacing_m is longer than the profile (1 m)",
/// which is not what is wrong. Fixed with `irregular_stations_cannot_ask_for_unbounded_samples`:
/// refused whatever the caller's limit.
#[test]
fn a_tiny_median_spacing_is_refused_not_overflowed() {
    let body =
        br#"{"profile": {"elevations": [0, 0, 0, 0], "stations_m": [0, 1e-300, 2e-300, 1]}}"#;
    let request: AnalysisRequest = serde_json::from_slice(body).unwrap();
    for limit in [MAX_SAMPLES, usize::MAX] {
        let e = request.profile.clone().into_profile(limit).unwrap_err();
        assert_eq!(e.field(), "profile.spacing_m", "{e}");
    }
}

/// Known bug 2 (fixed in f62ce5c): `MAX_LINE_BYTES` was enforced only on the carry between two
/// chunks (`TextReader::check_carry`), never on a whole line: a line longer than it was taken when
/// it sat inside one chunk, or when its newline arrived before the carry had grown past the limit,
/// and refused otherwise, so what an upload read as depended on how the network split it.
/// `TextReader::line` now refuses a line by its length alone, however it arrived.
#[test]
fn a_long_line_is_refused_whatever_the_chunking() {
    let mut text = b"0 1\n1 2\n".to_vec();
    text.extend(std::iter::repeat_n(
        b' ',
        ridespec::formats::MAX_LINE_BYTES + 10,
    ));
    text.extend(b"2 3\n3 4\n");
    let whole = read_text(&text, 100);
    let in_4k = read_chunked(&text, &[4096], false, 100);
    let bytewise = read_chunked(&text, &[1], false, 100);
    assert_eq!(whole, in_4k);
    assert_eq!(whole, bytewise, "one piece and byte by byte differ");
    assert!(
        whole.is_err(),
        "a line of more than MAX_LINE_BYTES is refused"
    );
}

/// POST `body` as `content_type`; the status and the JSON answer.
fn post(path: &str, content_type: &str, body: Vec<u8>) -> (StatusCode, Value) {
    let (runtime, router) = service();
    let req = Request::post(path)
        .header(header::CONTENT_TYPE, content_type)
        .body(Body::from(body))
        .unwrap();
    runtime.block_on(async {
        let res = router.clone().oneshot(req).await.unwrap();
        let status = res.status();
        let bytes = res.into_body().collect().await.unwrap().to_bytes();
        (
            status,
            serde_json::from_slice(&bytes).unwrap_or(Value::Null),
        )
    })
}

/// Known bug 1 as the `multipart` fuzz target met it (a 10 s timeout; the artifact had one
/// station mutated from 514.7 to 514595.88); fixed. A few hundred rows at 0.25 m whose last station
/// is far away resample to hundreds of thousands of samples, and the service analysed them although
/// its `max_samples` is 20 000 — the limit was checked on the rows read, never on the profile
/// analysed. Expected: 413 (too many samples) before any resampling, for every body form.
///
/// The fix: f62ce5c checked `max_samples` in `create` once the profile was built (after the
/// allocation); `Profile::from_stations` now takes the limit and refuses such a resampling before
/// it allocates (see `resampling_allocates_no_more_than_max_samples_allows`).
#[test]
fn a_resampled_profile_is_held_to_max_samples() {
    let mut rows: String = (0..200)
        .map(|i| format!("{} {}\n", 0.25 * i as f64, 1e-3 * (i as f64).sin()))
        .collect();
    rows.push_str("100000 0\n");
    let (status, answer) = post("/v1/analyses", "text/csv", rows.clone().into_bytes());
    let samples = &answer["profile"]["samples"];
    assert_eq!(
        status,
        StatusCode::PAYLOAD_TOO_LARGE,
        "text/csv: {samples} samples analysed"
    );

    let body = format!(
        "--FUZZ\r\nContent-Disposition: form-data; name=\"profile\"; filename=\"p.txt\"\r\n\
         Content-Type: text/plain\r\n\r\n{rows}\r\n--FUZZ--\r\n"
    );
    let (status, problem) = post(
        "/v1/analyses",
        "multipart/form-data; boundary=FUZZ",
        body.into_bytes(),
    );
    assert_eq!(
        status,
        StatusCode::PAYLOAD_TOO_LARGE,
        "multipart: {problem}"
    );
}

/// Known bug 1, what its first fix (f62ce5c) left; fixed. `Profile::from_stations` refused more
/// than `MAX_RESAMPLED_SAMPLES` (20 M) samples *per track* before allocating, and the handler
/// refused more than `max_samples` after. Between the two, a 140-byte upload of four rows and
/// sixteen columns (a station and fifteen tracks) whose last station is 19 999 m away, at a median
/// spacing of 1 mm, was resampled to 15 tracks x 20 M samples: 2.4 GB allocated and seconds of
/// work, whatever `max_samples` said, before the 413. (The `text_reader` target with its gates off
/// met it as an out-of-memory: 2 164 MB.) Here the service's `max_samples` is 20 000 and the child
/// process has 1 GB of address space: the answer must be a 413 without the allocation.
///
/// The fix (src/spectral/profile.rs, `Profile::from_stations`): it takes the caller's limit (a
/// `max_samples` parameter, passed by `formats::table_to_profile` and
/// `request::ProfileInput::into_profile` from `Limits::max_samples` in src/http/analyses.rs and
/// from `--max-samples` in src/cli.rs) and refuses `steps + 1 > max_samples` before it allocates,
/// as `ProfileError::TooManySamples`, which the service answers with its 413 (`too-many-samples`,
/// the field the spacing); and `MAX_RESAMPLED_SAMPLES` now bounds all tracks together.
#[test]
fn resampling_allocates_no_more_than_max_samples_allows() {
    in_child_process_with_memory(
        "resampling_allocates_no_more_than_max_samples_allows",
        Some(1 << 20),
        || {
            let stations = ["0", "0.001", "0.002", "19999"];
            let rows: String = stations
                .iter()
                .map(|x| format!("{x}{}\n", " 0".repeat(15)))
                .collect();
            let (status, answer) = post("/v1/analyses", "text/csv", rows.into_bytes());
            assert_eq!(
                status,
                StatusCode::PAYLOAD_TOO_LARGE,
                "{}",
                answer["detail"]
            );
            let resampled_too_many = |problem: &Value, field: &str| {
                assert_eq!(problem["type"], "urn:ridespec:problem:too-many-samples");
                assert_eq!(problem["field"], field);
                let detail = problem["detail"].as_str().unwrap();
                assert!(
                    detail.starts_with(&format!("{field}: resampling 19999 m at 0.001 m (the stations' median spacing) makes 1999"))
                        && detail.ends_with(" samples per track, at most 20000 (RIDESPEC_MAX_SAMPLES)"),
                    "{detail}"
                );
            };
            resampled_too_many(&answer, "spacing_m");

            let body = json!({"profile": {
                "tracks": vec![vec![0.0; 4]; 15],
                "stations_m": [0.0, 0.001, 0.002, 19999.0],
            }});
            let (status, answer) = post_json("/v1/analyses", serde_json::to_vec(&body).unwrap());
            assert_eq!(status, StatusCode::PAYLOAD_TOO_LARGE, "{answer}");
            resampled_too_many(&answer, "profile.spacing_m");
        },
    );
}

/// The ERD and OpenCRG fixtures cut anywhere, with a byte changed anywhere, through the upload
/// reader: a profile or an error, never a panic; and the same in chunks as in one piece.
#[test]
fn uploads_cut_or_changed_anywhere_never_panic() {
    use ridespec::formats::upload::{read_upload, UploadOptions, UploadReader};
    let root = env!("CARGO_MANIFEST_DIR");
    let files: Vec<Vec<u8>> = [
        "sorel_profile_1_two_tracks_in_ft.erd",
        "handmade_straight.crg",
        "belgian_block.crg",
    ]
    .iter()
    .map(|f| std::fs::read(format!("{root}/tests/fixtures/{f}")).unwrap())
    .collect();
    let options = [
        UploadOptions::default(),
        UploadOptions {
            crg_v_m: Some(vec![-0.75, 0.75]),
            ..UploadOptions::default()
        },
    ];
    proptest!(Config::with_cases(200), |(which in 0usize..3, cut in 0.0f64..=1.0, at in 0.0f64..1.0,
                                         byte in any::<u8>(), chunk in 1usize..5000, o in 0usize..2)| {
        let mut bytes = files[which].clone();
        bytes.truncate((cut * bytes.len() as f64) as usize);
        if !bytes.is_empty() {
            let i = ((at * bytes.len() as f64) as usize).min(bytes.len() - 1);
            bytes[i] = byte;
        }
        let whole = read_upload(&bytes, &options[o], 20_000);
        let mut r = UploadReader::with_options(20_000, options[o].clone()).unwrap();
        let chunked = bytes
            .chunks(chunk)
            .try_for_each(|c| r.feed(c))
            .map_err(Into::into)
            .and_then(|()| r.finish());
        prop_assert_eq!(whole, chunked);
    });
}

/// Found by the upload_reader fuzz target (2026-12-15): the report of a one-column upload names no
/// station column (`profile.columns.station` is `null`), which the finiteness check took for a NaN.
/// A `null` there is the declared absence, and is allowed; a report of such an upload passes.
#[test]
fn a_one_column_upload_reports_a_null_station_column_and_passes_the_finiteness_check() {
    use ridespec::request::{AnalysisInputs, QueryOptions};
    let text: String = (0..400)
        .map(|i| format!("{:.6}\n", -100.0 - 0.37 * f64::from(i)))
        .collect();
    let query = QueryOptions {
        table: TableOptions {
            spacing_m: Some(1.0),
            ..TableOptions::default()
        },
        ..QueryOptions::default()
    };
    let mut reader =
        ridespec::formats::upload::UploadReader::with_options(20_000, query.upload_options())
            .unwrap();
    reader.feed(text.as_bytes()).unwrap();
    let report = AnalysisInputs::from_upload(reader, None, &query, 20_000)
        .unwrap()
        .analyze()
        .unwrap();
    let json = serde_json::to_value(&report).unwrap();
    assert_eq!(json["profile"]["columns"]["station"], Value::Null);
    common::check_report(&report).unwrap();
}
