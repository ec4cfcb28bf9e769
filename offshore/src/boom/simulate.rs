//! One run of the single-boom crane: rapier boom + hydraulic circuit,
//! stepped by the scheme of `engine::sim` (hydraulics sub-stepped inside
//! each rapier step: Rosenbrock ROS2 in the default second-order scheme,
//! the linearly implicit Euler in the first-order one, numerics.scheme).

use super::channels::{channel_infos, Ch};
use super::circuit::{circuit_flows, P1, P2, P3, PC, STATES};
use super::drive::{Command, Commander, Drive};
use super::mechanism::{build_mechanism, root_oil_column_frequency, FLEXIBLE_STABLE_OMEGA_H};
use super::metrics::{collect_metrics, Accumulators, Windows};
use super::params::BoomParams;
use super::sensors::SensorModel;
use engine::control::Feedforward;
use engine::hydraulics::{apply_command_deadband, cbv_flow, Cavitation, SpoolState, SpoolStepCoefficients};
use engine::sim::{CycleOutput, ModelError, Recorder, RunOptions, StiffScheme};

/// Checks combinations the per-parameter ranges cannot express.
pub fn validate(prm: &BoomParams) -> Result<(), ModelError> {
    let c = &prm.cycle;
    let h = prm.cylinder.stroke;
    let bad = |m: String| Err(ModelError::Invalid(m));
    if c.stroke_low > h || c.stroke_high > h {
        return bad(format!(
            "cycle.stroke_low and cycle.stroke_high must lie within [0, cylinder.stroke = {h}] m"
        ));
    }
    if 2.0 * c.ramp_time > c.move_time {
        return bad(format!(
            "cycle.ramp_time = {} s must be at most half of cycle.move_time = {} s",
            c.ramp_time, c.move_time
        ));
    }
    if c.hold_time < prm.numerics.dt || c.move_time - 2.0 * c.ramp_time < prm.numerics.dt {
        return bad(format!(
            "cycle.hold_time and the constant-velocity part of a move (cycle.move_time - 2 cycle.ramp_time) must each last at least one step (numerics.dt = {} s)",
            prm.numerics.dt
        ));
    }
    if prm.geometry.bending_compliance > 0.0 && prm.geometry.cog_distance <= prm.geometry.rod_eye_distance {
        return bad(
            "geometry.cog_distance must exceed geometry.rod_eye_distance for the flexible boom".into(),
        );
    }
    if prm.cylinder.rod_diameter >= prm.cylinder.piston_diameter {
        return bad("cylinder.rod_diameter must be smaller than cylinder.piston_diameter".into());
    }
    let (r, b) = (prm.geometry.rod_eye_distance, prm.geometry.base_below_pivot);
    let (lo, hi) = ((r - b).abs(), r + b);
    let (l0, l1) = (
        prm.geometry.cylinder_min_length,
        prm.geometry.cylinder_min_length + h,
    );
    if l0 <= lo || l1 >= hi {
        return bad(format!(
            "geometry: cylinder lengths [{l0}, {l1}] m must lie strictly within the reachable range ({lo}, {hi}) m of base and rod eye"
        ));
    }
    Ok(())
}

/// Mechanical steps per numerics.dt of the flexible boom (at least 1).
fn flexible_substeps(prm: &BoomParams) -> f64 {
    prm.numerics.flexible_substeps.round().max(1.0)
}

/// The flexible boom's parameters with its own, shorter mechanical step:
/// numerics.dt / numerics.flexible_substeps, and as many hydraulic substeps
/// per mechanical step as keep the hydraulic step at most numerics.dt /
/// numerics.substeps. Halving numerics.dt still halves every step, so the
/// step-halving checks keep their meaning.
fn flexible_stepping(prm: &BoomParams) -> BoomParams {
    let mut p = prm.clone();
    let n = flexible_substeps(prm);
    p.numerics.dt = prm.numerics.dt / n;
    p.numerics.substeps = (prm.numerics.substeps.round().max(1.0) / n).ceil();
    p
}

/// The flexible boom's mechanical step must resolve its root part on the
/// oil column ([`root_oil_column_frequency`]): beyond
/// [`FLEXIBLE_STABLE_OMEGA_H`] the explicit coupling grows from round-off
/// at rest (measured at dt = 5 ms without sub-steps: p2 swings by 14 bar
/// within 1 s of holding still).
fn check_flexible_step(prm: &BoomParams, x0: f64) -> Result<(), ModelError> {
    let omega = root_oil_column_frequency(prm, x0);
    let h = prm.numerics.dt;
    if omega * h <= FLEXIBLE_STABLE_OMEGA_H {
        return Ok(());
    }
    let needed = (omega * h * flexible_substeps(prm) / FLEXIBLE_STABLE_OMEGA_H).ceil();
    Err(ModelError::Invalid(format!(
        "the flexible boom's mechanical step {h:.3e} s (numerics.dt / numerics.flexible_substeps) is above the stability limit {:.3e} s of its root part on the oil column ({omega:.0} rad/s at stroke {x0} m): raise numerics.flexible_substeps to at least {needed} (allowed [1, 100]) or lower numerics.dt",
        FLEXIBLE_STABLE_OMEGA_H / omega
    )))
}

