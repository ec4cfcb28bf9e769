//! Helpers shared by the integration tests.

#![allow(dead_code)]

pub mod hostile;

use std::path::Path;
use std::process::Command;
use std::time::{Duration, Instant};

/// Sends `signal` (`kill` syntax: `-INT`, `-TERM`, `-KILL`) to process `pid`.
pub fn send_signal(pid: u32, signal: &str) {
    Command::new("kill")
        .args([signal, &pid.to_string()])
        .status()
        .expect("kill runs");
}

/// Waits (at most 120 s) until the run writing `parts_dir` has written its
/// first part, lets it go on for `grace_ms`, then sends it `signal`.
pub fn signal_after_first_part(pid: u32, parts_dir: &Path, grace_ms: u64, signal: &str) {
    let part0 = parts_dir.join("part-000000000000.parquet");
    let t0 = Instant::now();
    while !part0.exists() {
        assert!(t0.elapsed() < Duration::from_secs(120), "no part written");
        std::thread::sleep(Duration::from_millis(10));
    }
    std::thread::sleep(Duration::from_millis(grace_ms));
    send_signal(pid, signal);
}
