//! Upload parsing: the streaming text reader on profiles of 10 k to 2 M rows, in 64 KiB chunks
//! as a request body arrives; the ERD and OpenCRG (LRFI text, KRBI binary) readers on the same
//! profile through the upload reader. Throughput in bytes, so criterion reports MB/s.
//!
//! With `RIDESPEC_BENCH_CSV=<file>` it also reads that file (`parse/file/<bytes>`): bench/parse.sh
//! uses it to time ridespec and `pandas.read_csv` on the same bytes in one run.

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use ridespec::formats::upload::{UploadOptions, UploadReader};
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

/// Read `text` as the service reads a body with a `Content-Length`: its length as the size hint,
/// then 64 KiB chunks into columns.
fn read_chunked(text: &[u8]) -> ridespec::formats::Table {
    let mut r = TextReader::new(usize::MAX);
    r.size_hint(text.len());
    for chunk in text.chunks(64 * 1024) {
        r.feed(chunk).unwrap();
    }
    r.finish().unwrap()
}

/// The same profile as an ERD file: one channel in mm to 4 decimals at 0.05 m.
fn erd(rows: usize) -> Vec<u8> {
    let z = iso_profile(rows, 0.05, 256e-6, 2.0, 7);
    let mut out = format!(
        "ERDFILEV2.00\n      1, {rows:6},     -1,      1,      5,   0.05000000,     -1,\n\
         TITLE   bench\nUNITSNAMmm      \nXUNITS  m\nEND\n"
    );
    for v in &z {
        out.push_str(&format!("{:12.4}\n", v * 1e3));
    }
    out.into_bytes()
}

/// The same profile as three long sections (v = -1, 0, 1 m) of an OpenCRG file, LRFI or KRBI.
fn crg(rows: usize, binary: bool) -> Vec<u8> {
    let z = iso_profile(rows, 0.05, 256e-6, 2.0, 7);
    let mut out = format!(
        "$CT\nbench\n$ROAD_CRG\nreference_line_start_u = 0\nreference_line_end_u = {}\n\
         reference_line_increment = 0.05\nlong_section_v_right = -1\nlong_section_v_increment = 1\n\
         $KD_DEFINITION\n#:{}\nD:long section 1,m\nD:long section 2,m\nD:long section 3,m\n$\n\
         $$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$$\n",
        (rows - 1) as f64 * 0.05,
        if binary { "KRBI" } else { "LRFI" }
    )
    .into_bytes();
    let data_start = out.len();
    for v in &z {
        for s in [0.9, 1.0, 1.1] {
            if binary {
                out.extend_from_slice(&((v * s) as f32).to_be_bytes());
            } else {
                out.extend_from_slice(format!("{:10.6}", v * s).as_bytes());
            }
        }
        if !binary {
            out.push(b'\n');
        }
    }
    // Padding to whole 80-byte records of the data part (the header before it may be any length).
    while binary && (out.len() - data_start) % 80 != 0 {
        out.extend_from_slice(&f32::NAN.to_be_bytes());
    }
    out
}

/// Read any upload in 64 KiB chunks into a profile (CRG: the three sections).
fn read_upload_chunked(bytes: &[u8], opts: &UploadOptions) -> ridespec::spectral::Profile {
    let mut r = UploadReader::with_options(usize::MAX, opts.clone()).unwrap();
    for chunk in bytes.chunks(64 * 1024) {
        r.feed(chunk).unwrap();
    }
    r.finish().unwrap().profile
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
    let all = UploadOptions {
        crg_v_m: Some(vec![-1.0, 0.0, 1.0]),
        ..UploadOptions::default()
    };
    for rows in [200_000usize] {
        for (name, bytes) in [
            ("erd_64k_chunks", erd(rows)),
            ("crg_lrfi_64k_chunks", crg(rows, false)),
            ("crg_krbi_64k_chunks", crg(rows, true)),
        ] {
            g.throughput(Throughput::Bytes(bytes.len() as u64));
            g.bench_with_input(BenchmarkId::new(name, rows), &bytes, |b, bytes| {
                b.iter(|| black_box(read_upload_chunked(bytes, &all)))
            });
        }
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
