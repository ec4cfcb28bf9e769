//! Physics of the knuckle-boom crane (issue 9, "What it must show"):
//! a start at rest, rigid against flexible (paper I §4: the same steady
//! state, different dynamics), the calibrated crane's lower frequency
//! against the hand estimate, step halving, the energy ledger, closed-loop
//! tracking, the moving base and the parameter sources.
//!
//! Run: `cargo test --release -p offshore --test knuckle -- --nocapture`
//! (prints the figures quoted in docs/models/knuckle.md).

use engine::hydraulics::{BlackBoxCbv, CounterbalanceValve, Cylinder, DirectionalValve};
use engine::mechanics::{BaseMotion, BaseState, Vec3};
use engine::params::Parameters;
use engine::sim::{preset_overrides, CycleOutput, Model, RunOptions};
use offshore::knuckle::drive::Drive;
use offshore::knuckle::{simulate_with, with_overrides, KnuckleModel, KnuckleParams};

fn run(overrides: &[(&str, f64)], record: Option<f64>) -> CycleOutput {
    let ov: Vec<(String, f64)> = overrides.iter().map(|(k, v)| (k.to_string(), *v)).collect();
    KnuckleModel
        .simulate(&ov, &RunOptions::recording(record))
        .unwrap()
}

fn preset(name: &str) -> Vec<(String, f64)> {
    preset_overrides(&KnuckleModel, name).unwrap()
}

fn run_preset(name: &str, record: Option<f64>) -> CycleOutput {
    KnuckleModel
        .simulate(&preset(name), &RunOptions::recording(record))
        .unwrap()
}

/// Mean of a recorded channel over [t0, t1).
fn mean(out: &CycleOutput, name: &str, t0: f64, t1: f64) -> f64 {
    let r = &out.recording;
    let ch = r.channel(name).unwrap();
    let v: Vec<f64> = r
        .time
        .iter()
        .zip(ch)
        .filter(|(t, _)| **t >= t0 && **t < t1)
        .map(|(_, v)| *v)
        .collect();
    v.iter().sum::<f64>() / v.len() as f64
}

fn metric(out: &CycleOutput, name: &str) -> f64 {
    out.metric(name).unwrap()
}

/// The crane starts in static equilibrium: over the first 9 s at rest no
/// cylinder moves by more than 5 um (an unbalanced start would swing
/// millimetres at the ~1 Hz crane mode).
#[test]
fn starts_at_rest() {
    for p in ["nominal", "rigid"] {
        let out = run_preset(p, Some(0.01));
        for ch in ["x_inner", "x_intermediate", "x_outer"] {
            let x = out.recording.channel(ch).unwrap();
            let n = out.recording.time.iter().filter(|t| **t < 9.0).count();
            let drift = x[..n].iter().map(|v| (v - x[0]).abs()).fold(0.0, f64::max);
            println!("{p}: {ch} drift at rest {drift:.2e} m");
            assert!(drift < 5e-6, "{p} {ch} drifts {drift} m at rest");
        }
    }
}

/// Paper I §4 on the whole crane: rigid and flexible hold the same
/// steady pressures (within 1 %, the segments' deflection changes the pose
/// by millimetres), but the flexible crane rings at a lower frequency.
#[test]
fn rigid_and_flexible_same_statics_different_dynamics() {
    let rigid = run_preset("rigid", Some(0.01));
    let flex = run_preset("nominal", Some(0.01));
    // Late in the hold after the extension (50 s ... 90 s).
    for ch in ["p3_outer", "p2_outer", "p3_intermediate", "p2_inner"] {
        let (a, b) = (mean(&rigid, ch, 80.0, 90.0), mean(&flex, ch, 80.0, 90.0));
        println!("hold {ch}: rigid {:.2} bar, flexible {:.2} bar", a / 1e5, b / 1e5);
        assert!(
            (a - b).abs() < 0.01 * a.abs().max(1e6),
            "{ch}: rigid {a} vs flexible {b}"
        );
    }
    let (fr, ff) = (
        metric(&rigid, "dominant_frequency_p3"),
        metric(&flex, "dominant_frequency_p3"),
    );
    println!("dominant frequency of p3: rigid {fr:.3} Hz, flexible {ff:.3} Hz");
    assert!(
        fr > 1.2 * ff,
        "rigid {fr} Hz should ring well above flexible {ff} Hz"
    );
}

