//! Helpers shared by the integration tests.

#![allow(dead_code)]

pub mod browser;
pub mod hostile;

use arrow_array::RecordBatch;
use parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder;
use std::path::Path;
use std::process::{Command, Output};
use std::time::{Duration, Instant};

/// Sends `signal` (`kill` syntax: `-INT`, `-TERM`, `-KILL`) to process `pid`.
pub fn send_signal(pid: u32, signal: &str) {
    Command::new("kill")
        .args([signal, &pid.to_string()])
        .status()
        .expect("kill runs");
}

/// Waits (at most 120 s) until the run writing `parts_dir` has written its
/// first part, lets it go on for `grace_ms`, then sends it `signal`.
pub fn signal_after_first_part(pid: u32, parts_dir: &Path, grace_ms: u64, signal: &str) {
    let part0 = parts_dir.join("part-000000000000.parquet");
    let t0 = Instant::now();
    while !part0.exists() {
        assert!(t0.elapsed() < Duration::from_secs(120), "no part written");
        std::thread::sleep(Duration::from_millis(10));
    }
    std::thread::sleep(Duration::from_millis(grace_ms));
    send_signal(pid, signal);
}

/// Runs the binary with `args`.
pub fn cranesim(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_cranesim"))
        .args(args)
        .output()
        .expect("binary runs")
}

/// All rows of a Parquet file as one batch: fields (with their unit
/// metadata) and values; the file's key-value metadata (command line etc.)
/// is dropped, since it legitimately differs between runs.
pub fn table(path: &Path) -> RecordBatch {
    let b = ParquetRecordBatchReaderBuilder::try_new(std::fs::File::open(path).unwrap()).unwrap();
    let schema = std::sync::Arc::new(b.schema().as_ref().clone().with_metadata(Default::default()));
    let batches: Vec<RecordBatch> = b
        .build()
        .unwrap()
        .map(|x| RecordBatch::try_new(schema.clone(), x.unwrap().columns().to_vec()).unwrap())
        .collect();
    arrow_select::concat::concat_batches(&schema, &batches).unwrap()
}

/// Asserts that two results files hold the same table: the same fields and,
/// column by column, the same values (file metadata aside); returns the rows.
#[allow(dead_code)]
pub fn assert_same_table(a: &Path, b: &Path) -> usize {
    let (ta, tb) = (table(a), table(b));
    assert_eq!(
        ta.schema().fields(),
        tb.schema().fields(),
        "{} vs {}",
        a.display(),
        b.display()
    );
    for (i, f) in ta.schema().fields().iter().enumerate() {
        assert_eq!(
            ta.column(i).to_data(),
            tb.column(i).to_data(),
            "column {}",
            f.name()
        );
    }
    ta.num_rows()
}

/// A fresh scratch directory for test `name` of `group`.
#[allow(dead_code)]
pub fn scratch_dir(group: &str, name: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("cranesim-{group}-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// The key-value metadata entry `key` of a Parquet file.
pub fn file_metadata(path: &Path, key: &str) -> Option<String> {
    let b = ParquetRecordBatchReaderBuilder::try_new(std::fs::File::open(path).unwrap()).unwrap();
    b.metadata()
        .file_metadata()
        .key_value_metadata()?
        .iter()
        .find(|kv| kv.key == key)
        .and_then(|kv| kv.value.clone())
}
