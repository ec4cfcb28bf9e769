//! The Monte-Carlo runner: rayon over cycle indices, chunks of cycles written
//! as they finish (in cycle order), failures recorded with their reason.
//! With several models a cycle's draws are made once and every model runs
//! on them (common random numbers): one row per cycle and model, the rows
//! of a cycle in the plan's model order, and a cycle's rows always written
//! together (so shards and parts split between cycles, never inside one).

use crate::limits::MAX_SERIES_VALUES_PER_CHUNK;
use crate::parts::{ChunkState, PartSet};
use crate::progress::Progress;
use crate::scenario::{Plan, PlanModel};
use crate::table::{self, merge_by_cycle};
use arrow_array::{Array, BooleanArray, RecordBatch, UInt64Array};
use arrow_schema::SchemaRef;
use engine::sim::{Model, ModelError, Recording, RunOptions};
use rayon::prelude::*;
use std::collections::{BTreeMap, HashSet};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::PathBuf;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Arc;
use std::time::Instant;

/// Default of [`RunConfig::checkpoint`] [s].
pub const CHECKPOINT_SECONDS: f64 = 30.0;

/// Cycles per part file and row group. Fixed (not tied to the thread count)
/// so every run of a scenario lays out its table the same way, and so
/// memory is bounded by one chunk.
pub const CHUNK: u64 = 256;

/// Outcome of a cycle.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Status {
    /// Finished with finite metrics within the model's physics guard.
    Ok,
    /// Finished, its metrics kept, but it broke a bound no real crane can
    /// (energy ledger, pressure, pump capacity; `engine::sim::guard`).
    Invalid,
    /// Left a sanity bound or produced NaN/inf.
    Diverged,
    /// Failed otherwise (parameters, panic).
    Error,
    /// Hit the wall-time budget.
    Timeout,
    /// Parameters drawn only (`--sample-only`).
    Sampled,
}

impl Status {
    /// The text in the `status` column.
    pub fn as_str(&self) -> &'static str {
        match self {
            Status::Ok => "ok",
            Status::Invalid => "invalid",
            Status::Diverged => "diverged",
            Status::Error => "error",
            Status::Timeout => "timeout",
            Status::Sampled => "sampled",
        }
    }
}

/// One row of the results table (and its time series): one cycle of one model.
#[derive(Clone, Debug)]
pub struct CycleRecord {
    /// Cycle index.
    pub cycle: u64,
    /// The model, as an index into [`Plan::models`].
    pub model: usize,
    /// Outcome.
    pub status: Status,
    /// Why it failed.
    pub message: Option<String>,
    /// Varied parameter values, in plan order.
    pub params: Vec<f64>,
    /// Kept metric values, in plan order (empty unless simulated; NaN for a
    /// metric the model lacks or the run left out as not applicable,
    /// written as null).
    pub metrics: Vec<f64>,
    /// The kept metrics the model has but the run gave no value, with why:
    /// `name: reason; name: reason` (None when every one has a value).
    pub undefined: Option<String>,
    /// Recorded channels, if this cycle's time series is kept.
    pub series: Option<Recording>,
}

/// How to run a batch.
#[derive(Clone, Debug)]
pub struct RunConfig {
    /// Worker threads.
    pub jobs: usize,
    /// Results file.
    pub out: PathBuf,
    /// Time-series file.
    pub timeseries: Option<PathBuf>,
    /// Cycle range [start, end) of this shard.
    pub range: (u64, u64),
    /// Continue an interrupted run.
    pub resume: bool,
    /// Draw parameters only, do not simulate.
    pub sample_only: bool,
    /// No progress output.
    pub quiet: bool,
    /// Key-value metadata for the files.
    pub metadata: Vec<(String, String)>,
    /// What makes this run the same run for `--resume` (scenario hash, seed,
    /// cycles, shard, settings, version, output paths).
    pub identity: BTreeMap<String, serde_json::Value>,
    /// Longest time between two saved parts: a chunk running longer saves
    /// its finished cycles as a partial part this often (default 30 s), so
    /// a killed run keeps them even before its first 256 cycles.
    pub checkpoint: std::time::Duration,
    /// Set (to the exit code, 130 or 143) by a SIGINT/SIGTERM handler: no
    /// new cycles start, the finished ones are saved, the run returns.
    pub stop: Option<Arc<AtomicUsize>>,
}