/// Paper IV §5.3: with every stiffness x 0.55 and the bulk modulus 1e9 ->
/// 5.5e8 Pa, both springs of the mode (oil column and structure, in series)
/// scale by 0.55, so f scales by sqrt(0.55) = 0.742 whatever their shares
/// (the masses are unchanged). The measured ratio must match within 3 %
/// (the spectral peak of 8 s windows is read to ~1 %, and the CBVs' damping
/// shifts a damped peak slightly).
#[test]
fn calibrated_frequency_falls_by_the_hand_estimate() {
    let nominal = run_preset("nominal", None);
    let calibrated = run_preset("calibrated", None);
    let expected = 0.55f64.sqrt();
    for m in ["dominant_frequency_p2", "dominant_frequency_p3"] {
        let (a, b) = (metric(&nominal, m), metric(&calibrated, m));
        let ratio = b / a;
        println!(
            "{m}: nominal {a:.3} Hz, calibrated {b:.3} Hz, ratio {ratio:.4} (hand estimate {expected:.4})"
        );
        assert!((ratio / expected - 1.0).abs() < 0.03, "{m}: ratio {ratio}");
        // Paper V Fig. 7: the crane's frequency lies in 0.65 ... 1.9 Hz.
        assert!(a > 0.65 && a < 1.9, "{m} nominal {a} Hz outside paper V's range");
    }
}

/// Halving the step (2.5 -> 1.25 ms, substeps kept, so the hydraulic
/// substep halves too) changes the headline metrics by < 2 %; the energy
/// ledger closes to 1 % at both steps.
#[test]
fn step_halving_and_energy_ledger() {
    let coarse = run(&[], None);
    let fine = run(&[("numerics.dt", 1.25e-3)], None);
    for m in [
        "supply_energy",
        "valve_loss",
        "oscillation_p2",
        "oscillation_p3",
        "dominant_frequency_p2",
        "dominant_frequency_p3",
        "peak_pressure",
        "outer_travel",
    ] {
        let (a, b) = (metric(&coarse, m), metric(&fine, m));
        let rel = (a - b).abs() / b.abs();
        println!(
            "{m}: dt 2.5 ms {a:.6e}, 1.25 ms {b:.6e}, change {:.3} %",
            100.0 * rel
        );
        assert!(rel < 0.02, "{m} changes by {rel}");
    }
    for out in [&coarse, &fine] {
        let e = metric(out, "energy_balance_error");
        println!("energy balance error {e:.2e}");
        assert!(e < 0.01, "ledger residual {e}");
    }
}

/// Closed loop (paper V Fig. 1): feedforward + PI follows the 0.8 m
/// reference; the held jibs stay put.
#[test]
fn closed_loop_follows_the_reference() {
    let out = run(&[("control.mode", 1.0)], Some(0.01));
    let rms = metric(&out, "tracking_error_rms");
    let travel = metric(&out, "outer_travel");
    println!(
        "closed loop: tracking rms {:.2} mm, travel {travel:.4} m, hold drift {:.3} mm",
        rms * 1e3,
        metric(&out, "hold_drift") * 1e3
    );
    assert!(rms < 0.01, "tracking rms {rms} m");
    assert!((travel - 0.8).abs() < 0.01, "travel {travel} m");
    assert!(metric(&out, "hold_drift") < 2e-3);
}

/// A base accelerating upward at a constant 1.5 m/s^2 is, for the crane,
/// gravity of g + a: it starts at rest and holds pressures (g + a)/g times
/// the fixed base's (to 0.5 %: the friction-free statics are linear in g).
struct Lift(f64);
impl BaseMotion for Lift {
    fn state(&self, _t: f64) -> BaseState {
        BaseState {
            acceleration: Vec3::new(0.0, self.0, 0.0),
            ..BaseState::AT_REST
        }
    }
}

