//! `cranesim measure` and `cranesim diagnose` contracts (issue 4), through the binary.

use std::process::{Command, Output};

fn cranesim(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_cranesim"))
        .args(args)
        .output()
        .expect("binary runs")
}

#[test]
fn measure_then_diagnose_json_and_report() {
    let d = std::env::temp_dir().join(format!("cranesim-diag-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    let data = d.join("m.parquet");
    let o = cranesim(&[
        "measure",
        "boom",
        "--plant-effect",
        "bulk_modulus=6e8",
        "--noise",
        "x=1e-4,p=2.5e4",
        "--offset",
        "p2=5e3",
        "--out",
        data.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let report = d.join("report");
    let o = cranesim(&[
        "diagnose",
        "--model",
        "boom",
        "--measured",
        data.to_str().unwrap(),
        "--cause",
        "bulk_modulus",
        "--cause",
        "flexibility",
        "--cross-validation",
        "auto",
        "--json",
        "--report",
        report.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let j: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let causes = j["causes"].as_array().unwrap();
    assert_eq!(causes[0]["name"], "bulk_modulus");
    let beta = causes[0]["params"]["fluid.bulk_modulus"].as_f64().unwrap();
    assert!((beta / 6e8 - 1.0).abs() < 0.01, "{beta}");
    assert!(causes[0]["heldout_gain"].as_f64().unwrap() > 0.5);
    assert!(j["verdict"].as_str().unwrap().starts_with("bulk_modulus"));
    // Three experiments: each held out in turn under `auto` (issue 11 item 4).
    assert_eq!(j["cross_validation"], "leave-one-experiment-out");
    let folds = j["folds"].as_array().unwrap();
    assert_eq!(folds.len(), 3);
    for f in folds {
        assert_eq!(f["heldout"].as_array().unwrap().len(), 1);
        assert_eq!(f["estimation"].as_array().unwrap().len(), 2);
        assert!(!f["estimation"].as_array().unwrap().contains(&f["heldout"][0]));
    }
    // Before -> after per channel on held-out data.
    let ch = j["channels"].as_array().unwrap();
    assert!(ch
        .iter()
        .all(|c| c["rmse_after"].as_f64().unwrap() < c["rmse_before"].as_f64().unwrap()));
    assert!(report.join("residuals.parquet").exists());
    // Issue 11 item 7: every experiment is plotted (not only a held-out
    // one), the measured trace drawn last (on top) with the residuals in a
    // panel below, and the residual spectra on a log axis.
    for e in ["full-stroke", "low-stroke", "high-stroke"] {
        let svg = std::fs::read_to_string(report.join(format!("{e}_p2.svg"))).unwrap();
        // The legend lists the series in drawing order (plotters writes a
        // text element's content on a line of its own).
        let (before, measured) = (svg.find("\nbefore\n").unwrap(), svg.find("\nmeasured\n").unwrap());
        assert!(measured > before, "measured drawn before the simulation in {e}");
        assert!(
            svg.contains("residual [bar]") && svg.contains("measured - after"),
            "{e}"
        );
        let spectrum = std::fs::read_to_string(report.join(format!("{e}_p2_residual_spectrum.svg"))).unwrap();
        assert!(spectrum.contains("amplitude [bar], log"), "{e}");
    }
    // Progress on stderr, stage by stage (the JSON on stdout is unaffected).
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("fitting 2 causes on 3 experiments (3 folds") && err.contains("2/2"),
        "{err}"
    );
    std::fs::remove_dir_all(&d).ok();
}

#[test]
fn bad_diagnose_and_measure_input_is_a_clear_error() {
    for (args, needle) in [
        (
            vec![
                "diagnose",
                "--model",
                "boom",
                "--measured",
                "/nonexistent.parquet",
            ],
            "not found",
        ),
        (
            vec!["diagnose", "--model", "crane", "--measured", "x.parquet"],
            "unknown model",
        ),
        (
            // Refused before the (missing) data is read.
            vec![
                "diagnose",
                "--model",
                "boom",
                "--measured",
                "/nonexistent.parquet",
                "--cross-validation",
                "k-fold",
            ],
            "--cross-validation `k-fold`: give auto",
        ),
        (
            vec![
                "measure",
                "boom",
                "--plant-effect",
                "bulk_modulus=1",
                "--out",
                "/tmp/x.parquet",
            ],
            "allowed range",
        ),
        (
            vec![
                "measure",
                "boom",
                "--plant-effect",
                "stiffnes=1",
                "--out",
                "/tmp/x.parquet",
            ],
            "neither a cause",
        ),
        (
            vec!["measure", "boom", "--noise", "q=1", "--out", "/tmp/x.parquet"],
            "unknown channel",
        ),
        (
            vec!["measure", "boom", "--out", "/nonexistent-dir/x.parquet"],
            "does not exist",
        ),
    ] {
        let o = cranesim(&args);
        let e = String::from_utf8_lossy(&o.stderr);
        assert!(!o.status.success(), "{args:?} accepted");
        assert!(e.contains(needle), "{args:?}: {e}");
    }
}

/// Issue 11: tolerances decide what is named, `cranesim causes` lists them,
/// and `--write-set` writes the extended model that `simulate --set-file`
/// runs. The same data (bulk modulus planted at 6e8, -40 %) are
/// *explained* under the default ±5 % and *agree* under ±50 %.
#[test]
fn tolerances_causes_listing_and_write_set() {
    let d = std::env::temp_dir().join(format!("cranesim-diag-tol-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    let data = d.join("m.parquet");
    let s = |p: &std::path::Path| p.to_str().unwrap().to_string();
    let o = cranesim(&[
        "measure",
        "boom",
        "--plant-effect",
        "bulk_modulus=6e8",
        "--out",
        &s(&data),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));

    let o = cranesim(&["causes", "boom", "--json"]);
    assert!(o.status.success());
    let j: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let bulk = j["causes"]
        .as_array()
        .unwrap()
        .iter()
        .find(|c| c["name"] == "bulk_modulus")
        .unwrap();
    assert_eq!(bulk["params"][0]["tolerance"], "5%");
    assert_eq!(j["sensor_accuracy"]["p2"], 1.25e5);

    let set = d.join("extended.toml");
    let diagnose = |extra: &[&str]| {
        let mut args = vec![
            "diagnose",
            "--model",
            "boom",
            "--measured",
            data.to_str().unwrap(),
        ];
        args.extend(["--cause", "bulk_modulus", "--cause", "friction_static", "--json"]);
        args.extend(extra);
        let o = cranesim(&args);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        if extra.contains(&"--quiet") {
            assert!(!String::from_utf8_lossy(&o.stderr).contains("diagnose ["));
        }
        serde_json::from_slice::<serde_json::Value>(&o.stdout).unwrap()
    };
    let j = diagnose(&["--write-set", set.to_str().unwrap(), "--quiet"]);
    assert_eq!(j["verdict_kind"], "explained", "{}", j["verdict"]);
    assert_eq!(j["named"], serde_json::json!(["bulk_modulus"]));
    assert!(j["causes"][0]["heldout_gain"].as_f64().unwrap() > 0.9);
    let text = std::fs::read_to_string(&set).unwrap();
    let beta: f64 = text
        .lines()
        .find_map(|l| l.strip_prefix("\"fluid.bulk_modulus\" = "))
        .and_then(|v| v.trim().parse().ok())
        .unwrap_or_else(|| panic!("no bulk modulus in {text}"));
    assert!(
        text.contains("[set]") && (beta / 6e8 - 1.0).abs() < 0.01,
        "{text}"
    );
    // The extended model runs, and is not the nominal one.
    let metric = |args: &[&str]| {
        let o = cranesim(args);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let j: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
        j["oscillation_p2"].as_f64().unwrap()
    };
    let extended = metric(&["simulate", "boom", "--set-file", set.to_str().unwrap(), "--json"]);
    let planted = metric(&["simulate", "boom", "--set", "fluid.bulk_modulus=6e8", "--json"]);
    let nominal = metric(&["simulate", "boom", "--json"]);
    assert!(
        (extended / planted - 1.0).abs() < (nominal / planted - 1.0).abs(),
        "{extended} {planted} {nominal}"
    );

    let j = diagnose(&["--tolerance", "fluid.bulk_modulus=50%"]);
    assert_eq!(j["verdict_kind"], "agrees", "{}", j["verdict"]);
    assert_eq!(j["named"], serde_json::json!([]));

    for (args, needle) in [
        (
            vec!["--tolerance", "fluid.bulk=5%"],
            "no cause of `boom` frees this parameter",
        ),
        (vec!["--tolerance", "fluid.bulk_modulus=five"], "not a tolerance"),
        (vec!["--tolerance", "fluid.bulk_modulus"], "give PATH=VALUE"),
        (vec!["--write-set", "x.txt"], "give a .toml file"),
        (vec!["--write-set", set.to_str().unwrap()], "exists; pass --force"),
    ] {
        let mut all = vec![
            "diagnose",
            "--model",
            "boom",
            "--measured",
            data.to_str().unwrap(),
        ];
        all.extend(args.iter());
        let o = cranesim(&all);
        let e = String::from_utf8_lossy(&o.stderr);
        assert!(!o.status.success() && e.contains(needle), "{args:?}: {e}");
        assert_eq!(e.trim().lines().count(), 1, "one line: {e}");
    }
    let o = cranesim(&["simulate", "boom", "--set-file", "/nonexistent.toml"]);
    assert!(!o.status.success() && String::from_utf8_lossy(&o.stderr).contains("file not found"));
    std::fs::remove_dir_all(&d).ok();
}
