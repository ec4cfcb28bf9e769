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

/// The best row of each step of a minimum-load search: (search load,
/// psi, C_v, feasible, p3 at the minimum load, p2 at the maximum).
fn best_per_step(t: &arrow_array::RecordBatch, cv: &str) -> Vec<(f64, f64, f64, bool, f64, f64)> {
    let f = |c: &str| {
        t.column_by_name(c)
            .unwrap_or_else(|| panic!("column {c}"))
            .as_any()
            .downcast_ref::<arrow_array::Float64Array>()
            .unwrap()
            .clone()
    };
    let (load, psi, cvs, obj, p3, p2) = (
        f("search_load"),
        f("cbv.psi"),
        f(cv),
        f("objective"),
        f("p3_lowering@min"),
        f("p2_lowering@max"),
    );
    let feasible = t.column_by_name("feasible").unwrap();
    let feasible = feasible
        .as_any()
        .downcast_ref::<arrow_array::BooleanArray>()
        .unwrap();
    let mut loads: Vec<f64> = (0..t.num_rows()).map(|i| load.value(i)).collect();
    loads.dedup();
    loads
        .iter()
        .map(|&l| {
            let i = (0..t.num_rows())
                .filter(|&i| load.value(i) == l)
                .min_by(|&a, &b| obj.value(a).total_cmp(&obj.value(b)))
                .unwrap();
            (
                l,
                psi.value(i),
                cvs.value(i),
                feasible.value(i),
                p3.value(i),
                p2.value(i),
            )
        })
        .collect()
}

/// Paper III §5.2 as built-ins (`cranesim show` prints them): the
/// minimum-load search lowers the load in steps of 500 kg, stops at the
/// first infeasible step, and every best design before holds §5.2.1's
/// limits (p3 <= 180 bar at the minimum load, p2 <= 250 bar at the
/// maximum). Published result checked: the DCV-throttling concept picks
/// the largest pilot ratio, psi = 5 (§5.2.3), with a return edge inside
/// [0.5e-6, 1e-6] (paper: 0.7e-6). Deterministic for 1 and 2 threads.
#[test]
fn paper3_builtins_search_the_minimum_load() {
    let d = scratch_dir("optimize", "paper3");
    let o = cranesim(&["show", "paper3-dcv"]);
    let text = String::from_utf8_lossy(&o.stdout).to_string();
    assert!(
        o.status.success() && text.contains("[load_search]") && text.contains("dcv.cv_bt"),
        "{text}"
    );
    let run = |name: &str, threads: &str| {
        let out = d.join(format!("{name}-{threads}.parquet"));
        let o = std::process::Command::new(env!("CARGO_BIN_EXE_cranesim"))
            .env("RAYON_NUM_THREADS", threads)
            .args(["optimize", name, "--out", out.to_str().unwrap()])
            .args([
                "--best",
                d.join(format!("{name}-{threads}.toml")).to_str().unwrap(),
            ])
            .args([
                "--plot",
                d.join(format!("{name}-{threads}.svg")).to_str().unwrap(),
            ])
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        out
    };
    let dcv = run("paper3-dcv", "2");
    let steps = best_per_step(&table(&dcv), "dcv.cv_bt");
    assert!(!steps.is_empty());
    for (k, s) in steps.iter().enumerate() {
        assert_eq!(
            s.0,
            4500.0 - 500.0 * k as f64,
            "loads step down by 500 kg: {steps:?}"
        );
        if k + 1 < steps.len() {
            assert!(s.3, "only the last step may be infeasible: {steps:?}");
        }
        if s.3 {
            assert!(s.4 <= 180e5 && s.5 <= 250e5, "limits: {s:?}");
        }
    }
    let last_feasible = steps.iter().rev().find(|s| s.3).expect("a feasible design");
    assert_eq!(
        last_feasible.1, 5.0,
        "DCV concept: psi = 5 (paper III §5.2.3): {steps:?}"
    );
    assert!((0.5e-6..=1.0e-6).contains(&last_feasible.2), "{steps:?}");
    common::assert_same_table(&dcv, &run("paper3-dcv", "1"));
}

/// `optimize --jobs` (issue 36 item 6): one thread and two give the same
/// evaluations in the same order and the same best design (the Complex-RF's
/// parallel batches are collected in order); `--jobs 0` is refused.
#[test]
fn optimize_result_does_not_depend_on_jobs() {
    let d = scratch_dir("optimize", "jobs");
    let file = d.join("o.toml");
    std::fs::write(&file, FILE).unwrap();
    let run = |jobs: &str| {
        let (out, best, plot) = (
            d.join(format!("e{jobs}.parquet")),
            d.join(format!("b{jobs}.toml")),
            d.join(format!("c{jobs}.svg")),
        );
        let o = cranesim(&[
            "optimize",
            file.to_str().unwrap(),
            "--jobs",
            jobs,
            "--out",
            out.to_str().unwrap(),
            "--best",
            best.to_str().unwrap(),
            "--plot",
            plot.to_str().unwrap(),
        ]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let t = table(&out);
        let objective = t.column_by_name("objective").unwrap();
        let objective: Vec<Option<f64>> = objective
            .as_any()
            .downcast_ref::<arrow_array::Float64Array>()
            .unwrap()
            .iter()
            .collect();
        (objective, std::fs::read_to_string(&best).unwrap())
    };
    let (one, two) = (run("1"), run("2"));
    assert!(one.0.len() >= 4);
    assert_eq!(one, two);
    let o = cranesim(&["optimize", file.to_str().unwrap(), "--jobs", "0"]);
    assert!(!o.status.success());
    assert!(String::from_utf8_lossy(&o.stderr).contains("--jobs"));
}
