//! The notebook side (issue 3): a fresh small batch opens in the tools
//! analysts use. Runs `examples/analysis.py` (polars, pyarrow, DuckDB,
//! matplotlib) and executes `examples/analysis.ipynb` headless against it,
//! on a boom file and on a paired file (issue 36 item 7: `harvester-compare`,
//! c2 and c22, split by model). Needs `pip install -r
//! examples/requirements.txt` (`.ci/run` does it).

mod common;

use std::process::Command;

fn python() -> String {
    std::env::var("PYTHON").unwrap_or_else(|_| "python3".into())
}

/// A new scratch directory `{prefix}-{pid}` and `cycles` cycles of
/// `scenario` run into it: (directory, results file, time-series file),
/// named `files`.
fn fresh_batch(
    prefix: &str,
    scenario: &str,
    cycles: &str,
    files: (&str, &str),
) -> (std::path::PathBuf, std::path::PathBuf, std::path::PathBuf) {
    let d = std::env::temp_dir().join(format!("{prefix}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    let (res, ts) = (d.join(files.0), d.join(files.1));
    let o = Command::new(env!("CARGO_BIN_EXE_cranesim"))
        .args(["run", scenario, "--cycles", cycles, "--quiet", "--out"])
        .arg(&res)
        .arg("--timeseries")
        .arg(&ts)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    (d, res, ts)
}

#[test]
fn analysis_script_and_notebook_run_on_a_fresh_batch() {
    let root = env!("CARGO_MANIFEST_DIR");
    let (d, res, ts) = fresh_batch(
        "cranesim-notebook",
        "boom-robustness",
        "32",
        ("results.parquet", "ts.parquet"),
    );
    let check = Command::new(python())
        .args(["-c", "import polars, pyarrow, matplotlib, nbclient, ipykernel"])
        .output();
    assert!(
        check.as_ref().is_ok_and(|o| o.status.success()),
        "the notebook test needs Python with the packages of examples/requirements.txt: pip install -r examples/requirements.txt"
    );
    let plots = d.join("plots");
    let o = Command::new(python())
        .arg(format!("{root}/examples/analysis.py"))
        .arg(&res)
        .arg("--timeseries")
        .arg(&ts)
        .arg("--outdir")
        .arg(&plots)
        .output()
        .unwrap();
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(
        o.status.success(),
        "analysis.py: {out}\n{}",
        String::from_utf8_lossy(&o.stderr)
    );
    assert!(
        out.contains("cbv.psi") && out.contains("Spearman"),
        "the parameter tables are there"
    );
    for png in [
        "oscillation_p2_vs_parameters.png",
        "supply_energy_histogram.png",
        "spearman.png",
        "pressures_vs_time.png",
    ] {
        assert!(
            plots.join(png).metadata().is_ok_and(|m| m.len() > 10_000),
            "{png} drawn"
        );
    }
    assert!(
        out.contains("32 cycles, model boom") && !out.contains("not written"),
        "one model, every plot written: {out}"
    );
    let o = Command::new(python())
        .arg(format!("{root}/examples/run_notebook.py"))
        .arg(&res)
        .arg(&ts)
        .arg("--outdir")
        .arg(d.join("nb"))
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        o.status.success(),
        "notebook: {}\n{err}",
        String::from_utf8_lossy(&o.stdout)
    );
    assert_no_warning("the notebook on the boom file", &err);
    assert!(d.join("nb/spearman.png").is_file(), "the notebook's plots");
    std::fs::remove_dir_all(&d).ok();
}

/// Fails if `stderr` mentions a warning (nbformat's MissingIDFieldWarning
/// for cells without an `id`, a Python warning a cell raised, which
/// `run_notebook.py` repeats on its stderr, or the kernel's own).
fn assert_no_warning(what: &str, stderr: &str) {
    assert!(
        !stderr.to_lowercase().contains("warning"),
        "{what} wrote a warning:\n{stderr}"
    );
}

/// The PNG files under `dir` (one level), by name.
fn pngs(dir: &std::path::Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.ends_with(".png"))
        .collect();
    names.sort();
    names
}

