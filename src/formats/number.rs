//! Numbers as profiles write them: a fast path for plain decimals (with a decimal point or a
//! decimal comma), `fast-float2` for everything else, and the reading of one whole cell.

/// Powers of ten exactly representable as f64.
const POW10: [f64; 16] = [
    1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15,
];

/// Longest number the decimal-comma fallback copies to rewrite its comma (bytes); a longer cell
/// is not a number.
const MAX_COMMA_NUMBER_BYTES: usize = 64;

/// `10^n` for the digit counts of the fast path's parts (0 to 16).
const POW10_U64: [u64; 17] = [
    1,
    10,
    100,
    1_000,
    10_000,
    100_000,
    1_000_000,
    10_000_000,
    100_000_000,
    1_000_000_000,
    10_000_000_000,
    100_000_000_000,
    1_000_000_000_000,
    10_000_000_000_000,
    100_000_000_000_000,
    1_000_000_000_000_000,
    10_000_000_000_000_000,
];

/// The number at the start of `s` and its length in bytes, or `None` if none starts there;
/// `DEC` is the decimal separator (`b'.'` or `b','`).
///
/// Plain decimals take [`plain_decimal`]; everything else — exponents, more than 15 digits,
/// `inf` — goes to `fast-float2` (with a decimal comma, on a copy where the comma is a point and
/// a point ends the number: `1.234,5` is not read as a thousands separator).
#[inline]
pub(crate) fn parse_number<const DEC: u8>(s: &[u8]) -> Option<(f64, usize)> {
    match plain_decimal::<DEC>(s, 0) {
        Some((v, n)) if !matches!(s.get(n), Some(b'e' | b'E')) => Some((v, n)),
        _ if DEC == b'.' => partial(s),
        _ => partial_with_comma(s),
    }
}

/// Clinger's fast path: the plain decimal (`[-+]ddd[.ddd]`, 1 to 15 digits, what profilers
/// write) at `s[i..]` as its value and the offset just past it, or `None` (no digits, more than
/// 15) for the caller to read another way. What follows is the caller's to check: after an `e`
/// the number goes on.
///
/// Exact: the digits as an integer below 10^15 < 2^53, so exact as i64 and as f64, divided by
/// an exactly representable power of ten (10^0 to 10^15) is one correctly rounded IEEE
/// division of two exact operands, so the result is the double nearest the decimal, bit for bit
/// what `fast-float2` or `str::parse` return. The digits are read eight at a time ([`one_load`],
/// [`digit_runs`]), which gives the same integer as reading them one by one.
#[inline(always)]
pub(crate) fn plain_decimal<const DEC: u8>(s: &[u8], mut i: usize) -> Option<(f64, usize)> {
    let sign = s.get(i).copied();
    let negative = sign == Some(b'-');
    i += usize::from(negative || sign == Some(b'+'));
    let (mantissa, fraction, end) = if s.len() < 8 {
        // A cell read on its own: too short for a load, digit by digit.
        short_digits::<DEC>(s, i)?
    } else {
        match one_load::<DEC>(s, i) {
            Load::Read(found) => found,
            Load::NotANumber => return None,
            Load::Longer => digit_runs::<DEC>(s, i)?,
        }
    };
    // Both give 1 to 15 digits. i64 converts to f64 in one instruction, u64 does not on x86-64;
    // the sign is set after the division so that "-0" stays -0.0, by `copysign` on the
    // quotient (never negative, so the same bits as setting its sign bit) in the vector
    // registers, rather than by its bits in an integer register and back.
    let v = (mantissa as i64) as f64 / POW10[fraction];
    Some((v.copysign(SIGNS[usize::from(negative)]), end))
}

