//! `cranesim list`, `cranesim params` and `cranesim metrics`.

use engine::sim::Model;
use scenarios::builtin::BUILTIN;
pub use scenarios::models::find;

/// `cranesim list`.
pub fn print_list() {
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
