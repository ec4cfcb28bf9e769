//! `cranesim list` and `cranesim params`.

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

/// `cranesim params MODEL`.
pub fn print_params(model: &dyn Model, json: bool) {
    let entries = model.parameters();
    if json {
        let list: Vec<_> = entries
            .iter()
            .map(|e| {
                serde_json::json!({
                    "path": e.path, "unit": e.info.unit, "default": e.value,
                    "min": e.info.min, "max": e.info.max, "source": e.info.source, "description": e.info.doc,
                })
            })
            .collect();
        println!("{}", serde_json::to_string_pretty(&list).expect("serialisable"));
        return;
    }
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
}