/// The two plain decimals that are exactly `s[p0..q0]` and `s[p1..q1]`, with [`plain_decimal`]'s
/// values, when each holds one to eight bytes after its sign and both ends are at least 8; `None`
/// for the caller to read them one at a time (which then decides whether they are numbers). For
/// fields whose ends are known before their numbers are read, as the strict reading of a
/// two-column line knows them.
///
/// Both fields at once in one 16-byte vector (SSE2, on every x86-64), with no search for their
/// ends and no test that depends on the other field:
/// - each half is the eight bytes that end at its field's end, so the field's last digit is the
///   half's top byte: the bytes before the field, masked to zero, are leading zeros of an
///   eight-digit number, with no shift to align them;
/// - a byte is a digit when its value less `b'0'`, unsigned, is at most 9 (`max(t, 9) == 9`,
///   exact in every byte, where [`not_digits`]'s sum may carry);
/// - the separator's byte is dropped by moving the bytes below it up one;
/// - the digits are combined by three multiply-adds of adjacent lanes (pairs, fours, eights,
///   each below 2^31), and the two mantissas converted to doubles at once;
/// - the quotients are [`plain_decimal`]'s, one correctly rounded division of the same exact
///   magnitudes, the sign carried by the divisor.
///
/// Elsewhere than x86-64, always `None`.
#[inline(always)]
pub(crate) fn two_plain_decimals<const DEC: u8>(
    s: &[u8],
    (p0, q0): (usize, usize),
    (p1, q1): (usize, usize),
) -> Option<(f64, f64)> {
    #[cfg(target_arch = "x86_64")]
    {
        two_decimals_sse2::<DEC>(s, (p0, q0), (p1, q1))
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        let _ = (s, p0, q0, p1, q1);
        None
    }
}

#[cfg(target_arch = "x86_64")]
#[inline(always)]
fn two_decimals_sse2<const DEC: u8>(
    s: &[u8],
    (p0, q0): (usize, usize),
    (p1, q1): (usize, usize),
) -> Option<(f64, f64)> {
    // `safe_arch`'s safe names for the SSE2 intrinsics (the crate under `wide`).
    use safe_arch::*;
    let (c0, c1) = (*s.get(p0)?, *s.get(p1)?);
    let (negative0, negative1) = (c0 == b'-', c1 == b'-');
    // Bytes of digits and separator after the sign: 1 to 8 each.
    let n0 = q0.wrapping_sub(p0 + usize::from(negative0 | (c0 == b'+')));
    let n1 = q1.wrapping_sub(p1 + usize::from(negative1 | (c1 == b'+')));
    if (n0.wrapping_sub(1) | n1.wrapping_sub(1)) >= 8 || q0 < 8 || q1 < 8 {
        return None;
    }
    let word = |end: usize| {
        s.get(end - 8..end)
            .map(|w| u64::from_le_bytes(w.try_into().unwrap()) as i64)
    };
    let (w0, w1) = (word(q0)?, word(q1)?);
    // The top n bytes of each half: the field's (n - 1 below 8, said so for the compiler).
    let top = |n: usize| TOP_BYTES[(n - 1) & 7];
    let field = set_i64_m128i(top(n1), top(n0));
    let t = bitxor_m128i(set_i64_m128i(w1, w0), set_splat_i8_m128i(b'0' as i8));
    let nines = set_splat_i8_m128i(9);
    let digit = cmp_eq_mask_i8_m128i(max_u8_m128i(t, nines), nines);
    let separator = cmp_eq_mask_i8_m128i(t, set_splat_i8_m128i((DEC ^ b'0') as i8));
    // The separators in the fields, and the bytes at or above the first (a prefix OR toward the
    // top of each half).
    let seps = bitand_m128i(separator, field);
    let mut up = bitor_m128i(seps, shl_imm_u64_m128i::<8>(seps));
    up = bitor_m128i(up, shl_imm_u64_m128i::<16>(up));
    up = bitor_m128i(up, shl_imm_u64_m128i::<32>(up));
    // Every byte of both fields a digit or the separator, the separator at most once (none
    // above another), and a digit in each.
    let stray = bitandnot_m128i(bitor_m128i(digit, separator), field);
    let twice = bitand_m128i(seps, shl_imm_u64_m128i::<8>(up));
    let digits_in = move_mask_i8_m128i(bitand_m128i(digit, field)) as u32;
    if move_mask_i8_m128i(bitor_m128i(stray, twice)) != 0
        || digits_in & 0xFF == 0
        || digits_in < 0x100
    {
        return None;
    }
    // The bytes below the separator, none in a half without one (whose top byte of `up` is
    // clear): they move up one byte over it.
    let with = shr_imm_i32_m128i::<31>(shuffle_ai_f32_all_m128i::<0b11_11_01_01>(up));
    let below = bitandnot_m128i(up, with);
    let digits = bitand_m128i(t, field);
    let joined = bitor_m128i(
        shl_imm_u64_m128i::<8>(bitand_m128i(digits, below)),
        bitandnot_m128i(bitor_m128i(below, separator), digits),
    );
    // The digits after the separator: 7 less its byte's index, 0 without one.
    let at = move_mask_i8_m128i(seps) as u32;
    let fraction = |m: u32| 7 - (m | 0x80).trailing_zeros() as usize;
    let (m0, m1) = (at & 0xFF, at >> 8);
    // The first byte is the most significant digit: pairs 10 a + b, fours 100 p + q, eights
    // 10^4 f + g (the multiply-add of adjacent 16-bit lanes; the packs narrow to 16 bits).
    let zero = zeroed_m128i();
    let tens = set_i16_m128i(1, 10, 1, 10, 1, 10, 1, 10);
    let pairs = pack_i32_to_i16_m128i(
        mul_i16_horizontal_add_m128i(unpack_low_i8_m128i(joined, zero), tens),
        mul_i16_horizontal_add_m128i(unpack_high_i8_m128i(joined, zero), tens),
    );
    let hundreds = set_i16_m128i(1, 100, 1, 100, 1, 100, 1, 100);
    let fours = mul_i16_horizontal_add_m128i(pairs, hundreds);
    let eights = mul_i16_horizontal_add_m128i(
        pack_i32_to_i16_m128i(fours, fours),
        set_i16_m128i(1, 10_000, 1, 10_000, 1, 10_000, 1, 10_000),
    );
    // Divided by the power of ten with the number's sign: IEEE division gives the quotient the
    // product of the signs and the magnitude of the positive one, so the same bits as `copysign`
    // on it (-0 is -0.0).
    let mantissas = convert_to_m128d_from_lower2_i32_m128i(eights);
    let divisor = |negative: bool, m: u32| SIGNED_POW10[usize::from(negative)][fraction(m)];
    let divisors = set_m128d(divisor(negative1, m1), divisor(negative0, m0));
    let [v0, v1] = div_m128d(mantissas, divisors).to_array();
    Some((v0, v1))
}

