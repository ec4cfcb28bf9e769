//! Parquet output of recorded time series, readable as-is by pyarrow,
//! polars and DuckDB: a `t` column [s] and one Float64 column per channel,
//! each field's unit in its metadata (`unit`, `description`), the producer's
//! facts in the file's key-value metadata. Written to a temporary name and
//! renamed when complete, so a reader never sees a half-written file.
//!
//! The field metadata is seen only by Arrow readers (pyarrow); DuckDB's
//! `parquet_kv_metadata` and polars' `read_parquet_metadata` see the
//! file-level key-value entries alone. So every file also carries
//! [`COLUMNS_KEY`]: one JSON object, `{"column": {"unit": "Pa",
//! "description": "..."}, ...}`, for every column that has a unit or a
//! description (issue 36 item 5).

pub mod bode;

use crate::sim::recorder::Recording;
use arrow_array::{ArrayRef, Float64Array, RecordBatch};
use arrow_schema::{DataType, Field, Schema, SchemaRef};
use parquet::arrow::ArrowWriter;
use parquet::basic::Compression;
use parquet::file::metadata::KeyValue;
use parquet::file::properties::WriterProperties;
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// A Float64 field carrying its unit and description in the field metadata.
pub fn field_with_unit(name: &str, unit: &str, doc: &str, nullable: bool) -> Field {
    let meta = HashMap::from([
        ("unit".to_string(), unit.to_string()),
        ("description".to_string(), doc.to_string()),
    ]);
    Field::new(name, DataType::Float64, nullable).with_metadata(meta)
}

/// Writer properties with snappy compression and the given key-value metadata.
pub fn writer_properties(metadata: &[(String, String)]) -> WriterProperties {
    let kv = metadata
        .iter()
        .map(|(k, v)| KeyValue::new(k.clone(), v.clone()))
        .collect();
    WriterProperties::builder()
        .set_compression(Compression::SNAPPY)
        .set_key_value_metadata(Some(kv))
        .build()
}

/// The file-level key-value entry holding every column's unit and
/// description as one JSON object (column name → `{"unit", "description"}`).
pub const COLUMNS_KEY: &str = "cranesim.columns";

/// The [`COLUMNS_KEY`] value for `schema`: the `unit` and `description` of
/// each field's metadata, for the fields that have either.
pub fn columns_entry(schema: &Schema) -> String {
    let mut columns = serde_json::Map::new();
    for f in schema.fields() {
        let m = f.metadata();
        let mut entry = serde_json::Map::new();
        for key in ["unit", "description"] {
            if let Some(v) = m.get(key) {
                entry.insert(key.into(), v.clone().into());
            }
        }
        if !entry.is_empty() {
            columns.insert(f.name().clone(), entry.into());
        }
    }
    serde_json::Value::Object(columns).to_string()
}

/// A probe file in `dir` is created and removed: whether files can be
/// written there (`flag` and `what` name the output in the message).
fn probe_dir(dir: &Path, flag: &str, what: &Path) -> Result<(), String> {
    let probe = dir.join(format!(".cranesim-probe-{}", std::process::id()));
    std::fs::File::create(&probe).map_err(|e| format!("{flag}: cannot write {}: {e}", what.display()))?;
    std::fs::remove_file(&probe).ok();
    Ok(())
}

/// The directory `path` is created in (`.` for a bare file name).
fn parent_of(path: &Path) -> &Path {
    path.parent()
        .filter(|d| !d.as_os_str().is_empty())
        .unwrap_or(Path::new("."))
}

/// Checks, before any work, that the file `path` can be written: it is not
/// an existing directory, its parent is an existing directory (not a file),
/// and a file can be created there. `flag` names the option in messages
/// (`--out`).
pub fn check_output_file(path: &Path, flag: &str) -> Result<(), String> {
    if path.as_os_str().is_empty() {
        return Err(format!("{flag}: the file name is empty"));
    }
    if path.is_dir() {
        return Err(format!(
            "{flag}: {} is an existing directory; give a file name (e.g. {})",
            path.display(),
            path.join("out.parquet").display()
        ));
    }
    let dir = parent_of(path);
    if !dir.exists() {
        return Err(format!(
            "{flag}: directory {} of {} does not exist; create it first",
            dir.display(),
            path.display()
        ));
    }
    if !dir.is_dir() {
        return Err(format!(
            "{flag}: {} is a file, not a directory, so {} cannot be created in it",
            dir.display(),
            path.display()
        ));
    }
    probe_dir(dir, flag, path)
}

