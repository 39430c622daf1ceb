//! Read a delimited-text file as the service reads a body (its length as the size hint, 64 KiB
//! chunks into `TextReader`) and
//! print the rows, a checksum of the bits and the time: the driver for profiling the reader with callgrind
//! (`valgrind --tool=callgrind target/release/examples/read_csv FILE`), and a quick check that a
//! change to the reader gives the same numbers.
//!
//! Usage: read_csv FILE [REPEATS]

use ridespec::formats::TextReader;

fn main() {
    let mut args = std::env::args().skip(1);
    let path = args.next().expect("usage: read_csv FILE [REPEATS]");
    let repeats: usize = args.next().map_or(1, |r| r.parse().expect("REPEATS"));
    let text = std::fs::read(&path).expect("readable file");
    for _ in 0..repeats {
        let t = std::time::Instant::now();
        let mut r = TextReader::new(usize::MAX);
        r.size_hint(text.len());
        for chunk in text.chunks(64 * 1024) {
            r.feed(chunk).expect("readable upload");
        }
        let table = r.finish().expect("readable upload");
        let elapsed = t.elapsed();
        let sum = table
            .columns
            .iter()
            .flatten()
            .fold(0u64, |h, v| h.rotate_left(5) ^ v.to_bits());
        println!(
            "{} columns x {} rows, bits checksum {sum:016x}, {:.1} ms",
            table.columns.len(),
            table.columns[0].len(),
            elapsed.as_secs_f64() * 1e3
        );
    }
}
