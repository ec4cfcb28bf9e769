//! Issue 38 item 7: results and time-series files rewritten by pyarrow or
//! pandas hold other Arrow types for the same values (LargeUtf8, pandas'
//! `string[pyarrow]`, dictionary-encoded `category` strings); `summarize`,
//! `compare`, `report` and `merge` read them as the files cranesim writes
//! (they refused them: "column `status` is LargeUtf8") and give the same
//! numbers. Needs python3 with pyarrow and pandas, as tests/schema_cli.rs.

mod common;

use common::{assert_same_table, cranesim, scratch_dir};
use std::path::Path;
use std::process::Command;

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

fn ok(o: std::process::Output) -> std::process::Output {
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    o
}

/// pyarrow: every string column of `src` as large_string, `model` (and
/// `scenario`) dictionary-encoded, the file metadata kept; written to `dst`.
const PYARROW_REWRITE: &str = r#"
import sys, pyarrow as pa, pyarrow.parquet as pq
t = pq.read_table(sys.argv[1])
fields = []
for f in t.schema:
    if f.name in ("model", "scenario") and pa.types.is_string(f.type):
        f = f.with_type(pa.dictionary(pa.int32(), pa.string()))
    elif pa.types.is_string(f.type):
        f = f.with_type(pa.large_string())
    fields.append(f)
t = t.cast(pa.schema(fields, metadata=t.schema.metadata))
assert any(pa.types.is_large_string(f.type) for f in t.schema)
assert any(pa.types.is_dictionary(f.type) for f in t.schema)
pq.write_table(t, sys.argv[2])
"#;

/// pandas: strings as `string[pyarrow]` (LargeUtf8 in the file), `model` a
/// category (a dictionary); pandas keeps no cranesim metadata.
const PANDAS_REWRITE: &str = r#"
import sys, pandas as pd, pyarrow.parquet as pq
df = pd.read_parquet(sys.argv[1])
strings = [c for c in df.columns if df[c].dtype == object or str(df[c].dtype).startswith("str")]
df = df.astype({c: "string[pyarrow]" for c in strings}).astype({"model": "category"})
df.to_parquet(sys.argv[2], index=False)
types = {f.name: str(f.type) for f in pq.read_schema(sys.argv[2])}
assert types["status"] == "large_string", types
assert types["model"].startswith("dictionary"), types
"#;

fn python(script: &str, src: &Path, dst: &Path) {
    let o = Command::new("python3")
        .args(["-c", script, s(src), s(dst)])
        .output()
        .expect("python3 runs");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
}

/// `run SCENARIO --cycles 8 --quiet --out OUT EXTRA...`.
fn run(scenario: &str, out: &Path, extra: &[&str]) {
    let mut a = vec!["run", scenario, "--cycles", "8", "--quiet", "--out", s(out)];
    a.extend(extra);
    ok(cranesim(&a));
}

fn json(args: &[&str]) -> serde_json::Value {
    serde_json::from_slice(&ok(cranesim(args)).stdout).unwrap()
}

#[test]
fn files_rewritten_by_pyarrow_and_pandas_read_as_the_originals() {
    let d = scratch_dir("arrow-types", "rewrite");
    let sc = format!("{}/tests/data/short.toml", env!("CARGO_MANIFEST_DIR"));
    let (r, ts) = (d.join("r.parquet"), d.join("t.parquet"));
    run(&sc, &r, &["--timeseries", s(&ts)]);
    let (large, large_ts, pandas) = (
        d.join("large.parquet"),
        d.join("large-t.parquet"),
        d.join("pandas.parquet"),
    );
    python(PYARROW_REWRITE, &r, &large);
    python(PYARROW_REWRITE, &ts, &large_ts);
    python(PANDAS_REWRITE, &r, &pandas);

    // summarize: the same summary (the file name aside).
    let summary = |p: &Path| {
        let mut j = json(&["summarize", s(p), "--json"]);
        j.as_object_mut().unwrap().remove("file");
        j
    };
    assert_eq!(summary(&large), summary(&r), "pyarrow's types, metadata kept");
    let p = summary(&pandas);
    assert_eq!(p["rows"], 8);
    assert_eq!(p["models"][0]["status"][0]["status"], "ok");
    assert_eq!(p["models"][0]["status"][0]["count"], 8);
    let mean = |j: &serde_json::Value, m: &str| {
        j["models"][0]["metrics"]
            .as_array()
            .unwrap()
            .iter()
            .find(|x| x["name"] == m)
            .map(|x| x["mean"].clone())
            .unwrap()
    };
    assert_eq!(
        mean(&p, "p2_hold"),
        mean(&summary(&r), "p2_hold"),
        "pandas' copy, same values"
    );

    // compare: the rewritten file against the original, as the original against itself.
    let models = |a: &Path, b: &Path| json(&["compare", s(a), s(b), "--json"])["models"].clone();
    assert_eq!(models(&r, &large), models(&r, &r));

    // report, with the rewritten time series.
    let html = d.join("report.html");
    ok(cranesim(&[
        "report",
        s(&large),
        "--timeseries",
        s(&large_ts),
        "--out",
        s(&html),
    ]));
    assert!(std::fs::metadata(&html).unwrap().len() > 1000);

    // merge: a pyarrow-rewritten shard with a native one gives the unsharded table.
    let (s1, s2, s2_large) = (
        d.join("s1.parquet"),
        d.join("s2.parquet"),
        d.join("s2-large.parquet"),
    );
    for (k, f) in [(1, &s1), (2, &s2)] {
        run(&sc, f, &["--shard", &format!("{k}/2")]);
    }
    python(PYARROW_REWRITE, &s2, &s2_large);
    let merged = d.join("merged.parquet");
    ok(cranesim(&["merge", s(&merged), s(&s1), s(&s2_large)]));
    assert_eq!(assert_same_table(&r, &merged), 8);
}
