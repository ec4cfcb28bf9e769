//! Issue 7: the diagnosis refuses data it cannot judge instead of giving a
//! verdict: held-out experiments that leave nothing to fit or count twice,
//! a nominal model that cannot run, channels in the wrong unit or far off
//! in level; and a single spike never decides the verdict. Each test fits
//! one cause only (bulk modulus), so the file runs in seconds. Beside
//! them, every model's cause library against its parameter declarations.

use scenarios::diagnose::evaluate::Evaluator;
use scenarios::diagnose::{diagnose, split_holdout, DiagnoseOptions, Diagnosis};
use scenarios::measured::{load_measured, parse_channel_map, ChannelSpec, Experiment, ModelChannels};
use scenarios::synth::{default_experiments, realistic_noise, synthesize, write_measured_csv, PlantSpec};

fn boom() -> &'static dyn engine::sim::Model {
    scenarios::models::find("boom").unwrap()
}

/// The default experiments with `effects` planted and realistic noise.
fn data(effects: &[(&str, f64)]) -> Vec<Experiment> {
    let spec = PlantSpec {
        effects: effects.iter().map(|(p, v)| (p.to_string(), *v)).collect(),
        noise: realistic_noise(),
        offsets: vec![],
        seed: 7,
        sample_dt: 0.01,
        plant_dt: 5e-3,
        experiments: default_experiments(),
    };
    synthesize(boom(), &spec).unwrap()
}

/// Fits the bulk modulus only, with `opts` otherwise.
fn run(
    experiments: &[Experiment],
    settings: &[(&str, f64)],
    opts: DiagnoseOptions,
) -> Result<Diagnosis, String> {
    let fixed: Vec<(String, f64)> = settings.iter().map(|(p, v)| (p.to_string(), *v)).collect();
    let opts = DiagnoseOptions {
        only: Some(vec!["bulk_modulus".into()]),
        ..opts
    };
    diagnose(boom(), experiments, vec![fixed; experiments.len()], &opts)
}

fn has(e: &str, parts: &[&str]) {
    assert!(!e.contains('\n'), "one line: {e}");
    for p in parts {
        assert!(e.contains(p), "`{p}` missing in: {e}");
    }
}

/// Applies `f` to output `name` of every experiment.
fn scale(mut d: Vec<Experiment>, name: &str, f: impl Fn(f64) -> f64) -> Vec<Experiment> {
    for e in &mut d {
        for (n, y) in &mut e.outputs {
            if n == name {
                y.iter_mut().for_each(|v| *v = f(*v));
            }
        }
    }
    d
}

fn declared(name: &str, column: &str, unit: &str) -> Vec<ChannelSpec> {
    vec![ChannelSpec {
        name: name.into(),
        column: column.into(),
        unit: unit.into(),
    }]
}

#[test]
fn holdout_unknown_twice_all_and_single_are_refused() {
    let d = data(&[]);
    let mut w = Vec::new();
    has(
        &split_holdout(&d, Some(&[3]), &mut w).unwrap_err(),
        &[
            "index 3 out of range",
            "`full-stroke`, `low-stroke`, `high-stroke`",
        ],
    );
    has(
        &split_holdout(&d, Some(&[1, 1]), &mut w).unwrap_err(),
        &["`low-stroke` is named twice"],
    );
    has(
        &split_holdout(&d, Some(&[0, 1, 2]), &mut w).unwrap_err(),
        &[
            "every experiment is held out",
            "zero estimation samples",
            "at most 2 of the 3",
        ],
    );
    has(
        &split_holdout(&d[..1], Some(&[0]), &mut w).unwrap_err(),
        &["only one experiment (`full-stroke`)", "leaves none to fit"],
    );
    assert!(w.is_empty());
    assert_eq!(
        split_holdout(&d, Some(&[0, 2]), &mut w).unwrap(),
        (vec![1], vec![0, 2])
    );
    assert_eq!(split_holdout(&d, None, &mut w).unwrap(), (vec![0, 1], vec![2]));
    // The diagnosis itself refuses the duplicate (it was counted twice).
    let opts = DiagnoseOptions {
        holdout: Some(vec![2, 2]),
        ..DiagnoseOptions::default()
    };
    has(
        &run(&d, &[], opts).unwrap_err(),
        &["`high-stroke` is named twice"],
    );
}

