//! The time domain of an analysis (SPEC §1.15, `responses[].time_domain`) against independent
//! references:
//! * scipy (tests/fixtures/drive.json, scripts/gen_drive_fixtures.py): the vehicle driven by
//!   `scipy.signal.lsim`, weighted by `scipy.signal.bilinear` sections run by `lfilter`, the
//!   figures, peaks and contact-loss intervals computed by numpy from their definitions — the
//!   WTP-46 bump in a smooth road (MTVV/a_w and the crest factor far above the same road's
//!   without it), the same at 20 km/h (substeps), a class F road at 110 km/h where the wheels
//!   leave the road, and a full car on two tracks;
//! * the spectral a_w of §1.7 on a 10 km stationary road, within 2 %.

use ridespec::close::assert_close;
use ridespec::spectral::halfcar::{self, HalfCar};
use ridespec::spectral::response::Speeds;
use ridespec::spectral::synthetic::iso_profile;
use ridespec::spectral::time::drive::{MAX_CONTACT_INTERVALS, PEAKS};
use ridespec::spectral::time::{TimeDomain, TimeDomainOptions};
use ridespec::spectral::vehicle::preset;
use ridespec::spectral::{analyze, comfort::Comfort, AnalysisOptions, Model, Profile, Units};
use serde_json::Value;

fn fixture() -> Value {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/fixtures/drive.json");
    serde_json::from_slice(&std::fs::read(path).expect("tests/fixtures/drive.json")).unwrap()
}

fn floats(v: &Value) -> Vec<f64> {
    v.as_array()
        .expect("an array")
        .iter()
        .map(|x| x.as_f64().expect("a number"))
        .collect()
}

fn f(v: &Value, key: &str) -> f64 {
    v[key]
        .as_f64()
        .unwrap_or_else(|| panic!("{key} is a number in {v}"))
}

/// barbosa-2011 with tyre damping `ct`.
fn half_car(ct: f64) -> Model {
    let mut v = halfcar::barbosa_2011();
    v.front.tyre_damping_n_s_m = ct;
    v.rear.tyre_damping_n_s_m = ct;
    Model::HalfCar(HalfCar::new(v, "vehicle").expect("a valid vehicle"))
}

/// The time domain of `model` on `tracks` at `speed_kmh`, the seat at (x, y).
fn run(
    model: &Model,
    tracks: Vec<Vec<f64>>,
    dx: f64,
    speed_kmh: f64,
    seat: (f64, f64),
) -> TimeDomain {
    let profile = Profile::uniform(tracks, dx, 0.0, Units::M).expect("a profile");
    let options = AnalysisOptions {
        speeds: Some(Speeds::new(vec![speed_kmh]).expect("a speed")),
        comfort: Comfort::at(seat.0, seat.1).expect("a seat"),
        time_domain: Some(TimeDomainOptions::default()),
        ..AnalysisOptions::default()
    };
    let mut report = analyze(&profile, model, &options).expect("an analysis");
    report
        .responses
        .remove(0)
        .time_domain
        .expect("the time domain")
}

/// The ISO 2631-1 figures and peaks of one weighted output against the reference's, `unit` the
/// suffix of the field names (`m_s2` or `rad_s2`).
fn assert_figures(what: &str, got: &Value, want: &Value, unit: &str) {
    // lsim (scipy's matrix exponential of the input-shifted system) and the augmented matrix
    // exponential agree to 1e-9 of the RMS on these runs; the filters are the same sections in
    // another implementation: 1e-6 leaves room for the rounding of 10^5-sample sums.
    let rel = 1e-6;
    let pairs = [
        (format!("weighted_rms_{unit}"), "weighted_rms"),
        (format!("mtvv_{unit}"), "mtvv"),
        (format!("mtvv_exponential_{unit}"), "mtvv_exponential"),
        (format!("vdv_{}", unit.replace("s2", "s1_75")), "vdv"),
        ("crest_factor".to_string(), "crest_factor"),
        ("mtvv_ratio".to_string(), "mtvv_ratio"),
        ("vdv_ratio".to_string(), "vdv_ratio"),
    ];
    for (ours, theirs) in pairs {
        assert_close(
            format_args!("{what}.{ours}"),
            f(got, &ours),
            f(want, theirs),
            rel,
            0.0,
        );
    }
    assert_eq!(
        got["basic_method_sufficient"], want["basic_method_sufficient"],
        "{what}.basic_method_sufficient"
    );
    let (gp, wp) = (
        got["peaks"].as_array().unwrap(),
        want["peaks"].as_array().unwrap(),
    );
    assert_eq!(
        gp.len(),
        wp.len().min(PEAKS),
        "{what}: peaks {gp:?} vs {wp:?}"
    );
    for (i, (g, w)) in gp.iter().zip(wp).enumerate() {
        assert_close(
            format_args!("{what}.peaks[{i}].station_m"),
            f(g, "station_m"),
            f(w, "station_m"),
            0.0,
            1e-9,
        );
        assert_close(
            format_args!("{what}.peaks[{i}].time_s"),
            f(g, "time_s"),
            f(w, "time_s"),
            0.0,
            1e-9,
        );
        let scale = f(want, "weighted_rms");
        assert_close(
            format_args!("{what}.peaks[{i}].weighted"),
            f(g, &format!("weighted_{unit}")),
            f(w, "weighted"),
            0.0,
            rel * scale,
        );
    }
}

