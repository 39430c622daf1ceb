//! The numerical core against independent references: WTP-46's published IRI, the paper's Tables
//! 2-3, scipy's welch and numpy's solve (fixtures from scripts/gen_fixtures.py), analytic results.

use num_complex::Complex64;
use proptest::prelude::*;
use ridespec::close::{assert_all_close, assert_close, is_close};
use ridespec::spectral::halfcar::{self, HalfCar, Vehicle};
use ridespec::spectral::iri;
use ridespec::spectral::iso8608;
use ridespec::spectral::psd::{self, PsdOptions};
use ridespec::spectral::response::{self, FrequencyGrid, Road, Scale};
use ridespec::spectral::synthetic;
use ridespec::spectral::vehicle::{modes, Model};
use ridespec::spectral::{Profile, Units};
use serde::Deserialize;
use std::f64::consts::PI;

fn fixture(name: &str) -> String {
    std::fs::read_to_string(format!(
        "{}/tests/fixtures/{name}",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap()
}

fn csv_columns(text: &str) -> (Vec<f64>, Vec<f64>) {
    text.lines()
        .skip(1)
        .filter(|l| !l.trim().is_empty())
        .map(|l| {
            let mut it = l.split(',').map(|v| v.trim().parse::<f64>().unwrap());
            (it.next().unwrap(), it.next().unwrap())
        })
        .unzip()
}

// ---------------------------------------------------------------- IRI

#[test]
fn wtp46_running_iri_matches_every_published_row() {
    let (x, z_mm) = csv_columns(&fixture("bump_profile_dx0.25_mm.csv"));
    let (stations, expected) = csv_columns(&fixture("expected_running_iri.csv"));
    assert_eq!(expected.len(), 120);
    let z: Vec<f64> = z_mm.iter().map(|v| v * 1e-3).collect();
    let running = iri::running_iri(&z, 0.25);
    assert_eq!(running.len(), expected.len());
    for ((s, e), r) in stations.iter().zip(&expected).zip(&running) {
        assert_close(format_args!("station {s} vs published"), *r, *e, 0.0, 1e-4);
    }
    // The whole-profile IRI is the last row, 2.04955 m/km over 30 m.
    let whole = iri::track_iri(&z, 0.25, x[0], 100.0).unwrap();
    assert_close("whole-profile IRI", whole.m_per_km, 2.04955, 0.0, 1e-4);
}

#[test]
fn segment_iris_come_from_one_continuous_run() {
    // 1 m segments of the WTP-46 bump: segment j's mean over its 4 steps is (running[4j+3] (4j+4) -
    // running[4j-1] 4j) / 4 from the published running IRI (to its 1e-5 rounding, times the steps).
    let (_, z_mm) = csv_columns(&fixture("bump_profile_dx0.25_mm.csv"));
    let (_, expected) = csv_columns(&fixture("expected_running_iri.csv"));
    let z: Vec<f64> = z_mm.iter().map(|v| v * 1e-3).collect();
    let t = iri::track_iri(&z, 0.25, 0.0, 1.0).unwrap();
    assert_eq!(t.segments.len(), 30);
    for (j, seg) in t.segments.iter().enumerate() {
        let after = expected[4 * j + 3] * (4 * j + 4) as f64;
        let before = if j == 0 {
            0.0
        } else {
            expected[4 * j - 1] * (4 * j) as f64
        };
        assert_close(
            format_args!("segment {j}"),
            seg.m_per_km,
            (after - before) / 4.0,
            0.0,
            1e-3,
        );
        assert_close(
            format_args!("segment {j} start"),
            seg.start_m,
            j as f64,
            0.0,
            1e-12,
        );
        assert_close(
            format_args!("segment {j} end"),
            seg.end_m,
            (j + 1) as f64,
            0.0,
            1e-12,
        );
    }
    // A last, shorter segment keeps its own length: 30 m in 7 m segments leaves 2 m.
    let t = iri::track_iri(&z, 0.25, 0.0, 7.0).unwrap();
    let last = t.segments.last().unwrap();
    assert_eq!(t.segments.len(), 5);
    assert_close(
        "last segment length",
        last.end_m - last.start_m,
        2.0,
        0.0,
        1e-12,
    );
}

// ---------------------------------------------------------------- Half-car modes

#[test]
fn barbosa_2011_reproduces_the_papers_tables_2_and_3() {
    let modes = modes::modes(&HalfCar::default().system()).unwrap();
    let natural = [1.03, 1.88, 11.72, 11.86];
    let damping = [0.144, 0.261, 0.216, 0.207];
    assert_eq!(modes.len(), 4);
    for (i, m) in modes.iter().enumerate() {
        assert_close(
            format_args!("mode {i} natural frequency"),
            m.natural_frequency_hz,
            natural[i],
            0.0,
            0.01,
        );
        assert_close(
            format_args!("mode {i} damping ratio"),
            m.damping_ratio,
            damping[i],
            0.0,
            0.002,
        );
        assert!(m.residual < 1e-10, "mode {i}: residual {}", m.residual);
        // The damped frequency is the eigenvalue's imaginary part: fn sqrt(1 - zeta^2).
        let fd = m.natural_frequency_hz * (1.0 - m.damping_ratio.powi(2)).sqrt();
        assert_close(
            format_args!("mode {i} damped frequency"),
            m.damped_frequency_hz,
            fd,
            0.0,
            1e-9,
        );
        // Normalised: the largest component has magnitude 1 and phase 0.
        let s = &m.shape;
        let names: Vec<&str> = s.0.iter().map(|(n, _)| n.as_str()).collect();
        assert_eq!(names, ["z_body", "pitch", "z_front_wheel", "z_rear_wheel"]);
        let mags: Vec<_> = s.0.iter().map(|(_, p)| *p).collect();
        let big = mags
            .iter()
            .max_by(|a, b| a.magnitude.total_cmp(&b.magnitude))
            .unwrap();
        assert_close(
            format_args!("mode {i} largest shape magnitude"),
            big.magnitude,
            1.0,
            0.0,
            1e-12,
        );
        assert_close(
            format_args!("mode {i} largest shape phase (deg)"),
            big.phase_deg,
            0.0,
            0.0,
            1e-9,
        );
    }
    assert_eq!(modes[0].label, "body bounce");
    assert_eq!(modes[1].label, "body pitch");
}

fn asymmetric_vehicle() -> HalfCar {
    let v: serde_json::Value = serde_json::from_str(&fixture("inertance.json")).unwrap();
    let v: Vehicle = serde_json::from_value(v["cases"][1]["vehicle"].clone()).unwrap();
    HalfCar::try_from(v).unwrap()
}

#[test]
fn eigenvalues_agree_with_nalgebra_and_numpy() {
    #[derive(Deserialize)]
    struct Case {
        vehicle: Vehicle,
        eigenvalues: Vec<[f64; 2]>,
    }
    #[derive(Deserialize)]
    struct File {
        cases: Vec<Case>,
    }
    let file: File = serde_json::from_str(&fixture("inertance.json")).unwrap();
    for case in &file.cases {
        let v = HalfCar::try_from(case.vehicle).unwrap();
        let system = v.system();
        let a = system.state_matrix();
        let pairs = modes::eigenpairs(&system).unwrap();
        let na = nalgebra::SMatrix::<f64, 8, 8>::from_fn(|i, j| a[(i, j)]);
        let mut theirs: Vec<Complex64> = na
            .complex_eigenvalues()
            .iter()
            .copied()
            .filter(|e| e.im > 0.0)
            .collect();
        theirs.sort_by(|p, q| p.norm().total_cmp(&q.norm()));
        assert_eq!(pairs.len(), theirs.len());
        assert_eq!(pairs.len(), case.eigenvalues.len());
        for ((p, n), [re, im]) in pairs.iter().zip(&theirs).zip(&case.eigenvalues) {
            let numpy = Complex64::new(*re, *im);
            assert!(
                (p.value - n).norm() < 1e-9 * n.norm(),
                "{} vs nalgebra {}",
                p.value,
                n
            );
            assert!(
                (p.value - numpy).norm() < 1e-9 * numpy.norm(),
                "{} vs numpy {}",
                p.value,
                numpy
            );
            assert!(modes::relative_residual(&a, p) < 1e-10);
        }
    }
}

// ---------------------------------------------------------------- Welch

#[test]
fn welch_equals_scipy_to_1e_9() {
    #[derive(Deserialize)]
    struct Case {
        name: String,
        spacing_m: f64,
        nperseg: usize,
        elevations_m: Vec<f64>,
        spatial_frequency_cpm: Vec<f64>,
        gd_m3: Vec<f64>,
    }
    #[derive(Deserialize)]
    struct File {
        cases: Vec<Case>,
    }
    let file: File = serde_json::from_str(&fixture("welch.json")).unwrap();
    assert!(file.cases.len() >= 4);
    for c in &file.cases {
        let w = psd::welch(&c.elevations_m, c.spacing_m, c.nperseg);
        let (f, g) = (w.spatial_frequency_cpm, w.gd_m3);
        assert_eq!(f.len(), c.spatial_frequency_cpm.len(), "{}", c.name);
        let peak = c.gd_m3.iter().copied().fold(0.0, f64::max);
        for k in 0..f.len() {
            // Absolute below 1 cycle/m, relative above: the bound is computed as it was written.
            let want = c.spatial_frequency_cpm[k];
            assert_close(
                format_args!("{} bin {k} frequency", c.name),
                f[k],
                want,
                0.0,
                1e-12 * want.max(1.0),
            );
            // Relative to the bin; bins at the floor of a steep spectrum (below 1e-12 of its peak)
            // are held relative to the peak, where double precision itself stops.
            let tol = 1e-9 * c.gd_m3[k].abs().max(1e-12 * peak);
            assert_close(
                format_args!("{} bin {k} vs scipy", c.name),
                g[k],
                c.gd_m3[k],
                0.0,
                tol,
            );
        }
    }
}

#[test]
fn measured_profile_default_segment_matches_scipy_fixture() {
    // The Sorel profile's default segment is 512 samples (91 m at 0.25 m -> 364 -> 512 <= 2177/4).
    let text = std::fs::read_to_string(format!(
        "{}/examples/profiles/sorel_profile_1.txt",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap();
    let z: Vec<f64> = text
        .lines()
        .map(|l| l.split_whitespace().nth(1).unwrap().parse().unwrap())
        .collect();
    let p = psd::road_psd(&z, 0.25, &PsdOptions::default()).unwrap();
    assert_eq!(p.segment_samples, 512);
    assert_eq!(p.overlap_samples, 256);
    assert_close(
        "resolved band low edge",
        p.resolved_band_cpm[0],
        2.0 / 128.0,
        0.0,
        1e-15,
    );
    assert_close(
        "resolved band high edge",
        p.resolved_band_cpm[1],
        1.6,
        0.0,
        1e-15,
    );
}

// ---------------------------------------------------------------- Inertance

#[test]
fn inertance_equals_a_direct_numpy_solve_to_1e_9() {
    #[derive(Deserialize)]
    struct Speed {
        speed_kmh: f64,
        vertical: Vec<[f64; 2]>,
        pitch: Vec<[f64; 2]>,
    }
    #[derive(Deserialize)]
    struct Case {
        name: String,
        vehicle: Vehicle,
        frequency_hz: Vec<f64>,
        speeds: Vec<Speed>,
    }
    #[derive(Deserialize)]
    struct File {
        cases: Vec<Case>,
    }
    let file: File = serde_json::from_str(&fixture("inertance.json")).unwrap();
    for c in &file.cases {
        let vehicle = HalfCar::try_from(c.vehicle).unwrap();
        // The grid the service computes is the one the fixture was evaluated on.
        let grid = if c.name.contains("log") {
            FrequencyGrid::new(0.1, 40.0, 300, Scale::Log).unwrap()
        } else {
            FrequencyGrid::default()
        };
        let freqs = grid.frequencies();
        assert_all_close(
            format_args!("{} grid", c.name),
            &freqs,
            &c.frequency_hz,
            1e-12,
            0.0,
        );
        for s in &c.speeds {
            let r =
                response::speed_response(&Model::from(vehicle), s.speed_kmh, &freqs, &Road::None);
            for (j, &f) in freqs.iter().enumerate() {
                let (iz, ith) = response::inertance(&vehicle.system(), s.speed_kmh / 3.6, f);
                for (ours, [re, im], what) in
                    [(iz, s.vertical[j], "vertical"), (ith, s.pitch[j], "pitch")]
                {
                    let theirs = Complex64::new(re, im);
                    assert!(
                        (ours - theirs).norm() <= 1e-9 * theirs.norm(),
                        "{} {} km/h {what} at {f} Hz: {ours} vs numpy {theirs}",
                        c.name,
                        s.speed_kmh
                    );
                }
                let at = format!("{} {} km/h at {f} Hz", c.name, s.speed_kmh);
                assert_close(
                    format_args!("{at}: vertical magnitude"),
                    r.vertical_inertance.magnitude[j],
                    iz.norm(),
                    1e-12,
                    0.0,
                );
                assert_close(
                    format_args!("{at}: pitch phase (deg)"),
                    r.pitch_inertance.phase_deg[j],
                    ith.arg().to_degrees(),
                    0.0,
                    1e-9,
                );
            }
        }
    }
}

// ---------------------------------------------------------------- Wheelbase filter

fn local_maxima(f: &[f64], y: &[f64]) -> Vec<f64> {
    (1..y.len() - 1)
        .filter(|&i| y[i] > y[i - 1] && y[i] >= y[i + 1])
        .map(|i| f[i])
        .collect()
}

#[test]
fn paper_vehicle_at_25_6_kmh_shows_the_fig_3_humps() {
    let v = HalfCar::default();
    let grid = FrequencyGrid::new(2.0, 10.0, 1601, Scale::Linear).unwrap();
    let f = grid.frequencies();
    let r = response::speed_response(&Model::from(v), 25.6, &f, &Road::None);
    let humps = local_maxima(&f, &r.vertical_inertance.magnitude);
    // Bounce input |cos(omega T/2)| peaks at f = m/T, T = 2.4 m / 7.11 m/s = 0.3375 s: 2.96, 5.93, 8.89 Hz.
    for target in [3.0, 6.0, 9.0] {
        assert!(
            humps.iter().any(|&h| is_close(h, target, 0.0, 0.3)),
            "no hump near {target} Hz in {humps:?}"
        );
    }
}

fn symmetric_vehicle() -> Vehicle {
    let base = Vehicle::default();
    let axle = halfcar::Axle {
        tyre_damping_n_s_m: 120.0,
        ..base.front
    };
    Vehicle {
        cg_to_front_axle_m: 1.2,
        cg_to_rear_axle_m: 1.2,
        front: axle,
        rear: axle,
        ..base
    }
}

#[test]
fn equal_axle_distances_filter_bounce_by_cos_and_pitch_by_sin() {
    // With a = b and equal axles the bounce sees (u_f + u_r)/2 = U e^(-i w T/2) cos(w T/2) and the
    // pitch (u_f - u_r)/2 = U e^(-i w T/2) i sin(w T/2): each inertance is its in-phase (or
    // anti-phase) counterpart times that gain.
    let v = HalfCar::try_from(symmetric_vehicle()).unwrap();
    for speed_kmh in [25.6, 90.0] {
        let t = v.wheelbase_m() / (speed_kmh / 3.6);
        for j in 1..200 {
            let f = 0.2 * j as f64;
            let w = 2.0 * PI * f;
            let (iz, ith) = response::inertance(&v.system(), speed_kmh / 3.6, f);
            let bounce = response::receptance(&v.system(), w, &[Complex64::ONE, Complex64::ONE])[0]
                * -(w * w);
            let pitch = response::receptance(&v.system(), w, &[Complex64::ONE, -Complex64::ONE])[1]
                * -(w * w);
            let (c, s) = ((w * t / 2.0).cos().abs(), (w * t / 2.0).sin().abs());
            // Relative to the unfiltered inertance, not to the product (which vanishes at the zeros).
            assert_close(
                format_args!("{f} Hz bounce"),
                iz.norm(),
                bounce.norm() * c,
                0.0,
                1e-9 * bounce.norm(),
            );
            assert_close(
                format_args!("{f} Hz pitch"),
                ith.norm(),
                pitch.norm() * s,
                0.0,
                1e-9 * pitch.norm(),
            );
        }
    }
}

// ---------------------------------------------------------------- ISO 8608

#[test]
fn synthetic_roads_are_classified_as_their_class() {
    let classes = iso8608::classes();
    for (name, seed) in [("A", 11), ("C", 12), ("E", 13), ("G", 14)] {
        let class = classes.iter().find(|c| c.class == name).unwrap();
        // 2 km at 0.1 m; default segment 1024 samples (102.4 m).
        let z = synthetic::iso_profile(20_000, 0.1, class.geometric_mean_m3, 2.0, seed);
        let p = psd::road_psd(&z, 0.1, &PsdOptions::default()).unwrap();
        let iso = iso8608::classify(&p).unwrap();
        assert_eq!(iso.class, name);
        let ratio = iso.gd_n0_m3 / class.geometric_mean_m3;
        assert_close(
            format_args!("class {name}: G_d(n0) ratio"),
            ratio,
            1.0,
            0.0,
            0.10,
        );
        let free = iso.free_fit.unwrap();
        assert_close(
            format_args!("class {name}: w"),
            free.waviness,
            2.0,
            0.0,
            0.1,
        );
    }
}

#[test]
fn model_road_response_integrates_the_model_psd() {
    // On an ISO model road the vertical PSD at each frequency is |I_z|^2 G_d(f/V)/V exactly.
    let v = asymmetric_vehicle();
    let grid = FrequencyGrid::default();
    let f = grid.frequencies();
    let road = Road::iso_class("D").unwrap();
    let r = response::speed_response(&Model::from(v), 72.0, &f, &road);
    let g0 = 1024e-6;
    let psd = r.vertical_acceleration_psd.as_ref().unwrap();
    let mut area = 0.0;
    for j in 0..f.len() {
        let su = g0 * (f[j] / 20.0 / 0.1).powi(-2) / 20.0;
        let (iz, _) = response::inertance(&v.system(), 20.0, f[j]);
        let expected = iz.norm_sqr() * su;
        assert_close(
            format_args!("vertical PSD at {} Hz", f[j]),
            psd[j].unwrap(),
            expected,
            1e-12,
            0.0,
        );
        if j > 0 {
            area += 0.5 * (f[j] - f[j - 1]) * (psd[j].unwrap() + psd[j - 1].unwrap());
        }
    }
    assert_close(
        "vertical RMS",
        r.vertical_acceleration_rms_m_s2.unwrap(),
        area.sqrt(),
        1e-12,
        0.0,
    );
    assert_eq!(r.covered_band_hz, Some([0.1, 40.0]));
}

#[test]
fn measured_road_input_is_not_extrapolated() {
    let z = synthetic::iso_profile(8_000, 0.25, 256e-6, 2.0, 5);
    let p = psd::road_psd(&z, 0.25, &PsdOptions::default()).unwrap();
    let v = HalfCar::default();
    let f = FrequencyGrid::default().frequencies();
    let r = response::speed_response(&Model::from(v), 80.0, &f, &Road::Measured(&p));
    let speed = 80.0 / 3.6;
    let [lo, hi] = r.covered_band_hz.unwrap();
    let bins = &p.spatial_frequency_cpm;
    let first = bins.iter().find(|&&n| n >= p.resolved_band_cpm[0]).unwrap();
    let last = bins
        .iter()
        .rev()
        .find(|&&n| n <= p.resolved_band_cpm[1])
        .unwrap();
    let su = r.road_input_psd_m2_hz.as_ref().unwrap();
    for (j, &fj) in f.iter().enumerate() {
        let inside = fj / speed >= *first && fj / speed <= *last;
        assert_eq!(su[j].is_some(), inside, "{fj} Hz");
        if inside {
            assert!(fj >= lo && fj <= hi);
        }
    }
    // At a bin's own frequency the interpolation returns the bin.
    let k = bins.iter().position(|&n| n > 0.5).unwrap();
    let g = response::interpolate_psd(&p, bins[k]).unwrap();
    assert_close(
        format_args!("interpolation at bin {k}"),
        g,
        p.gd_m3[k],
        1e-12,
        0.0,
    );
}

// ---------------------------------------------------------------- Properties

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    #[test]
    fn iri_ignores_a_constant_offset_and_grade(offset in -500.0f64..500.0, grade in -0.08f64..0.08, seed in 0u64..1000) {
        let dx = 0.25;
        let z = synthetic::iso_profile(2_000, dx, 256e-6, 2.0, seed);
        let shifted: Vec<f64> = z.iter().enumerate().map(|(i, v)| v + offset + grade * i as f64 * dx).collect();
        let a = iri::track_iri(&z, dx, 0.0, 100.0).unwrap();
        let b = iri::track_iri(&shifted, dx, 0.0, 100.0).unwrap();
        // The Golden Car sees slopes: an offset cancels in each difference and a grade in the
        // 11 m initialisation, exactly but for rounding of |z| up to 540 m at 1e-16.
        prop_assert!(is_close(b.m_per_km, a.m_per_km, 0.0, 1e-6 * a.m_per_km.max(1.0)), "{} vs {}", a.m_per_km, b.m_per_km);
    }

    #[test]
    fn psd_scales_by_k_squared(k in 0.01f64..100.0, seed in 0u64..1000) {
        let z = synthetic::iso_profile(4_096, 0.1, 64e-6, 2.0, seed);
        let scaled: Vec<f64> = z.iter().map(|v| v * k).collect();
        let a = psd::welch(&z, 0.1, 512).gd_m3;
        let b = psd::welch(&scaled, 0.1, 512).gd_m3;
        for (i, (x, y)) in a.iter().zip(&b).enumerate() {
            let want = k * k * x;
            prop_assert!(is_close(*y, want, 0.0, 1e-10 * want.abs().max(1e-30)), "bin {}: {} vs k^2 x = {}", i, y, want);
        }
    }

    #[test]
    fn resampling_a_uniform_profile_changes_nothing(n in 70usize..400, dx in 0.01f64..1.0, start in -100.0f64..100.0) {
        let z = synthetic::iso_profile(n, dx, 256e-6, 2.0, n as u64);
        let stations: Vec<f64> = (0..n).map(|i| start + i as f64 * dx).collect();
        let p = Profile::from_stations(&stations, vec![z.clone()], None, Units::M, usize::MAX)
            .unwrap();
        prop_assert!(!p.resampled());
        prop_assert_eq!(p.samples(), n);
        prop_assert!(is_close(p.spacing_m(), dx, 1e-9, 0.0), "spacing {} vs {}", p.spacing_m(), dx);
        prop_assert_eq!(&p.tracks()[0], &z);
        // Asking for the spacing it already has is no resampling either.
        let q = Profile::from_stations(&stations, vec![z.clone()], Some(dx), Units::M, usize::MAX)
            .unwrap();
        prop_assert_eq!(&q.tracks()[0], &z);
    }
}