#[test]
fn moving_base() {
    let prm = KnuckleParams::default();
    let opts = RunOptions::recording(Some(0.01));
    let fixed = simulate_with(&prm, Drive::Sequence, None, &opts).unwrap();
    let still = simulate_with(&prm, Drive::Sequence, Some(&Lift(0.0)), &opts).unwrap();
    // Bit for bit: every channel (NaN ones, e.g. x_ref_outer in open loop,
    // compare by bits) and every metric both report, except the ledger's
    // bookkeeping, which on a base counts gravity's work as the base's
    // (supply_energy, energy_balance_error, mechanical_coupling_error;
    // potential_energy_change is left out and base_work, payload_heave_*
    // added).
    let channels = |o: &CycleOutput| -> Vec<u64> {
        o.recording
            .columns
            .iter()
            .flatten()
            .map(|v| v.to_bits())
            .collect()
    };
    assert_eq!(
        channels(&fixed),
        channels(&still),
        "a base at rest must give the fixed base's channels bit for bit"
    );
    let bookkeeping = [
        "supply_energy",
        "energy_balance_error",
        "mechanical_coupling_error",
        "potential_energy_change",
    ];
    for m in fixed.metrics.iter().filter(|m| !bookkeeping.contains(&m.name)) {
        let v = still
            .metric(m.name)
            .unwrap_or_else(|| panic!("{} missing on the base", m.name));
        assert_eq!(m.value.to_bits(), v.to_bits(), "{}: {} vs {v}", m.name, m.value);
    }
    assert!(metric(&still, "energy_balance_error") < 1e-3);
    let a = 1.5;
    let lifted = simulate_with(&prm, Drive::Sequence, Some(&Lift(a)), &opts).unwrap();
    let g = engine::mechanics::GRAVITY;
    for ch in ["p3_outer", "p3_intermediate", "p2_inner"] {
        let (p0, p1) = (mean(&fixed, ch, 1.0, 9.0), mean(&lifted, ch, 1.0, 9.0));
        let ratio = p1 / p0;
        println!(
            "{ch}: fixed {:.2} bar, lifted at {a} m/s^2 {:.2} bar, ratio {ratio:.4} (expected {:.4})",
            p0 / 1e5,
            p1 / 1e5,
            (g + a) / g
        );
        assert!((ratio / ((g + a) / g) - 1.0).abs() < 0.005, "{ch} ratio {ratio}");
    }
}

/// Every default that differs from the engine struct's own default names
/// its paper IV source (or the stated assumption) in `params`.
#[test]
fn every_changed_default_names_its_source() {
    let entries = KnuckleModel.parameters();
    let own = |prefix: &str, e: &engine::params::ParamEntry| -> Option<f64> {
        let rest = e.path.strip_prefix(prefix)?;
        let lists: [Vec<engine::params::ParamEntry>; 4] = [
            Cylinder::default().entries(),
            DirectionalValve::default().entries(),
            CounterbalanceValve::default().entries(),
            BlackBoxCbv::default().entries(),
        ];
        let (group, field) = rest.split_once('.')?;
        let list = match group {
            "cylinder" => &lists[0],
            "dcv" => &lists[1],
            "cbv" if prefix == "inner." => &lists[2],
            "cbv" => &lists[3],
            _ => return None,
        };
        list.iter().find(|d| d.path == field).map(|d| d.value)
    };
    let mut checked = 0;
    for e in &entries {
        for prefix in ["inner.", "intermediate.", "outer."] {
            if let Some(default) = own(prefix, e) {
                checked += 1;
                if default != e.value {
                    assert!(
                        e.info.source.contains("paper IV") || e.info.source.contains("assumption"),
                        "{} = {} (engine default {default}) has source `{}`",
                        e.path,
                        e.value,
                        e.info.source
                    );
                }
            }
        }
    }
    assert!(checked > 50, "only {checked} component parameters checked");
    // Presets apply cleanly.
    for p in ["nominal", "calibrated", "rigid"] {
        with_overrides(&preset(p)).unwrap();
    }
}

/// On a vessel in a sea (issue 10's first step, `sea.hs` > 0): the ledger
/// still closes (the base's loads' work counted as supply), the sea depends
/// on (seed, cycle) only, and the payload's heave, a rigid-body transport by
/// the vessel's linear RAOs, scales with Hs (to 2 %: the angles' small
/// non-linearity and the crane's own response).
#[test]
fn on_a_vessel_in_a_sea() {
    let run_sea = |hs: f64, stream: (u64, u64)| {
        let ov = vec![("sea.hs".to_string(), hs), ("sea.tp".to_string(), 8.0)];
        let opts = RunOptions {
            random_stream: Some(stream),
            ..RunOptions::recording(None)
        };
        KnuckleModel.simulate(&ov, &opts).unwrap()
    };
    let a = run_sea(2.0, (1, 5));
    let b = run_sea(2.0, (1, 5));
    let c = run_sea(2.0, (1, 6));
    let half = run_sea(1.0, (1, 5));
    let e = metric(&a, "energy_balance_error");
    let (h2, h1) = (
        metric(&a, "payload_heave_rms"),
        metric(&half, "payload_heave_rms"),
    );
    println!(
        "Hs 2 m, Tp 8 s: payload heave rms {h2:.3} m (peak {:.3} m), Hs 1 m: {h1:.3} m, ratio {:.4}; energy balance error {e:.2e}; base work {:.0} J",
        metric(&a, "payload_heave_peak"),
        h2 / h1,
        metric(&a, "base_work")
    );
    assert!(e < 0.01, "ledger residual {e}");
    assert_eq!(
        metric(&a, "payload_heave_rms").to_bits(),
        metric(&b, "payload_heave_rms").to_bits()
    );
    assert_ne!(metric(&a, "payload_heave_rms"), metric(&c, "payload_heave_rms"));
    assert!((h2 / h1 / 2.0 - 1.0).abs() < 0.02, "ratio {}", h2 / h1);
    // In calm water the heave metrics do not apply.
    assert!(run(&[], None).metric("payload_heave_rms").is_none());
}

