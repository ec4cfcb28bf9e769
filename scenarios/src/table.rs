//! Arrow schemas and record batches of the two output tables.
//!
//! Results: one row per cycle and model — `scenario`, `cycle`, `model`
//! (Utf8, the model's name; always present, so single- and multi-model
//! files concatenate), `seed`, `status`, `message`, `undefined_metrics`
//! (the metrics a finished row has no value for, and why), one Float64 column per
//! parameter, varied or fixed (`[set]`, `--set`: a constant column, so runs
//! that fix a parameter concatenate with runs that vary it), named by its
//! dotted path and in path order, one nullable Float64 column per metric
//! (the union over the models, in the model's order or the `metrics` list's;
//! null where a model lacks the metric or the row is not ok, so
//! `--sample-only` files keep them, all null). Time series: `cycle`, `model`, `t`, one
//! Float64 column per kept channel (nullable when a model lacks it). Every field carries `unit` (SI; `-`
//! dimensionless; products `*`, quotients `/`, powers `^n`) and
//! `description` in its metadata; the file carries the scenario text,
//! version, command line, seed and the column lists (`cranesim.parameters`,
//! `cranesim.metrics`, JSON arrays) in its key-value metadata.

use crate::runner::{CycleRecord, Status};
use crate::scenario::{ColumnValue, Plan};
use arrow_array::{Array, ArrayRef, Float64Array, RecordBatch, StringArray, UInt32Array, UInt64Array};
use arrow_schema::{DataType, Field, Schema, SchemaRef};
use engine::output::field_with_unit;
use std::collections::HashMap;
use std::sync::Arc;

fn text_field(name: &str, doc: &str, nullable: bool) -> Field {
    let meta = HashMap::from([
        ("unit".to_string(), "-".to_string()),
        ("description".to_string(), doc.to_string()),
    ]);
    Field::new(name, DataType::Utf8, nullable).with_metadata(meta)
}

fn index_field(name: &str, doc: &str) -> Field {
    let meta = HashMap::from([
        ("unit".to_string(), "-".to_string()),
        ("description".to_string(), doc.to_string()),
    ]);
    Field::new(name, DataType::UInt64, false).with_metadata(meta)
}

/// Schema of the results table (the same with and without `--sample-only`).
pub fn results_schema(plan: &Plan) -> SchemaRef {
    let mut fields = vec![
        text_field("scenario", "scenario name", false),
        index_field("cycle", "cycle index; with the seed it determines the cycle"),
        text_field(
            "model",
            "model name (`cranesim list`); the models of a cycle share its draws",
            false,
        ),
        index_field("seed", "scenario seed of the per-cycle random streams"),
        text_field(
            "status",
            "ok | invalid | diverged | error | timeout | sampled",
            false,
        ),
        text_field("message", "why the cycle did not finish (null when ok)", true),
        text_field(
            "undefined_metrics",
            "the metrics an ok or invalid row has no value for, and why: `name: reason; ...` (null when all have one)",
            true,
        ),
    ];
    // Varied and fixed columns carry the same field metadata, so the schemas
    // of runs that fix a parameter and runs that vary it are equal (pyarrow's
    // concat_tables compares them); which are fixed is in `cranesim.fixed`.
    for c in plan.parameter_columns() {
        fields.push(field_with_unit(
            c.path,
            c.entry.info.unit,
            c.entry.info.doc,
            false,
        ));
    }
    for (name, unit, doc) in &plan.metrics {
        fields.push(field_with_unit(name, unit, doc, true));
    }
    Arc::new(Schema::new(fields))
}

/// Schema of the time-series table.
pub fn timeseries_schema(plan: &Plan) -> SchemaRef {
    let mut fields = vec![
        index_field("cycle", "cycle index"),
        text_field("model", "model name", false),
        // Issue 36 item 3: a diverged or timed-out cycle's channels are kept
        // up to its failure; this says which rows are such a trace.
        text_field(
            "status",
            "the cycle's status (as in the results file): ok, invalid (broke the physics guard), or diverged / timeout, whose channels end at the failure",
            false,
        ),
        field_with_unit("t", "s", "simulated time", false),
    ];
    for (k, c) in plan.channels.iter().enumerate() {
        let everywhere = plan.models.iter().all(|m| m.has_channel[k]);
        fields.push(field_with_unit(c.name, c.unit, c.doc, !everywhere));
    }
    Arc::new(Schema::new(fields))
}

