//! A results file of `cranesim run` read back: its rows (cycle, seed,
//! model, status, message), its parameter and metric columns with their
//! units, and its key-value metadata (scenario, version, seed, ...).
//!
//! Which columns are parameters and which are metrics is read from the
//! file metadata (`cranesim.parameters`, `cranesim.metrics`, JSON arrays);
//! a file that lost it (rewritten by another tool) has every other Float64
//! column taken as a metric.

use super::arrow_types::canonical_batch;
use arrow_array::{Array, Float64Array, RecordBatch, StringArray, UInt64Array};
use parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// One Float64 column: name (dotted path or metric name), unit (field
/// metadata `unit`, empty if absent), values (null as NaN).
#[derive(Clone, Debug, PartialEq)]
pub struct NumericColumn {
    /// Column name.
    pub name: String,
    /// Unit from the field metadata.
    pub unit: String,
    /// One value per row; null is NaN.
    pub values: Vec<f64>,
}

/// A results table and its metadata.
#[derive(Clone, Debug)]
pub struct ResultsFile {
    /// Where it was read from.
    pub path: PathBuf,
    /// The file's key-value metadata.
    pub metadata: BTreeMap<String, String>,
    /// `cycle` column (row index if absent).
    pub cycle: Vec<u64>,
    /// `model` column (empty strings if absent).
    pub model: Vec<String>,
    /// `status` column.
    pub status: Vec<String>,
    /// `message` column (None if absent or null).
    pub message: Vec<Option<String>>,
    /// The varied parameters (`cranesim.parameters`), in column order.
    pub parameters: Vec<NumericColumn>,
    /// The parameters fixed by `[set]` or `--set` (`cranesim.fixed`):
    /// constant columns.
    pub fixed: Vec<NumericColumn>,
    /// The metrics (`cranesim.metrics`), in column order; NaN in every row
    /// that is not `ok` (an `invalid` row's values stay in the file but
    /// are not analysed).
    pub metrics: Vec<NumericColumn>,
}

/// The columns every results file has; never metrics.
const ROW_COLUMNS: [&str; 7] = [
    "scenario",
    "cycle",
    "model",
    "seed",
    "status",
    "message",
    "undefined_metrics",
];

impl ResultsFile {
    /// Reads `path`; errors (missing file, not Parquet, no `status`
    /// column, a column of an unexpected type) are one line naming the file
    /// and the column.
    pub fn read(path: &Path) -> Result<ResultsFile, String> {
        let name = path.display();
        let f = std::fs::File::open(path).map_err(|e| format!("{name}: cannot open: {e}"))?;
        let builder = ParquetRecordBatchReaderBuilder::try_new(f)
            .map_err(|e| format!("{name}: not a readable Parquet file: {e}"))?;
        let metadata = key_values(&builder);
        let schema = builder.schema().clone();
        let reader = builder
            .build()
            .map_err(|e| format!("{name}: cannot read Parquet data: {e}"))?;
        let batches = reader
            .collect::<Result<Vec<RecordBatch>, _>>()
            .map_err(|e| format!("{name}: cannot read Parquet data: {e}"))?;
        let all = arrow_select::concat::concat_batches(&schema, &batches)
            .map_err(|e| format!("{name}: cannot read Parquet data: {e}"))?;
        let all = canonical_batch(all, &name.to_string())?;
        let listed = |key: &str| -> Result<Option<Vec<String>>, String> {
            metadata
                .get(key)
                .map(|v| {
                    serde_json::from_str(v)
                        .map_err(|e| format!("{name}: metadata `{key}` is not a JSON list of names: {e}"))
                })
                .transpose()
        };
        let param_names = listed("cranesim.parameters")?.unwrap_or_default();
        let fixed_names = listed("cranesim.fixed")?.unwrap_or_default();
        let metric_names = match listed("cranesim.metrics")? {
            Some(m) => m,
            None => schema
                .fields()
                .iter()
                .map(|f| f.name().clone())
                .filter(|n| {
                    !ROW_COLUMNS.contains(&n.as_str()) && !param_names.contains(n) && !fixed_names.contains(n)
                })
                .filter(|n| {
                    all.column_by_name(n)
                        .is_some_and(|c| c.as_any().is::<Float64Array>())
                })
                .collect(),
        };
        let status = strings(&all, "status", path)?
            .ok_or_else(|| format!("{name}: no `status` column; not a results file of `cranesim run`"))?;
        let n = all.num_rows();
        let numeric = |names: &[String]| -> Result<Vec<NumericColumn>, String> {
            names
                .iter()
                .map(|c| {
                    let col = all
                        .column_by_name(c)
                        .ok_or_else(|| format!("{name}: column `{c}` (listed in the metadata) is missing"))?;
                    let a = col.as_any().downcast_ref::<Float64Array>().ok_or_else(|| {
                        format!("{name}: column `{c}` is {}, expected Float64", col.data_type())
                    })?;
                    let unit = schema
                        .field_with_name(c)
                        .ok()
                        .and_then(|f| f.metadata().get("unit").cloned())
                        .unwrap_or_default();
                    Ok(NumericColumn {
                        name: c.clone(),
                        unit,
                        values: a.iter().map(|v| v.unwrap_or(f64::NAN)).collect(),
                    })
                })
                .collect()
        };
        let cycle = match all.column_by_name("cycle") {
            Some(c) => c
                .as_any()
                .downcast_ref::<UInt64Array>()
                .ok_or_else(|| format!("{name}: column `cycle` is {}, expected UInt64", c.data_type()))?
                .values()
                .to_vec(),
            None => (0..n as u64).collect(),
        };
        let status: Vec<String> = status.into_iter().map(Option::unwrap_or_default).collect();
        // An `invalid` row keeps its metrics in the file (issue 32: what
        // broke the physics is there to look at), but no statistic of the
        // analyses counts them: only ok rows' metrics are read.
        let mut metrics = numeric(&metric_names)?;
        for m in &mut metrics {
            for (v, s) in m.values.iter_mut().zip(&status) {
                if s != "ok" {
                    *v = f64::NAN;
                }
            }
        }
        Ok(ResultsFile {
            path: path.to_path_buf(),
            cycle,
            model: strings(&all, "model", path)?
                .map(|v| v.into_iter().map(Option::unwrap_or_default).collect())
                .unwrap_or_else(|| vec![String::new(); n]),
            status,
            message: strings(&all, "message", path)?.unwrap_or_else(|| vec![None; n]),
            parameters: numeric(&param_names)?,
            fixed: numeric(&fixed_names)?,
            metrics,
            metadata,
        })
    }

