//! The command-line contract of issue 2, driven through the real binary.

use std::process::{Command, Output};

fn cranesim(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_cranesim"))
        .args(args)
        .output()
        .expect("binary runs")
}

fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

#[test]
fn list_names_the_boom() {
    let o = cranesim(&["list"]);
    assert!(o.status.success());
    assert!(stdout(&o).contains("boom"));
}

#[test]
fn params_lists_every_path_once_with_unit_default_bounds_source() {
    let o = cranesim(&["params", "boom", "--json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let all: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    assert_eq!(all["model"], "boom");
    assert_eq!(all["presets"], serde_json::json!([]), "the boom ships no presets");
    let list = all["parameters"].as_array().expect("a list of parameters");
    let psi = list
        .iter()
        .find(|e| e["path"] == "cbv.psi")
        .expect("cbv.psi listed");
    assert_eq!(psi["default"], 3.0);
    assert_eq!(psi["unit"], "-");
    assert!(psi["source"].as_str().unwrap().contains("paper III"));
    let mut paths: Vec<&str> = list.iter().map(|e| e["path"].as_str().unwrap()).collect();
    let n = paths.len();
    paths.sort();
    paths.dedup();
    assert_eq!(paths.len(), n, "paths are unique");
    for e in list {
        let (d, lo, hi) = (
            e["default"].as_f64().unwrap(),
            e["min"].as_f64().unwrap(),
            e["max"].as_f64().unwrap(),
        );
        assert!(
            lo <= d && d <= hi,
            "{}: default {d} outside [{lo}, {hi}]",
            e["path"]
        );
        assert!(
            !e["source"].as_str().unwrap().is_empty(),
            "{} has a source",
            e["path"]
        );
    }
    // The human-readable table too.
    let o = cranesim(&["params", "boom"]);
    assert!(stdout(&o).contains("cylinder.friction.fs"));
}

#[test]
fn simulate_json_has_the_contract_metrics_and_set_changes_them() {
    let o = cranesim(&["simulate", "boom", "--json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let m: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    for key in ["oscillation_p2", "oscillation_p3", "supply_energy"] {
        assert!(m[key].as_f64().unwrap().is_finite(), "{key}");
    }
    let o1 = cranesim(&["simulate", "boom", "--set", "cbv.psi=1", "--json"]);
    let m1: serde_json::Value = serde_json::from_str(&stdout(&o1)).unwrap();
    assert!(m1["oscillation_p2"].as_f64().unwrap() < m["oscillation_p2"].as_f64().unwrap());
}

#[test]
fn bad_parameters_are_clear_errors_naming_the_path() {
    let o = cranesim(&["simulate", "boom", "--set", "cbv.pis=1"]);
    assert!(!o.status.success());
    let e = stderr(&o);
    assert!(e.contains("cbv.pis") && e.contains("cbv.psi"), "{e}");
    let o = cranesim(&["simulate", "boom", "--set", "cbv.psi=0.5"]);
    assert!(!o.status.success());
    let e = stderr(&o);
    assert!(e.contains("cbv.psi") && e.contains("[1, 10]"), "{e}");
    let o = cranesim(&["simulate", "boom", "--set", "cbv.psi=abc"]);
    assert!(!o.status.success() && stderr(&o).contains("not a number"));
    let o = cranesim(&["simulate", "crane9"]);
    assert!(!o.status.success() && stderr(&o).contains("boom"));
    let o = cranesim(&["simulate", "boom", "--out", "/nonexistent-dir/ts.parquet"]);
    assert!(!o.status.success() && stderr(&o).contains("--out"));
}

#[test]
fn simulate_writes_parquet_channels_with_units() {
    use parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder;
    let dir = std::env::temp_dir().join(format!("cranesim-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("ts.parquet");
    let o = cranesim(&["simulate", "boom", "--out", path.to_str().unwrap(), "--json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let builder = ParquetRecordBatchReaderBuilder::try_new(std::fs::File::open(&path).unwrap()).unwrap();
    let schema = builder.schema().clone();
    for (name, unit) in [
        ("t", "s"),
        ("x", "m"),
        ("p1", "Pa"),
        ("p2", "Pa"),
        ("p3", "Pa"),
        ("u_ref", "-"),
    ] {
        let f = schema
            .field_with_name(name)
            .unwrap_or_else(|_| panic!("column {name}"));
        assert_eq!(f.metadata().get("unit").map(String::as_str), Some(unit), "{name}");
    }
    let rows: usize = builder.build().unwrap().map(|b| b.unwrap().num_rows()).sum();
    assert_eq!(rows, 2200, "22 s at 0.01 s");
    std::fs::remove_dir_all(&dir).ok();
}

/// `cranesim list | head -1`: the reader goes away; the binary ends by
/// SIGPIPE, quietly, rather than panicking on a closed stdout.
#[test]
fn a_closed_stdout_pipe_ends_quietly() {
    use std::os::unix::process::ExitStatusExt;
    // The reader is closed before the child starts: with a reader closed
    // only after spawn, a fast child may fit its whole output in the pipe's
    // buffer first and exit 0 (seen on CI's machine).
    let (reader, writer) = std::io::pipe().unwrap();
    drop(reader);
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_cranesim"))
        .args(["params", "knuckle"])
        .stdout(writer)
        .stderr(std::process::Stdio::piped())
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(!stderr.contains("panicked"), "{stderr}");
    const SIGPIPE: i32 = 13; // Linux
    assert_eq!(o.status.signal(), Some(SIGPIPE), "{:?}", o.status);
}