/// Checks, before any work, that `dir` can take output files: an existing
/// directory, or one that can be created in an existing parent directory
/// (it is created now); not a file; writable.
pub fn check_output_dir(dir: &Path, flag: &str) -> Result<(), String> {
    if dir.as_os_str().is_empty() {
        return Err(format!("{flag}: the directory name is empty"));
    }
    if dir.exists() && !dir.is_dir() {
        return Err(format!(
            "{flag}: {} is an existing file; give a directory (it is created if missing)",
            dir.display()
        ));
    }
    if !dir.exists() {
        let parent = parent_of(dir);
        if !parent.is_dir() {
            let why = if parent.exists() {
                "is a file, not a directory"
            } else {
                "does not exist"
            };
            return Err(format!(
                "{flag}: cannot create directory {}: its parent {} {why}",
                dir.display(),
                parent.display()
            ));
        }
        std::fs::create_dir(dir)
            .map_err(|e| format!("{flag}: cannot create directory {}: {e}", dir.display()))?;
    }
    probe_dir(dir, flag, dir)
}

/// The temporary name a file is written under before the final rename.
pub fn temporary_path(path: &Path) -> std::path::PathBuf {
    let mut name = path.file_name().map(|n| n.to_os_string()).unwrap_or_default();
    name.push(".partial");
    path.with_file_name(name)
}

/// The message of a failed write of `path` (under its temporary name `tmp`).
fn write_failed(path: &Path, tmp: &Path, e: impl std::fmt::Display) -> String {
    format!(
        "cannot write {} (temporary file {}): {e}",
        path.display(),
        tmp.display()
    )
}

/// A Parquet file being written under its temporary name; [`Self::finish`]
/// renames it into place. The key-value metadata goes both into the Parquet
/// footer and into the Arrow schema's metadata, so every reader finds it
/// (pyarrow shows the stored Arrow schema's metadata).
pub struct ParquetFile {
    writer: ArrowWriter<std::fs::File>,
    schema: SchemaRef,
    tmp: PathBuf,
    path: PathBuf,
}

impl ParquetFile {
    /// Starts `path` (written as [`temporary_path`] until finished).
    /// A [`COLUMNS_KEY`] entry in `metadata` is replaced by the one of `schema`.
    pub fn create(path: &Path, schema: &SchemaRef, metadata: &[(String, String)]) -> Result<Self, String> {
        let mut metadata: Vec<(String, String)> = metadata
            .iter()
            .filter(|(k, _)| k != COLUMNS_KEY)
            .cloned()
            .collect();
        metadata.push((COLUMNS_KEY.to_string(), columns_entry(schema)));
        let metadata = metadata.as_slice();
        let meta: HashMap<String, String> = metadata.iter().cloned().collect();
        let schema = Arc::new(schema.as_ref().clone().with_metadata(meta));
        let tmp = temporary_path(path);
        let file =
            std::fs::File::create(&tmp).map_err(|e| format!("cannot create {}: {e}", tmp.display()))?;
        let writer = ArrowWriter::try_new(file, schema.clone(), Some(writer_properties(metadata)))
            .map_err(|e| write_failed(path, &tmp, e))?;
        Ok(Self {
            writer,
            schema,
            tmp,
            path: path.to_path_buf(),
        })
    }

    /// The message of a write error, naming the file.
    fn failed(&self, e: impl std::fmt::Display) -> String {
        write_failed(&self.path, &self.tmp, e)
    }

    /// Appends the rows of `batch` (same fields as the schema).
    pub fn write(&mut self, batch: &RecordBatch) -> Result<(), String> {
        let batch = RecordBatch::try_new(self.schema.clone(), batch.columns().to_vec())
            .map_err(|e| self.failed(e))?;
        let result = self.writer.write(&batch);
        result.map_err(|e| self.failed(e))
    }

    /// Closes the current row group.
    pub fn flush(&mut self) -> Result<(), String> {
        let result = self.writer.flush();
        result.map_err(|e| self.failed(e))
    }

    /// Writes the footer and renames the file into place; on failure the
    /// temporary file is removed.
    pub fn finish(self) -> Result<(), String> {
        if let Err(e) = self.writer.close() {
            std::fs::remove_file(&self.tmp).ok();
            return Err(write_failed(&self.path, &self.tmp, e));
        }
        std::fs::rename(&self.tmp, &self.path)
            .map_err(|e| format!("cannot rename to {}: {e}", self.path.display()))
    }
}

