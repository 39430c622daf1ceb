//! The fields of one record, RFC 4180 quoting included: the reader's careful path, taken for a
//! header, a quoted field, a decimal comma's detection, a missing cell or a refusal (plain
//! numbers take the fast path in `text.rs`).

/// How fields are separated.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Delimiter {
    Byte(u8),
    /// Runs of spaces and tabs.
    Whitespace,
}

/// Blanks between fields: spaces, tabs and the CR of a CRLF line end.
#[inline]
pub(crate) fn is_blank(b: u8) -> bool {
    matches!(b, b' ' | b'\t' | b'\r' | b'\x0b' | b'\x0c')
}

/// One field of a record: bytes `start..end` (inside the quotes of a quoted field).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct Span {
    pub start: usize,
    pub end: usize,
    /// A quoted field holding doubled quotes (`""`), to be unescaped.
    pub doubled: bool,
}

/// How a record ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum End {
    /// Every field read; `trailing` when the last delimiter had no field after it.
    Complete { trailing: bool },
    /// A quoted field is still open at the end: the record goes on after the newline.
    Open,
}

/// A malformed record: the byte offset and what is wrong there.
pub(crate) type Malformed = (usize, &'static str);

/// Split `text` into `out`. A quoted field starts with `"` (after blanks), ends at a lone `"`,
/// and may hold delimiters, `#`, newlines and doubled quotes; outside quotes `#` starts a
/// comment, and a quote inside an unquoted field is malformed (RFC 4180 quotes the whole field).
pub(crate) fn split(
    text: &[u8],
    delimiter: Delimiter,
    out: &mut Vec<Span>,
) -> Result<End, Malformed> {
    out.clear();
    let blank = |b: u8| is_blank(b) && Delimiter::Byte(b) != delimiter;
    let is_delimiter = |b: u8| Delimiter::Byte(b) == delimiter;
    let n = text.len();
    let skip = |mut p: usize| {
        while p < n && blank(text[p]) {
            p += 1;
        }
        p
    };
    let mut p = skip(0);
    if p == n || text[p] == b'#' {
        return Ok(End::Complete { trailing: false });
    }
    loop {
        if p < n && text[p] == b'"' {
            let start = p + 1;
            let mut q = start;
            let mut doubled = false;
            loop {
                match memchr::memchr(b'"', &text[q..]) {
                    None => return Ok(End::Open),
                    Some(i) if q + i + 1 < n && text[q + i + 1] == b'"' => {
                        doubled = true;
                        q += i + 2;
                    }
                    Some(i) => {
                        q += i;
                        break;
                    }
                }
            }
            out.push(Span {
                start,
                end: q,
                doubled,
            });
            p = q + 1;
            let after = p;
            p = skip(p);
            if p < n && text[p] != b'#' && !is_delimiter(text[p]) {
                let separated = delimiter == Delimiter::Whitespace && p > after;
                if !separated {
                    return Err((p, "text after the closing quote of a quoted field"));
                }
                continue;
            }
        } else {
            let start = p;
            while p < n {
                let b = text[p];
                if b == b'#' || is_delimiter(b) || (delimiter == Delimiter::Whitespace && blank(b))
                {
                    break;
                }
                if b == b'"' {
                    return Err((
                        p,
                        "a quote inside an unquoted field (RFC 4180: quote the whole field, double the quote)",
                    ));
                }
                p += 1;
            }
            let mut end = p;
            while end > start && blank(text[end - 1]) {
                end -= 1;
            }
            out.push(Span {
                start,
                end,
                doubled: false,
            });
            p = skip(p);
        }
        if p == n || text[p] == b'#' {
            return Ok(End::Complete { trailing: false });
        }
        if is_delimiter(text[p]) {
            p = skip(p + 1);
            if p == n || text[p] == b'#' {
                return Ok(End::Complete { trailing: true });
            }
        } else if delimiter != Delimiter::Whitespace {
            return Err((p, "is not followed by a delimiter"));
        }
    }
}

/// The bytes of a field, unescaped into `scratch` when it holds doubled quotes, blanks trimmed.
pub(crate) fn field<'a>(text: &'a [u8], span: Span, scratch: &'a mut Vec<u8>) -> &'a [u8] {
    let raw = &text[span.start..span.end];
    let bytes: &[u8] = if span.doubled {
        scratch.clear();
        let mut i = 0;
        while i < raw.len() {
            scratch.push(raw[i]);
            i += if raw[i] == b'"' { 2 } else { 1 };
        }
        scratch
    } else {
        raw
    };
    let first = bytes.iter().position(|b| !is_blank(*b) && *b != b'\n');
    let last = bytes.iter().rposition(|b| !is_blank(*b) && *b != b'\n');
    match (first, last) {
        (Some(a), Some(b)) => &bytes[a..=b],
        _ => &[],
    }
}

/// Separators found outside quotes and before a comment, for a delimiter's detection.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub(crate) struct Separators {
    pub semicolon: bool,
    pub comma: bool,
    pub tab: bool,
    /// A quoted field is still open at the end.
    pub open: bool,
}

