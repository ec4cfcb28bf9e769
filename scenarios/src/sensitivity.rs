//! `cranesim sensitivity`: the Sobol' indices of every metric of a scenario
//! to its varied parameters (issue 13 item 3).
//!
//! The scenario's `[vary]` distributions are the inputs: a Saltelli design
//! of N base samples ([`engine::sensitivity::design`], N (k + 2) rows) is
//! drawn in the unit hypercube from a Sobol' sequence scrambled with the
//! scenario's seed, and each coordinate is mapped through its parameter's
//! inverse CDF ([`Distribution::quantile`]). The plan then runs that design
//! as its cycles on the ordinary batch runner (parallel, deterministic,
//! failures recorded), and the indices are estimated from the results file
//! per model and metric, with bootstrap intervals.
//!
//! Inputs are assumed independent (the scenario draws them so): Sobol'
//! indices of dependent inputs need other estimators.

use crate::analysis::results_file::ResultsFile;
use crate::distribution::Distribution;
use crate::scenario::Plan;
use arrow_array::{Array, ArrayRef, Float64Array, RecordBatch, StringArray, UInt64Array};
use arrow_schema::{DataType, Field, Schema};
use engine::output::{field_with_unit, ParquetFile};
use engine::sensitivity::{design, rows_per_sample, sobol_indices, sobol_sequence::MAX_DIMENSIONS};
use std::path::Path;
use std::sync::Arc;

/// Most inputs: the design uses a 2k-dimensional Sobol' sequence.
pub const MAX_INPUTS: usize = MAX_DIMENSIONS / 2;

/// Stream of the bootstrap resamples, apart from the design's.
const BOOTSTRAP_STREAM: u64 = 0x5a17_e111;

/// Sets the plan's cycles to the Saltelli design of `base_samples` base
/// samples for its varied parameters. Errors: nothing varied, too many
/// inputs, fewer than 2 base samples.
pub fn use_saltelli_design(plan: &mut Plan, base_samples: u64) -> Result<(), String> {
    let k = plan.varied.len();
    if k == 0 {
        return Err(
            "the scenario varies no parameter; a sensitivity study needs at least one [vary] entry".into(),
        );
    }
    if k > MAX_INPUTS {
        return Err(format!(
            "the scenario varies {k} parameters; a Sobol' analysis here takes at most {MAX_INPUTS} (screen them first)"
        ));
    }
    if base_samples < 2 {
        return Err(format!(
            "--base-samples {base_samples}: at least 2 (a power of two, e.g. 512)"
        ));
    }
    let rows = base_samples
        .checked_mul(rows_per_sample(k) as u64)
        .filter(|r| *r <= crate::limits::MAX_CYCLES_PER_RUN)
        .ok_or_else(|| {
            format!(
                "--base-samples {base_samples}: {base_samples} x {} evaluations is more than one run takes ({})",
                rows_per_sample(k),
                crate::limits::MAX_CYCLES_PER_RUN
            )
        })?;
    crate::limits::check_design(rows, k, &format!("--base-samples {base_samples}"))?;
    let unit = design(k, base_samples as usize, plan.scenario.seed);
    let mapped: Vec<Vec<f64>> = unit
        .iter()
        .map(|u| {
            plan.varied
                .iter()
                .zip(u)
                .map(|((_, d, e), &x): (&(String, Distribution, _), &f64)| {
                    d.quantile(x, e.info.min, e.info.max)
                })
                .collect()
        })
        .collect();
    plan.design = Some(Arc::new(mapped));
    plan.cycles = rows;
    Ok(())
}

/// One metric's indices to one parameter.
#[derive(Clone, Debug, PartialEq)]
pub struct IndexRow {
    /// Model name.
    pub model: String,
    /// Metric name.
    pub metric: String,
    /// Parameter path.
    pub parameter: String,
    /// First-order index and its 95 % interval.
    pub s1: (f64, f64, f64),
    /// Total index and its 95 % interval.
    pub st: (f64, f64, f64),
    /// Base samples used (all their rows ok).
    pub used: u64,
}

