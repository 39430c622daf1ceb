//! One `POST /v1/analyses` of a text upload as the service computes it, without the HTTP: the
//! upload reader fed 64 KiB chunks with the body's length as its size hint, the request's inputs,
//! the report on one thread (as under load, no spare worker) and its JSON. Prints the time of each
//! part (medians over the repeats): the driver for profiling a request with perf or callgrind
//! (`valgrind --tool=callgrind target/release/examples/request_cpu FILE 20`).
//!
//! Usage: request_cpu FILE [REPEATS]

use ridespec::formats::upload::UploadReader;
use ridespec::request::{AnalysisInputs, QueryOptions};
use ridespec::summary::{self, Include};
use std::time::Instant;

const MAX_SAMPLES: usize = 20_000_000;

fn main() {
    let mut args = std::env::args().skip(1);
    let path = args.next().expect("usage: request_cpu FILE [REPEATS]");
    let repeats: usize = args.next().map_or(1, |r| r.parse().expect("REPEATS"));
    let body = std::fs::read(&path).expect("readable file");
    let query = QueryOptions::default();
    let mut times: Vec<[f64; 4]> = Vec::with_capacity(repeats);
    let mut bytes = 0;
    for _ in 0..repeats {
        let t0 = Instant::now();
        let mut reader = UploadReader::with_options(MAX_SAMPLES, query.upload_options()).unwrap();
        reader.size_hint(body.len());
        for chunk in body.chunks(64 * 1024) {
            reader.feed(chunk).unwrap();
        }
        let t1 = Instant::now();
        let mut inputs = AnalysisInputs::from_upload(reader, None, &query, MAX_SAMPLES).unwrap();
        inputs.options.two_threads = false;
        let t2 = Instant::now();
        let report = inputs.analyze().unwrap();
        let t3 = Instant::now();
        let json = summary::to_json(&report, &Include::default()).unwrap();
        let t4 = Instant::now();
        bytes = json.len();
        let ms = |a: Instant, b: Instant| (b - a).as_secs_f64() * 1e3;
        times.push([ms(t0, t1), ms(t1, t2), ms(t2, t3), ms(t3, t4)]);
    }
    let median = |k: usize| {
        let mut v: Vec<f64> = times.iter().map(|t| t[k]).collect();
        v.sort_by(f64::total_cmp);
        v[v.len() / 2]
    };
    let [read, inputs, analysis, json] = [0, 1, 2, 3].map(median);
    println!(
        "{repeats} repeats, {bytes} bytes of JSON; medians (ms): read {read:.3}, inputs {inputs:.3}, \
         analysis {analysis:.3}, json {json:.3}, total {:.3}",
        read + inputs + analysis + json
    );
}
