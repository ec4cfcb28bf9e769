//! Paired multi-model scenarios and presets (issue 8 items 5 and 7),
//! through the runner's public API with two mock models that share the
//! parameter path `shared` but differ in everything else: common random
//! numbers, row order, the union of metrics and channels with nulls,
//! failures confined to their own row, sharding, resume after an
//! interruption, presets and the validation errors.

use arrow_array::{Array, Float64Array, RecordBatch, StringArray, UInt64Array};
use engine::params::{ParamEntry, ParamInfo};
use engine::sim::{ChannelInfo, CycleOutput, Metric, Model, ModelError, Preset, Recording, RunOptions};
use parquet::arrow::arrow_reader::ParquetRecordBatchReaderBuilder;
use scenarios::runner::{run_batch, run_cycle, RunConfig, Status, Summary};
use scenarios::scenario::{parse, Plan};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Arc;

/// Which of the two mock models.
#[derive(Clone, Copy, PartialEq)]
enum Kind {
    /// `mock-a`: `shared` in [0, 10], `a_only`; metrics `common` (= shared)
    /// and `a_metric` (= a_only); channels `y`, `z`; presets `heavy`
    /// (shared = 5), `only-a`, and the faulty `broken` (shared = 50, out
    /// of range), `typo` (an unknown path), `twice` (a path given twice).
    A,
    /// `mock-b`: `shared` in [0, 20], `b_only`; metrics `b_metric` (=
    /// b_only) and `common` (= shared + 100); channel `y`; preset `heavy`
    /// (shared = 6); diverges when shared > 9.
    B,
}

/// A mock model; `stop` sets the run's stop flag (SIGINT's exit code)
/// once the model has been called `after` times.
struct Mock {
    kind: Kind,
    calls: AtomicUsize,
    stop: Option<(usize, Arc<AtomicUsize>)>,
}

fn mock(kind: Kind) -> Mock {
    Mock {
        kind,
        calls: AtomicUsize::new(0),
        stop: None,
    }
}

fn param(path: &str, max: f64) -> ParamEntry {
    ParamEntry {
        path: path.into(),
        value: 1.0,
        info: ParamInfo {
            unit: "-",
            min: 0.0,
            max,
            source: "test",
            doc: "mock parameter",
        },
    }
}

fn metric(name: &'static str, value: f64) -> Metric {
    Metric {
        name,
        value,
        unit: "J",
        doc: "mock metric",
    }
}

fn channel(name: &'static str) -> ChannelInfo {
    ChannelInfo {
        name,
        unit: "m",
        doc: "mock channel",
    }
}

impl Model for Mock {
    fn name(&self) -> &'static str {
        match self.kind {
            Kind::A => "mock-a",
            Kind::B => "mock-b",
        }
    }
    fn description(&self) -> &'static str {
        "test double"
    }
    fn parameters(&self) -> Vec<ParamEntry> {
        match self.kind {
            Kind::A => vec![param("shared", 10.0), param("a_only", 1.0)],
            Kind::B => vec![param("shared", 20.0), param("b_only", 1.0)],
        }
    }
    fn channels(&self) -> Vec<ChannelInfo> {
        match self.kind {
            Kind::A => vec![channel("y"), channel("z")],
            Kind::B => vec![channel("y")],
        }
    }
    fn metrics(&self) -> Vec<Metric> {
        match self.kind {
            Kind::A => vec![metric("common", f64::NAN), metric("a_metric", f64::NAN)],
            Kind::B => vec![metric("b_metric", f64::NAN), metric("common", f64::NAN)],
        }
    }
    fn presets(&self) -> Vec<Preset> {
        let heavy = |shared| Preset {
            name: "heavy",
            description: "mock preset",
            values: vec![("shared", shared)],
        };
        match self.kind {
            Kind::A => vec![
                heavy(5.0),
                Preset {
                    name: "only-a",
                    description: "mock preset of one model",
                    values: vec![("a_only", 0.5)],
                },
                Preset {
                    name: "broken",
                    description: "a value outside the range",
                    values: vec![("shared", 50.0)],
                },
                Preset {
                    name: "typo",
                    description: "a path the model does not have",
                    values: vec![("sharde", 1.0)],
                },
                Preset {
                    name: "twice",
                    description: "a path given twice",
                    values: vec![("shared", 1.0), ("shared", 2.0)],
                },
            ],
            Kind::B => vec![heavy(6.0)],
        }
    }
    fn simulate(&self, o: &[(String, f64)], opts: &RunOptions) -> Result<CycleOutput, ModelError> {
        let n = self.calls.fetch_add(1, Ordering::SeqCst) + 1;
        if let Some((after, flag)) = &self.stop {
            if n >= *after {
                flag.store(130, Ordering::SeqCst);
            }
        }
        // Later assignments win, as in the real models.
        let get = |p: &str| o.iter().rev().find(|(k, _)| k == p).map_or(1.0, |x| x.1);
        let shared = get("shared");
        let (metrics, channels) = match self.kind {
            Kind::A => (
                vec![metric("common", shared), metric("a_metric", get("a_only"))],
                self.channels(),
            ),
            Kind::B => {
                if shared > 9.0 {
                    return Err(ModelError::Diverged {
                        time: 0.5,
                        reason: "mock-b above 9".into(),
                    });
                }
                (
                    vec![
                        metric("b_metric", get("b_only")),
                        metric("common", shared + 100.0),
                    ],
                    self.channels(),
                )
            }
        };
        let recording = match opts.record_interval {
            None => Recording::default(),
            Some(_) => Recording {
                columns: channels
                    .iter()
                    .enumerate()
                    .map(|(i, _)| vec![shared, shared + i as f64])
                    .collect(),
                channels,
                time: vec![0.0, 0.1],
            },
        };
        Ok(CycleOutput {
            metrics,
            recording,
            violations: Vec::new(),
            undefined: Vec::new(),
        })
    }
}

