//! One run of the knuckle-boom crane: rapier multibody + three hydraulic
//! axes, stepped by the scheme of `engine::sim` (mechanics with the
//! cylinder forces of the pressures at the step's start, then each axis's
//! hydraulics sub-stepped along the stroke the mechanics took), optionally
//! on a moving base (`engine::mechanics::base_motion`).

use super::axis::{apply_cylinder, Axis, JointSpringDamper};
use super::channels::{channel_infos, Ch};
use super::circuit::{InnerCircuit, PcCircuit, Subsystem};
use super::compensation::{self, YokeCompensator};
use super::drive::sequence_duration;
use super::drive::{Commander, Drive};
use super::mechanism::{build, KnuckleMechanism};
use super::metrics::{collect_metrics, declarations, Samples};
use super::params::KnuckleParams;
use crate::sea::sea_and_vessel;
use crate::tip_compensation::sensor_stream;
use engine::hydraulics::Cylinder;
use engine::mechanics::{apply_base_motion, base_work, statics, BaseMotion, BaseState, Vec3, GRAVITY_DOWN};
use engine::sim::{CycleOutput, Metric, ModelError, Recorder, RunOptions};
use engine::vessel::VesselMotion;
use engine::waves::SeaRealisation;

/// Smallest distance of a starting stroke from either end [m]. Near an end
/// the short oil column (0.5 l dead volume) is stiff: beside the light
/// intermediate jib (~3 t reduced mass at cylinder 3) it rings at
/// ~1300 rad/s at zero stroke, beyond the 2/dt = 800 rad/s that the explicit
/// hydraulic-mechanical coupling resolves at dt = 2.5 ms; 3 cm of stroke
/// adds ~1.5 l and brings it below (assumption, measured: stroke 0 diverges
/// within 0.05 s).
pub const END_MARGIN: f64 = 0.03;

/// Checks combinations the per-parameter ranges cannot express.
pub fn validate(prm: &KnuckleParams) -> Result<(), ModelError> {
    let bad = |m: String| Err(ModelError::Invalid(m));
    super::guard::check_settings(prm).map_err(ModelError::Invalid)?;
    let c = &prm.cycle;
    for (name, cyl, x0) in [
        ("inner", &prm.inner.cylinder, c.inner_stroke),
        ("intermediate", &prm.intermediate.cylinder, c.intermediate_stroke),
        ("outer", &prm.outer.cylinder, c.outer_stroke),
    ] {
        if cyl.rod_diameter >= cyl.piston_diameter {
            return bad(format!(
                "{name}.cylinder.rod_diameter must be smaller than {name}.cylinder.piston_diameter"
            ));
        }
        if x0 < END_MARGIN || x0 > cyl.stroke - END_MARGIN {
            return bad(format!(
                "cycle.{name}_stroke = {x0} m must lie within [{END_MARGIN}, {name}.cylinder.stroke - {END_MARGIN} = {:.3}] m: closer to an end the oil column is too stiff for the explicit coupling at numerics.dt ~ 2.5 ms",
                cyl.stroke - END_MARGIN
            ));
        }
    }
    let mode = prm.ahc.mode;
    if mode != 0.0 && mode != 3.0 {
        return bad(format!(
            "ahc.mode = {mode} must be 0 (off) or 3 (crane-kinematic): the knuckle crane has no winch for modes 1 and 2"
        ));
    }
    for (what, t) in [("extend_time", c.extend_time), ("retract_time", c.retract_time)] {
        if 2.0 * c.ramp_time > t {
            return bad(format!(
                "cycle.ramp_time = {} s must be at most half of cycle.{what} = {t} s",
                c.ramp_time
            ));
        }
    }
    Ok(())
}

