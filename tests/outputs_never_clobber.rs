//! Issue 38: no command writes over one of its inputs, and every output
//! path is checked before any work starts (its folder exists, it is no
//! directory, it is not another output of the same command), for `run`,
//! `simulate`, `sensitivity`, `optimize`, `diagnose --write-set`,
//! `measure` (which refuses an existing file without `--force`) and
//! `merge`; paths compare canonicalized (`./x`, `d/../x`, a symbolic or a
//! hard link name the same file). Each refusal is one `error:` line naming
//! the flag, and the input is left byte for byte.

mod common;

use common::{cranesim, scratch_dir};
use std::path::{Path, PathBuf};

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

fn short() -> String {
    format!("{}/tests/data/short.toml", env!("CARGO_MANIFEST_DIR"))
}

/// A scratch folder with a scenario `s.toml` (the short boom cycle), a
/// `[set]` file `set.toml` and an optimisation file `o.toml`.
fn inputs(name: &str) -> PathBuf {
    let d = scratch_dir("clobber", name);
    std::fs::copy(short(), d.join("s.toml")).unwrap();
    std::fs::write(d.join("set.toml"), "[set]\n\"cbv.psi\" = 2.0\n").unwrap();
    std::fs::write(
        d.join("o.toml"),
        "name = \"o\"\nmodel = \"boom\"\nmax_evaluations = 4\n[[variable]]\npath = \"cbv.psi\"\nvalues = [1.0, 3.0]\n[[objective]]\nmetric = \"oscillation_p2\"\n",
    )
    .unwrap();
    d
}

/// Runs `args` in folder `d`; asserts a one-line refusal naming each of
/// `want`, and that no input of `d` changed.
fn refused(d: &Path, case: &str, args: &[&str], want: &[&str]) {
    let before = snapshot(d);
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_cranesim"))
        .args(args)
        .current_dir(d)
        .output()
        .unwrap();
    let e = String::from_utf8_lossy(&o.stderr).trim().to_string();
    assert_eq!(o.status.code(), Some(1), "{case}: {e}");
    assert!(e.starts_with("error: ") && e.lines().count() == 1, "{case}: {e}");
    for w in want {
        assert!(e.contains(w), "{case}: `{w}` not in {e}");
    }
    assert_eq!(snapshot(d), before, "{case}: the folder is unchanged");
}

/// Every file of `d` (not recursing) with its bytes.
fn snapshot(d: &Path) -> Vec<(String, Vec<u8>)> {
    let mut v: Vec<(String, Vec<u8>)> = std::fs::read_dir(d)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.is_file())
        .map(|p| {
            (
                p.file_name().unwrap().to_string_lossy().into_owned(),
                std::fs::read(&p).unwrap(),
            )
        })
        .collect();
    v.sort();
    v
}

const INPUT: &str = "an input of this command";

