//! What the commands do with the files they are told to write: every
//! output checked before any work (creatable, never one of the command's
//! inputs nor another of its outputs), Parquet under a Parquet name only,
//! no overwriting without `--force`, and `--resume` of a run that already
//! finished.

use engine::output::check_output_file;
use std::path::Path;

/// Extensions of other formats, refused as output names: the files are
/// always Parquet, and Parquet under a `.csv` name misleads every tool.
const OTHER_FORMATS: [&str; 15] = [
    "csv", "tsv", "txt", "json", "jsonl", "ndjson", "xlsx", "xls", "arrow", "feather", "ipc", "h5", "hdf5",
    "nc", "mat",
];

/// Refuses `path` when its extension names another format.
pub fn check_parquet_name(path: &Path, flag: &str) -> Result<(), String> {
    let Some(ext) = path.extension().and_then(|e| e.to_str()) else {
        return Ok(());
    };
    let lower = ext.to_ascii_lowercase();
    if !OTHER_FORMATS.contains(&lower.as_str()) {
        return Ok(());
    }
    Err(format!(
        "{flag} {}: cranesim writes Parquet, not {lower}; name it {} (and convert if needed: polars `pl.read_parquet(\"x.parquet\").write_csv(\"x.csv\")`, DuckDB `COPY (FROM 'x.parquet') TO 'x.csv'`)",
        path.display(),
        path.with_extension("parquet").display()
    ))
}

/// Refuses to replace an existing `path` unless `force`.
pub fn check_overwrite(path: &Path, flag: &str, force: bool) -> Result<(), String> {
    if force || !path.exists() {
        return Ok(());
    }
    Err(format!(
        "{flag} {}: the file exists; pass --force to overwrite it (or choose another name)",
        path.display()
    ))
}

/// File metadata that make two runs the same run (what `--resume` of a
/// finished file compares).
const SAME_RUN_KEYS: [(&str, &str); 9] = [
    ("cranesim.scenario", "scenario texts"),
    ("cranesim.model", "models"),
    ("cranesim.preset", "presets"),
    ("cranesim.seed", "seeds"),
    ("cranesim.cycles", "cycles"),
    ("cranesim.shard", "shards"),
    ("cranesim.set", "fixed values ([set], --set)"),
    ("cranesim.rao_table", "RAO tables"),
    ("cranesim.sample_only", "--sample-only settings"),
];

/// `--resume` where the results file `out` exists and no parts are left:
/// the run finished. Ok when `out` is this run (nothing to do), an error
/// naming the first field that differs otherwise.
pub fn check_finished_run(out: &Path, metadata: &[(String, String)]) -> Result<(), String> {
    let file = scenarios::analysis::results_file::file_metadata(out)?;
    for (key, what) in SAME_RUN_KEYS {
        let now = metadata.iter().find(|(k, _)| k == key).map(|(_, v)| v.as_str());
        let then = file.get(key).map(String::as_str);
        if now != then {
            let show = |v: Option<&str>| match v {
                Some(v) if v.len() <= 40 && !v.contains('\n') => format!("`{v}`"),
                Some(_) => "another text".to_string(),
                None => "none".to_string(),
            };
            return Err(format!(
                "--resume: {} is a finished run whose {what} differ ({} there, {} now); nothing to resume — pass --force (without --resume) to overwrite it",
                out.display(),
                show(then),
                show(now)
            ));
        }
    }
    Ok(())
}

/// The path `p` resolved for comparison: canonical when it exists; else
/// its folder canonical and its name appended (an output not yet written).
fn resolved(p: &Path) -> std::path::PathBuf {
    if let Ok(c) = p.canonicalize() {
        return c;
    }
    let dir = match p.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    match (dir.canonicalize(), p.file_name()) {
        (Ok(d), Some(name)) => d.join(name),
        _ => std::path::absolute(p).unwrap_or_else(|_| p.to_path_buf()),
    }
}

/// Whether `a` and `b` are the same file: the same canonical path
/// (relative paths, `..` and symbolic links resolved) or, both existing,
/// the same device and inode (a hard link).
pub fn same_file(a: &Path, b: &Path) -> bool {
    use std::os::unix::fs::MetadataExt;
    if resolved(a) == resolved(b) {
        return true;
    }
    match (std::fs::metadata(a), std::fs::metadata(b)) {
        (Ok(x), Ok(y)) => x.dev() == y.dev() && x.ino() == y.ino(),
        _ => false,
    }
}

/// Checks every file one command writes before any work starts: each can
/// be created (its folder exists and is writable, it is no directory:
/// [`check_output_file`]), none is one of the command's `inputs` and no two
/// are the same file. `outputs` and `inputs` are (path, what names it),
/// e.g. `(out, "--out")`, `(scenario, "the scenario file")`.
pub fn check_outputs(outputs: &[(&Path, &str)], inputs: &[(&Path, &str)]) -> Result<(), String> {
    for (i, (path, flag)) in outputs.iter().enumerate() {
        check_output_file(path, flag)?;
        if let Some((_, what)) = inputs.iter().find(|(input, _)| same_file(path, input)) {
            return Err(format!(
                "{flag} {}: the output is also {what}, an input of this command; writing it would destroy the input — choose another name",
                path.display()
            ));
        }
        if let Some((_, other)) = outputs[..i].iter().find(|(q, _)| same_file(path, q)) {
            return Err(format!(
                "{flag} {} is also {other}: two outputs of one command must be different files",
                path.display()
            ));
        }
    }
    Ok(())
}