/// The order (1 or 2) of the hydraulic-mechanical stepping, numerics.scheme.
fn scheme_order(prm: &BoomParams) -> usize {
    if prm.numerics.scheme >= 1.5 {
        2
    } else {
        1
    }
}

/// Runs one duty cycle.
pub fn simulate(prm: &BoomParams, opts: &RunOptions) -> Result<CycleOutput, ModelError> {
    simulate_with(prm, Drive::DutyCycle, opts)
}

/// Runs the boom driven by `drive`.
pub fn simulate_with(prm: &BoomParams, drive: Drive, opts: &RunOptions) -> Result<CycleOutput, ModelError> {
    validate(prm)?;
    let flexible = prm.geometry.bending_compliance > 0.0;
    let substepped;
    let prm = if flexible {
        substepped = flexible_stepping(prm);
        &substepped
    } else {
        prm
    };
    let cyl = &prm.cylinder;
    let (ap, aa) = (cyl.piston_area(), cyl.rod_side_area());
    let dt = prm.numerics.dt;
    let substeps = prm.numerics.substeps.round().max(1.0) as usize;
    let h = dt / substeps as f64;
    let l_min = prm.geometry.cylinder_min_length;
    let ff = Feedforward::from_valve(ap, aa, prm.dcv.cv_pb.min(prm.dcv.cv_pa), prm.dcv.p0);
    let mut commander = Commander::new(prm, drive, ff);
    let duration = commander.duration(prm);
    let steps = (duration / dt).round() as usize;
    let x0 = commander.initial_stroke(prm);
    if flexible {
        check_flexible_step(prm, x0)?;
    }
    let mut boom = build_mechanism(prm, x0);
    let beta = prm.fluid.bulk_modulus;
    let pv = prm.fluid.vapour_pressure;
    let mut p = [0.0; STATES];
    p[P2] = prm.initial.piston_pressure_scale * boom.holding_force(prm, x0) / ap;
    // Full compensator at rest: closed, p_c = p_LS + p0 + K_c (paper II eq. 9 with u_c = 0).
    p[PC] = prm.dcv.p0 + prm.dcv.k_c;
    let mut spool = SpoolState::default();
    let spool_k = SpoolStepCoefficients::new(h, &prm.dcv.spool);
    let integrator = StiffScheme::of_order(scheme_order(prm), [1e5; STATES]);
    let second_order = integrator.order() >= 2;
    let mut cav = [Cavitation::default(); 3];
    let mut acc = Accumulators::new(&boom.mech);
    let windows = Windows::new(prm);
    let mut rec = Recorder::new(
        channel_infos(),
        opts.record_interval.unwrap_or(1.0),
        opts.record_interval.is_some(),
    );
    let full_comp = prm.dcv.compensator_model >= 0.5;
    let mut sensors = SensorModel::new(&prm.sensors, [x0, p[P1], p[P2], p[P3]]);

    let mut kin = boom.cylinder.kinematics(&boom.mech);
    // The stroke rate of the step before, for the second-order rate at t.
    let mut v_before = kin.rate;
    // The step loop, so that a failure keeps the channels recorded up to
    // it (ModelError::with_trace; issue 36 item 3).
    let stepped = (|| -> Result<(), ModelError> {
        for n in 0..steps {
            let t = n as f64 * dt;
            opts.check_progress(n, t, rec.values(), Ch::Count as usize)?;
            // kin.rate is the rate over the step just taken, v(t - dt/2) in
            // the leapfrog's staggering.
            let (x, v) = (kin.length - l_min, kin.rate);
            let Command { x_ref, v_ref, u_ref } = commander.command(t, x, dt);
            let u_valve = apply_command_deadband(u_ref, prm.dcv.command_deadband);
            sensors.update([x, p[P1], p[P2], p[P3]], dt);

            if rec.due(t) {
                let f = circuit_flows(prm, &p, spool.position, x, v);
                let fh = cyl.hydraulic_force(p[P2], p[P3]);
                let [xs, p1s, p2s, p3s] = sensors.readings(&prm.sensors);
                let mut row = [0.0; Ch::Count as usize];
                row[Ch::X as usize] = xs;
                row[Ch::V as usize] = v;
                row[Ch::THETA as usize] = boom.mech.joint_angle(boom.joint);
                row[Ch::P1 as usize] = p1s;
                row[Ch::P2 as usize] = p2s;
                row[Ch::P3 as usize] = p3s;
                row[Ch::PC as usize] = f.dcv.p_comp;
                row[Ch::UREF as usize] = u_ref;
                row[Ch::USPOOL as usize] = spool.position;
                row[Ch::XREF as usize] = x_ref;
                row[Ch::VREF as usize] = v_ref;
                row[Ch::QMETER as usize] = f.dcv.q_meter;
                row[Ch::QCBV as usize] = f.cbv.q;
                row[Ch::XICBV as usize] = f.cbv.opening;
                row[Ch::FH as usize] = fh;
                row[Ch::FF as usize] = cyl.friction_force(v, fh);
                rec.push(t, &row);
            }
            // The CBV opening alone (paper III eq. 13), not the whole circuit.
            windows.sample(&mut acc, t, &p, || {
                cbv_flow(p[P1], p[P2], p[P3], &prm.cbv).opening
            });
            if x_ref.is_finite() {
                acc.tracking.add(x_ref - x, dt);
            }

            // Mechanics over [t, t + dt] with the cylinder force of the pressures
            // at t (a kick with forces at integer times, as Stormer-Verlet).
            // The velocity-dependent forces (friction, end-stop damping) take
            // the rate at t: second order, v(t) = (3 v(t - dt/2) - v(t - 3dt/2))/2
            // (linear extrapolation of the half-step rates, O(dt^2)); first
            // order, v(t - dt/2) itself, half a step late. Measured through
            // plant (iii) at 5 ms: a planted Stribeck hump's effect on p2 is
            // 27-31 % off in the first-order scheme (1.64 of 5.30 bar rms in
            // the full stroke) and 15-21 % in this one.
            let v_now = if second_order { 1.5 * v - 0.5 * v_before } else { v };
            v_before = v;
            let fh = cyl.hydraulic_force(p[P2], p[P3]);
            let f_fric = cyl.friction_force(v_now, fh);
            let f_end = cyl.end_stop_force(x, v_now);
            boom.mech.clear_forces();
            boom.cylinder.apply(&mut boom.mech, &kin, fh + f_fric + f_end);
            boom.mech.step();
            kin = boom.cylinder.kinematics(&boom.mech);
            if !kin.rate.is_finite() || kin.rate.abs() > prm.numerics.max_velocity {
                return Err(ModelError::Diverged {
                    time: t + dt,
                    reason: format!(
                        "cylinder velocity {:.4e} m/s beyond numerics.max_velocity = {} m/s",
                        kin.rate, prm.numerics.max_velocity
                    ),
                });
            }
            let dx = kin.length - l_min - x;
            acc.add_mechanics(fh, f_fric, f_end, dx);

            // Hydraulics over [t, t + dt] along the stroke the mechanics just
            // took: volumes follow the displacement exactly (leapfrog staggering:
            // pressures at integer times, stroke rate at half steps).
            let v_half = dx / dt;
            for k in 0..substeps {
                let x_start = x + v_half * (k as f64 * h);
                let x_end = x + v_half * ((k + 1) as f64 * h);
                // Second order: the command at the substep's midpoint (held
                // over the substep, the midpoint rule); first order, the
                // command at t held over the whole step.
                let u_valve = if second_order {
                    let t_mid = t + (k as f64 + 0.5) * h;
                    apply_command_deadband(commander.valve_command(t_mid), prm.dcv.command_deadband)
                } else {
                    u_valve
                };
                let u_start = spool.position;
                spool.step_with(u_valve, &spool_k);
                let u = spool.position;
                let before = p;
                // Spool and stroke move linearly within the substep; the form
                // (1 - s) a + s b is exact at both ends, so the first-order
                // scheme, which takes s = 1, sees u and x_end themselves.
                let rates = |s: f64, state: &[f64; STATES]| {
                    let lerp = |a: f64, b: f64| (1.0 - s) * a + s * b;
                    circuit_flows(prm, state, lerp(u_start, u), lerp(x_start, x_end), v_half).rates
                };
                if !integrator.step(&mut p, h, rates) {
                    return Err(ModelError::Diverged {
                        time: t,
                        reason: "singular hydraulic Jacobian".into(),
                    });
                }
                for (i, c) in cav.iter_mut().enumerate() {
                    p[i] = c.clamp(p[i], pv, h);
                }
                let f = circuit_flows(prm, &p, u, x_end, v_half);
                acc.add_hydraulics(
                    &f,
                    &before,
                    &p,
                    h,
                    prm,
                    full_comp,
                    beta,
                    v_half * (0.5 * (p[P2] + before[P2]) * ap - 0.5 * (p[P3] + before[P3]) * aa),
                );
            }
            for (i, &pi_) in p.iter().enumerate() {
                if !pi_.is_finite() || pi_.abs() > prm.numerics.max_pressure {
                    let name = ["p1", "p2", "p3", "pc"][i];
                    return Err(ModelError::Diverged {
                        time: t + dt,
                        reason: format!(
                            "{name} = {pi_:.4e} Pa beyond numerics.max_pressure = {:.3e} Pa",
                            prm.numerics.max_pressure
                        ),
                    });
                }
            }
        }
        Ok(())
    })();
    if let Err(e) = stepped {
        return Err(e.with_trace(rec.finish()));
    }
    let final_stroke = kin.length - l_min;
    let metrics = collect_metrics(prm, &acc, &boom.mech, &cav, duration, final_stroke, &ff);
    Ok(CycleOutput {
        violations: super::guard::physics_guard(prm).check(&metrics),
        metrics,
        recording: rec.finish(),
        undefined: Vec::new(),
    })
}
