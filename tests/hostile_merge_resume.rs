//! Issue 38 items 4 and 5 through the real binary: `merge` refuses shards
//! that cannot be one result although their run identity agrees (one
//! drawn with `--sample-only`, one simulated), and the early-kill wedge is
//! gone: a parts folder with neither manifest nor parts (a SIGKILL between
//! creating it and writing the first manifest) is an empty interrupted
//! run, which `--resume` and a plain rerun start afresh; SIGKILL at 0-30 ms
//! into a run, 40 times, each resumed to the identical table.

mod common;

use common::{assert_same_table, cranesim, scratch_dir};
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::Duration;

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

fn ok(o: std::process::Output) -> std::process::Output {
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    o
}

fn stderr(o: &std::process::Output) -> String {
    String::from_utf8_lossy(&o.stderr).trim().to_string()
}

#[test]
fn a_sample_only_shard_and_a_simulated_shard_do_not_merge() {
    let d = scratch_dir("hostile-merge", "sample-only");
    let run = |out: &Path, extra: &[&str]| {
        let mut a = vec![
            "run",
            "boom-robustness",
            "--cycles",
            "8",
            "--quiet",
            "--out",
            s(out),
        ];
        a.extend(extra);
        ok(cranesim(&a));
    };
    let (drawn, simulated) = (d.join("s1.parquet"), d.join("s2.parquet"));
    run(&drawn, &["--shard", "1/2", "--sample-only"]);
    run(&simulated, &["--shard", "2/2"]);
    let out = d.join("m.parquet");
    let o = cranesim(&["merge", s(&out), s(&drawn), s(&simulated)]);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(1), "{e}");
    assert!(
        e.lines().count() == 1 && e.contains("not shards of the same run") && e.contains("--sample-only"),
        "{e}"
    );
    assert!(!out.exists(), "nothing written");
    // A file that lost the key (rewritten by pyarrow without it, or written
    // before it existed) is told apart by its rows: all `sampled`.
    let stripped = d.join("s1-stripped.parquet");
    let py = Command::new("python3")
        .args([
            "-c",
            "import sys, pyarrow.parquet as pq\n\
             t = pq.read_table(sys.argv[1])\n\
             m = {k: v for k, v in t.schema.metadata.items() if k != b'cranesim.sample_only'}\n\
             pq.write_table(t.replace_schema_metadata(m), sys.argv[2])",
            s(&drawn),
            s(&stripped),
        ])
        .output()
        .unwrap();
    assert!(py.status.success(), "{}", String::from_utf8_lossy(&py.stderr));
    assert!(common::file_metadata(&stripped, "cranesim.sample_only").is_none());
    let o = cranesim(&["merge", s(&out), s(&stripped), s(&simulated)]);
    let e = stderr(&o);
    assert!(
        o.status.code() == Some(1)
            && e.contains("one drawn with --sample-only (rows `sampled`), one simulated"),
        "{e}"
    );
    // Two drawn shards merge, and `--resume` of a finished drawn run is
    // not taken for the simulated one.
    let drawn2 = d.join("d2.parquet");
    run(&drawn2, &["--shard", "2/2", "--sample-only"]);
    ok(cranesim(&["merge", s(&out), s(&drawn), s(&drawn2)]));
    let whole = d.join("whole.parquet");
    run(&whole, &["--sample-only"]);
    let o = cranesim(&[
        "run",
        "boom-robustness",
        "--cycles",
        "8",
        "--quiet",
        "--out",
        s(&whole),
        "--resume",
    ]);
    let e = stderr(&o);
    assert!(
        o.status.code() == Some(1) && e.contains("--sample-only settings differ"),
        "{e}"
    );
}

fn scenario(d: &Path) -> String {
    let sc = d.join("s.toml");
    std::fs::copy(
        format!("{}/tests/data/short.toml", env!("CARGO_MANIFEST_DIR")),
        &sc,
    )
    .unwrap();
    sc.to_str().unwrap().to_string()
}

fn run_args<'a>(sc: &'a str, out: &'a Path, ts: &'a Path) -> Vec<&'a str> {
    vec![
        "run",
        sc,
        "--cycles",
        "16",
        "--jobs",
        "1",
        "--quiet",
        "--out",
        s(out),
        "--timeseries",
        s(ts),
    ]
}

/// Makes a state of the parts folder at the given path.
type MakeState = fn(&Path);