/// What a finished (or interrupted) batch reports.
#[derive(Clone, Debug, Default)]
pub struct Summary {
    /// Rows (one per cycle and model) by status, this invocation only.
    pub counts: Vec<(&'static str, u64)>,
    /// Cycles simulated by this invocation.
    pub simulated: u64,
    /// Cycles of the range finished and saved, by this and earlier invocations.
    pub saved: u64,
    /// Wall time [s].
    pub wall: f64,
    /// Peak resident memory [bytes], if the OS tells.
    pub peak_rss: Option<u64>,
    /// The stop code if a signal interrupted the run (the parts are kept for `--resume`).
    pub interrupted: Option<usize>,
}

/// Runs one cycle of every model on the same draws (one record per model,
/// in `models` order, which must be the plan's): never panics, never
/// returns an error.
pub fn run_cycle(
    plan: &Plan,
    models: &[&dyn Model],
    cycle: u64,
    sample_only: bool,
    keep_series: bool,
    max_recorded_values: usize,
) -> Vec<CycleRecord> {
    let params = plan.sample(cycle);
    models
        .iter()
        .enumerate()
        .map(|(k, m)| {
            let mut rec = CycleRecord {
                cycle,
                model: k,
                status: Status::Ok,
                message: None,
                params: params.clone(),
                metrics: Vec::new(),
                undefined: None,
                series: None,
            };
            if sample_only {
                rec.status = Status::Sampled;
            } else {
                simulate_into(plan, *m, &mut rec, keep_series, max_recorded_values);
            }
            rec
        })
        .collect()
}

/// `recording` when it has every channel the model declares at every
/// sample, else why not.
fn complete_series(plan: &Plan, pm: &PlanModel, recording: Recording) -> Result<Recording, String> {
    let samples = recording.time.len();
    let missing = plan
        .channels
        .iter()
        .zip(&pm.has_channel)
        .find(|(c, &has)| has && recording.channel(c.name).is_none_or(|v| v.len() != samples));
    match missing {
        Some((c, _)) => Err(format!(
            "model `{}` declares channel `{}` but did not record it at every sample",
            pm.name, c.name
        )),
        None => Ok(recording),
    }
}

/// Simulates model `rec.model` on `rec.params`, filling in status,
/// message, metrics and series.
fn simulate_into(
    plan: &Plan,
    model: &dyn Model,
    rec: &mut CycleRecord,
    keep_series: bool,
    max_recorded_values: usize,
) {
    let pm = &plan.models[rec.model];
    let overrides = plan.overrides(rec.model, &rec.params);
    let interval = plan
        .scenario
        .timeseries
        .as_ref()
        .map(|t| t.interval)
        .unwrap_or(0.05);
    let opts = RunOptions {
        record_interval: keep_series.then_some(interval),
        deadline: plan.deadline(),
        max_recorded_values,
        random_stream: Some((plan.scenario.seed, rec.cycle)),
        vessel_rao: plan.vessel_rao.as_ref().map(|r| r.table.clone()),
    };
    match catch_unwind(AssertUnwindSafe(|| model.simulate(&overrides, &opts))) {
        Ok(Ok(out)) => {
            let mut values = Vec::with_capacity(plan.metrics.len());
            let mut undefined = Vec::new();
            for ((name, _, _), &has) in plan.metrics.iter().zip(&pm.has_metric) {
                // A declared metric the run leaves out, or gives NaN with a
                // reason, does not apply to it (e.g. tracking errors in open
                // loop): null, and the reason in `undefined_metrics`. One
                // that is reported but not finite without a reason means
                // the run went wrong.
                let reason = out.undefined_reason(name);
                let v = match out.metric(name) {
                    Some(v) if has && v.is_nan() && reason.is_some() => f64::NAN,
                    Some(v) if has && !v.is_finite() => {
                        rec.status = Status::Diverged;
                        rec.message = Some(format!("metric `{name}` is {v}"));
                        v
                    }
                    Some(v) if has => v,
                    _ => f64::NAN,
                };
                if has && v.is_nan() {
                    undefined.push((name.as_str(), out.why_no_value(name)));
                }
                values.push(v);
            }
            rec.metrics = values;
            rec.undefined = engine::sim::describe_undefined(undefined);
            if rec.status == Status::Ok && !out.violations.is_empty() {
                rec.status = Status::Invalid;
                rec.message = Some(engine::sim::guard::describe(&out.violations));
            }
            if keep_series {
                match complete_series(plan, pm, out.recording) {
                    Ok(series) => rec.series = Some(series),
                    Err(why) => {
                        rec.status = Status::Error;
                        rec.message = Some(why);
                    }
                }
            }
        }
        Ok(Err(e)) => {
            rec.status = match e.cause() {
                ModelError::Diverged { .. } => Status::Diverged,
                ModelError::TimedOut { .. } => Status::Timeout,
                ModelError::Param(_) | ModelError::Invalid(_) | ModelError::Traced { .. } => Status::Error,
            };
            rec.message = Some(e.to_string());
            // A diverged or timed-out cycle's channels up to the failure
            // (issue 36 item 3): in the time series, flagged by the status.
            if let (true, ModelError::Traced { recording, .. }) = (keep_series, e) {
                rec.series = complete_series(plan, pm, *recording).ok();
            }
        }
        Err(panic) => {
            let what = panic
                .downcast_ref::<&str>()
                .map(|s| s.to_string())
                .or_else(|| panic.downcast_ref::<String>().cloned())
                .unwrap_or_else(|| "unknown panic".into());
            rec.status = Status::Error;
            rec.message = Some(format!("panic: {what}"));
        }
    }
}

/// The cycles already stored for a chunk, from its partial rows.
fn stored_cycles(batch: Option<&RecordBatch>) -> HashSet<u64> {
    batch
        .and_then(|b| b.column_by_name("cycle"))
        .and_then(|c| c.as_any().downcast_ref::<UInt64Array>().cloned())
        .map(|a| a.values().iter().copied().collect())
        .unwrap_or_default()
}

/// `prior` rows (if any) and `new` rows (if any) as one batch in cycle order.
fn combine(
    schema: &SchemaRef,
    prior: Option<RecordBatch>,
    new: Option<RecordBatch>,
) -> Result<Option<RecordBatch>, String> {
    match (prior, new) {
        (Some(p), Some(n)) => Ok(Some(merge_by_cycle(schema, &p, &n)?)),
        (p, n) => Ok(p.or(n)),
    }
}

/// Adds the statuses of `records` to `counts`.
fn count(counts: &mut BTreeMap<&'static str, u64>, records: &[CycleRecord]) {
    for r in records {
        *counts.entry(r.status.as_str()).or_default() += 1;
    }
}

/// The rows of `batch` whose cycle is in `keep`.
fn rows_of_cycles(batch: &RecordBatch, keep: &HashSet<u64>) -> Result<RecordBatch, String> {
    let cycles = batch
        .column_by_name("cycle")
        .and_then(|c| c.as_any().downcast_ref::<UInt64Array>())
        .ok_or("internal error: no `cycle` column")?;
    let mask: BooleanArray = cycles
        .iter()
        .map(|c| Some(c.is_some_and(|c| keep.contains(&c))))
        .collect();
    arrow_select::filter::filter_record_batch(batch, &mask).map_err(|e| e.to_string())
}

fn with_kind(
    identity: &BTreeMap<String, serde_json::Value>,
    kind: &str,
) -> BTreeMap<String, serde_json::Value> {
    let mut id = identity.clone();
    id.insert("kind".into(), serde_json::json!(kind));
    id
}

/// Runs the cycles of `cfg.range`, writing parts as chunks finish, then
/// assembles the output files. A stop request saves the finished cycles
/// of the chunk in flight as a partial part and returns with
/// `interrupted` set, leaving the parts for `--resume`. `models` are the
/// plan's models, in its order.
pub fn run_batch(plan: &Plan, models: &[&dyn Model], cfg: &RunConfig) -> Result<Summary, String> {
    let start = Instant::now();
    if models
        .iter()
        .map(|m| m.name())
        .ne(plan.models.iter().map(|m| m.name.as_str()))
    {
        return Err("internal error: run_batch was given other models than the plan's".into());
    }
    let rows_per_cycle = models.len() as u64;
    let schema = table::results_schema(plan);
    let mut results = PartSet::open(
        &cfg.out,
        schema.clone(),
        cfg.metadata.clone(),
        with_kind(&cfg.identity, "results"),
        cfg.resume,
    )?;
    let ts_schema = table::timeseries_schema(plan);
    let mut series = match &cfg.timeseries {
        Some(p) => Some(PartSet::open(
            p,
            ts_schema.clone(),
            cfg.metadata.clone(),
            with_kind(&cfg.identity, "timeseries"),
            cfg.resume,
        )?),
        None => None,
    };
    let keep_upto = plan
        .scenario
        .timeseries
        .as_ref()
        .and_then(|t| t.cycles)
        .unwrap_or(u64::MAX);
    // Time series of one chunk are held in memory until the chunk is written.
    let kept_per_chunk = keep_upto.clamp(1, CHUNK) as usize;
    let max_recorded_values = MAX_SERIES_VALUES_PER_CHUNK / kept_per_chunk / models.len().max(1);
    let (lo, hi) = cfg.range;
    let already = results.cycles_done(rows_per_cycle);
    let progress = Progress::new(hi - lo, already, cfg.quiet);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(cfg.jobs)
        .build()
        .map_err(|e| format!("cannot start {} worker threads: {e}", cfg.jobs))?;
    let stopped = || {
        cfg.stop
            .as_ref()
            .map(|s| s.load(Ordering::SeqCst))
            .filter(|&c| c != 0)
    };
    let mut counts = BTreeMap::<&'static str, u64>::new();
    let mut simulated = 0;
    let mut last_save = Instant::now();
    // Writes chunk [a, b) — the prior rows plus `records` — as a part
    // (`complete`) or a partial part, the time series first (a chunk counts
    // as done once its results part exists); returns what is now stored.
    let save = |results: &mut PartSet,
                series: Option<&mut PartSet>,
                (a, b): (u64, u64),
                prior: Option<RecordBatch>,
                prior_ts: Option<RecordBatch>,
                records: &[CycleRecord],
                complete: bool|
     -> Result<(Option<RecordBatch>, Option<RecordBatch>), String> {
        let mut ts_rows = None;
        if let Some(s) = series {
            ts_rows = combine(
                &ts_schema,
                prior_ts,
                table::timeseries_batch(plan, &ts_schema, records),
            )?;
            s.write(a, b, ts_rows.as_ref(), complete)?;
        }
        let rows = combine(&schema, prior, Some(table::results_batch(plan, &schema, records)))?;
        results.write(a, b, rows.as_ref(), complete)?;
        Ok((rows, ts_rows))
    };
    let mut interrupted = None;
    let mut next = lo;
    while next < hi {
        // Chunks are aligned to multiples of CHUNK, computed one at a time
        // (no list of all chunks: a run may hold 10^8 cycles).
        let (a, b) = (next, ((next / CHUNK + 1) * CHUNK).min(hi));
        next = b;
        let prior = match results.state(a)? {
            ChunkState::Done => continue,
            ChunkState::Absent => None,
            ChunkState::Partial(rows) => Some(rows),
        };
        // The series part of a chunk is written before its results part, so
        // it matches the results part or is left over from a kill: redo it.
        let mut prior_ts = None;
        let mut prior = prior;
        if let Some(s) = series.as_mut() {
            match (s.state(a)?, &prior) {
                (ChunkState::Partial(rows), Some(_)) => prior_ts = Some(rows),
                (_, None) => s.discard(a)?,
                (_, Some(_)) => {
                    s.discard(a)?;
                    results.discard(a)?;
                    prior = None;
                }
            }
        }
        if let Some(code) = stopped() {
            interrupted = Some(code);
            break;
        }
        let stored = stored_cycles(prior.as_ref());
        // Series rows of cycles the results part does not hold (a kill
        // between the two writes of a checkpoint) are simulated again.
        let mut prior_ts = match prior_ts {
            Some(rows) => Some(rows_of_cycles(&rows, &stored)?),
            None => None,
        };
        let todo: Vec<u64> = (a..b).filter(|c| !stored.contains(c)).collect();
        let mut stored_n = stored.len() as u64;
        // Cycles run in slices so a checkpoint can be saved between them
        // when `cfg.checkpoint` has passed since the last part was written.
        let slice = (cfg.jobs * 4).max(16);
        let mut records: Vec<CycleRecord> = Vec::new();
        let mut ran = 0;
        for (k, piece) in todo.chunks(slice).enumerate() {
            let per_cycle: Vec<Vec<CycleRecord>> = pool.install(|| {
                piece
                    .par_iter()
                    .filter_map(|&c| {
                        if stopped().is_some() {
                            return None;
                        }
                        let keep = series.is_some() && c < keep_upto;
                        let r = run_cycle(plan, models, c, cfg.sample_only, keep, max_recorded_values);
                        progress.inc();
                        Some(r)
                    })
                    .collect()
            });
            ran += per_cycle.len();
            simulated += per_cycle.len() as u64;
            records.extend(per_cycle.into_iter().flatten());
            let more = (k + 1) * slice < todo.len();
            if stopped().is_some() || !more || last_save.elapsed() < cfg.checkpoint {
                continue;
            }
            // A checkpoint: the chunk's finished cycles as a partial part.
            count(&mut counts, &records);
            stored_n += (records.len() as u64) / rows_per_cycle;
            (prior, prior_ts) = save(
                &mut results,
                series.as_mut(),
                (a, b),
                prior,
                prior_ts,
                &records,
                false,
            )?;
            records.clear();
            last_save = Instant::now();
        }
        count(&mut counts, &records);
        let complete = stored_n + (records.len() as u64) / rows_per_cycle == b - a;
        if ran == 0 && !complete {
            interrupted = stopped();
            break;
        }
        save(
            &mut results,
            series.as_mut(),
            (a, b),
            prior,
            prior_ts,
            &records,
            complete,
        )?;
        last_save = Instant::now();
        if !complete {
            interrupted = stopped();
            break;
        }
    }
    progress.finish();
    let saved = results.cycles_done(rows_per_cycle);
    if interrupted.is_none() {
        results.finish(&cfg.out)?;
        if let (Some(s), Some(p)) = (series, &cfg.timeseries) {
            s.finish(p)?;
        }
    }
    Ok(Summary {
        counts: counts.into_iter().collect(),
        simulated,
        saved,
        wall: start.elapsed().as_secs_f64(),
        peak_rss: peak_rss(),
        interrupted,
    })
}

/// Peak resident set size of this process [bytes] (Linux `VmHWM`).
pub fn peak_rss() -> Option<u64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kb: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb * 1024)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::{parse, Plan};
    use engine::params::{ParamEntry, ParamInfo};
    use engine::sim::{ChannelInfo, CycleOutput, Metric};

    /// A model whose behaviour is chosen by its one parameter `mode`:
    /// 0 ok, 1 panic, 2 NaN metric, 3 diverged.
    struct Scripted;

    impl Model for Scripted {
        fn name(&self) -> &'static str {
            "scripted"
        }
        fn description(&self) -> &'static str {
            "test double"
        }
        fn parameters(&self) -> Vec<ParamEntry> {
            let info = ParamInfo {
                unit: "-",
                min: 0.0,
                max: 3.0,
                source: "test",
                doc: "behaviour",
            };
            vec![ParamEntry {
                path: "mode".into(),
                value: 0.0,
                info,
            }]
        }
        fn channels(&self) -> Vec<ChannelInfo> {
            vec![]
        }
        fn metrics(&self) -> Vec<Metric> {
            vec![Metric {
                name: "m",
                value: f64::NAN,
                unit: "-",
                doc: "",
            }]
        }
        fn simulate(&self, o: &[(String, f64)], _: &RunOptions) -> Result<CycleOutput, ModelError> {
            let mode = o.iter().find(|(p, _)| p == "mode").map(|x| x.1).unwrap_or(0.0);
            let value = match mode as i32 {
                1 => panic!("scripted panic"),
                2 => f64::NAN,
                3 => {
                    return Err(ModelError::Diverged {
                        time: 1.5,
                        reason: "scripted".into(),
                    })
                }
                _ => 1.0,
            };
            Ok(CycleOutput {
                metrics: vec![Metric {
                    name: "m",
                    value,
                    unit: "-",
                    doc: "",
                }],
                ..Default::default()
            })
        }
    }

    #[test]
    fn panics_nan_and_divergence_are_recorded_not_fatal() {
        let text = "name = \"t\"\nmodel = \"scripted\"\ncycles = 40\n[vary.mode]\ndist = \"grid\"\nvalues = [0, 1, 2, 3]\n";
        let sc = parse(text, "t").unwrap();
        let plan = Plan::new(sc, text.into(), &[&Scripted]).unwrap();
        // Silence the expected panic messages.
        let hook = std::panic::take_hook();
        std::panic::set_hook(Box::new(|_| {}));
        let recs: Vec<CycleRecord> = (0..plan.cycles)
            .flat_map(|c| run_cycle(&plan, &[&Scripted], c, false, false, 1000))
            .collect();
        std::panic::set_hook(hook);
        for r in &recs {
            let (status, needle) = match r.params[0] as i32 {
                0 => (Status::Ok, ""),
                1 => (Status::Error, "scripted panic"),
                2 => (Status::Diverged, "NaN"),
                _ => (Status::Diverged, "t = 1.5000 s: scripted"),
            };
            assert_eq!(r.status, status, "cycle {}", r.cycle);
            assert!(
                r.message.as_deref().unwrap_or("").contains(needle),
                "{:?}",
                r.message
            );
        }
    }
}
