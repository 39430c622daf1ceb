//! Vehicles on axles and the two-dimensional road (SPEC §1.13, §1.14) against independent
//! references: a numpy model built from the energies with the full double sum over wheels
//! (tests/fixtures/axles.json, scripts/gen_axle_fixtures.py), scipy.signal.csd and
//! scipy.special.kv, the SPEC's natural frequencies, and the half-car's own answers where the
//! symmetric decomposition says they must agree.

use ridespec::close::assert_close;
use ridespec::spectral::coherence;
use ridespec::spectral::comfort::Comfort;
use ridespec::spectral::psd;
use ridespec::spectral::response::{self, FrequencyGrid, Road, Scale, SpeedResponse, Speeds};
use ridespec::spectral::vehicle::{
    self, modes, Axle, AxleSpec, AxleVehicle, HalfCar, Model, OnAxles, Vehicle,
};
use ridespec::spectral::{analyze, AnalysisOptions, Profile, Units};
use serde_json::Value;

fn fixture() -> Value {
    let text = std::fs::read_to_string(format!(
        "{}/tests/fixtures/axles.json",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap();
    serde_json::from_str(&text).unwrap()
}

fn floats(v: &Value) -> Vec<f64> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}

fn truck(v: &Value) -> AxleVehicle {
    let f = |a: &Value, k: &str| a[k].as_f64().unwrap();
    AxleVehicle {
        axles: v["axles"]
            .as_array()
            .unwrap()
            .iter()
            .map(|a| AxleSpec {
                x_m: f(a, "x_m"),
                track_width_m: f(a, "track_width_m"),
                suspension_stiffness_n_m: f(a, "suspension_stiffness_n_m"),
                suspension_damping_n_s_m: f(a, "suspension_damping_n_s_m"),
                unsprung_mass_kg: f(a, "unsprung_mass_kg"),
                tyre_stiffness_n_m: f(a, "tyre_stiffness_n_m"),
                tyre_damping_n_s_m: f(a, "tyre_damping_n_s_m"),
                anti_roll_stiffness_n_m_per_rad: f(a, "anti_roll_stiffness_n_m_per_rad"),
            })
            .collect(),
        body_mass_kg: f(v, "body_mass_kg"),
        pitch_inertia_kg_m2: f(v, "pitch_inertia_kg_m2"),
        roll_inertia_kg_m2: f(v, "roll_inertia_kg_m2"),
    }
}

/// The half-car's default vehicle on two axles: each wheel half of the half-car's axle.
fn symmetric_full_car() -> (AxleVehicle, HalfCar) {
    let h = Vehicle::default();
    let wheel = |x_m: f64, a: &Axle| AxleSpec {
        x_m,
        track_width_m: 1.5,
        suspension_stiffness_n_m: a.suspension_stiffness_n_m,
        suspension_damping_n_s_m: a.suspension_damping_n_s_m,
        unsprung_mass_kg: a.unsprung_mass_kg,
        tyre_stiffness_n_m: a.tyre_stiffness_n_m,
        tyre_damping_n_s_m: 40.0,
        anti_roll_stiffness_n_m_per_rad: 2000.0,
    };
    let full = AxleVehicle {
        axles: vec![
            wheel(h.cg_to_front_axle_m, &h.front),
            wheel(-h.cg_to_rear_axle_m, &h.rear),
        ],
        body_mass_kg: h.body_mass_kg,
        pitch_inertia_kg_m2: h.pitch_inertia_kg_m2,
        roll_inertia_kg_m2: 250.0,
    };
    let double = |a: &Axle| Axle {
        suspension_stiffness_n_m: 2.0 * a.suspension_stiffness_n_m,
        suspension_damping_n_s_m: 2.0 * a.suspension_damping_n_s_m,
        unsprung_mass_kg: 2.0 * a.unsprung_mass_kg,
        tyre_stiffness_n_m: 2.0 * a.tyre_stiffness_n_m,
        tyre_damping_n_s_m: 2.0 * 40.0,
    };
    let half = Vehicle {
        front: double(&h.front),
        rear: double(&h.rear),
        ..h
    };
    (full, HalfCar::new(half, "vehicle").unwrap())
}

fn on_axles(v: AxleVehicle) -> Model {
    Model::Axles(OnAxles::new(v, "vehicle").unwrap())
}

fn rolled(r: &SpeedResponse) -> f64 {
    r.roll_acceleration_rms_rad_s2.flatten().unwrap()
}

#[test]
fn a_three_axle_truck_on_an_isotropic_road_matches_the_numpy_model() {
    let fx = fixture();
    let model = on_axles(truck(&fx["truck"]));
    let freqs = floats(&fx["frequency_hz"]);
    let grid =
        FrequencyGrid::new(freqs[0], freqs[freqs.len() - 1], freqs.len(), Scale::Linear).unwrap();
    for (g, f) in grid.frequencies().iter().zip(&freqs) {
        assert_close("grid", *g, *f, 1e-14, 0.0);
    }
    let seat = floats(&fx["seat"]);
    let comfort = Comfort::at(seat[0], seat[1]).unwrap();
    let statics = floats(&fx["model_roads"][0]["static_load_n"]);
    for case in fx["model_roads"].as_array().unwrap() {
        let road = Road::model(
            case["gd_n0_m3"].as_f64().unwrap(),
            case["waviness"].as_f64().unwrap(),
        )
        .unwrap();
        let want_speeds = case["speeds"].as_array().unwrap();
        let speeds = Speeds::new(
            want_speeds
                .iter()
                .map(|s| s["speed_kmh"].as_f64().unwrap())
                .collect(),
        )
        .unwrap();
        let got = response::responses(&model, &speeds, &grid, &road, &comfort);
        for (r, want) in got.iter().zip(want_speeds) {
            let at = |what: &str| format!("w {} {} km/h {what}", case["waviness"], r.speed_kmh);
            let w = |k: &str| want[k].as_f64().unwrap();
            let tol = 1e-9;
            assert_close(
                at("heave"),
                r.vertical_acceleration_rms_m_s2.unwrap(),
                w("vertical_acceleration_rms_m_s2"),
                tol,
                0.0,
            );
            assert_close(
                at("pitch"),
                r.pitch_acceleration_rms_rad_s2.unwrap(),
                w("pitch_acceleration_rms_rad_s2"),
                tol,
                0.0,
            );
            assert_close(
                at("roll"),
                rolled(r),
                w("roll_acceleration_rms_rad_s2"),
                tol,
                0.0,
            );
            let c = r.comfort.as_ref().unwrap();
            assert_close(
                at("a_wz"),
                c.weighted_vertical_rms_m_s2,
                w("weighted_vertical_rms_m_s2"),
                tol,
                0.0,
            );
            assert_close(
                at("a_wtheta"),
                c.weighted_pitch_rms_rad_s2,
                w("weighted_pitch_rms_rad_s2"),
                tol,
                0.0,
            );
            assert_close(
                at("a_wphi"),
                c.weighted_roll_rms_rad_s2.unwrap(),
                w("weighted_roll_rms_rad_s2"),
                tol,
                0.0,
            );
            assert_close(
                at("a_v"),
                c.vibration_total_value_m_s2,
                w("vibration_total_value_m_s2"),
                tol,
                0.0,
            );
            for (key, got) in [
                (
                    "vertical_acceleration_psd",
                    r.vertical_acceleration_psd.as_ref().unwrap(),
                ),
                (
                    "roll_acceleration_psd",
                    r.roll_acceleration_psd.as_ref().unwrap().as_ref().unwrap(),
                ),
            ] {
                for (j, (g, want)) in got.iter().zip(floats(&want[key])).enumerate() {
                    assert_close(at(&format!("{key}[{j}]")), g.unwrap(), want, tol, 0.0);
                }
            }
            let loads = r.tyre_load.as_ref().unwrap();
            let travel = r.suspension_travel_rms_m.as_ref().unwrap();
            assert_eq!(loads.0.len(), 6);
            let names: Vec<&str> = loads.0.iter().map(|(n, _)| n.as_str()).collect();
            assert_eq!(
                names,
                [
                    "axle_1_left",
                    "axle_1_right",
                    "axle_2_left",
                    "axle_2_right",
                    "axle_3_left",
                    "axle_3_right"
                ]
            );
            for (wh, (name, l)) in loads.0.iter().enumerate() {
                let e = |k: &str| floats(&want[k])[wh];
                assert_close(
                    at(&format!("{name} sigma_F")),
                    l.dynamic_force_rms_n,
                    e("dynamic_force_rms_n"),
                    tol,
                    0.0,
                );
                assert_close(
                    at(&format!("{name} W")),
                    l.static_load_n,
                    statics[wh],
                    1e-12,
                    0.0,
                );
                assert_close(at(&format!("{name} DLC")), l.dlc, e("dlc"), tol, 0.0);
                assert_close(
                    at(&format!("{name} stress")),
                    l.road_stress_factor.unwrap(),
                    e("road_stress_factor"),
                    tol,
                    0.0,
                );
                assert_close(
                    at(&format!("{name} travel")),
                    travel.get(name).unwrap(),
                    e("suspension_travel_rms_m"),
                    tol,
                    0.0,
                );
            }
        }
    }
    // The static loads hold the whole weight up.
    let v = truck(&fx["truck"]);
    let weight =
        9.80665 * (v.body_mass_kg + 2.0 * v.axles.iter().map(|a| a.unsprung_mass_kg).sum::<f64>());
    assert_close(
        "sum of static loads",
        statics.iter().sum(),
        weight,
        1e-12,
        0.0,
    );
}

#[test]
fn the_eom_full_car_has_the_published_undamped_natural_frequencies() {
    let Some(Model::Axles(v)) = vehicle::preset("eom-full-car") else {
        panic!("the preset is a vehicle on axles")
    };
    let mut system = v.system();
    system.damping.fill(0.0);
    let got: Vec<f64> = modes::modes(&system)
        .unwrap()
        .iter()
        .map(|m| m.natural_frequency_hz)
        .collect();
    // SPEC §1.13 (c), to the digits it prints, and numpy's eigvals of M^-1 K to 1e-9.
    let spec = [0.8903, 1.1273, 1.1483, 11.943, 11.944, 12.965, 12.968];
    let numpy = floats(&fixture()["eom_full_car_undamped_hz"]);
    assert_eq!(got.len(), 7);
    for ((g, s), n) in got.iter().zip(spec).zip(numpy) {
        assert_close(
            "SPEC",
            *g,
            s,
            0.0,
            0.6e-4 * s.max(1.0) * if s > 10.0 { 10.0 } else { 1.0 },
        );
        assert_close("numpy", *g, n, 1e-9, 0.0);
    }
    // Labelled by dominant motion: the body's three, then each axle's hop and tramp.
    let labels: Vec<String> = modes::modes(&v.system())
        .unwrap()
        .into_iter()
        .map(|m| m.label)
        .collect();
    let mut sorted = labels.clone();
    sorted.sort();
    assert_eq!(
        sorted,
        [
            "axle 1 tramp",
            "axle 1 wheel hop",
            "axle 2 tramp",
            "axle 2 wheel hop",
            "body bounce",
            "body pitch",
            "body roll"
        ],
        "{labels:?}"
    );
    // Two axles: the static loads are the lever rule (§1.8), half an axle's per wheel.
    let p = v.parameters();
    let (a, b) = (p.axles[0].x_m, -p.axles[1].x_m);
    let g = 9.80665;
    let loads: Vec<f64> = v.system().wheels.iter().map(|w| w.static_load_n).collect();
    let front = 0.5 * p.body_mass_kg * g * b / (a + b) + p.axles[0].unsprung_mass_kg * g;
    let rear = 0.5 * p.body_mass_kg * g * a / (a + b) + p.axles[1].unsprung_mass_kg * g;
    for (got, want) in loads.iter().zip([front, front, rear, rear]) {
        assert_close("lever rule", *got, want, 1e-12, 0.0);
    }
}

#[test]
fn the_isotropic_coherence_is_scipy_s() {
    for case in fixture()["coherence"].as_array().unwrap() {
        let w = case["waviness"].as_f64().unwrap();
        for (x, want) in floats(&case["x"]).into_iter().zip(floats(&case["gamma"])) {
            let got = coherence::isotropic(0.5 * w, x);
            assert_close(format_args!("gamma_{w}({x})"), got, want, 1e-12, 1e-300);
        }
    }
    // w = 2, x K_1(x), which has its own evaluation: densely from 1e-60 to 700.
    let w2 = &fixture()["coherence_w2"];
    for (x, want) in floats(&w2["x"]).into_iter().zip(floats(&w2["gamma"])) {
        let got = coherence::isotropic(1.0, x);
        assert_close(format_args!("gamma_2({x})"), got, want, 1e-12, 1e-300);
    }
    // SPEC §4: gamma = 0.5 at x = 1.2572 for w = 2.
    assert_close("half", coherence::isotropic(1.0, 1.2572), 0.5, 1e-4, 0.0);
}

#[test]
fn the_cross_spectrum_of_two_tracks_is_scipy_s_csd() {
    let fx = fixture();
    let t = &fx["tracks"];
    let (left, right) = (floats(&t["left"]), floats(&t["right"]));
    let w = psd::cross_welch(
        &left,
        &right,
        t["spacing_m"].as_f64().unwrap(),
        t["nperseg"].as_u64().unwrap() as usize,
    );
    let (re, im) = (floats(&t["csd_re"]), floats(&t["csd_im"]));
    let scale = re.iter().chain(&im).fold(0.0f64, |m, x| m.max(x.abs()));
    assert_eq!(w.cross_m3.len(), re.len());
    for (k, c) in w.cross_m3.iter().enumerate() {
        assert_close(
            format_args!("Re G_LR[{k}]"),
            c.re,
            re[k],
            1e-9,
            1e-12 * scale,
        );
        assert_close(
            format_args!("Im G_LR[{k}]"),
            c.im,
            im[k],
            1e-9,
            1e-12 * scale,
        );
    }
    for (got, want) in [
        (&w.left_m3, floats(&t["welch_left"])),
        (&w.right_m3, floats(&t["welch_right"])),
    ] {
        for (k, (g, e)) in got.iter().zip(&want).enumerate() {
            assert_close(format_args!("G[{k}]"), *g, *e, 1e-9, 0.0);
        }
    }
    // The tracks' own PSDs are welch's bit for bit.
    assert_eq!(w.left_m3, psd::welch(&left, 0.25, 512).gd_m3);
}

/// A profile of `left` and `right` tracks at 0.25 m.
fn two_tracks(left: Vec<f64>, right: Vec<f64>) -> Profile {
    Profile::uniform(vec![left, right], 0.25, 0.0, Units::M).unwrap()
}

fn class_c(samples: usize, seed: u64) -> Vec<f64> {
    ridespec::spectral::synthetic::iso_profile(samples, 0.25, 256e-6, 2.0, seed)
}

#[test]
fn a_symmetric_car_on_identical_tracks_does_not_roll_and_is_the_doubled_half_car() {
    let (full, half) = symmetric_full_car();
    let z = class_c(8192, 7);
    let profile = two_tracks(z.clone(), z.clone());
    let options = AnalysisOptions {
        speeds: Some(Speeds::new(vec![25.6, 60.0, 120.0]).unwrap()),
        ..AnalysisOptions::default()
    };
    let on = analyze(&profile, &on_axles(full.clone()), &options).unwrap();
    let hc = analyze(&profile, &Model::HalfCar(half), &options).unwrap();
    for (a, h) in on.responses.iter().zip(&hc.responses) {
        let at = |w: &str| format!("{} km/h {w}", a.speed_kmh);
        let heave = h.vertical_acceleration_rms_m_s2.unwrap();
        assert_close(
            at("heave"),
            a.vertical_acceleration_rms_m_s2.unwrap(),
            heave,
            1e-9,
            0.0,
        );
        assert_close(
            at("pitch"),
            a.pitch_acceleration_rms_rad_s2.unwrap(),
            h.pitch_acceleration_rms_rad_s2.unwrap(),
            1e-9,
            0.0,
        );
        assert!(rolled(a) <= 1e-7 * heave, "{}: roll {}", at(""), rolled(a));
        for (x, y) in a
            .vertical_inertance
            .magnitude
            .iter()
            .zip(&h.vertical_inertance.magnitude)
        {
            assert_close(at("|I_z|"), *x, *y, 1e-9, 1e-12);
        }
    }
    // The same on a model road's inertance, which is the in-phase input at every speed.
    let grid = FrequencyGrid::default();
    let speeds = Speeds::new(vec![30.0, 90.0]).unwrap();
    let model = Road::iso_class("C").unwrap();
    let a = response::responses(&on_axles(full), &speeds, &grid, &model, &Comfort::default());
    let h = response::responses(
        &Model::HalfCar(half),
        &speeds,
        &grid,
        &Road::None,
        &Comfort::default(),
    );
    for (a, h) in a.iter().zip(&h) {
        for (x, y) in a
            .pitch_inertance
            .magnitude
            .iter()
            .zip(&h.pitch_inertance.magnitude)
        {
            assert_close("|I_theta|", *x, *y, 1e-9, 1e-12);
        }
    }
}

#[test]
fn anti_phase_tracks_excite_roll_alone() {
    let (full, _) = symmetric_full_car();
    let z = class_c(8192, 11);
    let minus: Vec<f64> = z.iter().map(|x| -x).collect();
    let options = AnalysisOptions {
        speeds: Some(Speeds::new(vec![40.0, 100.0]).unwrap()),
        ..AnalysisOptions::default()
    };
    let anti = analyze(
        &two_tracks(z.clone(), minus),
        &on_axles(full.clone()),
        &options,
    )
    .unwrap();
    let same = analyze(&two_tracks(z.clone(), z), &on_axles(full), &options).unwrap();
    for (a, s) in anti.responses.iter().zip(&same.responses) {
        let heave = s.vertical_acceleration_rms_m_s2.unwrap();
        assert!(a.vertical_acceleration_rms_m_s2.unwrap() <= 1e-7 * heave);
        assert!(
            a.pitch_acceleration_rms_rad_s2.unwrap()
                <= 1e-7 * s.pitch_acceleration_rms_rad_s2.unwrap()
        );
        assert!(rolled(a) > 0.1 * heave, "roll {} heave {heave}", rolled(a));
    }
}

#[test]
fn bad_axles_are_refused_by_field() {
    let (full, _) = symmetric_full_car();
    let field = |v: AxleVehicle| OnAxles::new(v, "vehicle").unwrap_err().field;
    let mut v = full.clone();
    v.axles.truncate(1);
    assert_eq!(field(v), "vehicle.axles");
    let mut v = full.clone();
    v.axles = vec![full.axles[0]; 6];
    assert_eq!(field(v), "vehicle.axles");
    let mut v = full.clone();
    v.axles.reverse();
    assert_eq!(field(v), "vehicle.axles[1].x_m");
    let mut v = full.clone();
    v.axles[0].unsprung_mass_kg = 0.0;
    assert_eq!(field(v), "vehicle.axles[0].unsprung_mass_kg");
    let mut v = full.clone();
    v.axles[1].track_width_m = -1.0;
    assert_eq!(field(v), "vehicle.axles[1].track_width_m");
    let mut v = full.clone();
    v.axles[1].tyre_stiffness_n_m = f64::NAN;
    assert_eq!(field(v), "vehicle.axles[1].tyre_stiffness_n_m");
    let mut v = full.clone();
    v.axles[0].x_m = 1e3;
    assert_eq!(field(v), "vehicle.axles[0].x_m");
    let mut v = full.clone();
    v.roll_inertia_kg_m2 = 0.0;
    assert_eq!(field(v), "vehicle.roll_inertia_kg_m2");
    let mut v = full;
    v.axles[0].anti_roll_stiffness_n_m_per_rad = -1.0;
    assert_eq!(field(v), "vehicle.axles[0].anti_roll_stiffness_n_m_per_rad");
}
