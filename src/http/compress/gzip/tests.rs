use super::*;
use std::io::Read;

/// `body` through the encoder and back through flate2's decoder (miniz_oxide's inflate, which
/// also checks the trailer's CRC-32 and length).
fn round_trip(body: &[u8]) -> Vec<u8> {
    let coded = gzip(body);
    let mut back = Vec::new();
    flate2::read::GzDecoder::new(&coded[..])
        .read_to_end(&mut back)
        .unwrap_or_else(|e| panic!("{} bytes: {e}", body.len()));
    assert_eq!(back.len(), body.len());
    assert!(back == body, "{} bytes decode to other bytes", body.len());
    coded
}

/// A deterministic generator (SplitMix64), so that a failure names its input.
fn bytes(seed: u64, len: usize, alphabet: &[u8]) -> Vec<u8> {
    let mut s = seed;
    (0..len)
        .map(|_| {
            s = s.wrapping_add(0x9e37_79b9_7f4a_7c15);
            let mut z = s;
            z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
            alphabet[((z ^ (z >> 31)) % alphabet.len() as u64) as usize]
        })
        .collect()
}

#[test]
fn every_kind_of_body_decodes_to_itself() {
    let all: Vec<u8> = (0..=255).collect();
    let digits = b"0123456789.,-e[]";
    let cases: Vec<Vec<u8>> = vec![
        Vec::new(),
        vec![b'x'],
        vec![0; 3],
        vec![b'a'; 100_000],
        all.clone(),
        bytes(1, 1000, &all),
        // Random bytes: stored blocks, across the 65 535-byte limit of one.
        bytes(2, 200_000, &all),
        bytes(3, BLOCK_BYTES, digits),
        bytes(4, BLOCK_BYTES + 1, digits),
        bytes(5, 3 * BLOCK_BYTES - 1, digits),
        bytes(6, 70_000, b"ab"),
        std::fs::read(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/tests/golden/cli-analyze.json"
        ))
        .unwrap(),
    ];
    for body in &cases {
        round_trip(body);
    }
    // Every length across a block's end and the three-byte steps of the literal loop.
    let text = bytes(7, BLOCK_BYTES + 8, digits);
    for len in (0..40).chain(BLOCK_BYTES - 8..BLOCK_BYTES + 8) {
        round_trip(&text[..len]);
    }
}

/// Frequencies doubling from one symbol to the next make the optimal code as deep as there are
/// symbols (each merge takes the tree so far and the next symbol): 19 symbols and the end of
/// block want 19 bits, past deflate's 15, and the limit must still give a complete code.
#[test]
fn codes_deeper_than_fifteen_bits_are_limited_and_still_decode() {
    let mut body = Vec::new();
    for sym in 0..19u8 {
        body.extend(std::iter::repeat_n(b'A' + sym, 1 << sym));
    }
    let mut freq = [0u32; 257];
    for &x in &body {
        freq[usize::from(x)] += 1;
    }
    freq[END_OF_BLOCK] = 1;
    let mut unlimited = [0u8; 257];
    code_lengths(&freq, 32, &mut unlimited);
    assert_eq!(unlimited.iter().copied().max(), Some(19));
    let mut limited = [0u8; 257];
    code_lengths(&freq, MAX_BITS, &mut limited);
    assert_eq!(limited.iter().copied().max(), Some(MAX_BITS as u8));
    assert_eq!(kraft(&limited), 1.0);
    // The interleaving matters to the blocks, not to the code: shuffle the symbols.
    let shuffled: Vec<u8> = {
        let order = bytes(8, body.len(), &[0, 1, 2, 3, 4, 5, 6, 7]);
        let mut v = body.clone();
        let mut k = 0;
        for (i, o) in order.iter().enumerate() {
            k = (k + usize::from(*o) * 7919 + i) % v.len();
            v.swap(i, k);
        }
        v
    };
    round_trip(&body);
    round_trip(&shuffled);
}

/// sum 2^-l over the coded symbols: 1 for a complete code.
fn kraft(lengths: &[u8]) -> f64 {
    lengths
        .iter()
        .filter(|&&l| l > 0)
        .map(|&l| 0.5f64.powi(i32::from(l)))
        .sum()
}

/// The textbook Huffman construction (a binary heap merging the two lightest) gives the least
/// total cost sum f l; where no length is past the limit the in-place algorithm must give the
/// same cost (the lengths themselves may differ between ties).
#[test]
fn code_lengths_cost_what_the_heap_huffman_code_costs() {
    use std::cmp::Reverse;
    use std::collections::BinaryHeap;
    for seed in 0..200u64 {
        let n = 2 + (seed as usize * 7) % 40;
        let raw = bytes(seed, n, &[1, 2, 3, 5, 8, 13, 40, 100, 255]);
        let freq: Vec<u32> = raw
            .iter()
            .enumerate()
            .map(|(i, &f)| if i % 5 == 3 { 0 } else { u32::from(f) })
            .collect();
        if freq.iter().filter(|&&f| f > 0).count() < 2 {
            continue;
        }
        let mut heap: BinaryHeap<Reverse<u64>> = freq
            .iter()
            .filter(|&&f| f > 0)
            .map(|&f| Reverse(u64::from(f)))
            .collect();
        let mut cost = 0;
        while heap.len() > 1 {
            let (Reverse(x), Reverse(y)) = (heap.pop().unwrap(), heap.pop().unwrap());
            cost += x + y;
            heap.push(Reverse(x + y));
        }
        let mut lengths = vec![0u8; freq.len()];
        code_lengths(&freq, 32, &mut lengths);
        let ours: u64 = freq
            .iter()
            .zip(&lengths)
            .map(|(&f, &l)| u64::from(f) * u64::from(l))
            .sum();
        assert_eq!(ours, cost, "seed {seed}");
        assert_eq!(kraft(&lengths), 1.0, "seed {seed}");
        for (f, l) in freq.iter().zip(&lengths) {
            assert_eq!(*f == 0, *l == 0, "seed {seed}");
        }
    }
}