/// A scenario of `cycles` cycles of `models` varying `shared` (normal,
/// mean 9, sd 5: truncated to the [0, 10] both models allow), with `extra`
/// appended.
fn scenario(models: &str, cycles: u64, extra: &str) -> String {
    format!(
        "name = \"pair\"\n{models}\ncycles = {cycles}\nseed = 3\n{extra}\n[vary.shared]\ndist = \"normal\"\nmean = 9.0\nsd = 5.0\n[timeseries]\ninterval = 0.1\n"
    )
}

const PAIR: &str = "models = [\"mock-a\", \"mock-b\"]";

fn plan(text: &str, models: &[&dyn Model]) -> Result<Plan, String> {
    Plan::new(parse(text, "t.toml")?, text.into(), models)
}

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("cranesim-multi-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Runs cycles `range` of `plan` into `dir/out.parquet` (and `ts.parquet`).
fn batch(
    plan: &Plan,
    models: &[&dyn Model],
    dir: &Path,
    out: &str,
    range: (u64, u64),
    resume: bool,
    stop: Option<Arc<AtomicUsize>>,
) -> Summary {
    let cfg = RunConfig {
        jobs: 1,
        out: dir.join(format!("{out}.parquet")),
        timeseries: Some(dir.join(format!("{out}-ts.parquet"))),
        range,
        resume,
        sample_only: false,
        quiet: true,
        metadata: vec![],
        identity: BTreeMap::from([("range".to_string(), serde_json::json!([range.0, range.1]))]),
        checkpoint: std::time::Duration::from_secs(30),
        stop,
    };
    run_batch(plan, models, &cfg).unwrap()
}

fn table(path: &Path) -> RecordBatch {
    let b = ParquetRecordBatchReaderBuilder::try_new(std::fs::File::open(path).unwrap()).unwrap();
    let schema = Arc::new(b.schema().as_ref().clone().with_metadata(Default::default()));
    let batches: Vec<RecordBatch> = b
        .build()
        .unwrap()
        .map(|x| RecordBatch::try_new(schema.clone(), x.unwrap().columns().to_vec()).unwrap())
        .collect();
    arrow_select::concat::concat_batches(&schema, &batches).unwrap()
}

fn strings(t: &RecordBatch, name: &str) -> Vec<Option<String>> {
    let c = t.column_by_name(name).unwrap();
    let a = c.as_any().downcast_ref::<StringArray>().unwrap();
    a.iter().map(|v| v.map(str::to_string)).collect()
}

fn floats(t: &RecordBatch, name: &str) -> Vec<Option<f64>> {
    let c = t.column_by_name(name).unwrap_or_else(|| panic!("column {name}"));
    let a = c.as_any().downcast_ref::<Float64Array>().unwrap();
    a.iter().collect()
}

fn cycles(t: &RecordBatch) -> Vec<u64> {
    let c = t.column_by_name("cycle").unwrap();
    c.as_any()
        .downcast_ref::<UInt64Array>()
        .unwrap()
        .values()
        .to_vec()
}

/// Runs all `cycles` of the pair scenario with fresh mocks into
/// `whole.parquet` (and `whole-ts.parquet`) of a new scratch directory.
fn whole_pair(name: &str, cycles: u64) -> (Plan, PathBuf, Summary) {
    let (a, b) = (mock(Kind::A), mock(Kind::B));
    let models: [&dyn Model; 2] = [&a, &b];
    let p = plan(&scenario(PAIR, cycles, ""), &models).unwrap();
    let d = scratch(name);
    let s = batch(&p, &models, &d, "whole", (0, cycles), false, None);
    (p, d, s)
}

#[test]
fn paired_models_share_the_draws_one_row_each_metrics_united_with_nulls() {
    let (p, d, s) = whole_pair("pair", 20);
    assert_eq!(s.simulated, 20, "cycles count cycles, not rows");
    assert_eq!(s.saved, 20);
    let t = table(&d.join("whole.parquet"));
    assert_eq!(t.num_rows(), 40, "one row per cycle and model");
    let names: Vec<String> = t.schema().fields().iter().map(|f| f.name().clone()).collect();
    assert_eq!(
        names,
        [
            "scenario",
            "cycle",
            "model",
            "seed",
            "status",
            "message",
            "undefined_metrics",
            "shared",
            "common",
            "a_metric",
            "b_metric"
        ],
        "`model` right after `cycle`; metrics are the union in first-seen order"
    );
    let expect_cycles: Vec<u64> = (0..20).flat_map(|c| [c, c]).collect();
    assert_eq!(cycles(&t), expect_cycles, "rows by cycle, then by model order");
    let model = strings(&t, "model");
    let shared = floats(&t, "shared");
    let status = strings(&t, "status");
    let (common, am, bm) = (
        floats(&t, "common"),
        floats(&t, "a_metric"),
        floats(&t, "b_metric"),
    );
    let mut b_failed = 0;
    for c in 0..20 {
        let (i, j) = (2 * c, 2 * c + 1);
        assert_eq!(model[i].as_deref(), Some("mock-a"));
        assert_eq!(model[j].as_deref(), Some("mock-b"));
        let x = shared[i].unwrap();
        assert_eq!(shared[j], Some(x), "cycle {c}: both models ran on the same draw");
        assert!(
            (0.0..=10.0).contains(&x),
            "drawn inside the range both allow: {x}"
        );
        assert_eq!(p.sample(c as u64), vec![x], "the draw is the cycle's own");
        // mock-a never fails, whatever mock-b does with the same draw.
        assert_eq!(status[i].as_deref(), Some("ok"));
        assert_eq!((common[i], am[i], bm[i]), (Some(x), Some(1.0), None));
        if x > 9.0 {
            b_failed += 1;
            assert_eq!(status[j].as_deref(), Some("diverged"));
            assert!(strings(&t, "message")[j]
                .as_deref()
                .unwrap()
                .contains("mock-b above 9"));
            assert_eq!((common[j], am[j], bm[j]), (None, None, None));
        } else {
            assert_eq!(status[j].as_deref(), Some("ok"));
            assert_eq!((common[j], am[j], bm[j]), (Some(x + 100.0), None, Some(1.0)));
        }
    }
    assert!(b_failed > 0 && b_failed < 20, "some mock-b rows fail: {b_failed}");
    assert_eq!(
        s.counts.iter().map(|c| c.1).sum::<u64>(),
        40,
        "statuses counted per row"
    );
    // The time series: `model` after `cycle`, then the cycle's `status`
    // (issue 36 item 3), `z` null for mock-b.
    let ts = table(&d.join("whole-ts.parquet"));
    let names: Vec<String> = ts.schema().fields().iter().map(|f| f.name().clone()).collect();
    assert_eq!(names, ["cycle", "model", "status", "t", "y", "z"]);
    assert!(!ts.schema().field_with_name("y").unwrap().is_nullable());
    assert!(ts.schema().field_with_name("z").unwrap().is_nullable());
    let (tm, z) = (strings(&ts, "model"), floats(&ts, "z"));
    assert_eq!(
        &tm[..4],
        ["mock-a", "mock-a", "mock-b", "mock-b"].map(|s| Some(s.to_string()))
    );
    for (m, z) in tm.iter().zip(&z) {
        assert_eq!(m.as_deref() == Some("mock-a"), z.is_some(), "z only for mock-a");
    }
    assert_eq!(ts.num_rows(), 2 * (20 + 20 - b_failed), "two samples per ok row");
    // The draws are those of a single-model run of the same scenario.
    let single = mock(Kind::A);
    let p1 = plan(&scenario("model = \"mock-a\"", 20, ""), &[&single]).unwrap();
    batch(&p1, &[&single], &d, "single", (0, 20), false, None);
    let t1 = table(&d.join("single.parquet"));
    assert_eq!(strings(&t1, "model"), vec![Some("mock-a".to_string()); 20]);
    let paired_a: Vec<Option<f64>> = shared.iter().step_by(2).copied().collect();
    assert_eq!(floats(&t1, "shared"), paired_a, "common random numbers");
    std::fs::remove_dir_all(&d).ok();
}

#[test]
fn shards_keep_the_pairs_together_and_concatenate_to_the_whole() {
    let (p, d, _) = whole_pair("shards", 20);
    let (a, b) = (mock(Kind::A), mock(Kind::B));
    let models: [&dyn Model; 2] = [&a, &b];
    let whole = table(&d.join("whole.parquet"));
    let whole_ts = table(&d.join("whole-ts.parquet"));
    let (mut parts, mut parts_ts) = (Vec::new(), Vec::new());
    for (k, range) in [(0, 7), (7, 13), (13, 20)].into_iter().enumerate() {
        let name = format!("s{k}");
        batch(&p, &models, &d, &name, range, false, None);
        let t = table(&d.join(format!("{name}.parquet")));
        assert_eq!(
            t.num_rows() as u64,
            2 * (range.1 - range.0),
            "both rows of each cycle"
        );
        let c = cycles(&t);
        assert!(c.iter().all(|c| (range.0..range.1).contains(c)));
        parts.push(t);
        parts_ts.push(table(&d.join(format!("{name}-ts.parquet"))));
    }
    let joined = arrow_select::concat::concat_batches(&whole.schema(), &parts).unwrap();
    assert_eq!(joined, whole, "shards concatenated = the whole run");
    let joined = arrow_select::concat::concat_batches(&whole_ts.schema(), &parts_ts).unwrap();
    assert_eq!(joined, whole_ts, "and the same for the time series");
    std::fs::remove_dir_all(&d).ok();
}

#[test]
fn resume_after_an_interruption_equals_an_uninterrupted_run() {
    // Two chunks (256 + 44 cycles); interrupted inside the second one.
    let (p, d, _) = whole_pair("resume", 300);
    let stop = Arc::new(AtomicUsize::new(0));
    let a = Mock {
        stop: Some((270, stop.clone())),
        ..mock(Kind::A)
    };
    let b = mock(Kind::B);
    let models: [&dyn Model; 2] = [&a, &b];
    let s = batch(&p, &models, &d, "r", (0, 300), false, Some(stop));
    assert_eq!(s.interrupted, Some(130));
    assert!(s.saved >= 256 && s.saved < 300, "saved {}", s.saved);
    assert!(
        !d.join("r.parquet").exists(),
        "no results file before the run completes"
    );
    // The partial part holds both rows of every cycle it holds.
    let parts = d.join("r.parquet.parts");
    let partial: Vec<PathBuf> = std::fs::read_dir(&parts)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.file_name().unwrap().to_string_lossy().starts_with("partial-"))
        .collect();
    assert_eq!(partial.len(), 1, "{partial:?}");
    let t = table(&partial[0]);
    assert_eq!(t.num_rows() as u64, 2 * (s.saved - 256));
    let (a, b) = (mock(Kind::A), mock(Kind::B));
    let models: [&dyn Model; 2] = [&a, &b];
    let s = batch(&p, &models, &d, "r", (0, 300), true, None);
    assert_eq!(s.interrupted, None);
    assert_eq!(s.saved, 300);
    assert_eq!(
        a.calls.load(Ordering::SeqCst) as u64,
        s.simulated,
        "only the missing cycles ran"
    );
    assert_eq!(table(&d.join("r.parquet")), table(&d.join("whole.parquet")));
    assert_eq!(table(&d.join("r-ts.parquet")), table(&d.join("whole-ts.parquet")));
    std::fs::remove_dir_all(&d).ok();
}