/// A scratch folder `name` with the scenario (its path), the tables of
/// the uninterrupted run (results, time series) and the two files of the
/// run under test.
fn uninterrupted(name: &str) -> (PathBuf, String, [PathBuf; 2], [PathBuf; 2]) {
    let d = scratch_dir("hostile-merge", name);
    let sc = scenario(&d);
    let full = [d.join("full.parquet"), d.join("full-ts.parquet")];
    ok(cranesim(&run_args(&sc, &full[0], &full[1])));
    let out = [d.join("o.parquet"), d.join("t.parquet")];
    (d, sc, full, out)
}

#[test]
fn an_empty_parts_folder_is_an_empty_interrupted_run() {
    let (d, sc, [full, full_ts], [out, ts]) = uninterrupted("empty-parts");
    let parts = d.join("o.parquet.parts");
    // The states a kill before the first manifest leaves: an empty folder;
    // and a manifest being written (its temporary file) but not renamed.
    let states: [(&str, MakeState); 3] = [
        ("empty folder", |p| std::fs::create_dir(p).unwrap()),
        ("empty folder, manifest half written", |p| {
            std::fs::create_dir(p).unwrap();
            let mut tmp = p.as_os_str().to_owned();
            tmp.push(".manifest.json.tmp");
            std::fs::write(tmp, "{\"run_id\"").unwrap();
        }),
        ("empty folders of results and time series", |p| {
            std::fs::create_dir(p).unwrap();
            std::fs::create_dir(p.with_file_name("t.parquet.parts")).unwrap();
        }),
    ];
    for (state, make) in states {
        for resume in [true, false] {
            for f in [&out, &ts] {
                let _ = std::fs::remove_file(f);
            }
            make(&parts);
            let mut a = run_args(&sc, &out, &ts);
            if resume {
                a.push("--resume");
            }
            let o = cranesim(&a);
            assert!(o.status.success(), "{state}, resume {resume}: {}", stderr(&o));
            assert_same_table(&full, &out);
            assert_same_table(&full_ts, &ts);
            assert!(!parts.exists(), "{state}: the parts folder is gone");
        }
    }
    // A folder holding something else is still never taken for empty.
    for f in [&out, &ts] {
        let _ = std::fs::remove_file(f);
    }
    std::fs::create_dir(&parts).unwrap();
    std::fs::write(parts.join("notes.txt"), "mine").unwrap();
    let mut a = run_args(&sc, &out, &ts);
    a.push("--resume");
    let o = cranesim(&a);
    assert!(
        o.status.code() == Some(1)
            && stderr(&o).contains("manifest.json")
            && stderr(&o).contains("remove it"),
        "{}",
        stderr(&o)
    );
    assert!(parts.join("notes.txt").exists());
}

/// SIGKILL 0-30 ms into a run (40 times, evenly spread), then `--resume`
/// with no cleanup: each gives the uninterrupted run's tables.
#[test]
fn sigkill_in_the_first_30_ms_then_resume_gives_the_same_tables_40_times() {
    let (d, sc, [full, full_ts], [out, ts]) = uninterrupted("early-kill");
    let mut seen = std::collections::BTreeMap::<&str, u32>::new();
    for i in 0..40u64 {
        let delay = Duration::from_micros(i * 30_000 / 39);
        for f in [&out, &ts] {
            let _ = std::fs::remove_file(f);
        }
        let mut child = Command::new(env!("CARGO_BIN_EXE_cranesim"))
            .args(run_args(&sc, &out, &ts))
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .unwrap();
        std::thread::sleep(delay);
        let _ = child.kill(); // SIGKILL
        child.wait().unwrap();
        let parts = d.join("o.parquet.parts");
        let state = match (
            out.exists(),
            parts.exists(),
            d.join("o.parquet.parts.manifest.json").exists(),
        ) {
            (true, false, _) => "finished",
            (_, false, _) => "nothing written",
            (_, true, false) => "parts folder, no manifest",
            (_, true, true) => "parts folder and manifest",
        };
        *seen.entry(state).or_default() += 1;
        let mut a = run_args(&sc, &out, &ts);
        a.push("--resume");
        let o = cranesim(&a);
        assert!(o.status.success(), "kill at {delay:?} ({state}): {}", stderr(&o));
        assert_same_table(&full, &out);
        assert_same_table(&full_ts, &ts);
        assert!(!parts.exists(), "kill at {delay:?}: parts folder removed");
    }
    println!("states after the kill: {seen:?}");
    assert_eq!(seen.values().sum::<u32>(), 40);
}