/// Runs the paper IV test sequence on a fixed base, or in the sea of
/// `sea.*` on the vessel; with `ahc.mode = 3` the crane instead holds its
/// pose while compensating the yoke's heave, and the same sea is run again
/// with it off (holding, uncompensated) for `compensation_ratio`.
pub fn simulate(prm: &KnuckleParams, opts: &RunOptions) -> Result<CycleOutput, ModelError> {
    validate(prm)?;
    let sea = sea_and_vessel(&prm.sea, &prm.vessel, sequence_duration(prm), opts);
    let vessel = sea.as_ref().map(|(s, v)| (s, v));
    let base = vessel.map(|(_, v)| v as &dyn BaseMotion);
    if !compensation::enabled(&prm.ahc) {
        return run(prm, Drive::Sequence, base, vessel, false, opts).map(|(out, _)| guarded(prm, out));
    }
    let (mut out, on) = run(prm, Drive::Hold, base, vessel, true, opts)?;
    let quiet = RunOptions {
        record_interval: None,
        ..opts.clone()
    };
    let (_, off) = run(prm, Drive::Hold, base, vessel, false, &quiet)?;
    out.metrics.extend(compensation_metrics(on, off));
    Ok(guarded(prm, out))
}

/// `out` with the bounds of [`super::guard::physics_guard`] it broke and
/// the reasons for the declared metrics it gives no value
/// ([`super::metrics::why_undefined`]).
fn guarded(prm: &KnuckleParams, mut out: CycleOutput) -> CycleOutput {
    out.violations = super::guard::physics_guard(prm).check(&out.metrics);
    out.undefined = super::metrics::declarations()
        .into_iter()
        .filter(|d| out.metric(d.name).is_none_or(f64::is_nan))
        .map(|d| (d.name, super::metrics::why_undefined(d.name).to_string()))
        .collect();
    out
}

/// `compensation_ratio` and `payload_heave_off_rms` from the yoke's heave
/// rms [m] with compensation on and off; none in calm water.
fn compensation_metrics(on: f64, off: f64) -> Vec<Metric> {
    if off.is_nan() || off <= 1e-9 {
        return Vec::new();
    }
    [("compensation_ratio", on / off), ("payload_heave_off_rms", off)]
        .into_iter()
        .filter_map(|(name, value)| {
            let m = declarations().into_iter().find(|m| m.name == name)?;
            Some(Metric { value, ..m })
        })
        .collect()
}

/// Initial strokes [m] of cylinders 1-3.
pub fn initial_strokes(prm: &KnuckleParams) -> [f64; 3] {
    let c = &prm.cycle;
    [c.inner_stroke, c.intermediate_stroke, c.outer_stroke]
}

/// Minimum lengths [m] of cylinders 1-3.
pub fn min_lengths(prm: &KnuckleParams) -> [f64; 3] {
    [
        prm.inner.mounting.min_length,
        prm.intermediate.mounting.min_length,
        prm.outer.mounting.min_length,
    ]
}

/// The crane at rest at the cylinder strokes `strokes` [m], its pose in
/// static equilibrium (segments deflected) under `gravity` [m/s^2, base
/// frame]; returns the mechanism and the cylinder forces [N] (positive
/// pushing apart).
pub fn at_rest(
    prm: &KnuckleParams,
    strokes: [f64; 3],
    gravity: Vec3,
) -> Result<(KnuckleMechanism, [f64; 3]), ModelError> {
    let mut km = build(prm);
    km.mech.set_gravity(gravity);
    // A first guess on the working branch of each cylinder's triangle
    // (geometry module: inner jib up, intermediate and outer folding down
    // as their cylinders extend): 36, -8 and 33 deg at the default strokes.
    let guess = [0.63, -0.14, 0.57];
    km.mech
        .set_joint_angles(&km.jib_joints.iter().copied().zip(guess).collect::<Vec<_>>());
    let l0 = min_lengths(prm);
    let lengths: Vec<f64> = (0..3).map(|i| l0[i] + strokes[i]).collect();
    let forces = statics::settle(&mut km.mech, &km.cylinders, &lengths, &km.jib_joints)
        .map_err(|e| ModelError::Invalid(format!("knuckle crane at the initial cylinder strokes: {e}")))?;
    Ok((km, [forces[0], forces[1], forces[2]]))
}

