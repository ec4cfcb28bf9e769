//! The harvester circuits bounded as real ones are (issue 32): port shock
//! valves hold an overrunning load's pressure, make-up checks refill the
//! chambers it empties, a move faster than the pump can feed saturates it
//! and the supply pressure falls, and end-stop hits are counted in the
//! ledger, which closes under step halving.

use engine::sim::{CycleOutput, Model, RunOptions};
use harvester::model::{C22_MODEL, C2_MODEL};
use harvester::setup::CommonParams;

fn run(model: &dyn Model, set: &[(&str, f64)], record: Option<f64>) -> CycleOutput {
    let ov: Vec<(String, f64)> = set.iter().map(|(k, v)| (k.to_string(), *v)).collect();
    model
        .simulate(&ov, &RunOptions::recording(record))
        .unwrap_or_else(|e| panic!("{} {set:?}: {e}", model.name()))
}

fn m(out: &CycleOutput, name: &str) -> f64 {
    out.metric(name).unwrap_or_else(|| panic!("no metric {name}"))
}

/// A 3000 kg payload (2.5 x Table 9's heaviest) on the C22 overruns its
/// cylinders: with the port shock valves (26 MPa) the highest chamber
/// pressure stays below their bound and they dump energy; set out of reach
/// (60 MPa) the same cycle reaches 450 bar (measured), a pressure no
/// harvester crane's hoses carry.
#[test]
fn port_shock_valves_bound_an_overrunning_load() {
    let load = [("payload.mass", 3000.0)];
    let bounded = run(&C22_MODEL, &load, None);
    let shock = CommonParams::default().ports.shock;
    let bound = engine::sim::guard::shock_bound([&shock]);
    let p_max = m(&bounded, "max_pressure");
    eprintln!(
        "3000 kg: max {p_max:.4e} Pa (bound {bound:.4e}), relief {:.4e} J over {:.3} s",
        m(&bounded, "relief_energy"),
        m(&bounded, "relief_time")
    );
    assert!(bounded.violations.is_empty(), "{:?}", bounded.violations);
    assert!(p_max > shock.p_crack && p_max < bound, "{p_max}");
    assert!(m(&bounded, "relief_energy") > 1.0e3 && m(&bounded, "relief_time") > 0.1);

    let unbounded = run(&C22_MODEL, &[load[0], ("ports.shock.p_crack", 6.0e7)], None);
    let p_free = m(&unbounded, "max_pressure");
    eprintln!("without shock valves: max {p_free:.4e} Pa");
    assert!(p_free > 1.5 * shock.p_crack, "{p_free}");
    assert_eq!(m(&unbounded, "relief_time"), 0.0);
}

/// The C2's extension overruns on the 600 kg Table 9 run: its cap side
/// needs ~117 l/min more than the meter-in edge gives. The make-up checks
/// sized for the section's 150 l/min keep it off the vapour floor; the
/// engine's default check (63 l/min at 1 bar) cannot pass it within the
/// ~1 bar the tank has over the vapour pressure, and the chamber sits at
/// the floor for seconds (measured 4.3 s).
#[test]
fn make_up_checks_refill_an_overrunning_chamber() {
    let run600 = [
        ("cycle.end_x", 8.5),
        ("cycle.end_y", 0.8),
        ("payload.mass", 600.0),
    ];
    let sized = run(&C2_MODEL, &run600, None);
    let small_cv = engine::hydraulics::MakeupValve::default().cv;
    let mut small_set = run600.to_vec();
    small_set.push(("ports.makeup.cv", small_cv));
    let small = run(&C2_MODEL, &small_set, None);
    let (t_sized, t_small) = (m(&sized, "cavitation_time"), m(&small, "cavitation_time"));
    eprintln!(
        "cavitation {t_sized:.3} s (make-up {:.4e} m^3) against {t_small:.3} s with the engine's check",
        m(&sized, "makeup_volume")
    );
    assert!(t_sized < 0.05, "{t_sized}");
    assert!(t_small > 1.0, "{t_small}");
    assert!(m(&sized, "makeup_volume") > 1.0e-3);
}

