//! `examples/slurm/` on a real single-node Slurm (issue 14 item 3):
//! `scripts/slurm-local` starts munged, slurmctld and slurmd on this
//! machine; `submit.sh` submits a 3-task array and the dependent merge job;
//! one running task is re-queued (`scontrol requeue`: Slurm stops it with
//! SIGTERM and runs it again) after it saved a part of its shard. The
//! merged table must equal the unsharded run row for row, and the re-queued
//! task must have restarted and resumed the cycles it saved.
//! Needs root and Debian's slurm-wlm and munge (`scripts/test` installs them).

mod common;

use common::cranesim;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::time::{Duration, Instant};

const CYCLES: &str = "192"; // 3 shards of 64 boom cycles, ~2 s each on 2 cores
const SHARDS: usize = 3;

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

/// The daemons, stopped when the test ends (also when it fails).
struct Slurm {
    dir: PathBuf,
    conf: PathBuf,
}

impl Slurm {
    fn start(dir: &Path) -> Slurm {
        let o = Command::new(root().join("scripts/slurm-local"))
            .arg("start")
            .arg(dir)
            .output()
            .unwrap();
        assert!(
            o.status.success(),
            "scripts/slurm-local start: {}{}",
            String::from_utf8_lossy(&o.stdout),
            String::from_utf8_lossy(&o.stderr)
        );
        Slurm {
            dir: dir.to_path_buf(),
            conf: dir.join("slurm.conf"),
        }
    }

    fn run(&self, program: &str, args: &[&str]) -> Output {
        Command::new(program)
            .args(args)
            .env("SLURM_CONF", &self.conf)
            .output()
            .unwrap()
    }

    /// `scontrol show job ID`'s `Key=Value` pairs (first record).
    fn job(&self, id: &str) -> String {
        String::from_utf8_lossy(&self.run("scontrol", &["show", "job", id]).stdout).into_owned()
    }

    fn logs(&self) -> String {
        ["slurmctld.log", "slurmd.log"]
            .iter()
            .map(|f| std::fs::read_to_string(self.dir.join(f)).unwrap_or_default())
            .map(|s| s.lines().rev().take(15).collect::<Vec<_>>().join("\n"))
            .collect::<Vec<_>>()
            .join("\n---\n")
    }
}

impl Drop for Slurm {
    fn drop(&mut self) {
        let _ = Command::new(root().join("scripts/slurm-local"))
            .arg("stop")
            .arg(&self.dir)
            .status();
    }
}

fn field<'a>(record: &'a str, key: &str) -> Option<&'a str> {
    record
        .split_whitespace()
        .find_map(|kv| kv.strip_prefix(key)?.strip_prefix('='))
}

fn wait_for(what: &str, timeout: Duration, mut ready: impl FnMut() -> bool) {
    let end = Instant::now() + timeout;
    while Instant::now() < end {
        if ready() {
            return;
        }
        std::thread::sleep(Duration::from_millis(100));
    }
    panic!("timed out after {timeout:?} waiting for {what}");
}

#[test]
fn array_on_real_slurm_with_a_requeued_task_merges_to_the_unsharded_table() {
    let d = common::scratch_dir("slurm-cluster", "run");
    let slurm = Slurm::start(&d.join("slurm"));
    let outdir = d.join("out");
    let o = Command::new("bash")
        .arg(root().join("examples/slurm/submit.sh"))
        .args(["boom-robustness", &SHARDS.to_string()])
        .arg(&outdir)
        .args(["--cycles", CYCLES, "--checkpoint-interval", "0.3"])
        .current_dir(&d)
        .env("SLURM_CONF", &slurm.conf)
        .env("CRANESIM", env!("CARGO_BIN_EXE_cranesim"))
        .output()
        .unwrap();
    let said = String::from_utf8_lossy(&o.stdout).into_owned();
    assert!(
        o.status.success(),
        "submit.sh: {said}{}",
        String::from_utf8_lossy(&o.stderr)
    );
    // "array job A (3 shards), merge job M -> ..."
    let id_after = |label: &str| -> String {
        let rest = said.split(label).nth(1).unwrap_or_default();
        rest.split_whitespace().next().unwrap_or_default().to_string()
    };
    let (array, merge) = (id_after("array job "), id_after("merge job "));
    assert!(
        !array.is_empty() && array.chars().chain(merge.chars()).all(|c| c.is_ascii_digit()),
        "submit.sh said: {said}"
    );

    // Task 1 (the second shard) is re-queued once it has saved a part.
    let parts = outdir.join(format!("results.shard-2-of-{SHARDS}.parquet.parts"));
    wait_for(
        "task 1 to save part of its shard",
        Duration::from_secs(120),
        || {
            parts.is_dir()
                && std::fs::read_dir(&parts)
                    .unwrap()
                    .flatten()
                    .any(|e| e.path().extension().is_some_and(|x| x == "parquet"))
        },
    );
    let task = format!("{array}_1");
    let o = slurm.run("scontrol", &["requeue", &task]);
    assert!(
        o.status.success(),
        "requeue: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    // Slurm holds a re-queued batch job back (BeginTime, two minutes in
    // 22.05); an operator's `StartTime=now` releases it at once.
    wait_for(
        "the re-queued task to be pending",
        Duration::from_secs(30),
        || field(&slurm.job(&task), "JobState") == Some("PENDING"),
    );
    let o = slurm.run("scontrol", &["update", &format!("JobId={task}"), "StartTime=now"]);
    assert!(
        o.status.success(),
        "release: {}",
        String::from_utf8_lossy(&o.stderr)
    );

    let end = Instant::now() + Duration::from_secs(120);
    while !matches!(
        field(&slurm.job(&merge), "JobState"),
        Some("COMPLETED" | "FAILED" | "CANCELLED")
    ) {
        assert!(
            Instant::now() < end,
            "the merge job did not end in 120 s:\n{}\n{}\n{}",
            String::from_utf8_lossy(&slurm.run("squeue", &[]).stdout),
            slurm.job(&merge),
            slurm.job(&task)
        );
        std::thread::sleep(Duration::from_millis(200));
    }
    let merged_state = slurm.job(&merge);
    assert_eq!(
        field(&merged_state, "JobState"),
        Some("COMPLETED"),
        "{merged_state}\n{}",
        slurm.logs()
    );
    let requeued = slurm.job(&task);
    assert_eq!(field(&requeued, "Restarts"), Some("1"), "{requeued}");
    assert_eq!(field(&requeued, "JobState"), Some("COMPLETED"), "{requeued}");
    // The task's log (appended across both runs) shows the SIGTERM and the resume.
    let log = std::fs::read_to_string(d.join(format!("cranesim-{array}_1.log"))).unwrap_or_default();
    assert!(
        log.contains("interrupted by SIGTERM") && log.contains("resumed from an earlier run"),
        "task 1's log: {log}"
    );

    let whole = d.join("whole.parquet");
    let o = cranesim(
        &["run", "boom-robustness", "--cycles", CYCLES, "--quiet", "--out"]
            .iter()
            .copied()
            .chain([whole.to_str().unwrap()])
            .collect::<Vec<_>>(),
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let rows = common::assert_same_table(&whole, &outdir.join("results.parquet"));
    assert_eq!(rows, 192);
}
