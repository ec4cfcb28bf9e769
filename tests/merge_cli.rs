//! `cranesim merge` (issue 14 item 1) through the real binary: three shards
//! of a run merge into the unsharded run's table; a missing, duplicated or
//! foreign shard (another seed, scenario text, version or split) or a
//! truncated file is a one-line error naming it, and nothing is written.

mod common;

use common::cranesim;
use std::path::{Path, PathBuf};

fn scratch(name: &str) -> PathBuf {
    common::scratch_dir("merge", name)
}

fn run(out: &Path, extra: &[&str]) {
    let mut args = vec![
        "run",
        "boom-robustness",
        "--cycles",
        "9",
        "--quiet",
        "--out",
        out.to_str().unwrap(),
    ];
    args.extend(extra);
    let o = cranesim(&args);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
}

fn merge(args: &[&Path]) -> std::process::Output {
    let mut a = vec!["merge"];
    a.extend(args.iter().map(|p| p.to_str().unwrap()));
    cranesim(&a)
}

fn err(o: &std::process::Output) -> String {
    assert!(!o.status.success(), "expected a failure");
    let e = String::from_utf8_lossy(&o.stderr).trim().to_string();
    assert_eq!(e.lines().count(), 1, "one line: {e}");
    e
}

#[test]
fn shards_merge_into_the_unsharded_table() {
    let d = scratch("equal");
    let whole = d.join("whole.parquet");
    run(&whole, &[]);
    let shards: Vec<PathBuf> = (1..=3).map(|k| d.join(format!("s{k}.parquet"))).collect();
    // Run them out of order: the merge sorts by cycle range.
    for k in [3, 1, 2] {
        run(&shards[k - 1], &["--shard", &format!("{k}/3")]);
    }
    let merged = d.join("merged.parquet");
    let o = merge(&[&merged, &shards[2], &shards[0], &shards[1]]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let rows = common::assert_same_table(&whole, &merged);
    assert_eq!(rows, 9);
    assert_eq!(
        common::file_metadata(&merged, "cranesim.shard").as_deref(),
        Some("0..9")
    );
    // A directory of shards works too; an existing output needs --force.
    let sd = d.join("shards");
    std::fs::create_dir_all(&sd).unwrap();
    for s in &shards {
        std::fs::copy(s, sd.join(s.file_name().unwrap())).unwrap();
    }
    assert!(err(&merge(&[&merged, &sd])).contains("--force"));
    let o = cranesim(&["merge", merged.to_str().unwrap(), sd.to_str().unwrap(), "--force"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
}

#[test]
fn missing_duplicated_and_foreign_shards_are_refused() {
    let d = scratch("bad");
    let shards: Vec<PathBuf> = (1..=3).map(|k| d.join(format!("s{k}.parquet"))).collect();
    for k in 1..=3 {
        run(&shards[k - 1], &["--shard", &format!("{k}/3")]);
    }
    let other_seed = d.join("seed9.parquet");
    run(&other_seed, &["--shard", "2/3", "--seed", "9"]);
    let out = d.join("m.parquet");
    let e = err(&merge(&[&out, &shards[0], &shards[2]]));
    assert!(e.contains("cycles 3..6 are missing"), "{e}");
    let e = err(&merge(&[&out, &shards[0], &shards[1], &shards[1], &shards[2]]));
    assert!(
        e.contains("both hold cycles 3..6") && e.contains("s2.parquet"),
        "{e}"
    );
    let e = err(&merge(&[&out, &shards[0], &other_seed, &shards[2]]));
    assert!(e.contains("seed9.parquet") && e.contains("seed differs"), "{e}");
    let e = err(&merge(&[&out, &shards[0], &shards[1]]));
    assert!(e.contains("cycles 6..9 are missing"), "{e}");
    let e = err(&merge(&[&shards[0], &shards[0], &shards[1], &shards[2]]));
    assert!(
        e.contains("output is also one of the shards") || e.contains("--force"),
        "{e}"
    );
    // A truncated shard (a copy cut in half, as a full disk or a killed
    // copy leaves it) is named; nothing is written.
    let cut = d.join("cut.parquet");
    let bytes = std::fs::read(&shards[1]).unwrap();
    std::fs::write(&cut, &bytes[..bytes.len() / 2]).unwrap();
    let e = err(&merge(&[&out, &shards[0], &cut, &shards[2]]));
    assert!(
        e.contains("cut.parquet") && e.contains("not a readable Parquet file"),
        "{e}"
    );
    // A shard of another split (2/2 among thirds) does not fit.
    let half = d.join("half.parquet");
    run(&half, &["--shard", "2/2"]);
    let e = err(&merge(&[&out, &shards[0], &shards[1], &half]));
    assert!(e.contains("half.parquet"), "{e}");
    assert!(!out.exists(), "nothing written on error");
}

/// Shards of another scenario text or another cranesim version are not
/// merged: each is named with the key that differs.
#[test]
fn shards_of_another_scenario_or_version_are_refused() {
    use parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder;
    use parquet::arrow::ArrowWriter;
    use parquet::file::metadata::KeyValue;
    use parquet::file::properties::WriterProperties;

    let d = scratch("identity");
    let shards: Vec<PathBuf> = (1..=3).map(|k| d.join(format!("s{k}.parquet"))).collect();
    for k in 1..=3 {
        run(&shards[k - 1], &["--shard", &format!("{k}/3")]);
    }
    let out = d.join("m.parquet");
    // The same scenario with one comment more: another scenario text.
    let text = String::from_utf8(cranesim(&["show", "boom-robustness"]).stdout).unwrap();
    let file = d.join("edited.toml");
    std::fs::write(&file, format!("{text}\n# edited\n")).unwrap();
    let edited = d.join("edited.parquet");
    let o = cranesim(&[
        "run",
        file.to_str().unwrap(),
        "--cycles",
        "9",
        "--quiet",
        "--shard",
        "2/3",
        "--out",
        edited.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let e = err(&merge(&[&out, &shards[0], &edited, &shards[2]]));
    assert!(
        e.contains("edited.parquet") && e.contains("scenario differs"),
        "{e}"
    );
    // Shard 2 rewritten as another version would have written it.
    let b = ParquetRecordBatchReaderBuilder::try_new(std::fs::File::open(&shards[1]).unwrap()).unwrap();
    let meta: Vec<KeyValue> = b
        .metadata()
        .file_metadata()
        .key_value_metadata()
        .unwrap()
        .iter()
        .map(|kv| match kv.key.as_str() {
            "cranesim.version" => KeyValue::new(kv.key.clone(), "0.0.9".to_string()),
            _ => kv.clone(),
        })
        .collect();
    let schema = b.schema().clone();
    let older = d.join("older.parquet");
    let props = WriterProperties::builder()
        .set_key_value_metadata(Some(meta))
        .build();
    let mut w = ArrowWriter::try_new(std::fs::File::create(&older).unwrap(), schema, Some(props)).unwrap();
    for batch in b.build().unwrap() {
        w.write(&batch.unwrap()).unwrap();
    }
    w.close().unwrap();
    let e = err(&merge(&[&out, &shards[0], &older, &shards[2]]));
    assert!(
        e.contains("older.parquet") && e.contains("version differs"),
        "{e}"
    );
    assert!(!out.exists(), "nothing written on error");
}
