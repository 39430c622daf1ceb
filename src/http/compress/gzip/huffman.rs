//! The Huffman codes of a literal-only block: minimum-redundancy code lengths limited to
//! deflate's bits, their canonical codes, and the run-length coding of the lengths in a dynamic
//! block's header (RFC 1951 §3.2.2, §3.2.7).

use super::MAX_BITS;

/// The code lengths of `lengths` as the code-length code's symbols: (symbol, extra value,
/// extra bits): 0 to 15 a length, 16 the previous one 3 to 6 times, 17 zeros 3 to 10 times, 18
/// zeros 11 to 138 times (RFC 1951 §3.2.7).
pub(super) fn run_lengths(lengths: &[u8]) -> Vec<(u8, u8, u8)> {
    let mut out = Vec::with_capacity(64);
    let mut i = 0;
    while i < lengths.len() {
        let v = lengths[i];
        let mut run = lengths[i..].iter().take_while(|&&l| l == v).count();
        i += run;
        if v == 0 {
            while run >= 11 {
                let k = run.min(138);
                out.push((18, (k - 11) as u8, 7));
                run -= k;
            }
            if run >= 3 {
                out.push((17, (run - 3) as u8, 3));
                run = 0;
            }
        } else {
            out.push((v, 0, 0));
            run -= 1;
            while run >= 3 {
                let k = run.min(6);
                out.push((16, (k - 3) as u8, 2));
                run -= k;
            }
        }
        out.extend(std::iter::repeat_n((v, 0, 0), run));
    }
    out
}

/// Minimum-redundancy code lengths of at most `limit` bits for the symbols of `freq` (a symbol
/// of frequency 0 gets no code), written into `out`. Fewer than two used symbols are made two
/// (an unused one given a code as well), so that the code is complete, as inflaters want.
pub(super) fn code_lengths(freq: &[u32], limit: usize, out: &mut [u8]) {
    let mut syms: Vec<(u32, u16)> = freq
        .iter()
        .enumerate()
        .filter(|(_, &f)| f > 0)
        .map(|(s, &f)| (f, s as u16))
        .collect();
    for s in 0..freq.len() {
        if syms.len() >= 2 {
            break;
        }
        if !syms.iter().any(|&(_, t)| usize::from(t) == s) {
            syms.push((1, s as u16));
        }
    }
    syms.sort_unstable();
    let mut a: Vec<u32> = syms.iter().map(|&(f, _)| f).collect();
    minimum_redundancy(&mut a);
    // a[i]: the length of the i-th least frequent symbol, non-increasing in i.
    let mut count = [0u32; 33];
    for &l in &a {
        count[(l as usize).min(32)] += 1;
    }
    if a[0] as usize > limit {
        for l in limit + 1..=32 {
            count[limit] += count[l];
            count[l] = 0;
        }
        let kraft = |count: &[u32; 33]| -> u64 {
            (1..=limit)
                .map(|l| u64::from(count[l]) << (limit - l))
                .sum()
        };
        let mut total = kraft(&count);
        while total > 1 << limit {
            count[limit] -= 1;
            for l in (1..limit).rev() {
                if count[l] > 0 {
                    count[l] -= 1;
                    count[l + 1] += 2;
                    break;
                }
            }
            total -= 1;
        }
    }
    out.fill(0);
    let mut i = 0;
    for l in (1..=limit).rev() {
        for _ in 0..count[l] {
            out[usize::from(syms[i].1)] = l as u8;
            i += 1;
        }
    }
}

/// Code lengths in place of the frequencies of `a`, sorted non-decreasing, `a.len()` >= 2
/// (Moffat and Katajainen, "In-place calculation of minimum-redundancy codes", 1995): the tree
/// is built in the array, parents' indices then depths replacing the weights.
fn minimum_redundancy(a: &mut [u32]) {
    let n = a.len();
    debug_assert!(n >= 2);
    a[0] += a[1];
    let (mut root, mut leaf) = (0usize, 2usize);
    for next in 1..n - 1 {
        if leaf >= n || a[root] < a[leaf] {
            a[next] = a[root];
            a[root] = next as u32;
            root += 1;
        } else {
            a[next] = a[leaf];
            leaf += 1;
        }
        if leaf >= n || (root < next && a[root] < a[leaf]) {
            a[next] += a[root];
            a[root] = next as u32;
            root += 1;
        } else {
            a[next] += a[leaf];
            leaf += 1;
        }
    }
    a[n - 2] = 0;
    for next in (0..n.saturating_sub(2)).rev() {
        a[next] = a[a[next] as usize] + 1;
    }
    let (mut avail, mut used, mut depth) = (1i64, 0i64, 0u32);
    let mut root = n as isize - 2;
    let mut next = n as isize - 1;
    while avail > 0 {
        while root >= 0 && a[root as usize] == depth {
            used += 1;
            root -= 1;
        }
        while avail > used {
            a[next as usize] = depth;
            next -= 1;
            avail -= 1;
        }
        avail = 2 * used;
        depth += 1;
        used = 0;
    }
}

/// The canonical code of each symbol of `lengths` (RFC 1951 §3.2.2), bit-reversed as deflate
/// sends a code's first bit first into a stream packed from each byte's lowest bit.
pub(super) fn canonical<const N: usize>(lengths: &[u8; N]) -> [u32; N] {
    let mut bl_count = [0u32; MAX_BITS + 1];
    for &l in lengths {
        bl_count[usize::from(l)] += 1;
    }
    bl_count[0] = 0;
    let mut next = [0u32; MAX_BITS + 1];
    let mut code = 0;
    for bits in 1..=MAX_BITS {
        code = (code + bl_count[bits - 1]) << 1;
        next[bits] = code;
    }
    let mut codes = [0u32; N];
    for (s, &l) in lengths.iter().enumerate() {
        if l > 0 {
            let l = usize::from(l);
            codes[s] = next[l].reverse_bits() >> (32 - l);
            next[l] += 1;
        }
    }
    codes
}