#[test]
fn presets_apply_to_every_model_below_set_and_vary() {
    let (a, b) = (mock(Kind::A), mock(Kind::B));
    let models: [&dyn Model; 2] = [&a, &b];
    let common = |p: &Plan| -> Vec<f64> {
        run_cycle(p, &models, 0, false, false, 1000)
            .iter()
            .map(|r| {
                assert_eq!(r.status, Status::Ok, "{:?}", r.message);
                r.metrics[0]
            })
            .collect()
    };
    let fixed = |extra: &str| format!("name = \"p\"\n{PAIR}\ncycles = 1\n{extra}");
    // Each model gets its own preset's value.
    let p = plan(&fixed("preset = \"heavy\"\n"), &models).unwrap();
    assert_eq!(common(&p), vec![5.0, 106.0]);
    assert_eq!(p.models[1].preset, vec![("shared".to_string(), 6.0)]);
    // [set] wins over the preset (and --set is merged into [set] by the CLI).
    let p = plan(&fixed("preset = \"heavy\"\n[set]\nshared = 2.0\n"), &models).unwrap();
    assert_eq!(common(&p), vec![2.0, 102.0]);
    // A [vary] draw wins over the preset.
    let p = plan(&scenario(PAIR, 1, "preset = \"heavy\""), &models).unwrap();
    let x = p.sample(0)[0];
    let v = common(&p);
    assert_eq!(v, vec![x, x + 100.0]);
    // Without a preset: the defaults.
    let p = plan(&fixed(""), &models).unwrap();
    assert_eq!(common(&p), vec![1.0, 101.0]);
}

