//! Crash-safe incremental Parquet output that `--resume` can trust.
//!
//! While a batch runs, each finished chunk of cycles is written as a complete
//! Parquet file `OUT.parts/part-<first cycle>.parquet`; an interrupted chunk
//! (SIGINT/SIGTERM) leaves its finished cycles in `partial-<first>.parquet`.
//! A file is staged under a hidden name beside the directory, hashed and
//! renamed into it, so the directory holds nothing but whole Parquet parts:
//! pyarrow (`read_table("OUT.parts")`), polars (`read_parquet("OUT.parts")`,
//! which refuses a directory holding files of other extensions, even
//! hidden ones or in subdirectories) and DuckDB (`OUT.parts/*.parquet`)
//! read the finished cycles as one table. The manifest
//! `OUT.parts.manifest.json`, beside the directory, names the run (scenario
//! hash, seed, version, cycles, shard, settings, output paths) and lists
//! every part with its cycle range, row count and SHA-256; the run writing
//! the directory holds an exclusive lock (flock) on it.
//!
//! `--resume` verifies the directory before it simulates anything: the
//! manifest's run identity must equal this run's (the differing field is
//! named), every listed part must hash to its recorded checksum, and any
//! other file is refused by name — a corrupted, foreign or stray part is
//! never merged. One exception is safe by construction: a part renamed into
//! place just before a kill, not yet in the manifest, is adopted when its
//! own metadata carries this run's id and the cycle range its name says.
//!
//! When the batch completes, the parts are streamed into `OUT` (via a
//! temporary name and a rename; one row group per part, memory bounded by
//! one part) and the directory is removed.

use arrow_array::RecordBatch;
use arrow_schema::SchemaRef;
use engine::output::ParquetFile;
use parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder;
use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// Key-value metadata key of a part: the run id (SHA-256 of the identity).
const RUN_ID_KEY: &str = "cranesim.run_id";
/// Key-value metadata key of a part: `first..end`, and ` partial` if so.
const PART_KEY: &str = "cranesim.part";

/// The partial directory belonging to output `path`: `OUT.parts/`.
pub fn partial_dir(path: &Path) -> PathBuf {
    let mut name = path.file_name().map(|n| n.to_os_string()).unwrap_or_default();
    name.push(".parts");
    path.with_file_name(name)
}

/// The manifest of the partial directory of output `path`: `OUT.parts.manifest.json`.
pub fn manifest_path(path: &Path) -> PathBuf {
    let mut name = partial_dir(path)
        .file_name()
        .map(|n| n.to_os_string())
        .unwrap_or_default();
    name.push(".manifest.json");
    path.with_file_name(name)
}

/// Where parts are staged before they are renamed into the directory:
/// a hidden file beside it.
fn staging_path(path: &Path) -> PathBuf {
    let mut name = std::ffi::OsString::from(".");
    name.push(partial_dir(path).file_name().unwrap_or_default());
    name.push(".staging.parquet");
    path.with_file_name(name)
}

/// SHA-256 of `bytes`, lower-case hex.
pub fn sha256_hex(bytes: &[u8]) -> String {
    Sha256::digest(bytes).iter().map(|b| format!("{b:02x}")).collect()
}

/// One part as the manifest lists it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PartEntry {
    /// File name inside the directory.
    pub file: String,
    /// First cycle of the chunk.
    pub first: u64,
    /// One past the last cycle of the chunk.
    pub end: u64,
    /// Rows in the file.
    pub rows: u64,
    /// SHA-256 of the file's bytes.
    pub sha256: String,
    /// `false`: the finished cycles of an interrupted chunk.
    pub complete: bool,
}

#[derive(Clone, Debug, Serialize, Deserialize)]
struct Manifest {
    /// SHA-256 of the identity's JSON text.
    run_id: String,
    /// What makes the run the same run.
    identity: BTreeMap<String, serde_json::Value>,
    /// The parts by first cycle.
    parts: BTreeMap<u64, PartEntry>,
    /// Process id of the run that last wrote the directory (for messages).
    writer_pid: u32,
}

/// What is on disk for one chunk.
pub enum ChunkState {
    /// Nothing: simulate it.
    Absent,
    /// Some cycles finished before an interruption: these rows.
    Partial(RecordBatch),
    /// Complete.
    Done,
}

/// The partial-output directory of one output file.
pub struct PartSet {
    dir: PathBuf,
    manifest_path: PathBuf,
    staging: PathBuf,
    schema: SchemaRef,
    metadata: Vec<(String, String)>,
    manifest: Manifest,
    /// Created by this invocation (removed again if nothing was written).
    fresh: bool,
    wrote: bool,
    finished: bool,
    _lock: std::fs::File,
}

