//! Circuits that bound pressure as real ones do (issue 32), on the
//! knuckle crane: the chambers' make-up valves refill what the motion
//! empties, a full-flow hit of either end stop stays within the shock
//! valves' bound with the ledger closed, and the guard flags what breaks.
//!
//! Run: `cargo test --release -p offshore --test bounded_circuits -- --nocapture`
//! (prints the figures quoted in README "Bounded circuits").

use engine::sim::{CycleOutput, Model, RunOptions};
use offshore::knuckle::guard::physics_guard;
use offshore::knuckle::{with_overrides, KnuckleModel};

fn run(overrides: &[(&str, f64)]) -> CycleOutput {
    let ov: Vec<(String, f64)> = overrides.iter().map(|(k, v)| (k.to_string(), *v)).collect();
    KnuckleModel.simulate(&ov, &RunOptions::recording(None)).unwrap()
}

fn metric(out: &CycleOutput, name: &str) -> f64 {
    out.metric(name).unwrap_or_else(|| panic!("metric {name}"))
}

/// The default sequence: the idle jibs' non-holding chambers, which sat at
/// the vapour pressure for 61 s (summed) behind their closed CBVs, are
/// refilled by the make-up valves; nothing relieves (the sequence's 243 bar
/// lies below the 275 bar shock setting) and the ledger still closes.
#[test]
fn the_makeup_valves_refill_the_idle_chambers() {
    let out = run(&[]);
    let (cav, makeup) = (metric(&out, "cavitation_time"), metric(&out, "makeup_volume"));
    println!(
        "default: cavitation {cav} s, make-up {makeup:.4e} m^3, relief {} J",
        metric(&out, "relief_energy")
    );
    assert_eq!(cav, 0.0, "no volume sits at the vapour floor");
    // Some oil was drawn (without the valves that volume cavitated).
    assert!(makeup > 1e-5, "{makeup}");
    assert_eq!(metric(&out, "relief_energy"), 0.0);
    assert!(metric(&out, "energy_balance_error").abs() < 1e-4);
    assert!(out.violations.is_empty(), "{:?}", out.violations);
}

/// The outer cylinder driven at full valve flow (joystick 1) into its
/// extended end stop and, after the hold, into its retracted one. Before
/// issue 32 the extended hit rang at +-2.4 m/s with 3000 bar and a 352 %
/// ledger. Now: every pressure within the shock valves' bound (their
/// 275 bar setting is reached: the rod side relieves while the load pulls
/// the jib out), the ledger within 1e-3 of the supply (the guard allows
/// 1e-2), both end stops reached (final stroke within 2 mm of 0), and at
/// half the step the same within the ledger's tolerance.
#[test]
fn a_full_flow_hit_of_either_end_stop_stays_bounded() {
    let hit = [
        ("cycle.extend_command", 1.0),
        ("cycle.extend_time", 45.0),
        ("cycle.retract_command", 1.0),
        ("cycle.retract_time", 80.0),
    ];
    let prm = with_overrides(&[]).unwrap();
    let bound = physics_guard(&prm).bounds[1].limit;
    let mut finals = Vec::new();
    for dt in [2.5e-3, 1.25e-3] {
        let mut ov = hit.to_vec();
        ov.push(("numerics.dt", dt));
        let out = run(&ov);
        let (peak, led) = (
            metric(&out, "peak_pressure"),
            metric(&out, "energy_balance_error"),
        );
        let stroke = metric(&out, "final_stroke_outer");
        println!(
            "dt {dt}: peak {:.2} bar (bound {:.2}), ledger {led:.2e}, relief {:.0} J, final stroke {stroke:.4} m",
            peak / 1e5,
            bound / 1e5,
            metric(&out, "relief_energy")
        );
        assert!(out.violations.is_empty(), "{:?}", out.violations);
        assert!(peak <= bound && peak >= 274e5, "{peak}");
        assert!(led.abs() < 1e-3, "{led}");
        assert!(stroke.abs() < 2e-3, "{stroke}");
        assert!(metric(&out, "relief_energy") > 0.0);
        finals.push(metric(&out, "supply_energy"));
    }
    // Step halving moves the supplied energy by less than 2 % (the
    // relief's share, a few % of it, converges at first order).
    assert!((finals[0] / finals[1] - 1.0).abs() < 0.02, "{finals:?}");
}

/// A shock valve set at the supply pressure or below would dump the work
/// flow: refused with the field and the bound named.
#[test]
fn a_shock_valve_below_the_supply_is_refused() {
    let ov = vec![("intermediate.ports.shock.p_crack".to_string(), 2.0e7)];
    let e = KnuckleModel
        .simulate(&ov, &RunOptions::recording(None))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("intermediate.ports.shock.p_crack") && e.contains("supply.pressure"),
        "{e}"
    );
}