/// The rows of `records` as one batch of the results table.
pub fn results_batch(plan: &Plan, schema: &SchemaRef, records: &[CycleRecord]) -> RecordBatch {
    let n = records.len();
    let mut cols: Vec<ArrayRef> = vec![
        Arc::new(StringArray::from(vec![plan.scenario.name.as_str(); n])),
        Arc::new(UInt64Array::from(
            records.iter().map(|r| r.cycle).collect::<Vec<_>>(),
        )),
        Arc::new(StringArray::from(
            records
                .iter()
                .map(|r| plan.models[r.model].name.as_str())
                .collect::<Vec<_>>(),
        )),
        Arc::new(UInt64Array::from(vec![plan.scenario.seed; n])),
        Arc::new(StringArray::from(
            records.iter().map(|r| r.status.as_str()).collect::<Vec<_>>(),
        )),
        Arc::new(StringArray::from(
            records.iter().map(|r| r.message.as_deref()).collect::<Vec<_>>(),
        )),
        Arc::new(StringArray::from(
            records
                .iter()
                .map(|r| {
                    r.undefined
                        .as_deref()
                        .filter(|_| matches!(r.status, Status::Ok | Status::Invalid))
                })
                .collect::<Vec<_>>(),
        )),
    ];
    for c in plan.parameter_columns() {
        cols.push(Arc::new(Float64Array::from(match c.value {
            ColumnValue::Varied(i) => records.iter().map(|r| r.params[i]).collect::<Vec<_>>(),
            ColumnValue::Fixed(v) => vec![v; n],
        })));
    }
    for i in 0..plan.metrics.len() {
        let v: Vec<Option<f64>> = records
            .iter()
            .map(|r| {
                if matches!(r.status, Status::Ok | Status::Invalid) && plan.models[r.model].has_metric[i] {
                    // No value (NaN) is null, never a NaN under `ok`.
                    r.metrics.get(i).copied().filter(|v| v.is_finite())
                } else {
                    None
                }
            })
            .collect();
        cols.push(Arc::new(Float64Array::from(v)));
    }
    RecordBatch::try_new(schema.clone(), cols).expect("columns match the schema")
}

/// The kept channels of the recorded cycles in `records` as one batch (None
/// if nothing was recorded). A channel the row's model lacks is null.
pub fn timeseries_batch(plan: &Plan, schema: &SchemaRef, records: &[CycleRecord]) -> Option<RecordBatch> {
    let mut cycle = Vec::new();
    let mut model = Vec::new();
    let mut status = Vec::new();
    let mut t = Vec::new();
    let mut cols: Vec<Vec<Option<f64>>> = vec![Vec::new(); plan.channels.len()];
    for r in records {
        let Some(rec) = &r.series else { continue };
        let n = rec.time.len();
        let pm = &plan.models[r.model];
        cycle.extend(std::iter::repeat_n(r.cycle, n));
        model.extend(std::iter::repeat_n(pm.name.as_str(), n));
        status.extend(std::iter::repeat_n(r.status.as_str(), n));
        t.extend_from_slice(&rec.time);
        for (k, c) in plan.channels.iter().enumerate() {
            // The runner checked that a declared channel has every sample.
            match rec.channel(c.name).filter(|v| pm.has_channel[k] && v.len() == n) {
                Some(v) => cols[k].extend(v.iter().map(|x| Some(*x))),
                None => cols[k].extend(std::iter::repeat_n(None, n)),
            }
        }
    }
    if cycle.is_empty() {
        return None;
    }
    let mut arrays: Vec<ArrayRef> = vec![
        Arc::new(UInt64Array::from(cycle)),
        Arc::new(StringArray::from(model)),
        Arc::new(StringArray::from(status)),
        Arc::new(Float64Array::from(t)),
    ];
    arrays.extend(
        cols.into_iter()
            .map(|c| Arc::new(Float64Array::from(c)) as ArrayRef),
    );
    Some(RecordBatch::try_new(schema.clone(), arrays).expect("columns match the schema"))
}

/// `a` and `b` (same schema) as one batch sorted by the `cycle` column,
/// stably (the rows of one cycle keep their order, e.g. time in a series).
pub fn merge_by_cycle(schema: &SchemaRef, a: &RecordBatch, b: &RecordBatch) -> Result<RecordBatch, String> {
    let all = arrow_select::concat::concat_batches(schema, [a, b]).map_err(|e| e.to_string())?;
    let cycles = all
        .column_by_name("cycle")
        .and_then(|c| c.as_any().downcast_ref::<UInt64Array>())
        .ok_or("internal error: no `cycle` column")?;
    let mut order: Vec<u32> = (0..cycles.len() as u32).collect();
    order.sort_by_key(|&i| cycles.value(i as usize));
    arrow_select::take::take_record_batch(&all, &UInt32Array::from(order)).map_err(|e| e.to_string())
}
