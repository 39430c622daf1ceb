//! Benchmarks of the numerical core (`ridespec::spectral`).
//!
//! Groups and ids (criterion writes each median to
//! `target/criterion/<group>/<function>/<parameter>/new/estimates.json`, which `bench/baseline.sh` reads):
//!
//! * `iri/track_iri/{10000,100000,1000000,2000000}` — IRI of a class-C profile at 0.05 m, 100 m segments.
//! * `welch/welch_2048/1000000` — `psd::welch` with 2048-sample segments.
//! * `welch/road_psd/{10000,100000,1000000,2000000}` — `psd::road_psd` with the default segment.
//! * `modes/modes/default` — `modes::modes` of the default vehicle's system.
//! * `response/responses/{400,4000}x{1,4}` — inertance and ride response on ISO 8608 class C
//!   (points x speeds; throughput counts frequency points times speeds).
//! * `sweep/speed_sweep/500` — a 500-speed sweep (1 to 500 km/h) of the half-car on class C,
//!   default 400-point grid; `sweep/truck_3_axles_class_c/500` the same for a 3-axle truck (9
//!   DOFs, six wheels, the isotropic road's coherence between its four wheel paths);
//!   `sweep/{half_car,truck_3_axles}_measured/500` both on a measured profile (the truck on two
//!   tracks with their cross-spectrum), for the ratio truck / half-car.
//! * `sweep/per_speed_response/500` — the same 500 speeds one `speed_response` each (the per-speed
//!   path: the dynamic stiffness solved again at every speed, spectra kept), for the ratio.
//! * `report/analyze/{10000,100000,2000000}` — the whole analysis with default options.
//!
//! Throughput is in profile samples (elements) wherever there is a profile. Every group is kept
//! short (10-20 samples, 1 s warm-up, a few seconds of measurement) so that the whole run takes a
//! few minutes on a small machine: `cargo bench --bench spectral -- --noplot`.

use criterion::{
    criterion_group, criterion_main, BenchmarkId, Criterion, SamplingMode, Throughput,
};
use ridespec::spectral::comfort::Comfort;
use ridespec::spectral::iri;
use ridespec::spectral::psd::{self, PsdOptions};
use ridespec::spectral::report::{analyze, AnalysisOptions};
use ridespec::spectral::response::{self, FrequencyGrid, Road, Speeds};
use ridespec::spectral::sweep::{self, SpeedRange};
use ridespec::spectral::synthetic::iso_profile;
use ridespec::spectral::vehicle::{modes, AxleSpec, AxleVehicle, Model, OnAxles};
use ridespec::spectral::TwoTracks;
use ridespec::spectral::{Profile, Units};
use std::hint::black_box;
use std::time::Duration;

/// Sample spacing of every benchmark profile (m).
const DX: f64 = 0.05;
/// ISO 8608 class C geometric-mean G_d(n0) (m^3) and waviness.
const GD_N0_C: f64 = 256e-6;
const WAVINESS: f64 = 2.0;
const SEED: u64 = 20_110_333;

fn profile(samples: usize) -> Vec<f64> {
    iso_profile(samples, DX, GD_N0_C, WAVINESS, SEED)
}

fn bench_iri(c: &mut Criterion) {
    let mut g = c.benchmark_group("iri");
    g.sample_size(20)
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(3));
    for samples in [10_000, 100_000, 1_000_000, 2_000_000] {
        let z = profile(samples);
        g.throughput(Throughput::Elements(samples as u64));
        g.bench_with_input(BenchmarkId::new("track_iri", samples), &z, |b, z| {
            b.iter(|| iri::track_iri(black_box(z), DX, 0.0, iri::DEFAULT_SEGMENT_M).unwrap())
        });
    }
    g.finish();
}

fn bench_welch(c: &mut Criterion) {
    let mut g = c.benchmark_group("welch");
    g.sample_size(20)
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(3));
    let z = profile(1_000_000);
    g.throughput(Throughput::Elements(z.len() as u64));
    g.bench_with_input(BenchmarkId::new("welch_2048", z.len()), &z, |b, z| {
        b.iter(|| psd::welch(black_box(z), DX, 2048))
    });
    drop(z);
    for samples in [10_000, 100_000, 1_000_000, 2_000_000] {
        let z = profile(samples);
        g.throughput(Throughput::Elements(samples as u64));
        g.bench_with_input(BenchmarkId::new("road_psd", samples), &z, |b, z| {
            b.iter(|| psd::road_psd(black_box(z), DX, &PsdOptions::default()).unwrap())
        });
    }
    g.finish();
}

fn bench_modes(c: &mut Criterion) {
    let mut g = c.benchmark_group("modes");
    g.sample_size(20)
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(2));
    let vehicle = Model::default();
    g.throughput(Throughput::Elements(1));
    g.bench_with_input(BenchmarkId::new("modes", "default"), &vehicle, |b, v| {
        b.iter(|| modes::modes(&black_box(v).system()).unwrap())
    });
    g.finish();
}