/// The top n bytes of a `u64` set, at n - 1 for n from 1 to 8.
#[cfg(target_arch = "x86_64")]
const TOP_BYTES: [i64; 8] = {
    let mut top = [0; 8];
    let mut n = 1;
    while n <= 8 {
        top[n - 1] = (u64::MAX << (64 - 8 * n)) as i64;
        n += 1;
    }
    top
};

/// [`POW10`] and its negatives, indexed by a sign (1 for `-`) and a digit count.
#[cfg(target_arch = "x86_64")]
const SIGNED_POW10: [[f64; 16]; 2] = {
    let mut signed = [POW10; 2];
    let mut k = 0;
    while k < 16 {
        signed[1][k] = -POW10[k];
        k += 1;
    }
    signed
};

/// The sign a plain decimal's value takes, `+` or `-`.
const SIGNS: [f64; 2] = [1.0, -1.0];

/// `b'0'` in every byte: a load XORed with it holds each digit's value in its byte.
const ZEROS: u64 = 0x3030_3030_3030_3030;

/// What one load of a plain decimal's digits found.
enum Load {
    /// (mantissa, digits after the separator, end): 1 to 7 digits.
    Read((u64, usize, usize)),
    /// No digit before or after a separator: not a plain decimal.
    NotANumber,
    /// Digits that may go on past the load.
    Longer,
}