/// A 5.5 m move in 2 s asks for more than the pump's 3.87e-3 m^3/s: the
/// pump runs at full displacement, never delivers more, the pump line's
/// pressure falls below the regulator's band (setting_pressure), and the
/// cycle stays valid (the flow is shared by the supply node's pressure,
/// not forced).
#[test]
fn a_move_faster_than_the_pump_saturates_it() {
    let prm = CommonParams::default();
    let q_max = prm.pump.max_geometric_flow();
    let fast = run(&C2_MODEL, &[("cycle.move_time", 2.0)], Some(0.01));
    let p_pump = fast.recording.channel("p_pump").expect("p_pump channel");
    let p_min = p_pump.iter().cloned().fold(f64::INFINITY, f64::min);
    eprintln!(
        "saturated {:.3} s, peak flow {:.5e} of {q_max:.5e} m^3/s, pump line down to {p_min:.4e} Pa",
        m(&fast, "pump_saturation_time"),
        m(&fast, "pump_peak_flow")
    );
    assert!(m(&fast, "pump_saturation_time") > 0.5);
    assert!(m(&fast, "pump_peak_flow") <= q_max * (1.0 + 1e-9));
    assert!(p_min < prm.pump.setting_pressure, "{p_min}");
    assert!(fast.violations.is_empty(), "{:?}", fast.violations);
    let slow = run(&C2_MODEL, &[], None);
    assert_eq!(m(&slow, "pump_saturation_time"), 0.0);
}

/// The C22 driven through a 2 s move hits its luffing stop: rapier's
/// inelastic limit takes ~1.26 kJ, which the ledger counts
/// (`Mechanism::limit_work`). Measured residual at 2 / 1 / 0.5 / 0.25 ms:
/// -606 / -96 / -16 / +3 J of 63 kJ supplied, while the end-stop loss
/// converges (1319 / 1285 / 1267 / 1260 J): without the term the residual
/// would converge to +1.26 kJ (2 %), not to zero.
#[test]
fn end_stop_hits_close_the_ledger_under_step_halving() {
    let mut residuals = Vec::new();
    let mut losses = Vec::new();
    for dt in [2.0e-3, 1.0e-3, 5.0e-4] {
        let out = run(&C22_MODEL, &[("cycle.move_time", 2.0), ("numerics.dt", dt)], None);
        let (res, loss) = (m(&out, "energy_balance_error"), m(&out, "end_stop_loss"));
        eprintln!("dt {dt}: residual {res:.3e} of the supply, end stops {loss:.1} J");
        residuals.push(res);
        losses.push(loss);
    }
    assert!(losses.iter().all(|&l| l > 1.0e3), "{losses:?}");
    // Convergence: each halving at least halves the residual, the finest is
    // below 0.1 %, and the loss changes less with each halving.
    assert!(
        residuals[1] < 0.5 * residuals[0] && residuals[2] < 0.5 * residuals[1],
        "{residuals:?}"
    );
    assert!(residuals[2] < 1.0e-3, "{residuals:?}");
    assert!(
        (losses[2] - losses[1]).abs() < (losses[1] - losses[0]).abs(),
        "{losses:?}"
    );
}

/// A shock setting at or below the pump line's working pressure is refused
/// with the field and the bound named.
#[test]
fn a_shock_valve_below_the_pump_line_is_refused() {
    let ov = vec![("ports.shock.p_crack".to_string(), 20.0e6)];
    let err = C2_MODEL
        .simulate(&ov, &RunOptions::recording(None))
        .expect_err("a 20 MPa shock valve under a 23.5 MPa pump line");
    let msg = err.to_string();
    assert!(
        msg.contains("ports.shock.p_crack") && msg.contains("pump.setting_pressure"),
        "{msg}"
    );
}