#[test]
fn a_single_experiment_is_judged_with_a_warning() {
    let d = data(&[]);
    let r = run(&d[..1], &[], DiagnoseOptions::default()).unwrap();
    assert_eq!(r.estimation, r.heldout);
    assert_eq!(r.warnings.len(), 1, "{:?}", r.warnings);
    has(
        &r.warnings[0],
        &["only one experiment (`full-stroke`)", "no independent check"],
    );
}

#[test]
fn the_nominal_model_names_its_own_error() {
    let d = data(&[]);
    let e = run(&d, &[("nosuch.path", 1.0)], DiagnoseOptions::default()).unwrap_err();
    has(
        &e,
        &[
            "fails to replay experiment `full-stroke`",
            "unknown parameter path `nosuch.path`",
        ],
    );
    let e = run(&d, &[("cbv.pssi", 1.0)], DiagnoseOptions::default()).unwrap_err();
    has(&e, &["did you mean `cbv.psi`?"]);
    let e = run(&d, &[("cbv.psi", 11.0)], DiagnoseOptions::default()).unwrap_err();
    has(
        &e,
        &["parameter `cbv.psi` = 11 is outside its allowed range [1, 10]"],
    );
}

#[test]
fn noise_estimate_ignores_a_sample_of_1e200() {
    let clean = data(&[]);
    let mut spiked = clean.clone();
    spiked[0].outputs[2].1[1500] = 1e200; // p2
    let n = clean.len();
    let sigma = |d: &[Experiment]| {
        let ev = Evaluator::new(boom(), d, vec![vec![]; n]);
        ev.channels.iter().find(|c| c.0 == "p2").unwrap().1
    };
    let (a, b) = (sigma(&clean), sigma(&spiked));
    assert!((a / 2.5e4 - 1.0).abs() < 0.1, "{a}");
    assert!(
        (b / a - 1.0).abs() < 0.01,
        "noise {b} with the spike, {a} without"
    );
}

#[test]
fn metres_declared_as_mm_are_a_probable_unit_error() {
    // Stroke data in m read as mm: 0.1..0.9 m became 0.1..0.9 mm (inside the stroke).
    let d = scale(data(&[]), "x", |v| v * 1e-3);
    let opts = DiagnoseOptions {
        channels: declared("x", "stroke", "mm"),
        ..DiagnoseOptions::default()
    };
    let e = run(&d, &[], opts).unwrap_err();
    has(
        &e,
        &[
            "probable unit error in output x (column `stroke`, unit `mm`)",
            "the values look like m, not mm",
        ],
    );
    // Pressures in bar read as Pa.
    let d = scale(data(&[]), "p2", |v| v * 1e-5);
    let e = run(&d, &[], DiagnoseOptions::default()).unwrap_err();
    has(
        &e,
        &[
            "output p2 (column `p2`, unit `Pa`)",
            "the values look like bar, not Pa",
        ],
    );
}

#[test]
fn an_offset_of_a_quarter_of_the_span_is_refused() {
    // +300 bar on p2: still plausible (< 990 bar), but no calibration error.
    let d = scale(data(&[]), "p2", |v| v + 300.0e5);
    let e = run(&d, &[], DiagnoseOptions::default()).unwrap_err();
    has(
        &e,
        &[
            "probable unit or offset error in output p2 (column `p2`, unit `Pa`)",
            "more than 25 % of the channel's plausible span",
        ],
    );
}

