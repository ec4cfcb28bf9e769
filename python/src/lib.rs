//! `cranesim._cranesim`: the compiled half of the Python package (issue 14
//! item 5). Each function calls the same library code as the command line
//! (`cranesim::simulate`, `cranesim::run`, `cranesim::merge`), so the numbers
//! and the one-line error messages are the CLI's. The pure-Python half
//! (`python/cranesim/__init__.py`) turns the Arrow streams into pyarrow
//! tables and documents the API.
//!
//! The GIL is released while a cycle or a batch runs (`Python::detach`), so
//! other Python threads (a Dask worker's heartbeat, say) go on.

use arrow_array::ffi_stream::FFI_ArrowArrayStream;
use arrow_array::{Float64Array, RecordBatch, RecordBatchIterator};
use pyo3::create_exception;
use pyo3::prelude::*;
use pyo3::types::PyCapsule;
use std::collections::HashMap;
use std::ffi::CString;
use std::path::PathBuf;
use std::sync::Arc;

create_exception!(
    _cranesim,
    CranesimError,
    pyo3::exceptions::PyValueError,
    "A request cranesim refuses (bad model, parameter, scenario, shard...) or a run that failed; the message is the command line's."
);

fn err(msg: String) -> PyErr {
    CranesimError::new_err(msg)
}

/// An Arrow record-batch stream handed to Python once through the Arrow
/// PyCapsule interface (`__arrow_c_stream__`): `pyarrow.table(s)` or
/// `polars.DataFrame(s)` take its buffers without copying.
#[pyclass(module = "cranesim._cranesim")]
struct ArrowStream {
    batch: Option<RecordBatch>,
}

#[pymethods]
impl ArrowStream {
    /// The stream as a PyCapsule named `arrow_array_stream`; a second call
    /// is an error (the buffers have moved to the first consumer).
    #[pyo3(signature = (requested_schema=None))]
    fn __arrow_c_stream__<'py>(
        &mut self,
        py: Python<'py>,
        requested_schema: Option<Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyCapsule>> {
        let _ = requested_schema; // the schema is the data's own; consumers cast
        let batch = self
            .batch
            .take()
            .ok_or_else(|| err("this Arrow stream was already consumed".into()))?;
        let schema = batch.schema();
        let reader = RecordBatchIterator::new(vec![Ok(batch)], schema);
        let stream = FFI_ArrowArrayStream::new(Box::new(reader));
        let name = CString::new("arrow_array_stream").expect("no NUL");
        // The consumer moves the stream out (its release set to null); a
        // stream never consumed is released when the capsule is dropped.
        PyCapsule::new(py, stream, Some(name))
    }
}

/// A Python `set={path: value}` dict in path order, so a run's overrides
/// (and its identity) do not depend on the dict's insertion order.
fn by_path(set: HashMap<String, f64>) -> Vec<(String, f64)> {
    let mut set: Vec<(String, f64)> = set.into_iter().collect();
    set.sort_by(|a, b| a.0.cmp(&b.0));
    set
}

fn stream(batch: RecordBatch) -> ArrowStream {
    ArrowStream { batch: Some(batch) }
}

/// The models, as (name, description).
#[pyfunction]
fn models() -> Vec<(String, String)> {
    scenarios::models::all()
        .iter()
        .map(|m| (m.name().to_string(), m.description().to_string()))
        .collect()
}

/// `cranesim params MODEL --json`, as JSON text.
#[pyfunction]
fn params_json(model: &str) -> PyResult<String> {
    let m = cranesim::models::find(model).map_err(err)?;
    Ok(cranesim::models::params_json(m).to_string())
}

/// `cranesim metrics MODEL --json`, as JSON text.
#[pyfunction]
fn metrics_json(model: &str) -> PyResult<String> {
    let m = cranesim::models::find(model).map_err(err)?;
    Ok(cranesim::models::metrics_json(m).to_string())
}

