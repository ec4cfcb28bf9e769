//! The model registry and `cranesim list` / `cranesim params`.

use engine::sim::Model;
use offshore::boom::BoomModel;

/// Every model the binary knows.
pub fn all() -> Vec<&'static dyn Model> {
    vec![&BoomModel]
}

/// The model called `name`, or an error listing the known ones.
pub fn find(name: &str) -> Result<&'static dyn Model, String> {
    all().into_iter().find(|m| m.name() == name).ok_or_else(|| {
        let known: Vec<_> = all().iter().map(|m| m.name()).collect();
        format!("unknown model `{name}`; known models: {}", known.join(", "))
    })
}

/// `cranesim list`.
pub fn print_list() {
    println!("models:");
    for m in all() {
        println!("  {:<10} {}", m.name(), m.description());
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
        println!(
            "{}",
            serde_json::to_string_pretty(&list).expect("serialisable")
        );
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
