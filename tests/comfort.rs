//! Ride comfort (ISO 2631-1), tyre load and suspension travel against independent references:
//! scipy's evaluation of the weighting polynomials and a direct numpy solve-and-integrate per
//! frequency (tests/fixtures/comfort.json from scripts/gen_comfort_fixtures.py), and analytic
//! properties of the linear model.

use proptest::prelude::*;
use ridespec::close::{assert_all_close, assert_close};
use ridespec::spectral::comfort::{Comfort, WE, WK};
use ridespec::spectral::halfcar::{HalfCar, Vehicle};
use ridespec::spectral::psd::{self, PsdOptions};
use ridespec::spectral::response::{self, FrequencyGrid, Road, SpeedResponse, Speeds};
use ridespec::spectral::synthetic;
use serde::Deserialize;

fn fixture() -> File {
    let path = format!("{}/tests/fixtures/comfort.json", env!("CARGO_MANIFEST_DIR"));
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

#[derive(Deserialize)]
struct File {
    weightings: Weightings,
    frequency_hz: Vec<f64>,
    ride: Vec<RideCase>,
}

#[derive(Deserialize)]
struct Weightings {
    frequency_hz: Vec<f64>,
    wk: Vec<f64>,
    we: Vec<f64>,
}

#[derive(Deserialize)]
struct ModelRoad {
    gd_n0_m3: f64,
    waviness: f64,
}

#[derive(Deserialize)]
struct RideCase {
    name: String,
    vehicle: Vehicle,
    road: ModelRoad,
    speed_kmh: f64,
    seat_x_m: f64,
    vertical_acceleration_rms_m_s2: f64,
    pitch_acceleration_rms_rad_s2: f64,
    weighted_vertical_rms_m_s2: f64,
    weighted_pitch_rms_rad_s2: f64,
    vibration_total_value_m_s2: f64,
    dynamic_force_rms_n: [f64; 2],
    static_load_n: [f64; 2],
    dlc: [f64; 2],
    contact_loss_probability: [f64; 2],
    suspension_travel_rms_m: [f64; 2],
}

fn one(v: &Vehicle, speed_kmh: f64, road: &Road, seat_x_m: f64) -> SpeedResponse {
    let comfort = Comfort::new(seat_x_m).unwrap();
    let v = ridespec::spectral::Model::from(HalfCar::try_from(*v).unwrap());
    let speeds = Speeds::new(vec![speed_kmh]).unwrap();
    response::responses(&v, &speeds, &FrequencyGrid::default(), road, &comfort).remove(0)
}

/// Trapezoid integral of `g` over the grid points where it is known (they form one interval).
fn trapezoid(f: &[f64], g: &[Option<f64>]) -> f64 {
    (1..f.len())
        .filter_map(|j| Some(0.5 * (f[j] - f[j - 1]) * (g[j]? + g[j - 1]?)))
        .sum()
}

#[test]
fn weightings_equal_scipys_polynomials_at_30_frequencies() {
    let w = fixture().weightings;
    let wk: Vec<f64> = w.frequency_hz.iter().map(|&f| WK.at(f).norm()).collect();
    let we: Vec<f64> = w.frequency_hz.iter().map(|&f| WE.at(f).norm()).collect();
    assert_eq!(w.frequency_hz.len(), 30);
    assert_all_close("|Wk|", &wk, &w.wk, 1e-9, 0.0);
    assert_all_close("|We|", &we, &w.we, 1e-9, 0.0);
}

#[test]
fn ride_figures_equal_a_direct_numpy_solve_and_integration() {
    let file = fixture();
    assert_all_close(
        "grid",
        &FrequencyGrid::default().frequencies(),
        &file.frequency_hz,
        1e-14,
        0.0,
    );
    assert_eq!(file.ride.len(), 16);
    for c in &file.ride {
        let road = Road::model(c.road.gd_n0_m3, c.road.waviness).unwrap();
        let r = one(&c.vehicle, c.speed_kmh, &road, c.seat_x_m);
        let check = |what: &str, got: f64, want: f64| {
            assert_close(format_args!("{}: {what}", c.name), got, want, 1e-9, 0.0)
        };
        check(
            "vertical rms",
            r.vertical_acceleration_rms_m_s2.unwrap(),
            c.vertical_acceleration_rms_m_s2,
        );
        check(
            "pitch rms",
            r.pitch_acceleration_rms_rad_s2.unwrap(),
            c.pitch_acceleration_rms_rad_s2,
        );
        let comfort = r.comfort.as_ref().unwrap();
        assert_eq!(comfort.seat_x_m, c.seat_x_m);
        check(
            "a_wz",
            comfort.weighted_vertical_rms_m_s2,
            c.weighted_vertical_rms_m_s2,
        );
        check(
            "a_wtheta",
            comfort.weighted_pitch_rms_rad_s2,
            c.weighted_pitch_rms_rad_s2,
        );
        check(
            "a_v",
            comfort.vibration_total_value_m_s2,
            c.vibration_total_value_m_s2,
        );
        let load = r.tyre_load.unwrap();
        let travel = r.suspension_travel_rms_m.unwrap();
        for (i, (axle, d)) in [
            (*load.front(), travel.front()),
            (*load.rear(), travel.rear()),
        ]
        .into_iter()
        .enumerate()
        {
            check(
                "sigma_F",
                axle.dynamic_force_rms_n,
                c.dynamic_force_rms_n[i],
            );
            check("W", axle.static_load_n, c.static_load_n[i]);
            check("DLC", axle.dlc, c.dlc[i]);
            check(
                "P(loss)",
                axle.contact_loss_probability,
                c.contact_loss_probability[i],
            );
            check("travel", d, c.suspension_travel_rms_m[i]);
        }
    }
}

#[test]
fn a_seat_ahead_of_the_cg_feels_the_pitch_and_one_at_it_does_not() {
    // The fixture's seat-at-0.6 m cases differ from their seat-at-0 twins in a_wz only.
    let file = fixture();
    for pair in file.ride.chunks(2) {
        let (cg, ahead) = (&pair[0], &pair[1]);
        assert_eq!((cg.seat_x_m, ahead.seat_x_m), (0.0, 0.6));
        assert_ne!(
            cg.weighted_vertical_rms_m_s2,
            ahead.weighted_vertical_rms_m_s2
        );
        assert_eq!(
            cg.weighted_pitch_rms_rad_s2,
            ahead.weighted_pitch_rms_rad_s2
        );
    }
}

fn vehicle_strategy() -> impl Strategy<Value = Vehicle> {
    (
        300.0..2500.0f64,
        200.0..3000.0f64,
        0.8..1.8f64,
        0.8..1.8f64,
        (
            1.0e4..6.0e4f64,
            300.0..4000.0f64,
            20.0..80.0f64,
            1.0e5..4.0e5f64,
            0.0..300.0f64,
        ),
        (
            1.0e4..6.0e4f64,
            300.0..4000.0f64,
            20.0..80.0f64,
            1.0e5..4.0e5f64,
            0.0..300.0f64,
        ),
    )
        .prop_map(|(mb, j, a, b, f, r)| {
            let axle = |(ks, cs, mu, kt, ct): (f64, f64, f64, f64, f64)| ridespec::spectral::Axle {
                suspension_stiffness_n_m: ks,
                suspension_damping_n_s_m: cs,
                unsprung_mass_kg: mu,
                tyre_stiffness_n_m: kt,
                tyre_damping_n_s_m: ct,
            };
            Vehicle {
                body_mass_kg: mb,
                pitch_inertia_kg_m2: j,
                cg_to_front_axle_m: a,
                cg_to_rear_axle_m: b,
                front: axle(f),
                rear: axle(r),
            }
        })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(32))]

    #[test]
    fn doubling_the_road_psd_scales_every_rms_by_root_two(
        v in vehicle_strategy(), speed in 10.0..200.0f64, seat in -2.0..2.0f64,
        g0 in 1e-6..1e-2f64, w in 1.5..3.0f64,
    ) {
        let once = one(&v, speed, &Road::model(g0, w).unwrap(), seat);
        let twice = one(&v, speed, &Road::model(2.0 * g0, w).unwrap(), seat);
        let s2 = std::f64::consts::SQRT_2;
        let scaled = |what: &str, a: f64, b: f64| assert_close(what, b, s2 * a, 1e-12, 0.0);
        let (c1, c2) = (once.comfort.unwrap(), twice.comfort.unwrap());
        scaled("a_wz", c1.weighted_vertical_rms_m_s2, c2.weighted_vertical_rms_m_s2);
        scaled("a_wtheta", c1.weighted_pitch_rms_rad_s2, c2.weighted_pitch_rms_rad_s2);
        scaled("a_v", c1.vibration_total_value_m_s2, c2.vibration_total_value_m_s2);
        let (l1, l2) = (once.tyre_load.unwrap(), twice.tyre_load.unwrap());
        let (t1, t2) = (once.suspension_travel_rms_m.unwrap(), twice.suspension_travel_rms_m.unwrap());
        for (a, b, ta, tb) in [(*l1.front(), *l2.front(), t1.front(), t2.front()), (*l1.rear(), *l2.rear(), t1.rear(), t2.rear())] {
            scaled("sigma_F", a.dynamic_force_rms_n, b.dynamic_force_rms_n);
            scaled("DLC", a.dlc, b.dlc);
            scaled("travel", ta, tb);
            // DLC / sigma_F is 1 / W whatever the road.
            assert_close("DLC/sigma_F", b.dlc / b.dynamic_force_rms_n, a.dlc / a.dynamic_force_rms_n, 1e-14, 0.0);
            prop_assert!((0.0..=1.0).contains(&a.contact_loss_probability));
            prop_assert!(b.contact_loss_probability >= a.contact_loss_probability);
        }
    }

    #[test]
    fn a_seat_at_the_cg_weighs_the_cgs_vertical_psd(v in vehicle_strategy(), speed in 10.0..200.0f64) {
        // a_wz at the CG is the Wk-weighted integral of the (independently tested) vertical PSD.
        let r = one(&v, speed, &Road::iso_class("D").unwrap(), 0.0);
        let gz = r.vertical_acceleration_psd.as_ref().unwrap();
        let weighted: Vec<Option<f64>> = r.frequency_hz.iter().zip(gz)
            .map(|(&f, g)| g.map(|g| WK.at(f).norm_sqr() * g)).collect();
        let want = trapezoid(&r.frequency_hz, &weighted).sqrt();
        assert_close("a_wz at the CG", r.comfort.unwrap().weighted_vertical_rms_m_s2, want, 1e-12, 0.0);
    }
}