fn assert_run(what: &str, got: &TimeDomain, want: &Value) {
    let g = serde_json::to_value(got).unwrap();
    assert_eq!(g["substeps"], want["substeps"], "{what}.substeps");
    assert_close(
        format_args!("{what}.sample_rate_hz"),
        got.sample_rate_hz,
        f(want, "sample_rate_hz"),
        1e-12,
        0.0,
    );
    assert_close(
        format_args!("{what}.duration_s"),
        got.duration_s,
        f(want, "duration_s"),
        1e-12,
        0.0,
    );
    assert_figures(&format!("{what}.seat"), &g["seat"], &want["seat"], "m_s2");
    assert_figures(
        &format!("{what}.pitch"),
        &g["pitch"],
        &want["pitch"],
        "rad_s2",
    );
    match want.get("roll") {
        Some(r) => assert_figures(&format!("{what}.roll"), &g["roll"], r, "rad_s2"),
        None => assert!(g.get("roll").is_none(), "{what}: no roll"),
    }
    let wheels = want["wheels"].as_object().unwrap();
    assert_eq!(got.wheels.len(), wheels.len(), "{what}: wheels");
    for (name, w) in wheels {
        let gw = &got.wheels[name];
        let at = format!("{what}.wheels.{name}");
        assert_close(
            format_args!("{at}.static_load_n"),
            gw.static_load_n,
            f(w, "static_load_n"),
            1e-12,
            0.0,
        );
        // Forces to 1e-6 of the static load (the same bound as the accelerations' RMS).
        let tol = 1e-6 * gw.static_load_n;
        assert_close(
            format_args!("{at}.min_force_n"),
            gw.min_force_n,
            f(w, "min_force_n"),
            0.0,
            tol,
        );
        assert_close(
            format_args!("{at}.max_force_n"),
            gw.max_force_n,
            f(w, "max_force_n"),
            0.0,
            tol,
        );
        let lost = w["contact_lost"].as_array().unwrap();
        assert_eq!(gw.contact_lost_count, lost.len(), "{at}.contact_lost_count");
        assert_eq!(
            gw.contact_lost.len(),
            lost.len().min(MAX_CONTACT_INTERVALS),
            "{at}.contact_lost"
        );
        for (i, (g, w)) in gw.contact_lost.iter().zip(lost).enumerate() {
            assert_close(
                format_args!("{at}.contact_lost[{i}].start_m"),
                g.start_m,
                f(w, "start_m"),
                0.0,
                1e-9,
            );
            assert_close(
                format_args!("{at}.contact_lost[{i}].end_m"),
                g.end_m,
                f(w, "end_m"),
                0.0,
                1e-9,
            );
        }
    }
}

fn bump_roads(fx: &Value) -> (Vec<f64>, Vec<f64>, f64) {
    let smooth = floats(&fx["smooth"]["road_m"]);
    let at = fx["smooth"]["bump_at"].as_u64().unwrap() as usize;
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/fixtures/bump_profile_dx0.25_mm.csv"
    ))
    .unwrap();
    let bump: Vec<f64> = text
        .lines()
        .skip(1)
        .filter(|l| !l.trim().is_empty())
        .map(|l| l.split(',').nth(1).unwrap().trim().parse::<f64>().unwrap() * 1e-3)
        .collect();
    let mut bumped = smooth.clone();
    for (z, b) in bumped[at..].iter_mut().zip(&bump) {
        *z += b;
    }
    (smooth, bumped, f(&fx["smooth"], "dx_m"))
}