/// One cycle of `model` (defaults, then `preset`, then `set_file`'s
/// `[set]`, then `set`), recorded every `record_interval` seconds; returns
/// (metrics, time series) as Arrow streams: one row with a Float64 column
/// per metric (null where it does not apply) and `undefined_metrics` (why,
/// `name: reason; ...`, null when every metric has a value), and `t` [s]
/// with a column per channel. Units are in each field's metadata (`unit`).
#[pyfunction]
#[pyo3(signature = (model, set, preset=None, set_file=None, record_interval=0.01, rao_table=None))]
fn simulate(
    py: Python<'_>,
    model: &str,
    set: HashMap<String, f64>,
    preset: Option<&str>,
    set_file: Option<PathBuf>,
    record_interval: f64,
    rao_table: Option<PathBuf>,
) -> PyResult<(ArrowStream, ArrowStream)> {
    let model = cranesim::models::find(model).map_err(err)?;
    if !(record_interval.is_finite() && record_interval > 0.0) {
        return Err(err(format!(
            "record_interval must be a positive number of seconds, got {record_interval}"
        )));
    }
    let overrides =
        cranesim::simulate::overrides(model, preset, set_file.as_deref(), by_path(set)).map_err(err)?;
    let opts =
        cranesim::simulate::options(model, Some(record_interval), rao_table.as_deref()).map_err(err)?;
    let result = py
        .detach(|| model.simulate(&overrides, &opts))
        .map_err(|e| err(e.to_string()))?;
    let metrics = cranesim::simulate::metric_values(model, &result);
    let mut fields: Vec<_> = metrics
        .iter()
        .map(|(name, unit, _)| engine::output::field_with_unit(name, unit, "", true))
        .collect();
    let mut columns: Vec<Arc<dyn arrow_array::Array>> = metrics
        .iter()
        .map(|(_, _, v)| Arc::new(Float64Array::from(vec![*v])) as _)
        .collect();
    // Why the null metrics have no value, as the results file's column.
    let undefined = engine::sim::describe_undefined(
        metrics
            .iter()
            .filter(|(_, _, v)| v.is_none())
            .map(|(name, _, _)| (*name, result.why_no_value(name))),
    );
    fields.push(
        arrow_schema::Field::new("undefined_metrics", arrow_schema::DataType::Utf8, true).with_metadata(
            HashMap::from([
                ("unit".to_string(), "-".to_string()),
                (
                    "description".to_string(),
                    "the metrics without a value, and why: `name: reason; ...`".to_string(),
                ),
            ]),
        ),
    );
    columns.push(Arc::new(arrow_array::StringArray::from(vec![undefined])) as _);
    let schema = Arc::new(arrow_schema::Schema::new(fields));
    let metrics = RecordBatch::try_new(schema, columns).map_err(|e| err(e.to_string()))?;
    let series = engine::output::recording_batch(&result.recording).map_err(err)?;
    Ok((stream(metrics), stream(series)))
}

/// `cranesim run` in this process: returns (exit code, results file). The
/// code is 0, or 3 when more rows failed than `max_failed` allows (the file
/// is written all the same).
#[pyfunction]
#[pyo3(signature = (scenario, out, cycles=None, seed=None, jobs=None, shard=None, set=None, preset=None, set_file=None, timeseries=None, resume="no", force=false, max_failed=0.5, checkpoint_interval=scenarios::runner::CHECKPOINT_SECONDS, progress=false, rao_table=None))]
#[allow(clippy::too_many_arguments)]
fn run(
    py: Python<'_>,
    scenario: &str,
    out: PathBuf,
    cycles: Option<u64>,
    seed: Option<u64>,
    jobs: Option<usize>,
    shard: Option<(u64, u64)>,
    set: Option<HashMap<String, f64>>,
    preset: Option<String>,
    set_file: Option<PathBuf>,
    timeseries: Option<PathBuf>,
    resume: &str,
    force: bool,
    max_failed: f64,
    checkpoint_interval: f64,
    progress: bool,
    rao_table: Option<PathBuf>,
) -> PyResult<(u8, PathBuf)> {
    // `auto`: resume when an earlier attempt left parts or the finished
    // file (a task re-run after its worker died), as `--shard auto` does.
    let resume = match resume {
        "yes" => true,
        "no" => false,
        "auto" => cranesim::run::earlier_attempt_exists(&out),
        other => return Err(err(format!("resume `{other}`: True, False or \"auto\""))),
    };
    let set = by_path(set.unwrap_or_default());
    let args = cranesim::run::RunArgs {
        scenario: Some(scenario.to_string()),
        cycles,
        seed,
        jobs,
        out: Some(out.clone()),
        timeseries,
        shard: shard.map(|(k, n)| format!("{k}/{n}")),
        resume,
        preset,
        // `{value}` prints the shortest text that parses back to the same f64.
        set: set.iter().map(|(p, v)| format!("{p}={v}")).collect(),
        set_file,
        force,
        max_failed,
        checkpoint_interval,
        rao_table,
        sample_only: false,
        quiet: !progress,
        in_process: true,
    };
    let code = py.detach(|| cranesim::run::run(args)).map_err(err)?;
    Ok((code, out))
}

/// `cranesim merge OUT SHARD...`: returns the number of rows merged.
#[pyfunction]
#[pyo3(signature = (out, shards, force=false))]
fn merge(py: Python<'_>, out: PathBuf, shards: Vec<PathBuf>, force: bool) -> PyResult<u64> {
    py.detach(|| cranesim::merge::merge(&out, &shards, force, "cranesim.merge (Python)"))
        .map_err(err)
}

#[pymodule]
fn _cranesim(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("CranesimError", m.py().get_type::<CranesimError>())?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add_class::<ArrowStream>()?;
    m.add_function(wrap_pyfunction!(models, m)?)?;
    m.add_function(wrap_pyfunction!(params_json, m)?)?;
    m.add_function(wrap_pyfunction!(metrics_json, m)?)?;
    m.add_function(wrap_pyfunction!(simulate, m)?)?;
    m.add_function(wrap_pyfunction!(run, m)?)?;
    m.add_function(wrap_pyfunction!(merge, m)?)?;
    Ok(())
}
