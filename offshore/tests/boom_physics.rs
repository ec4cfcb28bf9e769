//! Physics of the paper III boom (issue 2, "What it must show"). Each test
//! would fail if the physics or the code were wrong; tolerances say why.

use engine::mechanics::GRAVITY;
use engine::params::Parameters;
use engine::sim::{CycleOutput, RunOptions};
use offshore::boom::{simulate, BoomParams};

fn run(prm: &BoomParams, record: Option<f64>) -> CycleOutput {
    simulate(prm, &RunOptions::recording(record)).expect("cycle completes")
}

/// Largest change of `channel` from its first sample before the lift
/// starts (t < 0.9 s; the duty cycle moves at 1 s).
fn drift_while_holding(out: &CycleOutput, channel: &str) -> f64 {
    let rec = &out.recording;
    let (t, c) = (&rec.time, rec.channel(channel).unwrap());
    (0..t.len())
        .filter(|&k| t[k] < 0.9)
        .map(|k| (c[k] - c[0]).abs())
        .fold(0.0, f64::max)
}

fn with(sets: &[(&str, f64)]) -> BoomParams {
    let mut p = BoomParams::default();
    for (k, v) in sets {
        p.set(k, *v).unwrap();
    }
    p
}

/// Holding still: p2 settles at the moment balance of the 5000 kg load.
/// Started 20 % below equilibrium, the boom sinks onto its oil column and
/// the pressure must come out of the dynamics.
#[test]
fn holding_pressure_matches_moment_balance() {
    let prm = with(&[("initial.piston_pressure_scale", 0.8), ("cycle.start_time", 3.0)]);
    let out = run(&prm, Some(0.01));
    let rec = &out.recording;
    let t = 2.9;
    let (theta, x, p2, p3) = (
        rec.at("theta", t).unwrap(),
        rec.at("x", t).unwrap(),
        rec.at("p2", t).unwrap(),
        rec.at("p3", t).unwrap(),
    );
    // Independent statics: torques about the pivot A with vectors.
    let g = &prm.geometry;
    let c = [g.rod_eye_distance * theta.cos(), g.rod_eye_distance * theta.sin()];
    let bc = [c[0], c[1] + g.base_below_pivot];
    let len = (bc[0] * bc[0] + bc[1] * bc[1]).sqrt();
    assert!(
        (len - g.cylinder_min_length - x).abs() < 1e-9,
        "stroke and angle agree"
    );
    let e = [bc[0] / len, bc[1] / len];
    let lever = c[0] * e[1] - c[1] * e[0];
    let force = g.mass * GRAVITY * g.cog_distance * theta.cos() / lever;
    let p2_static = (force + p3 * prm.cylinder.rod_side_area()) / prm.cylinder.piston_area();
    let err = (p2 / p2_static - 1.0).abs();
    assert!(
        err < 5e-3,
        "p2 {p2:.6e} vs moment balance {p2_static:.6e}: {err:.2e}"
    );
    // It really moved there: the initial pressure was 20 % low.
    let p2_0 = rec.channel("p2").unwrap()[0];
    assert!((p2_0 / p2_static - 0.8).abs() < 0.01);
}

/// Started in equilibrium the boom does not move before the lift starts
/// (catches forces acting on not-yet-initialised masses in the first step),
/// rigid or flexible (the flexible boom settled into its static sag first:
/// started from the rigid boom's holding force, its p2 drifted by 0.25 bar
/// in the first 0.5 s).
#[test]
fn starts_at_rest() {
    for compliance in [0.0, 1.55e-7] {
        let prm = with(&[("geometry.bending_compliance", compliance)]);
        let out = run(&prm, Some(0.005));
        let (x, p2) = (drift_while_holding(&out, "x"), drift_while_holding(&out, "p2"));
        // 1 um: the oil column alone would settle a 1 % load error by ~0.01 mm.
        assert!(x < 1e-6, "compliance {compliance}: x drifts {x} m while holding");
        // 10 Pa: 1e-5 of the 1 bar sensor noise's square would show; 1e-6 of p2.
        assert!(
            p2 < 10.0,
            "compliance {compliance}: p2 drifts {p2} Pa while holding"
        );
    }
}

/// Lifting at constant command: the metering flow is the spool opening times
/// C_v sqrt(p0), whatever the load (paper III eq. 18, 26); the piston takes it.
#[test]
fn metering_flow_is_load_independent() {
    let mut flows = Vec::new();
    for mass in [5000.0, 2500.0] {
        let prm = with(&[("geometry.mass", mass)]);
        let out = run(&prm, Some(0.01));
        let rec = &out.recording;
        // Mid-lift, constant velocity reference (1 s ramps, 8 s move from t = 1 s).
        // Averages over 2 s of constant reference (the lift start excites a
        // few-Hz oscillation of the oil column, paper III §5.2.3).
        let window = |name: &str| {
            let col = rec.channel(name).unwrap();
            let k: Vec<usize> = (0..rec.time.len())
                .filter(|&k| rec.time[k] >= 3.0 && rec.time[k] < 5.0)
                .collect();
            k.iter().map(|&k| col[k]).sum::<f64>() / k.len() as f64
        };
        let u = window("u_spool");
        let q = window("q_meter");
        let d = &prm.dcv;
        let opening = (u - d.ol_pb) / (1.0 - d.ol_pb);
        let expect = opening * d.cv_pb * d.p0.sqrt();
        assert!(
            (q / expect - 1.0).abs() < 0.02,
            "mass {mass}: q {q:.4e} vs {expect:.4e}"
        );
        // Continuity: the piston takes that flow (compressibility at steady pressure ~0).
        let v = window("v");
        let q_piston = v * prm.cylinder.piston_area();
        assert!(
            (q_piston / q - 1.0).abs() < 0.02,
            "mass {mass}: piston {q_piston:.4e} vs metering {q:.4e}"
        );
        flows.push(q);
    }
    assert!(
        (flows[0] / flows[1] - 1.0).abs() < 1e-3,
        "load independent: {flows:?}"
    );
}

