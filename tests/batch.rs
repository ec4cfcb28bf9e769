//! The batch runner's contract (issue 3), driven through the real binary.

mod common;

use arrow_array::RecordBatch;
use common::{cranesim, table};
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn short() -> String {
    format!("{}/tests/data/short.toml", env!("CARGO_MANIFEST_DIR"))
}

/// A fresh scratch directory for one test.
fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("cranesim-batch-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn run_ok(args: &[&str]) -> Output {
    let o = cranesim(args);
    assert!(
        o.status.success(),
        "cranesim {args:?} failed: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    o
}

fn col_f64(t: &RecordBatch, name: &str) -> Vec<f64> {
    let c = t.column_by_name(name).unwrap_or_else(|| panic!("column {name}"));
    let a = c.as_any().downcast_ref::<arrow_array::Float64Array>().unwrap();
    a.iter().map(|v| v.unwrap_or(f64::NAN)).collect()
}

fn col_str(t: &RecordBatch, name: &str) -> Vec<String> {
    let c = t.column_by_name(name).unwrap();
    let a = c.as_any().downcast_ref::<arrow_array::StringArray>().unwrap();
    a.iter().map(|v| v.unwrap_or("").to_string()).collect()
}

#[test]
fn identical_across_jobs_and_shards_different_across_seeds() {
    let d = scratch("det");
    let p = |n: &str| d.join(n).to_str().unwrap().to_string();
    let sc = short();
    run_ok(&[
        "run",
        &sc,
        "--jobs",
        "1",
        "--out",
        &p("j1.parquet"),
        "--timeseries",
        &p("ts1.parquet"),
        "--quiet",
    ]);
    run_ok(&[
        "run",
        &sc,
        "--jobs",
        "2",
        "--out",
        &p("j2.parquet"),
        "--timeseries",
        &p("ts2.parquet"),
        "--quiet",
    ]);
    let (a, b) = (table(&d.join("j1.parquet")), table(&d.join("j2.parquet")));
    assert_eq!(a.num_rows(), 24);
    assert_eq!(a, b, "jobs 1 and 2 give identical tables");
    assert_eq!(table(&d.join("ts1.parquet")), table(&d.join("ts2.parquet")));
    // Shards concatenated equal the unsharded table, row for row.
    let mut parts = Vec::new();
    for k in 1..=3 {
        let out = p(&format!("s{k}.parquet"));
        run_ok(&[
            "run",
            &sc,
            "--jobs",
            "2",
            "--shard",
            &format!("{k}/3"),
            "--out",
            &out,
            "--quiet",
        ]);
        parts.push(table(Path::new(&out)));
    }
    let joined = arrow_select::concat::concat_batches(&a.schema(), &parts).unwrap();
    assert_eq!(joined, a, "shards 1/3..3/3 concatenated = unsharded");
    // Another seed draws other samples.
    run_ok(&["run", &sc, "--seed", "8", "--out", &p("seed8.parquet"), "--quiet"]);
    let c = table(&d.join("seed8.parquet"));
    assert_ne!(col_f64(&a, "geometry.mass"), col_f64(&c, "geometry.mass"));
    // And the metrics really come from simulations with those parameters.
    assert!(col_str(&a, "status").iter().all(|s| s == "ok"));
    let osc = col_f64(&a, "oscillation_p2");
    assert!(osc.iter().all(|v| v.is_finite() && *v > 0.0));
}

/// Interrupts a run with `signal` (`-KILL`, `-INT`, `-TERM`) once its first
/// part exists, checks what it left, and resumes it to the same tables
/// (results and time series) as an uninterrupted run.
fn interrupted_run_resumes_to_the_same_table(signal: &str, code: Option<i32>) {
    let d = scratch(&format!("kill{signal}"));
    let sc = short();
    let out = d.join("r.parquet");
    let ts = d.join("t.parquet");
    let full = d.join("full.parquet");
    let full_ts = d.join("full-t.parquet");
    let n = "1200";
    run_ok(&[
        "run",
        &sc,
        "--cycles",
        n,
        "--out",
        full.to_str().unwrap(),
        "--timeseries",
        full_ts.to_str().unwrap(),
        "--quiet",
    ]);
    let child = Command::new(env!("CARGO_BIN_EXE_cranesim"))
        .args([
            "run",
            &sc,
            "--cycles",
            n,
            "--jobs",
            "1",
            "--quiet",
            "--out",
            out.to_str().unwrap(),
            "--timeseries",
            ts.to_str().unwrap(),
        ])
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let parts = d.join("r.parquet.parts");
    common::signal_after_first_part(child.id(), &parts, 300, signal);
    let o = child.wait_with_output().unwrap();
    assert_eq!(o.status.code(), code, "{signal}: exit code");
    let stderr = String::from_utf8_lossy(&o.stderr);
    if code.is_some() {
        assert!(
            stderr.contains("interrupted by") && stderr.contains("--resume"),
            "{stderr}"
        );
    }
    assert!(!out.exists(), "interrupted before completion");
    let written: Vec<PathBuf> = std::fs::read_dir(&parts)
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    assert!(
        written
            .iter()
            .all(|p| p.extension().is_some_and(|e| e == "parquet")),
        "only Parquet parts in the directory: {written:?}"
    );
    let rows: usize = written.iter().map(|p| table(p).num_rows()).sum();
    assert!(rows > 0 && rows < 1200, "{rows} rows saved");
    if code.is_none() {
        assert_eq!(rows % 256, 0, "SIGKILL: whole chunks of 256 cycles");
    } else {
        assert!(
            written.iter().any(|p| p.to_string_lossy().contains("partial-")),
            "{signal}: the finished cycles of the chunk in flight are saved"
        );
    }
    // Without --resume the interrupted run is protected.
    let o = cranesim(&[
        "run",
        &sc,
        "--cycles",
        n,
        "--quiet",
        "--out",
        out.to_str().unwrap(),
        "--timeseries",
        ts.to_str().unwrap(),
    ]);
    assert!(!o.status.success() && String::from_utf8_lossy(&o.stderr).contains("--resume"));
    // A different run may not resume it.
    let o = cranesim(&[
        "run",
        &sc,
        "--cycles",
        n,
        "--seed",
        "99",
        "--resume",
        "--quiet",
        "--out",
        out.to_str().unwrap(),
        "--timeseries",
        ts.to_str().unwrap(),
    ]);
    assert!(!o.status.success() && String::from_utf8_lossy(&o.stderr).contains("different run"));
    let o = run_ok(&[
        "run",
        &sc,
        "--cycles",
        n,
        "--resume",
        "--out",
        out.to_str().unwrap(),
        "--timeseries",
        ts.to_str().unwrap(),
    ]);
    assert!(String::from_utf8_lossy(&o.stdout).contains("resumed"));
    assert!(!parts.exists());
    assert!(!d.join("r.parquet.parts.manifest.json").exists());
    assert_eq!(table(&out), table(&full), "{signal}: resumed = uninterrupted");
    assert_eq!(
        table(&ts),
        table(&full_ts),
        "{signal}: resumed time series = uninterrupted"
    );
}

#[test]
fn killed_run_leaves_readable_parts_and_resume_gives_the_same_table() {
    interrupted_run_resumes_to_the_same_table("-KILL", None);
}

#[test]
fn sigint_saves_the_cycles_in_flight_and_resume_gives_the_same_table() {
    interrupted_run_resumes_to_the_same_table("-INT", Some(130));
}

#[test]
fn sigterm_saves_the_cycles_in_flight_and_resume_gives_the_same_table() {
    interrupted_run_resumes_to_the_same_table("-TERM", Some(143));
}

#[test]
fn failing_cycles_are_recorded_and_the_batch_completes() {
    let d = scratch("fail");
    let f = d.join("diverge.toml");
    // Half the cycles get a pressure bound (10 bar) below the holding pressure: they diverge.
    std::fs::write(
        &f,
        std::fs::read_to_string(short()).unwrap()
            + "\n[vary.\"numerics.max_pressure\"]\ndist = \"choice\"\nvalues = [1.0e6, 1.0e9]\n",
    )
    .unwrap();
    let out = d.join("r.parquet");
    // Tolerate any fraction of failed rows (the default, 0.5, might be crossed).
    run_ok(&[
        "run",
        f.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--quiet",
        "--max-failed",
        "1",
    ]);
    let t = table(&out);
    let status = col_str(&t, "status");
    let bound = col_f64(&t, "numerics.max_pressure");
    let msg = col_str(&t, "message");
    let osc = t.column_by_name("oscillation_p2").unwrap();
    for i in 0..t.num_rows() {
        if bound[i] < 1e7 {
            assert_eq!(status[i], "diverged");
            assert!(msg[i].contains("max_pressure"), "{}", msg[i]);
            assert!(osc.is_null(i), "no metrics for a failed cycle");
        } else {
            assert_eq!(status[i], "ok");
        }
    }
    assert!(status.iter().any(|s| s == "diverged") && status.iter().any(|s| s == "ok"));
    // A wall-time budget too small for any cycle: every cycle times out, the batch completes.
    let g = d.join("budget.toml");
    let text = std::fs::read_to_string(short())
        .unwrap()
        .replace("seed = 7", "seed = 7\nwall_time_budget = 1e-9");
    std::fs::write(&g, text).unwrap();
    // It exits non-zero (3) after writing its file (issue 12).
    let out = d.join("budget.parquet");
    let o = cranesim(&[
        "run",
        g.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--quiet",
    ]);
    assert_eq!(o.status.code(), Some(3), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(col_str(&table(&out), "status").iter().all(|s| s == "timeout"));
}

/// A cumulative distribution function.
type Cdf = Box<dyn Fn(f64) -> f64>;

/// Kolmogorov–Smirnov statistic of `x` against the cdf `f`.
fn ks(mut x: Vec<f64>, f: impl Fn(f64) -> f64) -> f64 {
    x.sort_by(|a, b| a.partial_cmp(b).unwrap());
    let n = x.len() as f64;
    x.iter().enumerate().fold(0.0f64, |d, (i, &v)| {
        let c = f(v);
        d.max((c - i as f64 / n).abs())
            .max(((i + 1) as f64 / n - c).abs())
    })
}

fn normal_cdf(z: f64) -> f64 {
    0.5 * (1.0 + scenarios::distribution::erf(z / std::f64::consts::SQRT_2))
}

/// Sampled columns follow their distributions. KS at alpha = 0.001 per test
/// (critical D = 1.949/sqrt(n)); chi-square for the weighted choice at
/// alpha = 0.001. With the seed fixed the outcome is fixed; the alpha is the
/// chance that a correct sampler would fail for a seed picked at random.
#[test]
fn sampled_parameters_follow_their_distributions() {
    let d = scratch("dist");
    let f = d.join("dist.toml");
    std::fs::write(
        &f,
        r#"
name = "dist"
model = "boom"
cycles = 4000
seed = 3
[vary."geometry.mass"]
dist = "uniform"
min = 2000.0
max = 5000.0
[vary."cylinder.friction.fs"]
dist = "normal"
mean = 580.0
sd = 100.0
[vary."fluid.bulk_modulus"]
dist = "lognormal"
median = 8.0e8
sigma = 0.3
[vary."geometry.cog_distance"]
dist = "triangular"
min = 3.0
mode = 4.0
max = 6.0
[vary."cbv.psi"]
dist = "choice"
values = [1.0, 3.0, 5.0]
weights = [1.0, 2.0, 5.0]
"#,
    )
    .unwrap();
    let out = d.join("s.parquet");
    run_ok(&[
        "run",
        f.to_str().unwrap(),
        "--sample-only",
        "--out",
        out.to_str().unwrap(),
        "--quiet",
    ]);
    let t = table(&out);
    let n = t.num_rows() as f64;
    assert_eq!(n, 4000.0);
    let crit = 1.949 / n.sqrt();
    let checks: Vec<(&str, Cdf)> = vec![
        (
            "geometry.mass",
            Box::new(|x| ((x - 2000.0) / 3000.0).clamp(0.0, 1.0)),
        ),
        (
            "cylinder.friction.fs",
            Box::new(|x| normal_cdf((x - 580.0) / 100.0)),
        ),
        (
            "fluid.bulk_modulus",
            Box::new(|x: f64| normal_cdf((x / 8.0e8).ln() / 0.3)),
        ),
        (
            "geometry.cog_distance",
            Box::new(|x| {
                if x < 4.0 {
                    (x - 3.0).powi(2) / (3.0 * 1.0)
                } else {
                    1.0 - (6.0 - x).powi(2) / (3.0 * 2.0)
                }
            }),
        ),
    ];
    for (name, cdf) in checks {
        let dstat = ks(col_f64(&t, name), cdf);
        assert!(dstat < crit, "{name}: KS D = {dstat:.4} >= {crit:.4}");
    }
    // A wrong cdf is rejected (the test can fail): uniform on [2000, 4500].
    assert!(
        ks(col_f64(&t, "geometry.mass"), |x| ((x - 2000.0) / 2500.0)
            .clamp(0.0, 1.0))
            > crit
    );
    let psi = col_f64(&t, "cbv.psi");
    let expect = [1.0 / 8.0, 2.0 / 8.0, 5.0 / 8.0];
    let chi2: f64 = [1.0, 3.0, 5.0]
        .iter()
        .zip(expect)
        .map(|(v, p)| {
            let o = psi.iter().filter(|x| *x == v).count() as f64;
            (o - n * p).powi(2) / (n * p)
        })
        .sum();
    // chi-square, 2 degrees of freedom, alpha = 0.001: 13.82.
    assert!(chi2 < 13.82, "choice chi2 = {chi2}");
    assert!(col_str(&t, "status").iter().all(|s| s == "sampled"));
}

#[test]
fn grid_is_full_factorial() {
    let d = scratch("grid");
    let out = d.join("g.parquet");
    run_ok(&[
        "run",
        "boom-load-range",
        "--sample-only",
        "--out",
        out.to_str().unwrap(),
        "--quiet",
    ]);
    let t = table(&out);
    assert_eq!(t.num_rows(), 48, "8 loads x 6 pilot ratios");
    let (m, p) = (col_f64(&t, "geometry.mass"), col_f64(&t, "cbv.psi"));
    let mut pairs: Vec<(i64, i64)> = m
        .iter()
        .zip(&p)
        .map(|(a, b)| (*a as i64, (*b * 100.0) as i64))
        .collect();
    pairs.sort();
    pairs.dedup();
    assert_eq!(pairs.len(), 48, "every combination once");
}

#[test]
fn show_prints_a_usable_scenario_and_run_defaults_to_it() {
    let o = run_ok(&["show", "boom-robustness"]);
    let text = String::from_utf8_lossy(&o.stdout).to_string();
    let d = scratch("show");
    let f = d.join("mine.toml");
    std::fs::write(&f, &text).unwrap();
    let out = d.join("mine.parquet");
    run_ok(&[
        "run",
        f.to_str().unwrap(),
        "--cycles",
        "2",
        "--out",
        out.to_str().unwrap(),
        "--quiet",
    ]);
    assert_eq!(table(&out).num_rows(), 2);
    // No scenario argument: the first built-in, written next to the working directory.
    let o = Command::new(env!("CARGO_BIN_EXE_cranesim"))
        .args(["run", "--cycles", "2", "--quiet"])
        .current_dir(&d)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(d.join("boom-robustness.parquet").exists());
}

/// Each bad input: a one-line message naming the field and what is allowed,
/// a non-zero exit, and nothing simulated or written.
#[test]
fn bad_input_is_a_clear_one_line_error() {
    let d = scratch("bad");
    let base = std::fs::read_to_string(short()).unwrap();
    let cases: Vec<(&str, String, Vec<&str>)> = vec![
        ("toml", "name = \"x\"\nmodel = \n".into(), vec![":2:"]),
        (
            "unknown-key",
            base.replace("seed = 7", "seed = 7\ncycels = 3"),
            vec!["cycels"],
        ),
        (
            "unknown-path",
            base.replace("\"cbv.psi\"", "\"cbv.pis\""),
            vec!["cbv.pis", "cbv.psi"],
        ),
        (
            "min-max",
            base.replace("min = 2000.0", "min = 6000.0"),
            vec!["geometry.mass", "min", "max"],
        ),
        (
            "negative-sd",
            base.replace(
                "dist = \"uniform\"\nmin = 2000.0\nmax = 5000.0",
                "dist = \"normal\"\nmean = 3000.0\nsd = -1.0",
            ),
            vec!["geometry.mass", "sd", "negative"],
        ),
        (
            "nan",
            base.replace("min = 2000.0", "min = nan"),
            vec!["geometry.mass", "min", "finite"],
        ),
        (
            "zero-cycles",
            base.replace("cycles = 24", "cycles = 0"),
            vec!["cycles", "at least 1"],
        ),
        (
            "out-of-range",
            base.replace("values = [1.0, 3.0]", "values = [0.5, 3.0]"),
            vec!["cbv.psi", "[1, 10]"],
        ),
        (
            "unknown-model",
            base.replace("model = \"boom\"", "model = \"bom\""),
            vec!["model", "boom"],
        ),
    ];
    for (name, text, needles) in cases {
        let f = d.join(format!("{name}.toml"));
        std::fs::write(&f, text).unwrap();
        let out = d.join(format!("{name}.parquet"));
        let o = cranesim(&[
            "run",
            f.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
            "--quiet",
        ]);
        let e = String::from_utf8_lossy(&o.stderr).to_string();
        assert!(!o.status.success(), "{name}: accepted");
        assert_eq!(e.trim().lines().count(), 1, "{name}: one line: {e}");
        for n in needles {
            assert!(e.contains(n), "{name}: `{n}` missing from: {e}");
        }
        assert!(
            !out.exists() && !d.join(format!("{name}.parquet.parts")).exists(),
            "{name}: wrote output"
        );
    }
    let sc = short();
    for (args, needle) in [
        (vec!["--shard", "4/3"], "--shard"),
        (vec!["--shard", "0/3"], "--shard"),
        (vec!["--shard", "x"], "--shard"),
        (vec!["--cycles", "0"], "--cycles"),
        (vec!["--jobs", "0"], "--jobs"),
        (vec!["--out", "/nonexistent-dir/r.parquet"], "--out"),
        (vec!["--set", "cbv.psi=99"], "cbv.psi"),
    ] {
        let mut a = vec!["run", sc.as_str(), "--quiet"];
        a.extend(&args);
        let o = cranesim(&a);
        let e = String::from_utf8_lossy(&o.stderr).to_string();
        assert!(!o.status.success(), "{args:?} accepted");
        assert!(
            e.contains(needle) && e.trim().lines().count() == 1,
            "{args:?}: {e}"
        );
    }
}
