//! Benchmark of a diagnosis (issue 4, "Speed"): the default three-experiment
//! data set of the boom (52 s of data at 100 Hz) with a planted effect,
//! diagnosed with the full cause library; candidate fits run in parallel.
//!
//! Run: `cargo bench --bench diagnose`.

use scenarios::diagnose::{diagnose, DiagnoseOptions};
use scenarios::synth::{default_experiments, realistic_noise, synthesize, PlantSpec};
use std::time::Instant;

fn main() {
    let cores = std::thread::available_parallelism().map(|n| n.get()).unwrap_or(1);
    let model = scenarios::models::find("boom").unwrap();
    for (label, effects) in [
        ("nothing planted", vec![]),
        (
            "bulk modulus 6e8 Pa",
            vec![("fluid.bulk_modulus".to_string(), 6e8)],
        ),
        (
            "bulk modulus + static friction",
            vec![
                ("fluid.bulk_modulus".to_string(), 6e8),
                ("cylinder.friction.fs".to_string(), 4000.0),
            ],
        ),
    ] {
        let spec = PlantSpec {
            effects,
            noise: realistic_noise(),
            offsets: vec![],
            seed: 1,
            sample_dt: 0.01,
            plant_dt: 5e-3,
            experiments: default_experiments(),
        };
        let data = synthesize(model, &spec).unwrap();
        let secs: f64 = data.iter().map(|e| e.time.last().unwrap()).sum();
        let t = Instant::now();
        let d = diagnose(
            model,
            &data,
            vec![vec![]; data.len()],
            &DiagnoseOptions::default(),
        )
        .unwrap();
        let wall = t.elapsed().as_secs_f64();
        let evals: usize = d.causes.iter().map(|c| c.evaluations).sum::<usize>()
            + d.combined.as_ref().map(|c| c.evaluations).unwrap_or(0);
        println!(
            "{label:<32} {secs:.0} s of data, {} experiments: {wall:.1} s wall on {cores} cores, {evals} candidate replays of the estimation set; verdict: {}",
            data.len(),
            d.verdict
        );
    }
}
