//! Tests of the measured-data import.

use super::*;
use arrow_array::{ArrayRef, Float64Array, Int64Array, RecordBatch, StringArray};
use parquet::arrow::ArrowWriter;
use std::path::PathBuf;
use std::sync::Arc;

fn model() -> ModelChannels {
    ModelChannels::new(
        &[("u_ref", "-")],
        &[("x", "m"), ("p1", "Pa"), ("p2", "Pa"), ("p3", "Pa")],
    )
}

fn tmp(name: &str) -> PathBuf {
    std::env::temp_dir().join(format!("cranesim_measured_{}_{name}", std::process::id()))
}

fn write(name: &str, text: &str) -> PathBuf {
    let p = tmp(name);
    std::fs::write(&p, text).unwrap();
    p
}

/// The channel map of the brief, with `gaps` and an extra `[options]` line.
fn map_text(gaps: &str) -> String {
    format!(
        r#"# channel map
time = {{ column = "t", unit = "s" }}          # unit s or ms
experiment = "exp"
[inputs]
u_ref = {{ column = "cmd", unit = "-" }}
[outputs]
x  = {{ column = "stroke_mm", unit = "mm" }}
p2 = {{ column = "p_piston", unit = "bar" }}
p3 = {{ column = "p_rod", unit = "bar" }}
[options]
gaps = "{gaps}"
min_duration = 2.0
"#
    )
}

fn map(gaps: &str) -> ChannelMap {
    parse_channel_map(&map_text(gaps), "test.toml").unwrap()
}

/// Rows `exp,t,cmd,stroke_mm,p_piston,p_rod`: each experiment `n` samples
/// at 0.01 s from t = 0; stroke 100 + i mm, p_piston 50 + 0.1 i bar.
fn rows(exps: &[(&str, usize)]) -> Vec<Vec<String>> {
    let mut out = Vec::new();
    for (e, n) in exps {
        for i in 0..*n {
            out.push(vec![
                e.to_string(),
                format!("{}", i as f64 * 0.01),
                "0.5".into(),
                format!("{}", 100.0 + i as f64),
                format!("{}", 50.0 + 0.1 * i as f64),
                "10".into(),
            ]);
        }
    }
    out
}

fn csv(rows: &[Vec<String>]) -> String {
    let mut s = String::from("exp,t,cmd,stroke_mm,p_piston,p_rod\n");
    for r in rows {
        s.push_str(&r.join(","));
        s.push('\n');
    }
    s
}

fn load_csv(name: &str, rows: &[Vec<String>], gaps: &str) -> Result<MeasuredSet, String> {
    let p = write(name, &csv(rows));
    load_measured(&p, Some(&map(gaps)), &model())
}

fn err_csv(name: &str, rows: &[Vec<String>], gaps: &str) -> String {
    let e = load_csv(name, rows, gaps).unwrap_err();
    assert!(!e.contains('\n'), "one line: {e}");
    assert!(e.contains(name), "names the file: {e}");
    e
}

fn has(e: &str, parts: &[&str]) {
    for p in parts {
        assert!(e.contains(p), "`{p}` missing in: {e}");
    }
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-9 * (1.0 + a.abs().max(b.abs()))
}

// ---------------------------------------------------------------- round trips

