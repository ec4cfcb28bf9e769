//! Issue 38: hostile study files for `optimize` and `sensitivity`, through
//! the real binary. Every case is refused before any evaluation with a
//! one-line error naming the field (and the allowed range), and nothing is
//! written; the same fault gets the same message whichever command reads
//! it; a study whose every evaluation fails exits non-zero; a design too
//! large for memory is refused with its size, not aborted; a negative
//! number after a flag is a value, not an unknown argument.

mod common;

use common::{cranesim, scratch_dir};
use std::path::{Path, PathBuf};

const OPT: &str = r#"name = "h"
model = "boom"
max_evaluations = 6
[set]
"cycle.move_time" = 2.0
[[variable]]
path = "cbv.psi"
values = [1.0, 3.0]
[[objective]]
metric = "oscillation_p2"
[[constraint]]
metric = "p_max"
max = 290e5
"#;

/// `OPT` with `from` replaced by `to` (which must occur).
fn opt(from: &str, to: &str) -> String {
    assert!(OPT.contains(from), "{from}");
    OPT.replacen(from, to, 1)
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

fn stderr(o: &std::process::Output) -> String {
    String::from_utf8_lossy(&o.stderr).trim().to_string()
}

/// Runs `optimize` on `text` in `d`; returns (output, evaluations file).
fn optimize(d: &Path, text: &str) -> (std::process::Output, PathBuf) {
    let file = d.join("o.toml");
    std::fs::write(&file, text).unwrap();
    let evals = d.join("e.parquet");
    let _ = std::fs::remove_file(&evals);
    let o = cranesim(&[
        "optimize",
        s(&file),
        "--out",
        s(&evals),
        "--best",
        s(&d.join("b.toml")),
        "--plot",
        s(&d.join("c.svg")),
        "--force",
    ]);
    (o, evals)
}

/// A clean refusal: exit 1 (no signal), one `error:` line holding every
/// one of `want`.
fn assert_refused(case: &str, o: &std::process::Output, want: &[&str]) -> String {
    let e = stderr(o);
    assert_eq!(o.status.code(), Some(1), "{case}: exit {:?}: {e}", o.status);
    assert!(
        e.starts_with("error: ") && e.lines().count() == 1,
        "{case}: one error line: {e}"
    );
    for w in want {
        assert!(e.contains(w), "{case}: `{w}` not in: {e}");
    }
    e
}

#[test]
fn optimisation_files_with_bad_values_are_refused_before_any_evaluation() {
    let d = scratch_dir("hostile-study", "optimize");
    let heavy = "[[load_case]]\nname = \"heavy\"\nset = { \"geometry.mass\" = 4000.0 }\n";
    let cases: Vec<(&str, String, Vec<&str>)> = vec![
        (
            "weight nan",
            opt("metric = \"oscillation_p2\"", "metric = \"oscillation_p2\"\nweight = nan"),
            vec!["[[objective]] `oscillation_p2` weight = NaN", "finite"],
        ),
        (
            "weight inf",
            opt("metric = \"oscillation_p2\"", "metric = \"oscillation_p2\"\nweight = inf"),
            vec!["weight = inf"],
        ),
        (
            "weight 0",
            opt("metric = \"oscillation_p2\"", "metric = \"oscillation_p2\"\nweight = 0.0"),
            vec!["weight = 0", "not 0"],
        ),
        (
            "[set] unknown path",
            opt("[set]\n", "[set]\n\"geometry.maas\" = 1000.0\n"),
            vec!["[set] `geometry.maas`: unknown parameter", "geometry.mass"],
        ),
        (
            "[set] mass -5",
            opt("[set]\n", "[set]\n\"geometry.mass\" = -5.0\n"),
            vec!["[set] `geometry.mass` = -5 is outside its allowed range [", "kg"],
        ),
        (
            "[set] nan",
            opt("[set]\n", "[set]\n\"geometry.mass\" = nan\n"),
            vec!["[set] `geometry.mass` = NaN is outside its allowed range"],
        ),
        (
            "[set] fixes a variable",
            opt("[set]\n", "[set]\n\"cbv.psi\" = 3.0\n"),
            vec!["[set] `cbv.psi` is both fixed and varied (a [[variable]])"],
        ),
        (
            "load case unknown path",
            format!("{OPT}{}", heavy.replace("geometry.mass", "geometry.maas")),
            vec!["[load_case \"heavy\" set] `geometry.maas`: unknown parameter"],
        ),
        (
            "load case out of range",
            format!("{OPT}{}", heavy.replace("4000.0", "-5.0")),
            vec!["[load_case \"heavy\" set] `geometry.mass` = -5 is outside its allowed range"],
        ),
        (
            "load case fixes a variable",
            format!("{OPT}{}", heavy.replace("geometry.mass\" = 4000.0", "cbv.psi\" = 1.0")),
            vec!["[load_case \"heavy\" set] `cbv.psi` is both fixed and varied (a [[variable]])"],
        ),
        (
            "duplicate load case",
            format!("{OPT}{heavy}{heavy}"),
            vec!["[[load_case]] name `heavy` is given twice"],
        ),
        (
            "duplicate variable",
            opt(
                "[[objective]]",
                "[[variable]]\npath = \"cbv.psi\"\nvalues = [1.0, 2.0]\n[[objective]]",
            ),
            vec!["[[variable]] path `cbv.psi` is given twice"],
        ),
        (
            "duplicate discrete value",
            opt("values = [1.0, 3.0]", "values = [1.0, 3.0, 1.0]"),
            vec!["[[variable]] `cbv.psi` value `1` is given twice"],
        ),
        (
            "duplicate objective",
            format!("{OPT}[[objective]]\nmetric = \"oscillation_p2\"\n"),
            vec!["[[objective]] metric `oscillation_p2` is given twice"],
        ),
        (
            "duplicate constraint",
            format!("{OPT}[[constraint]]\nmetric = \"p_max\"\nmin = 1e5\n"),
            vec!["[[constraint]] metric `p_max` is given twice"],
        ),
        (
            "constraint min > max",
            opt("max = 290e5", "min = 3e7\nmax = 2e7"),
            vec!["[[constraint]] `p_max`: min = 30000000 > max = 20000000", "contradictory"],
        ),
        (
            "constraint max nan",
            opt("max = 290e5", "max = nan"),
            vec!["[[constraint]] `p_max` max = NaN", "finite"],
        ),
        (
            "constraint min -inf",
            opt("max = 290e5", "min = -inf"),
            vec!["[[constraint]] `p_max` min = -inf"],
        ),
        (
            "constraint without limits",
            opt("max = 290e5", ""),
            vec!["[[constraint]] `p_max`: give `min`, `max` or both"],
        ),
        (
            "penalty nan",
            opt("max = 290e5", "max = 290e5\npenalty = nan"),
            vec!["[[constraint]] `p_max` penalty = NaN"],
        ),
        (
            "penalty negative",
            opt("max = 290e5", "max = 290e5\npenalty = -1.0"),
            vec!["[[constraint]] `p_max` penalty = -1", "> 0"],
        ),
        (
            "zero budget",
            opt("max_evaluations = 6", "max_evaluations = 0"),
            vec!["max_evaluations = 0", "at least 1"],
        ),
        (
            "points 10^9 (was an allocation abort)",
            opt("max_evaluations = 6", "max_evaluations = 6\npoints = 1000000000"),
            vec!["points = 1000000000", "from 2", "max_evaluations = 6"],
        ),
        (
            "points 1",
            opt("max_evaluations = 6", "max_evaluations = 6\npoints = 1"),
            vec!["points = 1: from 2"],
        ),
        (
            "budget beyond the limit",
            opt("max_evaluations = 6", "max_evaluations = 100000000"),
            vec!["max_evaluations = 100000000", "simulations, more than the limit of 1000000"],
        ),
        (
            "load search varies a variable",
            format!(
                "{OPT}{heavy}[load_search]\ncase = \"heavy\"\npath = \"cbv.psi\"\nfrom = 3.0\nstep = 1.0\nto = 1.0\n"
            ),
            vec!["[load_search] `cbv.psi` is both fixed and varied (a [[variable]])"],
        ),
        (
            "continuous variable min > max",
            opt(
                "[[objective]]",
                "[[variable]]\npath = \"dcv.cv_at\"\nmin = 2e-6\nmax = 1e-6\n[[objective]]",
            ),
            vec!["variable `dcv.cv_at`", "`min` < `max` within ["],
        ),
        (
            "continuous variable min nan",
            opt(
                "[[objective]]",
                "[[variable]]\npath = \"dcv.cv_at\"\nmin = nan\nmax = 1e-6\n[[objective]]",
            ),
            vec!["variable `dcv.cv_at`", "`min` < `max` within ["],
        ),
    ];
    for (case, text, want) in &cases {
        let (o, evals) = optimize(&d, text);
        assert_refused(case, &o, want);
        assert!(!evals.exists(), "{case}: nothing evaluated, nothing written");
        assert!(!d.join("b.toml").exists() && !d.join("c.svg").exists(), "{case}");
    }
    println!("optimize: {} hostile files, all refused cleanly", cases.len());
}

/// The message after `error: ORIGIN: `, where ORIGIN is the file's path.
fn after_origin(e: &str, file: &Path) -> String {
    e.strip_prefix("error: ")
        .and_then(|e| e.strip_prefix(&format!("{}: ", file.display())))
        .unwrap_or_else(|| panic!("`error: {}: ...` expected: {e}", file.display()))
        .to_string()
}

#[test]
fn the_same_fault_gets_the_same_message_from_run_sensitivity_and_optimize() {
    let d = scratch_dir("hostile-study", "same");
    let short = format!("{}/tests/data/short.toml", env!("CARGO_MANIFEST_DIR"));
    let scenario = std::fs::read_to_string(short).unwrap();
    for (set, want) in [
        (
            "\"geometry.mass\" = -5.0",
            "[set] `geometry.mass` = -5 is outside its allowed range [",
        ),
        (
            "\"geometry.maas\" = 3000.0",
            "[set] `geometry.maas`: unknown parameter of model `boom`",
        ),
        (
            "\"numerics.dt\" = inf",
            "[set] `numerics.dt` = inf is outside its allowed range [",
        ),
    ] {
        let sc = d.join("s.toml");
        // The scenario's [set] varies nothing these paths name.
        std::fs::write(&sc, scenario.replace("[set]\n", &format!("[set]\n{set}\n"))).unwrap();
        let run = cranesim(&[
            "run",
            s(&sc),
            "--cycles",
            "2",
            "--quiet",
            "--out",
            s(&d.join("r.parquet")),
        ]);
        let sens = cranesim(&[
            "sensitivity",
            s(&sc),
            "--base-samples",
            "4",
            "--quiet",
            "--out",
            s(&d.join("x.parquet")),
            "--evaluations",
            s(&d.join("xe.parquet")),
        ]);
        let (opt_o, _) = optimize(&d, &opt("[set]\n", &format!("[set]\n{set}\n")));
        let texts: Vec<String> = [("run", &run, &sc), ("sensitivity", &sens, &sc)]
            .into_iter()
            .map(|(c, o, f)| after_origin(&assert_refused(c, o, &[want]), f))
            .chain([after_origin(
                &assert_refused("optimize", &opt_o, &[want]),
                &d.join("o.toml"),
            )])
            .collect();
        assert!(
            texts.iter().all(|t| t == &texts[0]),
            "one message for `{set}`: {texts:#?}"
        );
        for f in ["r.parquet", "x.parquet", "xe.parquet", "e.parquet"] {
            assert!(!d.join(f).exists(), "{set}: {f} not written");
        }
    }
    // A [set] that fixes a varied path: refused by run and sensitivity alike.
    let sc = d.join("fix.toml");
    std::fs::write(
        &sc,
        scenario.replace("[set]\n", "[set]\n\"geometry.mass\" = 3000.0\n"),
    )
    .unwrap();
    let want = "[set] `geometry.mass` is both fixed and varied (in [vary]); keep one";
    let run = cranesim(&[
        "run",
        s(&sc),
        "--cycles",
        "2",
        "--quiet",
        "--out",
        s(&d.join("r.parquet")),
    ]);
    assert_refused("run [set] fixes [vary]", &run, &[want]);
    let sens = cranesim(&["sensitivity", s(&sc), "--base-samples", "4", "--quiet"]);
    assert_refused("sensitivity [set] fixes [vary]", &sens, &[want]);
}

#[test]
fn a_study_whose_every_evaluation_fails_exits_non_zero() {
    let d = scratch_dir("hostile-study", "all-fail");
    // A physics-guard tolerance no cycle meets: every simulation fails.
    let (o, evals) = optimize(
        &d,
        &opt("[set]\n", "[set]\n\"numerics.energy_tolerance\" = 1e-6\n"),
    );
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(3), "{e}");
    assert!(e.contains("every one of the 6 evaluations failed"), "{e}");
    assert!(evals.exists(), "the evaluations are written for inspection");
    assert!(!d.join("b.toml").exists(), "no best design of failures");
    let short = format!("{}/tests/data/short.toml", env!("CARGO_MANIFEST_DIR"));
    let sc = d.join("fail.toml");
    let text = std::fs::read_to_string(short).unwrap();
    std::fs::write(
        &sc,
        text.replace("[set]\n", "[set]\n\"numerics.energy_tolerance\" = 1e-6\n"),
    )
    .unwrap();
    let (out, ev) = (d.join("x.parquet"), d.join("xe.parquet"));
    let o = cranesim(&[
        "sensitivity",
        s(&sc),
        "--base-samples",
        "4",
        "--quiet",
        "--out",
        s(&out),
        "--evaluations",
        s(&ev),
    ]);
    let e = stderr(&o);
    assert_eq!(o.status.code(), Some(3), "{e}");
    assert!(
        e.contains("16 of 16 rows failed") && e.contains("every row"),
        "{e}"
    );
    assert!(
        ev.exists() && !out.exists(),
        "evaluations kept, no indices of failures"
    );
}