/// The digits of a plain decimal at `s[i..]` (after its sign), when there are at most 7 and they
/// and their separator lie in the eight bytes from `i` (`4999.95`, `47.8900`).
///
/// One load: the bytes before the separator are kept and the bytes after it shifted down one
/// byte over it, which leaves the digits of both parts as one run whose value is the mantissa.
/// The flags of [`not_digits`] are per byte, so the same shift of the flags flags the joined
/// bytes (exactly up to their first non-digit: the separator, `.` or `,`, never carries), and
/// the byte shifted in at the top is flagged as no digit. A run reaching that 7th byte may go on
/// past the load: then the byte after the load decides.
#[inline(always)]
fn one_load<const DEC: u8>(s: &[u8], i: usize) -> Load {
    let Some(x) = load8(s, i) else {
        return Load::NotANumber; // `i` past the end
    };
    let t = x ^ ZEROS;
    let flags = not_digits(t);
    let int = first_flagged(flags);
    if int == 8 {
        return Load::Longer;
    }
    if (t >> (8 * int)) as u8 != DEC ^ b'0' {
        return match int {
            0 => Load::NotANumber,
            _ => Load::Read((digits_value(t, int), 0, i + int)),
        };
    }
    let below = (1u64 << (8 * int)) - 1;
    let joined = (t & below) | ((t >> 8) & !below);
    // The flags below the separator are clear: those bytes are the integer part's digits.
    let digits = first_flagged(((flags >> 8) & !below) | (0x80 << 56));
    if digits == 0 {
        return Load::NotANumber;
    }
    if digits == 7 && s.get(i + 8).is_some_and(u8::is_ascii_digit) {
        return Load::Longer;
    }
    Load::Read((digits_value(joined, digits), digits - int, i + 1 + digits))
}

/// The digits of a plain decimal at `s[i..]` (after its sign) as [`one_load`] gives them, digit
/// by digit, in an `s` of fewer than 8 bytes (so at most 7 digits).
#[inline]
fn short_digits<const DEC: u8>(s: &[u8], mut i: usize) -> Option<(u64, usize, usize)> {
    let mut mantissa = 0;
    let mut digits = 0;
    let mut fraction = 0;
    let mut point = false;
    while let Some(&b) = s.get(i) {
        if b.is_ascii_digit() {
            mantissa = mantissa * 10 + u64::from(b - b'0');
            digits += 1;
            fraction += usize::from(point);
        } else if b == DEC && !point {
            point = true;
        } else {
            break;
        }
        i += 1;
    }
    (digits > 0).then_some((mantissa, fraction, i))
}

/// The digits of a plain decimal at `s[i..]` (after its sign) as [`one_load`] gives them, read as
/// a run before the separator and a run after it; `None` for none or more than 15.
#[inline]
fn digit_runs<const DEC: u8>(s: &[u8], mut i: usize) -> Option<(u64, usize, usize)> {
    let (int, int_digits) = digit_run(s, i);
    if int_digits > 15 {
        return None;
    }
    i += int_digits;
    if s.get(i) != Some(&DEC) {
        return (int_digits > 0).then_some((int, 0, i));
    }
    let (frac, frac_digits) = digit_run(s, i + 1);
    let digits = int_digits + frac_digits;
    if digits == 0 || digits > 15 {
        return None;
    }
    Some((
        int * POW10_U64[frac_digits] + frac,
        frac_digits,
        i + 1 + frac_digits,
    ))
}

/// The run of ASCII digits at `s[i..]`: its value and its length, the length capped at 16 (a run
/// of 16 or more is past the fast path's 15 digits, and its value is then meaningless).
///
/// Eight bytes at a time in a `u64`, as [`one_load`]; `s` holds at least 8 bytes.
#[inline(always)]
fn digit_run(s: &[u8], i: usize) -> (u64, usize) {
    let t = load8(s, i).unwrap_or(0) ^ ZEROS;
    let n = first_flagged(not_digits(t));
    if n < 8 {
        return (digits_value(t, n), n);
    }
    let high = digits_value(t, 8);
    let t = load8(s, i + 8).unwrap_or(0) ^ ZEROS;
    let m = first_flagged(not_digits(t));
    (high * POW10_U64[m] + digits_value(t, m), 8 + m)
}

