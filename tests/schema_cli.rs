//! A schema that joins (issue 12 item 3): a parameter fixed with `--set` or
//! `[set]` stays a constant column, `--sample-only` keeps the metric columns
//! (null), and the column order does not depend on which parameters a run
//! fixes, so the files of such runs concatenate (arrow, pyarrow, polars,
//! DuckDB; dotted names quoted as in docs/cli.md).

mod common;

use arrow_array::{Array, Float64Array, RecordBatch};
use common::{cranesim, file_metadata, table};
use std::path::{Path, PathBuf};
use std::process::Command;

fn short() -> String {
    format!("{}/tests/data/short.toml", env!("CARGO_MANIFEST_DIR"))
}

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("cranesim-schema-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn run(out: &Path, extra: &[&str]) -> RecordBatch {
    let sc = short();
    let out_s = out.to_str().unwrap();
    let mut args = vec!["run", &sc, "--cycles", "6", "--quiet", "--out", out_s];
    args.extend_from_slice(extra);
    let o = cranesim(&args);
    assert!(
        o.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    table(out)
}

fn names(t: &RecordBatch) -> Vec<String> {
    t.schema().fields().iter().map(|f| f.name().clone()).collect()
}

#[test]
fn fixed_parameters_stay_columns_and_sample_only_keeps_the_metrics() {
    let d = scratch("join");
    let (varied, fixed, sampled) = (d.join("v.parquet"), d.join("f.parquet"), d.join("s.parquet"));
    let tv = run(&varied, &[]);
    let tf = run(&fixed, &["--set", "cbv.psi=1"]);
    let ts = run(&sampled, &["--sample-only"]);
    // Same columns, same order, same field metadata: the schemas are equal.
    assert_eq!(tv.schema(), tf.schema(), "fixing cbv.psi keeps its column");
    assert_eq!(tv.schema(), ts.schema(), "--sample-only keeps the metric columns");
    let n = names(&tv);
    // The seven row columns: scenario, cycle, model, seed, status, message,
    // undefined_metrics.
    let first_params: Vec<&str> = n[7..10].iter().map(String::as_str).collect();
    assert_eq!(
        first_params,
        ["cbv.psi", "cycle.hold_time", "cycle.move_time"],
        "fixed and varied parameters in path order after the row columns: {n:?}"
    );
    let psi = tf.column_by_name("cbv.psi").unwrap();
    let psi = psi.as_any().downcast_ref::<Float64Array>().unwrap();
    assert!(psi.iter().all(|v| v == Some(1.0)), "constant column");
    let hold = tv.column_by_name("cycle.hold_time").unwrap();
    let hold = hold.as_any().downcast_ref::<Float64Array>().unwrap();
    assert!(
        hold.iter().all(|v| v == Some(1.0)),
        "[set] values are columns too"
    );
    let osc = ts.column_by_name("oscillation_p2").unwrap();
    assert_eq!(osc.null_count(), 6, "sample-only metrics are null");
    // The metadata says which are varied and which fixed.
    let listed =
        |p: &Path, k: &str| -> Vec<String> { serde_json::from_str(&file_metadata(p, k).unwrap()).unwrap() };
    assert_eq!(
        listed(&varied, "cranesim.parameters"),
        ["cbv.psi", "geometry.mass"]
    );
    assert_eq!(listed(&fixed, "cranesim.parameters"), ["geometry.mass"]);
    assert!(listed(&fixed, "cranesim.fixed").contains(&"cbv.psi".to_string()));
    assert!(listed(&sampled, "cranesim.metrics").contains(&"oscillation_p2".to_string()));
    // The three concatenate.
    let all = arrow_select::concat::concat_batches(&tv.schema(), [&tv, &tf, &ts]).unwrap();
    assert_eq!(all.num_rows(), 18);
    // And the tools analysts use read them as one table, quoting dotted names.
    let script = r#"
import sys, pyarrow as pa, pyarrow.parquet as pq, polars as pl, duckdb
files = sys.argv[1:]
a = pa.concat_tables([pq.read_table(f) for f in files]).num_rows
b = pl.concat([pl.read_parquet(f) for f in files]).filter(pl.col("cbv.psi") == 1.0).height
glob = files[0].rsplit("/", 1)[0] + "/*.parquet"
c = duckdb.sql(f"""select count(*) from read_parquet('{glob}') where "cbv.psi" = 1.0""").fetchall()[0][0]
# Units where DuckDB and polars look (issue 36 item 5): the file-level
# cranesim.columns entry, one JSON object of every column's unit.
import json
kv = duckdb.sql(f"""select value from parquet_kv_metadata('{files[0]}') where key = 'cranesim.columns'""").fetchall()[0][0]
units = json.loads(kv.decode() if isinstance(kv, bytes) else kv)
assert units["supply_energy"]["unit"] == "J", units["supply_energy"]
assert units["cbv.psi"]["unit"] == "-", units["cbv.psi"]
assert units["oscillation_p2"]["description"], units["oscillation_p2"]
meta = pl.read_parquet_metadata(files[0])
assert json.loads(meta["cranesim.columns"]) == units
print(a, b, c)
"#;
    let python = std::env::var("PYTHON").unwrap_or_else(|_| "python3".into());
    let o = Command::new(python)
        .args(["-c", script])
        .args([&varied, &fixed, &sampled])
        .output()
        .expect("python3 runs");
    assert!(
        o.status.success(),
        "needs pip install -r examples/requirements.txt: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    let psi_one = |t: &RecordBatch| {
        let c = t.column_by_name("cbv.psi").unwrap();
        let c = c.as_any().downcast_ref::<Float64Array>().unwrap();
        c.iter().filter(|v| *v == Some(1.0)).count()
    };
    let ones = psi_one(&tv) + psi_one(&tf) + psi_one(&ts);
    assert_eq!(
        String::from_utf8_lossy(&o.stdout).trim(),
        format!("18 {ones} {ones}")
    );
}
