//! `cranesim optimize` (issue 13, first part) through the real binary: an
//! optimisation file of the boom's pilot ratio (discrete) and return-edge
//! flow coefficient (continuous) minimising the normalised lowering
//! oscillation; every evaluation in Parquet, the best design as a `[set]`
//! table that `cranesim run` accepts; outputs not overwritten without
//! `--force`.

mod common;

use common::{cranesim, scratch_dir, table};

const FILE: &str = r#"
name = "psi"
model = "boom"
max_evaluations = 30
[[variable]]
path = "cbv.psi"
values = [1.0, 1.5, 2.25, 3.0, 4.0, 5.0]
[[variable]]
path = "dcv.cv_at"
min = 0.5e-6
max = 2.0e-6
[[objective]]
metric = "oscillation_p2"
normalise = true
"#;

#[test]
fn optimize_writes_evaluations_and_the_best_design() {
    let d = scratch_dir("optimize", "run");
    let file = d.join("o.toml");
    std::fs::write(&file, FILE).unwrap();
    let (out, best) = (d.join("e.parquet"), d.join("b.toml"));
    let args = [
        "optimize",
        file.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--best",
        best.to_str().unwrap(),
    ];
    let o = cranesim(&args);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let t = table(&out);
    assert!(
        t.num_rows() >= 4 && t.num_rows() <= 30,
        "{} evaluations",
        t.num_rows()
    );
    for c in ["evaluation", "iteration", "cbv.psi", "dcv.cv_at", "objective"] {
        assert!(t.column_by_name(c).is_some(), "column {c}");
    }
    let text = std::fs::read_to_string(&best).unwrap();
    // The oscillation grows with the pilot ratio (paper III §4.4): psi = 1.
    assert!(text.contains("\"cbv.psi\" = 1e0"), "{text}");
    // The best design runs as a scenario's [set].
    let scenario = d.join("s.toml");
    std::fs::write(
        &scenario,
        format!("name = \"best\"\nmodel = \"boom\"\ncycles = 1\n{text}"),
    )
    .unwrap();
    let o = cranesim(&[
        "run",
        scenario.to_str().unwrap(),
        "--quiet",
        "--out",
        d.join("r.parquet").to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    // Existing outputs need --force.
    let o = cranesim(&args);
    assert!(!o.status.success() && String::from_utf8_lossy(&o.stderr).contains("--force"));
    let mut forced = args.to_vec();
    forced.push("--force");
    assert!(cranesim(&forced).status.success());
}
