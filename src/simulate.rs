//! `cranesim simulate MODEL [--preset NAME] [--set path=value]... [--out ts.parquet [--force]] [--json]`.

use engine::params::ParamError;
use engine::sim::{CycleOutput, Model, RunOptions};
use std::path::Path;

/// Parses `path=value` overrides, naming the bad one on error.
pub fn parse_overrides(set: &[String]) -> Result<Vec<(String, f64)>, String> {
    set.iter()
        .map(|s| {
            let (path, text) = s
                .split_once('=')
                .ok_or_else(|| ParamError::Malformed { text: s.clone() }.to_string())?;
            let value: f64 = text.trim().parse().map_err(|_| {
                ParamError::NotANumber {
                    path: path.trim().to_string(),
                    text: text.trim().to_string(),
                }
                .to_string()
            })?;
            Ok((path.trim().to_string(), value))
        })
        .collect()
}

pub use scenarios::set_file::read_set_file;

/// The overrides of one cycle, in the order they apply: the preset's, the
/// set file's `[set]`, then `set` (a later value of a path wins).
pub fn overrides(
    model: &dyn Model,
    preset: Option<&str>,
    set_file: Option<&Path>,
    set: Vec<(String, f64)>,
) -> Result<Vec<(String, f64)>, String> {
    let mut overrides = match preset {
        Some(name) => engine::sim::preset_overrides(model, name)?,
        None => Vec::new(),
    };
    if let Some(f) = set_file {
        overrides.extend(read_set_file(f)?);
    }
    overrides.extend(set);
    Ok(overrides)
}

/// A cycle's metrics as (name, unit, value): every metric the model
/// declares, in its order, `None` where the run left it out as not
/// applicable, then any the run added beyond the declaration.
pub fn metric_values(
    model: &dyn Model,
    result: &CycleOutput,
) -> Vec<(&'static str, &'static str, Option<f64>)> {
    let mut out: Vec<(&'static str, &'static str, Option<f64>)> = model
        .metrics()
        .iter()
        .map(|d| (d.name, d.unit, result.metric(d.name).filter(|v| v.is_finite())))
        .collect();
    for m in &result.metrics {
        if !out.iter().any(|(n, _, _)| *n == m.name) {
            out.push((m.name, m.unit, Some(m.value).filter(|v| v.is_finite())));
        }
    }
    out
}

/// The options of one simulated cycle: recording at `record_interval`
/// (`None`: not at all), on the vessel RAOs of the table `rao_table` if
/// given (refused for a model without a vessel).
pub fn options(
    model: &dyn Model,
    record_interval: Option<f64>,
    rao_table: Option<&Path>,
) -> Result<RunOptions, String> {
    let vessel_rao = match rao_table {
        Some(path) => {
            scenarios::rao_table::check_model(model)?;
            Some(scenarios::rao_table::load(path)?.table)
        }
        None => None,
    };
    Ok(RunOptions {
        vessel_rao,
        ..RunOptions::recording(record_interval)
    })
}

/// Exit code of `simulate` when the cycle finished but broke a physics
/// bound (`engine::sim::guard`): its metrics and channels are printed and
/// written, the reason goes to stderr. Distinct from the input-error code 1
/// and from `run`'s too-many-failed 3.
pub const INVALID_CYCLE_EXIT: u8 = 4;

/// The results file's status word of a failed cycle's `cause`.
fn status_of(cause: &engine::sim::ModelError) -> &'static str {
    match cause {
        engine::sim::ModelError::TimedOut { .. } => "timeout",
        _ => "diverged",
    }
}

