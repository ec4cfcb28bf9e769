//! Benchmark of the studies of issue 13 on the real binary: the wall time
//! and evaluations per second of paper III's two optimisations
//! (`cranesim optimize paper3-dcv`, `paper3-cbv-dcv`: each evaluation runs
//! two load cases), of a Sobol' analysis of `boom-robustness` (N base
//! samples, N (k + 2) cycles; N from `CRANESIM_BENCH_SOBOL_N`, default
//! 1024) and of its Morris screening (20 trajectories).
//!
//! Run: `cargo bench --bench studies` (about 3 minutes on 2 cores).

use std::process::Command;
use std::time::Instant;

/// Runs the binary with `args` in `dir`; the wall time [s].
fn timed(dir: &std::path::Path, args: &[&str]) -> f64 {
    let t0 = Instant::now();
    let o = Command::new(env!("CARGO_BIN_EXE_cranesim"))
        .current_dir(dir)
        .args(args)
        .output()
        .expect("cranesim runs");
    assert!(
        o.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    t0.elapsed().as_secs_f64()
}

/// Rows of a Parquet file (from its footer).
fn rows(path: &std::path::Path) -> u64 {
    let f = std::fs::File::open(path).unwrap();
    let b = parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder::try_new(f).unwrap();
    b.metadata().file_metadata().num_rows() as u64
}

fn main() {
    let cores = std::thread::available_parallelism().map(|n| n.get()).unwrap_or(1);
    let dir = std::env::temp_dir().join(format!("cranesim-bench-studies-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    println!("machine: {cores} cores");
    println!("| study | evaluations | simulated cycles | wall [s] | evaluations/s | cycles/s |");
    println!("|---|---|---|---|---|---|");
    let line = |what: &str, evals: u64, cycles: u64, wall: f64| {
        println!(
            "| {what} | {evals} | {cycles} | {wall:.1} | {:.1} | {:.1} |",
            evals as f64 / wall,
            cycles as f64 / wall
        );
    };
    for name in ["paper3-dcv", "paper3-cbv-dcv"] {
        let wall = timed(&dir, &["optimize", name, "--force"]);
        let evals = rows(&dir.join(format!("{name}.evaluations.parquet")));
        line(
            &format!("`optimize {name}` (2 load cases)"),
            evals,
            2 * evals,
            wall,
        );
    }
    let n = std::env::var("CRANESIM_BENCH_SOBOL_N").unwrap_or_else(|_| "1024".into());
    let wall = timed(
        &dir,
        &[
            "sensitivity",
            "boom-robustness",
            "--base-samples",
            &n,
            "--force",
            "--quiet",
        ],
    );
    let evals = rows(&dir.join("boom-robustness.sobol-evaluations.parquet"));
    line(
        &format!("`sensitivity boom-robustness`, N = {n}"),
        evals,
        evals,
        wall,
    );
    let wall = timed(
        &dir,
        &[
            "sensitivity",
            "boom-robustness",
            "--method",
            "morris",
            "--force",
            "--quiet",
        ],
    );
    let evals = rows(&dir.join("boom-robustness.morris-evaluations.parquet"));
    line(
        "`sensitivity boom-robustness --method morris`, 20 trajectories",
        evals,
        evals,
        wall,
    );
    std::fs::remove_dir_all(&dir).ok();
}