#[test]
fn designs_too_large_for_memory_are_refused_with_their_size() {
    let short = format!("{}/tests/data/short.toml", env!("CARGO_MANIFEST_DIR"));
    let d = scratch_dir("hostile-study", "designs");
    let (out, evals) = (d.join("x.parquet"), d.join("xe.parquet"));
    let t0 = std::time::Instant::now();
    for (case, args, want) in [
        (
            "sobol 2^24 base samples (was an allocation abort)",
            vec!["--base-samples", "16777216"],
            vec![
                "--base-samples 16777216",
                "67108864 rows x 2 inputs",
                "5.4 GB",
                "limit of 2.1 GB",
            ],
        ),
        (
            "morris 3 x 10^7 trajectories",
            vec!["--method", "morris", "--trajectories", "30000000"],
            vec!["--trajectories 30000000", "90000000 rows", "limit of 2.1 GB"],
        ),
        (
            "sobol beyond the evaluation limit",
            vec!["--base-samples", "100000000"],
            vec!["--base-samples 100000000", "more than one run takes"],
        ),
    ] {
        let mut a = vec![
            "sensitivity",
            short.as_str(),
            "--quiet",
            "--out",
            s(&out),
            "--evaluations",
            s(&evals),
        ];
        a.extend(args);
        let o = cranesim(&a);
        assert_refused(case, &o, &want);
        assert!(!out.exists() && !evals.exists(), "{case}: nothing written");
    }
    assert!(
        t0.elapsed().as_secs() < 20,
        "refused up front, not after allocating: {:?}",
        t0.elapsed()
    );
}