/// Asserts that `dir` holds one figure set: the metric against the
/// parameters, its histogram, the Spearman map and the pressures against
/// time, each non-empty.
fn assert_figure_set(dir: &std::path::Path) {
    let names = pngs(dir);
    for suffix in [
        "_vs_parameters.png",
        "_histogram.png",
        "spearman.png",
        "pressures_vs_time.png",
    ] {
        let n = names.iter().filter(|n| n.ends_with(suffix)).count();
        assert_eq!(n, 1, "one *{suffix} in {}: {names:?}", dir.display());
    }
    for n in &names {
        let len = dir.join(n).metadata().unwrap().len();
        assert!(len > 10_000, "{}/{n} is drawn ({len} bytes)", dir.display());
    }
}

/// A paired file (`harvester-compare`: every cycle runs c2 and c22 on the
/// same draws, one row per cycle and model) is analysed per model by
/// `analysis.py` and the notebook: cycles counted per model, not rows; a
/// Spearman table per model over that model's rows (checked against
/// scipy's on the rows of one model; the unsplit table is refused); a
/// figure set per model, with metrics chosen from the file's units; a plot
/// that cannot be drawn for a model said so; bad files refused in one line.
#[test]
fn analysis_script_and_notebook_split_a_paired_file() {
    let root = env!("CARGO_MANIFEST_DIR");
    let (d, res, ts) = fresh_batch(
        "cranesim-notebook-paired",
        "harvester-compare",
        "4",
        ("h.parquet", "hts.parquet"),
    );
    let plots = d.join("plots");
    let o = Command::new(python())
        .arg(format!("{root}/examples/analysis.py"))
        .arg(&res)
        .arg("--timeseries")
        .arg(&ts)
        .arg("--outdir")
        .arg(&plots)
        .arg("--details")
        .output()
        .unwrap();
    let (out, err) = (
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr),
    );
    assert!(o.status.success(), "analysis.py: {out}\n{err}");
    assert!(
        out.contains("8 rows: 4 cycles per model, 2 models: c2, c22"),
        "cycles per model: {out}"
    );
    for m in ["c2", "c22"] {
        assert!(
            out.contains(&format!("######## model {m}: 4 cycles"))
                && out.contains(&format!("sensitivity of {m}: Spearman"))
                && out.contains(&format!(
                    "strongest sensitivities of {m} (Spearman rank correlation, 4 ok cycles)"
                )),
            "a section and a Spearman table per model ({m}): {out}"
        );
        assert_figure_set(&plots.join(m));
    }
    assert!(!out.contains("not written"), "{out}");
    assert!(
        pngs(&plots).is_empty(),
        "no pooled figures next to the models' folders"
    );

    // The tables per model, by the functions analysis.py uses; then, in the
    // same interpreter (they are its command line, `A.main`): a metric one
    // model lacks is drawn for the other and said why not for it; a file
    // that is not a results file (the time series) and a missing one are
    // refused with one line on stderr, exit status 1.
    let check = format!(
        r#"
import contextlib, io, sys; sys.path.insert(0, "{root}/examples")
import polars as pl, scipy.stats
import analysis as A
results, timeseries, only = sys.argv[1:4]
res = A.load_results(results)
try:
    A.spearman_table(res)
    raise SystemExit("a Spearman table over both models' rows was not refused")
except ValueError as e:
    assert "split_by_model" in str(e), e
parts = A.split_by_model(res)
assert [p.model for p in parts] == ["c2", "c22"], [p.model for p in parts]
for part in parts:
    rows = res.df.filter((pl.col("model") == part.model) & (pl.col("status") == "ok"))
    table = A.spearman_table(part)
    assert table["n"].max() == rows.height == 4, (part.model, table["n"].max(), rows.height)
    scatter, hist = A.default_plot_metrics(part)
    assert part.units[hist] == "J" and A.varying(part, hist), (part.model, hist)
    assert scatter in part.metrics and A.varying(part, scatter), (part.model, scatter)
    for metric in (scatter, hist):
        for p in part.parameters:
            want = scipy.stats.spearmanr(rows[p].to_numpy(), rows[metric].to_numpy()).statistic
            got = table.filter(pl.col("metric") == A.label(metric, part.units))[p][0]
            assert abs(got - round(want, 3)) < 1e-9, (part.model, metric, p, got, want)
lacking = {{p.model: set(res.metrics) - set(p.metrics) for p in parts}}
assert "work_luff" in lacking["c2"] and "chain_tension_max" in lacking["c22"], lacking

def main(*args):
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        code = A.main(list(args))
    return code, out.getvalue(), err.getvalue()

code, out, err = main(results, "--metric", "work_luff", "--outdir", only)
assert code == 0, (out, err)
assert "c2/work_luff_vs_parameters.png: c2: no value of work_luff" in out, out
assert "c2/work_luff_histogram.png: c2: no value of work_luff" in out, out
names = sorted(str(p.relative_to(only)) for p in A.Path(only).rglob("*.png"))
assert names == ["c2/spearman.png", "c22/spearman.png", "c22/work_luff_histogram.png",
                 "c22/work_luff_vs_parameters.png"], names
for args, want in (([timeseries], "is not a cranesim results file"),
                   (["/nonexistent/r.parquet"], "file not found: /nonexistent/r.parquet")):
    code, out, err = main(*args)
    assert code == 1 and want in err and len(err.strip().splitlines()) == 1, (args, code, err)
print("per model ok")
"#
    );
    let o = Command::new(python())
        .args(["-c", &check])
        .arg(&res)
        .arg(&ts)
        .arg(d.join("only"))
        .output()
        .unwrap();
    assert!(
        o.status.success(),
        "{}{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    );

    let executed = d.join("executed.ipynb");
    let o = Command::new(python())
        .arg(format!("{root}/examples/run_notebook.py"))
        .arg(&res)
        .arg(&ts)
        .arg("--outdir")
        .arg(d.join("nb"))
        .arg("--executed")
        .arg(&executed)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        o.status.success(),
        "notebook: {}\n{err}",
        String::from_utf8_lossy(&o.stdout)
    );
    assert_no_warning("the notebook on the paired file", &err);
    let text = std::fs::read_to_string(&executed).unwrap();
    assert!(
        text.contains("4 cycles per model, 2 models: c2, c22"),
        "the notebook counts cycles per model"
    );
    for m in ["c2", "c22"] {
        assert_figure_set(&d.join("nb").join(m));
    }
    std::fs::remove_dir_all(&d).ok();
}

