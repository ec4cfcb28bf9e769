//! Progress of a batch: a bar with cycles/s and ETA on a terminal, a plain
//! line every few seconds otherwise (logs, CI), and nothing with `quiet`.

use indicatif::{ProgressBar, ProgressState, ProgressStyle};
use std::io::IsTerminal;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Mutex;
use std::time::{Duration, Instant};

/// Thread-safe progress reporter.
pub struct Progress {
    bar: Option<ProgressBar>,
    plain: bool,
    total: u64,
    done: AtomicU64,
    start: Instant,
    last_line: Mutex<Instant>,
}

/// Interval between plain progress lines.
const PLAIN_INTERVAL: Duration = Duration::from_secs(5);

impl Progress {
    /// A reporter for `total` cycles, `already` of them done before (resume).
    pub fn new(total: u64, already: u64, quiet: bool) -> Self {
        let terminal = std::io::stderr().is_terminal();
        let bar = (!quiet && terminal).then(|| {
            let b = ProgressBar::new(total);
            b.set_style(
                ProgressStyle::with_template(
                    "{elapsed_precise} [{wide_bar}] {pos}/{len} cycles  {rate}  ETA {eta_or_dash}",
                )
                .expect("valid template")
                // "12.3 cycles/s", not indicatif's "12.3456/s"; and no
                // rate or ETA before the first cycle of this run is done
                // (it would read "0s").
                .with_key("rate", move |s: &ProgressState, w: &mut dyn std::fmt::Write| {
                    if s.pos() > already {
                        let _ = write!(w, "{:.1} cycles/s", s.per_sec());
                    } else {
                        let _ = write!(w, "- cycles/s");
                    }
                })
                .with_key(
                    "eta_or_dash",
                    move |s: &ProgressState, w: &mut dyn std::fmt::Write| {
                        if s.pos() > already {
                            let _ = write!(w, "{}", indicatif::HumanDuration(s.eta()));
                        } else {
                            let _ = write!(w, "-");
                        }
                    },
                ),
            );
            b.set_position(already);
            b.reset_eta();
            b
        });
        Self {
            bar,
            plain: !quiet && !terminal,
            total,
            done: AtomicU64::new(already),
            start: Instant::now(),
            last_line: Mutex::new(Instant::now()),
        }
    }

    /// One more cycle finished.
    pub fn inc(&self) {
        let done = self.done.fetch_add(1, Ordering::Relaxed) + 1;
        if let Some(b) = &self.bar {
            b.inc(1);
        } else if self.plain {
            let mut last = self.last_line.lock().expect("not poisoned");
            if last.elapsed() >= PLAIN_INTERVAL || done == self.total {
                *last = Instant::now();
                let el = self.start.elapsed().as_secs_f64();
                let rate = done as f64 / el.max(1e-9);
                let eta = (self.total - done) as f64 / rate.max(1e-9);
                eprintln!(
                    "cycles {done}/{} ({:.0} %), {rate:.1} cycles/s, ETA {eta:.0} s",
                    self.total,
                    100.0 * done as f64 / self.total as f64
                );
            }
        }
    }

    /// Removes the bar.
    pub fn finish(&self) {
        if let Some(b) = &self.bar {
            b.finish_and_clear();
        }
    }
}
