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

/// Whether another worker was free when a piece of work began. An analysis then takes a second
/// thread (its PSD beside its IRIs, and the time domain's simulation beside its filters) for its
/// latency; on a busy server every core already runs a report, and a second thread per report
/// would only add its creation and the switches between threads (a `clone3` and a dozen other
/// system calls a request, measured with strace under `bench/load/compressed.sh`'s load).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Spare(pub bool);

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

    /// Run `f` on the blocking pool once a worker is free, telling it whether another worker is
    /// free too ([`Spare`]). The worker's permit moves into the task, so a request abandoned by
    /// its client (or its timeout) keeps the worker counted busy until the computation really
    /// ends.
    pub async fn run<T, F>(&self, _admission: &Admission, f: F) -> Result<T, AppError>
    where
        T: Send + 'static,
        F: FnOnce(Spare) -> T + Send + 'static,
    {
        let permit = self
            .workers
            .clone()
            .acquire_owned()
            .await
            .map_err(|e| AppError::Internal(e.to_string()))?;
        let workers = self.workers.clone();
        tokio::task::spawn_blocking(move || {
            let _permit = permit;
            f(Spare(workers.available_permits() > 0))
        })
        .await
        .map_err(|e| AppError::Internal(format!("analysis task failed: {e}")))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A piece of work is told another worker is free only when one is: alone on two workers,
    /// yes; beside a running one, no; on one worker, never.
    #[tokio::test(flavor = "multi_thread", worker_threads = 2)]
    async fn work_is_told_whether_another_worker_is_free() {
        let compute = Compute::new(2, 4);
        let admission = compute.admit().unwrap();
        assert_eq!(
            compute.run(&admission, |spare| spare).await.unwrap(),
            Spare(true)
        );
        // Hold one worker in a running task until told to stop.
        let (started_tx, started_rx) = std::sync::mpsc::channel::<()>();
        let (stop_tx, stop_rx) = std::sync::mpsc::channel::<()>();
        let busy = {
            let compute = compute.clone();
            let held = compute.admit().unwrap();
            tokio::spawn(async move {
                compute
                    .run(&held, move |_| {
                        started_tx.send(()).unwrap();
                        stop_rx.recv().unwrap();
                    })
                    .await
                    .unwrap();
            })
        };
        tokio::task::spawn_blocking(move || started_rx.recv().unwrap())
            .await
            .unwrap();
        assert_eq!(
            compute.run(&admission, |spare| spare).await.unwrap(),
            Spare(false)
        );
        stop_tx.send(()).unwrap();
        busy.await.unwrap();
        assert_eq!(
            compute.run(&admission, |spare| spare).await.unwrap(),
            Spare(true)
        );
        let one = Compute::new(1, 0);
        let admission = one.admit().unwrap();
        assert_eq!(
            one.run(&admission, |spare| spare).await.unwrap(),
            Spare(false)
        );
    }
}
