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

/// The eight-at-a-time digits against `str::parse` on decimals of 0 to 20 digits, leading
/// zeros, a sign or none, every follower the reader meets (a delimiter, a line end, an
/// exponent, a digit past the limit, the end of the buffer), at every offset in a buffer so
/// that both the full and the short loads are taken.
#[test]
fn plain_decimals_read_eight_digits_at_a_time_as_the_standard_parser_does() {
    let mut rng = crate::spectral::synthetic::SplitMix64::new(11);
    let mut checked = 0;
    for _ in 0..400_000 {
        let int = (rng.next_u64() % 18) as usize;
        let frac = (rng.next_u64() % 18) as usize;
        let point = rng.next_u64() % 4 != 0;
        let mut t = String::new();
        match rng.next_u64() % 4 {
            0 => t.push('-'),
            1 => t.push('+'),
            _ => {}
        }
        let zeros = rng.next_u64() % 3 == 0;
        for d in 0..int + if point { 0 } else { frac } {
            let digit = if zeros && d < 4 {
                0
            } else {
                rng.next_u64() % 10
            };
            t.push(char::from(b'0' + digit as u8));
        }
        if point {
            t.push('.');
            for _ in 0..frac {
                t.push(char::from(b'0' + (rng.next_u64() % 10) as u8));
            }
        }
        let follower = [",", ";", "\n", "\r\n", " ", "e5", "E-2", "", "x", "-"];
        let follow = follower[(rng.next_u64() % follower.len() as u64) as usize];
        let lead = "1234567,"[..(rng.next_u64() % 9) as usize].to_owned();
        let buf = format!("{lead}{t}{follow}");
        let got = plain_decimal::<b'.'>(buf.as_bytes(), lead.len());
        let digits = t.bytes().filter(u8::is_ascii_digit).count();
        let plain = (1..=15).contains(&digits);
        match (got, t.parse::<f64>()) {
            (Some((v, end)), Ok(want)) if plain => {
                assert_eq!(v.to_bits(), want.to_bits(), "{buf:?}");
                assert_eq!(end, lead.len() + t.len(), "{buf:?}");
                checked += 1;
            }
            (None, _) if !plain => {}
            (got, want) => panic!("{buf:?}: {got:?}, str::parse {want:?}"),
        }
        // Through `parse_number` (the fallback included: exponents, more than 15 digits)
        // too, with a decimal comma (where a `,` after the number is not a part of it).
        if follow == "," {
            continue;
        }
        let c = format!("{}{follow}", t.replace('.', ","));
        let spelled = if follow.starts_with(['e', 'E']) {
            format!("{t}{follow}")
        } else {
            t.clone()
        };
        match (parse_number::<b','>(c.as_bytes()), spelled.parse::<f64>()) {
            (Some((v, n)), Ok(want)) => {
                assert_eq!((v.to_bits(), n), (want.to_bits(), spelled.len()), "{c:?}");
            }
            (None, Err(_)) => {}
            (got, want) => panic!("{c:?}: {got:?}, str::parse {want:?}"),
        }
    }
    assert!(checked > 100_000, "{checked}");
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

/// Both numbers of a two-field reading ([`two_plain_decimals`]) against [`plain_decimal`] on each
/// field alone, bit for bit: it must read every pair whose fields are plain decimals of at most
/// eight bytes after the sign (the bench's lines), and either read a pair as `plain_decimal`
/// reads both fields whole or leave it. The fields run over every spelling of up to five bytes
/// of 13 symbols (digits, both separators, signs, an exponent, a blank, `\r`, and bytes beside
/// the digits: `/`, `:` and 0xFA, whose sum with 6 carries), each beside a pair of a million
/// random ones of up to eleven bytes, after bytes of any value (the load takes some of them).
#[cfg(target_arch = "x86_64")]
#[test]
fn two_fields_read_at_once_as_each_alone() {
    const SYMBOLS: &[u8] = b"0597.,-+e \r/:\xFA";
    fn spelling(mut k: usize, len: usize) -> Vec<u8> {
        (0..len)
            .map(|_| {
                let b = SYMBOLS[k % SYMBOLS.len()];
                k /= SYMBOLS.len();
                b
            })
            .collect()
    }
    fn check<const DEC: u8>(lead: &[u8], a: &[u8], b: &[u8], counts: &mut [usize; 2]) {
        let delimiter = if DEC == b',' { b';' } else { b',' };
        let mut s = lead.to_vec();
        let p0 = s.len();
        s.extend_from_slice(a);
        let q0 = s.len();
        s.push(delimiter);
        let p1 = s.len();
        s.extend_from_slice(b);
        let q1 = s.len();
        s.push(b'\n');
        let whole = |p: usize, q: usize| match plain_decimal::<DEC>(&s, p) {
            Some((v, end)) if end == q => Some(v),
            _ => None,
        };
        let short = |f: &[u8]| f.len() - usize::from(matches!(f.first(), Some(b'-' | b'+'))) <= 8;
        let want = whole(p0, q0).zip(whole(p1, q1));
        match (two_plain_decimals::<DEC>(&s, (p0, q0), (p1, q1)), want) {
            (Some((x, y)), Some((v, w))) => {
                assert_eq!(
                    (x.to_bits(), y.to_bits()),
                    (v.to_bits(), w.to_bits()),
                    "{s:?}"
                );
                counts[0] += 1;
            }
            (None, Some(_)) if !(short(a) && short(b)) => {}
            (None, None) => counts[1] += 1,
            (got, want) => panic!(
                "{:?}: {got:?}, each alone {want:?}",
                String::from_utf8_lossy(&s)
            ),
        }
    }
    let mut rng = crate::spectral::synthetic::SplitMix64::new(2);
    let mut lead = [0u8; 9];
    let mut counts = [0usize; 2];
    let fixed: [&[u8]; 4] = [b"-0.001946", b"1999.9", b"5", b"+12345678"];
    for len in 0..=5 {
        for k in 0..SYMBOLS.len().pow(len as u32) {
            let field = spelling(k, len);
            lead.iter_mut().for_each(|b| *b = rng.next_u64() as u8);
            let other = fixed[k % fixed.len()];
            check::<b'.'>(&lead, &field, other, &mut counts);
            check::<b'.'>(&lead, other, &field, &mut counts);
            let comma: Vec<u8> = other
                .iter()
                .map(|&b| if b == b'.' { b',' } else { b })
                .collect();
            check::<b','>(&lead, &field, &comma, &mut counts);
        }
    }
    let random = |rng: &mut crate::spectral::synthetic::SplitMix64| -> Vec<u8> {
        let len = (rng.next_u64() % 12) as usize;
        let mut f: Vec<u8> = (0..len)
            .map(|_| match rng.next_u64() % 16 {
                0 => b'.',
                1 => SYMBOLS[(rng.next_u64() % SYMBOLS.len() as u64) as usize],
                _ => b'0' + (rng.next_u64() % 10) as u8,
            })
            .collect();
        if rng.next_u64() % 3 == 0 {
            f.insert(0, b'-');
        }
        f
    };
    for _ in 0..1_000_000 {
        lead.iter_mut().for_each(|b| *b = rng.next_u64() as u8);
        let (a, b) = (random(&mut rng), random(&mut rng));
        check::<b'.'>(
            &lead[..8 + (rng.next_u64() % 2) as usize],
            &a,
            &b,
            &mut counts,
        );
    }
    assert!(counts[0] > 250_000 && counts[1] > 1_000_000, "{counts:?}");
}
