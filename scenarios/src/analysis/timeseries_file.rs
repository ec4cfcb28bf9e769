//! A time-series file of `cranesim run --timeseries` read back for plots:
//! which (cycle, model) pairs it recorded, and the channels of chosen ones.
//! The file is long (one row per sample: `cycle`, `model`, `t`, one column
//! per channel); only the rows of the chosen cycles are kept in memory.

use arrow_array::{Array, Float64Array, RecordBatch, StringArray, UInt64Array};
use parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder;
use std::collections::BTreeMap;
use std::path::Path;

/// The recorded samples of one cycle of one model.
#[derive(Clone, Debug, PartialEq)]
pub struct CycleSeries {
    /// Cycle index.
    pub cycle: u64,
    /// Model name.
    pub model: String,
    /// Sample times [s].
    pub t: Vec<f64>,
    /// Per channel of [`Timeseries::channels`], one value per sample (NaN: null).
    pub values: Vec<Vec<f64>>,
}

/// Chosen cycles of a time-series file.
#[derive(Clone, Debug, PartialEq)]
pub struct Timeseries {
    /// Channel (name, unit), in column order.
    pub channels: Vec<(String, String)>,
    /// The chosen cycles found, in the order asked.
    pub cycles: Vec<CycleSeries>,
}

type Reader = parquet::arrow::arrow_reader::ParquetRecordBatchReader;

fn open(path: &Path) -> Result<(ParquetRecordBatchReaderBuilder<std::fs::File>, String), String> {
    let name = path.display().to_string();
    let f = std::fs::File::open(path).map_err(|e| format!("--timeseries {name}: cannot open: {e}"))?;
    let b = ParquetRecordBatchReaderBuilder::try_new(f)
        .map_err(|e| format!("--timeseries {name}: not a readable Parquet file: {e}"))?;
    for c in ["cycle", "model", "t"] {
        if b.schema().index_of(c).is_err() {
            return Err(format!(
                "--timeseries {name}: no `{c}` column; not a time-series file of `cranesim run --timeseries`"
            ));
        }
    }
    Ok((b, name))
}

fn batches(reader: Reader, name: &str) -> impl Iterator<Item = Result<RecordBatch, String>> + '_ {
    reader.map(move |b| {
        let b = b.map_err(|e| format!("--timeseries {name}: cannot read Parquet data: {e}"))?;
        super::arrow_types::canonical_batch(b, &format!("--timeseries {name}"))
    })
}

