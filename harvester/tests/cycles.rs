//! Whole cycles of both cranes against conservation, convergence and the
//! thesis's own simplification (issue 8 "What it must show").

use engine::sim::{CycleOutput, Model, RunOptions};
use harvester::model::{C22_MODEL, C2_MODEL};
use harvester::published::table9;

fn run(model: &dyn Model, set: &[(&str, f64)]) -> CycleOutput {
    let ov: Vec<(String, f64)> = set.iter().map(|(k, v)| (k.to_string(), *v)).collect();
    model
        .simulate(&ov, &RunOptions::recording(None))
        .unwrap_or_else(|e| panic!("{} {set:?}: {e}", model.name()))
}

/// The four runs of Table 9 per crane (start (3, 0); our reading of the
/// loaded runs: end (8.5, 0.8), see README).
fn table9_runs() -> Vec<[(&'static str, f64); 3]> {
    let [ex6, ey6] = table9::END_6;
    let [ex8, ey8] = table9::END_8_5;
    vec![
        [("cycle.end_x", ex6), ("cycle.end_y", ey6), ("payload.mass", 0.0)],
        [("cycle.end_x", ex8), ("cycle.end_y", ey8), ("payload.mass", 0.0)],
        [
            ("cycle.end_x", ex8),
            ("cycle.end_y", ey8),
            ("payload.mass", 600.0),
        ],
        [
            ("cycle.end_x", ex8),
            ("cycle.end_y", ey8),
            ("payload.mass", 1200.0),
        ],
    ]
}

fn m(out: &CycleOutput, name: &str) -> f64 {
    out.metric(name).unwrap_or_else(|| panic!("no metric {name}"))
}

#[test]
fn table9_runs_close_their_energy_balance_and_track_the_tip() {
    for model in [&C2_MODEL as &dyn Model, &C22_MODEL] {
        for set in table9_runs() {
            let out = run(model, &set);
            let (bal, rms, max) = (
                m(&out, "energy_balance_error"),
                m(&out, "tip_error_rms"),
                m(&out, "tip_error_max"),
            );
            eprintln!(
                "{} {set:?}: pump {:.4e} J, balance error {bal:.2e}, tip error rms {rms:.4} m max {max:.4} m",
                model.name(),
                m(&out, "pump_energy")
            );
            // Issue 8 asked for 1 %; with the make-up checks and the vapour
            // fill's p dV (issue 32) the largest is 0.12 % (measured, C22
            // unloaded 6 m): 0.2 %. The clamp-only circuit's 0.45 % fails.
            assert!(
                bal < 0.002,
                "{} {set:?}: energy balance error {bal}",
                model.name()
            );
            // The tip follows its path within a few centimetres: the stroke
            // feedback has a 3 1/s bandwidth, and the C22's loaded 8.5 m
            // runs, whose pump flow peaks at 90 % of the pump's largest
            // (printed), track worst (measured 4.6 cm rms): 8 cm.
            eprintln!("   pump peak flow {:.3e} m^3/s", m(&out, "pump_peak_flow"));
            assert!(rms < 0.08, "{} {set:?}: tip error rms {rms}", model.name());
        }
    }
}

#[test]
fn step_halving_changes_the_headline_metrics_below_one_percent() {
    let headline = [
        "pump_energy",
        "shaft_energy",
        "potential_energy_change",
        "slew_inertia",
    ];
    for model in [&C2_MODEL as &dyn Model, &C22_MODEL] {
        for load in [0.0, 1200.0] {
            let base = [("cycle.end_x", 8.5), ("cycle.end_y", 0.8), ("payload.mass", load)];
            let coarse = run(model, &base);
            let mut fine_set = base.to_vec();
            fine_set.push(("numerics.dt", 1e-3));
            let fine = run(model, &fine_set);
            for name in headline {
                let (a, b) = (m(&coarse, name), m(&fine, name));
                let rel = (a - b).abs() / b.abs().max(1e-9);
                eprintln!(
                    "{} {load} kg {name}: dt 2 ms {a:.5e}, 1 ms {b:.5e}, change {rel:.2e}",
                    model.name()
                );
                assert!(rel < 0.01, "{} {name}: {a} vs {b}", model.name());
            }
        }
    }
}

#[test]
fn the_chain_force_path_changes_the_c2_energy() {
    for set in table9_runs() {
        let physical = run(&C2_MODEL, &set);
        let mut thesis_set = set.to_vec();
        thesis_set.push(("chain.loads_cylinder", 0.0));
        let thesis = run(&C2_MODEL, &thesis_set);
        let (ep, et) = (m(&physical, "pump_energy"), m(&thesis, "pump_energy"));
        let (wp, wt) = (
            m(&physical, "chain_external_work"),
            m(&thesis, "chain_external_work"),
        );
        let (xp, xt) = (m(&physical, "work_extension"), m(&thesis, "work_extension"));
        eprintln!(
            "C2 chain {set:?}: pump {ep:.4e} J (physical) vs {et:.4e} J (thesis), {:+.1} %; chain work from outside {wp:.2e} / {wt:.4e} J; extension cylinder work {xp:.4e} / {xt:.4e} J; makeup {:.2e} / {:.2e} m^3; balance {:.1e} / {:.1e}",
            100.0 * (ep - et) / et,
            m(&physical, "makeup_volume"),
            m(&thesis, "makeup_volume"),
            m(&physical, "energy_balance_error"),
            m(&thesis, "energy_balance_error")
        );
        // Both force paths close their energy balance (the thesis's chain
        // is an outside agent whose work is counted as supply).
        assert!(m(&thesis, "energy_balance_error") < 0.01);
        // On the physical path nothing enters through the chain from
        // outside (its elastic energy and damping are internal): below
        // 0.01 % of the pump's energy.
        assert!(wp.abs() < 1e-4 * ep, "physical chain external work {wp}");
        // On the thesis's path extension 2's weight does not reach the
        // extension cylinder: the chain's outside agent takes its work, and
        // the cylinder's work differs by the same order.
        assert!(wt.abs() > 1e-3 * et, "thesis chain work {wt}");
        assert!(
            (xp - xt).abs() > 0.2 * wt.abs(),
            "extension work {xp} vs {xt}, chain {wt}"
        );
        // The force path changes the pump energy measurably (> 1 %).
        assert!((ep - et).abs() > 0.01 * et, "pump {ep} vs {et}");
    }
}

#[test]
fn a_crane_at_rest_stays_at_rest() {
    for model in [&C2_MODEL as &dyn Model, &C22_MODEL] {
        // A move of 0.1 mm: the valves stay closed, the pressures hold the static load.
        let out = run(
            model,
            &[
                ("cycle.end_x", 3.0001),
                ("cycle.end_y", 0.0),
                ("payload.mass", 1200.0),
            ],
        );
        let max = m(&out, "tip_error_max");
        eprintln!(
            "{} at rest: tip error max {max:.2e} m, pump {:.3e} J",
            model.name(),
            m(&out, "pump_energy")
        );
        // The static pressures come from finite differences of the potential
        // energy; 1 mm allows the oil springs' settling under them.
        assert!(max < 1e-3, "{}: {max}", model.name());
    }
}