#[test]
fn run_and_simulate_never_write_over_their_inputs() {
    let d = inputs("run");
    std::os::unix::fs::symlink(d.join("s.toml"), d.join("link.toml")).unwrap();
    std::fs::hard_link(d.join("s.toml"), d.join("hard.toml")).unwrap();
    std::fs::create_dir_all(d.join("sub")).unwrap();
    let run = |extra: &[&'static str]| -> Vec<&'static str> {
        let mut a = vec!["run", "s.toml", "--cycles", "2", "--quiet", "--force"];
        a.extend(extra);
        a
    };
    for (case, args, want) in [
        (
            "--out the scenario",
            run(&["--out", "s.toml"]),
            vec!["--out s.toml", "the scenario file", INPUT],
        ),
        (
            "--out ./sub/../s.toml",
            run(&["--out", "./sub/../s.toml"]),
            vec!["the scenario file"],
        ),
        (
            "--out a symbolic link to it",
            run(&["--out", "link.toml"]),
            vec!["the scenario file"],
        ),
        (
            "--out a hard link to it",
            run(&["--out", "hard.toml"]),
            vec!["the scenario file"],
        ),
        (
            "--timeseries the scenario",
            run(&["--out", "r.parquet", "--timeseries", "s.toml"]),
            vec!["--timeseries s.toml", "the scenario file"],
        ),
        (
            "--out the --set-file",
            run(&["--set-file", "set.toml", "--out", "set.toml"]),
            vec!["--out set.toml", "the --set-file"],
        ),
        (
            "--timeseries the --out",
            run(&["--out", "r.parquet", "--timeseries", "./r.parquet"]),
            vec!["--timeseries ./r.parquet is also --out"],
        ),
        (
            "--out in a missing folder",
            run(&["--out", "missing/r.parquet"]),
            vec!["--out", "missing", "does not exist"],
        ),
        (
            "--out a directory",
            run(&["--out", "sub"]),
            vec!["--out", "existing directory"],
        ),
        (
            "simulate --out the --set-file",
            vec![
                "simulate",
                "boom",
                "--set-file",
                "set.toml",
                "--out",
                "set.toml",
                "--force",
            ],
            vec!["--out set.toml", "the --set-file", INPUT],
        ),
    ] {
        refused(&d, case, &args, &want);
    }
    assert!(!d.join("r.parquet").exists() && !d.join("r.parquet.parts").exists());
}

#[test]
fn sensitivity_and_optimize_never_write_over_their_inputs_and_check_every_output_first() {
    let d = inputs("studies");
    std::fs::create_dir_all(d.join("sub")).unwrap();
    let sens = |extra: &[&'static str]| -> Vec<&'static str> {
        let mut a = vec![
            "sensitivity",
            "s.toml",
            "--base-samples",
            "4",
            "--quiet",
            "--force",
        ];
        a.extend(extra);
        a
    };
    let opt = |extra: &[&'static str]| -> Vec<&'static str> {
        let mut a = vec!["optimize", "o.toml", "--force"];
        a.extend(extra);
        a
    };
    for (case, args, want) in [
        (
            "sensitivity --out the scenario",
            sens(&["--out", "s.toml", "--evaluations", "e.parquet"]),
            vec!["--out s.toml", "the scenario file", INPUT],
        ),
        (
            "sensitivity --evaluations the scenario",
            sens(&["--out", "i.parquet", "--evaluations", "s.toml"]),
            vec!["--evaluations s.toml", "the scenario file"],
        ),
        (
            "sensitivity --evaluations the --out",
            sens(&["--out", "i.parquet", "--evaluations", "i.parquet"]),
            vec!["--evaluations i.parquet is also --out"],
        ),
        (
            "optimize --out the file",
            opt(&["--out", "o.toml"]),
            vec!["--out o.toml", "the optimisation file", INPUT],
        ),
        (
            "optimize --best the file",
            opt(&["--best", "o.toml"]),
            vec!["--best o.toml", "the optimisation file"],
        ),
        (
            "optimize --plot the file",
            opt(&["--plot", "o.toml"]),
            vec!["--plot o.toml", "the optimisation file"],
        ),
        (
            "optimize --plot the --best",
            opt(&["--best", "b.toml", "--plot", "b.toml"]),
            vec!["--plot b.toml is also --best"],
        ),
        (
            "optimize --best into a missing folder (was: after the evaluations)",
            opt(&["--out", "e.parquet", "--best", "missing/b.toml"]),
            vec!["--best", "does not exist"],
        ),
        (
            "optimize --plot into a missing folder",
            opt(&["--out", "e.parquet", "--plot", "missing/c.svg"]),
            vec!["--plot", "does not exist"],
        ),
        (
            "optimize --plot a directory",
            opt(&["--plot", "sub"]),
            vec!["--plot", "existing directory"],
        ),
    ] {
        refused(&d, case, &args, &want);
    }
    for f in [
        "e.parquet",
        "i.parquet",
        "o.evaluations.parquet",
        "b.toml",
        "o.best.toml",
    ] {
        assert!(!d.join(f).exists(), "{f}: nothing evaluated, nothing written");
    }
}

#[test]
fn diagnose_measure_and_merge_check_their_outputs_before_any_work() {
    let d = inputs("diagnose");
    let o = cranesim(&["measure", "boom", "--out", s(&d.join("m.parquet"))]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    std::fs::write(
        d.join("map.toml"),
        "[inputs]\nu_ref = { column = \"u_ref\", unit = \"-\" }\n[outputs]\nx = { column = \"x\", unit = \"m\" }\n",
    )
    .unwrap();
    let diag = |extra: &[&'static str]| -> Vec<&'static str> {
        let mut a = vec![
            "diagnose",
            "--model",
            "boom",
            "--measured",
            "m.parquet",
            "--quiet",
            "--force",
        ];
        a.extend(extra);
        a
    };
    let t0 = std::time::Instant::now();
    refused(
        &d,
        "diagnose --write-set the --map",
        &diag(&["--map", "map.toml", "--write-set", "map.toml"]),
        &["--write-set map.toml", "the --map", INPUT],
    );
    refused(
        &d,
        "diagnose --write-set into a missing folder (was: after the whole fit)",
        &diag(&["--write-set", "missing/x.toml"]),
        &["--write-set", "does not exist"],
    );
    assert!(
        t0.elapsed().as_secs_f64() < 5.0,
        "refused before the fit: {:?}",
        t0.elapsed()
    );
    // measure: an existing file needs --force, like every other command.
    refused(
        &d,
        "measure over an existing file",
        &["measure", "boom", "--out", "m.parquet"],
        &["--out m.parquet", "the file exists; pass --force"],
    );
    refused(
        &d,
        "measure into a missing folder",
        &["measure", "boom", "--out", "missing/m.parquet"],
        &["--out", "does not exist"],
    );
    let before = std::fs::read(d.join("m.parquet")).unwrap();
    let o = cranesim(&[
        "measure",
        "boom",
        "--seed",
        "2",
        "--out",
        s(&d.join("m.parquet")),
        "--force",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_ne!(
        std::fs::read(d.join("m.parquet")).unwrap(),
        before,
        "--force replaces it"
    );
    // merge: the output spelled otherwise is still one of the shards.
    let o = cranesim(&[
        "run",
        "boom-robustness",
        "--cycles",
        "2",
        "--quiet",
        "--out",
        s(&d.join("w.parquet")),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    std::fs::create_dir_all(d.join("sub")).unwrap();
    refused(
        &d,
        "merge OUT = a shard",
        &["merge", "./sub/../w.parquet", "w.parquet", "--force"],
        &["OUT ./sub/../w.parquet", "the output is also one of the shards"],
    );
    refused(
        &d,
        "merge OUT in a missing folder",
        &["merge", "missing/all.parquet", "w.parquet"],
        &["OUT", "does not exist"],
    );
}