/// Eight bytes of `s` from `i`, the first in the lowest byte (SWAR: a byte a lane), bytes past
/// the end of `s` 0 (not a digit, not a separator); `None` when `s` is shorter than 8 bytes.
#[inline(always)]
fn load8(s: &[u8], i: usize) -> Option<u64> {
    let word = |at: usize| u64::from_le_bytes(s[at..at + 8].try_into().unwrap());
    if i + 8 <= s.len() {
        Some(word(i))
    } else if s.len() >= 8 && i <= s.len() {
        // The last eight bytes, shifted down so that `s[i]` is the lowest: the last number of a
        // line read on its own takes one load too.
        Some(
            word(s.len() - 8)
                .checked_shr(8 * (i + 8 - s.len()) as u32)
                .unwrap_or(0),
        )
    } else {
        None
    }
}

/// The bytes of `t` (a load XORed with [`ZEROS`]) that are not ASCII digits, flagged in their
/// high nibble: a digit's byte is its value, 0 to 9, and a value plus 6 stays below 16 exactly
/// when it is at most 9. Exact up to and including the first flagged byte, which is all that is
/// read of it: adding 6 carries into the next byte only out of a byte of 0xFA or more, itself
/// flagged.
#[inline(always)]
fn not_digits(t: u64) -> u64 {
    (t | t.wrapping_add(0x0606_0606_0606_0606)) & 0xF0F0_F0F0_F0F0_F0F0
}

/// The index of the first flagged byte, from the lowest (8 if none).
#[inline(always)]
fn first_flagged(flags: u64) -> usize {
    (flags.trailing_zeros() / 8) as usize
}

/// The value of the first `n` (0 to 8) bytes of `t`, digit values 0 to 9, the first the most
/// significant. Shifted up by 8 - n bytes they are the eight digits of the same number with
/// leading zeros (the bytes after them are shifted out), which the usual three multiplications
/// combine: pairs (10 a + b, each at most 99, no carry), then 10^6 p0 + 10^4 p1 + 100 p2 + p3 in
/// the high half of two products whose low halves stay below 2^32.
#[inline(always)]
fn digits_value(t: u64, n: usize) -> u64 {
    const PAIRS: u64 = 0x0000_00FF_0000_00FF;
    let Some(d) = t.checked_shl(8 * (8 - n as u32)) else {
        return 0; // n == 0
    };
    let d = d.wrapping_mul(10).wrapping_add(d >> 8);
    ((d & PAIRS)
        .wrapping_mul(100 + (1_000_000 << 32))
        .wrapping_add(((d >> 16) & PAIRS).wrapping_mul(1 + (10_000 << 32))))
        >> 32
}

fn partial(s: &[u8]) -> Option<(f64, usize)> {
    match fast_float2::parse_partial::<f64, _>(s) {
        Ok((v, n)) if n > 0 => Some((v, n)),
        _ => None,
    }
}

/// `fast-float2` on a copy of the start of `s` with its comma as the decimal point.
#[cold]
fn partial_with_comma(s: &[u8]) -> Option<(f64, usize)> {
    let mut buf = [0u8; MAX_COMMA_NUMBER_BYTES];
    let n = s.len().min(MAX_COMMA_NUMBER_BYTES);
    for (b, &c) in buf.iter_mut().zip(&s[..n]) {
        *b = match c {
            b',' => b'.',
            // A point is not part of a decimal-comma number; `#` stops the parser.
            b'.' => b'#',
            c => c,
        };
    }
    partial(&buf[..n])
}

/// What one cell holds.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Cell {
    Number(f64),
    /// Blank, or `NaN` in any case.
    Missing,
    NotNumber,
}

/// The whole of one (unquoted, trimmed) cell.
pub(crate) fn read_cell(cell: &[u8], comma: bool) -> Cell {
    if cell.is_empty() || cell.eq_ignore_ascii_case(b"nan") {
        return Cell::Missing;
    }
    let parsed = if comma {
        parse_number::<b','>(cell)
    } else {
        parse_number::<b'.'>(cell)
    };
    match parsed {
        Some((v, n)) if n == cell.len() && !v.is_nan() => Cell::Number(v),
        _ => Cell::NotNumber,
    }
}

#[cfg(test)]
mod tests;
