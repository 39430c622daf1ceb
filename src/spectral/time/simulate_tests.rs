//! The simulation against scipy (tests/fixtures/time.json, scripts/gen_time_fixtures.py):
//! scipy.linalg.expm, and scipy.signal.lsim (interp=True) of the half-car and of a 3-axle 2D
//! vehicle with tyre damping over a random road with wheel delays.

use super::simulate::{wheel_inputs, LinearModel, Output, Wheel};
use crate::spectral::halfcar;
use nalgebra::DMatrix;
use serde_json::Value;

fn fixture() -> Value {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/fixtures/time.json");
    serde_json::from_slice(&std::fs::read(path).expect("tests/fixtures/time.json")).unwrap()
}

fn matrix(v: &Value) -> Vec<Vec<f64>> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|r| {
            r.as_array()
                .unwrap()
                .iter()
                .map(|x| x.as_f64().unwrap())
                .collect()
        })
        .collect()
}

fn flat(rows: &[Vec<f64>]) -> Vec<f64> {
    rows.iter().flatten().copied().collect()
}

#[test]
fn the_matrix_exponential_matches_scipy() {
    let f = fixture();
    for case in f["expm"].as_array().unwrap() {
        let a = matrix(&case["a"]);
        let want = matrix(&case["expm"]);
        let n = a.len();
        let got = DMatrix::from_row_slice(n, n, &flat(&a)).exp();
        let scale = flat(&want).iter().fold(0.0f64, |m, v| m.max(v.abs()));
        for i in 0..n {
            for j in 0..n {
                let err = (got[(i, j)] - want[i][j]).abs() / scale;
                assert!(
                    err <= 1e-12,
                    "{}: ({i}, {j}) {} against {} ({err:e} of the largest entry)",
                    case["name"],
                    got[(i, j)],
                    want[i][j]
                );
            }
        }
    }
}

fn rms(x: &[f64]) -> f64 {
    (x.iter().map(|v| v * v).sum::<f64>() / x.len() as f64).sqrt()
}