/// Lowering: psi = 3 oscillates strongly (paper III Fig. 12), psi = 1 much
/// less (Fig. 13); feedforward alone does not follow the reference (Fig. 11).
/// Nothing in the model is tuned for this: it comes from two throttling
/// valves in series (compensator and CBV, paper III §5.1).
#[test]
fn lowering_oscillation_falls_with_pilot_ratio() {
    let o3 = run(&BoomParams::default(), None);
    let o1 = run(&with(&[("cbv.psi", 1.0)]), None);
    let (a, b) = (
        o3.metric("oscillation_p2").unwrap(),
        o1.metric("oscillation_p2").unwrap(),
    );
    eprintln!(
        "oscillation_p2: psi=3 {a:.3e}, psi=1 {b:.3e} Pa^2 s, ratio {:.2}",
        a / b
    );
    // Measured ratio ~4.8; a ratio below 2 would no longer be "markedly less".
    assert!(a / b > 2.0, "psi=3 / psi=1 oscillation ratio {}", a / b);
    // Strong means large against the steady level: rms above 5 % of p2 while lowering.
    let t_lower = 8.0;
    let rms = (a / t_lower).sqrt();
    let p2 = o3.metric("p2_lowering").unwrap();
    assert!(rms > 0.05 * p2, "rms oscillation {rms:.3e} Pa vs p2 {p2:.3e} Pa");
    // The oscillation of psi = 3 is violent enough to cavitate the rod side (paper III §5).
    assert!(o3.metric("cavitation_time_p3").unwrap() > 0.1);
    // Feedforward only: the position does not return to the reference.
    let e = o3.metric("tracking_final").unwrap().abs();
    assert!(e > 0.01, "final error {e} m");
    // ... while PI feedback (paper III §4.4: "relatively easy") removes most of it.
    let fb = run(&with(&[("feedback.kp", 5.0), ("feedback.ki", 2.0)]), None);
    let e_fb = fb.metric("tracking_final").unwrap().abs();
    assert!(e_fb < 0.2 * e, "with feedback {e_fb} m vs {e} m");
}

/// Halving the step: supply energy, final stroke and steady pressures move
/// < 1 %, oscillation levels < 5 %; the energy ledger closes within 1 %.
#[test]
fn step_halving_converges_and_energy_balances() {
    for psi in [3.0, 1.0] {
        let base = with(&[("cbv.psi", psi)]);
        let mut half = base.clone();
        half.numerics.dt *= 0.5;
        let (a, b) = (run(&base, None), run(&half, None));
        for (name, tol) in [
            ("supply_energy", 0.01),
            ("final_stroke", 0.01),
            ("p2_hold", 0.01),
            ("p2_lowering", 0.01),
            ("p3_lowering", 0.01),
            ("oscillation_p2", 0.05),
            ("oscillation_p3", 0.05),
        ] {
            let (x, y) = (a.metric(name).unwrap(), b.metric(name).unwrap());
            let rel = (x / y - 1.0).abs();
            eprintln!("psi={psi} {name}: {x:.6e} -> {y:.6e} ({rel:.2e})");
            assert!(rel < tol, "psi={psi} {name}: {x} vs {y} ({rel:.3})");
        }
        for out in [&a, &b] {
            let r = out.metric("energy_residual_relative").unwrap();
            assert!(r < 0.01, "psi={psi}: energy residual {r}");
        }
    }
}