#[test]
fn bad_model_lists_paths_and_presets_are_one_line_errors_naming_the_cause() {
    let (a, b) = (mock(Kind::A), mock(Kind::B));
    let pair: [&dyn Model; 2] = [&a, &b];
    let err = |text: &str, models: &[&dyn Model]| -> String {
        let e = plan(text, models).expect_err(text);
        assert!(!e.contains('\n'), "one line: {e}");
        e
    };
    let base = |models: &str, extra: &str| format!("name = \"v\"\n{models}\ncycles = 2\n{extra}");
    let check = |e: String, words: &[&str]| {
        for w in words {
            assert!(e.contains(w), "`{w}` missing from: {e}");
        }
    };
    check(err(&base("models = []", ""), &[]), &["models", "empty"]);
    check(
        err(&base("models = [\"mock-a\", \"mock-a\"]", ""), &[&a, &a]),
        &["mock-a", "twice"],
    );
    check(
        err(&base("model = \"mock-a\"\nmodels = [\"mock-a\"]", ""), &[&a]),
        &["both", "model", "models"],
    );
    check(err(&base("", ""), &[]), &["model"]);
    // A path one model lacks: the error names the path, the model and the nearest path.
    check(
        err(&base(PAIR, "[set]\na_only = 0.5\n"), &pair),
        &["[set]", "a_only", "mock-b", "b_only"],
    );
    check(
        err(
            &base(PAIR, "[vary.b_only]\ndist = \"uniform\"\nmin = 0.0\nmax = 1.0\n"),
            &pair,
        ),
        &["[vary]", "b_only", "mock-a"],
    );
    // A [set] value inside one model's range but outside the other's.
    check(
        err(&base(PAIR, "[set]\nshared = 15.0\n"), &pair),
        &["shared", "15", "[0, 10]"],
    );
    assert!(plan(&base("model = \"mock-b\"", "[set]\nshared = 15.0\n"), &[&b]).is_ok());
    // Presets: one model lacks it; unknown name; a value the model rejects.
    check(
        err(&base(PAIR, "preset = \"only-a\"\n"), &pair),
        &["only-a", "mock-b", "heavy"],
    );
    check(
        err(&base("model = \"mock-a\"", "preset = \"nosuch\"\n"), &[&a]),
        &["nosuch", "heavy", "only-a", "broken"],
    );
    check(
        err(&base("model = \"mock-a\"", "preset = \"broken\"\n"), &[&a]),
        &["broken", "shared", "50", "[0, 10]"],
    );
    check(
        err(&base("model = \"mock-a\"", "preset = \"typo\"\n"), &[&a]),
        &["typo", "sharde", "did you mean `shared`"],
    );
    check(
        err(&base("model = \"mock-a\"", "preset = \"twice\"\n"), &[&a]),
        &["twice", "shared", "listed twice"],
    );
    // Metrics and channels: the union is accepted, a name in no model is not.
    let ok = plan(&base(PAIR, "metrics = [\"b_metric\", \"a_metric\"]\n"), &pair).unwrap();
    assert_eq!(ok.models[0].has_metric, vec![false, true]);
    assert_eq!(ok.models[1].has_metric, vec![true, false]);
    check(
        err(&base(PAIR, "metrics = [\"c_metric\"]\n"), &pair),
        &["c_metric", "mock-a", "mock-b"],
    );
    let ok = plan(&base(PAIR, "[timeseries]\nchannels = [\"z\"]\n"), &pair).unwrap();
    assert_eq!(ok.models[1].has_channel, vec![false]);
    check(
        err(&base(PAIR, "[timeseries]\nchannels = [\"w\"]\n"), &pair),
        &["channels", "w"],
    );
}