/// Crane-kinematic compensation of the yoke (issue 10 item 7, `ahc.mode =
/// 3`), three seas at Hs 0.5 m: with it off the crane holding its pose, the
/// yoke follows the hull point it is carried by (the rms of that point's
/// world height after `ahc.settle_time`, computed from the vessel's motion
/// alone, within 3 %: the crane's elastic and valve-leakage motion beside
/// the rigid transport); with it on, the yoke's heave falls well below
/// (measured 0.14-0.24; the bound 0.4 fails for a compensation that does
/// nothing, 1, pushes the wrong way, > 1, or inverts the near-singular
/// Jacobian undamped, 0.51-0.71). The outer jib is lowered to ~20 deg above
/// horizontal (stroke 1 m), where joint D moves the yoke vertically; at the
/// default 0.2 m it stands at ~60 deg and moves it mostly sideways. The
/// winch modes are refused: this crane has none.
#[test]
fn crane_kinematic_compensation_holds_the_yoke() {
    let ov: Vec<(String, f64)> = [
        ("sea.hs", 0.5),
        ("sea.tp", 8.0),
        ("ahc.mode", 3.0),
        ("cycle.outer_stroke", 1.0),
        ("cycle.start_time", 5.0),
        ("cycle.extend_time", 20.0),
        ("cycle.hold_time", 10.0),
        ("cycle.retract_time", 15.0),
        ("cycle.rest_time", 10.0),
    ]
    .iter()
    .map(|(k, v)| (k.to_string(), *v))
    .collect();
    let prm = with_overrides(&ov).unwrap();
    let strokes = offshore::knuckle::simulate::initial_strokes(&prm);
    let dt = prm.numerics.dt;
    for stream in [(3, 1), (3, 3), (0, 0)] {
        let opts = RunOptions {
            random_stream: Some(stream),
            ..RunOptions::recording(None)
        };
        let out = KnuckleModel.simulate(&ov, &opts).unwrap();
        let (on, off, ratio) = (
            metric(&out, "payload_heave_rms"),
            metric(&out, "payload_heave_off_rms"),
            metric(&out, "compensation_ratio"),
        );
        // The hull point under the yoke at rest.
        let (_, vessel) = offshore::sea::sea_and_vessel(&prm.sea, &prm.vessel, 60.0, &opts).unwrap();
        let g0 = {
            let s = vessel.state(0.0);
            s.to_base(Vec3::new(0.0, -9.80665, 0.0) - s.acceleration)
        };
        let (km, _) = offshore::knuckle::simulate::at_rest(&prm, strokes, g0).unwrap();
        let tip = km.mech.point(km.yoke.0, km.yoke.1);
        let z: Vec<f64> = ((prm.ahc.settle_time / dt).round() as usize..(60.0 / dt).round() as usize)
            .map(|n| vessel.state(n as f64 * dt).point_to_world(tip).y)
            .collect();
        let m = z.iter().sum::<f64>() / z.len() as f64;
        let hull = (z.iter().map(|v| (v - m) * (v - m)).sum::<f64>() / z.len() as f64).sqrt();
        println!(
            "Hs 0.5 m, 60 s, stream {stream:?}: yoke heave {on:.4} m compensated, {off:.4} m holding (hull point {hull:.4} m), ratio {ratio:.3}"
        );
        assert!(
            (off / hull - 1.0).abs() < 0.03,
            "holding {off} m, hull point {hull} m"
        );
        assert!(ratio < 0.4, "ratio {ratio}");
        assert!((ratio - on / off).abs() < 1e-12);
    }
    let mut winch = ov.clone();
    winch[2].1 = 1.0;
    let err = KnuckleModel
        .simulate(&winch, &RunOptions::recording(None))
        .unwrap_err()
        .to_string();
    assert!(err.contains("ahc.mode = 1") && err.contains("no winch"), "{err}");
}
