//! CPU work off the async runtime: `spawn_blocking` behind a semaphore sized to the cores, with a
//! bounded queue in front of it. A request past the queue is refused at once (503, Retry-After)
//! rather than waiting without bound.

use super::error::AppError;
use std::sync::Arc;
use tokio::sync::{OwnedSemaphorePermit, Semaphore};

/// The analysis workers and their admission queue.
#[derive(Debug, Clone)]
pub struct Compute {
    workers: Arc<Semaphore>,
    admission: Arc<Semaphore>,
    capacity: usize,
}

/// A request's place in the service: held from admission (before its body is read) to its answer.
#[derive(Debug)]
pub struct Admission(#[allow(dead_code)] OwnedSemaphorePermit);

impl Compute {
    /// `workers` analyses at once, and up to `queue` more admitted and waiting.
    pub fn new(workers: usize, queue: usize) -> Self {
        let workers = workers.max(1);
        Self {
            workers: Arc::new(Semaphore::new(workers)),
            admission: Arc::new(Semaphore::new(workers + queue)),
            capacity: workers + queue,
        }
    }

    /// Admit a request, or refuse it when every worker is busy and the queue is full.
    pub fn admit(&self) -> Result<Admission, AppError> {
        self.admission
            .clone()
            .try_acquire_owned()
            .map(Admission)
            .map_err(|_| AppError::Overloaded)
    }

    /// Requests admitted now (running or queued).
    pub fn admitted(&self) -> usize {
        self.capacity - self.admission.available_permits()
    }

    /// Run `f` on the blocking pool once a worker is free. The worker's permit moves into the
    /// task, so a request abandoned by its client (or its timeout) keeps the worker counted busy
    /// until the computation really ends.
    pub async fn run<T, F>(&self, _admission: &Admission, f: F) -> Result<T, AppError>
    where
        T: Send + 'static,
        F: FnOnce() -> T + Send + 'static,
    {
        let permit = self
            .workers
            .clone()
            .acquire_owned()
            .await
            .map_err(|e| AppError::Internal(e.to_string()))?;
        tokio::task::spawn_blocking(move || {
            let _permit = permit;
            f()
        })
        .await
        .map_err(|e| AppError::Internal(format!("analysis task failed: {e}")))
    }
}
