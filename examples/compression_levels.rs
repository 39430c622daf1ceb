//! Ratio against CPU of each coding's levels on the answers given as files (the service's
//! answers saved by bench/compression_levels.sh): for each file, coding and level, the compressed
//! size, the ratio to the plain bytes and the mean CPU time of one compression (the thread's own
//! CPU time, so a busy machine preempting it does not count). The table of docs/compression.md is this program's output.
//!
//! `cargo run --release --example compression_levels -- FILE...`

use std::io::Write;
use std::time::Duration;

const REPEATS: u32 = 5;
const MIN_CPU: Duration = Duration::from_millis(400);

fn gzip(body: &[u8], level: u32) -> Vec<u8> {
    let mut e = flate2::write::GzEncoder::new(Vec::new(), flate2::Compression::new(level));
    e.write_all(body).unwrap();
    e.finish().unwrap()
}

fn brotli(body: &[u8], quality: u32) -> Vec<u8> {
    let mut out = Vec::new();
    {
        let mut w = brotli::CompressorWriter::new(&mut out, 64 * 1024, quality, 22);
        w.write_all(body).unwrap();
        w.flush().unwrap();
    }
    out
}

fn zstd(body: &[u8], level: i32) -> Vec<u8> {
    zstd::bulk::compress(body, level).unwrap()
}

/// zstd with its context made once and kept for every compression (as the service does, one
/// a worker thread), its hash table the service's size, and its literals Huffman-coded whatever the level: zstd's fast (negative)
/// levels otherwise store them as they are, and the report's digits are mostly literals.
fn zstd_huffman(body: &[u8], level: i32) -> Vec<u8> {
    use std::cell::RefCell;
    use zstd::zstd_safe::{CParameter, ParamSwitch};
    thread_local! {
        static CONTEXTS: RefCell<Vec<(i32, zstd::bulk::Compressor<'static>)>> =
            const { RefCell::new(Vec::new()) };
    }
    CONTEXTS.with_borrow_mut(|contexts| {
        if !contexts.iter().any(|(l, _)| *l == level) {
            let mut c = zstd::bulk::Compressor::new(level).unwrap();
            c.set_parameter(CParameter::LiteralCompressionMode(ParamSwitch::Enable))
                .unwrap();
            // The service's table size, or ZSTD_HASH_LOG's (0: zstd's choice for the size).
            let hash_log = std::env::var("ZSTD_HASH_LOG")
                .map_or(ridespec::http::compress::ZSTD_HASH_LOG, |h| {
                    h.parse().expect("ZSTD_HASH_LOG: a number")
                });
            if hash_log > 0 {
                c.set_parameter(CParameter::HashLog(hash_log)).unwrap();
            }
            contexts.push((level, c));
        }
        let (_, c) = contexts.iter_mut().find(|(l, _)| *l == level).unwrap();
        c.compress(body).unwrap()
    })
}

/// CPU time this thread has run (Linux: the first field of /proc/thread-self/schedstat, in ns):
/// CPU, not wall time, so that other work on the machine preempting this thread does not count.
fn thread_cpu() -> Duration {
    let s = std::fs::read_to_string("/proc/thread-self/schedstat").expect("Linux schedstat");
    let ns: u64 = s.split_whitespace().next().unwrap().parse().unwrap();
    Duration::from_nanos(ns)
}

/// The compressed bytes and the mean CPU time of one compression, over at least `REPEATS` and
/// at least `MIN_CPU` of CPU (the scheduler counts a thread's time in ticks of a few ms).
fn measure(f: &dyn Fn() -> Vec<u8>) -> (Vec<u8>, Duration) {
    let out = f();
    let start = thread_cpu();
    let mut n = 0u32;
    while n < REPEATS || thread_cpu() - start < MIN_CPU {
        std::hint::black_box(f());
        n += 1;
    }
    (out, (thread_cpu() - start) / n)
}

fn main() {
    let files: Vec<String> = std::env::args().skip(1).collect();
    if files.is_empty() {
        eprintln!("usage: compression_levels FILE...");
        std::process::exit(2);
    }
    println!("| answer | coding | level | bytes | ratio | CPU ms per answer | MB/s of CPU |");
    println!("| --- | --- | ---: | ---: | ---: | ---: | ---: |");
    for file in &files {
        let body = std::fs::read(file).unwrap_or_else(|e| panic!("{file}: {e}"));
        let name = std::path::Path::new(file)
            .file_name()
            .unwrap()
            .to_string_lossy()
            .into_owned();
        println!("| {name} | identity | - | {} | 1.00 | 0 | - |", body.len());
        type Codec<'a> = (&'a str, Vec<i32>, &'a dyn Fn(&[u8], i32) -> Vec<u8>);
        // zstd's negative levels are its fast ones (`--fast=N`): shorter match searches, and
        // literals left uncompressed when Huffman coding them does not pay.
        let codecs: [Codec; 5] = [
            (
                "zstd",
                vec![-7, -5, -4, -3, -2, -1, 1, 2, 3, 4, 6, 9, 12, 19],
                &zstd,
            ),
            (
                "zstd, Huffman literals, context kept",
                vec![
                    -1000, -200, -100, -50, -30, -20, -15, -10, -7, -5, -3, -1, 1, 2,
                ],
                &zstd_huffman,
            ),
            ("br", vec![0, 1, 2, 3, 4, 5, 6, 9, 11], &|b, l| {
                brotli(b, l as u32)
            }),
            ("gzip", vec![1, 2, 3, 4, 6, 9], &|b, l| gzip(b, l as u32)),
            // The service's literal-only deflate (no level: one Huffman code per block).
            ("gzip, literals only (ridespec)", vec![0], &|b, _| {
                ridespec::http::compress::gzip::gzip(b)
            }),
        ];
        for (coding, levels, f) in codecs {
            for level in levels {
                let (out, t) = measure(&|| f(&body, level));
                let ms = t.as_secs_f64() * 1e3;
                println!(
                    "| {name} | {coding} | {level} | {} | {:.2} | {ms:.2} | {:.0} |",
                    out.len(),
                    body.len() as f64 / out.len() as f64,
                    body.len() as f64 / 1e6 / t.as_secs_f64()
                );
            }
        }
    }
}