#[test]
fn a_negative_number_after_a_flag_is_a_bad_value_not_an_unknown_argument() {
    let short = format!("{}/tests/data/short.toml", env!("CARGO_MANIFEST_DIR"));
    for (args, flag) in [
        (
            vec!["sensitivity", short.as_str(), "--base-samples", "-1"],
            "--base-samples",
        ),
        (
            vec!["sensitivity", short.as_str(), "--resamples", "-5"],
            "--resamples",
        ),
        (
            vec!["sensitivity", short.as_str(), "--trajectories", "-2"],
            "--trajectories",
        ),
        (vec!["optimize", "paper3-dcv", "--jobs", "-1"], "--jobs"),
        (
            vec!["measure", "boom", "--seed", "-1", "--out", "m.parquet"],
            "--seed",
        ),
        (vec!["report", "r.parquet", "--max-points", "-3"], "--max-points"),
    ] {
        let o = cranesim(&args);
        let e = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {e}");
        assert!(
            e.contains("invalid value '-") && e.contains(flag) && !e.contains("unexpected argument"),
            "{args:?}: {e}"
        );
    }
    // A float flag takes the negative value and the command checks it.
    let o = cranesim(&[
        "measure",
        "boom",
        "--sample-dt",
        "-0.01",
        "--out",
        "/nonexistent-dir/m.parquet",
    ]);
    assert!(!stderr(&o).contains("unexpected argument"), "{}", stderr(&o));
}