#[test]
fn a_measured_road_is_integrated_over_its_covered_band_only() {
    // At 120 km/h the 0.25 m profile's resolved band stops short of the grid's low end: the
    // figures are the weighted integrals of the listed PSDs over the covered points alone.
    let z = synthetic::iso_profile(8_000, 0.25, 256e-6, 2.0, 5);
    let p = psd::road_psd(&z, 0.25, &PsdOptions::default()).unwrap();
    let v = Vehicle::default();
    let r = one(&v, 120.0, &Road::Measured(&p), 0.0);
    let [lo, hi] = r.covered_band_hz.unwrap();
    assert!(lo > r.frequency_hz[0] || hi < *r.frequency_hz.last().unwrap());
    let f = &r.frequency_hz;
    let weigh = |g: &[Option<f64>], w: &dyn Fn(f64) -> f64| -> f64 {
        let g: Vec<Option<f64>> = f.iter().zip(g).map(|(&f, g)| g.map(|g| w(f) * g)).collect();
        trapezoid(f, &g).sqrt()
    };
    let gz = r.vertical_acceleration_psd.as_ref().unwrap();
    let gth = r.pitch_acceleration_psd.as_ref().unwrap();
    let c = r.comfort.unwrap();
    let a_wz = weigh(gz, &|f| WK.at(f).norm_sqr());
    let a_wth = weigh(gth, &|f| WE.at(f).norm_sqr());
    assert_close("a_wz", c.weighted_vertical_rms_m_s2, a_wz, 1e-12, 0.0);
    assert_close("a_wtheta", c.weighted_pitch_rms_rad_s2, a_wth, 1e-12, 0.0);
    assert_close(
        "vertical",
        r.vertical_acceleration_rms_m_s2.unwrap(),
        weigh(gz, &|_| 1.0),
        1e-12,
        0.0,
    );
}

#[test]
fn no_road_no_figures_and_a_far_seat_is_refused() {
    let v = Vehicle::default();
    let r = one(&v, 80.0, &Road::None, 0.0);
    assert!(r.comfort.is_none() && r.tyre_load.is_none() && r.suspension_travel_rms_m.is_none());
    let json = serde_json::to_value(&r).unwrap();
    for key in ["comfort", "tyre_load", "suspension_travel_rms_m"] {
        assert!(json[key].is_null(), "{key}");
    }
    let e = Comfort::new(100.01).unwrap_err();
    assert_eq!(e.field, "comfort.seat_x_m");
}