/// An interrupted run's `OUT.parts/` opens as one table in pyarrow
/// (`read_table(dir)`), polars (`read_parquet(dir)`, which refuses a
/// directory holding any file of another extension) and DuckDB, with exactly
/// the finished cycles (issue 7: the manifest used to sit among the parts).
#[test]
fn interrupted_parts_directory_reads_as_a_dataset() {
    let d = std::env::temp_dir().join(format!("cranesim-parts-read-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    let scenario = format!("{}/tests/data/short.toml", env!("CARGO_MANIFEST_DIR"));
    let child = Command::new(env!("CARGO_BIN_EXE_cranesim"))
        .args([
            "run",
            &scenario,
            "--cycles",
            "1500",
            "--jobs",
            "1",
            "--quiet",
            "--out",
            "r.parquet",
        ])
        .current_dir(&d)
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    common::signal_after_first_part(child.id(), &d.join("r.parquet.parts"), 300, "-INT");
    let o = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&o.stderr);
    let saved: u64 = stderr
        .split("interrupted by SIGINT: ")
        .nth(1)
        .and_then(|s| s.split_whitespace().next())
        .and_then(|n| n.parse().ok())
        .unwrap_or_else(|| panic!("no interruption message: {stderr}"));
    let script = r#"
import sys, pyarrow.parquet as pq, polars as pl, duckdb
d = sys.argv[1]
a = pq.read_table(d).num_rows
b = pl.read_parquet(d).height
c = duckdb.sql(f"select count(distinct cycle) from read_parquet('{d}/*.parquet')").fetchall()[0][0]
print(a, b, c)
"#;
    let o = Command::new(python())
        .args(["-c", script])
        .arg(d.join("r.parquet.parts"))
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let counts: Vec<u64> = String::from_utf8_lossy(&o.stdout)
        .split_whitespace()
        .map(|x| x.parse().unwrap())
        .collect();
    assert_eq!(
        counts,
        vec![saved; 3],
        "pyarrow, polars, DuckDB read the {saved} saved cycles"
    );
    std::fs::remove_dir_all(&d).ok();
}

/// `examples/analysis.py`'s plot units handle compound units (issue 12 item
/// 5: `dcv.cv_at` in m^3/(s*Pa^0.5) was drawn 1e5 too small), and its
/// options: `--metric`, `--colour-by` (unknown names refused in one line),
/// a short console summary by default and every table with `--details`.
#[test]
fn analysis_script_units_and_options() {
    let root = env!("CARGO_MANIFEST_DIR");
    let units = format!(
        r#"
import sys; sys.path.insert(0, "{root}/examples")
import analysis as a
u, f = a.plot_unit("m^3/(s*Pa^0.5)")
assert u == "m^3/(s*bar^0.5)" and abs(f / 10**2.5 - 1) < 1e-12, (u, f)
u, f = a.plot_unit("Pa^2*s")
assert u == "bar^2*s" and abs(f / 1e-10 - 1) < 1e-12, (u, f)
u, f = a.plot_unit("J/(Pa*s)/J")
assert u == "kJ/(bar*s)/kJ" and abs(f / 1e5 - 1) < 1e-9, (u, f)
print("units ok")
"#
    );
    let o = Command::new(python()).args(["-c", &units]).output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let d = std::env::temp_dir().join(format!("cranesim-analysis-opts-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    let res = d.join("r.parquet");
    let o = Command::new(env!("CARGO_BIN_EXE_cranesim"))
        .args(["run", "boom-robustness", "--cycles", "24", "--quiet", "--out"])
        .arg(&res)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let script = format!("{root}/examples/analysis.py");
    let run = |extra: &[&str]| {
        Command::new(python())
            .arg(&script)
            .arg(&res)
            .args(["--outdir", d.join("plots").to_str().unwrap()])
            .args(extra)
            .output()
            .unwrap()
    };
    let short = run(&["--metric", "supply_energy", "--colour-by", "cbv.psi"]);
    assert!(
        short.status.success(),
        "{}",
        String::from_utf8_lossy(&short.stderr)
    );
    let text = String::from_utf8_lossy(&short.stdout);
    assert!(
        text.contains("strongest sensitivities") && !text.contains("(SQL)"),
        "{text}"
    );
    assert!(d.join("plots/supply_energy_vs_parameters.png").is_file());
    let long = run(&["--details"]);
    let text = String::from_utf8_lossy(&long.stdout);
    assert!(
        long.status.success() && text.contains("(SQL)") && text.contains("quantile bins"),
        "{text}"
    );
    for (flag, value) in [("--metric", "nosuch"), ("--colour-by", "nosuch.path")] {
        let o = run(&[flag, value]);
        let e = String::from_utf8_lossy(&o.stderr);
        assert!(
            !o.status.success() && e.contains(value) && e.trim().lines().count() == 1,
            "{e}"
        );
    }
    std::fs::remove_dir_all(&d).ok();
}
