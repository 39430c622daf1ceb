use super::super::{speed_figures, FrequencyModel, RoadInput, Seat, SpeedFigures};
use super::LinePairs;
use crate::spectral::response::{FrequencyGrid, Road};
use crate::spectral::vehicle::{AxleSpec, AxleVehicle, OnAxles};

fn axle(x_m: f64, track_width_m: f64, scale: f64, anti_roll: f64) -> AxleSpec {
    AxleSpec {
        x_m,
        track_width_m,
        suspension_stiffness_n_m: 150_000.0 * scale,
        suspension_damping_n_s_m: 9_000.0 * scale,
        unsprung_mass_kg: 300.0 * scale,
        tyre_stiffness_n_m: 900_000.0 * scale,
        tyre_damping_n_s_m: 300.0,
        anti_roll_stiffness_n_m_per_rad: anti_roll,
    }
}

fn vehicle(axles: Vec<AxleSpec>) -> OnAxles {
    let v = AxleVehicle {
        axles,
        body_mass_kg: 9000.0,
        pitch_inertia_kg_m2: 40_000.0,
        roll_inertia_kg_m2: 6000.0,
    };
    OnAxles::new(v, "vehicle").unwrap()
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(1e-300)
}

/// Every figure of `a` within `tol` of `b`'s, relative.
fn assert_same(a: &SpeedFigures, b: &SpeedFigures, tol: f64, at: &str) {
    let close = |what: &str, x: f64, y: f64| {
        assert!(rel(x, y) <= tol, "{at} {what}: {x} against {y}");
    };
    assert_eq!(a.covered_band_hz, b.covered_band_hz, "{at}");
    let body = [
        (
            "heave",
            a.vertical_acceleration_rms_m_s2,
            b.vertical_acceleration_rms_m_s2,
        ),
        (
            "pitch",
            a.pitch_acceleration_rms_rad_s2,
            b.pitch_acceleration_rms_rad_s2,
        ),
        (
            "roll",
            a.roll_acceleration_rms_rad_s2,
            b.roll_acceleration_rms_rad_s2,
        ),
    ];
    for (what, x, y) in body {
        close(what, x.unwrap(), y.unwrap());
    }
    let (ca, cb) = (a.comfort.as_ref().unwrap(), b.comfort.as_ref().unwrap());
    close(
        "a_wz",
        ca.weighted_vertical_rms_m_s2,
        cb.weighted_vertical_rms_m_s2,
    );
    close(
        "a_wtheta",
        ca.weighted_pitch_rms_rad_s2,
        cb.weighted_pitch_rms_rad_s2,
    );
    close(
        "a_wphi",
        ca.weighted_roll_rms_rad_s2.unwrap(),
        cb.weighted_roll_rms_rad_s2.unwrap(),
    );
    close(
        "a_v",
        ca.vibration_total_value_m_s2,
        cb.vibration_total_value_m_s2,
    );
    let (ta, tb) = (a.tyre_load.as_ref().unwrap(), b.tyre_load.as_ref().unwrap());
    assert_eq!(ta.0.len(), tb.0.len(), "{at}");
    for ((name, la), (_, lb)) in ta.0.iter().zip(&tb.0) {
        close(name, la.dynamic_force_rms_n, lb.dynamic_force_rms_n);
    }
    let (sa, sb) = (
        a.suspension_travel_rms_m.as_ref().unwrap(),
        b.suspension_travel_rms_m.as_ref().unwrap(),
    );
    assert_eq!(sa.0.len(), sb.0.len(), "{at}");
    for ((name, x), (_, y)) in sa.0.iter().zip(&sb.0) {
        close(name, *x, *y);
    }
}

/// The spectra `speed_figures` hands over point by point (heave, pitch, roll PSDs).
fn spectra(model: &FrequencyModel, input: &RoadInput, speed: f64, seat: Seat) -> Vec<[f64; 3]> {
    let mut out = Vec::new();
    speed_figures(model, input, speed, seat, true, |r| {
        out.push([
            r.vertical_psd.unwrap(),
            r.pitch_psd.unwrap(),
            r.roll_psd.unwrap(),
        ]);
    });
    out
}