/// Per model and metric of `file`, the metric over the design's cycles in
/// cycle order (NaN where a cycle is not ok).
fn design_outputs(
    file: &ResultsFile,
) -> Vec<(String, &crate::analysis::results_file::NumericColumn, Vec<f64>)> {
    let mut out = Vec::new();
    for model in file.models() {
        let mut rows = file.rows_of(&model);
        rows.sort_by_key(|&i| file.cycle[i]);
        for m in &file.metrics {
            let y = rows
                .iter()
                .map(|&i| {
                    if file.status[i] == "ok" {
                        m.values[i]
                    } else {
                        f64::NAN
                    }
                })
                .collect();
            out.push((model.clone(), m, y));
        }
    }
    out
}

/// The indices of every model and metric of `file`, the results of a
/// Saltelli design with `parameters` as inputs (rows in cycle order per
/// model). A metric without variance, or with fewer than 2 usable base
/// samples, has no rows.
pub fn indices(file: &ResultsFile, resamples: usize, seed: u64) -> Vec<IndexRow> {
    let k = file.parameters.len();
    let mut out = Vec::new();
    for (model, m, y) in design_outputs(file) {
        let Some(r) = sobol_indices(&y, k, resamples, seed ^ BOOTSTRAP_STREAM) else {
            continue;
        };
        for (i, p) in file.parameters.iter().enumerate() {
            let (f, t) = (r.first[i], r.total[i]);
            out.push(IndexRow {
                model: model.clone(),
                metric: m.name.clone(),
                parameter: p.name.clone(),
                s1: (f.value, f.low(), f.high()),
                st: (t.value, t.low(), t.high()),
                used: r.used as u64,
            });
        }
    }
    out
}

/// Writes `rows` as the indices file (one row per model, metric and
/// parameter) with `metadata`.
pub fn write_indices(path: &Path, rows: &[IndexRow], metadata: &[(String, String)]) -> Result<(), String> {
    let text = |n: &str, doc: &str| {
        Field::new(n, DataType::Utf8, false)
            .with_metadata([("doc".to_string(), doc.to_string())].into_iter().collect())
    };
    let index = |n: &str, doc: &str| field_with_unit(n, "-", doc, false);
    let schema = Arc::new(Schema::new(vec![
        text("model", "model name"),
        text("metric", "metric name"),
        text("parameter", "varied parameter (dotted path)"),
        index("S1", "first-order Sobol' index (Saltelli et al. 2010)"),
        index("S1_low", "lower end of the 95 % bootstrap interval of S1"),
        index("S1_high", "upper end of the 95 % bootstrap interval of S1"),
        index("ST", "total Sobol' index (Jansen 1999)"),
        index("ST_low", "lower end of the 95 % bootstrap interval of ST"),
        index("ST_high", "upper end of the 95 % bootstrap interval of ST"),
        Field::new("base_samples_used", DataType::UInt64, false),
    ]));
    let strings = |f: fn(&IndexRow) -> &str| -> ArrayRef {
        Arc::new(StringArray::from(rows.iter().map(f).collect::<Vec<_>>()))
    };
    let floats = |f: fn(&IndexRow) -> f64| -> ArrayRef {
        Arc::new(Float64Array::from(rows.iter().map(f).collect::<Vec<_>>()))
    };
    let cols: Vec<ArrayRef> = vec![
        strings(|r| &r.model),
        strings(|r| &r.metric),
        strings(|r| &r.parameter),
        floats(|r| r.s1.0),
        floats(|r| r.s1.1),
        floats(|r| r.s1.2),
        floats(|r| r.st.0),
        floats(|r| r.st.1),
        floats(|r| r.st.2),
        Arc::new(UInt64Array::from(rows.iter().map(|r| r.used).collect::<Vec<_>>())),
    ];
    let batch = RecordBatch::try_new(schema.clone(), cols).map_err(|e| e.to_string())?;
    let mut f = ParquetFile::create(path, &schema, metadata)?;
    f.write(&batch)?;
    f.finish()
}