/// Writes `d` with `spike` added to p2 at sample `k` of the first
/// experiment as CSV and loads it with the outlier policy `outliers`.
fn load_spiked(d: &[Experiment], k: usize, spike: f64, outliers: &str) -> Result<Vec<Experiment>, String> {
    let mut s = d.to_vec();
    s[0].outputs[2].1[k] += spike;
    let units: Vec<(String, String)> = ["u_ref", "x", "p1", "p2", "p3"]
        .iter()
        .map(|c| {
            (
                c.to_string(),
                if c.starts_with('p') { "Pa" } else { "-" }.to_string(),
            )
        })
        .collect();
    let path = std::env::temp_dir().join(format!("cranesim_spike_{}_{k}_{spike:e}.csv", std::process::id()));
    write_measured_csv(&path, &s, &units, &[]).unwrap();
    let map = parse_channel_map(
        &format!("experiment = \"experiment\"\n[inputs]\nu_ref = {{ column = \"u_ref\", unit = \"-\" }}\n[outputs]\nx = {{ column = \"x\", unit = \"m\" }}\np1 = {{ column = \"p1\", unit = \"Pa\" }}\np2 = {{ column = \"p2\", unit = \"Pa\" }}\np3 = {{ column = \"p3\", unit = \"Pa\" }}\n[options]\noutliers = \"{outliers}\"\n"),
        "spike.toml",
    )
    .unwrap();
    let set = load_measured(&path, Some(&map), &ModelChannels::of_model(boom(), &[]));
    std::fs::remove_file(&path).ok();
    set.map(|s| s.experiments)
}

/// A planted bulk modulus is found whether or not one sample of p2 is a
/// spike: one of 1e200 (implausible) or of 200 bar where the pressure is
/// quiet is refused by default and masked on request; one of 500 bar on
/// the peak of the lowering oscillation (inside 5 x the range around it,
/// so not flagged) does not change the verdict.
#[test]
fn a_single_spike_never_decides_the_verdict() {
    let d = data(&[("fluid.bulk_modulus", 6e8)]);
    let named = |d: &[Experiment]| run(d, &[], DiagnoseOptions::default()).unwrap().named;
    assert_eq!(named(&d), ["bulk_modulus"]);
    for (k, spike) in [(1500, 1e200), (300, 200.0e5)] {
        let e = load_spiked(&d, k, spike, "error").unwrap_err();
        has(
            &e,
            &[
                "experiment full-stroke",
                "output p2",
                &format!("row {}", k + 1),
                "options.outliers",
            ],
        );
        let masked = load_spiked(&d, k, spike, "mask").unwrap();
        assert!(!masked[0].mask[k]);
        assert_eq!(named(&masked), ["bulk_modulus"], "spike {spike:e} at {k}");
    }
    let kept = load_spiked(&d, 1500, 500.0e5, "error").unwrap();
    assert_eq!(named(&kept), ["bulk_modulus"]);
}

/// Every cause of every model frees declared parameters, and its numbers
/// agree with their declarations (issue 37 item 3: the cause libraries
/// restate defaults the parameter tables declare): the no-effect value is
/// the parameter's default, so the nominal model is the model as declared;
/// the fit's range and start lie inside the declared range, so no fit asks
/// for a value `--set` would refuse. Fails when a default or a range moves
/// in a declaration and not in the cause library.
#[test]
fn causes_agree_with_the_parameter_declarations() {
    let mut checked = 0;
    for model in scenarios::models::all() {
        let params = model.parameters();
        for cause in model.causes() {
            for p in &cause.params {
                let decl = params.iter().find(|e| e.path == p.path).unwrap_or_else(|| {
                    panic!(
                        "{}: cause {} frees {}, which is not a parameter",
                        model.name(),
                        cause.name,
                        p.path
                    )
                });
                let at = format!("{} cause {} ({})", model.name(), cause.name, p.path);
                assert_eq!(
                    p.no_effect, decl.value,
                    "{at}: no-effect value against the declared default"
                );
                assert!(
                    decl.info.min <= p.lo && p.lo < p.hi && p.hi <= decl.info.max,
                    "{at}: fit range [{}, {}] against the declared [{}, {}]",
                    p.lo,
                    p.hi,
                    decl.info.min,
                    decl.info.max
                );
                assert!(
                    p.lo <= p.start && p.start <= p.hi,
                    "{at}: start {} outside [{}, {}]",
                    p.start,
                    p.lo,
                    p.hi
                );
                checked += 1;
            }
        }
    }
    assert!(checked >= 20, "only {checked} cause parameters");
}
