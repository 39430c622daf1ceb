//! Numbers as profiles write them: a fast path for plain decimals (with a decimal point or a
//! decimal comma), `fast-float2` for everything else, and the reading of one whole cell.

/// Powers of ten exactly representable as f64.
const POW10: [f64; 16] = [
    1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15,
];

/// Longest number the decimal-comma fallback copies to rewrite its comma (bytes); a longer cell
/// is not a number.
const MAX_COMMA_NUMBER_BYTES: usize = 64;

/// The number at the start of `s` and its length in bytes, or `None` if none starts there;
/// `DEC` is the decimal separator (`b'.'` or `b','`).
///
/// Plain decimals of at most 15 digits (`[-+]ddd[.ddd]`, what profilers write) take Clinger's
/// fast path: the digits as an integer below 2^53 divided by an exact power of ten, one correctly
/// rounded IEEE division, so the result is the nearest double, bit for bit what `fast-float2` (or
/// `str::parse`) returns, at a third of its cost on this input. Everything else — exponents, more
/// digits, `inf` — goes to `fast-float2` (with a decimal comma, on a copy where the comma is a
/// point and a point ends the number: `1.234,5` is not read as a thousands separator).
#[inline]
pub(crate) fn parse_number<const DEC: u8>(s: &[u8]) -> Option<(f64, usize)> {
    let (negative, mut i) = match s.first() {
        Some(b'-') => (true, 1),
        Some(b'+') => (false, 1),
        _ => (false, 0),
    };
    let mut mantissa: u64 = 0;
    let int_start = i;
    while i < s.len() && s[i].is_ascii_digit() {
        mantissa = mantissa
            .wrapping_mul(10)
            .wrapping_add(u64::from(s[i] - b'0'));
        i += 1;
    }
    let mut digits = i - int_start;
    let mut fraction = 0;
    if i < s.len() && s[i] == DEC {
        i += 1;
        let frac_start = i;
        while i < s.len() && s[i].is_ascii_digit() {
            mantissa = mantissa
                .wrapping_mul(10)
                .wrapping_add(u64::from(s[i] - b'0'));
            i += 1;
        }
        fraction = i - frac_start;
        digits += fraction;
    }
    let exponent_follows = i < s.len() && matches!(s[i], b'e' | b'E');
    if digits == 0 || digits > 15 || exponent_follows {
        return if DEC == b'.' {
            partial(s)
        } else {
            partial_with_comma(s)
        };
    }
    // Below 2^53, so exact as i64 and as f64 (i64 converts in one instruction, u64 does not on
    // x86-64); the sign is set after the division so that "-0" stays -0.0.
    let v = (mantissa as i64) as f64 / POW10[fraction];
    Some((f64::from_bits(v.to_bits() | (u64::from(negative) << 63)), i))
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
mod tests {
    use super::*;

    #[test]
    fn the_fast_path_reads_every_decimal_as_the_standard_parser_does() {
        let mut rng = crate::spectral::synthetic::SplitMix64::new(3);
        for _ in 0..200_000 {
            let digits = 1 + (rng.next_u64() % 15) as usize;
            let point = (rng.next_u64() % (digits as u64 + 1)) as usize;
            let mut t = String::new();
            if rng.next_u64() % 2 == 0 {
                t.push('-');
            }
            for d in 0..digits {
                if d == point && d > 0 {
                    t.push('.');
                }
                t.push(char::from(b'0' + (rng.next_u64() % 10) as u8));
            }
            let expected: f64 = t.parse().unwrap();
            let (v, n) = parse_number::<b'.'>(t.as_bytes()).unwrap();
            assert_eq!(v.to_bits(), expected.to_bits(), "{t}");
            assert_eq!(n, t.len());
            // The same digits with a decimal comma read the same.
            let c = t.replace('.', ",");
            let (v, n) = parse_number::<b','>(c.as_bytes()).unwrap();
            assert_eq!(v.to_bits(), expected.to_bits(), "{c}");
            assert_eq!(n, c.len());
        }
        for (t, v) in [
            ("1e3,", 1e3),
            ("12345678901234567890", 12345678901234567890.0),
            (".5", 0.5),
            ("-0", -0.0),
        ] {
            let (got, _) = parse_number::<b'.'>(t.as_bytes()).unwrap();
            assert_eq!(got.to_bits(), f64::to_bits(v), "{t}");
        }
        assert!(
            parse_number::<b'.'>(b"x").is_none()
                && parse_number::<b'.'>(b"-").is_none()
                && parse_number::<b'.'>(b".").is_none()
        );
    }

    #[test]
    fn decimal_comma_cells_read_as_their_point_spelling_and_refuse_points() {
        for (comma, point) in [
            ("583,1370", "583.1370"),
            ("-1,5e-3", "-1.5e-3"),
            ("1234567890,1234567890", "1234567890.1234567890"),
            (",5", ".5"),
        ] {
            let want: f64 = point.parse().unwrap();
            assert_eq!(
                read_cell(comma.as_bytes(), true),
                Cell::Number(want),
                "{comma}"
            );
        }
        for bad in ["1.234,5", "1.5", "1,2,3", "12345678901234567,5.1"] {
            assert_eq!(read_cell(bad.as_bytes(), true), Cell::NotNumber, "{bad}");
        }
        assert_eq!(read_cell(b"1,5", false), Cell::NotNumber);
        assert_eq!(read_cell(b"", false), Cell::Missing);
        assert_eq!(read_cell(b"NaN", true), Cell::Missing);
        assert_eq!(read_cell(b"inf", false), Cell::Number(f64::INFINITY));
    }
}