/// The indices file read back (for `cranesim report --sobol`).
pub fn read_indices(path: &Path) -> Result<Vec<IndexRow>, String> {
    let name = path.display();
    let f = std::fs::File::open(path).map_err(|e| format!("--sobol {name}: cannot open: {e}"))?;
    let reader = parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder::try_new(f)
        .and_then(|b| b.build())
        .map_err(|e| format!("--sobol {name}: not a readable Parquet file: {e}"))?;
    let mut out = Vec::new();
    for batch in reader {
        let b = batch.map_err(|e| format!("--sobol {name}: {e}"))?;
        let b = crate::analysis::arrow_types::canonical_batch(b, &format!("--sobol {name}"))?;
        let col = |c: &str| {
            b.column_by_name(c).ok_or_else(|| {
                format!("--sobol {name}: no `{c}` column; not an indices file of `cranesim sensitivity`")
            })
        };
        let s = |c: &str| -> Result<StringArray, String> {
            col(c)?
                .as_any()
                .downcast_ref::<StringArray>()
                .cloned()
                .ok_or_else(|| format!("--sobol {name}: column `{c}` is not text"))
        };
        let x = |c: &str| -> Result<Float64Array, String> {
            col(c)?
                .as_any()
                .downcast_ref::<Float64Array>()
                .cloned()
                .ok_or_else(|| format!("--sobol {name}: column `{c}` is not Float64"))
        };
        let (model, metric, parameter) = (s("model")?, s("metric")?, s("parameter")?);
        let v: Vec<Float64Array> = ["S1", "S1_low", "S1_high", "ST", "ST_low", "ST_high"]
            .iter()
            .map(|c| x(c))
            .collect::<Result<_, _>>()?;
        let used = col("base_samples_used")?
            .as_any()
            .downcast_ref::<UInt64Array>()
            .cloned()
            .ok_or_else(|| format!("--sobol {name}: column `base_samples_used` is not UInt64"))?;
        for i in 0..b.num_rows() {
            out.push(IndexRow {
                model: model.value(i).to_string(),
                metric: metric.value(i).to_string(),
                parameter: parameter.value(i).to_string(),
                s1: (v[0].value(i), v[1].value(i), v[2].value(i)),
                st: (v[3].value(i), v[4].value(i), v[5].value(i)),
                used: used.value(i),
            });
        }
    }
    Ok(out)
}

/// One channel's indices at one time: (time [s], the indices per
/// parameter), or no indices where the channel has no spread there.
#[derive(Clone, Debug, PartialEq)]
pub struct ChannelIndices {
    /// Model name.
    pub model: String,
    /// Channel name.
    pub channel: String,
    /// Sample times [s].
    pub times: Vec<f64>,
    /// Parameter paths.
    pub parameters: Vec<String>,
    /// Per time sample: per parameter (S1, ST), or None.
    pub at: Vec<Option<Vec<(engine::sensitivity::Estimate, engine::sensitivity::Estimate)>>>,
    /// Base samples used per time sample.
    pub used: Vec<u64>,
}

/// Relative noise floor of the time-resolved indices: where a channel's
/// standard deviation over the design is below this fraction of its
/// largest over the cycle, its variance is numerical noise (e.g. every
/// cycle starts from the same state) and no index is reported.
pub const TIME_RESOLVED_FLOOR: f64 = 1e-4;

