//! `cranesim summarize` and `cranesim compare` (issue 12 item 2), driven
//! through the real binary on small batches of the short boom scenario.

mod common;

use arrow_array::{Float64Array, RecordBatch, UInt64Array};
use common::{cranesim, table};
use std::path::{Path, PathBuf};

fn short() -> String {
    format!("{}/tests/data/short.toml", env!("CARGO_MANIFEST_DIR"))
}

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("cranesim-analysis-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn text(b: &[u8]) -> String {
    String::from_utf8_lossy(b).into_owned()
}

/// Runs `short.toml` for 8 cycles into `out` with `extra` arguments.
fn batch(out: &Path, extra: &[&str]) {
    batch_of(&short(), out, extra)
}

/// Runs scenario file `scenario` for 8 cycles into `out`.
fn batch_of(scenario: &str, out: &Path, extra: &[&str]) {
    let out = out.to_str().unwrap();
    let mut args = vec!["run", scenario, "--cycles", "8", "--quiet", "--out", out];
    args.extend_from_slice(extra);
    let o = cranesim(&args);
    assert!(o.status.success(), "run {args:?}: {}", text(&o.stderr));
}

fn f64s(t: &RecordBatch, name: &str) -> Vec<f64> {
    let a = t.column_by_name(name).unwrap();
    let a = a.as_any().downcast_ref::<Float64Array>().unwrap();
    a.iter().map(|v| v.unwrap_or(f64::NAN)).collect()
}

fn json_of(args: &[&str]) -> serde_json::Value {
    let o = cranesim(args);
    assert!(o.status.success(), "{args:?}: {}", text(&o.stderr));
    serde_json::from_str(&text(&o.stdout)).unwrap()
}

#[test]
fn summarize_counts_statuses_and_describes_every_metric() {
    let d = scratch("sum");
    let a = d.join("a.parquet");
    batch(&a, &[]);
    let s = json_of(&["summarize", a.to_str().unwrap(), "--json"]);
    assert_eq!(s["rows"], 8);
    assert_eq!(s["model"], "boom");
    assert_eq!(s["seed"], 7, "a number, as in the scenario file");
    let m = &s["models"][0];
    assert_eq!(m["model"], "boom");
    assert_eq!(m["status"][0]["status"], "ok");
    assert_eq!(m["status"][0]["count"], 8);
    let t = table(&a);
    let v = f64s(&t, "supply_energy");
    let mean = v.iter().sum::<f64>() / v.len() as f64;
    let e = m["metrics"]
        .as_array()
        .unwrap()
        .iter()
        .find(|x| x["name"] == "supply_energy")
        .expect("supply_energy described");
    assert_eq!(e["unit"], "J");
    assert_eq!(e["count"], 8);
    assert!((e["mean"].as_f64().unwrap() - mean).abs() <= 1e-9 * mean.abs());
    let mut sorted = v.clone();
    sorted.sort_by(f64::total_cmp);
    let median = 0.5 * (sorted[3] + sorted[4]);
    assert!((e["q50"].as_f64().unwrap() - median).abs() <= 1e-9 * median.abs());
    assert!(e["q05"].as_f64().unwrap() <= e["q95"].as_f64().unwrap());
    let params: Vec<&str> = m["parameters"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| p["name"].as_str().unwrap())
        .collect();
    assert_eq!(params, ["cbv.psi", "geometry.mass"]);
    // The terminal table names the statuses, the metrics and the quantiles.
    let o = cranesim(&["summarize", a.to_str().unwrap()]);
    assert!(o.status.success());
    let out = text(&o.stdout);
    for needle in [
        "status",
        "ok",
        "supply_energy",
        "q05",
        "q50",
        "q95",
        "geometry.mass",
    ] {
        assert!(out.contains(needle), "{needle} in\n{out}");
    }
}

#[test]
fn summarize_lists_failures_with_their_message() {
    let d = scratch("fail");
    let a = d.join("a.parquet");
    // A wall-time budget no cycle can meet: every row times out.
    let sc = d.join("s.toml");
    let body = std::fs::read_to_string(short()).unwrap();
    std::fs::write(&sc, body.replace("seed = 7", "seed = 7\nwall_time_budget = 1e-9")).unwrap();
    let o = cranesim(&[
        "run",
        sc.to_str().unwrap(),
        "--cycles",
        "4",
        "--quiet",
        "--out",
        a.to_str().unwrap(),
    ]);
    assert!(a.exists(), "{}", text(&o.stderr));
    let s = json_of(&["summarize", a.to_str().unwrap(), "--json"]);
    let st = &s["models"][0]["status"][0];
    assert_eq!(st["status"], "timeout");
    assert_eq!(st["count"], 4);
    assert!(st["example"].as_str().unwrap().contains("budget"), "{st}");
    let e = &s["models"][0]["metrics"][0];
    assert_eq!(e["count"], 0);
    assert!(e["mean"].is_null(), "no ok rows: no mean");
}

