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
[[constraint]]
metric = "p_max"
max = 290e5
"#;

#[test]
fn optimize_writes_evaluations_and_the_best_design() {
    let d = scratch_dir("optimize", "run");
    let file = d.join("o.toml");
    std::fs::write(&file, FILE).unwrap();
    let (out, best, plot) = (d.join("e.parquet"), d.join("b.toml"), d.join("c.svg"));
    let args = [
        "optimize",
        file.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--best",
        best.to_str().unwrap(),
        "--plot",
        plot.to_str().unwrap(),
    ];
    let o = cranesim(&args);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let t = table(&out);
    assert!(
        t.num_rows() >= 4 && t.num_rows() <= 30,
        "{} evaluations",
        t.num_rows()
    );
    for c in [
        "evaluation",
        "iteration",
        "cbv.psi",
        "dcv.cv_at",
        "objective",
        "oscillation_p2",
        "p_max",
        "feasible",
    ] {
        assert!(t.column_by_name(c).is_some(), "column {c}");
    }
    // The metric columns are what the objective read: on the feasible
    // rows objective = oscillation_p2 / nominal, one ratio for all; a row
    // is feasible exactly when p_max <= 290 bar.
    let f64s = |c: &str| {
        let a = t.column_by_name(c).unwrap();
        a.as_any()
            .downcast_ref::<arrow_array::Float64Array>()
            .unwrap()
            .clone()
    };
    let (obj, osc, pmax) = (f64s("objective"), f64s("oscillation_p2"), f64s("p_max"));
    let feasible = t.column_by_name("feasible").unwrap();
    let feasible = feasible
        .as_any()
        .downcast_ref::<arrow_array::BooleanArray>()
        .unwrap();
    let mut ratios = Vec::new();
    for i in 0..t.num_rows() {
        assert_eq!(feasible.value(i), pmax.value(i) <= 290e5, "row {i}");
        if feasible.value(i) {
            ratios.push(obj.value(i) / osc.value(i));
        } else {
            assert!(
                obj.value(i) > osc.value(i) * ratios.first().copied().unwrap_or(0.0),
                "a penalty is added"
            );
        }
    }
    assert!(!ratios.is_empty());
    assert!(
        ratios.iter().all(|r| (r / ratios[0] - 1.0).abs() < 1e-12),
        "{ratios:?}"
    );
    // The convergence plot: every finite objective a dot.
    let svg = std::fs::read_to_string(&plot).unwrap();
    assert!(svg.starts_with("<svg") && svg.ends_with("</svg>"));
    let finite = (0..t.num_rows()).filter(|&i| obj.value(i).is_finite()).count();
    assert_eq!(svg.matches("h0").count(), finite, "one dot per evaluation");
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
