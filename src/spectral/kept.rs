//! A value that many reports share — a vehicle's inertance spectra at a speed, its frequency grid
//! — held once, with its JSON text written once.
//!
//! A kept frequency model ([`super::models`]) answers the same vehicle on the same grid request
//! after request, whatever the road: at a given speed its inertance spectra (magnitude and phase
//! at every grid point) are the same bits each time, and so is their JSON. In the report of the
//! load bench's profile those spectra and the grid are 6 000 of the 10 700 numbers written,
//! about half of the JSON's formatting and the `atan2` and `hypot` of every point. A [`Kept`]
//! value is shared by every report that holds it (an `Arc`), and the first JSON answer written
//! with it keeps its text, which the next answers copy.
//!
//! The text is used only by [`json_text`]'s caller (the service's JSON writer, serde_json's
//! compact form): to any other serializer (pretty JSON, `serde_json::to_value`) a kept value is
//! the value itself, so every output has the bytes it would have without it. The text ([`Text`])
//! also keeps the forms another layer derives from it, each made once: a compressed answer's
//! coding of it, copied into every answer that holds the text (`http::compress`).

use serde::{Serialize, Serializer};
use serde_json::value::RawValue;
use std::cell::{Cell, RefCell};
use std::fmt;
use std::ops::Deref;
use std::sync::{Arc, OnceLock};

/// A shared value and its compact JSON text, written at its first JSON answer.
pub struct Kept<T>(Arc<Shared<T>>);

struct Shared<T> {
    value: T,
    /// `None` for a value serde_json refuses (not expected: every kept value is numbers).
    text: OnceLock<Option<Text>>,
}

/// How many forms of a kept text another layer may keep with it ([`Text::derived`]): the
/// service's compressed answers keep its gzip and its zstd coding.
pub const DERIVED_FORMS: usize = 2;

/// A kept value's JSON text, shared by the answers that hold it, with the forms another layer
/// derives from it (a compressed answer's coding of it), each made once.
#[derive(Clone)]
pub struct Text(Arc<TextShared>);

struct TextShared {
    json: Box<RawValue>,
    derived: [OnceLock<Box<[u8]>>; DERIVED_FORMS],
}

impl Text {
    /// The JSON text, as an answer holds it.
    pub fn as_bytes(&self) -> &[u8] {
        self.0.json.get().as_bytes()
    }

    /// Form `slot` (below [`DERIVED_FORMS`]) of the text: `make`'s of the text, made at the first
    /// call and kept. Every caller of one slot must make the same form.
    ///
    /// # Panics
    /// If `slot` is [`DERIVED_FORMS`] or more.
    pub fn derived(&self, slot: usize, make: impl FnOnce(&[u8]) -> Box<[u8]>) -> &[u8] {
        self.0.derived[slot].get_or_init(|| make(self.as_bytes()))
    }

    /// Whether both are the one shared text.
    pub fn same(a: &Self, b: &Self) -> bool {
        Arc::ptr_eq(&a.0, &b.0)
    }
}

impl fmt::Debug for Text {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "Text({} bytes)", self.as_bytes().len())
    }
}

impl<T> Kept<T> {
    pub fn new(value: T) -> Self {
        Self(Arc::new(Shared {
            value,
            text: OnceLock::new(),
        }))
    }

    /// Whether both hold the one shared value (not only equal ones).
    pub fn same(a: &Self, b: &Self) -> bool {
        Arc::ptr_eq(&a.0, &b.0)
    }

    /// Whether its JSON text has been written.
    #[cfg(test)]
    pub(crate) fn has_text(&self) -> bool {
        self.0.text.get().is_some()
    }
}

impl<T> Deref for Kept<T> {
    type Target = T;

    fn deref(&self) -> &T {
        &self.0.value
    }
}

impl<T> Clone for Kept<T> {
    fn clone(&self) -> Self {
        Self(Arc::clone(&self.0))
    }
}

impl<T: fmt::Debug> fmt::Debug for Kept<T> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        self.0.value.fmt(f)
    }
}

/// By value, as the value itself compares.
impl<T: PartialEq> PartialEq for Kept<T> {
    fn eq(&self, other: &Self) -> bool {
        self.0.value == other.0.value
    }
}

impl<T: Serialize> Serialize for Kept<T> {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        if JSON_TEXT.get() {
            let text = self.0.text.get_or_init(|| {
                let json = serde_json::value::to_raw_value(&self.0.value).ok()?;
                Some(Text(Arc::new(TextShared {
                    json,
                    derived: Default::default(),
                })))
            });
            if let Some(text) = text {
                WRITTEN.with_borrow_mut(|w| w.push(text.clone()));
                return text.0.json.serialize(serializer);
            }
        }
        self.0.value.serialize(serializer)
    }
}