fn part_name(first: u64, complete: bool) -> String {
    let kind = if complete { "part" } else { "partial" };
    format!("{kind}-{first:012}.parquet")
}

/// The chunk a visible part name stands for: (first cycle, complete).
fn parse_part_name(name: &str) -> Option<(u64, bool)> {
    let stem = name.strip_suffix(".parquet")?;
    let (complete, digits) = match stem.split_once('-')? {
        ("part", d) => (true, d),
        ("partial", d) => (false, d),
        _ => return None,
    };
    (digits.len() == 12 && digits.bytes().all(|b| b.is_ascii_digit()))
        .then(|| digits.parse().ok())
        .flatten()
        .map(|f| (f, complete))
}

fn run_id(identity: &BTreeMap<String, serde_json::Value>) -> String {
    sha256_hex(serde_json::to_string(identity).expect("serialisable").as_bytes())
}

/// Whether `dir` can be listed and holds no entry at all.
fn is_empty_dir(dir: &Path) -> bool {
    std::fs::read_dir(dir).is_ok_and(|mut entries| entries.next().is_none())
}

/// Takes an exclusive lock on the directory itself, or says who holds it.
fn lock(dir: &Path, manifest: &Path) -> Result<std::fs::File, String> {
    let f = std::fs::File::open(dir).map_err(|e| format!("cannot open {}: {e}", dir.display()))?;
    match f.try_lock() {
        Ok(()) => Ok(f),
        Err(std::fs::TryLockError::WouldBlock) => {
            let pid = std::fs::read_to_string(manifest)
                .ok()
                .and_then(|t| serde_json::from_str::<Manifest>(&t).ok())
                .map(|m| format!(" (pid {})", m.writer_pid))
                .unwrap_or_default();
            Err(format!(
                "another cranesim run{pid} is writing {}; wait for it to finish or stop it",
                dir.display()
            ))
        }
        Err(std::fs::TryLockError::Error(e)) => Err(format!("cannot lock {}: {e}", dir.display())),
    }
}

/// The first field where two identities differ, for the refusal message.
fn first_difference(
    found: &BTreeMap<String, serde_json::Value>,
    want: &BTreeMap<String, serde_json::Value>,
) -> String {
    let keys: std::collections::BTreeSet<&String> = found.keys().chain(want.keys()).collect();
    for k in keys {
        let (a, b) = (found.get(k), want.get(k));
        if a != b {
            let show = |v: Option<&serde_json::Value>| {
                let s = v.map(|v| v.to_string()).unwrap_or_else(|| "(none)".into());
                if s.len() > 80 {
                    format!(
                        "{}...",
                        &s[..s.char_indices().nth(77).map_or(s.len(), |(i, _)| i)]
                    )
                } else {
                    s
                }
            };
            return format!("`{k}` was {} and is now {}", show(a), show(b));
        }
    }
    "nothing".into()
}

impl PartSet {
    /// Opens (creating, or with `resume` verifying and reusing) the partial
    /// directory of `path`. `identity` says what makes the run the same run.
    pub fn open(
        path: &Path,
        schema: SchemaRef,
        metadata: Vec<(String, String)>,
        identity: BTreeMap<String, serde_json::Value>,
        resume: bool,
    ) -> Result<PartSet, String> {
        let dir = partial_dir(path);
        let id = run_id(&identity);
        let mut metadata = metadata;
        metadata.push((RUN_ID_KEY.to_string(), id.clone()));
        let fresh = match std::fs::create_dir(&dir) {
            Ok(()) => true,
            Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => false,
            Err(e) => return Err(format!("cannot create {}: {e}", dir.display())),
        };
        if !fresh && !dir.is_dir() {
            return Err(format!(
                "{} exists and is not a directory; remove it or choose another output",
                dir.display()
            ));
        }
        let manifest_path = manifest_path(path);
        let lock = lock(&dir, &manifest_path)?;
        // Neither a manifest nor a file: a run killed between creating the
        // directory and writing its first manifest. Nothing was saved, so
        // the run starts afresh, with or without --resume (issue 38).
        let fresh = fresh || (!manifest_path.exists() && is_empty_dir(&dir));
        let mut set = PartSet {
            dir,
            manifest_path,
            staging: staging_path(path),
            schema,
            metadata,
            manifest: Manifest {
                run_id: id,
                identity,
                parts: BTreeMap::new(),
                writer_pid: std::process::id(),
            },
            fresh,
            wrote: false,
            finished: false,
            _lock: lock,
        };
        if fresh {
            set.save_manifest()?;
            return Ok(set);
        }
        if !resume {
            // Not ours to remove: keep the directory and what it holds.
            set.fresh = false;
            return Err(format!(
                "{} holds an interrupted run; continue it with --resume, or remove it to start afresh",
                set.dir.display()
            ));
        }
        set.verify()?;
        Ok(set)
    }

