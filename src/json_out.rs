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
    let start = LAST_LEN.get().clamp(MIN_START_BYTES, MAX_START_BYTES);
    // The serializer owns the buffer (not `&mut Buf`): through `&mut W` every write went
    // through std's forwarding `write_all`, not inlined (2.6 % of a request in perf).
    let mut serializer = serde_json::Serializer::new(Buf(Vec::with_capacity(start + start / 16)));
    // The compact form, so a kept value's JSON text is the text it would write.
    crate::spectral::kept::json_text(|| value.serialize(&mut serializer))?;
    let buf = serializer.into_inner().0;
    LAST_LEN.set(buf.len());
    Ok(buf)
}

/// A `Vec<u8>` taking short writes with inlined moves (see the module's documentation).
#[derive(Debug, Default)]
pub struct Buf(pub Vec<u8>);

impl Buf {
    /// Append `bytes`.
    #[inline(always)]
    pub fn push(&mut self, bytes: &[u8]) {
        let n = bytes.len();
        if !(4..=32).contains(&n) {
            self.0.extend_from_slice(bytes);
            return;
        }
        let v = &mut self.0;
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
                let mut b = Buf(source[100..100 + prefix].to_vec());
                b.write_all(&source[..n]).unwrap();
                let mut want = source[100..100 + prefix].to_vec();
                want.extend_from_slice(&source[..n]);
                assert_eq!(b.0, want, "prefix {prefix}, {n} bytes");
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
