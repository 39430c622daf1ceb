//! Arbitrary bytes through the literal-only gzip coder ([`gzip::gzip`]) and back through
//! flate2's decoder (miniz_oxide's inflate, which checks the trailer's CRC-32 and length).
//!
//! Asserted: no panic; the member decodes, to exactly the bytes given; it is never longer than
//! the bytes stored (plus gzip's 18 bytes, 5 a stored block of 65 535 and one block's code).
//! Then the same bytes with a part of them (chosen by the first two bytes) as a kept text, its
//! blocks coded apart ([`gzip::kept_blocks`]) and copied in ([`gzip::gzip_with_kept`]): one
//! member that decodes to the bytes given.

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
    if let [a, b, ..] = *data {
        let cut = |x: u8| usize::from(x) * data.len() / 256;
        let (i, j) = (cut(a).min(cut(b)), cut(a).max(cut(b)));
        let text = gzip::kept_blocks(&data[i..j]);
        let member = gzip::gzip_with_kept(data, &[(i, j - i, &text[..])]);
        let mut decoder = flate2::read::GzDecoder::new(&member[..]);
        let mut back = Vec::new();
        decoder.read_to_end(&mut back).expect("the member with a kept text decodes");
        assert!(back == data, "other bytes once decoded, with a kept text");
        assert!(decoder.into_inner().is_empty(), "one member");
    }
});
