//! Benchmark of one boom cycle (issue 2, "Speed"): real-time factor on one
//! core, next to the bare cost of rapier's step for the same body, so the
//! coupling's own cost is visible.
//!
//! Run: `cargo bench --bench boom_cycle` (prints a table; no criterion, so a
//! clean build stays fast).

use engine::mechanics::GRAVITY;
use engine::sim::RunOptions;
use offshore::boom::drive::cycle_duration;
use offshore::boom::mechanism::build_mechanism;
use offshore::boom::{simulate, BoomParams};
mod common;

use common::median_time;

fn main() {
    let cores = std::thread::available_parallelism().map(|n| n.get()).unwrap_or(1);
    println!("machine: {cores} cores; all numbers single-threaded");
    for (label, sets) in [
        ("default (dt 5 ms, 5 substeps, order 2)", vec![]),
        ("dt 2.5 ms, 5 substeps", vec![("numerics.dt", 2.5e-3)]),
        ("dt 5 ms, first order (scheme 1)", vec![("numerics.scheme", 1.0)]),
        (
            "dt 5 ms, full compensator",
            vec![("dcv.compensator_model", 1.0), ("numerics.substeps", 50.0)],
        ),
    ] {
        let mut prm = BoomParams::default();
        for (k, v) in &sets {
            engine::params::Parameters::set(&mut prm, k, *v).unwrap();
        }
        let sim_time = cycle_duration(&prm);
        let steps = (sim_time / prm.numerics.dt).round() as usize;
        let opts = RunOptions::recording(None);
        let wall = median_time(15, || {
            std::hint::black_box(simulate(&prm, &opts).unwrap());
        });
        // Bare rapier: the same body, stepped the same number of times with a
        // constant holding force (no hydraulics, no bookkeeping).
        let x0 = prm.cycle.stroke_low;
        let force = prm.geometry.static_cylinder_force(x0, GRAVITY);
        let bare = median_time(15, || {
            let mut b = build_mechanism(&prm, x0);
            for _ in 0..steps {
                let kin = b.cylinder.kinematics(&b.mech);
                b.mech.clear_forces();
                b.cylinder.apply(&mut b.mech, &kin, force);
                b.mech.step();
            }
            std::hint::black_box(b.mech.joint_angle(b.joint));
        });
        println!(
            "{label:<38} cycle {:.2} ms ({:.0}x real time, {:.1} cycles/s); rapier alone {:.2} ms = {:.2} us/step ({steps} steps); coupling {:.0} %",
            wall * 1e3,
            sim_time / wall,
            1.0 / wall,
            bare * 1e3,
            bare / steps as f64 * 1e6,
            100.0 * (wall - bare) / wall
        );
    }
}