    /// `--resume`: checks identity, checksums and strays (see the module doc).
    fn verify(&mut self) -> Result<(), String> {
        let dir = self.dir.display().to_string();
        let mpath = self.manifest_path.clone();
        let text = std::fs::read_to_string(&mpath).map_err(|e| {
            format!("--resume: cannot read {}: {e}; the directory was not written by this version of cranesim, remove it to start afresh", mpath.display())
        })?;
        let found: Manifest = serde_json::from_str(&text).map_err(|e| {
            format!(
                "--resume: {} is corrupted ({e}); remove {dir} to start afresh",
                mpath.display()
            )
        })?;
        if found.identity != self.manifest.identity || found.run_id != self.manifest.run_id {
            return Err(format!(
                "--resume: {dir} belongs to a different run ({}); rerun with the original arguments, or remove it to start afresh",
                first_difference(&found.identity, &self.manifest.identity)
            ));
        }
        let mut parts = found.parts;
        // A staged file left by a kill while it was written: incomplete by construction.
        let _ = std::fs::remove_file(&self.staging);
        let mut partial = self.staging.clone().into_os_string();
        partial.push(".partial");
        let _ = std::fs::remove_file(PathBuf::from(partial));
        let entries = std::fs::read_dir(&self.dir).map_err(|e| format!("cannot list {dir}: {e}"))?;
        let mut names: Vec<String> = Vec::new();
        for e in entries {
            let e = e.map_err(|e| format!("cannot list {dir}: {e}"))?;
            names.push(e.file_name().to_string_lossy().into_owned());
        }
        names.sort();
        for name in &names {
            let path = self.dir.join(name);
            let stray = |why: &str| {
                format!(
                    "--resume: {} is not part of this run ({why}); remove it, then resume",
                    path.display()
                )
            };
            let Some((first, complete)) = parse_part_name(name) else {
                return Err(stray("not a file cranesim writes"));
            };
            let bytes =
                std::fs::read(&path).map_err(|e| format!("--resume: cannot read {}: {e}", path.display()))?;
            let listed = parts.values().find(|p| &p.file == name).cloned();
            match listed {
                Some(p) => {
                    if sha256_hex(&bytes) != p.sha256 {
                        return Err(format!(
                            "--resume: {} is corrupted: its SHA-256 differs from the one recorded when it was written; remove it (its cycles are simulated again), then resume",
                            path.display()
                        ));
                    }
                }
                None => {
                    let entry = self
                        .adoptable(&path, bytes, first, complete)
                        .map_err(|why| stray(&why))?;
                    parts.insert(first, entry);
                }
            }
        }
        // Listed parts whose file is gone are simply simulated again.
        parts.retain(|_, p| names.contains(&p.file));
        self.manifest.parts = parts;
        self.save_manifest()
    }

    /// A part not in the manifest, renamed into place just before a kill:
    /// its metadata must carry this run's id and the range its name says.
    fn adoptable(
        &self,
        path: &Path,
        bytes: Vec<u8>,
        first: u64,
        complete: bool,
    ) -> Result<PartEntry, String> {
        let sha = sha256_hex(&bytes);
        let b = ParquetRecordBatchReaderBuilder::try_new(bytes::Bytes::from(bytes))
            .map_err(|e| format!("not a readable Parquet file: {e}"))?;
        let kv: BTreeMap<String, String> = b
            .metadata()
            .file_metadata()
            .key_value_metadata()
            .map(|v| {
                v.iter()
                    .filter_map(|k| Some((k.key.clone(), k.value.clone()?)))
                    .collect()
            })
            .unwrap_or_default();
        if kv.get(RUN_ID_KEY) != Some(&self.manifest.run_id) {
            return Err("written by another run: its run id differs".into());
        }
        let range = kv.get(PART_KEY).cloned().unwrap_or_default();
        let end: u64 = range
            .split_whitespace()
            .next()
            .and_then(|r| r.split_once(".."))
            .filter(|(a, _)| a.parse() == Ok(first))
            .and_then(|(_, e)| e.parse().ok())
            .ok_or("its cycle range does not match its name")?;
        if range.ends_with("partial") == complete {
            return Err("its kind (part/partial) does not match its name".into());
        }
        let rows = b.metadata().file_metadata().num_rows() as u64;
        Ok(PartEntry {
            file: path.file_name().expect("a file").to_string_lossy().into_owned(),
            first,
            end,
            rows,
            sha256: sha,
            complete,
        })
    }

