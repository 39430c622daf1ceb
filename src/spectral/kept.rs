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
//! the value itself, so every output has the bytes it would have without it.

use serde::{Serialize, Serializer};
use serde_json::value::RawValue;
use std::cell::Cell;
use std::fmt;
use std::ops::Deref;
use std::sync::{Arc, OnceLock};

/// A shared value and its compact JSON text, written at its first JSON answer.
pub struct Kept<T>(Arc<Shared<T>>);

struct Shared<T> {
    value: T,
    /// `None` for a value serde_json refuses (not expected: every kept value is numbers).
    text: OnceLock<Option<Box<RawValue>>>,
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
            let text = self
                .0
                .text
                .get_or_init(|| serde_json::value::to_raw_value(&self.0.value).ok());
            if let Some(text) = text {
                return text.serialize(serializer);
            }
        }
        self.0.value.serialize(serializer)
    }
}

thread_local! {
    /// Set while [`json_text`] runs on this thread.
    static JSON_TEXT: Cell<bool> = const { Cell::new(false) };
}

/// `write()` with every [`Kept`] value serialised as its kept JSON text: for a `write` that
/// serialises to serde_json's compact JSON, and nothing else (to a pretty or any other
/// serializer, the text would be that of another format).
pub fn json_text<R>(write: impl FnOnce() -> R) -> R {
    /// Restores the flag however `write` ends.
    struct Restore(bool);
    impl Drop for Restore {
        fn drop(&mut self) {
            JSON_TEXT.set(self.0);
        }
    }
    let _restore = Restore(JSON_TEXT.replace(true));
    write()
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
            assert_eq!(json_text(|| serde_json::to_vec(&kept).unwrap()), want);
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
        json_text(|| json_text(|| ()));
        assert!(!JSON_TEXT.get(), "nested: the outer call restores what it found");
    }
}