thread_local! {
    /// Set while [`json_text`] runs on this thread.
    static JSON_TEXT: Cell<bool> = const { Cell::new(false) };
    /// The texts written while it runs, in order.
    static WRITTEN: RefCell<Vec<Text>> = const { RefCell::new(Vec::new()) };
}

/// Whether this thread is inside [`json_text`], where a [`Kept`] value writes its kept text.
pub(crate) fn writing_text() -> bool {
    JSON_TEXT.get()
}

/// `write()` with every [`Kept`] value serialised as its kept JSON text, and the texts it wrote,
/// in the order written: for a `write` that serialises to serde_json's compact JSON, and
/// nothing else (to a pretty or any other serializer, the text would be that of another format).
pub fn json_text<R>(write: impl FnOnce() -> R) -> (R, Vec<Text>) {
    /// Restores the flag and an outer call's list however `write` ends.
    struct Restore {
        flag: bool,
        outer: Vec<Text>,
    }
    impl Drop for Restore {
        fn drop(&mut self) {
            JSON_TEXT.set(self.flag);
            WRITTEN.set(std::mem::take(&mut self.outer));
        }
    }
    let restore = Restore {
        flag: JSON_TEXT.replace(true),
        outer: WRITTEN.take(),
    };
    let r = write();
    let written = WRITTEN.take();
    drop(restore);
    (r, written)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Serialize)]
    struct Plain {
        a: f64,
        grid: Vec<f64>,
        b: Vec<Vec<f64>>,
    }

    #[derive(Serialize)]
    struct Answer {
        a: f64,
        grid: Kept<Vec<f64>>,
        b: Vec<Kept<Vec<f64>>>,
    }

    fn answer() -> Answer {
        let grid = Kept::new(vec![0.1, -0.0, 1e-300, 123_456.789, f64::MIN_POSITIVE]);
        Answer {
            a: 2.5,
            b: vec![grid.clone(), Kept::new(vec![]), grid.clone()],
            grid,
        }
    }

    /// With its text or without it, compact or pretty, a kept value writes what the value itself
    /// writes, the first time and the times after.
    #[test]
    fn a_kept_value_writes_the_bytes_of_the_value_itself() {
        let kept = answer();
        let plain = Plain {
            a: 2.5,
            grid: kept.grid.to_vec(),
            b: vec![kept.grid.to_vec(), vec![], kept.grid.to_vec()],
        };
        let want = serde_json::to_vec(&plain).unwrap();
        assert_eq!(serde_json::to_vec(&kept).unwrap(), want);
        assert!(!kept.grid.has_text(), "outside json_text, no text is kept");
        for _ in 0..2 {
            let (bytes, written) = json_text(|| serde_json::to_vec(&kept).unwrap());
            assert_eq!(bytes, want);
            // The grid three times (once as itself, twice in `b`), then the empty one.
            assert_eq!(written.len(), 4);
            assert!(Text::same(&written[0], &written[1]) && Text::same(&written[0], &written[3]));
            assert_eq!(written[2].as_bytes(), b"[]");
            assert_eq!(
                written[0].as_bytes(),
                &serde_json::to_vec(&*kept.grid).unwrap()[..]
            );
            assert!(kept.grid.has_text());
        }
        // Once it has its text, the other serializers still get the value.
        assert_eq!(
            serde_json::to_vec_pretty(&kept).unwrap(),
            serde_json::to_vec_pretty(&plain).unwrap()
        );
        assert_eq!(
            serde_json::to_value(&kept).unwrap(),
            serde_json::to_value(&plain).unwrap()
        );
    }

    #[test]
    fn the_flag_is_restored_after_a_panic() {
        let caught = std::panic::catch_unwind(|| json_text(|| panic!("inside")));
        assert!(caught.is_err());
        assert!(!JSON_TEXT.get());
        let kept = Kept::new(vec![1.5]);
        let ((inner, _), outer) = json_text(|| {
            serde_json::to_vec(&kept).unwrap();
            json_text(|| serde_json::to_vec(&kept).unwrap())
        });
        assert_eq!(inner, b"[1.5]");
        assert_eq!(outer.len(), 1, "the inner call's texts are its own");
        assert!(
            !JSON_TEXT.get(),
            "nested: the outer call restores what it found"
        );
    }
}
