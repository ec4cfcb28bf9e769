//! `cranesim merge OUT SHARD... [--force]`: the checks and joining are
//! `scenarios::merge`; this is the command's front (output name, overwrite).

use std::path::{Path, PathBuf};

/// `cranesim merge OUT SHARD... [--force]`.
pub fn run(out: &Path, shards: &[PathBuf], force: bool) -> Result<(), String> {
    let command = std::env::args().collect::<Vec<_>>().join(" ");
    let rows = merge(out, shards, force, &command)?;
    println!(
        "merged {} shard file(s), {rows} rows, into {}",
        shards.len(),
        out.display()
    );
    Ok(())
}

/// Checks the output name (`.parquet`, not overwritten without `force`) and
/// merges `shards` into `out`, recording `command` in its metadata; returns
/// the rows written.
pub fn merge(out: &Path, shards: &[PathBuf], force: bool, command: &str) -> Result<u64, String> {
    if out.extension().is_none_or(|e| e != "parquet") {
        return Err(format!(
            "{}: the merged file must be a .parquet file",
            out.display()
        ));
    }
    let inputs: Vec<(&Path, &str)> = shards
        .iter()
        .map(|s| (s.as_path(), "one of the shards"))
        .collect();
    crate::outputs::check_outputs(&[(out, "OUT")], &inputs)?;
    crate::outputs::check_overwrite(out, "OUT", force)?;
    scenarios::merge::merge(out, shards, command)
}