#[test]
fn measured_parquet_round_trip_with_experiment_column() {
    let n = 300;
    let mut exp = Vec::new();
    let (mut t, mut cmd, mut x, mut p2, mut p3) = (vec![], vec![], vec![], vec![], vec![]);
    for e in ["lift 500 kg", "lower 500 kg"] {
        for i in 0..n {
            exp.push(e);
            t.push(10.0 + i as f64 * 0.01);
            cmd.push(if e.starts_with("lift") { 40.0 } else { -40.0 });
            x.push(100.0 + i as f64);
            p2.push(50.0 + 0.1 * i as f64);
            p3.push(Some(10.0));
        }
    }
    let cols: Vec<(&str, ArrayRef)> = vec![
        ("exp", Arc::new(StringArray::from(exp))),
        ("t", Arc::new(Float64Array::from(t))),
        ("cmd", Arc::new(Float64Array::from(cmd))),
        ("stroke_mm", Arc::new(Float64Array::from(x))),
        ("p_piston", Arc::new(Float64Array::from(p2))),
        ("p_rod", Arc::new(Float64Array::from(p3))),
    ];
    let batch = RecordBatch::try_from_iter(cols).unwrap();
    let p = tmp("round_trip.parquet");
    let mut w = ArrowWriter::try_new(std::fs::File::create(&p).unwrap(), batch.schema(), None).unwrap();
    w.write(&batch).unwrap();
    w.close().unwrap();

    let text = map_text("error").replace(r#"unit = "-""#, r#"unit = "%""#);
    let m = parse_channel_map(&text, "map.toml").unwrap();
    let set = load_measured(&p, Some(&m), &model()).unwrap();
    assert_eq!(set.source, p.display().to_string());
    assert!(set.warnings.is_empty(), "{:?}", set.warnings);
    assert_eq!(set.experiments.len(), 2);
    let e = &set.experiments[1];
    assert_eq!(e.name, "lower 500 kg");
    assert_eq!(e.time.len(), n);
    assert!(close(e.time[0], 10.0), "time starts where the file starts");
    assert!(close(e.dt(), 0.01));
    assert!(e.mask.iter().all(|&m| m));
    assert_eq!(e.inputs.len(), 1);
    assert!(close(e.input("u_ref").unwrap()[5], -0.4), "% -> fraction");
    // Outputs in model order x, p2, p3 (p1 not mapped).
    let names: Vec<&str> = e.outputs.iter().map(|(n, _)| n.as_str()).collect();
    assert_eq!(names, ["x", "p2", "p3"]);
    assert!(close(e.output("x").unwrap()[7], 0.107), "mm -> m");
    assert!(close(e.output("p2").unwrap()[10], 51.0e5), "bar -> Pa");
    assert!(close(e.output("p3").unwrap()[0], 10.0e5));
}

#[test]
fn measured_parquet_integer_experiment_and_default_map() {
    // What `cranesim measure` writes: t, experiment, SI channels named like the model.
    let n = 250;
    let exp: Vec<i64> = (0..2 * n).map(|i| (i / n) as i64 + 1).collect();
    let t: Vec<f64> = (0..2 * n).map(|i| (i % n) as f64 * 0.01).collect();
    let u: Vec<f64> = vec![0.3; 2 * n];
    let x: Vec<f64> = (0..2 * n).map(|i| 0.001 * (i % n) as f64).collect();
    let p1: Vec<Option<f64>> = (0..2 * n).map(|_| Some(2.0e6)).collect();
    let cols: Vec<(&str, ArrayRef)> = vec![
        ("experiment", Arc::new(Int64Array::from(exp))),
        ("t", Arc::new(Float64Array::from(t))),
        ("u_ref", Arc::new(Float64Array::from(u))),
        ("x", Arc::new(Float64Array::from(x))),
        ("p1", Arc::new(Float64Array::from(p1))),
        ("comment_free", Arc::new(Float64Array::from(vec![0.0; 2 * n]))),
    ];
    let batch = RecordBatch::try_from_iter(cols).unwrap();
    let p = tmp("default_map.parquet");
    let mut w = ArrowWriter::try_new(std::fs::File::create(&p).unwrap(), batch.schema(), None).unwrap();
    w.write(&batch).unwrap();
    w.close().unwrap();
    let set = load_measured(&p, None, &model()).unwrap();
    assert_eq!(set.experiments.len(), 2);
    assert_eq!(set.experiments[0].name, "1");
    assert_eq!(set.experiments[1].name, "2");
    assert_eq!(set.experiments[1].output("p1").unwrap()[3], 2.0e6);
    assert_eq!(set.experiments[1].output("x").unwrap()[3], 0.003);
    assert_eq!(set.warnings.len(), 1);
    has(&set.warnings[0], &["comment_free", "ignored"]);
}

#[test]
fn measured_csv_round_trip_semicolon_comments_integer_experiment() {
    let mut s =
        String::from("# exported by the test rig\n# units: see map\nexp;t;cmd;stroke_mm;p_piston;p_rod\r\n");
    for e in 1..=2 {
        s.push_str("\n# next experiment\n");
        for i in 0..100 {
            // Decimal comma, as a German-locale spreadsheet writes it.
            let t = format!("{:.3}", i as f64 * 0.025).replace('.', ",");
            s.push_str(&format!("{e};{t};0,5;{};{};\"10\"\r\n", 100 + i, 50 + i));
        }
    }
    let p = write("semicolon.csv", &s);
    let set = load_measured(&p, Some(&map("error")), &model()).unwrap();
    assert!(set.warnings.is_empty(), "{:?}", set.warnings);
    assert_eq!(set.experiments.len(), 2);
    let e = &set.experiments[1];
    assert_eq!(e.name, "2");
    assert_eq!(e.time.len(), 100);
    assert!(close(e.time[99], 2.475));
    assert!(close(e.input("u_ref").unwrap()[0], 0.5));
    assert!(close(e.output("x").unwrap()[1], 0.101));
    assert!(close(e.output("p2").unwrap()[2], 52.0e5));
}

#[test]
fn measured_csv_round_trip_comma_text_experiment() {
    let r = rows(&[("lift", 250), ("lower", 300)]);
    let set = load_csv("comma.csv", &r, "error").unwrap();
    assert_eq!(set.experiments.len(), 2);
    assert_eq!(set.experiments[0].name, "lift");
    assert_eq!(set.experiments[1].time.len(), 300);
    assert!(close(set.experiments[1].output("p3").unwrap()[0], 1.0e6));
}

#[test]
fn measured_time_in_ms() {
    let mut r = rows(&[("a", 300)]);
    for (i, row) in r.iter_mut().enumerate() {
        row[1] = format!("{}", 1000 + i * 10);
    }
    let text = map_text("error").replace(r#"unit = "s""#, r#"unit = "ms""#);
    let p = write("ms.csv", &csv(&r));
    let set = load_measured(&p, Some(&parse_channel_map(&text, "m").unwrap()), &model()).unwrap();
    let e = &set.experiments[0];
    assert!(close(e.time[0], 1.0));
    assert!(close(e.dt(), 0.01));
}

// ---------------------------------------------------------------- units

#[test]
fn measured_unit_conversion() {
    assert_eq!(to_si(2.0, "bar", "Pa").unwrap(), 2.0e5);
    assert_eq!(to_si(250.0, "mm", "m").unwrap(), 0.25);
    assert_eq!(to_si(50.0, "%", "-").unwrap(), 0.5);
    assert_eq!(to_si(3.0, "MPa", "Pa").unwrap(), 3.0e6);
    assert_eq!(to_si(7.0, "kPa", "Pa").unwrap(), 7.0e3);
    assert!(close(to_si(1.0, "psi", "Pa").unwrap(), 6894.757293168361));
    assert_eq!(to_si(12.0, "cm", "m").unwrap(), 0.12);
    assert_eq!(to_si(1500.0, "ms", "s").unwrap(), 1.5);
    assert!(close(to_si(180.0, "deg", "rad").unwrap(), std::f64::consts::PI));
    assert_eq!(to_si(4.2, "Pa", "Pa").unwrap(), 4.2);
    assert_eq!(to_si(4.2, "N*m", "N*m").unwrap(), 4.2, "identity for any SI unit");
    let c = conversion("degC", "K").unwrap();
    assert_eq!((c.factor, c.offset), (1.0, 273.15));
    let e = to_si(1.0, "bar", "m").unwrap_err();
    has(&e, &["unit mismatch", "`bar`", "pressure", "`m`", "m, mm, cm"]);
    let e = to_si(1.0, "BAR", "Pa").unwrap_err();
    has(&e, &["`BAR`", "did you mean `bar`", "supported units", "psi"]);
    assert!(to_si(1.0, "mPa", "Pa").is_err(), "milli-pascal is not MPa");
}

// ---------------------------------------------------------------- channel map

#[test]
fn measured_parse_channel_map_example() {
    let m = map("interpolate");
    assert_eq!(
        m.time,
        ChannelSpec {
            name: "time".into(),
            column: "t".into(),
            unit: "s".into()
        }
    );
    assert_eq!(m.experiment.as_deref(), Some("exp"));
    assert_eq!(m.inputs.len(), 1);
    assert_eq!(m.inputs[0].column, "cmd");
    assert_eq!(m.outputs.len(), 3);
    assert!(m
        .outputs
        .iter()
        .any(|s| s.name == "p2" && s.column == "p_piston" && s.unit == "bar"));
    assert_eq!(m.gaps, GapPolicy::Interpolate);
    assert_eq!(m.min_duration, 2.0);
    // Defaults: no [options], no time (t in s), no experiment; integer min_duration.
    let m = parse_channel_map("[inputs]\nu_ref = { column = \"u\", unit = \"-\" }\n[outputs]\nx = { column = \"x\", unit = \"m\" }\n", "m")
        .unwrap();
    assert_eq!(
        (m.gaps, m.min_duration, m.experiment),
        (GapPolicy::Error, 2.0, None)
    );
    assert_eq!(m.time.column, "t");
    let m = parse_channel_map(
        "[inputs]\nu_ref = { column = \"u\", unit = \"-\" }\n[outputs]\nx = { column = \"x\", unit = \"m\" }\n[options]\nmin_duration = 5\n",
        "m",
    )
    .unwrap();
    assert_eq!(m.min_duration, 5.0);
}

#[test]
fn measured_parse_channel_map_errors() {
    let one_line = |e: &str| assert!(!e.contains('\n'), "{e}");
    // Unknown key, with line:column.
    let e = parse_channel_map(
        &map_text("error").replace("experiment =", "experimnet ="),
        "rig.toml",
    )
    .unwrap_err();
    one_line(&e);
    has(&e, &["rig.toml:3:1", "unknown field `experimnet`", "experiment"]);
    let e = parse_channel_map(
        &map_text("error").replace("unit = \"mm\"", "unit = \"mm\", scale = 2"),
        "rig.toml",
    )
    .unwrap_err();
    has(&e, &["rig.toml:7:", "unknown field `scale`", "column", "unit"]);
    let e = parse_channel_map(
        &map_text("error").replace("min_duration", "min_durration"),
        "rig.toml",
    )
    .unwrap_err();
    has(&e, &["rig.toml:12:1", "min_durration", "gaps", "min_duration"]);
    // Unknown gap policy.
    let e = parse_channel_map(&map_text("ignore"), "rig.toml").unwrap_err();
    has(
        &e,
        &[
            "rig.toml:11:8",
            "options.gaps = \"ignore\"",
            "\"error\"",
            "\"interpolate\"",
            "\"mask\"",
        ],
    );
    // Unknown unit, at its position.
    let e = parse_channel_map(
        &map_text("error")
            .replace("\"bar\" }}\np3", "\"bars\" }}\np3")
            .replace("unit = \"bar\" }\np3", "unit = \"bars\" }\np3"),
        "rig.toml",
    )
    .unwrap_err();
    has(
        &e,
        &[
            "rig.toml:8:",
            "output `p2`",
            "column `p_piston`",
            "`bars`",
            "supported units",
            "bar",
        ],
    );
    // Time unit must be a time.
    let e = parse_channel_map(
        &map_text("error").replace("unit = \"s\"", "unit = \"mm\""),
        "rig.toml",
    )
    .unwrap_err();
    has(&e, &["rig.toml:2:", "time (column `t`)", "`mm`", "s, ms"]);
    // Wrong shape of a channel.
    let e = parse_channel_map(
        &map_text("error").replace("{ column = \"cmd\", unit = \"-\" }", "\"cmd\""),
        "rig.toml",
    )
    .unwrap_err();
    has(&e, &["rig.toml:5:", "column", "unit"]);
    // Missing unit.
    let e = parse_channel_map(
        &map_text("error").replace("column = \"cmd\", unit = \"-\"", "column = \"cmd\""),
        "rig.toml",
    )
    .unwrap_err();
    has(&e, &["rig.toml:5:", "unit"]);
    // TOML syntax.
    let e = parse_channel_map("[inputs\n", "rig.toml").unwrap_err();
    one_line(&e);
    has(&e, &["rig.toml:1:"]);
    // No [inputs] or [outputs] table: filled in from the columns later.
    let m = parse_channel_map("[outputs]\nx = { column = \"x\", unit = \"m\" }\n", "rig.toml").unwrap();
    assert!(m.inputs.is_empty() && m.outputs.len() == 1);
    // Negative min_duration.
    let e = parse_channel_map(&map_text("error").replace("2.0", "-1.0"), "rig.toml").unwrap_err();
    has(&e, &["rig.toml:12:", "options.min_duration", ">= 0"]);
}

#[test]
fn measured_default_map_from_column_names() {
    let cols: Vec<String> = ["t", "experiment", "u_ref", "x", "p2", "p3", "temperature"]
        .iter()
        .map(|s| s.to_string())
        .collect();
    let m = default_channel_map(&cols, &model()).unwrap();
    assert_eq!(m.time.column, "t");
    assert_eq!(m.time.unit, "s");
    assert_eq!(m.experiment.as_deref(), Some("experiment"));
    assert_eq!(
        m.inputs,
        vec![ChannelSpec {
            name: "u_ref".into(),
            column: "u_ref".into(),
            unit: "-".into()
        }]
    );
    let outs: Vec<(&str, &str)> = m
        .outputs
        .iter()
        .map(|s| (s.name.as_str(), s.unit.as_str()))
        .collect();
    assert_eq!(outs, [("x", "m"), ("p2", "Pa"), ("p3", "Pa")]);
    assert_eq!(m.gaps, GapPolicy::Error);
    // Without an experiment column: one experiment.
    let m = default_channel_map(
        &cols[..1].iter().chain(&cols[2..4]).cloned().collect::<Vec<_>>(),
        &model(),
    )
    .unwrap();
    assert_eq!(m.experiment, None);
    // No time column.
    let e = default_channel_map(&["time".into(), "u_ref".into(), "x".into()], &model()).unwrap_err();
    has(
        &e,
        &["no time column `t`", "(is `time` the time?)", "channel map"],
    );
    // No output column.
    let e = default_channel_map(&["t".into(), "u_ref".into(), "stroke".into()], &model()).unwrap_err();
    has(&e, &["model output", "x [m]", "p2 [Pa]", "`stroke`", "[outputs]"]);
    let e = default_channel_map(&["t".into(), "x".into()], &model()).unwrap_err();
    has(&e, &["model input", "u_ref [-]"]);
}

/// Issue 11 item 3: a map may omit any section. A map of only
/// [settings] reads the inputs, outputs and the experiment column from
/// the columns named like the model's, as without a map; a map with an
/// [outputs] table but no input named like the model's says which.
#[test]
fn measured_partial_map_takes_the_rest_from_the_columns() {
    let cols: Vec<String> = ["t", "experiment", "load", "u_ref", "x", "p2"]
        .iter()
        .map(|s| s.to_string())
        .collect();
    let m = parse_channel_map(
        "[settings.\"geometry.mass\"]\ncolumn = \"load\"\nunit = \"kg\"\n",
        "rig.toml",
    )
    .unwrap();
    let full = complete_from_columns(&m, &cols, &model()).unwrap();
    assert_eq!(full.experiment.as_deref(), Some("experiment"));
    assert_eq!(full.inputs, default_channel_map(&cols, &model()).unwrap().inputs);
    let outs: Vec<&str> = full.outputs.iter().map(|s| s.name.as_str()).collect();
    assert_eq!(outs, ["x", "p2"]);
    assert_eq!(full.settings, m.settings);
    let m = parse_channel_map(
        "[outputs]\nx = { column = \"stroke\", unit = \"mm\" }\n",
        "rig.toml",
    )
    .unwrap();
    let e = complete_from_columns(&m, &["t".into(), "cmd".into(), "stroke".into()], &model()).unwrap_err();
    has(
        &e,
        &[
            "model input",
            "u_ref [-]",
            "`cmd`",
            "[inputs]",
            "no such table in the channel map",
        ],
    );
}

// ---------------------------------------------------------------- load errors

#[test]
fn measured_error_file_missing_and_format() {
    let p = tmp("does_not_exist.csv");
    let e = load_measured(&p, None, &model()).unwrap_err();
    has(&e, &["does_not_exist.csv", "not found"]);
    let p = write("data.xlsx", "x");
    let e = load_measured(&p, None, &model()).unwrap_err();
    has(
        &e,
        &[
            "data.xlsx",
            "unknown measured data format `.xlsx`",
            ".parquet",
            ".csv",
        ],
    );
    let p = write("noext", "x");
    let e = load_measured(&p, None, &model()).unwrap_err();
    has(&e, &["noext", "(no extension)"]);
    let p = write("broken.parquet", "this is not parquet");
    let e = load_measured(&p, None, &model()).unwrap_err();
    has(&e, &["broken.parquet", "not a readable Parquet file"]);
    let e = read_channel_map(&tmp("nomap.toml")).unwrap_err();
    has(&e, &["channel map", "nomap.toml", "not found"]);
}

#[test]
fn measured_error_missing_column() {
    let mut r = rows(&[("a", 300)]);
    let mut s = csv(&r).replacen("p_piston", "p_pistn", 1);
    let p = write("missing_col.csv", &s);
    let e = load_measured(&p, Some(&map("error")), &model()).unwrap_err();
    has(
        &e,
        &[
            "missing_col.csv",
            "column `p_piston` (output p2) not found",
            "did you mean `p_pistn`",
            "available columns",
            "`stroke_mm`",
            "`p_rod`",
        ],
    );
    s = csv(&r).replacen("exp,", "run,", 1);
    let p = write("missing_exp.csv", &s);
    let e = load_measured(&p, Some(&map("error")), &model()).unwrap_err();
    has(&e, &["column `exp` (experiment) not found", "`run`"]);
    r.truncate(0);
    let e = err_csv("no_rows.csv", &r, "error");
    has(&e, &["no data rows"]);
}

#[test]
fn measured_error_unknown_channel_and_unit_mismatch() {
    let r = rows(&[("a", 300)]);
    let p = write("chan.csv", &csv(&r));
    let m = parse_channel_map(&map_text("error").replace("p2 =", "p_2 ="), "m").unwrap();
    let e = load_measured(&p, Some(&m), &model()).unwrap_err();
    has(
        &e,
        &[
            "chan.csv",
            "[outputs]",
            "`p_2` (column `p_piston`) is not a model output",
            "did you mean `p2`",
            "x [m], p1 [Pa], p2 [Pa], p3 [Pa]",
        ],
    );
    let m = parse_channel_map(&map_text("error").replace("u_ref =", "uref ="), "m").unwrap();
    let e = load_measured(&p, Some(&m), &model()).unwrap_err();
    has(
        &e,
        &[
            "[inputs]",
            "`uref`",
            "not a model input",
            "did you mean `u_ref`",
            "u_ref [-]",
        ],
    );
    // An output listed under inputs (p3 left out: one column, one channel).
    let m = parse_channel_map(
        &map_text("error")
            .replace("p3 = { column = \"p_rod\", unit = \"bar\" }\n", "")
            .replace(
                "[outputs]\n",
                "x_dummy = { column = \"p_rod\", unit = \"-\" }\n[outputs]\n",
            )
            .replace("x_dummy", "p1"),
        "m",
    )
    .unwrap();
    let e = load_measured(&p, Some(&m), &model()).unwrap_err();
    has(&e, &["`p1`", "not a model input", "move it to [outputs]"]);
    // bar given for x (m).
    let m = parse_channel_map(&map_text("error").replace("unit = \"mm\"", "unit = \"bar\""), "m").unwrap();
    let e = load_measured(&p, Some(&m), &model()).unwrap_err();
    has(
        &e,
        &[
            "chan.csv",
            "output `x`",
            "column `stroke_mm`",
            "unit mismatch",
            "`bar` is a pressure unit",
            "m, mm, cm",
            "the channel is in `m` (length)",
        ],
    );
}

#[test]
fn measured_error_time_not_increasing() {
    let mut r = rows(&[("a", 300), ("b", 300)]);
    r[300 + 41][1] = r[300 + 40][1].clone();
    let e = err_csv("dup_time.csv", &r, "error");
    has(
        &e,
        &[
            "experiment b",
            "column `t`",
            "duplicate time at row 342 (line 343)",
            "t = 0.4 s",
            "row 341 (line 342)",
            "increase strictly",
        ],
    );
    let mut r = rows(&[("a", 300)]);
    r[100][1] = "0.5".into();
    let e = err_csv("back_time.csv", &r, "error");
    has(
        &e,
        &[
            "experiment a",
            "time goes backwards at row 101 (line 102)",
            "t = 0.5 s after t = 0.99 s at row 100",
        ],
    );
    // Several experiments stacked without an experiment column.
    let r = rows(&[("a", 300), ("a2", 300)]);
    let p = write("stacked.csv", &csv(&r));
    let m = parse_channel_map(&map_text("error").replace("experiment = \"exp\"\n", ""), "m").unwrap();
    let e = load_measured(&p, Some(&m), &model()).unwrap_err();
    has(
        &e,
        &[
            "experiment cranesim_measured",
            "time goes backwards at row 301",
            "name the experiment column",
        ],
    );
    let mut r = rows(&[("a", 300)]);
    r[7][1] = "".into();
    let e = err_csv("nan_time.csv", &r, "interpolate");
    has(
        &e,
        &[
            "time column `t` is empty or not a number at row 8 (line 9)",
            "1 such row in this experiment",
        ],
    );
}

#[test]
fn measured_error_too_short() {
    let r = rows(&[("long", 300), ("short", 150)]);
    let e = err_csv("short.csv", &r, "error");
    has(
        &e,
        &[
            "experiment short",
            "lasts only 1.49 s",
            "min_duration is 2 s",
            "150 samples",
            "row 301 (line 302)",
            "options.min_duration",
        ],
    );
    let mut r = rows(&[("few", 19)]);
    for (i, row) in r.iter_mut().enumerate() {
        row[1] = format!("{}", i as f64 * 0.5);
    }
    let e = err_csv("few.csv", &r, "error");
    has(
        &e,
        &[
            "experiment few",
            "only 19 samples",
            "at least 20",
            "row 1 (line 2)",
            "row 19 (line 20)",
        ],
    );
}

#[test]
fn measured_error_nan_and_gap_with_error_policy() {
    let mut r = rows(&[("a", 300), ("2", 300)]);
    for i in [310, 311, 312] {
        r[i][4] = if i == 311 { "NaN".into() } else { "".into() };
    }
    let e = err_csv("nan.csv", &r, "error");
    has(
        &e,
        &[
            "experiment 2",
            "output p2 (column `p_piston`)",
            "3 missing (NaN/empty) samples",
            "first at row 311 (line 312)",
            "t = 0.1 s",
            "options.gaps = \"interpolate\" or \"mask\"",
        ],
    );
    let mut r = rows(&[("a", 300)]);
    r.drain(100..150);
    let e = err_csv("gap.csv", &r, "error");
    has(
        &e,
        &[
            "experiment a",
            "time gap in column `t` at row 101 (line 102)",
            "from 0.99 s at row 100 (line 101) to 1.5 s",
            "to 1.5 s",
            "step of 0.51 s",
            "median step 0.01 s",
            "1 gap in this experiment",
            "options.gaps",
        ],
    );
}

#[test]
fn measured_error_no_usable_output_and_input() {
    let mut r = rows(&[("a", 300), ("b", 300)]);
    for row in r.iter_mut().skip(300) {
        row[3] = "".into();
        row[4] = "".into();
        row[5] = "nan".into();
    }
    let e = err_csv("no_output.csv", &r, "interpolate");
    has(
        &e,
        &[
            "experiment b",
            "no usable output channel",
            "x (column `stroke_mm`): 300 of 300 samples missing",
            "p2 (column `p_piston`)",
            "p3 (column `p_rod`)",
        ],
    );
    // Only one output empty: left out with a warning.
    let mut r = rows(&[("a", 300), ("b", 300)]);
    for row in r.iter_mut().skip(300) {
        row[5] = "".into();
    }
    let set = load_csv("one_output_empty.csv", &r, "error").unwrap();
    assert_eq!(set.experiments[1].outputs.len(), 2);
    assert!(set.experiments[1].output("p3").is_none());
    assert_eq!(set.experiments[0].outputs.len(), 3);
    has(
        &set.warnings[0],
        &[
            "experiment b",
            "output p3 (column `p_rod`)",
            "300 of 300 samples missing",
            "left out",
        ],
    );
    // An input without data.
    let mut r = rows(&[("a", 300)]);
    for row in r.iter_mut() {
        row[2] = "".into();
    }
    let e = err_csv("no_input.csv", &r, "mask");
    has(
        &e,
        &[
            "experiment a",
            "input u_ref (column `cmd`)",
            "300 of 300 samples missing",
            "cannot be simulated",
        ],
    );
}

#[test]
fn measured_error_experiment_column() {
    let mut r = rows(&[("a", 300), ("b", 300), ("a", 300)]);
    let e = err_csv("noncontig.csv", &r, "error");
    has(
        &e,
        &[
            "experiment a (column `exp`) appears again at row 601 (line 602)",
            "rows 1–300",
            "contiguous",
        ],
    );
    r.truncate(600);
    r[5][0] = "".into();
    let e = err_csv("empty_exp.csv", &r, "error");
    has(&e, &["experiment column `exp` is empty at row 6 (line 7)"]);
}

#[test]
fn measured_error_csv_cells() {
    let mut r = rows(&[("a", 300)]);
    r[9][3] = "12.5mm".into();
    let e = err_csv("text_cell.csv", &r, "error");
    has(
        &e,
        &[
            "column `stroke_mm` (output x)",
            "row 10 (line 11)",
            "`12.5mm`",
            "numbers",
        ],
    );
    let mut s = csv(&rows(&[("a", 300)]));
    s = s.replacen("0.5,", "0.5,,", 5);
    let p = write("ragged.csv", &s);
    let e = load_measured(&p, Some(&map("error")), &model()).unwrap_err();
    has(
        &e,
        &["ragged.csv", "line 2: 7 fields", "header (line 1) has 6 columns"],
    );
    let p = write("dup_header.csv", "t,x,x\n0,1,2\n");
    let e = load_measured(&p, None, &model()).unwrap_err();
    has(&e, &["dup_header.csv", "column `x` appears twice"]);
    let p = write("only_comments.csv", "# nothing\n\n");
    let e = load_measured(&p, None, &model()).unwrap_err();
    has(&e, &["only_comments.csv", "no header row"]);
}

// ---------------------------------------------------------------- repair

#[test]
fn measured_interpolate_nan_run() {
    let mut r = rows(&[("1", 300), ("2", 300)]);
    for i in [310, 311, 312] {
        r[i][4] = "".into();
    }
    let set = load_csv("interp_nan.csv", &r, "interpolate").unwrap();
    assert_eq!(set.warnings.len(), 1, "{:?}", set.warnings);
    has(
        &set.warnings[0],
        &[
            "experiment 2: 3 NaN samples in p2 interpolated",
            "row 311 (line 312)",
            "t = 0.1 s",
        ],
    );
    let p2 = set.experiments[1].output("p2").unwrap();
    for (i, v) in p2.iter().enumerate().take(13).skip(10) {
        assert!(close(*v, (50.0 + 0.1 * i as f64) * 1e5), "{i}: {v}");
    }
    assert!(set.experiments[1].mask.iter().all(|&m| m));
    // A run at the start is held at the first value.
    let mut r = rows(&[("1", 300)]);
    r[0][3] = "".into();
    r[1][3] = "".into();
    let set = load_csv("interp_edge.csv", &r, "interpolate").unwrap();
    let x = set.experiments[0].output("x").unwrap();
    assert!(close(x[0], 0.102) && close(x[1], 0.102));
}

#[test]
fn measured_interpolate_time_gap() {
    let mut r = rows(&[("1", 300)]);
    r.drain(100..110); // t = 1.00 .. 1.09 missing: step 0.99 -> 1.10
    let set = load_csv("interp_gap.csv", &r, "interpolate").unwrap();
    let e = &set.experiments[0];
    assert_eq!(e.time.len(), 300, "resampled onto the 0.01 s grid");
    assert!(close(e.dt(), 0.01));
    assert!(close(e.time[105], 1.05));
    // The channels are linear in i, so interpolation across the gap is exact.
    assert!(close(e.output("x").unwrap()[105], 0.205));
    assert!(close(e.output("p2").unwrap()[104], (50.0 + 10.4) * 1e5));
    assert!(e.mask.iter().all(|&m| m));
    assert_eq!(set.warnings.len(), 1);
    has(
        &set.warnings[0],
        &[
            "experiment 1: 1 time gap, the largest 0.11 s after t = 0.99 s at row 100 (line 101) bridged",
            "bridged by linear interpolation",
            "median step 0.01 s",
            "290 → 300 samples",
        ],
    );
}

#[test]
fn measured_mask_nan_and_gap() {
    let mut r = rows(&[("1", 300)]);
    r[50][5] = "".into();
    r[51][5] = "".into();
    r.drain(200..210);
    let set = load_csv("mask.csv", &r, "mask").unwrap();
    let e = &set.experiments[0];
    assert_eq!(e.time.len(), 300);
    assert_eq!(e.mask.len(), 300);
    assert!(!e.mask[50] && !e.mask[51], "NaN samples masked");
    assert!(e.mask[49] && e.mask[52]);
    assert!(e.mask[199] && e.mask[210], "gap ends are measured samples");
    assert!((200..210).all(|i| !e.mask[i]), "samples inside the gap masked");
    assert_eq!(e.mask.iter().filter(|m| !**m).count(), 12);
    assert!(
        e.output("p3").unwrap().iter().all(|v| v.is_finite()),
        "masked values stay finite"
    );
    assert_eq!(set.warnings.len(), 2, "{:?}", set.warnings);
    has(
        &set.warnings[0],
        &[
            "experiment 1: 2 NaN samples in p3 masked (excluded from residuals)",
            "row 51 (line 52)",
        ],
    );
    has(
        &set.warnings[1],
        &[
            "experiment 1: 1 time gap, the largest 0.11 s after t = 1.99 s at row 200 (line 201) masked",
            "masked (10 samples excluded from residuals)",
            "290 → 300",
        ],
    );
    // An input NaN under mask: interpolated and masked.
    let mut r = rows(&[("1", 300)]);
    r[20][2] = "".into();
    let set = load_csv("mask_input.csv", &r, "mask").unwrap();
    assert!(!set.experiments[0].mask[20]);
    assert!(close(set.experiments[0].input("u_ref").unwrap()[20], 0.5));
    has(
        &set.warnings[0],
        &["experiment 1: 1 NaN sample in input u_ref interpolated and masked"],
    );
}

#[test]
fn measured_jitter_resampled() {
    // 301 rows: 150 steps of 10.5 ms and 150 of 9.5 ms, median 10 ms.
    let mut r = rows(&[("1", 301)]);
    for (i, row) in r.iter_mut().enumerate() {
        let jitter = if i % 2 == 1 { 0.0005 } else { 0.0 };
        row[1] = format!("{}", i as f64 * 0.01 + jitter);
    }
    let set = load_csv("jitter.csv", &r, "error").unwrap();
    let e = &set.experiments[0];
    assert!(close(e.dt(), 0.01));
    for w in e.time.windows(2) {
        assert!(close(w[1] - w[0], 0.01));
    }
    // x is linear in the row index: at t = 0.01 k the interpolated x lies between rows.
    let x = e.output("x").unwrap();
    assert!(x[2] > 0.1015 && x[2] < 0.1021, "{}", x[2]);
    assert_eq!(set.warnings.len(), 1);
    has(
        &set.warnings[0],
        &[
            "experiment 1: non-uniform sampling",
            "5.0 % > 1 %",
            "resampled onto the median step 0.01 s",
            "by linear interpolation",
        ],
    );
    // Jitter below 1 % is left alone.
    let mut r = rows(&[("1", 300)]);
    for (i, row) in r.iter_mut().enumerate() {
        row[1] = format!("{}", i as f64 * 0.01 + if i % 2 == 1 { 0.00004 } else { 0.0 });
    }
    let set = load_csv("small_jitter.csv", &r, "error").unwrap();
    assert!(set.warnings.is_empty());
    assert!(close(set.experiments[0].time[1], 0.01004));
}

#[test]
fn measured_edit_distance() {
    assert_eq!(edit_distance("p2", "p2"), 0);
    assert_eq!(edit_distance("uref", "u_ref"), 1);
    assert_eq!(edit_distance("kitten", "sitting"), 3);
    assert_eq!(nearest("P_2", ["x", "p2", "p3"]), Some("p2"));
    assert_eq!(nearest("temperature", ["x", "p2"]), None);
}

#[test]
fn measured_parquet_dictionary_nulls_float32() {
    use arrow_array::types::Int32Type;
    use arrow_array::{DictionaryArray, Float32Array};
    let n = 300;
    let exp: DictionaryArray<Int32Type> = (0..2 * n).map(|i| if i < n { "a" } else { "b" }).collect();
    let t: Vec<f64> = (0..2 * n).map(|i| (i % n) as f64 * 0.01).collect();
    let cmd: Vec<f32> = vec![50.0; 2 * n];
    let x: Vec<f64> = (0..2 * n).map(|i| (i % n) as f64).collect();
    let p2: Vec<Option<f64>> = (0..2 * n)
        .map(|i| if i == n + 5 { None } else { Some(100.0) })
        .collect();
    let cols: Vec<(&str, ArrayRef)> = vec![
        ("exp", Arc::new(exp)),
        ("t", Arc::new(Float64Array::from(t))),
        ("cmd", Arc::new(Float32Array::from(cmd))),
        ("stroke_mm", Arc::new(Float64Array::from(x))),
        ("p_piston", Arc::new(Float64Array::from(p2))),
        ("p_rod", Arc::new(Float64Array::from(vec![1.0; 2 * n]))),
    ];
    let batch = RecordBatch::try_from_iter(cols).unwrap();
    let p = tmp("dict.parquet");
    let mut w = ArrowWriter::try_new(std::fs::File::create(&p).unwrap(), batch.schema(), None).unwrap();
    w.write(&batch).unwrap();
    w.close().unwrap();
    let m = parse_channel_map(
        &map_text("interpolate").replace(r#"unit = "-""#, r#"unit = "%""#),
        "m",
    )
    .unwrap();
    let set = load_measured(&p, Some(&m), &model()).unwrap();
    assert_eq!(set.experiments.len(), 2);
    assert_eq!(set.experiments[1].name, "b");
    assert!(close(set.experiments[1].output("p2").unwrap()[5], 100.0e5));
    assert!(close(set.experiments[0].input("u_ref").unwrap()[0], 0.5));
    assert_eq!(set.warnings.len(), 1);
    has(
        &set.warnings[0],
        &[
            "experiment b: 1 NaN sample in p2 interpolated",
            "row 306",
            "t = 0.05 s",
        ],
    );
    // The same null under the default policy is an error naming the Parquet row.
    let set = load_measured(&p, Some(&map("error")), &model());
    let e = set.unwrap_err();
    has(
        &e,
        &[
            "dict.parquet",
            "experiment b",
            "output p2 (column `p_piston`)",
            "1 missing",
            "first at row 306,",
        ],
    );
}

// ------------------------------------------- issue 7: plausibility, outliers, gaps

/// The boom's channels with their plausible ranges and sample-step limit.
fn boom() -> ModelChannels {
    ModelChannels::of_model(crate::models::find("boom").unwrap(), &[])
}

/// `rows` loaded through the map of the brief with `options.gaps = gaps`,
/// `options.outliers = outliers` and column `col` of the rows changed by
/// `edit(row, value) -> value`, against the boom.
fn load_edited(
    name: &str,
    rows: &[Vec<String>],
    (gaps, outliers): (&str, &str),
    col: usize,
    edit: impl Fn(usize, f64) -> f64,
) -> Result<MeasuredSet, String> {
    let mut r = rows.to_vec();
    for (i, row) in r.iter_mut().enumerate() {
        row[col] = format!("{:e}", edit(i, row[col].parse::<f64>().unwrap()));
    }
    let p = write(name, &csv(&r));
    let text = map_text(gaps).replace("[options]", &format!("[options]\noutliers = \"{outliers}\""));
    load_measured(&p, Some(&parse_channel_map(&text, "test.toml").unwrap()), &boom())
}

/// Default policies: refuse gaps and outliers.
const STRICT: (&str, &str) = ("error", "error");
/// Outliers masked.
const MASK_OUTLIERS: (&str, &str) = ("error", "mask");
/// Gaps interpolated.
const INTERPOLATE: (&str, &str) = ("interpolate", "error");

/// Column indices of `rows`: exp, t, cmd, stroke_mm, p_piston, p_rod.
const T: usize = 1;
const CMD: usize = 2;
const STROKE: usize = 3;
const P_PISTON: usize = 4;

/// The refusal of `result`: one line, naming the file.
fn refusal(name: &str, result: Result<MeasuredSet, String>) -> String {
    let e = result.unwrap_err();
    assert!(!e.contains('\n'), "one line: {e}");
    assert!(e.contains(name), "names the file: {e}");
    e
}

#[test]
fn measured_pa_declared_as_bar_is_refused_naming_the_unit() {
    // p_piston holds Pa (50e5..) but the map says bar: 5e6 bar = 5e11 Pa.
    let r = rows(&[("1", 300)]);
    let e = refusal(
        "pa_as_bar.csv",
        load_edited("pa_as_bar.csv", &r, STRICT, P_PISTON, |_, v| v * 1e5),
    );
    has(
        &e,
        &[
            "experiment 1",
            "output p2 (column `p_piston`, unit `bar`)",
            "300 of 300 values implausible",
            "row 1 (line 2), t = 0 s: 5000000 bar = 5e11 Pa",
            "plausible: [-51, 990] bar = [-5100000, 99000000] Pa",
            "the values look like Pa, not bar",
        ],
    );
    // 1e9 bar everywhere: implausible, and no unit makes it plausible.
    let e = refusal(
        "gbar.csv",
        load_edited("gbar.csv", &r, STRICT, P_PISTON, |_, _| 1e9),
    );
    has(
        &e,
        &["1e9 bar = 1e14 Pa", "check that the column holds this channel"],
    );
    assert!(!e.contains("look like"), "{e}");
}

#[test]
fn measured_stroke_beyond_the_cylinder_is_refused() {
    // stroke_mm holds mm, the map says m: 600..899 m, beyond the 1 m stroke.
    let r = rows(&[("1", 300)]);
    let mut r2 = r.clone();
    for row in r2.iter_mut() {
        row[STROKE] = format!("{}", row[STROKE].parse::<f64>().unwrap() + 500.0);
    }
    let p = write("stroke_m.csv", &csv(&r2));
    let text = map_text("error").replace(r#"unit = "mm""#, r#"unit = "m""#);
    let e = refusal(
        "stroke_m.csv",
        load_measured(&p, Some(&parse_channel_map(&text, "t.toml").unwrap()), &boom()),
    );
    has(
        &e,
        &[
            "output x (column `stroke_mm`, unit `m`)",
            "row 1 (line 2), t = 0 s: 600 m",
            "plausible: [-0.1, 1.1] m",
            "cylinder.stroke = 1 m",
            "the values look like mm, not m",
        ],
    );
    // A command in percent declared as `-`.
    let e = refusal(
        "cmd_percent.csv",
        load_edited("cmd_percent.csv", &r, STRICT, CMD, |_, v| 100.0 * v),
    );
    has(
        &e,
        &[
            "input u_ref (column `cmd`, unit `-`)",
            "50 -",
            "the values look like %, not -",
        ],
    );
}

#[test]
fn measured_single_implausible_sample_refused_or_masked() {
    let r = rows(&[("1", 300)]);
    let spike = |i: usize, v: f64| if i == 150 { 1e200 } else { v };
    let e = refusal(
        "spike200.csv",
        load_edited("spike200.csv", &r, STRICT, P_PISTON, spike),
    );
    has(
        &e,
        &[
            "output p2 (column `p_piston`, unit `bar`)",
            "1 of 300 values implausible",
            "row 151 (line 152), t = 1.5 s: 1e200 bar = 1e205 Pa",
            "options.outliers = \"mask\"",
        ],
    );
    let set = load_edited("spike200m.csv", &r, MASK_OUTLIERS, P_PISTON, spike).unwrap();
    let e = &set.experiments[0];
    assert!(!e.mask[150] && e.mask.iter().filter(|m| !**m).count() == 1);
    // Interpolated from its neighbours (the column is linear).
    assert!(close(e.output("p2").unwrap()[150], 65.0e5));
    assert_eq!(set.warnings.len(), 1, "{:?}", set.warnings);
    has(
        &set.warnings[0],
        &[
            "outliers masked",
            "1 value implausible: row 151 (line 152), t = 1.5 s: 1e200 bar",
        ],
    );
}

#[test]
fn measured_spike_refused_or_masked() {
    let r = rows(&[("1", 300)]);
    // +100 bar at one sample of a pressure ramp 50..80 bar, and a 2-sample glitch.
    let spike = |i: usize, v: f64| {
        if i == 120 || i == 200 || i == 201 {
            v + 100.0
        } else {
            v
        }
    };
    let e = refusal("spike.csv", load_edited("spike.csv", &r, STRICT, P_PISTON, spike));
    has(
        &e,
        &[
            "output p2 (column `p_piston`, unit `bar`): 3 spikes",
            "row 121 (line 122), t = 1.2 s: 162 bar = 16200000 Pa (about 62.4 bar",
            "row 201 (line 202)",
            "row 202 (line 203)",
            "options.outliers = \"mask\"",
        ],
    );
    let set = load_edited("spikem.csv", &r, MASK_OUTLIERS, P_PISTON, spike).unwrap();
    let e = &set.experiments[0];
    let masked: Vec<usize> = (0..e.mask.len()).filter(|&i| !e.mask[i]).collect();
    assert_eq!(masked, [120, 200, 201]);
    assert!(close(e.output("p2").unwrap()[120], 62.0e5));
    has(&set.warnings[0], &["3 spikes", "row 121 (line 122)"]);
    // The clean ramp itself raises nothing.
    assert!(load_edited("ramp.csv", &r, STRICT, P_PISTON, |_, v| v)
        .unwrap()
        .warnings
        .is_empty());
}

#[test]
fn measured_outlier_option_parsed_and_checked() {
    let text = map_text("error").replace("[options]", "[options]\noutliers = \"drop\"");
    let e = parse_channel_map(&text, "o.toml").unwrap_err();
    has(
        &e,
        &[
            "channel map o.toml:11:",
            "options.outliers = \"drop\"",
            "\"error\"",
            "\"mask\"",
        ],
    );
    let text = map_text("error").replace("[options]", "[options]\noutliers = \"mask\"");
    assert_eq!(
        parse_channel_map(&text, "o.toml").unwrap().outliers,
        OutlierPolicy::Mask
    );
    assert_eq!(map("error").outliers, OutlierPolicy::Error);
}

#[test]
fn measured_gap_longer_than_the_limit_is_refused_naming_the_rows() {
    let r = rows(&[("1", 300)]);
    // The last timestamp at 1e5 s (or 1e6 s): resampling would ask for 1e7 samples.
    for (name, t_last) in [("t1e5.csv", 1e5), ("t1e6.csv", 1e6)] {
        for gaps in ["interpolate", "mask"] {
            let e = refusal(
                name,
                load_edited(
                    name,
                    &r,
                    (gaps, "error"),
                    T,
                    |i, v| {
                        if i == 299 {
                            t_last
                        } else {
                            v
                        }
                    },
                ),
            );
            has(
                &e,
                &[
                    "experiment 1: time gap in column `t`",
                    "from t = 2.98 s at row 299 (line 300)",
                    "at row 300 (line 301)",
                    "too long to bridge",
                    "at most 100 median steps of 0.01 s and at most 1 s",
                    "split the experiment",
                ],
            );
        }
    }
    // 0.9 s is bridged (under both limits); 1.1 s is not.
    let gap = |g: f64| move |i: usize, v: f64| if i >= 150 { v + g } else { v };
    assert!(load_edited("g09.csv", &r, INTERPOLATE, T, gap(0.9)).is_ok());
    refusal("g11.csv", load_edited("g11.csv", &r, INTERPOLATE, T, gap(1.1)));
}

#[test]
fn measured_resampling_growth_is_bounded() {
    // 160 samples at 0.01 s, then 140 at 0.5 s: each step is a gap under
    // the bridging limits, but the grid would grow 300 -> 7000 samples.
    let r = rows(&[("1", 300)]);
    let t = |i: usize, _: f64| {
        if i < 160 {
            i as f64 * 0.01
        } else {
            1.59 + (i - 159) as f64 * 0.5
        }
    };
    let e = refusal("grow.csv", load_edited("grow.csv", &r, INTERPOLATE, T, t));
    has(
        &e,
        &[
            "would grow the experiment from 300 to",
            "more than 4 ×",
            "row 1 (line 2)",
            "row 300 (line 301)",
        ],
    );
}

#[test]
fn measured_sample_step_beyond_the_model_is_refused() {
    // Time in ms declared as s: steps of 10 s.
    let r = rows(&[("1", 300)]);
    let e = refusal(
        "ms_as_s.csv",
        load_edited("ms_as_s.csv", &r, STRICT, T, |_, v| v * 1e3),
    );
    has(
        &e,
        &[
            "experiment 1: median sample step 10 s is longer than the 0.1 s model `boom` can be compared at",
            "declare unit = \"ms\"",
        ],
    );
}

#[test]
fn measured_overflow_in_si_is_refused() {
    // Without plausible ranges, 1e308 bar still overflows f64 in Pa.
    let mut r = rows(&[("1", 300)]);
    r[7][P_PISTON] = "1e308".into();
    let e = err_csv("overflow.csv", &r, "error");
    has(
        &e,
        &[
            "output p2 (column `p_piston`, unit `bar`)",
            "row 8 (line 9)",
            "not a finite number in Pa",
        ],
    );
}

#[test]
fn measured_messages_are_one_line_for_names_with_line_breaks() {
    // A Parquet column and an experiment named with a line break.
    let n = 300;
    let cols: Vec<(&str, ArrayRef)> = vec![
        (
            "t",
            Arc::new(Float64Array::from(
                (0..n).map(|i| i as f64 * 0.01).collect::<Vec<_>>(),
            )),
        ),
        ("experiment", Arc::new(StringArray::from(vec!["a\nb"; n]))),
        ("u_ref", Arc::new(Float64Array::from(vec![0.0; n]))),
        ("x", Arc::new(Float64Array::from(vec![900.0; n]))),
        ("bad\nname", Arc::new(Float64Array::from(vec![0.0; n]))),
    ];
    let batch = RecordBatch::try_from_iter(cols).unwrap();
    let p = tmp("newline.parquet");
    let mut w = ArrowWriter::try_new(std::fs::File::create(&p).unwrap(), batch.schema(), None).unwrap();
    w.write(&batch).unwrap();
    w.close().unwrap();
    let e = load_measured(&p, None, &boom()).unwrap_err();
    assert!(!e.contains('\n'), "{e}");
    has(
        &e,
        &[
            "experiment a\\nb",
            "output x (column `x`, unit `m`)",
            "look like mm",
        ],
    );
}

// ------------------------------------------------- known settings (issue 11)

/// The map of the brief with a `load` column as the known payload mass and
/// `extra` appended (an `[experiments]` table, say).
fn settings_map(unit: &str, extra: &str) -> ChannelMap {
    let text = format!(
        "{}\n[settings.\"geometry.mass\"]\ncolumn = \"load\"\nunit = \"{unit}\"\n{extra}",
        map_text("error")
    );
    parse_channel_map(&text, "test.toml").unwrap()
}

/// A model that knows `geometry.mass` [kg] in [0, 1e5] and `supply.pressure` [Pa].
fn model_with_params() -> ModelChannels {
    let mut m = model();
    m.model = "boom".into();
    m.parameters = vec![
        ParamInfo {
            path: "geometry.mass".into(),
            unit: "kg".into(),
            min: 0.0,
            max: 1e5,
        },
        ParamInfo {
            path: "supply.pressure".into(),
            unit: "Pa".into(),
            min: 0.0,
            max: 1e8,
        },
    ];
    m
}

/// `rows` with a `load` column: `load(experiment, row)`.
fn csv_with_load(rows: &[Vec<String>], load: impl Fn(&str, usize) -> String) -> String {
    let mut s = String::from("exp,t,cmd,stroke_mm,p_piston,p_rod,load\n");
    let mut k = 0;
    let mut last = String::new();
    for r in rows {
        if r[0] != last {
            k = 0;
            last = r[0].clone();
        }
        s.push_str(&r.join(","));
        s.push(',');
        s.push_str(&load(&r[0], k));
        s.push('\n');
        k += 1;
    }
    s
}

#[test]
fn known_settings_per_experiment_from_a_column_and_a_table() {
    let r = rows(&[("a", 300), ("b", 300)]);
    let p = write(
        "settings_ok.csv",
        &csv_with_load(&r, |e, _| if e == "a" { "3.0".into() } else { "5.0".into() }),
    );
    let map = settings_map("t", "[experiments.\"b\"]\n\"supply.pressure\" = 2.1e7\n");
    let set = load_measured(&p, Some(&map), &model_with_params()).unwrap();
    assert_eq!(
        set.experiments[0].settings,
        vec![("geometry.mass".to_string(), 3000.0)]
    );
    assert_eq!(
        set.experiments[1].settings,
        vec![
            ("geometry.mass".to_string(), 5000.0),
            ("supply.pressure".to_string(), 2.1e7)
        ]
    );
}

#[test]
fn known_settings_refused_with_a_clear_message() {
    let r = rows(&[("a", 300), ("b", 300)]);
    let varies = write(
        "settings_varies.csv",
        &csv_with_load(&r, |_, k| if k < 100 { "3000".into() } else { "3100".into() }),
    );
    let e = load_measured(&varies, Some(&settings_map("kg", "")), &model_with_params()).unwrap_err();
    has(
        &e,
        &[
            "experiment a",
            "geometry.mass",
            "column `load`",
            "varies within the experiment",
            "3000",
            "3100",
        ],
    );

    let ok = csv_with_load(&r, |_, _| "3000".into());
    let p = write("settings_bad.csv", &ok);
    for (map, parts) in [
        (settings_map("bar", ""), vec!["geometry.mass", "bar"]),
        (
            settings_map("kg", "[experiments.\"c\"]\n\"geometry.mass\" = 1.0\n"),
            vec!["[experiments.\"c\"]", "no such experiment", "a, b"],
        ),
        (
            settings_map("kg", "[experiments.\"a\"]\n\"geometry.mass\" = 1.0\n"),
            vec!["given both", "geometry.mass"],
        ),
        (
            settings_map("kg", "[experiments.\"a\"]\n\"geometry.mas\" = 1.0\n"),
            vec!["geometry.mas", "not a parameter", "did you mean `geometry.mass`"],
        ),
        (
            settings_map("kg", "[experiments.\"a\"]\n\"supply.pressure\" = -5.0\n"),
            vec!["supply.pressure", "outside the parameter's range"],
        ),
    ] {
        let e = load_measured(&p, Some(&map), &model_with_params()).unwrap_err();
        assert!(!e.contains('\n'), "one line: {e}");
        has(&e, &parts);
    }
    // A load column of 2e6 t is out of range once converted to kg.
    let huge = write("settings_huge.csv", &csv_with_load(&r, |_, _| "2000".into()));
    let e = load_measured(&huge, Some(&settings_map("t", "")), &model_with_params()).unwrap_err();
    has(&e, &["geometry.mass", "outside the parameter's range"]);
    // A missing column is named with the columns there are.
    let plain = write("settings_missing.csv", &csv(&r));
    let e = load_measured(&plain, Some(&settings_map("kg", "")), &model_with_params()).unwrap_err();
    has(&e, &["column `load`", "not found", "available columns"]);
}
