//! `cranesim merge OUT SHARD...` (issue 14): the shard files of one run
//! (`cranesim run --shard K/N`) joined into the table the unsharded run
//! writes, streaming (one record batch in memory at a time).
//!
//! Checks, each a one-line error naming the files: every shard comes from the
//! same run (scenario text, seed, version, cycles, models, preset, `[set]`,
//! parameter, fixed and metric columns: the file metadata `cranesim.*`), has
//! the same schema, holds exactly the rows of its cycle range (the metadata
//! `cranesim.shard`, `a..b`, times the models), is drawn or simulated like
//! the others (`--sample-only`), and the ranges are disjoint
//! and together cover every cycle 0..cycles (a missing range names the
//! cycles; an overlap names both files).

use parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// Metadata keys that must agree between the shards of one run.
pub const IDENTITY_KEYS: [&str; 12] = [
    "cranesim.scenario",
    "cranesim.seed",
    "cranesim.version",
    "cranesim.cycles",
    "cranesim.model",
    "cranesim.preset",
    "cranesim.set",
    "cranesim.parameters",
    "cranesim.fixed",
    "cranesim.metrics",
    "cranesim.rao_table",
    "cranesim.sample_only",
];

/// One shard file as read for the merge.
#[derive(Clone, Debug)]
pub struct Shard {
    /// The file.
    pub path: PathBuf,
    /// Its cycle range [first, end).
    pub range: (u64, u64),
    /// Its row count.
    pub rows: u64,
    /// Its key-value metadata.
    pub metadata: BTreeMap<String, String>,
    /// Its Arrow schema.
    pub schema: arrow_schema::SchemaRef,
}

fn open(path: &Path) -> Result<ParquetRecordBatchReaderBuilder<std::fs::File>, String> {
    let f = std::fs::File::open(path).map_err(|e| format!("{}: cannot open: {e}", path.display()))?;
    ParquetRecordBatchReaderBuilder::try_new(f)
        .map_err(|e| format!("{}: not a readable Parquet file: {e}", path.display()))
}

/// Reads a shard's metadata and row count (not its rows).
pub fn read_shard(path: &Path) -> Result<Shard, String> {
    let b = open(path)?;
    let metadata: BTreeMap<String, String> = b
        .metadata()
        .file_metadata()
        .key_value_metadata()
        .map(|kv| {
            kv.iter()
                .filter_map(|e| Some((e.key.clone(), e.value.clone()?)))
                .collect()
        })
        .unwrap_or_default();
    let shard = metadata.get("cranesim.shard").ok_or_else(|| {
        format!(
            "{}: not a results file of `cranesim run` (no `cranesim.shard` metadata)",
            path.display()
        )
    })?;
    let range = shard
        .split_once("..")
        .and_then(|(a, b)| Some((a.parse::<u64>().ok()?, b.parse::<u64>().ok()?)))
        .filter(|(a, b)| a <= b)
        .ok_or_else(|| {
            format!(
                "{}: metadata `cranesim.shard` = `{shard}` is not a range a..b",
                path.display()
            )
        })?;
    let rows = b.metadata().file_metadata().num_rows().max(0) as u64;
    Ok(Shard {
        path: path.to_path_buf(),
        range,
        rows,
        metadata,
        schema: crate::analysis::arrow_types::canonical_schema(b.schema()),
    })
}

/// The models of a run (`cranesim.models`, a JSON list); 1 if absent.
fn model_count(meta: &BTreeMap<String, String>) -> u64 {
    meta.get("cranesim.models")
        .and_then(|m| serde_json::from_str::<Vec<String>>(m).ok())
        .map_or(1, |v| v.len().max(1) as u64)
}

/// Checks that `shards` are the complete, disjoint shards of one run;
/// returns them in cycle order.
pub fn check(mut shards: Vec<Shard>) -> Result<Vec<Shard>, String> {
    let first = shards.first().ok_or("no shard files given")?.clone();
    for s in &shards[1..] {
        for key in IDENTITY_KEYS {
            if s.metadata.get(key) != first.metadata.get(key) {
                let short = key.trim_start_matches("cranesim.");
                let why = if short == "sample_only" {
                    " (one drawn with --sample-only, one simulated)"
                } else {
                    ""
                };
                return Err(format!(
                    "{} and {} are not shards of the same run: their {short} differs{why}",
                    first.path.display(),
                    s.path.display()
                ));
            }
        }
    }
    let cycles: u64 = first
        .metadata
        .get("cranesim.cycles")
        .and_then(|c| c.parse().ok())
        .ok_or_else(|| {
            format!(
                "{}: metadata `cranesim.cycles` missing or not a number",
                first.path.display()
            )
        })?;
    let per_cycle = model_count(&first.metadata);
    shards.sort_by_key(|s| s.range);
    let mut next = 0u64;
    let mut prev: Option<&Shard> = None;
    for s in &shards {
        let (a, b) = s.range;
        if a < next {
            let p = prev.expect("a range below 0 has a predecessor");
            return Err(format!(
                "{} and {} both hold cycles {a}..{}: a shard given twice or from another split",
                p.path.display(),
                s.path.display(),
                next.min(b)
            ));
        }
        if a > next {
            return Err(format!(
                "cycles {next}..{a} are missing: no shard holds them (a shard not run or not given)"
            ));
        }
        let want = (b - a) * per_cycle;
        if s.rows != want {
            return Err(format!(
                "{}: holds {} rows, its cycles {a}..{b} need {want}: an incomplete or altered shard",
                s.path.display(),
                s.rows
            ));
        }
        next = b;
        prev = Some(s);
    }
    if next != cycles {
        return Err(format!(
            "cycles {next}..{cycles} are missing: no shard holds them (a shard not run or not given)"
        ));
    }
    Ok(shards)
}

