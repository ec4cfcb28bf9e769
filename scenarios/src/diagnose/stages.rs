//! Progress of a diagnosis on stderr (issue 11 item 7: a diagnosis takes
//! tens of seconds): one line per stage and per fitted cause, with the
//! elapsed wall time, so a user sees what it is doing and how far it is.

use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Instant;

/// Stage lines on stderr, or nothing when off.
pub struct Stages {
    on: bool,
    start: Instant,
    done: AtomicUsize,
}

impl Stages {
    /// Reports when `on`.
    pub fn new(on: bool) -> Self {
        Self {
            on,
            start: Instant::now(),
            done: AtomicUsize::new(0),
        }
    }

    /// A stage begins: `what` (e.g. "fitting 14 causes on 3 folds").
    pub fn stage(&self, what: &str) {
        self.done.store(0, Ordering::Relaxed);
        if self.on {
            eprintln!("diagnose [{:6.1} s] {what}", self.start.elapsed().as_secs_f64());
        }
    }

    /// One of the stage's `total` items finished: `name`.
    pub fn item(&self, name: &str, total: usize) {
        let k = self.done.fetch_add(1, Ordering::Relaxed) + 1;
        if self.on {
            eprintln!(
                "diagnose [{:6.1} s]   {k}/{total} {name}",
                self.start.elapsed().as_secs_f64()
            );
        }
    }
}
