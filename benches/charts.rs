//! A chart against the JSON analysis of the same input, in one criterion group so that their
//! ratio comes from the same run (the machine is shared: quote ratios, not times).
//!
//! The input is `examples/profiles/sorel_profile_1.txt` (544 m at 0.25 m, 2177 samples) with the
//! default options, read as the service reads an upload (the upload reader, 64 KiB chunks,
//! then [`AnalysisInputs::from_upload`]). Ids, in group `charts`:
//!
//! * `json` — upload, analysis, the report as JSON: what `POST /v1/analyses` computes.
//! * `psd_chart`, `acceleration_chart` — upload, analysis, the chart as SVG: what
//!   `POST /v1/charts/{psd,acceleration}` computes.
//!
//!   These three are paired: each iteration computes all three in turn, criterion times its
//!   own, and every iteration's three times are kept: `paired.txt` (and stderr) gives their
//!   medians, 10th percentiles and the median of chart / JSON taken iteration by iteration,
//!   each pair a few milliseconds apart under the same load of a shared machine (criterion's
//!   medians of the three come from different seconds, and move apart when the load does).
//! * `report_to_json`, `report_to_psd_svg`, `report_to_acceleration_svg` — the writing alone,
//!   from a report made once, to show where the difference is.
//!
//! `cargo bench --bench charts -- --noplot` (about a minute).

use criterion::{criterion_group, criterion_main, Criterion, SamplingMode};
use ridespec::charts::{self, ChartKind};
use ridespec::formats::upload::UploadReader;
use ridespec::request::{AnalysisInputs, QueryOptions};
use ridespec::spectral::Report;
use std::hint::black_box;
use std::time::{Duration, Instant};

const SOURCE: &str = "sorel_profile_1.txt";
const MAX_SAMPLES: usize = 20_000_000;

fn upload() -> Vec<u8> {
    let path = format!("{}/examples/profiles/{SOURCE}", env!("CARGO_MANIFEST_DIR"));
    std::fs::read(path).unwrap()
}

/// The report of `bytes`, through the one request path as the HTTP handlers take it.
fn report(bytes: &[u8]) -> Report {
    let query = QueryOptions::default();
    let mut reader = UploadReader::with_options(MAX_SAMPLES, query.upload_options()).unwrap();
    for chunk in bytes.chunks(64 * 1024) {
        reader.feed(chunk).unwrap();
    }
    AnalysisInputs::from_upload(reader, None, &query, MAX_SAMPLES)
        .unwrap()
        .analyze()
        .unwrap()
}

/// One of the compared answers of `bytes`, from the upload on.
fn answer(which: usize, bytes: &[u8]) -> usize {
    match which {
        0 => serde_json::to_vec(&report(bytes)).unwrap().len(),
        1 => charts::chart(ChartKind::Psd, &report(bytes), SOURCE)
            .unwrap()
            .svg
            .len(),
        _ => charts::chart(ChartKind::Acceleration, &report(bytes), SOURCE)
            .unwrap()
            .svg
            .len(),
    }
}

fn bench_charts(c: &mut Criterion) {
    let bytes = upload();
    let mut g = c.benchmark_group("charts");
    g.sample_size(50)
        .warm_up_time(Duration::from_secs(2))
        .measurement_time(Duration::from_secs(8))
        .sampling_mode(SamplingMode::Flat);
    // Paired: every iteration computes all three answers, in turn, and times only its own for
    // criterion; it records all three, so that their ratio is taken iteration by iteration
    // (`paired` below), each pair a few milliseconds apart under the same load.
    let paired = std::cell::RefCell::new(Vec::<[f64; 3]>::new());
    for (which, id) in ["json", "psd_chart", "acceleration_chart"]
        .iter()
        .enumerate()
    {
        g.bench_function(*id, |b| {
            b.iter_custom(|iters| {
                let mut own = Duration::ZERO;
                for i in 0..iters {
                    let mut times = [0.0; 3];
                    for k in 0..3 {
                        let other = (which + k + i as usize) % 3;
                        let t = Instant::now();
                        black_box(answer(other, black_box(&bytes)));
                        let took = t.elapsed();
                        times[other] = took.as_secs_f64();
                        if other == which {
                            own += took;
                        }
                    }
                    paired.borrow_mut().push(times);
                }
                own
            })
        });
    }
    report_pairs(&paired.borrow());
    let made = report(&bytes);
    g.bench_function("report_to_json", |b| {
        b.iter(|| serde_json::to_vec(black_box(&made)).unwrap())
    });
    for (id, kind) in [
        ("report_to_psd_svg", ChartKind::Psd),
        ("report_to_acceleration_svg", ChartKind::Acceleration),
    ] {
        g.bench_function(id, |b| {
            b.iter(|| charts::chart(kind, black_box(&made), SOURCE).unwrap().svg)
        });
    }
    g.finish();
}

/// The paired iterations' medians (and 10th percentiles, the least disturbed) and the median of
/// each chart's time over the JSON's in the same iteration; printed and written to
/// `target/criterion/charts/paired.txt`.
fn report_pairs(times: &[[f64; 3]]) {
    if times.is_empty() {
        return;
    }
    let quantile = |mut v: Vec<f64>, q: f64| {
        v.sort_by(f64::total_cmp);
        v[((v.len() - 1) as f64 * q).round() as usize]
    };
    let column = |k: usize| times.iter().map(|t| t[k]).collect::<Vec<_>>();
    let ratio = |k: usize| times.iter().map(|t| t[k] / t[0]).collect::<Vec<_>>();
    let mut out = format!("paired iterations: {}\n", times.len());
    for (k, name) in ["json", "psd_chart", "acceleration_chart"]
        .iter()
        .enumerate()
    {
        out += &format!(
            "{name:<20} median {:8.1} us   p10 {:8.1} us",
            quantile(column(k), 0.5) * 1e6,
            quantile(column(k), 0.1) * 1e6
        );
        if k > 0 {
            out += &format!("   / json: median {:.2}x", quantile(ratio(k), 0.5));
        }
        out += "\n";
    }
    eprint!("{out}");
    let dir = format!("{}/target/criterion/charts", env!("CARGO_MANIFEST_DIR"));
    if std::fs::create_dir_all(&dir).is_ok() {
        let _ = std::fs::write(format!("{dir}/paired.txt"), out);
    }
}

criterion_group!(benches, bench_charts);
criterion_main!(benches);
