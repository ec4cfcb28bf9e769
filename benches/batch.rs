//! Benchmark of the batch runner (issue 3, "Speed and memory"): cycles per
//! second and parallel efficiency at 1 and 2 jobs on the default boom
//! scenario, and peak memory at 1 000 and 10 000 cycles (it must not grow
//! with the number of cycles). Drives the real binary; the runner reports
//! its own wall time and peak RSS (`VmHWM`).
//!
//! Run: `cargo bench --bench batch` (about 3 minutes on 2 cores).

use std::process::Command;

struct Run {
    wall: f64,
    cycles: f64,
    peak_mb: f64,
}

fn run(cycles: u64, jobs: usize) -> Run {
    let dir = std::env::temp_dir().join(format!("cranesim-bench-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let out = dir.join("bench.parquet");
    let o = Command::new(env!("CARGO_BIN_EXE_cranesim"))
        .args([
            "run",
            "boom-robustness",
            "--quiet",
            "--force",
            "--cycles",
            &cycles.to_string(),
            "--jobs",
            &jobs.to_string(),
        ])
        .arg("--out")
        .arg(&out)
        .output()
        .expect("cranesim runs");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let line = String::from_utf8_lossy(&o.stdout).to_string();
    let grab = |key: &str, unit: &str| -> f64 {
        let i = line.find(key).unwrap_or_else(|| panic!("`{key}` in {line}")) + key.len();
        line[i..]
            .trim_start()
            .split(unit)
            .next()
            .unwrap()
            .trim()
            .parse()
            .unwrap()
    };
    std::fs::remove_dir_all(&dir).ok();
    Run {
        wall: grab("wall", "s"),
        cycles: cycles as f64,
        peak_mb: grab("peak memory", "MB"),
    }
}

fn main() {
    let cores = std::thread::available_parallelism().map(|n| n.get()).unwrap_or(1);
    println!("machine: {cores} cores; scenario boom-robustness (22 s cycles)");
    let n = 1000;
    let one = run(n, 1);
    let two = run(n, 2);
    let (r1, r2) = (one.cycles / one.wall, two.cycles / two.wall);
    println!("jobs 1: {r1:.1} cycles/s ({:.0}x real time)", r1 * 22.0);
    println!(
        "jobs 2: {r2:.1} cycles/s, parallel efficiency {:.1} %",
        100.0 * r2 / (2.0 * r1)
    );
    let big = run(10_000, cores);
    println!(
        "peak memory: {:.1} MB at {n} cycles, {:.1} MB at 10000 cycles ({:.1} cycles/s)",
        two.peak_mb,
        big.peak_mb,
        big.cycles / big.wall
    );
}
