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

/// `simulate --json` (issue 36 item 5): `metrics` and `units` are separate
/// objects with the same keys, the metrics also stay top-level keys (the
/// contract since issue 2), and a null metric is explained.
#[test]
fn simulate_json_has_metrics_and_units_as_separate_objects() {
    for model in ["boom", "c22", "knuckle"] {
        let o = cranesim(&["simulate", model, "--json"]);
        assert!(o.status.success(), "{model}: {}", stderr(&o));
        let j: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
        assert_eq!(j["model"], model);
        let metrics = j["metrics"].as_object().unwrap();
        let units = j["units"].as_object().unwrap();
        let declared: serde_json::Value =
            serde_json::from_str(&stdout(&cranesim(&["metrics", model, "--json"]))).unwrap();
        let declared: Vec<&str> = declared["metrics"]
            .as_array()
            .unwrap()
            .iter()
            .map(|m| m["name"].as_str().unwrap())
            .collect();
        assert_eq!(metrics.len(), declared.len(), "{model}: every declared metric");
        for name in &declared {
            assert!(units[*name].is_string(), "{model}: unit of {name}");
            assert_eq!(j[*name], metrics[*name], "{model}: top-level {name} as before");
            if metrics[*name].is_null() {
                assert!(
                    j["undefined_metrics"][*name].is_string(),
                    "{model}: why {name} is null"
                );
            } else {
                assert!(metrics[*name].is_number(), "{model}: {name} is a number");
            }
        }
        assert!(!metrics.contains_key("units") && !units.contains_key("units"));
    }
}

/// `cranesim channels MODEL` (issue 36 item 6) lists exactly the columns
/// `simulate --out` writes, in their order after `t`, with the same units.
#[test]
fn channels_lists_the_columns_simulate_writes() {
    use parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder;
    let dir = std::env::temp_dir().join(format!("cranesim-channels-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    for model in ["boom", "c2", "ahc"] {
        let o = cranesim(&["channels", model, "--json"]);
        assert!(o.status.success(), "{}", stderr(&o));
        let j: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
        assert_eq!(j["model"], model);
        let listed: Vec<(String, String)> = j["channels"]
            .as_array()
            .unwrap()
            .iter()
            .map(|c| {
                assert!(!c["description"].as_str().unwrap().is_empty(), "{c}");
                (
                    c["name"].as_str().unwrap().into(),
                    c["unit"].as_str().unwrap().into(),
                )
            })
            .collect();
        let path = dir.join(format!("{model}.parquet"));
        let o = cranesim(&["simulate", model, "--out", path.to_str().unwrap()]);
        assert!(o.status.success(), "{model}: {}", stderr(&o));
        let schema = ParquetRecordBatchReaderBuilder::try_new(std::fs::File::open(&path).unwrap())
            .unwrap()
            .schema()
            .clone();
        let written: Vec<(String, String)> = schema
            .fields()
            .iter()
            .skip(1)
            .map(|f| (f.name().clone(), f.metadata()["unit"].clone()))
            .collect();
        assert_eq!(listed, written, "{model}");
        let text = stdout(&cranesim(&["channels", model]));
        assert!(listed.iter().all(|(n, _)| text.contains(n.as_str())), "{text}");
    }
    std::fs::remove_dir_all(&dir).ok();
}

/// `cranesim list --json` (issue 36 item 6): the models and scenarios of
/// `cranesim list`, each scenario naming models that exist.
#[test]
fn list_json_names_every_model_and_scenario() {
    let o = cranesim(&["list", "--json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let j: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    let text = stdout(&cranesim(&["list"]));
    let models: Vec<&str> = j["models"]
        .as_array()
        .unwrap()
        .iter()
        .map(|m| m["name"].as_str().unwrap())
        .collect();
    assert!(models.contains(&"boom") && models.contains(&"ahc"), "{models:?}");
    for m in &models {
        assert!(text.contains(&format!("  {m} ")), "{m} in `cranesim list`");
    }
    let scenarios = j["scenarios"].as_array().unwrap();
    assert!(scenarios.len() > 5);
    for s in scenarios {
        let name = s["name"].as_str().unwrap();
        assert!(text.contains(name), "{name}");
        assert!(!s["description"].as_str().unwrap().is_empty(), "{name}");
        let used = s["models"].as_array().unwrap();
        assert!(!used.is_empty(), "{name} names its models");
        for m in used {
            assert!(models.contains(&m.as_str().unwrap()), "{name}: {m}");
        }
    }
}

/// `cranesim metrics MODEL` (issue 36 item 6): every metric says what it
/// is; no two metrics of a model share a description (the boom's ten
/// ledger terms were all "energy ledger term").
#[test]
fn every_metric_has_its_own_description() {
    let list: serde_json::Value = serde_json::from_str(&stdout(&cranesim(&["list", "--json"]))).unwrap();
    for m in list["models"].as_array().unwrap() {
        let model = m["name"].as_str().unwrap();
        let j: serde_json::Value =
            serde_json::from_str(&stdout(&cranesim(&["metrics", model, "--json"]))).unwrap();
        let mut seen = std::collections::HashMap::new();
        for metric in j["metrics"].as_array().unwrap() {
            let (name, doc) = (
                metric["name"].as_str().unwrap(),
                metric["description"].as_str().unwrap(),
            );
            assert!(doc.len() > 10, "{model}.{name}: {doc:?}");
            if let Some(other) = seen.insert(doc.to_string(), name.to_string()) {
                panic!("{model}: {name} and {other} share the description {doc:?}");
            }
        }
    }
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
