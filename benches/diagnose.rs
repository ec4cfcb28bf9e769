//! Benchmark of a diagnosis (issue 4, "Speed"; issue 11: "three 22 s
//! experiments with cross-validation under 30 s on 2 cores"). Two data
//! sets of the boom at 100 Hz, each diagnosed with the defaults (the full
//! cause library, leave-one-out over the three experiments, step error):
//! the default three experiments (full, low and high strokes: 52 s), and
//! three full-stroke experiments of 22 s at 3000, 4000 and 5000 kg, each
//! load known (66 s, the case). Candidate fits run in parallel.
//!
//! Run: `cargo bench --bench diagnose`. `BENCH_SET=numerics.scheme=1`
//! (comma-separated `path=value`) sets parameters of plant and model alike,
//! for paired runs against another setting on the same day.

use scenarios::diagnose::{diagnose, DiagnoseOptions};
use scenarios::synth::{default_experiments, realistic_noise, synthesize, ExperimentSpec, PlantSpec};
use std::time::Instant;

/// A bench case: label, planted effects (path, value), experiments.
type Case = (&'static str, Vec<(String, f64)>, Vec<ExperimentSpec>);

/// Three full-stroke experiments (22 s each) at 3000, 4000 and 5000 kg.
fn three_loads() -> Vec<ExperimentSpec> {
    [3000.0, 4000.0, 5000.0]
        .iter()
        .map(|&m| ExperimentSpec {
            name: format!("full-stroke-{m:.0}kg"),
            settings: vec![("geometry.mass".to_string(), m)],
        })
        .collect()
}

fn main() {
    let cores = std::thread::available_parallelism().map(|n| n.get()).unwrap_or(1);
    let model = scenarios::models::find("boom").unwrap();
    let bulk = || vec![("fluid.bulk_modulus".to_string(), 6e8)];
    let cases: Vec<Case> = vec![
        ("nothing planted", vec![], default_experiments()),
        ("bulk modulus 6e8 Pa", bulk(), default_experiments()),
        (
            "bulk modulus + static friction",
            vec![
                ("fluid.bulk_modulus".to_string(), 6e8),
                ("cylinder.friction.fs".to_string(), 4000.0),
            ],
            default_experiments(),
        ),
        ("3 x 22 s, loads known: nothing", vec![], three_loads()),
        ("3 x 22 s, loads known: bulk 6e8", bulk(), three_loads()),
    ];
    let assignments: Vec<String> = std::env::var("BENCH_SET")
        .unwrap_or_default()
        .split(',')
        .filter(|kv| !kv.is_empty())
        .map(str::to_string)
        .collect();
    let bench_set = cranesim::simulate::parse_overrides(&assignments).expect("BENCH_SET");
    if !bench_set.is_empty() {
        println!("BENCH_SET (plant and model): {bench_set:?}");
    }
    for (label, effects, mut experiments) in cases {
        // The known loads, and BENCH_SET, are the diagnosis's per-experiment
        // settings; BENCH_SET is the plant's too.
        let known: Vec<Vec<(String, f64)>> = experiments
            .iter_mut()
            .map(|e| {
                let load = e.settings.iter().filter(|(p, _)| p == "geometry.mass");
                let known: Vec<(String, f64)> = load.chain(&bench_set).cloned().collect();
                e.settings.extend(bench_set.iter().cloned());
                known
            })
            .collect();
        let spec = PlantSpec {
            effects,
            noise: realistic_noise(),
            offsets: vec![],
            seed: 1,
            sample_dt: 0.01,
            plant_dt: 5e-3,
            experiments,
        };
        let data = synthesize(model, &spec).unwrap();
        let secs: f64 = data.iter().map(|e| e.time.last().unwrap()).sum();
        let t = Instant::now();
        let d = diagnose(model, &data, known, &DiagnoseOptions::default()).unwrap();
        let wall = t.elapsed().as_secs_f64();
        let evals: usize = d.causes.iter().map(|c| c.evaluations).sum::<usize>()
            + d.combined.as_ref().map(|c| c.evaluations).unwrap_or(0);
        let verdict: String = d.verdict.chars().take(90).collect();
        println!(
            "{label:<32} {secs:.0} s of data, {} experiments: {wall:.1} s wall on {cores} cores, {evals} candidate replays of the estimation set; verdict: {verdict}...",
            data.len(),
        );
    }
}