#[test]
fn compare_pairs_by_cycle_when_seed_and_cycles_agree() {
    let d = scratch("paired");
    let (a, b) = (d.join("a.parquet"), d.join("b.parquet"));
    batch(&a, &[]);
    batch(&b, &["--set", "cbv.psi=1"]);
    let o = cranesim(&["compare", a.to_str().unwrap(), b.to_str().unwrap(), "--json"]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let err = text(&o.stderr);
    assert!(
        err.contains("warning: fixed values") && err.contains("cbv.psi"),
        "{err}"
    );
    let c: serde_json::Value = serde_json::from_str(&text(&o.stdout)).unwrap();
    assert_eq!(c["method"], "paired");
    assert!(c["method_reason"].as_str().unwrap().contains("same seed 7"));
    let m = c["models"][0]["metrics"]
        .as_array()
        .unwrap()
        .iter()
        .find(|x| x["name"] == "oscillation_p2")
        .unwrap()
        .clone();
    // The estimate is the mean of the per-cycle differences.
    let (ta, tb) = (table(&a), table(&b));
    let ca = ta.column_by_name("cycle").unwrap();
    let cb = tb.column_by_name("cycle").unwrap();
    assert_eq!(
        ca.as_any().downcast_ref::<UInt64Array>().unwrap(),
        cb.as_any().downcast_ref::<UInt64Array>().unwrap()
    );
    let (va, vb) = (f64s(&ta, "oscillation_p2"), f64s(&tb, "oscillation_p2"));
    let diff: f64 = va.iter().zip(&vb).map(|(x, y)| y - x).sum::<f64>() / 8.0;
    let est = m["difference"]["estimate"].as_f64().unwrap();
    assert!((est - diff).abs() <= 1e-9 * diff.abs(), "{est} vs {diff}");
    assert_eq!(m["difference"]["n"], 8);
    assert_eq!(m["difference"]["df"], 7.0);
    let (lo, hi) = (
        m["difference"]["low"].as_f64().unwrap(),
        m["difference"]["high"].as_f64().unwrap(),
    );
    assert!(lo < est && est < hi);
    // The text form says which method it used, and names the one model
    // once (it printed "model boom" twice).
    let o = cranesim(&["compare", a.to_str().unwrap(), b.to_str().unwrap()]);
    let out = text(&o.stdout);
    assert!(
        out.contains("paired by cycle") && out.contains("95 % CI"),
        "{out}"
    );
    assert_eq!(out.matches("model boom").count(), 1, "{out}");
    assert!(!text(&o.stderr).contains("same file"));
    // A file compared with itself, or with a copy, is warned of.
    let copy = d.join("copy.parquet");
    std::fs::copy(&a, &copy).unwrap();
    for other in [&a, &copy] {
        let o = cranesim(&["compare", a.to_str().unwrap(), other.to_str().unwrap()]);
        assert!(o.status.success());
        assert!(
            text(&o.stderr).contains("warning: A and B are the same file"),
            "{}",
            text(&o.stderr)
        );
    }
}

#[test]
fn compare_uses_welch_when_the_seeds_differ() {
    let d = scratch("welch");
    let (a, b) = (d.join("a.parquet"), d.join("b.parquet"));
    batch(&a, &[]);
    batch(&b, &["--seed", "9"]);
    let o = cranesim(&["compare", a.to_str().unwrap(), b.to_str().unwrap(), "--json"]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    assert!(
        !text(&o.stderr).contains("warning"),
        "same scenario, only the seed differs: {}",
        text(&o.stderr)
    );
    let c: serde_json::Value = serde_json::from_str(&text(&o.stdout)).unwrap();
    assert_eq!(c["method"], "welch");
    assert!(c["method_reason"]
        .as_str()
        .unwrap()
        .contains("seeds differ (7 vs 9)"));
    let m = &c["models"][0]["metrics"][0];
    assert_eq!(m["difference"]["n"], 16);
    let df = m["difference"]["df"].as_f64().unwrap();
    assert!(
        df > 0.0 && df <= 14.0 + 1e-9,
        "Welch df in (0, n_a + n_b - 2]: {df}"
    );
    let o = cranesim(&["compare", a.to_str().unwrap(), b.to_str().unwrap()]);
    assert!(text(&o.stdout).contains("Welch (unpaired)"));
}

#[test]
fn compare_warns_of_another_scenario_text() {
    let d = scratch("text");
    let (a, b) = (d.join("a.parquet"), d.join("b.parquet"));
    batch(&a, &[]);
    let sc = d.join("s.toml");
    let body = std::fs::read_to_string(short()).unwrap();
    std::fs::write(&sc, body + "# edited\n").unwrap();
    batch_of(sc.to_str().unwrap(), &b, &[]);
    let o = cranesim(&["compare", a.to_str().unwrap(), b.to_str().unwrap()]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let e = text(&o.stderr);
    assert!(
        e.contains("warning: the scenarios differ") && e.contains("s.toml"),
        "{e}"
    );
    assert!(
        text(&o.stdout).contains("paired by cycle"),
        "same seed and cycles"
    );
}

#[test]
fn compare_refuses_other_models_and_bad_files_in_one_line() {
    let d = scratch("refuse");
    let (a, b) = (d.join("a.parquet"), d.join("b.parquet"));
    batch(&a, &[]);
    // Another model: a sample-only run of the harvester pair.
    let o = cranesim(&[
        "run",
        "harvester-table9",
        "--sample-only",
        "--quiet",
        "--out",
        b.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let o = cranesim(&["compare", a.to_str().unwrap(), b.to_str().unwrap()]);
    assert!(!o.status.success());
    let e = text(&o.stderr);
    assert_eq!(e.lines().count(), 1, "{e}");
    assert!(
        e.starts_with("error:") && e.contains("`boom`") && e.contains("`c2, c22`"),
        "{e}"
    );
    // Not a results file: one line naming it.
    let junk = d.join("junk.parquet");
    std::fs::write(&junk, "not parquet").unwrap();
    for args in [
        vec!["summarize", junk.to_str().unwrap()],
        vec!["compare", a.to_str().unwrap(), junk.to_str().unwrap()],
    ] {
        let o = cranesim(&args);
        let e = text(&o.stderr);
        assert!(!o.status.success());
        assert!(
            e.starts_with("error:") && e.contains("junk.parquet") && e.lines().count() == 1,
            "{e}"
        );
    }
    let o = cranesim(&["summarize", d.join("missing.parquet").to_str().unwrap()]);
    assert!(text(&o.stderr).contains("missing.parquet"));
}