/// Writes `recording` to `path` as Parquet (via a temporary file and rename).
pub fn write_recording(
    path: &Path,
    recording: &Recording,
    metadata: &[(String, String)],
) -> Result<(), String> {
    write_batch(path, &recording_batch(recording)?, metadata)
}

/// `recording` as one Arrow batch: `t` [s], then a Float64 column per
/// channel, each field carrying its unit and description.
pub fn recording_batch(recording: &Recording) -> Result<RecordBatch, String> {
    let mut columns = vec![(
        field_with_unit("t", "s", "simulated time", false),
        recording.time.as_slice(),
    )];
    for (info, col) in recording.channels.iter().zip(&recording.columns) {
        columns.push((
            field_with_unit(info.name, info.unit, info.doc, false),
            col.as_slice(),
        ));
    }
    columns_batch(&columns)
}

/// Equally long Float64 `columns` (field, values) as one Arrow batch.
pub fn columns_batch(columns: &[(Field, &[f64])]) -> Result<RecordBatch, String> {
    let fields: Vec<Field> = columns.iter().map(|(f, _)| f.clone()).collect();
    let arrays: Vec<ArrayRef> = columns
        .iter()
        .map(|(_, v)| Arc::new(Float64Array::from(v.to_vec())) as ArrayRef)
        .collect();
    let schema: SchemaRef = Arc::new(Schema::new(fields));
    RecordBatch::try_new(schema, arrays).map_err(|e| e.to_string())
}

/// Writes equally long Float64 `columns` (field, values) to `path` as one
/// Parquet row group (via a temporary file and rename).
pub fn write_columns(
    path: &Path,
    columns: &[(Field, &[f64])],
    metadata: &[(String, String)],
) -> Result<(), String> {
    write_batch(path, &columns_batch(columns)?, metadata)
}

/// Writes `batch` to `path` as one Parquet row group (via a temporary file
/// and rename).
fn write_batch(path: &Path, batch: &RecordBatch, metadata: &[(String, String)]) -> Result<(), String> {
    let mut file = ParquetFile::create(path, &batch.schema(), metadata)?;
    file.write(batch)?;
    file.finish()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::recorder::ChannelInfo;
    use parquet::file::reader::{FileReader, SerializedFileReader};

    #[test]
    fn round_trip_with_units() {
        let rec = Recording {
            channels: vec![ChannelInfo {
                name: "p2",
                unit: "Pa",
                doc: "piston pressure",
            }],
            time: vec![0.0, 0.5],
            columns: vec![vec![1.0e5, 2.0e5]],
        };
        let dir = std::env::temp_dir().join(format!("cranesim-out-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("ts.parquet");
        write_recording(&path, &rec, &[("cranesim.version".into(), "test".into())]).unwrap();
        let reader = SerializedFileReader::new(std::fs::File::open(&path).unwrap()).unwrap();
        let meta = reader.metadata();
        assert_eq!(meta.file_metadata().num_rows(), 2);
        let kv = meta.file_metadata().key_value_metadata().unwrap();
        assert!(kv.iter().any(|k| k.key == "cranesim.version"));
        let columns = kv.iter().find(|k| k.key == COLUMNS_KEY).unwrap();
        let columns: serde_json::Value = serde_json::from_str(columns.value.as_deref().unwrap()).unwrap();
        assert_eq!(columns["p2"]["unit"], "Pa");
        assert_eq!(columns["p2"]["description"], "piston pressure");
        assert_eq!(columns["t"]["unit"], "s");
        let arrow_meta = parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder::try_new(
            std::fs::File::open(&path).unwrap(),
        )
        .unwrap()
        .schema()
        .metadata()
        .clone();
        assert_eq!(
            arrow_meta.get("cranesim.version").map(String::as_str),
            Some("test")
        );
        let bytes = std::fs::File::open(&path).unwrap();
        let builder = parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder::try_new(bytes).unwrap();
        let f = builder.schema().field_with_name("p2").unwrap().clone();
        assert_eq!(f.metadata().get("unit").map(String::as_str), Some("Pa"));
        assert!(!temporary_path(&path).exists());
        std::fs::remove_dir_all(&dir).ok();
    }
}
