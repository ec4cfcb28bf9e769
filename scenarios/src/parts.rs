//! Crash-safe incremental Parquet output.
//!
//! While a batch runs, each finished chunk of cycles is written as a complete
//! Parquet file `OUT.parts/part-<first cycle>.parquet` (written under a
//! temporary name, then renamed, so a part is either whole or absent). A run
//! that is killed leaves `OUT.parts/`, whose parts pyarrow, polars and
//! DuckDB read as one dataset (`OUT.parts/*.parquet`); `--resume` skips
//! the finished parts. When the batch completes, the parts are streamed into
//! `OUT` (via a temporary name and a rename; one row group per part, memory
//! bounded by one part) and the partial directory is removed.

use arrow_array::RecordBatch;
use arrow_schema::SchemaRef;
use engine::output::ParquetFile;
use parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder;
use std::path::{Path, PathBuf};

/// The partial-output directory of one output file.
pub struct PartSet {
    dir: PathBuf,
    schema: SchemaRef,
    metadata: Vec<(String, String)>,
}

const MANIFEST: &str = "manifest.json";

/// The partial directory belonging to output `path`: `OUT.parts/`.
pub fn partial_dir(path: &Path) -> PathBuf {
    let mut name = path.file_name().map(|n| n.to_os_string()).unwrap_or_default();
    name.push(".parts");
    path.with_file_name(name)
}

impl PartSet {
    /// Opens (creating, or with `resume` reusing) the partial directory of
    /// `path`. `manifest` identifies the run; resuming a different run is an error.
    pub fn open(
        path: &Path,
        schema: SchemaRef,
        metadata: Vec<(String, String)>,
        manifest: &str,
        resume: bool,
    ) -> Result<PartSet, String> {
        let dir = partial_dir(path);
        let manifest_path = dir.join(MANIFEST);
        if dir.exists() {
            if !resume {
                return Err(format!(
                    "{} holds an interrupted run; continue it with --resume, or remove it to start afresh",
                    dir.display()
                ));
            }
            let found = std::fs::read_to_string(&manifest_path)
                .map_err(|e| format!("--resume: cannot read {}: {e}", manifest_path.display()))?;
            if found != manifest {
                return Err(format!(
                    "--resume: {} belongs to a different run (scenario, seed, cycles, shard or settings differ); remove it or rerun with the original arguments",
                    dir.display()
                ));
            }
        } else {
            std::fs::create_dir_all(&dir).map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
            std::fs::write(&manifest_path, manifest)
                .map_err(|e| format!("cannot write {}: {e}", manifest_path.display()))?;
        }
        Ok(PartSet {
            dir,
            schema,
            metadata,
        })
    }

    fn part_path(&self, first_cycle: u64) -> PathBuf {
        self.dir.join(format!("part-{first_cycle:012}.parquet"))
    }

    /// Whether the part starting at `first_cycle` is already written.
    pub fn done(&self, first_cycle: u64) -> bool {
        self.part_path(first_cycle).exists()
    }

    /// Writes the part starting at `first_cycle` (an empty part when `batch` is None).
    pub fn write(&self, first_cycle: u64, batch: Option<&RecordBatch>) -> Result<(), String> {
        let path = self.part_path(first_cycle);
        write_file(&path, &self.schema, &self.metadata, batch.into_iter())
    }

    /// Streams all parts, in cycle order, into `path` and removes the directory.
    pub fn finish(self, path: &Path) -> Result<(), String> {
        let mut parts: Vec<PathBuf> = std::fs::read_dir(&self.dir)
            .map_err(|e| format!("cannot list {}: {e}", self.dir.display()))?
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| p.extension().is_some_and(|x| x == "parquet"))
            .collect();
        parts.sort();
        let mut out = ParquetFile::create(path, &self.schema, &self.metadata)?;
        for part in &parts {
            let f = std::fs::File::open(part).map_err(|e| format!("cannot open {}: {e}", part.display()))?;
            let reader = ParquetRecordBatchReaderBuilder::try_new(f)
                .and_then(|b| b.with_batch_size(8192).build())
                .map_err(|e| format!("{}: {e}", part.display()))?;
            for batch in reader {
                out.write(&batch.map_err(|e| format!("{}: {e}", part.display()))?)?;
            }
            out.flush()?;
        }
        out.finish()?;
        std::fs::remove_dir_all(&self.dir).map_err(|e| format!("cannot remove {}: {e}", self.dir.display()))
    }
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