/// Simulate the fixture's model on its road and compare every series with lsim's to 1e-6 of
/// the series' RMS.
fn check_against_lsim(case: &Value, model: &LinearModel) {
    let n = model.dofs();
    let nw = model.wheels().len();
    let road: Vec<f64> = case["road_m"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect();
    let dx = case["dx_m"].as_f64().unwrap();
    let speed = case["speed_m_s"].as_f64().unwrap();
    let delays: Vec<f64> = case["delays_m"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect();
    let inputs = wheel_inputs(&[&road], dx, &vec![0; nw], &delays).unwrap();
    let d = model.discretise(dx / speed).unwrap();
    let mut outputs: Vec<Output> = (0..n).map(Output::Displacement).collect();
    outputs.extend((0..n).map(Output::Acceleration));
    outputs.extend((0..nw).map(Output::TyreForce));
    let got = d.simulate(&inputs, &outputs).unwrap();
    let want: Vec<Vec<f64>> = [
        matrix(&case["displacement"]),
        matrix(&case["acceleration"]),
        matrix(&case["tyre_force_n"]),
    ]
    .concat();
    assert_eq!(got.len(), want.len());
    for (o, (g, w)) in outputs.iter().zip(got.iter().zip(&want)) {
        assert_eq!(g.len(), w.len());
        let tol = 1e-6 * rms(w);
        let worst = g
            .iter()
            .zip(w)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        eprintln!(
            "{}: {o:?} largest error {:.2e} of the RMS",
            case["name"],
            worst / rms(w)
        );
        assert!(
            worst <= tol,
            "{}: {o:?} off by {worst:e} against lsim (allowed {tol:e}, 1e-6 of the RMS)",
            case["name"]
        );
    }
    // The states alone (the bench's loop) are the same displacements.
    let states = d.states(&inputs);
    for k in [1, road.len() / 2, road.len() - 1] {
        for i in 0..n {
            assert!((states[k * 2 * n + i] - got[i][k]).abs() <= 1e-12 * rms(&want[i]).max(1e-300));
        }
    }
}

#[test]
fn the_half_car_matches_lsim_with_tyre_damping() {
    let f = fixture();
    let case = &f["half_car"];
    let ct = case["tyre_damping_n_s_m"].as_f64().unwrap();
    let mut v = halfcar::barbosa_2011();
    v.front.tyre_damping_n_s_m = ct;
    v.rear.tyre_damping_n_s_m = ct;
    let system = halfcar::HalfCar::new(v, "vehicle").unwrap().system();
    // The half-car's system is the fixture's (the Hessians of SPEC §1.5's energies in numpy).
    for (name, theirs) in [("M", &case["m"]), ("C", &case["c"]), ("K", &case["k"])] {
        let theirs = matrix(theirs);
        for (i, row) in theirs.iter().enumerate().take(4) {
            for (j, &want) in row.iter().enumerate().take(4) {
                let ours = match name {
                    "M" if i == j => system.mass[i],
                    "M" => 0.0,
                    "C" => system.damping[(i, j)],
                    _ => system.stiffness[(i, j)],
                };
                assert!(
                    (ours - want).abs() <= 1e-9 * want.abs().max(1.0),
                    "{name}[{i}][{j}]"
                );
            }
        }
    }
    let model = LinearModel::of(&system).unwrap();
    check_against_lsim(case, &model);
}

#[test]
fn a_three_axle_vehicle_matches_lsim_with_tyre_damping() {
    let f = fixture();
    let case = &f["three_axle"];
    let wheels: Vec<Wheel> = case["wheels"]
        .as_array()
        .unwrap()
        .iter()
        .map(|w| Wheel {
            dof: w["dof"].as_u64().unwrap() as usize,
            tyre_stiffness_n_m: w["k_t"].as_f64().unwrap(),
            tyre_damping_n_s_m: w["c_t"].as_f64().unwrap(),
        })
        .collect();
    let model = LinearModel::new(
        &flat(&matrix(&case["m"])),
        &flat(&matrix(&case["c"])),
        &flat(&matrix(&case["k"])),
        &wheels,
    )
    .unwrap();
    check_against_lsim(case, &model);
}

#[test]
fn wheel_inputs_lead_in_level_and_interpolate() {
    let z = [5.0, 6.0, 8.0, 7.0];
    let u = wheel_inputs(&[&z], 0.5, &[0, 0], &[0.0, 0.75]).unwrap();
    assert_eq!(u[0], vec![0.0, 1.0, 3.0, 2.0]);
    // 0.75 m behind = 1.5 samples: level until the profile starts, then halfway between samples.
    assert_eq!(u[1], vec![0.0, 0.0, 0.5, 2.0]);
    assert_eq!(
        wheel_inputs(&[&z], 0.5, &[1], &[0.0]).unwrap_err().field,
        "track[0]"
    );
    assert_eq!(
        wheel_inputs(&[&z], 0.5, &[0], &[-1.0]).unwrap_err().field,
        "delays_m[0]"
    );
    assert_eq!(
        wheel_inputs(&[&z], 0.0, &[0], &[0.0]).unwrap_err().field,
        "dx_m"
    );
}

#[test]
fn bad_models_are_refused_by_name() {
    let w = [Wheel {
        dof: 1,
        tyre_stiffness_n_m: 1.0,
        tyre_damping_n_s_m: 0.0,
    }];
    let eye = [1.0, 0.0, 0.0, 1.0];
    assert_eq!(
        LinearModel::new(&[1.0, 0.0, 0.0], &eye, &eye, &w)
            .unwrap_err()
            .field,
        "model.mass"
    );
    assert_eq!(
        LinearModel::new(&[0.0; 4], &eye, &eye, &w)
            .unwrap_err()
            .field,
        "model.mass"
    );
    assert_eq!(
        LinearModel::new(&eye, &[1.0], &eye, &w).unwrap_err().field,
        "model.damping"
    );
    let far = [Wheel { dof: 2, ..w[0] }];
    assert_eq!(
        LinearModel::new(&eye, &eye, &eye, &far).unwrap_err().field,
        "wheels[0].dof"
    );
    let m = LinearModel::new(&eye, &eye, &eye, &w).unwrap();
    assert_eq!(m.discretise(f64::NAN).unwrap_err().field, "dt_s");
    let d = m.discretise(0.01).unwrap();
    assert_eq!(
        d.simulate(&[vec![0.0; 3]], &[Output::TyreForce(1)])
            .unwrap_err()
            .field,
        "outputs[0]"
    );
    assert_eq!(d.simulate(&[], &[]).unwrap_err().field, "inputs");
}
