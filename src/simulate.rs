//! `cranesim simulate MODEL [--preset NAME] [--set path=value]... [--out ts.parquet [--force]] [--json]`.

use engine::params::ParamError;
use engine::sim::RunOptions;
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

/// Runs one cycle (the model's defaults, then the preset, then `set`) and
/// reports it; `out` is the channel file and whether it may be overwritten.
pub fn run(
    model: &str,
    preset: Option<&str>,
    set_file: Option<&Path>,
    set: &[String],
    out: Option<(&Path, bool)>,
    record_interval: f64,
    json: bool,
) -> Result<(), String> {
    let model = crate::models::find(model)?;
    let mut overrides = match preset {
        Some(name) => engine::sim::preset_overrides(model, name)?,
        None => Vec::new(),
    };
    if let Some(f) = set_file {
        overrides.extend(read_set_file(f)?);
    }
    overrides.extend(parse_overrides(set)?);
    if let Some((path, force)) = out {
        engine::output::check_output_file(path, "--out")?;
        crate::outputs::check_parquet_name(path, "--out")?;
        crate::outputs::check_overwrite(path, "--out", force)?;
    }
    let out = out.map(|(p, _)| p);
    if !(record_interval.is_finite() && record_interval > 0.0) {
        return Err(format!(
            "--record-interval must be a positive number of seconds, got {record_interval}"
        ));
    }
    let opts = RunOptions::recording(out.map(|_| record_interval));
    let start = std::time::Instant::now();
    let result = model.simulate(&overrides, &opts).map_err(|e| e.to_string())?;
    let wall = start.elapsed().as_secs_f64();
    if let Some(path) = out {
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
        meta.extend(
            overrides
                .iter()
                .map(|(p, v)| (format!("cranesim.set.{p}"), v.to_string())),
        );
        engine::output::write_recording(path, &result.recording, &meta)?;
    }
    if json {
        // The metrics by name (the contract since issue 2), and beside them
        // `units`: each metric's unit (SI, `-` dimensionless).
        // Every declared metric is a key; one the run left out as not
        // applicable (e.g. a tracking error in open loop) is null.
        let mut obj = serde_json::Map::new();
        let mut units = serde_json::Map::new();
        for d in model.metrics() {
            let value = result
                .metric(d.name)
                .map_or(serde_json::Value::Null, |v| serde_json::json!(v));
            obj.insert(d.name.to_string(), value);
            units.insert(d.name.to_string(), serde_json::json!(d.unit));
        }
        for m in &result.metrics {
            if !obj.contains_key(m.name) {
                obj.insert(m.name.to_string(), serde_json::json!(m.value));
                units.insert(m.name.to_string(), serde_json::json!(m.unit));
            }
        }
        obj.insert("units".to_string(), serde_json::Value::Object(units));
        println!("{}", serde_json::Value::Object(obj));
    } else {
        println!("model {} — {:.2} s wall", model.name(), wall);
        for m in &result.metrics {
            println!("  {:<28} {:>14.6e} {}", m.name, m.value, m.unit);
        }
        if let Some(path) = out {
            println!("channels written to {}", path.display());
        }
    }
    Ok(())
}
