//! Defaults that do not surprise (issue 12 item 4), driven through the real
//! binary: failed batches exit non-zero after writing, `--resume` of a
//! finished run, no overwriting without `--force`, time-based checkpoints,
//! the grid-repeat warning, non-Parquet names refused, `cranesim metrics`,
//! commented examples in `show`, units in `simulate --json`.

mod common;

use common::{cranesim, table};
use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::time::{Duration, Instant};

fn short() -> String {
    format!("{}/tests/data/short.toml", env!("CARGO_MANIFEST_DIR"))
}

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("cranesim-defaults-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn err(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn out(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// `short.toml` with `extra` appended to its header (before the tables).
fn variant(d: &Path, name: &str, header: &str, tables: &str) -> PathBuf {
    let body = std::fs::read_to_string(short()).unwrap();
    let f = d.join(name);
    std::fs::write(
        &f,
        body.replace("seed = 7", &format!("seed = 7\n{header}")) + tables,
    )
    .unwrap();
    f
}

#[test]
fn failed_batches_exit_non_zero_after_writing_their_file() {
    let d = scratch("failed");
    // Every cycle times out.
    let all = variant(&d, "all.toml", "wall_time_budget = 1e-9", "");
    let r = d.join("all.parquet");
    for extra in [vec![], vec!["--max-failed", "1"]] {
        let _ = std::fs::remove_file(&r);
        let mut args = vec!["run", s(&all), "--cycles", "4", "--quiet", "--out", s(&r)];
        args.extend(extra.iter().copied());
        let o = cranesim(&args);
        assert_eq!(o.status.code(), Some(3), "{args:?}: {}", err(&o));
        assert_eq!(table(&r).num_rows(), 4, "the file is written first");
        let e = err(&o);
        assert_eq!(e.lines().count(), 1, "{e}");
        assert!(
            e.starts_with("error: 4 of 4 rows failed (4 timeout)")
                && e.contains("every row")
                && e.contains("all.parquet"),
            "{e}"
        );
    }
    // Some cycles diverge (a 10 bar pressure bound): the default tolerates
    // up to half, --max-failed 0 none.
    let some = variant(
        &d,
        "some.toml",
        "",
        "\n[vary.\"numerics.max_pressure\"]\ndist = \"choice\"\nvalues = [1.0e6, 1.0e9]\nweights = [1.0, 3.0]\n",
    );
    let r = d.join("some.parquet");
    let o = cranesim(&["run", s(&some), "--cycles", "16", "--quiet", "--out", s(&r)]);
    let status = table(&r);
    let st = status.column_by_name("status").unwrap();
    let st = st.as_any().downcast_ref::<arrow_array::StringArray>().unwrap();
    let failed = st.iter().filter(|x| *x == Some("diverged")).count();
    assert!(failed > 0 && failed * 2 <= 16, "{failed} of 16 diverged");
    assert!(
        o.status.success(),
        "{failed} of 16 failed is within the default 0.5: {}",
        err(&o)
    );
    let o = cranesim(&[
        "run",
        s(&some),
        "--cycles",
        "16",
        "--quiet",
        "--out",
        s(&r),
        "--force",
        "--max-failed",
        "0",
    ]);
    assert_eq!(o.status.code(), Some(3), "{}", err(&o));
    assert!(err(&o).contains("more than --max-failed 0"), "{}", err(&o));
    let o = cranesim(&["run", s(&some), "--out", s(&r), "--force", "--max-failed", "1.5"]);
    assert!(
        !o.status.success() && err(&o).contains("--max-failed 1.5"),
        "{}",
        err(&o)
    );
}

#[test]
fn existing_outputs_need_force_and_a_finished_run_is_not_resumed() {
    let d = scratch("force");
    let (r, ts) = (d.join("r.parquet"), d.join("ts.parquet"));
    let sc = short();
    let base = [
        "run",
        sc.as_str(),
        "--cycles",
        "6",
        "--quiet",
        "--out",
        s(&r),
        "--timeseries",
        s(&ts),
    ];
    let o = cranesim(&base);
    assert!(o.status.success(), "{}", err(&o));
    let before = std::fs::read(&r).unwrap();
    // Again: refused, naming the file; nothing touched.
    let o = cranesim(&base);
    assert!(!o.status.success());
    let e = err(&o);
    assert!(
        e.starts_with("error: --out")
            && e.contains("r.parquet")
            && e.contains("--force")
            && e.lines().count() == 1,
        "{e}"
    );
    assert_eq!(std::fs::read(&r).unwrap(), before);
    // Only the time series exists: refused too.
    let r2 = d.join("r2.parquet");
    let o = cranesim(&[
        "run",
        &sc,
        "--cycles",
        "6",
        "--quiet",
        "--out",
        s(&r2),
        "--timeseries",
        s(&ts),
    ]);
    assert!(!o.status.success() && err(&o).contains("--timeseries") && err(&o).contains("ts.parquet"));
    assert!(!r2.exists());
    // --resume of the finished run: nothing to do, and it says so.
    let mut resume = base.to_vec();
    resume.push("--resume");
    let o = cranesim(&resume);
    assert!(o.status.success(), "{}", err(&o));
    assert!(
        out(&o).contains("nothing to resume") && out(&o).contains("complete"),
        "{}",
        out(&o)
    );
    assert_eq!(std::fs::read(&r).unwrap(), before, "results unchanged");
    // --resume with another seed: that file is another run.
    let mut other = resume.clone();
    other.extend(["--seed", "8"]);
    let o = cranesim(&other);
    assert!(!o.status.success());
    assert!(
        err(&o).contains("seed") && err(&o).contains("--force"),
        "{}",
        err(&o)
    );
    // --force overwrites.
    let mut force = base.to_vec();
    force.extend(["--force", "--seed", "8"]);
    let o = cranesim(&force);
    assert!(o.status.success(), "{}", err(&o));
    assert_ne!(std::fs::read(&r).unwrap(), before);
    // simulate --out as well.
    let ch = d.join("ch.parquet");
    std::fs::write(&ch, "keep me").unwrap();
    let o = cranesim(&["simulate", "boom", "--out", s(&ch)]);
    assert!(!o.status.success() && err(&o).contains("ch.parquet") && err(&o).contains("--force"));
    assert_eq!(std::fs::read_to_string(&ch).unwrap(), "keep me");
    let o = cranesim(&["simulate", "boom", "--out", s(&ch), "--force"]);
    assert!(o.status.success(), "{}", err(&o));
}

#[test]
fn a_short_run_killed_before_256_cycles_keeps_its_checkpoint() {
    let d = scratch("checkpoint");
    let sc = short();
    let (r, full) = (d.join("r.parquet"), d.join("full.parquet"));
    let o = cranesim(&["run", &sc, "--cycles", "250", "--quiet", "--out", s(&full)]);
    assert!(o.status.success(), "{}", err(&o));
    let child = Command::new(env!("CARGO_BIN_EXE_cranesim"))
        .args([
            "run",
            &sc,
            "--cycles",
            "250",
            "--jobs",
            "1",
            "--quiet",
            "--checkpoint-interval",
            "0.1",
        ])
        .args(["--out", s(&r)])
        .spawn()
        .unwrap();
    let partial = d.join("r.parquet.parts").join("partial-000000000000.parquet");
    let t0 = Instant::now();
    while !partial.exists() {
        assert!(t0.elapsed() < Duration::from_secs(60), "no checkpoint written");
        std::thread::sleep(Duration::from_millis(5));
    }
    common::send_signal(child.id(), "-KILL");
    let o = child.wait_with_output().unwrap();
    assert_eq!(o.status.code(), None, "killed");
    assert!(!r.exists());
    let saved = table(&partial).num_rows();
    assert!(saved > 0 && saved < 250, "{saved} cycles saved");
    let o = cranesim(&[
        "run",
        &sc,
        "--cycles",
        "250",
        "--jobs",
        "1",
        "--quiet",
        "--checkpoint-interval",
        "0.1",
        "--out",
        s(&r),
        "--resume",
    ]);
    assert!(o.status.success(), "{}", err(&o));
    assert!(out(&o).contains("resumed from an earlier run"), "{}", out(&o));
    assert_eq!(table(&r), table(&full), "resumed = uninterrupted");
    let o = cranesim(&[
        "run",
        &sc,
        "--checkpoint-interval",
        "0",
        "--out",
        s(&d.join("x.parquet")),
    ]);
    assert!(!o.status.success() && err(&o).contains("--checkpoint-interval 0"));
}

#[test]
fn a_grid_smaller_than_cycles_warns_that_rows_repeat() {
    let d = scratch("grid");
    let r = d.join("g.parquet");
    let o = cranesim(&[
        "run",
        "boom-load-range",
        "--sample-only",
        "--quiet",
        "--cycles",
        "100",
        "--out",
        s(&r),
    ]);
    assert!(o.status.success(), "{}", err(&o));
    let e = err(&o);
    assert!(
        e.contains("warning:")
            && e.contains("48 points")
            && e.contains("`cycles` = 100")
            && e.contains("2-3 times"),
        "{e}"
    );
    let o = cranesim(&[
        "run",
        "boom-load-range",
        "--sample-only",
        "--quiet",
        "--out",
        s(&r),
        "--force",
    ]);
    assert!(o.status.success() && !err(&o).contains("warning"), "{}", err(&o));
}

#[test]
fn non_parquet_output_names_are_refused() {
    let d = scratch("csv");
    let sc = short();
    for (args, flag) in [
        (vec!["run", sc.as_str(), "--out", "x.csv"], "--out"),
        (
            vec!["run", sc.as_str(), "--out", "x.parquet", "--timeseries", "t.CSV"],
            "--timeseries",
        ),
        (vec!["simulate", "boom", "--out", "x.json"], "--out"),
    ] {
        let o = Command::new(env!("CARGO_BIN_EXE_cranesim"))
            .current_dir(&d)
            .args(&args)
            .output()
            .unwrap();
        assert!(!o.status.success(), "{args:?}");
        let e = err(&o);
        assert!(
            e.starts_with(&format!("error: {flag}")) && e.contains("Parquet") && e.lines().count() == 1,
            "{e}"
        );
    }
    assert_eq!(std::fs::read_dir(&d).unwrap().count(), 0, "nothing written");
}

#[test]
fn metrics_lists_what_simulate_reports_with_units() {
    let o = cranesim(&["metrics", "boom", "--json"]);
    assert!(o.status.success(), "{}", err(&o));
    let m: serde_json::Value = serde_json::from_str(&out(&o)).unwrap();
    assert_eq!(m["model"], "boom");
    let list = m["metrics"].as_array().unwrap();
    let o = cranesim(&["simulate", "boom", "--json"]);
    let sim: serde_json::Value = serde_json::from_str(&out(&o)).unwrap();
    let units = sim["units"]
        .as_object()
        .expect("simulate --json has a units object");
    assert_eq!(units.len(), list.len());
    for e in list {
        let name = e["name"].as_str().unwrap();
        assert!(sim[name].is_number(), "{name} value unchanged in simulate --json");
        assert_eq!(units[name], e["unit"], "{name}");
        assert!(!e["description"].as_str().unwrap().is_empty(), "{name}");
    }
    assert_eq!(units["supply_energy"], "J");
    let o = cranesim(&["metrics", "c22"]);
    let text = out(&o);
    assert!(
        text.contains("pump_energy") && text.contains("unit") && text.contains("m^3/s"),
        "{text}"
    );
    let o = cranesim(&["metrics", "crane9"]);
    assert!(!o.status.success() && err(&o).starts_with("error:"));
}

#[test]
fn show_has_commented_metrics_and_set_examples_that_run_when_uncommented() {
    let d = scratch("show");
    for name in [
        "boom-robustness",
        "boom-load-range",
        "harvester-table9",
        "harvester-compare",
    ] {
        let o = cranesim(&["show", name]);
        let text = out(&o);
        assert!(
            text.contains("\n# metrics = [") && text.contains("\n# [set]"),
            "{name}:\n{text}"
        );
    }
    let text = out(&cranesim(&["show", "boom-robustness"]));
    let uncommented = text
        .replace("\n# metrics = [", "\nmetrics = [")
        .replace("\n# [set]", "\n[set]")
        .replace("\n# \"cycle.move_time\"", "\n\"cycle.move_time\"");
    let f = d.join("mine.toml");
    std::fs::write(&f, uncommented).unwrap();
    let r = d.join("r.parquet");
    let o = cranesim(&[
        "run",
        s(&f),
        "--cycles",
        "2",
        "--sample-only",
        "--quiet",
        "--out",
        s(&r),
    ]);
    assert!(o.status.success(), "{}", err(&o));
    let t = table(&r);
    let meta = common::file_metadata(&r, "cranesim.metrics").unwrap();
    assert_eq!(meta, r#"["supply_energy","oscillation_p2","p_max"]"#);
    assert!(
        t.column_by_name("cycle.move_time").is_some(),
        "the [set] example is a column"
    );
}