    fn save_manifest(&self) -> Result<(), String> {
        let path = &self.manifest_path;
        let mut tmp = path.clone().into_os_string();
        tmp.push(".tmp");
        let tmp = PathBuf::from(tmp);
        let text = serde_json::to_string_pretty(&self.manifest).expect("serialisable");
        std::fs::write(&tmp, text).map_err(|e| format!("cannot write {}: {e}", tmp.display()))?;
        std::fs::rename(&tmp, path)
            .map_err(|e| format!("cannot rename {} to {}: {e}", tmp.display(), path.display()))
    }

    /// What is on disk for the chunk starting at `first`.
    pub fn state(&self, first: u64) -> Result<ChunkState, String> {
        let Some(p) = self.manifest.parts.get(&first) else {
            return Ok(ChunkState::Absent);
        };
        if p.complete {
            return Ok(ChunkState::Done);
        }
        Ok(ChunkState::Partial(read_all(
            &self.dir.join(&p.file),
            &self.schema,
        )?))
    }

    /// The cycles finished in parts (complete and partial), for progress;
    /// a partial part holds `rows_per_cycle` rows of each of its cycles
    /// (one per model).
    pub fn cycles_done(&self, rows_per_cycle: u64) -> u64 {
        self.manifest
            .parts
            .values()
            .map(|p| {
                if p.complete {
                    p.end - p.first
                } else {
                    p.rows / rows_per_cycle.max(1)
                }
            })
            .sum()
    }

    /// Writes the chunk [first, end): a complete part, or (`complete =
    /// false`) the finished cycles of an interrupted chunk. Replaces what
    /// was there for the chunk. `batch` None writes an empty part.
    pub fn write(
        &mut self,
        first: u64,
        end: u64,
        batch: Option<&RecordBatch>,
        complete: bool,
    ) -> Result<(), String> {
        let name = part_name(first, complete);
        let staged = self.staging.clone();
        let mut meta = self.metadata.clone();
        let kind = if complete { "" } else { " partial" };
        meta.push((PART_KEY.to_string(), format!("{first}..{end}{kind}")));
        let path = self.dir.join(&name);
        write_file(&staged, &self.schema, &meta, batch.into_iter())
            .map_err(|e| format!("writing {}: {e}", path.display()))?;
        let bytes =
            std::fs::read(&staged).map_err(|e| format!("cannot read back {}: {e}", staged.display()))?;
        let path = self.dir.join(&name);
        std::fs::rename(&staged, &path).map_err(|e| format!("cannot rename to {}: {e}", path.display()))?;
        if let Some(old) = self.manifest.parts.get(&first) {
            if old.file != name {
                let old_path = self.dir.join(&old.file);
                std::fs::remove_file(&old_path)
                    .map_err(|e| format!("cannot remove {}: {e}", old_path.display()))?;
            }
        }
        self.manifest.parts.insert(
            first,
            PartEntry {
                file: name,
                first,
                end,
                rows: batch.map_or(0, |b| b.num_rows() as u64),
                sha256: sha256_hex(&bytes),
                complete,
            },
        );
        self.wrote = true;
        self.save_manifest()
    }

    /// Removes whatever is stored for the chunk starting at `first`.
    pub fn discard(&mut self, first: u64) -> Result<(), String> {
        if let Some(p) = self.manifest.parts.remove(&first) {
            let path = self.dir.join(&p.file);
            std::fs::remove_file(&path).map_err(|e| format!("cannot remove {}: {e}", path.display()))?;
            self.save_manifest()?;
        }
        Ok(())
    }