fn bench_response(c: &mut Criterion) {
    let mut g = c.benchmark_group("response");
    g.sample_size(20)
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(2));
    let vehicle = Model::default();
    let road = Road::iso_class("C").unwrap();
    for points in [400, 4000] {
        for speeds in [&[80.0][..], &[25.6, 60.0, 80.0, 120.0][..]] {
            let d = FrequencyGrid::default();
            let grid = FrequencyGrid::new(d.min_hz(), d.max_hz(), points, d.scale()).unwrap();
            let speeds = Speeds::new(speeds.to_vec()).unwrap();
            let n = speeds.kmh().len();
            g.throughput(Throughput::Elements((points * n) as u64));
            let id = BenchmarkId::new("responses", format!("{points}x{n}"));
            g.bench_with_input(id, &grid, |b, grid| {
                b.iter(|| {
                    response::responses(
                        &vehicle,
                        black_box(&speeds),
                        grid,
                        &road,
                        &Comfort::default(),
                    )
                })
            });
        }
    }
    g.finish();
}

/// A 3-axle rigid truck (front steer axle, two driven rear axles), for the sweep beside the
/// half-car's.
fn truck() -> Model {
    let axle = |x_m, track_width_m, k_s, c_s, m_u, k_t| AxleSpec {
        x_m,
        track_width_m,
        suspension_stiffness_n_m: k_s,
        suspension_damping_n_s_m: c_s,
        unsprung_mass_kg: m_u,
        tyre_stiffness_n_m: k_t,
        tyre_damping_n_s_m: 500.0,
        anti_roll_stiffness_n_m_per_rad: 1e5,
    };
    let v = AxleVehicle {
        axles: vec![
            axle(2.8, 2.05, 3e5, 1e4, 350.0, 9e5),
            axle(-1.6, 1.85, 5e5, 1.5e4, 500.0, 1.8e6),
            axle(-2.95, 1.85, 4.5e5, 1.4e4, 480.0, 1.7e6),
        ],
        body_mass_kg: 9000.0,
        pitch_inertia_kg_m2: 40_000.0,
        roll_inertia_kg_m2: 6000.0,
    };
    Model::Axles(OnAxles::new(v, "vehicle").unwrap())
}

fn bench_sweep(c: &mut Criterion) {
    let mut g = c.benchmark_group("sweep");
    g.sample_size(10)
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(3));
    let vehicle = Model::default();
    let road = Road::iso_class("C").unwrap();
    let grid = FrequencyGrid::default();
    let range = SpeedRange::new(1.0, 500.0, 1.0).unwrap();
    let speeds = range.speeds().to_vec();
    g.throughput(Throughput::Elements((speeds.len() * grid.points()) as u64));
    // The half-car and a 3-axle truck side by side, on a measured two-track profile (the truck's
    // left and right wheels on their own tracks, with their cross-spectrum) and on the model road.
    let samples = 20_000;
    let left = profile(samples);
    let right = iso_profile(samples, DX, GD_N0_C, WAVINESS, SEED + 1);
    let measured = psd::road_psd(&left, DX, &PsdOptions::default()).unwrap();
    let pair = TwoTracks::new(&left, &right, DX, &measured);
    let truck = truck();
    for (name, v, road) in [
        ("half_car_measured", &vehicle, Road::Measured(&measured)),
        ("truck_3_axles_measured", &truck, Road::TwoTracks(&pair)),
        ("speed_sweep", &vehicle, road),
        ("truck_3_axles_class_c", &truck, road),
    ] {
        g.bench_with_input(BenchmarkId::new(name, speeds.len()), &range, |b, range| {
            b.iter(|| sweep::speed_sweep(v, black_box(range), &grid, &road, &Comfort::default()))
        });
    }
    let freqs = grid.frequencies();
    g.bench_with_input(
        BenchmarkId::new("per_speed_response", speeds.len()),
        &speeds,
        |b, speeds| {
            b.iter(|| {
                black_box(speeds)
                    .iter()
                    .map(|&s| response::speed_response(&vehicle, s, &freqs, &road))
                    .collect::<Vec<_>>()
            })
        },
    );
    g.finish();
}

fn bench_report(c: &mut Criterion) {
    let mut g = c.benchmark_group("report");
    g.sample_size(10)
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(4))
        .sampling_mode(SamplingMode::Flat);
    let vehicle = Model::default();
    let options = AnalysisOptions::default();
    // Up to the service's default sample limit, 20 M (1000 km at 0.05 m).
    for samples in [10_000, 100_000, 2_000_000, 20_000_000] {
        let p = Profile::uniform(vec![profile(samples)], DX, 0.0, Units::M).unwrap();
        g.throughput(Throughput::Elements(samples as u64));
        g.bench_with_input(BenchmarkId::new("analyze", samples), &p, |b, p| {
            b.iter(|| analyze(black_box(p), &vehicle, &options).unwrap())
        });
    }
    g.finish();
}

criterion_group!(
    benches,
    bench_iri,
    bench_welch,
    bench_modes,
    bench_response,
    bench_sweep,
    bench_report
);
criterion_main!(benches);
