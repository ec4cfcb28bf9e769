//! Benchmark of the heave-compensated crane (issue 10, "Speed"): one 120 s
//! sea-state cycle (Hs 2 m, Tp 8 s) on one core, with the winch braked
//! (one run) and with primary winch compensation (two runs: the cycle and
//! the same sea braked, for `compensation_ratio`); real-time factor of the
//! simulated seconds.
//!
//! Run: `cargo bench --bench ahc_cycle` (prints a table).

use engine::sim::{Model, RunOptions};
use offshore::ahc::AhcModel;
mod common;

use common::median_time;

fn main() {
    let cores = std::thread::available_parallelism().map(|n| n.get()).unwrap_or(1);
    println!("machine: {cores} cores; all numbers single-threaded");
    for (label, mode, runs) in [("compensation off", 0.0, 1.0), ("primary winch", 1.0, 2.0)] {
        let ov = vec![("ahc.mode".to_string(), mode)];
        let opts = RunOptions::recording(None);
        let wall = median_time(5, || {
            std::hint::black_box(AhcModel.simulate(&ov, &opts).unwrap());
        });
        let simulated = 120.0 * runs;
        println!(
            "{label:<18} 120 s cycle in {wall:.3} s ({:.2} cycles/s); {simulated:.0} s simulated: {:.0}x real time",
            1.0 / wall,
            simulated / wall
        );
    }
}