/// Refuses shards that cannot be one table although their metadata agree
/// (files written before `cranesim.sample_only` existed): one drawn with
/// `--sample-only` (every row `sampled`) and one simulated.
fn check_same_kind(shards: &[Shard]) -> Result<(), String> {
    let mut sampled: Option<(&Shard, bool)> = None;
    // A time-series shard has no `status` column: nothing to compare.
    for s in shards.iter().filter(|s| s.schema.index_of("status").is_ok()) {
        let counts = crate::analysis::results_file::status_counts(&s.path)?;
        let only_sampled = !counts.is_empty() && counts.keys().all(|k| k == "sampled");
        match sampled {
            Some((first, kind)) if kind != only_sampled => {
                return Err(format!(
                    "{} and {} are not shards of the same run: one drawn with --sample-only (rows `sampled`), one simulated",
                    first.path.display(),
                    s.path.display()
                ))
            }
            Some(_) => {}
            None => sampled = Some((s, only_sampled)),
        }
    }
    Ok(())
}

/// Merges the shard files `inputs` (files, or directories whose `*.parquet`
/// files are the shards) into `out`, written under a temporary name and
/// renamed when complete. `command` is recorded as `cranesim.command`.
/// Returns the number of rows written.
pub fn merge(out: &Path, inputs: &[PathBuf], command: &str) -> Result<u64, String> {
    let mut files = Vec::new();
    for p in inputs {
        if p.is_dir() {
            let mut in_dir: Vec<PathBuf> = std::fs::read_dir(p)
                .map_err(|e| format!("{}: cannot list: {e}", p.display()))?
                .filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|f| f.extension().is_some_and(|x| x == "parquet"))
                .collect();
            in_dir.sort();
            if in_dir.is_empty() {
                return Err(format!("{}: no .parquet files in this directory", p.display()));
            }
            files.extend(in_dir);
        } else {
            files.push(p.clone());
        }
    }
    let out_abs = std::path::absolute(out).unwrap_or_else(|_| out.to_path_buf());
    if files
        .iter()
        .any(|f| std::path::absolute(f).unwrap_or_else(|_| f.clone()) == out_abs)
    {
        return Err(format!("{}: the output is also one of the shards", out.display()));
    }
    let shards = check(
        files
            .iter()
            .map(|f| read_shard(f))
            .collect::<Result<Vec<_>, _>>()?,
    )?;
    check_same_kind(&shards)?;
    let schema = shards[0].schema.clone();
    for s in &shards[1..] {
        if s.schema.fields() != schema.fields() {
            return Err(format!(
                "{} and {} have different columns: not shards of the same run",
                shards[0].path.display(),
                s.path.display()
            ));
        }
    }
    let cycles = shards.last().map_or(0, |s| s.range.1);
    let mut metadata: Vec<(String, String)> = shards[0]
        .metadata
        .iter()
        .filter(|(k, _)| k.starts_with("cranesim.") && k.as_str() != "ARROW:schema")
        .map(|(k, v)| (k.clone(), v.clone()))
        .collect();
    for (k, v) in metadata.iter_mut() {
        match k.as_str() {
            "cranesim.shard" => *v = format!("0..{cycles}"),
            "cranesim.command" => *v = command.to_string(),
            _ => {}
        }
    }
    let mut writer = engine::output::ParquetFile::create(out, &schema, &metadata)?;
    let mut rows = 0u64;
    for s in &shards {
        let reader = open(&s.path)?
            .with_batch_size(8192)
            .build()
            .map_err(|e| format!("{}: {e}", s.path.display()))?;
        for batch in reader {
            let batch = batch.map_err(|e| format!("{}: {e}", s.path.display()))?;
            let batch = crate::analysis::arrow_types::canonical_batch(batch, &s.path.display().to_string())?;
            rows += batch.num_rows() as u64;
            writer.write(&batch)?;
        }
        writer.flush()?;
    }
    writer.finish()?;
    Ok(rows)
}