/// End stops hold the stroke inside [0, stroke]: the boom dropped without
/// oil pressure onto the lower stop comes to rest on it; driven by a stiff
/// PI loop against the upper stop it bounces within the penetration a
/// penalty contact of that stiffness allows at the impact speed (an
/// unstable contact would inject energy and penetrate further).
#[test]
fn end_stops_hold_without_explosion() {
    let drop = with(&[
        ("cycle.stroke_low", 0.0),
        ("cycle.stroke_high", 0.0),
        ("initial.piston_pressure_scale", 0.0),
    ]);
    let out = run(&drop, Some(0.001));
    let x = out.recording.channel("x").unwrap();
    let lo = x.iter().cloned().fold(f64::MAX, f64::min);
    // Static penetration under the ~1.6e5 N load on the 1e8 N/m stop is 1.6 mm.
    assert!(lo < 0.0 && lo > -5e-3, "lower stop: min x {lo}");
    let v_end = *out.recording.channel("v").unwrap().last().unwrap();
    assert!(v_end.abs() < 1e-3, "at rest on the stop, v = {v_end}");

    let push = with(&[
        ("cycle.stroke_low", 0.9),
        ("cycle.stroke_high", 1.0),
        ("feedback.kp", 200.0),
        ("feedback.ki", 400.0),
    ]);
    let out = run(&push, Some(0.001));
    let rec = &out.recording;
    let hi = rec.channel("x").unwrap().iter().cloned().fold(f64::MIN, f64::max);
    let v_max = rec
        .channel("v")
        .unwrap()
        .iter()
        .fold(0.0f64, |a, v| a.max(v.abs()));
    let cyl = &push.cylinder;
    // Effective mass of the boom at the cylinder at full stroke: I_A / lever^2.
    let g = &push.geometry;
    let theta = g.angle_at_stroke(cyl.stroke);
    let lever = g.rod_eye_distance * g.base_below_pivot * theta.cos() / (g.cylinder_min_length + cyl.stroke);
    let m_eff = g.mass * g.cog_distance.powi(2) / lever.powi(2);
    let allowed = v_max * (m_eff / cyl.end_stop_stiffness).sqrt()
        + push.supply.pressure * cyl.piston_area() / cyl.end_stop_stiffness;
    assert!(hi > cyl.stroke, "upper stop reached: max x {hi}");
    assert!(
        hi - cyl.stroke < allowed,
        "penetration {} m beyond the undamped bound {allowed} m",
        hi - cyl.stroke
    );
    // Back inside the stroke range at the end (the loop lowers to 0.9 m).
    let x_end = *rec.channel("x").unwrap().last().unwrap();
    assert!(x_end > 0.0 && x_end < cyl.stroke, "x at the end {x_end}");
}

/// A flexible boom whose mechanical step cannot resolve its light root
/// part on the oil column is refused with the field to change, not run
/// into a numerical oscillation: at 300 kg the root part's frequency is
/// 1255 rad/s, and 5 ms over the default 4 sub-steps is 2.3 times the
/// limit. With the sub-steps the message asks for, it holds still.
#[test]
fn a_flexible_boom_too_light_for_its_step_is_refused() {
    let light = [("geometry.bending_compliance", 1.55e-7), ("geometry.mass", 300.0)];
    let err = simulate(&with(&light), &RunOptions::recording(None))
        .unwrap_err()
        .to_string();
    assert!(err.contains("numerics.flexible_substeps"), "{err}");
    assert!(err.contains("at least 12"), "{err}");
    let mut prm = with(&light);
    prm.set("numerics.flexible_substeps", 12.0).unwrap();
    let drift = drift_while_holding(&run(&prm, Some(0.005)), "p2");
    assert!(drift < 10.0, "p2 drifts {drift} Pa while holding");
}

/// The second-order scheme (numerics.scheme = 2: ROS2 hydraulic substeps,
/// the command at their midpoints, friction at the extrapolated rate)
/// converges faster than the first-order one. The p2 trace of the
/// default cycle against a reference at 0.3125 ms (order 2): measured rms
/// 9.76 / 4.55 / 2.07 bar for order 1 and 5.43 / 2.12 / 0.84 bar for
/// order 2 at 5 / 2.5 / 1.25 ms. Asserted: order 2 below 0.6 x order 1's
/// error at each step (measured 0.56, 0.47, 0.41), and its error falling
/// by more than 2.35 x from 2.5 to 1.25 ms (measured 2.53; order 1 2.20,
/// which the bound separates: exactly first order would be 2, second 4,
/// the non-smooth valves and cavitation keep it between).
#[test]
fn the_second_order_scheme_converges_faster() {
    let p2 = |dt: f64, scheme: f64| {
        let prm = with(&[("numerics.dt", dt), ("numerics.scheme", scheme)]);
        run(&prm, Some(0.01)).recording.channel("p2").unwrap().to_vec()
    };
    let reference = p2(3.125e-4, 2.0);
    let error = |y: Vec<f64>| {
        let n = y.len().min(reference.len());
        let ss: f64 = (0..n).map(|k| (y[k] - reference[k]).powi(2)).sum();
        (ss / n as f64).sqrt()
    };
    let steps = [5e-3, 2.5e-3, 1.25e-3];
    let first: Vec<f64> = steps.iter().map(|&dt| error(p2(dt, 1.0))).collect();
    let second: Vec<f64> = steps.iter().map(|&dt| error(p2(dt, 2.0))).collect();
    for k in 0..steps.len() {
        assert!(
            second[k] < 0.6 * first[k],
            "at {} s: order 2 {} Pa, order 1 {} Pa",
            steps[k],
            second[k],
            first[k]
        );
    }
    let fall = second[1] / second[2];
    assert!(
        fall > 2.35,
        "order 2 error falls {fall} x per halving ({second:?})"
    );
    assert!(
        first[1] / first[2] < 2.35,
        "order 1 falls {} x",
        first[1] / first[2]
    );
}