/// Time-resolved Sobol' indices of `channel` (issue 13 item 3): at each
/// sample time the indices of the channel's value over the design's
/// cycles (`matrix.values`, cycle c of the design in row c).
pub fn channel_indices(
    model: &str,
    channel: &str,
    matrix: &crate::analysis::timeseries_file::ChannelMatrix,
    parameters: &[String],
    rows: u64,
    resamples: usize,
    seed: u64,
) -> Result<ChannelIndices, String> {
    let expect: Vec<u64> = (0..rows).collect();
    if matrix.cycles != expect {
        return Err(format!(
            "the time series of `{channel}` ({model}) holds {} of the design's {rows} cycles; time-resolved indices need every cycle recorded",
            matrix.cycles.len()
        ));
    }
    let k = parameters.len();
    let sd_at = |s: usize| {
        let v: Vec<f64> = matrix
            .values
            .iter()
            .map(|c| c[s])
            .filter(|x| x.is_finite())
            .collect();
        let m = v.iter().sum::<f64>() / v.len().max(1) as f64;
        (v.iter().map(|x| (x - m).powi(2)).sum::<f64>() / v.len().max(1) as f64).sqrt()
    };
    let sds: Vec<f64> = (0..matrix.times.len()).map(sd_at).collect();
    let top = sds.iter().cloned().fold(0.0, f64::max);
    let mut at = Vec::with_capacity(matrix.times.len());
    let mut used = Vec::with_capacity(matrix.times.len());
    for (s, sd) in sds.iter().enumerate() {
        let y: Vec<f64> = matrix.values.iter().map(|c| c[s]).collect();
        let r = (*sd > TIME_RESOLVED_FLOOR * top)
            .then(|| sobol_indices(&y, k, resamples, seed ^ BOOTSTRAP_STREAM))
            .flatten();
        used.push(r.as_ref().map_or(0, |r| r.used as u64));
        at.push(r.map(|r| r.first.into_iter().zip(r.total).collect()));
    }
    Ok(ChannelIndices {
        model: model.to_string(),
        channel: channel.to_string(),
        times: matrix.times.clone(),
        parameters: parameters.to_vec(),
        at,
        used,
    })
}

/// Writes time-resolved indices: one row per model, channel, time and
/// parameter (null indices where the channel has no spread).
pub fn write_channel_indices(
    path: &Path,
    all: &[ChannelIndices],
    metadata: &[(String, String)],
) -> Result<(), String> {
    let text = |n: &str| Field::new(n, DataType::Utf8, false);
    let index = |n: &str, doc: &str| field_with_unit(n, "-", doc, true);
    let schema = Arc::new(Schema::new(vec![
        text("model"),
        text("channel"),
        field_with_unit("t", "s", "sample time", false),
        text("parameter"),
        index("S1", "first-order Sobol' index of the channel at t"),
        index("S1_low", "lower end of the 95 % bootstrap interval of S1"),
        index("S1_high", "upper end of the 95 % bootstrap interval of S1"),
        index("ST", "total Sobol' index of the channel at t"),
        index("ST_low", "lower end of the 95 % bootstrap interval of ST"),
        index("ST_high", "upper end of the 95 % bootstrap interval of ST"),
        Field::new("base_samples_used", DataType::UInt64, false),
    ]));
    let mut f = ParquetFile::create(path, &schema, metadata)?;
    for c in all {
        let (mut model, mut channel, mut t, mut parameter) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
        let mut v: [Vec<Option<f64>>; 6] = Default::default();
        let mut used = Vec::new();
        for (s, time) in c.times.iter().enumerate() {
            for (i, p) in c.parameters.iter().enumerate() {
                model.push(c.model.as_str());
                channel.push(c.channel.as_str());
                t.push(*time);
                parameter.push(p.as_str());
                used.push(c.used[s]);
                let e = c.at[s].as_ref().map(|x| x[i]);
                let vals = e.map(|(a, b)| [a.value, a.low(), a.high(), b.value, b.low(), b.high()]);
                for (j, col) in v.iter_mut().enumerate() {
                    col.push(vals.map(|x| x[j]));
                }
            }
        }
        let mut cols: Vec<ArrayRef> = vec![
            Arc::new(StringArray::from(model)),
            Arc::new(StringArray::from(channel)),
            Arc::new(Float64Array::from(t)),
            Arc::new(StringArray::from(parameter)),
        ];
        cols.extend(v.into_iter().map(|x| Arc::new(Float64Array::from(x)) as ArrayRef));
        cols.push(Arc::new(UInt64Array::from(used)));
        f.write(&RecordBatch::try_new(schema.clone(), cols).map_err(|e| e.to_string())?)?;
    }
    f.finish()
}

