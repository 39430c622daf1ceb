//! Arbitrary bytes through the literal-only gzip coder ([`gzip::gzip`]) and back through
//! flate2's decoder (miniz_oxide's inflate, which checks the trailer's CRC-32 and length).
//!
//! Asserted: no panic; the member decodes, to exactly the bytes given; it is never longer than
//! the bytes stored (plus gzip's 18 bytes, 5 a stored block of 65 535 and one block's code).

#![no_main]

use libfuzzer_sys::fuzz_target;
use ridespec::http::compress::gzip;
use std::io::Read;

fuzz_target!(|data: &[u8]| {
    let coded = gzip::gzip(data);
    let mut back = Vec::new();
    flate2::read::GzDecoder::new(&coded[..])
        .read_to_end(&mut back)
        .expect("the member decodes");
    assert!(back == data, "other bytes once decoded");
    let blocks = data.len().div_ceil(gzip::BLOCK_BYTES).max(1);
    assert!(coded.len() <= data.len() + 18 + 6 * blocks + 5 * data.len().div_ceil(65_535));
});
