//! gzip (RFC 1952) around one deflate stream (RFC 1951) of literals only: each block of
//! [`BLOCK_BYTES`] coded with its own dynamic Huffman code, or stored where that is no shorter.
//! No match search at all.
//!
//! Why hand-written rather than a codec crate's level: a report is mostly shortest-round-trip
//! doubles, digits that matches barely shorten; what compresses it is the entropy coding of the
//! literals (2.03 here against deflate level 1's 2.14 on the 202 KB report). The crates' own
//! Huffman-only strategies still run their match loop's per-byte bookkeeping (measured on that
//! report: miniz_oxide's 1.25 ms, zlib-rs's 0.85 ms, against 1.2 to 1.7 ms at level 1), where
//! coding the literals by themselves is a histogram and a table lookup a byte
//! (docs/compression.md has the table). Any inflater reads the stream: the tests decode it with
//! flate2 (miniz_oxide's inflate), the fuzz target `gzip_literals` does the same for any bytes.
//!
//! The code lengths are minimum-redundancy (Moffat and Katajainen's in-place algorithm, 1995),
//! limited to deflate's 15 bits (7 for the code-length code) by moving codes down from the
//! longest length until the Kraft sum is exactly 1, then given to the symbols by frequency.

use huffman::{canonical, code_lengths, run_lengths};

/// Bytes a block codes with one Huffman code: the code adapts to each part of an answer (a
/// report's arrays of profile, PSD and response values differ in their digits) for a header of
/// about 70 bytes a block. Measured on the 202 KB report: 2.04 at 16 KiB, 2.03 at 32, 2.01 at
/// 64, 1.99 in one block; 8 KiB gains 0.3 % for a quarter more CPU (the code built per block).
pub const BLOCK_BYTES: usize = 16 * 1024;

/// Deflate's longest literal/length code and code-length code (RFC 1951 §3.2.7).
const MAX_BITS: usize = 15;
const MAX_CODE_LENGTH_BITS: usize = 7;

/// The end-of-block symbol.
const END_OF_BLOCK: usize = 256;

/// The order in which the code-length code's lengths are sent (RFC 1951 §3.2.7).
const CODE_LENGTH_ORDER: [usize; 19] = [
    16, 17, 18, 0, 8, 7, 9, 6, 10, 5, 11, 4, 12, 3, 13, 2, 14, 1, 15,
];

/// The gzip member header: no name, no time, no flags, OS unknown (as flate2 writes it).
const HEADER: [u8; 10] = [0x1f, 0x8b, 8, 0, 0, 0, 0, 0, 0, 255];

/// `body` as one gzip member of literal-only deflate blocks.
pub fn gzip(body: &[u8]) -> Vec<u8> {
    gzip_in_blocks(body, BLOCK_BYTES)
}

/// [`gzip`]'s member for a `body` with kept texts in it: `kept` holds, in order and none
/// overlapping, each one's offset in `body`, its length and its blocks ([`kept_blocks`], coded
/// once and kept with the text); they are copied in, the bytes between coded as [`gzip`] codes a
/// body. Literal-only blocks do not depend on each other, so a block coded apart reads the same
/// wherever it lies in the stream: each copy starts at a byte boundary, reached by an empty
/// stored block, and ends at one.
pub fn gzip_with_kept(body: &[u8], kept: &[(usize, usize, &[u8])]) -> Vec<u8> {
    let mut w = Writer::with_capacity(body.len() / 2 + 1024);
    w.bytes(&HEADER);
    let mut at = 0;
    for &(start, len, coded) in kept {
        literal_blocks(&mut w, &body[at..start], BLOCK_BYTES, false);
        if w.bits != 0 {
            stored(&mut w, &[], false);
        }
        w.bytes(coded);
        at = start + len;
    }
    literal_blocks(&mut w, &body[at..], BLOCK_BYTES, true);
    trailer(&mut w, body);
    w.finish()
}

/// A kept text's literal blocks as [`gzip`] codes them, none final, ended at a byte boundary by
/// an empty stored block: what [`gzip_with_kept`] copies in.
pub fn kept_blocks(text: &[u8]) -> Box<[u8]> {
    let mut w = Writer::with_capacity(text.len() / 2 + 1024);
    literal_blocks(&mut w, text, BLOCK_BYTES, false);
    stored(&mut w, &[], false);
    w.finish().into_boxed_slice()
}

/// `data` as blocks of at most `block_bytes`, the last final when `last` (nothing for no data
/// unless `last`: then one empty stored block).
fn literal_blocks(w: &mut Writer, data: &[u8], block_bytes: usize, last: bool) {
    if data.is_empty() {
        if last {
            stored(w, &[], true);
        }
        return;
    }
    let blocks = data.len().div_ceil(block_bytes);
    for (i, block) in data.chunks(block_bytes).enumerate() {
        self::block(w, block, last && i + 1 == blocks);
    }
}

