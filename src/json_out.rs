//! JSON answers written into one buffer without a call to `memcpy` for each number.
//!
//! serde_json writes a report as thousands of short pieces (each number formatted by zmij into a
//! stack buffer, then `write_all` of its 1 to 24 bytes): into a `Vec<u8>` each is
//! `extend_from_slice` of a length known only at run time, a call to libc's `memmove` a number,
//! which a perf profile of the server found costing 4 % of an uncompressed request (about as much
//! as the formatting itself). [`Buf`] copies a piece of 4 to 32 bytes with two fixed-size moves
//! instead (its head and its tail, overlapping), which the compiler inlines; the bytes written
//! are the same. The buffer starts at the size of the last answer written on the thread
//! ([`to_vec`]), so that a large report is not grown by doubling (a copy at each step, and fresh
//! pages to fault in).
//!
//! [`to_json`] also says where the answer holds kept texts ([`crate::spectral::kept`]: a kept
//! model's grid and spectra, the same bytes answer after answer), for a coder to copy their
//! coding in rather than code them again (`http::compress`).

use crate::spectral::kept::Text;
use serde::Serialize;
use std::cell::Cell;
use std::io;

/// The most a buffer starts with (a larger answer grows past it as any `Vec`).
const MAX_START_BYTES: usize = 4 << 20;

/// The least a buffer starts with.
const MIN_START_BYTES: usize = 1024;

thread_local! {
    /// The length of the last answer [`to_vec`] wrote on this thread: a capacity hint only.
    static LAST_LEN: Cell<usize> = const { Cell::new(MIN_START_BYTES) };
}

/// `value` as JSON text, the bytes of `serde_json::to_vec`.
///
/// # Errors
/// What `serde_json::to_vec` refuses (a map with keys that are not strings).
pub fn to_vec<T: Serialize + ?Sized>(value: &T) -> Result<Vec<u8>, serde_json::Error> {
    Ok(to_json(value)?.bytes)
}

/// An answer's JSON text, and where in it the kept texts lie that a coder may copy in coded
/// form ([`Text::derived`]).
#[derive(Debug)]
pub struct Json {
    pub bytes: Vec<u8>,
    /// The kept texts of at least [`MIN_SPAN_BYTES`], in order, none overlapping.
    pub kept: Vec<Span>,
}

/// A kept text in an answer: `bytes[at..at + text.as_bytes().len()]` is the text.
#[derive(Debug, Clone)]
pub struct Span {
    pub at: usize,
    pub text: Text,
}

/// The shortest kept text an answer marks as a [`Span`]: a shorter one is coded with the bytes
/// around it (a coded block or frame of its own would cost more than it saves).
pub const MIN_SPAN_BYTES: usize = 1024;

/// [`to_vec`]'s bytes, with the kept texts marked.
///
/// # Errors
/// As [`to_vec`].
pub fn to_json<T: Serialize + ?Sized>(value: &T) -> Result<Json, serde_json::Error> {
    let start = LAST_LEN.get().clamp(MIN_START_BYTES, MAX_START_BYTES);
    // The serializer owns the buffer (not `&mut Buf`): through `&mut W` every write went
    // through std's forwarding `write_all`, not inlined (2.6 % of a request in perf).
    let mut serializer = serde_json::Serializer::new(Buf {
        bytes: Vec::with_capacity(start + start / 16),
        long: Vec::new(),
    });
    // The compact form, so a kept value's JSON text is the text it would write.
    let (written, texts) = crate::spectral::kept::json_text(|| value.serialize(&mut serializer));
    written?;
    let Buf { bytes, long } = serializer.into_inner();
    LAST_LEN.set(bytes.len());
    // Each kept text is written by one `write_all` of its own bytes: found among the long
    // writes by its address, in order.
    let mut kept = Vec::new();
    let mut writes = long.iter();
    for text in texts {
        let t = text.as_bytes();
        if t.len() < MIN_SPAN_BYTES {
            continue;
        }
        let from = (t.as_ptr() as usize, t.len());
        if let Some(&(at, _, _)) = writes.find(|&&(_, ptr, len)| (ptr, len) == from) {
            kept.push(Span { at, text });
        }
    }
    Ok(Json { bytes, kept })
}

/// A `Vec<u8>` taking short writes with inlined moves (see the module's documentation), and
/// noting where each write of [`MIN_SPAN_BYTES`] or more went (offset, source address, length).
#[derive(Debug, Default)]
pub struct Buf {
    pub bytes: Vec<u8>,
    long: Vec<(usize, usize, usize)>,
}

impl Buf {
    /// Append `bytes`.
    #[inline(always)]
    pub fn push(&mut self, bytes: &[u8]) {
        let n = bytes.len();
        if !(4..=32).contains(&n) {
            if n >= MIN_SPAN_BYTES {
                self.long
                    .push((self.bytes.len(), bytes.as_ptr() as usize, n));
            }
            self.bytes.extend_from_slice(bytes);
            return;
        }
        let v = &mut self.bytes;
        let len = v.len();
        // Room for 32 bytes, written over in part and cut back to `n`: two moves of 4, 8 or 16
        // bytes cover any length from 4 to 32 (head and tail overlapping in the middle).
        v.resize(len + 32, 0);
        let dst = &mut v[len..len + 32];
        if n >= 16 {
            dst[..16].copy_from_slice(&bytes[..16]);
            dst[n - 16..n].copy_from_slice(&bytes[n - 16..]);
        } else if n >= 8 {
            dst[..8].copy_from_slice(&bytes[..8]);
            dst[n - 8..n].copy_from_slice(&bytes[n - 8..]);
        } else {
            dst[..4].copy_from_slice(&bytes[..4]);
            dst[n - 4..n].copy_from_slice(&bytes[n - 4..]);
        }
        v.truncate(len + n);
    }
}

impl io::Write for Buf {
    #[inline]
    fn write(&mut self, bytes: &[u8]) -> io::Result<usize> {
        self.push(bytes);
        Ok(bytes.len())
    }

    #[inline]
    fn write_all(&mut self, bytes: &[u8]) -> io::Result<()> {
        self.push(bytes);
        Ok(())
    }

    fn flush(&mut self) -> io::Result<()> {
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::io::Write;

    #[test]
    fn every_length_is_appended_byte_for_byte() {
        // Against a plain Vec, each length from 0 to 40 after each prefix length 0 to 40.
        let source: Vec<u8> = (0..=255u8).cycle().take(200).collect();
        for prefix in 0..40 {
            for n in 0..=40 {
                let mut b = Buf {
                    bytes: source[100..100 + prefix].to_vec(),
                    long: Vec::new(),
                };
                b.write_all(&source[..n]).unwrap();
                let mut want = source[100..100 + prefix].to_vec();
                want.extend_from_slice(&source[..n]);
                assert_eq!(b.bytes, want, "prefix {prefix}, {n} bytes");
            }
        }
    }

    #[test]
    fn to_vec_writes_what_serde_json_writes() {
        let values = serde_json::json!({
            "a": [0.1, -2.5e-300, 1e300, 123456.789, f64::MIN_POSITIVE, -0.0, 5e-324],
            "b": "a string with \"quotes\" and \u{e9}",
            "c": [null, true, 1, -1, u64::MAX],
            "d": {"nested": [[1.5], [], {}]},
        });
        for _ in 0..3 {
            assert_eq!(
                to_vec(&values).unwrap(),
                serde_json::to_vec(&values).unwrap()
            );
        }
    }
}