/// Chamber pressures (piston, rod) [Pa] that hold the force `f` [N] with the
/// other chamber at tank pressure.
pub fn holding_pressures(cyl: &Cylinder, f: f64) -> (f64, f64) {
    if f >= 0.0 {
        (f / cyl.piston_area(), 0.0)
    } else {
        (0.0, -f / cyl.rod_side_area())
    }
}

/// Runs the crane driven by `drive`, on a fixed base (`base = None`) or on
/// one that moves.
pub fn simulate_with(
    prm: &KnuckleParams,
    drive: Drive,
    base: Option<&dyn BaseMotion>,
    opts: &RunOptions,
) -> Result<CycleOutput, ModelError> {
    validate(prm)?;
    run(prm, drive, base, None, false, opts).map(|(out, _)| guarded(prm, out))
}

/// [`simulate_with`], recording the wave elevation and the vessel's heave
/// when the base is a vessel in a sea (`vessel`), with the yoke's
/// crane-kinematic compensation when `compensate`; returns the output and
/// the yoke's heave rms [m] (NaN on a fixed base). The heave is the yoke's
/// world displacement due to the base's motion: while the crane runs the
/// sequence, its world height less its base-frame height; while it holds
/// (`Drive::Hold`), its whole world displacement, which the compensation's
/// own motion is meant to cancel.
fn run(
    prm: &KnuckleParams,
    drive: Drive,
    base: Option<&dyn BaseMotion>,
    vessel: Option<(&SeaRealisation, &VesselMotion)>,
    compensate: bool,
    opts: &RunOptions,
) -> Result<(CycleOutput, f64), ModelError> {
    let dt = prm.numerics.dt;
    let substeps = prm.numerics.substeps.round().max(1.0) as usize;
    let h = dt / substeps as f64;
    let g_world = GRAVITY_DOWN;
    // At rest on the base as it moves at t = 0: gravity less the base's
    // acceleration, in base coordinates (the rotation terms act on bodies
    // that move with the base and are left to the run).
    let g0 = base.map_or(g_world, |b| {
        let s = b.state(0.0);
        s.to_base(g_world - s.acceleration)
    });
    let strokes = initial_strokes(prm);
    let (mut km, forces) = at_rest(prm, strokes, g0)?;
    let l0 = min_lengths(prm);
    let cyls = [
        &prm.inner.cylinder,
        &prm.intermediate.cylinder,
        &prm.outer.cylinder,
    ];
    let pp: Vec<(f64, f64)> = (0..3).map(|i| holding_pressures(cyls[i], forces[i])).collect();
    let mut inner = Axis::new([0.0, pp[0].0, pp[0].1], &prm.inner.dcv.spool, h, substeps);
    let mut inter = Axis::new(
        [0.0, pp[1].0, pp[1].1, 0.0],
        &prm.intermediate.dcv.spool,
        h,
        substeps,
    );
    let mut outer = Axis::new([0.0, pp[2].0, pp[2].1, 0.0], &prm.outer.dcv.spool, h, substeps);
    let inner_c = InnerCircuit {
        sub: &prm.inner,
        supply: &prm.supply,
        fluid: &prm.fluid,
    };
    let inter_c = PcCircuit {
        sub: &prm.intermediate,
        supply: &prm.supply,
        fluid: &prm.fluid,
    };
    let outer_c = PcCircuit {
        sub: &prm.outer,
        supply: &prm.supply,
        fluid: &prm.fluid,
    };
    let (ps, pt, pv) = (
        prm.supply.pressure,
        prm.supply.tank_pressure,
        prm.fluid.vapour_pressure,
    );

    let mut kin = km.cylinders.map(|c| c.kinematics(&km.mech));
    let lengths0 = kin.map(|k| k.length);
    let holding = matches!(drive, Drive::Hold);
    let mut compensator = compensate.then(|| {
        let b0 = base.map_or(BaseState::AT_REST, |b| b.state(0.0));
        YokeCompensator::new(&prm.ahc, &km, &b0, sensor_stream(opts))
    });
    let mut commander = Commander::new(prm, drive, lengths0);
    let duration = commander.duration(prm);
    let steps = (duration / dt).round() as usize;
    let mut rec = Recorder::new(
        channel_infos(),
        opts.record_interval.unwrap_or(1.0),
        opts.record_interval.is_some(),
    );
    // The yoke's heave (see above) at t = 0, so the payload heave channel
    // starts at zero.
    let heave_of = |b: &BaseState, tip: Vec3| {
        let world = b.point_to_world(tip).y;
        if holding {
            world
        } else {
            world - tip.y
        }
    };
    let heave0 = base.map_or(0.0, |b| {
        heave_of(&b.state(0.0), km.mech.point(km.yoke.0, km.yoke.1))
    });
    let mut samples = Samples::new(
        &km.mech,
        steps,
        lengths0,
        prm.cycle.start_time + prm.cycle.ramp_time,
    );
    // The step loop, so that a failure keeps the channels recorded up to
    // it (ModelError::with_trace; issue 36 item 3).
    let stepped = (|| -> Result<(), ModelError> {
        for n in 0..steps {
            let t = n as f64 * dt;
            opts.check_progress(n, t, rec.values(), Ch::Count as usize)?;
            let lengths = kin.map(|k| k.length);
            let mut cmd = commander.command(t, lengths, dt);
            // The base's state and the yoke's position at t, once per step (the
            // vessel's state sums every wave component).
            let base_now = base.map(|b| b.state(t));
            let tip = km.mech.point(km.yoke.0, km.yoke.1);
            if let Some(comp) = &mut compensator {
                let b = base_now.unwrap_or(BaseState::AT_REST);
                let [u2, u3] = comp.commands(prm, &km, &b, dt);
                cmd.u[1] = u2;
                cmd.u[2] = u3;
            }
            if rec.due(t) {
                let mut row = [0.0; Ch::Count as usize];
                row[Ch::X_INNER as usize] = lengths[0];
                row[Ch::X_INTERMEDIATE as usize] = lengths[1];
                row[Ch::X_OUTER as usize] = lengths[2];
                row[Ch::V_OUTER as usize] = kin[2].rate;
                row[Ch::P1_INNER as usize] = inner.p[0];
                row[Ch::P2_INNER as usize] = inner.p[1];
                row[Ch::P3_INNER as usize] = inner.p[2];
                for (k, ch) in [
                    Ch::P1_INTERMEDIATE,
                    Ch::P2_INTERMEDIATE,
                    Ch::P3_INTERMEDIATE,
                    Ch::P4_INTERMEDIATE,
                ]
                .into_iter()
                .enumerate()
                {
                    row[ch as usize] = inter.p[k];
                }
                for (k, ch) in [Ch::P1_OUTER, Ch::P2_OUTER, Ch::P3_OUTER, Ch::P4_OUTER]
                    .into_iter()
                    .enumerate()
                {
                    row[ch as usize] = outer.p[k];
                }
                row[Ch::U_OUTER as usize] = cmd.u[2];
                row[Ch::U_SPOOL_OUTER as usize] = outer.spool.position;
                row[Ch::X_REF_OUTER as usize] = cmd.x_ref_outer;
                let x3 = lengths[2] - l0[2];
                let f = outer_c.flows(&outer.p, outer.spool.position, x3, kin[2].rate);
                row[Ch::Q_CBV1_OUTER as usize] = f.cbv[0].q;
                row[Ch::Q_CBV2_OUTER as usize] = f.cbv[1].q;
                row[Ch::TIP_X as usize] = tip.x;
                row[Ch::TIP_Y as usize] = tip.y;
                if let Some((sea, v)) = vessel {
                    row[Ch::WAVE_ELEVATION as usize] = sea.elevation(t);
                    row[Ch::VESSEL_HEAVE as usize] = v.motion(t).position[0];
                }
                if let Some(b) = &base_now {
                    row[Ch::PAYLOAD_HEAVE as usize] = heave_of(b, tip) - heave0;
                }
                rec.push(t, &row);
            }
            samples.sample(t, outer.chambers(), lengths, cmd.x_ref_outer);
            match &base_now {
                Some(b) if !holding || t >= prm.ahc.settle_time => {
                    samples.sample_payload_heave(heave_of(b, tip))
                }
                _ => {}
            }

            // Mechanics over [t, t + dt] with the cylinder forces at t.
            km.mech.clear_forces();
            let chambers = [inner.chambers(), inter.chambers(), outer.chambers()];
            let mut friction_damping = [0.0; 3];
            let mut end_zones = [JointSpringDamper::default(); 3];
            for i in 0..3 {
                let load = apply_cylinder(
                    &mut km.mech,
                    (&km.cylinders[i], &kin[i]),
                    cyls[i],
                    chambers[i],
                    lengths[i] - l0[i],
                    km.jib_joints[i],
                    prm.fluid.bulk_modulus,
                );
                friction_damping[i] = load.joint_damping;
                end_zones[i] = load.end_zone;
                samples.forces[i] = load.hydraulic;
            }
            let base_loads = base_now.map(|b| {
                let loads = apply_base_motion(&mut km.mech, &b, g_world);
                (loads, km.mech.body_motions())
            });
            km.mech.step();
            if let Some((loads, before)) = base_loads {
                samples.add_base_work(base_work(&loads, &before, &km.mech.body_motions(), dt));
            }
            let next = km.cylinders.map(|c| c.kinematics(&km.mech));
            for (i, k) in next.iter().enumerate() {
                if !k.rate.is_finite() || k.rate.abs() > prm.numerics.max_velocity {
                    return Err(ModelError::Diverged {
                        time: t + dt,
                        reason: format!(
                            "cylinder {} velocity {:.4e} m/s beyond numerics.max_velocity = {} m/s",
                            i + 1,
                            k.rate,
                            prm.numerics.max_velocity
                        ),
                    });
                }
            }
            let dx = [0, 1, 2].map(|i| next[i].length - lengths[i]);
            let rates = km.jib_joints.map(|j| km.mech.joint_rate(j));
            let angles = km.jib_joints.map(|j| km.mech.joint_angle(j));
            samples.add_mechanics(&km.mech, dx, dt, friction_damping, rates);
            samples.add_end_zones(&end_zones, angles, rates, dt);

            // Hydraulics over [t, t + dt] along the strokes just taken.
            let x = [0, 1, 2].map(|i| lengths[i] - l0[i]);
            let ok = inner.step(&inner_c, cmd.u[0], x[0], dx[0] / dt, pv, ps, pt)
                && inter.step(&inter_c, cmd.u[1], x[1], dx[1] / dt, pv, ps, pt)
                && outer.step(&outer_c, cmd.u[2], x[2], dx[2] / dt, pv, ps, pt);
            if !ok {
                return Err(ModelError::Diverged {
                    time: t,
                    reason: "singular hydraulic Jacobian".into(),
                });
            }
            crate::check_pressures(
                &[
                    ("inner jib", &inner.p[..]),
                    ("intermediate jib", &inter.p[..]),
                    ("outer jib", &outer.p[..]),
                ],
                prm.numerics.max_pressure,
                t + dt,
            )?;
            kin = next;
        }
        Ok(())
    })();
    if let Err(e) = stepped {
        return Err(e.with_trace(rec.finish()));
    }
    let axes = [
        (inner.energy, inner.extremes, inner.cavitation_time()),
        (inter.energy, inter.extremes, inter.cavitation_time()),
        (outer.energy, outer.extremes, outer.cavitation_time()),
    ];
    let metrics = collect_metrics(
        prm,
        &samples,
        &km.mech,
        &axes,
        kin.map(|k| k.length),
        duration,
        !holding,
    );
    let heave_rms = samples.payload_heave_rms();
    Ok((
        CycleOutput {
            metrics,
            recording: rec.finish(),
            violations: Vec::new(),
            undefined: Vec::new(),
        },
        heave_rms,
    ))
}