/// The split forms give the whole form's figures and spectra (the general path of `lines`,
/// the mirror taken away) on one to five line pairs, with and without a seat off the centre
/// line, at slow and fast speeds, for two wavinesses.
#[test]
fn the_split_forms_are_the_whole_form() {
    let cases = [
        vec![axle(1.5, 1.8, 1.0, 0.0), axle(-1.5, 1.8, 1.2, 0.0)],
        vec![
            axle(3.0, 2.05, 1.0, 40_000.0),
            axle(-1.0, 1.85, 2.0, 0.0),
            axle(-2.3, 1.85, 2.0, 0.0),
        ],
        vec![
            axle(3.0, 2.05, 1.0, 40_000.0),
            axle(-1.0, 1.85, 2.0, 0.0),
            axle(-2.3, 1.7, 2.0, 9e3),
        ],
        vec![
            axle(4.0, 2.2, 1.0, 0.0),
            axle(1.0, 2.1, 1.1, 5e3),
            axle(-2.5, 1.9, 1.8, 0.0),
            axle(-4.0, 1.8, 2.0, 0.0),
        ],
        vec![
            axle(5.0, 2.2, 1.0, 0.0),
            axle(2.0, 2.1, 1.1, 0.0),
            axle(-1.0, 2.0, 1.4, 0.0),
            axle(-2.5, 1.9, 1.8, 0.0),
            axle(-4.0, 1.8, 2.0, 0.0),
        ],
    ];
    let freqs: Vec<f64> = (0..120).map(|i| 0.3 * 1.04f64.powi(i)).collect();
    for (c, axles) in cases.into_iter().enumerate() {
        let system = vehicle(axles).system();
        let split = FrequencyModel::new(system, &freqs);
        assert!(
            split.mirror.is_some(),
            "case {c}: a vehicle on axles is its mirror image"
        );
        let mut whole = split.clone();
        whole.mirror = None;
        for waviness in [2.0, 2.6] {
            let road = Road::model(6.4e-5, waviness).unwrap();
            let input = RoadInput::new(&road, &split.system);
            let pairs = input.pairs.as_ref().map(LinePairs::len);
            assert_eq!(pairs, Some([1, 2, 3, 4, 5][c]), "case {c}: the lines pair");
            for speed in [3.0, 40.0, 90.0, 300.0] {
                for seat in [
                    Seat { x_m: 0.4, y_m: 0.0 },
                    Seat {
                        x_m: -1.2,
                        y_m: 0.5,
                    },
                ] {
                    let a = speed_figures(&split, &input, speed, seat, false, |_| {});
                    let b = speed_figures(&whole, &input, speed, seat, false, |_| {});
                    let at = format!("case {c} w {waviness} {speed} km/h {seat:?}");
                    assert_same(&a, &b, 1e-12, &at);
                    let (sa, sb) = (
                        spectra(&split, &input, speed, seat),
                        spectra(&whole, &input, speed, seat),
                    );
                    assert_eq!(sa.len(), freqs.len(), "{at}");
                    for (p, (x, y)) in sa.iter().zip(&sb).enumerate() {
                        for k in 0..3 {
                            assert!(
                                rel(x[k], y[k]) <= 1e-12,
                                "{at} point {p}: {x:?} against {y:?}"
                            );
                        }
                    }
                }
            }
        }
    }
}

/// On an equally spaced grid a vehicle on axles carries its delays' phases from point to
/// point: the figures are those of every phase found from its own frequency, at a walking
/// pace (the phases hundreds of turns) as at speed.
#[test]
fn carried_phases_are_the_direct_ones() {
    let system = vehicle(vec![
        axle(3.0, 2.05, 1.0, 40_000.0),
        axle(-1.0, 1.85, 2.0, 0.0),
        axle(-2.3, 1.7, 2.0, 9e3),
    ])
    .system();
    // The default grid, as the service makes it (0.1 to 40 Hz, 400 points, linear).
    let freqs = FrequencyGrid::default().frequencies();
    let carried = FrequencyModel::new(system, &freqs);
    let step = carried.step_hz.expect("the default grid is equally spaced");
    assert!((step - 39.9 / 399.0).abs() < 1e-15, "{step}");
    let mut direct = carried.clone();
    direct.step_hz = None;
    let road = Road::model(6.4e-5, 2.0).unwrap();
    let input = RoadInput::new(&road, &carried.system);
    for speed in [1.0, 7.0, 60.0, 250.0] {
        let seat = Seat { x_m: 0.4, y_m: 0.3 };
        let a = speed_figures(&carried, &input, speed, seat, false, |_| {});
        let b = speed_figures(&direct, &input, speed, seat, false, |_| {});
        assert_same(&a, &b, 1e-13, &format!("{speed} km/h"));
    }
    let log: Vec<f64> = (0..50).map(|i| 0.3 * 1.1f64.powi(i)).collect();
    assert_eq!(
        FrequencyModel::new(carried.system.clone(), &log).step_hz,
        None
    );
}

/// A system that is not its own mirror image takes the whole form.
#[test]
fn an_asymmetric_system_has_no_mirror() {
    let mut system = vehicle(vec![axle(1.5, 1.8, 1.0, 0.0), axle(-1.5, 1.8, 1.2, 0.0)]).system();
    assert!(super::symmetric(&system));
    system.stiffness[(3, 3)] *= 1.01;
    assert!(!super::symmetric(&system));
    let model = FrequencyModel::new(system, &[1.0, 2.0]);
    assert!(model.mirror.is_none());
}