pub(crate) fn separators(text: &[u8]) -> Separators {
    let mut s = Separators::default();
    let mut quoted = false;
    for &b in text {
        match (quoted, b) {
            (_, b'"') => quoted = !quoted,
            (true, _) => {}
            (false, b'#') => break,
            (false, b';') => s.semicolon = true,
            (false, b',') => s.comma = true,
            (false, b'\t') => s.tab = true,
            _ => {}
        }
    }
    s.open = quoted;
    s
}

/// Whether a quoted field open at the start of `line` (one physical line) is still open at its
/// end. A doubled quote toggles twice, so counting quotes outside a comment is exact.
pub(crate) fn still_open(line: &[u8]) -> bool {
    let mut quoted = true;
    for i in memchr::memchr2_iter(b'"', b'#', line) {
        match line[i] {
            b'"' => quoted = !quoted,
            _ if !quoted => return false,
            _ => {}
        }
    }
    quoted
}

/// A header name: UTF-8, or Latin-1 when it is not.
pub(crate) fn name(bytes: &[u8]) -> String {
    match std::str::from_utf8(bytes) {
        Ok(s) => s.to_owned(),
        Err(_) => bytes.iter().map(|&b| char::from(b)).collect(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn fields(text: &str, d: Delimiter) -> Result<(Vec<String>, End), Malformed> {
        let mut spans = Vec::new();
        let end = split(text.as_bytes(), d, &mut spans)?;
        let mut scratch = Vec::new();
        let f = spans
            .iter()
            .map(|s| name(field(text.as_bytes(), *s, &mut scratch)))
            .collect();
        Ok((f, end))
    }

    #[test]
    fn rfc_4180_fields() {
        let c = Delimiter::Byte(b',');
        let done = End::Complete { trailing: false };
        assert_eq!(
            fields(r#""a ""b""", c ,"x,y" # c"#, c).unwrap(),
            (vec![r#"a "b""#.into(), "c".into(), "x,y".into()], done)
        );
        assert_eq!(
            fields("1,,3,", c).unwrap(),
            (
                vec!["1".into(), "".into(), "3".into()],
                End::Complete { trailing: true }
            )
        );
        assert_eq!(fields("\"a\nb\",\"c", c).unwrap().1, End::Open);
        assert!(fields("ab\"c\",d", c).is_err());
        assert!(fields("\"a\"b,c", c).is_err());
        assert_eq!(
            fields("\"a b\"  \"c\"\t1", Delimiter::Whitespace)
                .unwrap()
                .0,
            vec!["a b", "c", "1"]
        );
        assert_eq!(
            fields("1\t\t3", Delimiter::Byte(b'\t')).unwrap().0,
            vec!["1", "", "3"]
        );
    }

    #[test]
    fn open_quotes_are_followed_across_lines() {
        assert!(still_open(b"abc"));
        assert!(!still_open(b"b\",c"));
        assert!(still_open(b"b\"\"c"));
        assert!(!still_open(b"b\" # \""));
        assert!(still_open(b"# inside quotes"));
        let s = separators(b"\"a;b,c\",1\t2 # ;");
        assert!(s.comma && s.tab && !s.semicolon && !s.open);
    }
}
