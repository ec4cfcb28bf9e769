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
    // Before -> after per channel on held-out data.
    let ch = j["channels"].as_array().unwrap();
    assert!(ch
        .iter()
        .all(|c| c["rmse_after"].as_f64().unwrap() < c["rmse_before"].as_f64().unwrap()));
    assert!(report.join("residuals.parquet").exists());
    assert!(
        report.join("high-stroke_p2.svg").exists()
            && report.join("high-stroke_p2_residual_spectrum.svg").exists()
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
