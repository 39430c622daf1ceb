//! The last few values a computation made, kept for the requests after it: the Welch setup of
//! a segment length, a vehicle's modal table, a vehicle's frequency model on a grid. A service
//! asks for the same ones request after request, and each is the same bits every time, so a
//! kept one gives exactly the answer a new one would.

use std::convert::Infallible;
use std::sync::{Arc, Mutex, PoisonError};

/// At most `capacity` values, the most recently used last.
pub(crate) struct Recent<T> {
    capacity: usize,
    values: Mutex<Vec<Arc<T>>>,
}

impl<T> std::fmt::Debug for Recent<T> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Recent")
            .field("capacity", &self.capacity)
            .finish_non_exhaustive()
    }
}

impl<T> Recent<T> {
    pub(crate) const fn new(capacity: usize) -> Self {
        Self {
            capacity,
            values: Mutex::new(Vec::new()),
        }
    }

    /// A kept value that `is` accepts, or `make`'s (then kept in place of the least recently
    /// used; with a capacity of 0, never kept). `make` runs outside the lock, so other requests
    /// need not wait for it; a value it refuses is not kept.
    ///
    /// # Errors
    /// `make`'s.
    pub(crate) fn get_or_try_make<E>(
        &self,
        is: impl Fn(&T) -> bool,
        make: impl FnOnce() -> Result<T, E>,
    ) -> Result<Arc<T>, E> {
        if self.capacity == 0 {
            return make().map(Arc::new);
        }
        // A panic elsewhere while the lock was held leaves whole `Arc`s behind: still good.
        let values = || self.values.lock().unwrap_or_else(PoisonError::into_inner);
        {
            let mut kept = values();
            if let Some(i) = kept.iter().position(|v| is(v)) {
                let v = kept.remove(i);
                kept.push(Arc::clone(&v));
                return Ok(v);
            }
        }
        let v = Arc::new(make()?);
        let mut kept = values();
        // Another request may have made the same one meanwhile.
        kept.retain(|k| !is(k));
        if kept.len() >= self.capacity {
            kept.remove(0);
        }
        kept.push(Arc::clone(&v));
        Ok(v)
    }

    /// [`get_or_try_make`](Self::get_or_try_make) for a `make` that cannot fail.
    pub(crate) fn get_or_make(&self, is: impl Fn(&T) -> bool, make: impl FnOnce() -> T) -> Arc<T> {
        self.get_or_try_make(is, || Ok::<_, Infallible>(make()))
            .unwrap_or_else(|never| match never {})
    }

    /// The values kept, the most recently used last.
    #[cfg(test)]
    pub(crate) fn kept(&self) -> Vec<Arc<T>> {
        self.values.lock().unwrap().clone()
    }
}