    /// The directory.
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    /// Streams all parts, in cycle order, into `path` and removes the directory.
    pub fn finish(mut self, path: &Path) -> Result<(), String> {
        if let Some(p) = self.manifest.parts.values().find(|p| !p.complete) {
            return Err(format!(
                "internal error: {} is still partial at the end of the run",
                self.dir.join(&p.file).display()
            ));
        }
        let mut out = ParquetFile::create(path, &self.schema, &self.metadata)?;
        for p in self.manifest.parts.values() {
            let part = self.dir.join(&p.file);
            let f = std::fs::File::open(&part).map_err(|e| format!("cannot open {}: {e}", part.display()))?;
            let reader = ParquetRecordBatchReaderBuilder::try_new(f)
                .and_then(|b| b.with_batch_size(8192).build())
                .map_err(|e| format!("{}: {e}", part.display()))?;
            for batch in reader {
                out.write(&batch.map_err(|e| format!("{}: {e}", part.display()))?)?;
            }
            out.flush()?;
        }
        out.finish()?;
        self.finished = true;
        std::fs::remove_dir_all(&self.dir)
            .map_err(|e| format!("cannot remove {}: {e}", self.dir.display()))?;
        std::fs::remove_file(&self.manifest_path)
            .map_err(|e| format!("cannot remove {}: {e}", self.manifest_path.display()))
    }
}

impl Drop for PartSet {
    /// A run that fails (or panics) before writing anything leaves no
    /// directory behind to block the rerun.
    fn drop(&mut self) {
        if self.fresh && !self.wrote && !self.finished {
            let _ = std::fs::remove_dir_all(&self.dir);
            let _ = std::fs::remove_file(&self.manifest_path);
        }
    }
}

/// All rows of a part, as one batch with `schema`.
fn read_all(path: &Path, schema: &SchemaRef) -> Result<RecordBatch, String> {
    let f = std::fs::File::open(path).map_err(|e| format!("cannot open {}: {e}", path.display()))?;
    let reader = ParquetRecordBatchReaderBuilder::try_new(f)
        .and_then(|b| b.build())
        .map_err(|e| format!("{}: {e}", path.display()))?;
    let mut batches = Vec::new();
    for b in reader {
        let b = b.map_err(|e| format!("{}: {e}", path.display()))?;
        batches.push(
            RecordBatch::try_new(schema.clone(), b.columns().to_vec())
                .map_err(|e| format!("{}: {e}", path.display()))?,
        );
    }
    arrow_select::concat::concat_batches(schema, &batches).map_err(|e| format!("{}: {e}", path.display()))
}

/// Writes `batches` to `path` via a temporary name and a rename.
pub fn write_file<'a>(
    path: &Path,
    schema: &SchemaRef,
    metadata: &[(String, String)],
    batches: impl Iterator<Item = &'a RecordBatch>,
) -> Result<(), String> {
    let mut out = ParquetFile::create(path, schema, metadata)?;
    for b in batches {
        out.write(b)?;
    }
    out.finish()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn schema() -> SchemaRef {
        std::sync::Arc::new(arrow_schema::Schema::new(vec![arrow_schema::Field::new(
            "cycle",
            arrow_schema::DataType::UInt64,
            false,
        )]))
    }

    #[test]
    fn a_run_that_fails_before_writing_leaves_nothing_to_block_the_rerun() {
        let d = std::env::temp_dir().join(format!("cranesim-parts-drop-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        let out = d.join("r.parquet");
        let set = PartSet::open(&out, schema(), vec![], BTreeMap::new(), false).unwrap();
        assert!(partial_dir(&out).is_dir() && manifest_path(&out).is_file());
        drop(set); // as when the run returns an error or unwinds from a panic
        assert!(!partial_dir(&out).exists() && !manifest_path(&out).exists());
        // Once a part is written the directory is kept for --resume.
        let mut set = PartSet::open(&out, schema(), vec![], BTreeMap::new(), false).unwrap();
        let batch = RecordBatch::try_new(
            schema(),
            vec![std::sync::Arc::new(arrow_array::UInt64Array::from(vec![0u64, 1]))],
        )
        .unwrap();
        set.write(0, 2, Some(&batch), true).unwrap();
        drop(set);
        assert!(partial_dir(&out).join(part_name(0, true)).is_file());
        let again = PartSet::open(&out, schema(), vec![], BTreeMap::new(), true).unwrap();
        assert!(matches!(again.state(0).unwrap(), ChunkState::Done));
        std::fs::remove_dir_all(&d).ok();
    }

    #[test]
    fn part_names_round_trip_and_strays_do_not_parse() {
        assert_eq!(parse_part_name(&part_name(256, true)), Some((256, true)));
        assert_eq!(parse_part_name(&part_name(0, false)), Some((0, false)));
        for stray in [
            "part-1.parquet",
            "part-000000000256.parquet.partial",
            "notes.txt",
            "part-00000000025x.parquet",
        ] {
            assert_eq!(parse_part_name(stray), None, "{stray}");
        }
    }
}