/// The member's end: CRC-32 and ISIZE of the whole body.
fn trailer(w: &mut Writer, body: &[u8]) {
    w.align();
    w.bytes(&crc32fast::hash(body).to_le_bytes());
    // ISIZE is the length modulo 2^32 (RFC 1952 §2.3.1).
    w.bytes(&(body.len() as u32).to_le_bytes());
}

/// [`gzip`] with blocks of `block_bytes` (> 0).
fn gzip_in_blocks(body: &[u8], block_bytes: usize) -> Vec<u8> {
    let mut w = Writer::with_capacity(body.len() + body.len() / 64 + 64);
    w.bytes(&HEADER);
    literal_blocks(&mut w, body, block_bytes, true);
    trailer(&mut w, body);
    w.finish()
}

/// One block of `data` (not empty): dynamic Huffman, or stored where that is no longer.
fn block(w: &mut Writer, data: &[u8], last: bool) {
    let mut freq = histogram(data);
    freq[END_OF_BLOCK] = 1;
    let mut lit_len = [0u8; 257];
    code_lengths(&freq, MAX_BITS, &mut lit_len);
    // No distance is ever sent, but two distance codes of one bit make the code complete, as
    // every inflater accepts (RFC 1951 allows one code of zero bits; zlib's own deflate sends two).
    let mut lengths = [0u8; 259];
    lengths[..257].copy_from_slice(&lit_len);
    lengths[257] = 1;
    lengths[258] = 1;
    let runs = run_lengths(&lengths);
    let mut cl_freq = [0u32; 19];
    for &(sym, _, _) in &runs {
        cl_freq[usize::from(sym)] += 1;
    }
    let mut cl_len = [0u8; 19];
    code_lengths(&cl_freq, MAX_CODE_LENGTH_BITS, &mut cl_len);
    let hclen = 4 + CODE_LENGTH_ORDER
        .iter()
        .rposition(|&s| cl_len[s] != 0)
        .map_or(0, |p| (p + 1).saturating_sub(4));
    let header_bits: u64 = 3
        + 5
        + 5
        + 4
        + 3 * hclen as u64
        + runs
            .iter()
            .map(|&(sym, _, extra)| u64::from(cl_len[usize::from(sym)]) + u64::from(extra))
            .sum::<u64>();
    let data_bits: u64 = freq
        .iter()
        .zip(&lit_len)
        .map(|(&f, &l)| u64::from(f) * u64::from(l))
        .sum();
    // A stored block: 3 bits, up to 7 to the byte, LEN and NLEN, the bytes (per 65 535).
    let stored_bits = data.len().div_ceil(65_535) as u64 * (3 + 7 + 32) + 8 * data.len() as u64;
    if header_bits + data_bits >= stored_bits {
        stored(w, data, last);
        return;
    }
    w.put(u32::from(last) | 0b10 << 1, 3);
    // HLIT = 257 codes (the literals and the end of block) less 257; HDIST = 2 codes less 1.
    w.put(0, 5);
    w.put(1, 5);
    w.put((hclen - 4) as u32, 4);
    for &s in &CODE_LENGTH_ORDER[..hclen] {
        w.put(u32::from(cl_len[s]), 3);
    }
    let cl_codes = canonical(&cl_len);
    for &(sym, value, extra) in &runs {
        let s = usize::from(sym);
        w.put(cl_codes[s], u32::from(cl_len[s]));
        if extra > 0 {
            w.put(u32::from(value), u32::from(extra));
        }
    }
    let codes = canonical(&lit_len);
    // Code and length of each byte in one word: the hot loop's only table.
    let mut table = [0u32; 256];
    for (b, t) in table.iter_mut().enumerate() {
        *t = codes[b] | u32::from(lit_len[b]) << 16;
    }
    w.reserve((data_bits / 8) as usize + 8);
    w.literals(data, &table);
    w.put(codes[END_OF_BLOCK], u32::from(lit_len[END_OF_BLOCK]));
}

/// `data` as stored blocks of at most 65 535 bytes, the last final when `last`.
fn stored(w: &mut Writer, data: &[u8], last: bool) {
    let mut chunks = data.chunks(65_535).peekable();
    if chunks.peek().is_none() {
        w.put(u32::from(last), 3);
        w.align();
        w.bytes(&[0, 0, 0xff, 0xff]);
        return;
    }
    while let Some(chunk) = chunks.next() {
        let fin = last && chunks.peek().is_none();
        w.put(u32::from(fin), 3);
        w.align();
        let len = chunk.len() as u16;
        w.bytes(&len.to_le_bytes());
        w.bytes(&(!len).to_le_bytes());
        w.bytes(chunk);
    }
}

