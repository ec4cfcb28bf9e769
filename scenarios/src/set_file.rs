//! `--set-file FILE`: a TOML file holding one `[set]` table of parameter
//! overrides, as `cranesim diagnose --write-set` and `cranesim optimize
//! --best` write them (issue 11 item 6).

use std::path::Path;

/// The `[set]` table of a TOML file (what `cranesim diagnose --write-set`
/// and `cranesim optimize --best` write): `"path" = number` entries; any
/// other top-level key or a non-number is refused, naming it.
pub fn read_set_file(path: &Path) -> Result<Vec<(String, f64)>, String> {
    let what = format!("--set-file {}", path.display());
    let text = std::fs::read_to_string(path).map_err(|e| match e.kind() {
        std::io::ErrorKind::NotFound => format!("{what}: file not found"),
        _ => format!("{what}: cannot read: {e}"),
    })?;
    let doc: toml::Table = toml::from_str(&text).map_err(|e| format!("{what}: {}", e.message().trim()))?;
    if let Some(k) = doc.keys().find(|k| *k != "set") {
        return Err(format!(
            "{what}: unknown key `{k}`; the file holds one [set] table of \"path\" = number"
        ));
    }
    let Some(toml::Value::Table(set)) = doc.get("set") else {
        return Err(format!("{what}: no [set] table"));
    };
    set.iter()
        .map(|(k, v)| match v {
            toml::Value::Float(x) => Ok((k.clone(), *x)),
            toml::Value::Integer(i) => Ok((k.clone(), *i as f64)),
            _ => Err(format!("{what}: [set] `{k}` is not a number")),
        })
        .collect()
}
