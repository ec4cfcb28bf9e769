//! The README's quickstart runs as written (issue 36): every line of its
//! `sh` block with the built binary for `cranesim`, then its Python block
//! (polars, pyarrow) and its SQL (through DuckDB's Python module) on the
//! file the first line wrote, in a scratch folder. A README whose commands
//! or column names drift from the code fails here.

use std::path::Path;
use std::process::Command;

/// The code blocks of `section` (a `## ` heading) of the README, with
/// their language tags.
fn blocks(readme: &str, section: &str) -> Vec<(String, String)> {
    let start = readme
        .find(&format!("## {section}\n"))
        .unwrap_or_else(|| panic!("README has a section {section}"));
    let rest = &readme[start + section.len() + 4..];
    let end = rest.find("\n## ").unwrap_or(rest.len());
    let mut out = Vec::new();
    let mut lines = rest[..end].lines();
    while let Some(l) = lines.next() {
        if let Some(lang) = l.strip_prefix("```") {
            let body: Vec<&str> = lines.by_ref().take_while(|l| !l.starts_with("```")).collect();
            out.push((lang.to_string(), body.join("\n")));
        }
    }
    out
}

#[test]
fn the_readme_quickstart_runs_as_written() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let readme = std::fs::read_to_string(root.join("README.md")).unwrap();
    let b = blocks(&readme, "Quickstart");
    let get = |lang: &str| {
        b.iter()
            .find(|(l, _)| l == lang)
            .unwrap_or_else(|| panic!("a {lang} block in the quickstart"))
            .1
            .clone()
    };
    let dir = std::env::temp_dir().join(format!("cranesim-quickstart-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let sh = get("sh");
    let mut commands = 0;
    for line in sh.lines() {
        let command = line.split('#').next().unwrap().trim();
        if command.is_empty() {
            continue;
        }
        let args: Vec<&str> = command.split_whitespace().collect();
        assert_eq!(args[0], "cranesim", "quickstart line `{line}` runs cranesim");
        let o = Command::new(env!("CARGO_BIN_EXE_cranesim"))
            .args(&args[1..])
            .current_dir(&dir)
            .output()
            .unwrap();
        assert!(
            o.status.success(),
            "`{command}`: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        commands += 1;
    }
    assert!(commands >= 4, "{sh}");
    assert!(dir.join("boom.parquet").is_file() && dir.join("boom.html").is_file());
    // The Python block, then the SQL through DuckDB's Python module.
    let sql = get("sql");
    let sql: String = sql
        .lines()
        .map(|l| l.split("--").next().unwrap())
        .collect::<Vec<_>>()
        .join(" ");
    // Two statements: the counts per status, then the units' JSON.
    let statements: Vec<&str> = sql.split(';').map(str::trim).filter(|s| !s.is_empty()).collect();
    assert_eq!(statements.len(), 2, "{sql}");
    let (counts, units) = (statements[0], statements[1]);
    let script = format!(
        "{}\nassert units['supply_energy'] == 'J', units.get('supply_energy')\nimport duckdb, json\nrows = duckdb.sql({counts:?}).fetchall()\nassert any(r[0] == 'ok' and r[1] > 0 for r in rows), rows\nkv = duckdb.sql({units:?}).fetchall()[0][0]\nkv = json.loads(kv.decode() if isinstance(kv, bytes) else kv)\nassert kv['p_max']['unit'] == 'Pa' and kv == columns, kv['p_max']\nprint('quickstart ok', len(df), rows)\n",
        get("python")
    );
    let o = Command::new("python3")
        .arg("-c")
        .arg(&script)
        .current_dir(&dir)
        .output()
        .expect("python3 runs");
    assert!(
        o.status.success(),
        "the quickstart's Python: {}\n{script}",
        String::from_utf8_lossy(&o.stderr)
    );
    let _ = std::fs::remove_dir_all(&dir);
}
