//! The stated maxima of user-given counts and durations (issue 7).
//!
//! Every count, product, duration and index from a scenario file or the
//! command line is checked against these where it enters, before anything
//! is allocated or simulated; above a maximum the error says which and why,
//! and suggests `--shard` where splitting the work is the way out.

/// Most cycles a scenario may declare: 2^53, so that every cycle index is
/// exact as a float64 (how pandas, JSON and many notebooks hold integers).
/// At 100 cycles/s that is 2.9 million years of computing: the limit only
/// catches typos and overflow, never a real study.
pub const MAX_CYCLES: u64 = 1 << 53;

/// Most cycles one invocation (one shard) runs: 10^8 — 12 days at 100
/// cycles/s on one machine, and a results file of roughly 20 GB. Larger
/// studies are split with `--shard K/N`.
pub const MAX_CYCLES_PER_RUN: u64 = 100_000_000;

/// Most points of one grid axis given by `steps`: 10^6 (8 MB of points);
/// the full-factorial product is bounded by [`MAX_CYCLES`] in addition.
pub const MAX_GRID_STEPS: u64 = 1_000_000;

/// Longest wall-time budget per cycle [s]: 10^6 s (11.6 days); longer is
/// no budget at all, so leave `wall_time_budget` out instead.
pub const MAX_WALL_TIME_BUDGET: f64 = 1e6;

/// Worker threads per available core: more threads than cores only add
/// overhead (results never depend on `--jobs`), and a huge count aborts
/// allocating thread stacks.
pub const MAX_JOBS_PER_CORE: usize = 4;

/// Most recorded values (samples x channels) held in memory for the time
/// series of one chunk of cycles: 5e7 values = 400 MB.
pub const MAX_SERIES_VALUES_PER_CHUNK: usize = 50_000_000;

/// Most bytes the design of experiments of a sensitivity study may take
/// in memory: 2 GiB. The design (N (k + 2) Saltelli rows, r (k + 1) Morris
/// rows, of k values each) is built whole before the first evaluation, in
/// the unit cube and mapped to the parameters, so each row is held twice
/// ([`design_bytes`]); past this the allocation would abort the process
/// (and the evaluations would take weeks at 100 cycles/s anyway).
pub const MAX_DESIGN_BYTES: u64 = 1 << 31;

/// Most simulations of one optimisation: 10^6 (evaluations x load cases
/// x minimum-load search steps). Every evaluation's design and metrics are
/// kept for the evaluations file (about 1 kB each, so 1 GB at the limit),
/// and at 100 simulations/s that is 2.8 hours; a real Complex-RF study
/// takes a few hundred evaluations.
pub const MAX_OPTIMIZATION_SIMULATIONS: u64 = 1_000_000;

/// The memory of a design of `rows` rows of `inputs` values, held twice
/// (unit cube and mapped): each row a vector (24 bytes) of 8-byte values.
pub fn design_bytes(rows: u64, inputs: usize) -> u64 {
    rows.saturating_mul(2 * (24 + 8 * inputs as u64))
}

/// Checks a design of `rows` rows of `inputs` values against
/// [`MAX_DESIGN_BYTES`]; `what` names its size (e.g. `--base-samples 1024`).
pub fn check_design(rows: u64, inputs: usize, what: &str) -> Result<(), String> {
    let bytes = design_bytes(rows, inputs);
    if bytes <= MAX_DESIGN_BYTES {
        return Ok(());
    }
    Err(format!(
        "{what}: the design of {rows} rows x {inputs} inputs needs about {:.1} GB of memory, more than the limit of {:.1} GB; use a smaller design",
        bytes as f64 / 1e9,
        MAX_DESIGN_BYTES as f64 / 1e9
    ))
}

/// The number of cores of this machine (at least 1).
pub fn cores() -> usize {
    std::thread::available_parallelism().map(|n| n.get()).unwrap_or(1)
}

/// Checks `--jobs`: at least 1, at most [`MAX_JOBS_PER_CORE`] x the cores.
pub fn check_jobs(jobs: usize) -> Result<usize, String> {
    let cores = cores();
    let max = MAX_JOBS_PER_CORE * cores;
    if jobs == 0 {
        return Err("--jobs must be at least 1".into());
    }
    if jobs > max {
        return Err(format!(
            "--jobs {jobs}: at most {max} ({MAX_JOBS_PER_CORE} x the {cores} cores of this machine); more threads than cores only add overhead, and results do not depend on --jobs"
        ));
    }
    Ok(jobs)
}

/// Checks the number of cycles of a scenario.
pub fn check_cycles(cycles: u64, what: &str) -> Result<u64, String> {
    if cycles == 0 {
        return Err(format!("{what} must be at least 1"));
    }
    if cycles > MAX_CYCLES {
        return Err(format!(
            "{what} = {cycles} exceeds the maximum of {MAX_CYCLES} (2^53, the largest index exact in float64)"
        ));
    }
    Ok(cycles)
}

/// Checks the cycles of one invocation (after `--shard`).
pub fn check_cycles_per_run(count: u64, total: u64) -> Result<(), String> {
    if count > MAX_CYCLES_PER_RUN {
        let n = total.div_ceil(MAX_CYCLES_PER_RUN);
        return Err(format!(
            "{count} cycles in one run exceed the maximum of {MAX_CYCLES_PER_RUN} per run (12 days at 100 cycles/s); split the {total} cycles with --shard K/N, N >= {n}"
        ));
    }
    Ok(())
}

/// The cycle range [start, end) of the K-th (1-based) of N slices of
/// `cycles`, computed without overflow for any u64 inputs.
pub fn shard_bounds(k: u64, n: u64, cycles: u64) -> (u64, u64) {
    let at = |i: u64| ((i as u128 * cycles as u128) / n as u128) as u64;
    (at(k - 1), at(k))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shards_of_huge_ranges_tile_without_overflow() {
        for &cycles in &[1u64, 7, 1000, MAX_CYCLES, u64::MAX] {
            for n in [1u64, 2, 3, 7] {
                if n > cycles {
                    continue;
                }
                let mut next = 0;
                for k in 1..=n {
                    let (a, b) = shard_bounds(k, n, cycles);
                    assert_eq!(
                        a, next,
                        "shard {k}/{n} of {cycles} starts where the previous ended"
                    );
                    assert!(b >= a);
                    next = b;
                }
                assert_eq!(next, cycles, "shards of {cycles} cover all");
            }
        }
        // The reported failure: 2^63 cycles, shard 2/2 was empty.
        assert_eq!(shard_bounds(2, 2, 1 << 63), (1 << 62, 1 << 63));
    }

    #[test]
    fn jobs_and_cycles_limits() {
        assert!(check_jobs(0).is_err());
        assert!(check_jobs(1).is_ok());
        assert!(check_jobs(100_000).unwrap_err().contains("at most"));
        assert!(check_cycles(MAX_CYCLES + 1, "cycles").is_err());
        assert!(check_cycles(MAX_CYCLES, "cycles").is_ok());
        let e = check_cycles_per_run(MAX_CYCLES_PER_RUN + 1, 10 * MAX_CYCLES_PER_RUN).unwrap_err();
        assert!(e.contains("--shard") && e.contains("N >= 10"), "{e}");
    }
}
