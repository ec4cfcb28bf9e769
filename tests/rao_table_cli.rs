//! RAO tables from CSV through the real binary (issue 10 item 2):
//! `simulate --rao-table`, a scenario's `rao_table` (relative to the
//! scenario file) and `run --rao-table`. A table of pure heave with
//! amplitude 1 and phase 0 makes the vessel's heave the wave elevation
//! itself (to 1e-9 m: the same components summed); a malformed table, or a
//! table for a crane on no vessel, is refused in one line with nothing
//! written; shards run on different tables do not merge.

mod common;

use arrow_array::{Array, Float64Array};
use common::cranesim;
use std::path::{Path, PathBuf};

fn scratch(name: &str) -> PathBuf {
    common::scratch_dir("rao_table", name)
}

/// A table of heave amplitude `heave` m/m, phase 0, no roll or pitch, for
/// omega 0.1-6 rad/s and eight headings.
fn heave_table(heave: f64) -> String {
    let mut csv =
        String::from("omega,heading,heave_amp,heave_phase,roll_amp,roll_phase,pitch_amp,pitch_phase\n");
    for i in 0..60 {
        let w = 0.1 + 0.1 * i as f64;
        for h in (0..360).step_by(45) {
            csv += &format!("{w:.1},{h},{heave},0,0,0,0,0\n");
        }
    }
    csv
}

/// The knuckle crane's sequence shortened to 6 s (a cycle of ~1 s wall).
const SHORT: [&str; 10] = [
    "--set",
    "cycle.start_time=1",
    "--set",
    "cycle.extend_time=2",
    "--set",
    "cycle.hold_time=0",
    "--set",
    "cycle.retract_time=2",
    "--set",
    "cycle.rest_time=1",
];

fn column(path: &Path, name: &str) -> Vec<f64> {
    let t = common::table(path);
    let c = t.column_by_name(name).unwrap();
    let c = c.as_any().downcast_ref::<Float64Array>().unwrap();
    (0..c.len()).map(|i| c.value(i)).collect()
}

fn one_line_error(o: &std::process::Output) -> String {
    assert!(!o.status.success(), "expected a failure");
    let e = String::from_utf8_lossy(&o.stderr).trim().to_string();
    assert_eq!(e.lines().count(), 1, "one line: {e}");
    e
}

#[test]
fn a_unit_heave_table_makes_the_vessel_heave_the_wave() {
    let dir = scratch("unit");
    let table = dir.join("heave.csv");
    std::fs::write(&table, heave_table(1.0)).unwrap();
    let (with, without) = (dir.join("with.parquet"), dir.join("without.parquet"));
    for (out, extra) in [
        (&with, vec!["--rao-table", table.to_str().unwrap()]),
        (&without, vec![]),
    ] {
        let mut args = vec![
            "simulate",
            "knuckle",
            "--set",
            "sea.hs=2",
            "--out",
            out.to_str().unwrap(),
        ];
        args.extend(SHORT);
        args.extend(extra);
        let o = cranesim(&args);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    }
    let (eta, heave) = (column(&with, "wave_elevation"), column(&with, "vessel_heave"));
    let worst = eta
        .iter()
        .zip(&heave)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    let size = eta.iter().map(|v| v.abs()).fold(0.0, f64::max);
    assert!(
        size > 0.5 && worst < 1e-9,
        "largest wave {size} m, heave off by {worst} m"
    );
    // The parametric RAOs (the default) do not follow the wave one to one.
    let parametric = column(&without, "vessel_heave");
    let apart = parametric
        .iter()
        .zip(&heave)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    assert!(
        apart > 0.05,
        "parametric and tabulated heave differ by {apart} m only"
    );
}

