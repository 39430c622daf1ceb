//! Where the delimiters and newlines of a chunk are, 64 bytes at a time, as a bit mask: the
//! strict reading of `plain.rs` takes each field's end from it rather than from the end of the
//! number, so that no field waits for the parse of the one before it (the parses overlap in the
//! processor; the chain from one field to the next is one bit cleared).
//!
//! Hand-written rather than `memchr`'s `memchr2_iter`: that finds one match a call, starting a
//! search from the last match, which puts a vector load and a compare on the chain between two
//! fields.

/// The positions of two bytes in a chunk, in order, from a start.
#[derive(Clone, Copy)]
pub(super) struct Structurals<'a> {
    chunk: &'a [u8],
    /// Where the 64 bytes of `mask` start.
    base: usize,
    /// Bit k: `chunk[base + k]` is one of the bytes, not yet returned.
    mask: u64,
    a: u8,
    b: u8,
}

impl<'a> Structurals<'a> {
    /// The positions of `a` and `b` (neither 0) in `chunk` from `start`.
    pub(super) fn new(chunk: &'a [u8], start: usize, a: u8, b: u8) -> Self {
        debug_assert!(a != 0 && b != 0, "0 pads the last block");
        Self {
            chunk,
            base: start,
            mask: mask64(chunk, start, a, b),
            a,
            b,
        }
    }

    /// The next position, `None` past the end of the chunk.
    #[inline(always)]
    pub(super) fn next(&mut self) -> Option<usize> {
        while self.mask == 0 {
            self.base += 64;
            if self.base >= self.chunk.len() {
                return None;
            }
            self.mask = mask64(self.chunk, self.base, self.a, self.b);
        }
        let q = self.base + self.mask.trailing_zeros() as usize;
        self.mask &= self.mask - 1;
        Some(q)
    }
}

/// Bit k set when `chunk[base + k]` is `a` or `b`, for the bytes of `chunk` from `base` (at most
/// 64; bytes past the end count as 0).
#[inline(always)]
fn mask64(chunk: &[u8], base: usize, a: u8, b: u8) -> u64 {
    match chunk.get(base..base + 64) {
        Some(block) => block_mask(block.try_into().unwrap(), a, b),
        None => {
            let mut block = [0u8; 64];
            let rest = &chunk[base.min(chunk.len())..];
            block[..rest.len()].copy_from_slice(rest);
            block_mask(&block, a, b)
        }
    }
}

/// Bit k set when `block[k]` is `a` or `b`: `wide`'s vectors (SSE2 on every x86-64, NEON on
/// aarch64) compare 16 bytes at once and gather their bits in one instruction, with no `unsafe`
/// here.
#[inline(always)]
fn block_mask(block: &[u8; 64], a: u8, b: u8) -> u64 {
    use wide::u8x16;
    let (va, vb) = (u8x16::splat(a), u8x16::splat(b));
    let mut mask = 0u64;
    for (k, lane) in block.chunks_exact(16).enumerate() {
        let v = u8x16::from(<[u8; 16]>::try_from(lane).unwrap());
        mask |= u64::from((v.simd_eq(va) | v.simd_eq(vb)).to_bitmask()) << (16 * k);
    }
    mask
}

/// [`block_mask`] eight bytes a `u64` at a time: the same masks without vectors, a second
/// reading for the tests.
#[cfg(test)]
#[inline(always)]
fn swar_block_mask(block: &[u8; 64], a: u8, b: u8) -> u64 {
    const LOW7: u64 = 0x7F7F_7F7F_7F7F_7F7F;
    // The high bit of each zero byte of `x`, exactly (the sum of a byte's low seven bits and
    // 0x7F never carries out of the byte).
    let zeros = |x: u64| !(((x & LOW7).wrapping_add(LOW7)) | x | LOW7);
    let (sa, sb) = (
        u64::from(a) * 0x0101_0101_0101_0101,
        u64::from(b) * 0x0101_0101_0101_0101,
    );
    let mut mask = 0u64;
    for (k, w) in block.chunks_exact(8).enumerate() {
        let w = u64::from_le_bytes(w.try_into().unwrap());
        let hits = (zeros(w ^ sa) | zeros(w ^ sb)) >> 7;
        // Bit 8j to bit 56 + j: every other product lands outside the top byte without carries
        // into it (checked for all 256 patterns in the tests).
        mask |= (hits.wrapping_mul(0x0102_0408_1020_4080) >> 56) << (8 * k);
    }
    mask
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::spectral::synthetic::SplitMix64;

    fn naive(block: &[u8; 64], a: u8, b: u8) -> u64 {
        (0..64).fold(0, |m, k| {
            m | (u64::from(block[k] == a || block[k] == b) << k)
        })
    }

    #[test]
    fn every_pattern_of_hits_in_eight_bytes_gathers_to_its_bits() {
        for pattern in 0u32..256 {
            let mut block = [b'7'; 64];
            for k in 0..8 {
                if pattern & (1 << k) != 0 {
                    block[8 + k] = if k % 2 == 0 { b',' } else { b'\n' };
                }
            }
            let want = u64::from(pattern) << 8;
            assert_eq!(naive(&block, b',', b'\n'), want);
            assert_eq!(swar_block_mask(&block, b',', b'\n'), want, "{pattern:08b}");
            assert_eq!(block_mask(&block, b',', b'\n'), want, "{pattern:08b}");
        }
    }

    #[test]
    fn the_masks_match_a_byte_by_byte_reading_of_random_blocks() {
        let mut rng = SplitMix64::new(8608);
        for round in 0..20_000 {
            let mut block = [0u8; 64];
            // Mostly the bytes of a CSV, sometimes any byte (0x80 and up, the bytes next to the
            // delimiter, which a borrow or a carry would confuse).
            for b in &mut block {
                let r = rng.next_u64();
                *b = if round % 2 == 0 {
                    b"0123456789.,;\n\r-\t"[(r % 17) as usize]
                } else {
                    r as u8
                };
            }
            for (a, b) in [(b',', b'\n'), (b';', b'\n'), (b'\t', b'\n'), (0xFF, 0x80)] {
                let want = naive(&block, a, b);
                assert_eq!(swar_block_mask(&block, a, b), want);
                assert_eq!(block_mask(&block, a, b), want);
            }
        }
    }

    #[test]
    fn positions_come_in_order_across_blocks_and_stop_at_the_end() {
        let mut rng = SplitMix64::new(2011);
        for len in [0usize, 1, 63, 64, 65, 127, 128, 129, 300] {
            let chunk: Vec<u8> = (0..len)
                .map(|_| b"12,\n"[(rng.next_u64() % 4) as usize])
                .collect();
            for start in [0, 1, 5, 64, 70].into_iter().filter(|&s| s <= len) {
                let want: Vec<usize> = (start..len)
                    .filter(|&i| chunk[i] == b',' || chunk[i] == b'\n')
                    .collect();
                let mut s = Structurals::new(&chunk, start, b',', b'\n');
                let got: Vec<usize> = std::iter::from_fn(|| s.next()).collect();
                assert_eq!(got, want, "len {len}, start {start}");
            }
        }
    }
}