fn column<'a, T: 'static>(b: &'a RecordBatch, c: &str, name: &str) -> Result<&'a T, String> {
    b.column_by_name(c)
        .and_then(|a| a.as_any().downcast_ref::<T>())
        .ok_or_else(|| format!("--timeseries {name}: column `{c}` has an unexpected type"))
}

/// The (cycle, model) pairs `path` recorded, in file order, reading only
/// those two columns.
pub fn recorded(path: &Path) -> Result<Vec<(u64, String)>, String> {
    use parquet::arrow::ProjectionMask;
    let (b, name) = open(path)?;
    let idx = ["cycle", "model"].map(|c| b.schema().index_of(c).expect("checked"));
    let mask = ProjectionMask::roots(b.parquet_schema(), idx);
    let reader = b
        .with_projection(mask)
        .build()
        .map_err(|e| format!("--timeseries {name}: {e}"))?;
    let mut seen: Vec<(u64, String)> = Vec::new();
    for batch in batches(reader, &name) {
        let batch = batch?;
        let (c, m) = (
            column::<UInt64Array>(&batch, "cycle", &name)?,
            column::<StringArray>(&batch, "model", &name)?,
        );
        for i in 0..batch.num_rows() {
            let key = (c.value(i), m.value(i));
            if seen.last().is_none_or(|(a, b)| (*a, b.as_str()) != key) {
                seen.push((key.0, key.1.to_string()));
            }
        }
    }
    seen.dedup();
    Ok(seen)
}

/// The channels of the `wanted` (cycle, model) pairs of `path`.
pub fn read(path: &Path, wanted: &[(u64, String)]) -> Result<Timeseries, String> {
    let (b, name) = open(path)?;
    let schema = b.schema().clone();
    let channels: Vec<(String, String)> = schema
        .fields()
        .iter()
        .filter(|f| !["cycle", "model", "t"].contains(&f.name().as_str()))
        .filter(|f| f.data_type() == &arrow_schema::DataType::Float64)
        .map(|f| {
            (
                f.name().clone(),
                f.metadata().get("unit").cloned().unwrap_or_default(),
            )
        })
        .collect();
    let mut found: BTreeMap<(u64, String), CycleSeries> = BTreeMap::new();
    let wanted_set: std::collections::HashSet<(u64, String)> = wanted.iter().cloned().collect();
    let reader = b.build().map_err(|e| format!("--timeseries {name}: {e}"))?;
    for batch in batches(reader, &name) {
        let batch = batch?;
        let (c, m, t) = (
            column::<UInt64Array>(&batch, "cycle", &name)?,
            column::<StringArray>(&batch, "model", &name)?,
            column::<Float64Array>(&batch, "t", &name)?,
        );
        let cols: Vec<&Float64Array> = channels
            .iter()
            .map(|(ch, _)| column::<Float64Array>(&batch, ch, &name))
            .collect::<Result<_, _>>()?;
        for i in 0..batch.num_rows() {
            let key = (c.value(i), m.value(i).to_string());
            if !wanted_set.contains(&key) {
                continue;
            }
            let s = found.entry(key.clone()).or_insert_with(|| CycleSeries {
                cycle: key.0,
                model: key.1,
                t: Vec::new(),
                values: vec![Vec::new(); channels.len()],
            });
            s.t.push(t.value(i));
            for (k, a) in cols.iter().enumerate() {
                s.values[k].push(if a.is_null(i) { f64::NAN } else { a.value(i) });
            }
        }
    }
    Ok(Timeseries {
        channels,
        cycles: wanted.iter().filter_map(|k| found.remove(k)).collect(),
    })
}

/// One channel of one model over every recorded cycle, on the time grid
/// of the longest cycle: `values[c][s]` is cycle `cycles[c]` at `times[s]`
/// (NaN where that cycle has no sample: it stopped early, or null).
#[derive(Clone, Debug, PartialEq)]
pub struct ChannelMatrix {
    /// Cycle indices, ascending.
    pub cycles: Vec<u64>,
    /// Sample times [s] of the longest cycle.
    pub times: Vec<f64>,
    /// Per cycle, per sample.
    pub values: Vec<Vec<f64>>,
    /// The channel's unit.
    pub unit: String,
}

/// Reads `channel` of `model` from `path` as a [`ChannelMatrix`] (the
/// k-th sample of every cycle is taken at the same time: the recorder
/// samples every cycle on the same interval from t = 0).
pub fn read_channel(path: &Path, channel: &str, model: &str) -> Result<ChannelMatrix, String> {
    use parquet::arrow::ProjectionMask;
    let (b, name) = open(path)?;
    let field = b
        .schema()
        .field_with_name(channel)
        .map_err(|_| format!("--timeseries {name}: no channel `{channel}`"))?
        .clone();
    let idx = ["cycle", "model", "t", channel].map(|c| b.schema().index_of(c).expect("checked"));
    let mask = ProjectionMask::roots(b.parquet_schema(), idx);
    let reader = b
        .with_projection(mask)
        .build()
        .map_err(|e| format!("--timeseries {name}: {e}"))?;
    let mut by_cycle: BTreeMap<u64, (Vec<f64>, Vec<f64>)> = BTreeMap::new();
    for batch in batches(reader, &name) {
        let batch = batch?;
        let (c, m, t, v) = (
            column::<UInt64Array>(&batch, "cycle", &name)?,
            column::<StringArray>(&batch, "model", &name)?,
            column::<Float64Array>(&batch, "t", &name)?,
            column::<Float64Array>(&batch, channel, &name)?,
        );
        for i in 0..batch.num_rows() {
            if m.value(i) != model {
                continue;
            }
            let e = by_cycle.entry(c.value(i)).or_default();
            e.0.push(t.value(i));
            e.1.push(if v.is_null(i) { f64::NAN } else { v.value(i) });
        }
    }
    let times = by_cycle
        .values()
        .max_by_key(|(t, _)| t.len())
        .map(|(t, _)| t.clone())
        .unwrap_or_default();
    let cycles: Vec<u64> = by_cycle.keys().copied().collect();
    let values = by_cycle
        .into_values()
        .map(|(_, mut v)| {
            v.resize(times.len(), f64::NAN);
            v
        })
        .collect();
    Ok(ChannelMatrix {
        cycles,
        times,
        values,
        unit: field.metadata().get("unit").cloned().unwrap_or_default(),
    })
}