/// One row of a time-resolved indices file.
#[derive(Clone, Debug, PartialEq)]
pub struct ChannelIndexRow {
    /// Model name.
    pub model: String,
    /// Channel name.
    pub channel: String,
    /// Sample time [s].
    pub t: f64,
    /// Parameter path.
    pub parameter: String,
    /// First-order index (NaN: none at this time).
    pub s1: f64,
    /// Total index (NaN: none at this time).
    pub st: f64,
}

/// The time-resolved indices file read back (for `cranesim report
/// --sobol-channels`).
pub fn read_channel_indices(path: &Path) -> Result<Vec<ChannelIndexRow>, String> {
    let name = path.display();
    let f = std::fs::File::open(path).map_err(|e| format!("--sobol-channels {name}: cannot open: {e}"))?;
    let reader = parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder::try_new(f)
        .and_then(|b| b.build())
        .map_err(|e| format!("--sobol-channels {name}: not a readable Parquet file: {e}"))?;
    let mut out = Vec::new();
    for batch in reader {
        let b = batch.map_err(|e| format!("--sobol-channels {name}: {e}"))?;
        let b = crate::analysis::arrow_types::canonical_batch(b, &format!("--sobol-channels {name}"))?;
        let missing = |c: &str| {
            format!("--sobol-channels {name}: no `{c}` column of the right type; not a file of `cranesim sensitivity --channel`")
        };
        let text = |c: &str| {
            b.column_by_name(c)
                .and_then(|a| a.as_any().downcast_ref::<StringArray>().cloned())
                .ok_or_else(|| missing(c))
        };
        let num = |c: &str| {
            b.column_by_name(c)
                .and_then(|a| a.as_any().downcast_ref::<Float64Array>().cloned())
                .ok_or_else(|| missing(c))
        };
        let (model, channel, parameter) = (text("model")?, text("channel")?, text("parameter")?);
        let (t, s1, st) = (num("t")?, num("S1")?, num("ST")?);
        let get = |a: &Float64Array, i: usize| if a.is_null(i) { f64::NAN } else { a.value(i) };
        for i in 0..b.num_rows() {
            out.push(ChannelIndexRow {
                model: model.value(i).to_string(),
                channel: channel.value(i).to_string(),
                t: t.value(i),
                parameter: parameter.value(i).to_string(),
                s1: get(&s1, i),
                st: get(&st, i),
            });
        }
    }
    Ok(out)
}

/// Sets the plan's cycles to a Morris design of `trajectories`
/// trajectories on `levels` levels; returns the design in the unit
/// hypercube. Level j of p maps to its parameter's quantile at
/// (j + 1/2)/p, the centre of p equiprobable bins, so unbounded
/// distributions stay finite (SALib maps the grid's 0 and 1 to the bounds
/// of a uniform instead).
pub fn use_morris_design(plan: &mut Plan, trajectories: u64, levels: usize) -> Result<Vec<Vec<f64>>, String> {
    let k = plan.varied.len();
    if k == 0 {
        return Err(
            "the scenario varies no parameter; a sensitivity study needs at least one [vary] entry".into(),
        );
    }
    if levels < 2 || !levels.is_multiple_of(2) || levels > 100 {
        return Err(format!(
            "--levels {levels}: an even number from 2 to 100 (default 4)"
        ));
    }
    if trajectories < 2 {
        return Err(format!("--trajectories {trajectories}: at least 2 (default 20)"));
    }
    let rows = trajectories
        .checked_mul(k as u64 + 1)
        .filter(|r| *r <= crate::limits::MAX_CYCLES_PER_RUN)
        .ok_or_else(|| format!("--trajectories {trajectories}: more evaluations than one run takes"))?;
    crate::limits::check_design(rows, k, &format!("--trajectories {trajectories}"))?;
    let unit =
        engine::sensitivity::morris::morris_design(k, trajectories as usize, levels, plan.scenario.seed);
    let p = levels as f64;
    let mapped = unit
        .iter()
        .map(|u| {
            plan.varied
                .iter()
                .zip(u)
                .map(|((_, d, e), &x)| d.quantile((x * (p - 1.0) + 0.5) / p, e.info.min, e.info.max))
                .collect()
        })
        .collect();
    plan.design = Some(Arc::new(mapped));
    plan.cycles = rows;
    Ok(unit)
}