/// Each byte's count, in four tables so that a run of one byte does not wait on its own store.
fn histogram(data: &[u8]) -> [u32; 257] {
    let mut t = [[0u32; 256]; 4];
    let mut quads = data.chunks_exact(4);
    for q in &mut quads {
        t[0][usize::from(q[0])] += 1;
        t[1][usize::from(q[1])] += 1;
        t[2][usize::from(q[2])] += 1;
        t[3][usize::from(q[3])] += 1;
    }
    for &b in quads.remainder() {
        t[0][usize::from(b)] += 1;
    }
    let mut freq = [0u32; 257];
    for (b, f) in freq.iter_mut().take(256).enumerate() {
        *f = t[0][b] + t[1][b] + t[2][b] + t[3][b];
    }
    freq
}

/// A bit stream packed from each byte's lowest bit into a buffer kept 8 bytes longer than what
/// is written, so that every store is one unaligned 8-byte write.
struct Writer {
    buf: Vec<u8>,
    pos: usize,
    acc: u64,
    bits: u32,
}

impl Writer {
    fn with_capacity(bytes: usize) -> Self {
        Self {
            buf: vec![0; bytes + 16],
            pos: 0,
            acc: 0,
            bits: 0,
        }
    }

    /// Room for `bytes` more bytes past what is written.
    fn reserve(&mut self, bytes: usize) {
        let need = self.pos + bytes + 16;
        if self.buf.len() < need {
            self.buf.resize(need.max(2 * self.buf.len()), 0);
        }
    }

    /// The whole bytes of the accumulator out; at most 7 bits stay.
    #[inline(always)]
    fn spill(&mut self) {
        self.buf[self.pos..self.pos + 8].copy_from_slice(&self.acc.to_le_bytes());
        let whole = self.bits >> 3;
        self.pos += whole as usize;
        // whole <= 7 wherever spill is called (bits <= 63).
        self.acc >>= whole * 8;
        self.bits &= 7;
    }

    /// `len` (<= 24) bits of `value`, lowest first.
    fn put(&mut self, value: u32, len: u32) {
        self.reserve(8);
        self.acc |= u64::from(value) << self.bits;
        self.bits += len;
        self.spill();
    }

    /// To the next byte boundary with zero bits.
    fn align(&mut self) {
        self.bits = (self.bits + 7) & !7;
        self.reserve(8);
        self.spill();
    }

    /// Whole bytes, at a byte boundary.
    fn bytes(&mut self, b: &[u8]) {
        debug_assert_eq!(self.bits, 0);
        self.reserve(b.len());
        self.buf[self.pos..self.pos + b.len()].copy_from_slice(b);
        self.pos += b.len();
    }

    /// Each byte of `data` by `table` (code in the low 16 bits, length above), three codes (at
    /// most 45 bits) between stores. The caller reserved room for them.
    fn literals(&mut self, data: &[u8], table: &[u32; 256]) {
        // The state in locals: through `self` every store to the buffer could alias it.
        let (mut acc, mut bits, mut pos) = (self.acc, self.bits, self.pos);
        let buf = &mut self.buf[..];
        let mut triples = data.chunks_exact(3);
        for t in &mut triples {
            // The three codes joined first, off the chain through `bits` and `acc`.
            let [e0, e1, e2] = [0, 1, 2].map(|i| table[usize::from(t[i])]);
            let (l0, l1) = (e0 >> 16, e1 >> 16);
            let codes = u64::from(e0 & 0xffff)
                | u64::from(e1 & 0xffff) << l0
                | u64::from(e2 & 0xffff) << (l0 + l1);
            acc |= codes << bits;
            bits += l0 + l1 + (e2 >> 16);
            buf[pos..pos + 8].copy_from_slice(&acc.to_le_bytes());
            let whole = bits >> 3;
            pos += whole as usize;
            acc >>= whole * 8;
            bits &= 7;
        }
        (self.acc, self.bits, self.pos) = (acc, bits, pos);
        for &b in triples.remainder() {
            let e = table[usize::from(b)];
            self.acc |= u64::from(e & 0xffff) << self.bits;
            self.bits += e >> 16;
            self.spill();
        }
    }

    fn finish(mut self) -> Vec<u8> {
        debug_assert_eq!(self.bits, 0);
        self.buf.truncate(self.pos);
        self.buf
    }
}

mod huffman;
#[cfg(test)]
mod tests;