#[test]
fn the_wtp46_bump_in_a_smooth_road_raises_mtvv_and_the_crest_factor_as_the_reference_does() {
    let fx = fixture();
    let (smooth, bumped, dx) = bump_roads(&fx);
    let model = half_car(250.0);
    let plain = run(&model, vec![smooth], dx, 72.0, (0.0, 0.0));
    let with_bump = run(&model, vec![bumped.clone()], dx, 72.0, (0.0, 0.0));
    assert_run("smooth road", &plain, &fx["bump"]["smooth"]);
    assert_run("the bump", &with_bump, &fx["bump"]["bumped"]);
    // What the issue asks of the bump, on the reference's figures as on ours.
    let (p, b) = (&plain.seat, &with_bump.seat);
    let (pm, bm) = (p.mtvv_ratio.unwrap(), b.mtvv_ratio.unwrap());
    assert!(
        bm > 3.0 && bm > 2.0 * pm,
        "MTVV/a_w {bm} with the bump, {pm} without"
    );
    assert!(b.crest_factor.unwrap() > 9.0 && b.crest_factor > p.crest_factor);
    assert!(!b.basic_method_sufficient);
    // The largest peak is where the bump is (2000 m to 2030 m) or just past it (the rear axle).
    let station = b.peaks[0].station_m;
    assert!((2000.0..2035.0).contains(&station), "peak at {station} m");
    // At 20 km/h the profile gives 22 samples a second: three substeps each.
    let slow = run(&model, vec![bumped], dx, 20.0, (0.0, 0.0));
    assert_eq!(slow.substeps, 3);
    assert_run("the bump at 20 km/h", &slow, &fx["bump"]["bumped_slow"]);
}

#[test]
fn on_a_class_f_road_at_110_kmh_the_wheels_leave_the_road_where_the_reference_says() {
    let fx = fixture();
    let c = &fx["class_f"];
    let model = preset("barbosa-2011").expect("the preset");
    let got = run(
        &model,
        vec![floats(&c["road_m"])],
        f(c, "dx_m"),
        110.0,
        (0.0, 0.0),
    );
    assert_run("class F", &got, &c["run"]);
    assert!(got.wheels["front"].contact_lost_count > 0);
    assert!(got.wheels["front"].min_force_n < 0.0);
}

#[test]
fn a_full_car_on_two_tracks_rolls_and_pitches_as_the_reference_does() {
    let fx = fixture();
    let c = &fx["full_car"];
    let model = preset("eom-full-car").expect("the preset");
    let tracks = vec![floats(&c["left_m"]), floats(&c["right_m"])];
    let seat = floats(&c["seat"]);
    let got = run(&model, tracks, f(c, "dx_m"), 60.0, (seat[0], seat[1]));
    assert_run("full car", &got, &c["run"]);
    assert!(got.roll.is_some());
}

#[test]
fn on_a_long_stationary_road_the_time_domain_a_w_is_the_spectral_one() {
    // 12 km of class C at 0.05 m, 80 km/h: 444 samples a second, the Nyquist frequency (222 Hz)
    // and the resolved band well beyond the grid's 50 Hz, where Wk and the response are small.
    let dx = 0.05;
    let z = iso_profile(240_000, dx, 256e-6, 2.0, 31);
    for model in [half_car(0.0), preset("eom-full-car").unwrap()] {
        let profile = Profile::uniform(vec![z.clone()], dx, 0.0, Units::M).unwrap();
        let options = AnalysisOptions {
            speeds: Some(Speeds::new(vec![50.0, 80.0]).unwrap()),
            comfort: Comfort::at(0.4, 0.0).unwrap(),
            time_domain: Some(TimeDomainOptions::default()),
            ..AnalysisOptions::default()
        };
        let report = analyze(&profile, &model, &options).unwrap();
        for r in &report.responses {
            let spectral = r.comfort.as_ref().unwrap();
            let time = r.time_domain.as_ref().unwrap();
            assert_close(
                format_args!("{} km/h a_wz", r.speed_kmh),
                time.seat.weighted_rms_m_s2,
                spectral.weighted_vertical_rms_m_s2,
                0.02,
                0.0,
            );
            assert_close(
                format_args!("{} km/h a_wtheta", r.speed_kmh),
                time.pitch.weighted_rms_rad_s2,
                spectral.weighted_pitch_rms_rad_s2,
                0.02,
                0.0,
            );
        }
    }
}

/// A report on one thread is the report on two (the PSD beside the IRIs, the drive's simulation
/// beside its filters), bit for bit: the server takes the second thread only while a worker is
/// free, so an answer must not depend on it.
#[test]
fn one_thread_or_two_give_the_same_report() {
    let dx = 0.05;
    let left = iso_profile(40_000, dx, 256e-6, 2.0, 41);
    let right = iso_profile(40_000, dx, 256e-6, 2.0, 42);
    let profile = Profile::uniform(vec![left, right], dx, 0.0, Units::M).unwrap();
    for model in [half_car(250.0), preset("eom-full-car").unwrap()] {
        let options = AnalysisOptions {
            speeds: Some(Speeds::new(vec![40.0, 90.0]).unwrap()),
            time_domain: Some(TimeDomainOptions::default()),
            two_threads: true,
            ..AnalysisOptions::default()
        };
        let two = analyze(&profile, &model, &options).unwrap();
        let one = analyze(
            &profile,
            &model,
            &AnalysisOptions {
                two_threads: false,
                ..options
            },
        )
        .unwrap();
        assert_eq!(one, two);
        assert!(two.responses.iter().all(|r| r.time_domain.is_some()));
    }
}
