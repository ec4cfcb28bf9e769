//! Benchmark of the knuckle crane's paper IV sequence (issue 9, "Speed"):
//! real-time factor on one core, flexible and rigid, next to rapier's bare
//! step for the same bodies (held by their static cylinder forces, no
//! hydraulics), and the ratio of the coupled step to the bare one; and the
//! flexible crane on a vessel in a sea (Hs 2 m, Tp 8 s; the bare step there
//! is the fixed crane's).
//!
//! Run: `cargo bench --bench knuckle_cycle` (prints a table).

use engine::mechanics::Vec3;
use engine::mechanics::GRAVITY;
use engine::sim::{Model, RunOptions};
use offshore::knuckle::drive::sequence_duration;
use offshore::knuckle::simulate::{at_rest, initial_strokes};
use offshore::knuckle::{with_overrides, KnuckleModel};
mod common;

use common::median_time;

fn main() {
    let cores = std::thread::available_parallelism().map(|n| n.get()).unwrap_or(1);
    println!("machine: {cores} cores; all numbers single-threaded");
    for (label, preset, sea) in [
        ("flexible (nominal)", "nominal", 0.0),
        ("rigid", "rigid", 0.0),
        ("flexible, vessel Hs 2 m", "nominal", 2.0),
    ] {
        let mut ov = engine::sim::preset_overrides(&KnuckleModel, preset).unwrap();
        ov.push(("sea.hs".into(), sea));
        let prm = with_overrides(&ov).unwrap();
        let opts = RunOptions::recording(None);
        let wall = median_time(5, || {
            std::hint::black_box(KnuckleModel.simulate(&ov, &opts).unwrap());
        });
        let sim_time = sequence_duration(&prm);
        let steps = (sim_time / prm.numerics.dt).round() as usize;
        let bare = median_time(5, || {
            let (mut km, forces) =
                at_rest(&prm, initial_strokes(&prm), Vec3::new(0.0, -GRAVITY, 0.0)).unwrap();
            for _ in 0..steps {
                km.mech.clear_forces();
                for (c, f) in km.cylinders.iter().zip(forces) {
                    let kin = c.kinematics(&km.mech);
                    c.apply(&mut km.mech, &kin, f);
                }
                km.mech.step();
            }
            std::hint::black_box(km.mech.kinetic_energy());
        });
        println!(
            "{label:<20} {} bodies: sequence {sim_time:.0} s in {:.3} s ({:.0}x real time, {:.2} cycles/s); rapier alone {:.3} s = {:.2} us/step ({steps} steps); coupled step / bare step {:.2}",
            km_bodies(&prm),
            wall,
            sim_time / wall,
            1.0 / wall,
            bare,
            bare / steps as f64 * 1e6,
            wall / bare
        );
    }
}

fn km_bodies(prm: &offshore::knuckle::KnuckleParams) -> usize {
    offshore::knuckle::mechanism::build(prm).mech.num_bodies() - 1
}
