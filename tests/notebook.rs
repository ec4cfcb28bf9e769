//! The notebook side (issue 3): a fresh small batch opens in the tools
//! analysts use. Runs `examples/analysis.py` (polars, pyarrow, DuckDB,
//! matplotlib) and executes `examples/analysis.ipynb` headless against it.
//! Needs `pip install -r examples/requirements.txt` (`.ci/run` does it).

mod common;

use std::process::Command;

fn python() -> String {
    std::env::var("PYTHON").unwrap_or_else(|_| "python3".into())
}

#[test]
fn analysis_script_and_notebook_run_on_a_fresh_batch() {
    let root = env!("CARGO_MANIFEST_DIR");
    let d = std::env::temp_dir().join(format!("cranesim-notebook-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    let (res, ts) = (d.join("results.parquet"), d.join("ts.parquet"));
    let o = Command::new(env!("CARGO_BIN_EXE_cranesim"))
        .args(["run", "boom-robustness", "--cycles", "32", "--quiet", "--out"])
        .arg(&res)
        .arg("--timeseries")
        .arg(&ts)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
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
        "pressures_vs_time.png",
    ] {
        assert!(
            plots.join(png).metadata().is_ok_and(|m| m.len() > 10_000),
            "{png} drawn"
        );
    }
    let o = Command::new(python())
        .arg(format!("{root}/examples/run_notebook.py"))
        .arg(&res)
        .arg(&ts)
        .arg("--outdir")
        .arg(d.join("nb"))
        .output()
        .unwrap();
    assert!(
        o.status.success(),
        "notebook: {}\n{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    );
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