/// One metric's screening measures for one parameter.
#[derive(Clone, Debug, PartialEq)]
pub struct MorrisRow {
    /// Model name.
    pub model: String,
    /// Metric name.
    pub metric: String,
    /// Parameter path.
    pub parameter: String,
    /// The measures (in the metric's unit per unit of the grid).
    pub measures: engine::sensitivity::morris::Screening,
    /// Trajectories used.
    pub used: u64,
}

/// The Morris measures of every model and metric of `file`, the results of
/// the design `unit` (rows in cycle order per model).
pub fn morris_rows(file: &ResultsFile, unit: &[Vec<f64>], resamples: usize, seed: u64) -> Vec<MorrisRow> {
    let k = file.parameters.len();
    let mut out = Vec::new();
    for (model, m, y) in design_outputs(file) {
        let Some((ms, used)) =
            engine::sensitivity::morris::morris_measures(unit, &y, k, resamples, seed ^ BOOTSTRAP_STREAM)
        else {
            continue;
        };
        for (p, measures) in file.parameters.iter().zip(ms) {
            out.push(MorrisRow {
                model: model.clone(),
                metric: m.name.clone(),
                parameter: p.name.clone(),
                measures,
                used: used as u64,
            });
        }
    }
    out
}

/// Writes the Morris measures; the unit design goes into the metadata
/// `cranesim.morris_design` (JSON rows) so SALib can re-analyse it.
pub fn write_morris(
    path: &Path,
    rows: &[MorrisRow],
    unit: &[Vec<f64>],
    metadata: &[(String, String)],
) -> Result<(), String> {
    let text = |n: &str| Field::new(n, DataType::Utf8, false);
    let schema = Arc::new(Schema::new(vec![
        text("model"),
        text("metric"),
        text("parameter"),
        Field::new("mu_star", DataType::Float64, false),
        Field::new("mu_star_low", DataType::Float64, false),
        Field::new("mu_star_high", DataType::Float64, false),
        Field::new("mu", DataType::Float64, false),
        Field::new("sigma", DataType::Float64, false),
        Field::new("trajectories_used", DataType::UInt64, false),
    ]));
    let strings = |f: fn(&MorrisRow) -> &str| -> ArrayRef {
        Arc::new(StringArray::from(rows.iter().map(f).collect::<Vec<_>>()))
    };
    let floats = |f: fn(&MorrisRow) -> f64| -> ArrayRef {
        Arc::new(Float64Array::from(rows.iter().map(f).collect::<Vec<_>>()))
    };
    let cols: Vec<ArrayRef> = vec![
        strings(|r| &r.model),
        strings(|r| &r.metric),
        strings(|r| &r.parameter),
        floats(|r| r.measures.mu_star),
        floats(|r| r.measures.mu_star - r.measures.mu_star_half_width),
        floats(|r| r.measures.mu_star + r.measures.mu_star_half_width),
        floats(|r| r.measures.mu),
        floats(|r| r.measures.sigma),
        Arc::new(UInt64Array::from(rows.iter().map(|r| r.used).collect::<Vec<_>>())),
    ];
    let mut meta = metadata.to_vec();
    meta.push((
        "cranesim.morris_design".into(),
        serde_json::to_string(unit).expect("serialisable"),
    ));
    let batch = RecordBatch::try_new(schema.clone(), cols).map_err(|e| e.to_string())?;
    let mut f = ParquetFile::create(path, &schema, &meta)?;
    f.write(&batch)?;
    f.finish()
}
