//! Parquet output of recorded time series, readable as-is by pyarrow,
//! polars and DuckDB: a `t` column [s] and one Float64 column per channel,
//! each field's unit in its metadata (`unit`, `description`), the producer's
//! facts in the file's key-value metadata. Written to a temporary name and
//! renamed when complete, so a reader never sees a half-written file.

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

/// The temporary name a file is written under before the final rename.
pub fn temporary_path(path: &Path) -> std::path::PathBuf {
    let mut name = path.file_name().map(|n| n.to_os_string()).unwrap_or_default();
    name.push(".partial");
    path.with_file_name(name)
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
    pub fn create(path: &Path, schema: &SchemaRef, metadata: &[(String, String)]) -> Result<Self, String> {
        let meta: HashMap<String, String> = metadata.iter().cloned().collect();
        let schema = Arc::new(schema.as_ref().clone().with_metadata(meta));
        let tmp = temporary_path(path);
        let file =
            std::fs::File::create(&tmp).map_err(|e| format!("cannot create {}: {e}", tmp.display()))?;
        let writer = ArrowWriter::try_new(file, schema.clone(), Some(writer_properties(metadata)))
            .map_err(|e| format!("cannot write {}: {e}", tmp.display()))?;
        Ok(Self {
            writer,
            schema,
            tmp,
            path: path.to_path_buf(),
        })
    }

    /// Appends the rows of `batch` (same fields as the schema).
    pub fn write(&mut self, batch: &RecordBatch) -> Result<(), String> {
        let batch = RecordBatch::try_new(self.schema.clone(), batch.columns().to_vec())
            .map_err(|e| format!("{}: {e}", self.tmp.display()))?;
        self.writer.write(&batch).map_err(|e| self.write_error(e))
    }

    /// A write error naming the file (a full disk says which file did not fit).
    fn write_error(&self, e: impl std::fmt::Display) -> String {
        format!("cannot write {}: {e}", self.tmp.display())
    }

    /// Closes the current row group.
    pub fn flush(&mut self) -> Result<(), String> {
        self.writer.flush().map_err(|e| self.write_error(e))
    }

    /// Writes the footer and renames the file into place.
    pub fn finish(self) -> Result<(), String> {
        let tmp = self.tmp.clone();
        self.writer
            .close()
            .map_err(|e| format!("cannot write {}: {e}", tmp.display()))?;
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
    let mut fields = vec![field_with_unit("t", "s", "simulated time", false)];
    let mut arrays: Vec<ArrayRef> = vec![Arc::new(Float64Array::from(recording.time.clone()))];
    for (info, col) in recording.channels.iter().zip(&recording.columns) {
        fields.push(field_with_unit(info.name, info.unit, info.doc, false));
        arrays.push(Arc::new(Float64Array::from(col.clone())));
    }
    let schema: SchemaRef = Arc::new(Schema::new(fields));
    let batch = RecordBatch::try_new(schema.clone(), arrays).map_err(|e| e.to_string())?;
    let mut file = ParquetFile::create(path, &schema, metadata)?;
    file.write(&batch)?;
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
