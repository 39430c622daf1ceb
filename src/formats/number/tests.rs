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
