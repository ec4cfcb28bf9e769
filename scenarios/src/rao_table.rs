//! A vessel's tabulated RAOs for a run (issue 10 item 2): the CSV of
//! `engine::vessel::table` named by a scenario's `rao_table` or by
//! `--rao-table`, loaded once and shared by every cycle, with the file's
//! SHA-256 so that resuming or merging refuses a run whose table changed.

use engine::sim::Model;
use engine::vessel::RaoTable;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// A loaded table and where it came from.
#[derive(Clone, Debug, PartialEq)]
pub struct LoadedRaoTable {
    /// The file as named (for messages and metadata).
    pub path: PathBuf,
    /// The parsed table.
    pub table: Arc<RaoTable>,
    /// SHA-256 of the file's bytes (hex).
    pub sha256: String,
}

impl LoadedRaoTable {
    /// `PATH sha256:HEX`: the run metadata `cranesim.rao_table`.
    pub fn id(&self) -> String {
        format!("{} sha256:{}", self.path.display(), self.sha256)
    }
}

/// Reads and parses the RAO table at `path`; errors are one line naming
/// the file (and the row and column of a malformed cell).
pub fn load(path: &Path) -> Result<LoadedRaoTable, String> {
    let bytes = std::fs::read(path).map_err(|e| format!("RAO table {}: cannot read: {e}", path.display()))?;
    let text = std::str::from_utf8(&bytes)
        .map_err(|_| format!("RAO table {}: not UTF-8 text (a CSV is expected)", path.display()))?;
    let table = RaoTable::parse(&path.display().to_string(), text).map_err(|e| format!("RAO table {e}"))?;
    Ok(LoadedRaoTable {
        path: path.to_path_buf(),
        table: Arc::new(table),
        sha256: crate::parts::sha256_hex(&bytes),
    })
}

/// The table of a run: `cli` (`--rao-table`, relative to the working
/// directory) if given, else the scenario's `rao_table` relative to the
/// directory of the scenario file `origin` (the working directory for a
/// built-in); checked against `models`, each of which must have a vessel.
pub fn for_run(
    cli: Option<&Path>,
    scenario: Option<&str>,
    origin: &str,
    models: &[&dyn Model],
) -> Result<Option<LoadedRaoTable>, String> {
    let path = match (cli, scenario) {
        (Some(p), _) => p.to_path_buf(),
        (None, Some(s)) if origin.starts_with("built-in:") => PathBuf::from(s),
        (None, Some(s)) => Path::new(origin).parent().unwrap_or(Path::new("")).join(s),
        (None, None) => return Ok(None),
    };
    for m in models {
        check_model(*m)?;
    }
    load(&path).map(Some)
}

/// Refuses a model without a vessel (no `vessel.*` parameters).
pub fn check_model(model: &dyn Model) -> Result<(), String> {
    if model.parameters().iter().any(|e| e.path.starts_with("vessel.")) {
        Ok(())
    } else {
        Err(format!(
            "rao_table: model `{}` stands on no vessel (it has no vessel.* parameters); RAO tables apply to knuckle and ahc",
            model.name()
        ))
    }
}