/// A report as the service sends it (compact JSON) compresses at least as well as miniz_oxide's
/// own Huffman-only deflate of it (its blocks as miniz_oxide cuts them).
#[test]
fn the_report_compresses_as_well_as_miniz_oxide_s_huffman_only() {
    use miniz_oxide::deflate::core::{compress, CompressionStrategy, TDEFLFlush, TDEFLStatus};
    use miniz_oxide::deflate::core::{create_comp_flags_from_zip_params, CompressorOxide};
    let pretty = std::fs::read(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/golden/cli-analyze.json"
    ))
    .unwrap();
    let report =
        serde_json::to_vec(&serde_json::from_slice::<serde_json::Value>(&pretty).unwrap()).unwrap();
    let strategy = CompressionStrategy::HuffmanOnly as i32;
    let mut c = CompressorOxide::new(create_comp_flags_from_zip_params(1, -15, strategy));
    let mut out = vec![0; 2 * report.len()];
    let (status, read, written) = compress(&mut c, &report, &mut out, TDEFLFlush::Finish);
    assert!(matches!(status, TDEFLStatus::Done) && read == report.len());
    // The raw deflate stream and gzip's 18 bytes of header and trailer.
    let huffman_only = written + 18;
    let ours = round_trip(&report).len();
    assert!(ours <= huffman_only, "{ours} against {huffman_only}");
}

#[test]
fn the_member_has_gzip_s_header_and_trailer() {
    let body = b"the same bytes, every time".repeat(100);
    let coded = gzip(&body);
    assert_eq!(coded[..10], HEADER);
    let n = coded.len();
    assert_eq!(coded[n - 8..n - 4], crc32fast::hash(&body).to_le_bytes());
    assert_eq!(coded[n - 4..], (body.len() as u32).to_le_bytes());
    // The empty body: a final empty stored block.
    assert_eq!(gzip(&[])[10..15], [1, 0, 0, 0xff, 0xff]);
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig::with_cases(64))]
    /// Any bytes, from an alphabet of 1 to 256 symbols, decode to themselves.
    #[test]
    fn any_bytes_decode_to_themselves(
        seed in 0u64..u64::MAX,
        len in 0usize..3 * BLOCK_BYTES,
        symbols in 1usize..=256,
    ) {
        let alphabet: Vec<u8> = (0..symbols).map(|s| s as u8).collect();
        round_trip(&bytes(seed, len, &alphabet));
    }
}

/// [`gzip_with_kept`] against flate2's decoder: texts kept at the start, at the end, side by
/// side, across block sizes, between parts of every length from none up, decode to the body;
/// a kept text's blocks coded once serve every member it is copied into.
#[test]
fn kept_blocks_copied_into_a_member_decode_to_the_body() {
    let digits = b"0123456789.,-e[]";
    let texts: Vec<Vec<u8>> = vec![
        bytes(11, 1, digits),
        bytes(12, 3000, digits),
        bytes(13, BLOCK_BYTES, digits),
        bytes(14, 2 * BLOCK_BYTES + 5, digits),
        bytes(15, 5000, b"ab"),
    ];
    let coded: Vec<Box<[u8]>> = texts.iter().map(|t| kept_blocks(t)).collect();
    for case in 0..200u64 {
        let mut body = Vec::new();
        let mut kept = Vec::new();
        let mut s = case;
        let mut next = |n: u64| {
            s = s
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            (s >> 33) % n
        };
        for _ in 0..next(6) {
            let gap = [0, 1, 7, 100, BLOCK_BYTES as u64 + 3][next(5) as usize];
            body.extend_from_slice(&bytes(case, gap as usize, digits));
            let k = next(texts.len() as u64) as usize;
            kept.push((body.len(), texts[k].len(), &coded[k][..]));
            body.extend_from_slice(&texts[k]);
        }
        if next(2) == 0 {
            body.extend_from_slice(&bytes(case + 1, next(300) as usize, digits));
        }
        let member = gzip_with_kept(&body, &kept);
        let mut back = Vec::new();
        flate2::read::GzDecoder::new(&member[..])
            .read_to_end(&mut back)
            .unwrap_or_else(|e| panic!("case {case}: {e}"));
        assert!(back == body, "case {case}: other bytes");
        // One member, nothing after it.
        let mut d = flate2::read::GzDecoder::new(&member[..]);
        std::io::copy(&mut d, &mut std::io::sink()).unwrap();
        assert!(
            d.into_inner().is_empty(),
            "case {case}: bytes after the member"
        );
    }
    // Without kept texts, the member is `gzip`'s.
    let body = bytes(16, 3 * BLOCK_BYTES + 11, digits);
    assert_eq!(gzip_with_kept(&body, &[]), gzip(&body));
}
