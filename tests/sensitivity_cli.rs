//! `cranesim sensitivity` (issue 13 item 3): Sobol' indices of a scenario's
//! metrics, cross-checked against SALib (the reference implementation,
//! installed by `scripts/test` from examples/requirements.txt) on the very
//! outputs we computed; deterministic for any `--jobs`; bad input refused.

mod common;

use common::{assert_same_table, cranesim, scratch_dir};
use std::path::Path;
use std::process::Command;

fn short() -> String {
    format!("{}/tests/data/short.toml", env!("CARGO_MANIFEST_DIR"))
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

fn sensitivity(dir: &Path, tag: &str, extra: &[&str]) -> (std::path::PathBuf, std::path::PathBuf, String) {
    let (out, evals) = (
        dir.join(format!("{tag}.sobol.parquet")),
        dir.join(format!("{tag}.evals.parquet")),
    );
    let sc = short();
    let mut args = vec![
        "sensitivity",
        &sc,
        "--base-samples",
        "64",
        "--quiet",
        "--out",
        s(&out),
        "--evaluations",
        s(&evals),
    ];
    args.extend_from_slice(extra);
    let o = cranesim(&args);
    assert!(
        o.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    (out, evals, String::from_utf8_lossy(&o.stdout).to_string())
}

/// SALib's `sobol.analyze` on our evaluations (rows in SALib's layout)
/// gives the same point estimates (the same estimators: Saltelli 2010
/// first order, Jansen total, outputs standardised), to 1e-9, and bootstrap
/// intervals of the same size (its own resamples: within a factor 1.5).
/// The physics: the holding pressure is the load over the annulus (paper
/// III §3), so `geometry.mass` has p2_hold's largest total index.
#[test]
fn indices_match_salib_on_the_same_evaluations() {
    let d = scratch_dir("sensitivity", "salib");
    let (out, evals, printed) = sensitivity(&d, "a", &[]);
    assert!(printed.contains("p2_hold (boom)"), "{printed}");
    let script = r#"
import sys, json
import numpy as np, pyarrow.parquet as pq
from SALib.analyze import sobol
ev = pq.read_table(sys.argv[1]).to_pandas().sort_values("cycle")
ix = pq.read_table(sys.argv[2]).to_pandas()
names = json.loads(pq.read_metadata(sys.argv[1]).metadata[b"cranesim.parameters"])
problem = {"num_vars": len(names), "names": names, "bounds": [[0, 1]] * len(names)}
checked = 0
for metric in sorted(set(ix.metric)):
    y = ev[metric].to_numpy(dtype=float)
    if not np.isfinite(y).all() or y.std() == 0:
        continue
    r = sobol.analyze(problem, y, calc_second_order=False, num_resamples=1000, seed=3)
    for i, p in enumerate(names):
        row = ix[(ix.metric == metric) & (ix.parameter == p)].iloc[0]
        for key, ours in (("S1", row.S1), ("ST", row.ST)):
            assert abs(r[key][i] - ours) < 1e-9, (metric, p, key, r[key][i], ours)
        for key, lo, hi in (("S1", row.S1_low, row.S1_high), ("ST", row.ST_low, row.ST_high)):
            half, theirs = (hi - lo) / 2, r[key + "_conf"][i]
            if theirs > 1e-6:
                assert 1 / 1.5 < half / theirs < 1.5, (metric, p, key, half, theirs)
        checked += 1
print(checked)
"#;
    let o = Command::new("python3")
        .args(["-c", script, s(&evals), s(&out)])
        .output()
        .expect("python3 runs");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let checked: usize = String::from_utf8_lossy(&o.stdout).trim().parse().unwrap();
    assert!(checked >= 20, "only {checked} metric-parameter pairs compared");
    let t = common::table(&out);
    let col = |n: &str| t.column_by_name(n).unwrap().clone();
    let (metric, parameter, st) = (col("metric"), col("parameter"), col("ST"));
    let metric = metric
        .as_any()
        .downcast_ref::<arrow_array::StringArray>()
        .unwrap();
    let parameter = parameter
        .as_any()
        .downcast_ref::<arrow_array::StringArray>()
        .unwrap();
    let st = st.as_any().downcast_ref::<arrow_array::Float64Array>().unwrap();
    let hold: Vec<(&str, f64)> = (0..t.num_rows())
        .filter(|&i| metric.value(i) == "p2_hold")
        .map(|i| (parameter.value(i), st.value(i)))
        .collect();
    let top = hold.iter().max_by(|a, b| a.1.total_cmp(&b.1)).unwrap();
    assert_eq!(top.0, "geometry.mass", "{hold:?}");
}

/// Time-resolved indices (`--channel p2`): at every recorded time they are
/// the indices of that time's values over the design, so SALib on the p2
/// column of the recorded series at a few times gives them again (to
/// 1e-9); at t = 0, before the move, p2 holds the load, so the payload
/// carries its variance (ST > 0.9).
#[test]
fn time_resolved_indices_match_salib_at_each_time() {
    let d = scratch_dir("sensitivity", "timed");
    let (ch, ts) = (d.join("ch.parquet"), d.join("ts.parquet"));
    let (_, evals, printed) = sensitivity(
        &d,
        "t",
        &[
            "--channel",
            "p2",
            "--interval",
            "0.25",
            "--channel-out",
            s(&ch),
            "--timeseries",
            s(&ts),
        ],
    );
    assert!(printed.contains("time-resolved indices of p2"), "{printed}");
    let script = r#"
import sys, json
import numpy as np, pyarrow.parquet as pq
from SALib.analyze import sobol
ts = pq.read_table(sys.argv[1]).to_pandas()
ch = pq.read_table(sys.argv[2]).to_pandas()
names = json.loads(pq.read_metadata(sys.argv[3]).metadata[b"cranesim.parameters"])
problem = {"num_vars": len(names), "names": names, "bounds": [[0, 1]] * len(names)}
times = sorted(set(ts.t))
checked = 0
for t in times[:: max(1, len(times) // 8)]:
    y = ts[ts.t == t].sort_values("cycle")["p2"].to_numpy(dtype=float)
    rows = ch[(ch.t == t) & (ch.channel == "p2")]
    if rows.ST.isna().all():
        continue
    r = sobol.analyze(problem, y, calc_second_order=False, num_resamples=100, seed=1)
    for i, p in enumerate(names):
        row = rows[rows.parameter == p].iloc[0]
        assert abs(r["S1"][i] - row.S1) < 1e-9 and abs(r["ST"][i] - row.ST) < 1e-9, (t, p, r["S1"][i], row.S1)
    checked += 1
first = ch[(ch.t == times[0]) & (ch.parameter == "geometry.mass")].iloc[0]
print(checked, first.ST)
"#;
    let o = Command::new("python3")
        .args(["-c", script, s(&ts), s(&ch), s(&evals)])
        .output()
        .expect("python3 runs");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let out = String::from_utf8_lossy(&o.stdout).to_string();
    let mut it = out.split_whitespace();
    let checked: usize = it.next().unwrap().parse().unwrap();
    let st_mass_at_start: f64 = it.next().unwrap().parse().unwrap();
    assert!(checked >= 5, "only {checked} times compared");
    assert!(
        st_mass_at_start > 0.9,
        "ST of the payload at t = 0: {st_mass_at_start}"
    );
}

/// `--method morris`: SALib's `morris.analyze` on our design (its unit
/// coordinates, stored in the metadata) and our outputs gives the same μ*,
/// μ and σ (to 1e-9 relative). The holding pressure is the load over the
/// piston area: the payload leads p2_hold's screening, and every one of
/// its elementary effects is positive (μ = μ*).
#[test]
fn morris_measures_match_salib() {
    let d = scratch_dir("sensitivity", "morris");
    let (out, evals) = (d.join("m.parquet"), d.join("me.parquet"));
    let sc = short();
    let o = cranesim(&[
        "sensitivity",
        &sc,
        "--method",
        "morris",
        "--trajectories",
        "16",
        "--quiet",
        "--out",
        s(&out),
        "--evaluations",
        s(&evals),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let script = r#"
import sys, json
import numpy as np, pyarrow.parquet as pq
from SALib.analyze import morris
ev = pq.read_table(sys.argv[1]).to_pandas().sort_values("cycle")
meta = pq.read_metadata(sys.argv[2]).metadata
X = np.array(json.loads(meta[b"cranesim.morris_design"]))
ix = pq.read_table(sys.argv[2]).to_pandas()
names = json.loads(pq.read_metadata(sys.argv[1]).metadata[b"cranesim.parameters"])
problem = {"num_vars": len(names), "names": names, "bounds": [[0, 1]] * len(names)}
checked = 0
for metric in sorted(set(ix.metric)):
    y = ev[metric].to_numpy(dtype=float)
    if not np.isfinite(y).all():
        continue
    r = morris.analyze(problem, X, y, num_levels=4, num_resamples=100, seed=1)
    for i, p in enumerate(names):
        row = ix[(ix.metric == metric) & (ix.parameter == p)].iloc[0]
        for key, ours in (("mu_star", row.mu_star), ("mu", row.mu), ("sigma", row.sigma)):
            theirs = r[key][i]
            assert abs(theirs - ours) <= 1e-9 * max(1.0, abs(ours)), (metric, p, key, theirs, ours)
        checked += 1
hold = ix[ix.metric == "p2_hold"].sort_values("mu_star").iloc[-1]
print(checked, hold.parameter, hold.mu / hold.mu_star)
"#;
    let o = Command::new("python3")
        .args(["-c", script, s(&evals), s(&out)])
        .output()
        .expect("python3 runs");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let printed = String::from_utf8_lossy(&o.stdout).to_string();
    let mut it = printed.split_whitespace();
    let checked: usize = it.next().unwrap().parse().unwrap();
    assert!(checked >= 20, "only {checked} pairs compared");
    assert_eq!(it.next(), Some("geometry.mass"), "{printed}");
    let monotone: f64 = it.next().unwrap().parse().unwrap();
    assert!(
        monotone > 0.99,
        "p2_hold rises with the payload at every step: mu/mu* = {monotone}"
    );
}

/// The same seed gives the same evaluations and indices with 1 and 2
/// threads; another seed scrambles the design differently.
#[test]
fn deterministic_for_any_jobs() {
    let d = scratch_dir("sensitivity", "jobs");
    let (a, ae, _) = sensitivity(&d, "one", &["--jobs", "1"]);
    let (b, be, _) = sensitivity(&d, "two", &["--jobs", "2"]);
    assert_same_table(&ae, &be);
    assert_same_table(&a, &b);
    let (_, ce, _) = sensitivity(&d, "other", &["--seed", "8"]);
    assert_ne!(common::table(&ae), common::table(&ce));
}

/// Bad input: one line naming the problem, exit 1, nothing written.
#[test]
fn bad_requests_are_refused() {
    let d = scratch_dir("sensitivity", "errors");
    let fixed = d.join("fixed.toml");
    std::fs::write(&fixed, "name = \"fixed\"\nmodel = \"boom\"\ncycles = 4\n").unwrap();
    let sc = short();
    let out = d.join("x.parquet");
    let csv = d.join("x.csv");
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (vec![&sc, "--base-samples", "1"], "--base-samples 1: at least 2"),
        (vec![&sc, "--base-samples", "0"], "--base-samples 0: at least 2"),
        (vec![&sc, "--resamples", "1"], "--resamples 1"),
        (vec![s(&fixed)], "varies no parameter"),
        (vec!["no-such-scenario"], "no built-in scenario or file"),
        (
            vec![&sc, "--base-samples", "100000000"],
            "more than one run takes",
        ),
        (vec![&sc, "--out", s(&csv)], "cranesim writes Parquet"),
        (
            vec![&sc, "--method", "morris", "--levels", "3"],
            "--levels 3: an even number",
        ),
        (
            vec![&sc, "--method", "morris", "--trajectories", "1"],
            "--trajectories 1: at least 2",
        ),
        (
            vec![&sc, "--method", "morris", "--channel", "p2"],
            "drop --method morris",
        ),
    ];
    for (extra, words) in cases {
        let mut args = vec!["sensitivity"];
        args.extend(&extra);
        if !extra.contains(&"--out") {
            args.extend(["--out", s(&out)]);
        }
        let o = cranesim(&args);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(1), "{extra:?}: {err}");
        assert!(err.contains(words), "{extra:?}: `{words}` not in {err}");
        assert!(!out.exists(), "{extra:?} wrote the indices");
    }
}
