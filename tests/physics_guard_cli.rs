//! The physics guard through the real binary (issue 32): a cycle that
//! breaks its energy ledger, its pressure bound or its pump's capacity is
//! recorded `invalid` with the reason, its metrics kept in the file but
//! not analysed, the batch goes on, `summarize` counts it and the exit code
//! follows `--max-failed`; `simulate` prints the reason and exits 4.

mod common;

use common::{cranesim, table};
use std::path::PathBuf;

fn short() -> String {
    format!("{}/tests/data/short.toml", env!("CARGO_MANIFEST_DIR"))
}

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("cranesim-guard-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn strings(t: &arrow_array::RecordBatch, name: &str) -> Vec<String> {
    let a = t.column_by_name(name).unwrap();
    let a = a.as_any().downcast_ref::<arrow_array::StringArray>().unwrap();
    a.iter().map(|v| v.unwrap_or("").to_string()).collect()
}

fn floats(t: &arrow_array::RecordBatch, name: &str) -> Vec<Option<f64>> {
    let a = t.column_by_name(name).unwrap();
    let a = a.as_any().downcast_ref::<arrow_array::Float64Array>().unwrap();
    a.iter().collect()
}

/// Half the cycles get an energy tolerance (1e-6 of the supply) their
/// ledger cannot meet (the short boom cycle closes to ~1e-4), the other
/// half one it meets (1): the first are `invalid` naming the check, with
/// their metrics in the file; the others `ok`; `summarize` counts both and
/// leaves the invalid rows out of the statistics.
#[test]
fn a_cycle_past_the_energy_tolerance_is_invalid_and_the_batch_goes_on() {
    let d = scratch("energy");
    let f = d.join("tight.toml");
    std::fs::write(
        &f,
        std::fs::read_to_string(short()).unwrap()
            + "\n[vary.\"numerics.energy_tolerance\"]\ndist = \"choice\"\nvalues = [1.0e-6, 1.0]\n",
    )
    .unwrap();
    let out = d.join("r.parquet");
    let o = cranesim(&[
        "run",
        f.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--quiet",
        "--max-failed",
        "1",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let t = table(&out);
    let (status, message) = (strings(&t, "status"), strings(&t, "message"));
    let tol = floats(&t, "numerics.energy_tolerance");
    let residual = floats(&t, "energy_residual_relative");
    let mut n_invalid = 0;
    for i in 0..t.num_rows() {
        if tol[i] == Some(1.0e-6) {
            assert_eq!(status[i], "invalid", "row {i}");
            assert!(
                message[i].contains("energy ledger") && message[i].contains("energy_residual_relative"),
                "{}",
                message[i]
            );
            // The metrics are kept: the residual that broke the bound is there to see.
            assert!(residual[i].is_some_and(|r| r.abs() > 1.0e-6), "{:?}", residual[i]);
            n_invalid += 1;
        } else {
            assert_eq!(status[i], "ok", "row {i}: {}", message[i]);
        }
    }
    assert!(n_invalid > 0 && n_invalid < t.num_rows());
    // summarize counts the invalid rows and describes only the ok ones.
    let s = cranesim(&["summarize", out.to_str().unwrap(), "--json"]);
    assert!(s.status.success());
    let j: serde_json::Value = serde_json::from_slice(&s.stdout).unwrap();
    let model = &j["models"][0];
    let count = |st: &str| {
        model["status"]
            .as_array()
            .unwrap()
            .iter()
            .find(|c| c["status"] == st)
            .map_or(0, |c| c["count"].as_u64().unwrap())
    };
    assert_eq!(count("invalid") as usize, n_invalid);
    assert_eq!((count("ok") + count("invalid")) as usize, t.num_rows());
    let supply = model["metrics"]
        .as_array()
        .unwrap()
        .iter()
        .find(|m| m["name"] == "supply_energy")
        .unwrap();
    assert_eq!(
        supply["count"].as_u64().unwrap(),
        count("ok"),
        "statistics over the ok rows only"
    );
    // With the default --max-failed (0.5) a batch whose every row is
    // invalid exits 3 after writing its file.
    let out2 = d.join("all.parquet");
    let o = cranesim(&[
        "run",
        short().as_str(),
        "--cycles",
        "4",
        "--set",
        "numerics.energy_tolerance=1e-6",
        "--out",
        out2.to_str().unwrap(),
        "--quiet",
    ]);
    assert_eq!(o.status.code(), Some(3), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(strings(&table(&out2), "status").iter().all(|s| s == "invalid"));
}

/// `simulate` of a cycle that breaks a bound prints its metrics, names the
/// check on stderr and exits 4 (not the input-error code 1).
#[test]
fn simulate_reports_an_invalid_cycle_with_its_own_exit_code() {
    let o = cranesim(&[
        "simulate",
        "boom",
        "--set",
        "numerics.energy_tolerance=1e-6",
        "--json",
    ]);
    assert_eq!(o.status.code(), Some(4));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("invalid") && err.contains("energy ledger"), "{err}");
    let j: serde_json::Value = serde_json::from_slice(&o.stdout).expect("the metrics are printed");
    assert!(j["energy_residual_relative"].as_f64().unwrap() > 1e-6);
    // The default cycle is within every bound.
    let o = cranesim(&["simulate", "boom", "--json"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    // Bad settings are input errors (1), naming the field.
    let o = cranesim(&["simulate", "knuckle", "--set", "outer.ports.shock.p_crack=1.5e7"]);
    assert_eq!(o.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&o.stderr).contains("outer.ports.shock.p_crack"));
}

/// The failure time [s] in a divergence message ("diverged at t = 13.0350 s: ...").
fn failure_time(message: &str) -> f64 {
    let rest = message
        .split("diverged at t = ")
        .nth(1)
        .unwrap_or_else(|| panic!("{message}"));
    rest.split(' ').next().unwrap().parse().unwrap()
}

/// Issue 36 item 3: a diverged cycle keeps its channels up to the failure.
/// A divergence bound of 250 bar (numerics.max_pressure), which the
/// lowering's piston pressure exceeds, makes
/// every cycle diverge; `run --timeseries` writes each cycle's channels,
/// flagged `diverged` in the series' `status` column, ending within one
/// recording interval (0.05 s for the scenario, 0.01 s for simulate)
/// before the failure time the results file states; `simulate --out`
/// writes the trace with `cranesim.status = diverged` and exits 1. Before,
/// the time series had 0 rows and simulate wrote nothing.
#[test]
fn a_diverged_cycle_keeps_its_trace_up_to_the_failure() {
    let dir = scratch("trace");
    let (out, ts) = (dir.join("r.parquet"), dir.join("ts.parquet"));
    let o = cranesim(&[
        "run",
        "boom-robustness",
        "--cycles",
        "3",
        "--quiet",
        "--set",
        "numerics.max_pressure=2.5e7",
        "--out",
        out.to_str().unwrap(),
        "--timeseries",
        ts.to_str().unwrap(),
    ]);
    assert!(!o.status.success(), "every cycle failed");
    let results = table(&out);
    let series = table(&ts);
    let cycles = results.column_by_name("cycle").unwrap();
    let cycles = cycles
        .as_any()
        .downcast_ref::<arrow_array::UInt64Array>()
        .unwrap();
    let ts_cycle = series.column_by_name("cycle").unwrap();
    let ts_cycle = ts_cycle
        .as_any()
        .downcast_ref::<arrow_array::UInt64Array>()
        .unwrap();
    let (ts_status, ts_t) = (strings(&series, "status"), floats(&series, "t"));
    for (k, (status, message)) in strings(&results, "status")
        .iter()
        .zip(strings(&results, "message"))
        .enumerate()
    {
        assert_eq!(status, "diverged", "{message}");
        let t_fail = failure_time(&message);
        let rows: Vec<usize> = (0..series.num_rows())
            .filter(|&i| ts_cycle.value(i) == cycles.value(k))
            .collect();
        assert!(rows.len() > 100, "cycle {k}: {} rows", rows.len());
        assert!(rows.iter().all(|&i| ts_status[i] == "diverged"));
        let last = ts_t[*rows.last().unwrap()].unwrap();
        assert!(
            last <= t_fail && last > t_fail - 0.05 - 1e-9,
            "cycle {k}: last sample {last} s, failure {t_fail} s"
        );
    }
    let div = dir.join("div.parquet");
    let o = cranesim(&[
        "simulate",
        "boom",
        "--set",
        "numerics.max_pressure=2.5e7",
        "--out",
        div.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(1));
    let err = String::from_utf8_lossy(&o.stderr);
    let t_fail = failure_time(&err);
    let b = parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder::try_new(
        std::fs::File::open(&div).unwrap(),
    )
    .unwrap();
    let meta = b.schema().metadata().clone();
    assert_eq!(meta.get("cranesim.status").map(String::as_str), Some("diverged"));
    assert!(meta["cranesim.failure"].contains("numerics.max_pressure"));
    let t = floats(&table(&div), "t");
    let last = t.last().unwrap().unwrap();
    assert!(
        last <= t_fail && last > t_fail - 0.01 - 1e-9,
        "simulate: last sample {last} s, failure {t_fail} s"
    );
    std::fs::remove_dir_all(&dir).ok();
}
