//! The coding of an answer, negotiated from the request's `Accept-Encoding` (RFC 9110 §12.5.3,
//! q-values §12.4.2): zstd, br or gzip by the client's q-values, zstd before br before gzip where
//! they are equal, `identity` otherwise (see the parent module's documentation).

use axum::extract::FromRequestParts;
use axum::http::request::Parts;
use axum::http::{header, HeaderMap};
use std::convert::Infallible;

/// A content coding of an answer.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Coding {
    Identity,
    Gzip,
    Br,
    Zstd,
}

impl Coding {
    /// The coding's name, as in `Content-Encoding`.
    pub fn name(self) -> &'static str {
        match self {
            Coding::Identity => "identity",
            Coding::Gzip => "gzip",
            Coding::Br => "br",
            Coding::Zstd => "zstd",
        }
    }
}

/// A q-value in thousandths (0..=1000), RFC 9110 §12.4.2: `0`, `0.` and up to three digits, or
/// `1`, `1.` and up to three zeros. `None` when `s` is not one.
fn qvalue(s: &str) -> Option<u16> {
    let (int, frac) = match s.split_once('.') {
        Some((i, f)) => (i, f),
        None => (s, ""),
    };
    if frac.len() > 3 || !frac.bytes().all(|b| b.is_ascii_digit()) {
        return None;
    }
    let thousandths = frac
        .bytes()
        .chain(std::iter::repeat(b'0'))
        .take(3)
        .fold(0u16, |acc, b| acc * 10 + u16::from(b - b'0'));
    match int {
        "0" => Some(thousandths),
        "1" if thousandths == 0 => Some(1000),
        _ => None,
    }
}

/// The coding for an answer to a request with these headers: see the module's documentation.
/// An element of the header that is not `coding[;q=qvalue]` is passed over.
pub fn negotiate(headers: &HeaderMap) -> Coding {
    // q-values of zstd, br, gzip, identity and `*`, as given (None: not named).
    let mut q: [Option<u16>; 5] = [None; 5];
    let mut any = false;
    for value in headers.get_all(header::ACCEPT_ENCODING) {
        let Ok(value) = value.to_str() else { continue };
        for element in value.split(',') {
            let mut params = element.split(';');
            let name = params.next().unwrap_or("").trim();
            if name.is_empty() {
                continue;
            }
            let mut weight = Some(1000);
            for p in params {
                weight = match p.trim().split_once('=') {
                    Some((k, v)) if k.trim().eq_ignore_ascii_case("q") => qvalue(v.trim()),
                    _ => None,
                };
            }
            let Some(weight) = weight else { continue };
            let slot = match name.to_ascii_lowercase().as_str() {
                "zstd" => 0,
                "br" => 1,
                "gzip" | "x-gzip" => 2,
                "identity" => 3,
                "*" => 4,
                _ => {
                    any = true;
                    continue;
                }
            };
            any = true;
            // Named twice: the higher weight stands.
            q[slot] = Some(q[slot].map_or(weight, |w| w.max(weight)));
        }
    }
    if !any {
        return Coding::Identity;
    }
    let star = q[4];
    let weight = |i: usize| q[i].or(star).unwrap_or(0);
    let mut best = (Coding::Identity, 0);
    for (i, coding) in [Coding::Zstd, Coding::Br, Coding::Gzip]
        .into_iter()
        .enumerate()
    {
        if weight(i) > best.1 {
            best = (coding, weight(i));
        }
    }
    // identity named (or through `*`) with a higher weight than every coding: the client
    // prefers it. Not named, it is acceptable but the last choice (§12.5.3).
    match q[3].or(star) {
        Some(w) if w > best.1 => Coding::Identity,
        _ => best.0,
    }
}

/// The coding negotiated for this request, as an extractor.
#[derive(Debug, Clone, Copy)]
pub struct AcceptEncoding(pub Coding);

impl<S: Send + Sync> FromRequestParts<S> for AcceptEncoding {
    type Rejection = Infallible;

    async fn from_request_parts(parts: &mut Parts, _: &S) -> Result<Self, Infallible> {
        Ok(AcceptEncoding(negotiate(&parts.headers)))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pick(values: &[&str]) -> Coding {
        negotiate(&crate::http::header_values(header::ACCEPT_ENCODING, values))
    }

    #[test]
    fn qvalues_are_read_as_rfc_9110_writes_them() {
        for (s, want) in [
            ("0", Some(0)),
            ("0.", Some(0)),
            ("0.5", Some(500)),
            ("0.05", Some(50)),
            ("0.001", Some(1)),
            ("1", Some(1000)),
            ("1.", Some(1000)),
            ("1.000", Some(1000)),
            ("1.001", None),
            ("0.0001", None),
            ("2", None),
            (".5", None),
            ("-1", None),
            ("0.5x", None),
            ("", None),
        ] {
            assert_eq!(qvalue(s), want, "{s:?}");
        }
    }

    #[test]
    fn codings_are_chosen_by_q_values_then_zstd_br_gzip() {
        use Coding::*;
        for (values, want) in [
            (&[][..], Identity),
            (&[""][..], Identity),
            (&["gzip"][..], Gzip),
            (&["GZIP"][..], Gzip),
            (&["x-gzip"][..], Gzip),
            (&["gzip, deflate"][..], Gzip),
            (&["gzip, deflate, br"][..], Br),
            (&["gzip, deflate, br, zstd"][..], Zstd),
            (&["gzip", "br"][..], Br),
            (&["deflate"][..], Identity),
            (&["compress, deflate"][..], Identity),
            (&["br;q=0.9, gzip"][..], Gzip),
            (&["zstd;q=0.1, br;q=0.2, gzip;q=0.3"][..], Gzip),
            (&["zstd;q=0.5, br;q=0.5"][..], Zstd),
            (&["gzip ; q=0.5"][..], Gzip),
            (&["gzip;Q=0.5"][..], Gzip),
            (&["*"][..], Zstd),
            (&["*;q=0.5, zstd;q=0"][..], Br),
            (&["*;q=0, gzip"][..], Gzip),
            (&["gzip;q=0"][..], Identity),
            (&["gzip;q=0.5, identity"][..], Identity),
            (&["gzip;q=0.5, identity;q=0.5"][..], Gzip),
            (&["gzip, identity;q=0"][..], Gzip),
            // Nothing acceptable, identity refused: answered without coding all the same.
            (&["identity;q=0"][..], Identity),
            (&["*;q=0"][..], Identity),
            (&["deflate, identity;q=0"][..], Identity),
            // An element that is not coding[;q=qvalue] is passed over, not the header.
            (&["gzip;q=2, br"][..], Br),
            (&["gzip;level=9"][..], Identity),
            (&["gzip;q=0.5;q=x"][..], Identity),
            (&[",, gzip ,"][..], Gzip),
            (&["gzip, gzip;q=0"][..], Gzip),
        ] {
            assert_eq!(pick(values), want, "{values:?}");
        }
    }
}
