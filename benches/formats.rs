//! Upload parsing: the streaming text reader on profiles of 10 k to 2 M rows, in 64 KiB chunks
//! as a request body arrives. Throughput in bytes, so criterion reports MB/s.
//!
//! With `RIDESPEC_BENCH_CSV=<file>` it also reads that file (`parse/file/<bytes>`): bench/parse.sh
//! uses it to time ridespec and `pandas.read_csv` on the same bytes in one run.

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use ridespec::formats::TextReader;
use ridespec::spectral::synthetic::iso_profile;
use std::hint::black_box;

/// `station,elevation` rows as a profiler exports them (mm to 4 decimals).
fn csv(rows: usize) -> Vec<u8> {
    let z = iso_profile(rows, 0.05, 256e-6, 2.0, 7);
    let mut out = String::with_capacity(rows * 20);
    out.push_str("station_m,elevation_mm\n");
    for (i, v) in z.iter().enumerate() {
        out.push_str(&format!("{:.2},{:.4}\n", i as f64 * 0.05, v * 1e3));
    }
    out.into_bytes()
}

/// Read `text` as the service reads a body: 64 KiB chunks into columns.
fn read_chunked(text: &[u8]) -> ridespec::formats::Table {
    let mut r = TextReader::new(usize::MAX);
    for chunk in text.chunks(64 * 1024) {
        r.feed(chunk).unwrap();
    }
    r.finish().unwrap()
}

fn parse(c: &mut Criterion) {
    let mut g = c.benchmark_group("parse");
    g.sample_size(10);
    for rows in [10_000usize, 200_000, 2_000_000] {
        let text = csv(rows);
        g.throughput(Throughput::Bytes(text.len() as u64));
        g.bench_with_input(
            BenchmarkId::new("csv_64k_chunks", rows),
            &text,
            |b, text| b.iter(|| black_box(read_chunked(text))),
        );
    }
    if let Some(path) = std::env::var_os("RIDESPEC_BENCH_CSV") {
        let text = std::fs::read(&path).expect("RIDESPEC_BENCH_CSV is readable");
        g.throughput(Throughput::Bytes(text.len() as u64));
        g.bench_with_input(BenchmarkId::new("file", text.len()), &text, |b, text| {
            b.iter(|| black_box(read_chunked(text)))
        });
    }
    g.finish();
}

criterion_group!(benches, parse);
criterion_main!(benches);