#[test]
fn bad_tables_and_cranes_without_a_vessel_are_refused() {
    let dir = scratch("bad");
    let bad = dir.join("bad.csv");
    let mut text = heave_table(1.0);
    text = text.replacen("0.3,90,1,0,0,0,0,0", "0.3,90,1,0,0,0,0", 1);
    std::fs::write(&bad, text).unwrap();
    let out = dir.join("never.parquet");
    let e = one_line_error(&cranesim(&[
        "simulate",
        "knuckle",
        "--rao-table",
        bad.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]));
    assert!(
        e.contains("bad.csv") && e.contains("row") && e.contains("cells"),
        "{e}"
    );
    assert!(!out.exists());
    let missing = dir.join("missing.csv");
    let e = one_line_error(&cranesim(&[
        "simulate",
        "ahc",
        "--rao-table",
        missing.to_str().unwrap(),
    ]));
    assert!(e.contains("missing.csv") && e.contains("cannot read"), "{e}");
    let good = dir.join("good.csv");
    std::fs::write(&good, heave_table(1.0)).unwrap();
    let e = one_line_error(&cranesim(&[
        "simulate",
        "boom",
        "--rao-table",
        good.to_str().unwrap(),
    ]));
    assert!(e.contains("`boom`") && e.contains("no vessel"), "{e}");
    let runs = dir.join("runs.parquet");
    let e = one_line_error(&cranesim(&[
        "run",
        "boom-robustness",
        "--cycles",
        "2",
        "--quiet",
        "--rao-table",
        good.to_str().unwrap(),
        "--out",
        runs.to_str().unwrap(),
    ]));
    assert!(e.contains("no vessel"), "{e}");
    assert!(!runs.exists());
}

/// A scenario's `rao_table` is found beside the scenario file wherever the
/// command runs; its results carry the table's checksum, and two shards run
/// on different tables refuse to merge, naming the field.
#[test]
fn a_scenario_table_is_relative_to_the_scenario_and_guards_the_merge() {
    let dir = scratch("scenario");
    std::fs::write(dir.join("double.csv"), heave_table(2.0)).unwrap();
    std::fs::write(dir.join("single.csv"), heave_table(1.0)).unwrap();
    let scenario = dir.join("seas.toml");
    std::fs::write(
        &scenario,
        r#"name = "seas"
model = "knuckle"
cycles = 4
seed = 3
rao_table = "double.csv"

[set]
"sea.hs" = 1.0
"cycle.start_time" = 1.0
"cycle.extend_time" = 2.0
"cycle.hold_time" = 0.0
"cycle.retract_time" = 2.0
"cycle.rest_time" = 1.0

[vary."sea.tp"]
dist = "uniform"
min = 6.0
max = 10.0
"#,
    )
    .unwrap();
    let run = |out: &Path, extra: &[&str]| {
        let mut args = vec![
            "run",
            scenario.to_str().unwrap(),
            "--quiet",
            "--out",
            out.to_str().unwrap(),
        ];
        args.extend(extra);
        let o = std::process::Command::new(env!("CARGO_BIN_EXE_cranesim"))
            .args(&args)
            .current_dir(std::env::temp_dir())
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    };
    let (double, single) = (dir.join("double.parquet"), dir.join("single.parquet"));
    run(&double, &[]);
    let single_table = dir.join("single.csv");
    run(&single, &["--rao-table", single_table.to_str().unwrap()]);
    let (a, b) = (
        column(&double, "payload_heave_rms"),
        column(&single, "payload_heave_rms"),
    );
    // Linear RAOs: twice the heave RAO, twice the yoke's heave (the crane's
    // own response to the deck's acceleration aside: 2 %).
    for (x, y) in a.iter().zip(&b) {
        assert!((x / y / 2.0 - 1.0).abs() < 0.02, "{x} against {y}");
    }
    let id = common::file_metadata(&double, "cranesim.rao_table").expect("the table's metadata");
    assert!(id.contains("double.csv sha256:"), "{id}");
    let (s1, s2) = (dir.join("s1.parquet"), dir.join("s2.parquet"));
    run(&s1, &["--shard", "1/2"]);
    run(
        &s2,
        &["--shard", "2/2", "--rao-table", single_table.to_str().unwrap()],
    );
    let merged = dir.join("merged.parquet");
    let e = one_line_error(&cranesim(&[
        "merge",
        merged.to_str().unwrap(),
        s1.to_str().unwrap(),
        s2.to_str().unwrap(),
    ]));
    assert!(e.contains("rao_table"), "{e}");
    assert!(!merged.exists());
}
