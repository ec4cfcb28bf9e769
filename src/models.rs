//! `cranesim list`, `cranesim params`, `cranesim metrics` and `cranesim channels`.

use engine::sim::Model;
use scenarios::builtin::BUILTIN;
pub use scenarios::models::find;

/// `cranesim list`; `--json`: [`list_json`].
pub fn print_list(json: bool) {
    if json {
        println!(
            "{}",
            serde_json::to_string_pretty(&list_json()).expect("serialisable")
        );
        return;
    }
    println!("models:");
    for m in scenarios::models::all() {
        println!("  {:<18} {}", m.name(), m.description());
    }
    println!(
        "built-in scenarios (`cranesim show NAME` prints one; the first is the default of `cranesim run`):"
    );
    for (name, text) in BUILTIN {
        let desc = scenarios::scenario::parse(text, name)
            .map(|s| s.description)
            .unwrap_or_default();
        println!("  {name:<18} {desc}");
    }
}

/// What `cranesim list --json` prints: `{models: [{name, description}],
/// scenarios: [{name, description, models}]}`, the scenarios in the order of
/// `cranesim list` (the first is the default of `cranesim run`).
pub fn list_json() -> serde_json::Value {
    let models: Vec<_> = scenarios::models::all()
        .iter()
        .map(|m| serde_json::json!({"name": m.name(), "description": m.description()}))
        .collect();
    let scenarios: Vec<_> = BUILTIN
        .iter()
        .map(|(name, text)| {
            let s = scenarios::scenario::parse(text, name).ok();
            serde_json::json!({
                "name": name,
                "description": s.as_ref().map(|s| s.description.clone()).unwrap_or_default(),
                "models": s.and_then(|s| s.model_names().ok()).unwrap_or_default(),
            })
        })
        .collect();
    serde_json::json!({"models": models, "scenarios": scenarios})
}

/// `cranesim channels MODEL`: every channel the model records (name, unit,
/// meaning), in the column order of `simulate --out` after `t`; `--json`:
/// [`channels_json`].
pub fn print_channels(model: &dyn Model, json: bool) {
    if json {
        println!(
            "{}",
            serde_json::to_string_pretty(&channels_json(model)).expect("serialisable")
        );
        return;
    }
    let channels = model.channels();
    let w = channels.iter().map(|c| c.name.len()).max().unwrap_or(7).max(7);
    let u = channels.iter().map(|c| c.unit.len()).max().unwrap_or(4).max(4);
    println!("{:<w$}  {:<u$}  meaning", "channel", "unit");
    println!("{:<w$}  {:<u$}  simulated time", "t", "s");
    for c in &channels {
        println!("{:<w$}  {:<u$}  {}", c.name, c.unit, c.doc);
    }
    println!(
        "({} channels; `cranesim simulate {} --out ts.parquet` writes them, one row per --record-interval)",
        channels.len(),
        model.name()
    );
}

/// What `cranesim channels MODEL --json` prints: `{model, channels: [{name,
/// unit, description}]}` (without the time column `t` [s]).
pub fn channels_json(model: &dyn Model) -> serde_json::Value {
    let list: Vec<_> = model
        .channels()
        .iter()
        .map(|c| serde_json::json!({"name": c.name, "unit": c.unit, "description": c.doc}))
        .collect();
    serde_json::json!({"model": model.name(), "channels": list})
}

/// `cranesim params MODEL`: the parameters, then the presets (name,
/// description, each `path = value`). `--json`: one object, `model`,
/// `parameters` (one object per path: `path`, `unit`, `default`, `min`,
/// `max`, `source`, `description`) and `presets` (`name`, `description`,
/// `values`: a list of `{path, value}` in the preset's order).
pub fn print_params(model: &dyn Model, json: bool) {
    if json {
        let all = params_json(model);
        println!("{}", serde_json::to_string_pretty(&all).expect("serialisable"));
        return;
    }
    print_params_table(model);
}

/// What `cranesim params MODEL --json` prints: `model`, `parameters` and
/// `presets` (see [`print_params`]).
pub fn params_json(model: &dyn Model) -> serde_json::Value {
    let entries = model.parameters();
    let presets = model.presets();
    let presets: Vec<_> = presets
        .iter()
        .map(|p| {
            let values: Vec<_> = p
                .values
                .iter()
                .map(|(path, value)| serde_json::json!({"path": path, "value": value}))
                .collect();
            serde_json::json!({"name": p.name, "description": p.description, "values": values})
        })
        .collect();
    let list: Vec<_> = entries
        .iter()
        .map(|e| {
            serde_json::json!({
                "path": e.path, "unit": e.info.unit, "default": e.value,
                "min": e.info.min, "max": e.info.max, "source": e.info.source, "description": e.info.doc,
            })
        })
        .collect();
    serde_json::json!({"model": model.name(), "parameters": list, "presets": presets})
}

fn print_params_table(model: &dyn Model) {
    let entries = model.parameters();
    let presets = model.presets();
    let w = entries.iter().map(|e| e.path.len()).max().unwrap_or(4);
    println!(
        "{:<w$}  {:<14} {:>12}  {:<25} source / description",
        "path", "unit", "default", "bounds"
    );
    for e in &entries {
        let bounds = format!("[{}, {}]", e.info.min, e.info.max);
        println!(
            "{:<w$}  {:<14} {:>12}  {:<25} {} — {}",
            e.path,
            e.info.unit,
            format!("{}", e.value),
            bounds,
            e.info.source,
            e.info.doc
        );
    }
    if presets.is_empty() {
        println!("presets: none");
        return;
    }
    println!("presets (`--preset NAME`; applied before [set] and --set):");
    for p in &presets {
        println!("  {} — {}", p.name, p.description);
        for (path, value) in &p.values {
            println!("    {path} = {value}");
        }
    }
}

/// `cranesim metrics MODEL`: every metric the model reports (name, unit,
/// meaning), in the order of the results columns; `--json`: `{model,
/// metrics: [{name, unit, description}]}`.
pub fn print_metrics(model: &dyn Model, json: bool) {
    let metrics = model.metrics();
    if json {
        let all = metrics_json(model);
        println!("{}", serde_json::to_string_pretty(&all).expect("serialisable"));
        return;
    }
    let w = metrics.iter().map(|m| m.name.len()).max().unwrap_or(6).max(6);
    let u = metrics.iter().map(|m| m.unit.len()).max().unwrap_or(4).max(4);
    println!("{:<w$}  {:<u$}  meaning", "metric", "unit");
    for m in &metrics {
        println!("{:<w$}  {:<u$}  {}", m.name, m.unit, m.doc);
    }
    println!(
        "({} metrics; keep some with `metrics = [...]` in a scenario, all by default)",
        metrics.len()
    );
}

/// What `cranesim metrics MODEL --json` prints: `{model, metrics: [{name,
/// unit, description}]}`.
pub fn metrics_json(model: &dyn Model) -> serde_json::Value {
    let list: Vec<_> = model
        .metrics()
        .iter()
        .map(|m| serde_json::json!({"name": m.name, "unit": m.unit, "description": m.doc}))
        .collect();
    serde_json::json!({"model": model.name(), "metrics": list})
}