/// Runs one cycle (the model's defaults, then the preset, then `set`) and
/// reports it; `out` is the channel file and whether it may be overwritten.
/// Returns the exit code: 0, or [`INVALID_CYCLE_EXIT`].
#[allow(clippy::too_many_arguments)]
pub fn run(
    model: &str,
    preset: Option<&str>,
    set_file: Option<&Path>,
    set: &[String],
    rao_table: Option<&Path>,
    out: Option<(&Path, bool)>,
    record_interval: f64,
    json: bool,
) -> Result<u8, String> {
    let model = crate::models::find(model)?;
    let overrides = overrides(model, preset, set_file, parse_overrides(set)?)?;
    if let Some((path, force)) = out {
        let mut inputs = vec![];
        inputs.extend(set_file.map(|p| (p, "the --set-file")));
        inputs.extend(rao_table.map(|p| (p, "the --rao-table")));
        crate::outputs::check_outputs(&[(path, "--out")], &inputs)?;
        crate::outputs::check_parquet_name(path, "--out")?;
        crate::outputs::check_overwrite(path, "--out", force)?;
    }
    let out = out.map(|(p, _)| p);
    if !(record_interval.is_finite() && record_interval > 0.0) {
        return Err(format!(
            "--record-interval must be a positive number of seconds, got {record_interval}"
        ));
    }
    let opts = options(model, out.map(|_| record_interval), rao_table)?;
    let start = std::time::Instant::now();
    let result = model.simulate(&overrides, &opts);
    let wall = start.elapsed().as_secs_f64();
    let meta = |status: &str| {
        let mut meta = vec![
            (
                "cranesim.version".to_string(),
                env!("CARGO_PKG_VERSION").to_string(),
            ),
            ("cranesim.model".to_string(), model.name().to_string()),
            (
                "cranesim.preset".to_string(),
                preset.unwrap_or_default().to_string(),
            ),
            (
                "cranesim.command".to_string(),
                std::env::args().collect::<Vec<_>>().join(" "),
            ),
        ];
        if let Some(path) = rao_table {
            meta.push(("cranesim.rao_table".to_string(), path.display().to_string()));
        }
        meta.extend(
            overrides
                .iter()
                .map(|(p, v)| (format!("cranesim.set.{p}"), v.to_string())),
        );
        meta.push(("cranesim.status".to_string(), status.to_string()));
        meta
    };
    let result = match result {
        Ok(r) => r,
        Err(e) => {
            // A diverged or timed-out cycle (issue 36 item 3): its channels
            // up to the failure still go to --out, flagged in the metadata.
            if let (Some(path), Some(trace)) = (out, e.trace()) {
                let mut m = meta(status_of(e.cause()));
                m.push(("cranesim.failure".to_string(), e.to_string()));
                engine::output::write_recording(path, trace, &m)?;
                let end = trace.time.last().copied().unwrap_or(0.0);
                return Err(format!(
                    "{e}\n(the channels up to t = {end:.3} s are written to {}, flagged cranesim.status = {} in its metadata)",
                    path.display(),
                    status_of(e.cause())
                ));
            }
            return Err(e.to_string());
        }
    };
    if let Some(path) = out {
        let status = if result.violations.is_empty() {
            "ok"
        } else {
            "invalid"
        };
        engine::output::write_recording(path, &result.recording, &meta(status))?;
    }
    if json {
        // `metrics`: every declared metric by name, null for one the run
        // left out as not applicable (e.g. a tracking error in open loop);
        // `units`: each metric's unit (SI, `-` dimensionless);
        // `undefined_metrics`: why each null metric has no value (issue 36
        // item 5). The metrics also stay top-level keys, the contract since
        // issue 2 that scripts read.
        let mut obj = serde_json::Map::new();
        let mut metrics = serde_json::Map::new();
        let mut units = serde_json::Map::new();
        let mut undefined = serde_json::Map::new();
        for (name, unit, value) in metric_values(model, &result) {
            if value.is_none() {
                undefined.insert(name.to_string(), serde_json::json!(result.why_no_value(name)));
            }
            obj.insert(name.to_string(), serde_json::json!(value));
            metrics.insert(name.to_string(), serde_json::json!(value));
            units.insert(name.to_string(), serde_json::json!(unit));
        }
        obj.insert("model".to_string(), serde_json::json!(model.name()));
        obj.insert("metrics".to_string(), serde_json::Value::Object(metrics));
        obj.insert("units".to_string(), serde_json::Value::Object(units));
        obj.insert(
            "undefined_metrics".to_string(),
            serde_json::Value::Object(undefined),
        );
        println!("{}", serde_json::Value::Object(obj));
    } else {
        println!("model {} — {:.2} s wall", model.name(), wall);
        for (name, unit, value) in metric_values(model, &result) {
            match value {
                Some(v) => println!("  {name:<28} {v:>14.6e} {unit}"),
                None => println!("  {name:<28} {:>14} ({})", "-", result.why_no_value(name)),
            }
        }
        if let Some(path) = out {
            println!("channels written to {}", path.display());
        }
    }
    if result.violations.is_empty() {
        return Ok(0);
    }
    eprintln!(
        "invalid: the cycle broke physics ({}); its metrics above are not a result a real crane could produce",
        engine::sim::guard::describe(&result.violations)
    );
    Ok(INVALID_CYCLE_EXIT)
}