    /// The metadata entry `key` (`cranesim.` prefix included), if present.
    pub fn meta(&self, key: &str) -> Option<&str> {
        self.metadata.get(key).map(String::as_str)
    }

    /// The distinct values of the `model` column, in first-seen order.
    pub fn models(&self) -> Vec<String> {
        let mut seen: Vec<String> = Vec::new();
        for m in &self.model {
            if !seen.contains(m) {
                seen.push(m.clone());
            }
        }
        seen
    }

    /// The rows of model `model`.
    pub fn rows_of(&self, model: &str) -> Vec<usize> {
        (0..self.model.len())
            .filter(|&i| self.model[i] == model)
            .collect()
    }

    /// The name of the model(s) the file was run with: the metadata
    /// `cranesim.model`, else the distinct `model` values joined by `, `.
    pub fn model_label(&self) -> String {
        self.meta("cranesim.model")
            .map(str::to_string)
            .unwrap_or_else(|| self.models().join(", "))
    }
}

/// The Utf8 column `col` of `batch` (None if absent).
fn strings(batch: &RecordBatch, col: &str, path: &Path) -> Result<Option<Vec<Option<String>>>, String> {
    let Some(c) = batch.column_by_name(col) else {
        return Ok(None);
    };
    let a = c.as_any().downcast_ref::<StringArray>().ok_or_else(|| {
        format!(
            "{}: column `{col}` is {}, expected Utf8",
            path.display(),
            c.data_type()
        )
    })?;
    Ok(Some(a.iter().map(|v| v.map(str::to_string)).collect()))
}

/// The key-value metadata of the Parquet file `path` (its footer only).
pub fn file_metadata(path: &Path) -> Result<BTreeMap<String, String>, String> {
    let name = path.display();
    let f = std::fs::File::open(path).map_err(|e| format!("{name}: cannot open: {e}"))?;
    let builder = ParquetRecordBatchReaderBuilder::try_new(f)
        .map_err(|e| format!("{name}: not a readable Parquet file: {e}"))?;
    Ok(key_values(&builder))
}

/// The key-value metadata of an opened file.
fn key_values<T>(builder: &parquet::arrow::arrow_reader::ArrowReaderBuilder<T>) -> BTreeMap<String, String> {
    builder
        .metadata()
        .file_metadata()
        .key_value_metadata()
        .map(|kv| {
            kv.iter()
                .map(|e| (e.key.clone(), e.value.clone().unwrap_or_default()))
                .collect()
        })
        .unwrap_or_default()
}

/// Rows per value of the `status` column of `path`, reading that column
/// only (cheap for a file of 10^8 rows).
pub fn status_counts(path: &Path) -> Result<BTreeMap<String, u64>, String> {
    use parquet::arrow::ProjectionMask;
    let name = path.display();
    let f = std::fs::File::open(path).map_err(|e| format!("{name}: cannot open: {e}"))?;
    let builder = ParquetRecordBatchReaderBuilder::try_new(f)
        .map_err(|e| format!("{name}: not a readable Parquet file: {e}"))?;
    let index = builder
        .schema()
        .index_of("status")
        .map_err(|_| format!("{name}: no `status` column"))?;
    let mask = ProjectionMask::roots(builder.parquet_schema(), [index]);
    let reader = builder
        .with_projection(mask)
        .build()
        .map_err(|e| format!("{name}: cannot read Parquet data: {e}"))?;
    let mut counts = BTreeMap::new();
    for batch in reader {
        let batch = batch.map_err(|e| format!("{name}: cannot read Parquet data: {e}"))?;
        let batch = canonical_batch(batch, &name.to_string())?;
        for s in strings(&batch, "status", path)?.unwrap_or_default() {
            *counts.entry(s.unwrap_or_default()).or_default() += 1;
        }
    }
    Ok(counts)
}
