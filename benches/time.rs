//! Benchmarks of the time domain (`ridespec::spectral::time`).
//!
//! * `time/halfcar_states/2000000` — the half-car (barbosa-2011, tyre damping 250 N s/m) driven
//!   at 72 km/h over a 2 M-sample class C profile at 0.25 m: the exact step
//!   x <- Phi x + G_k u_k + G_{k+1} u_{k+1} (8 states, 2 wheels) at every sample. Throughput in
//!   samples; the target is 30 M samples/s per core.
//! * `time/halfcar_run/2000000` — the same steps through `Discrete::run`, each wheel's input
//!   interpolated from the road as it is needed and nothing stored (what a drive simulates).
//! * `time/halfcar_simulate/2000000` — the same with four output series (body heave and pitch
//!   accelerations, both tyre forces).
//! * `time/halfcar_drive/2000000` — what an analysis's `time_domain` runs at one speed: the same
//!   drive with the seat weighted by Wk and the pitch by We (filters, ISO 2631-1 figures and
//!   peaks, sample by sample) and both wheels' total force and contact-loss intervals, on one
//!   thread (`halfcar_drive_pipelined`: the simulation and the rest on two).
//! * `time/wk_figures/2000000` — a 2 M-sample record at 1 kHz weighted by Wk, with its ISO 2631-1
//!   figures (a_w, both MTVV, VDV, crest factor).
//!
//! `cargo bench --bench time -- --noplot`.

use criterion::{criterion_group, criterion_main, Criterion, SamplingMode, Throughput};
use ridespec::spectral::halfcar;
use ridespec::spectral::ride::Seat;
use ridespec::spectral::synthetic::iso_profile;
use ridespec::spectral::time::drive::{drive, TimeDomainOptions, TimeRoad};
use ridespec::spectral::time::simulate::{wheel_inputs, LinearModel, Output};
use ridespec::spectral::time::{figures, Filter, WeightingName};
use std::hint::black_box;
use std::time::Duration;

const SAMPLES: usize = 2_000_000;
const DX: f64 = 0.25;

fn half_car_system() -> ridespec::spectral::vehicle::System {
    let mut v = halfcar::barbosa_2011();
    v.front.tyre_damping_n_s_m = 250.0;
    v.rear.tyre_damping_n_s_m = 250.0;
    halfcar::HalfCar::new(v, "vehicle")
        .expect("the default preset")
        .system()
}

fn half_car() -> LinearModel {
    LinearModel::of(&half_car_system()).expect("a valid model")
}

fn bench_time(c: &mut Criterion) {
    let road = iso_profile(SAMPLES, DX, 256e-6, 2.0, 7);
    let model = half_car();
    let inputs = wheel_inputs(&[&road], DX, &[0, 0], &[0.0, 2.4]).expect("inputs");
    let d = model.discretise(DX / 20.0).expect("a step");
    let mut g = c.benchmark_group("time");
    g.sampling_mode(SamplingMode::Flat)
        .sample_size(10)
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(4))
        .throughput(Throughput::Elements(SAMPLES as u64));
    g.bench_function("halfcar_states/2000000", |b| {
        b.iter(|| black_box(d.states(black_box(&inputs))))
    });
    g.bench_function("halfcar_run/2000000", |b| {
        b.iter(|| {
            let mut sum = 0.0;
            d.run(
                SAMPLES,
                |k, u| {
                    u[0] = inputs[0][k];
                    u[1] = inputs[1][k];
                },
                |_, v| sum += v[0],
            );
            black_box(sum)
        })
    });
    let outputs = [
        Output::Acceleration(0),
        Output::Acceleration(1),
        Output::TyreForce(0),
        Output::TyreForce(1),
    ];
    g.bench_function("halfcar_simulate/2000000", |b| {
        b.iter(|| black_box(d.simulate(black_box(&inputs), &outputs).expect("runs")))
    });
    let system = half_car_system();
    let tracks = vec![road.clone()];
    let at = TimeRoad {
        tracks: &tracks,
        dx_m: DX,
        start_m: 0.0,
    };
    // 72 km/h on 0.25 m: 80 samples a second, one step per sample.
    for (id, pipelined) in [
        ("halfcar_drive/2000000", false),
        ("halfcar_drive_pipelined/2000000", true),
    ] {
        g.bench_function(id, |b| {
            b.iter(|| {
                let options = TimeDomainOptions::default();
                let run = drive(&system, at, 72.0, Seat::default(), &options, pipelined);
                black_box(run.expect("runs"))
            })
        });
    }
    let record: Vec<f64> = road.iter().map(|z| z * 1e3).collect();
    g.bench_function("wk_figures/2000000", |b| {
        b.iter(|| {
            let mut f = Filter::new(WeightingName::Wk, 1000.0).expect("a rate");
            let a = f.apply(black_box(&record));
            black_box(figures(&a, 1e-3))
        })
    });
    g.finish();
}

criterion_group!(benches, bench_time);
criterion_main!(benches);
