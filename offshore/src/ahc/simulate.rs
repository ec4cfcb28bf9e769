//! One run of the heave-compensated crane: rapier multibody (boom, jib,
//! payload on the rope) + the boom, jib and winch hydraulics, stepped by the
//! scheme of `engine::sim` (mechanics with the cylinder and rope forces of
//! the step's start; then the drum; then each axis's hydraulics sub-stepped
//! along the motion just taken), on the vessel of `sea.*` through the
//! moving base (`engine::mechanics::base_motion`).

use super::channels::{channel_infos, Ch};
use super::control::{Mode, MotionSensor, WinchController};
use super::drive::WinchDrive;
use super::kinematic::{TipController, TipState};
use super::landing::LandingSite;
use super::ledger::{LedgerSamples, RopeState};
use super::mechanism::{build, AhcMechanism};
use super::metrics::{collect, RunSummary, Samples};
use super::params::{AhcParams, PUMP_MAX_FLOW};
use super::rope::{stiffness, tension};
use super::secondary::SecondaryWinch;
use super::slew::{self, SlewCircuit};
use super::validate;
use super::winch::{Drum, RopePath, WinchAxis, WinchCircuit};
use crate::knuckle::axis::{apply_cylinder, Axis};
use crate::knuckle::circuit::{PcCircuit, Subsystem};
use crate::knuckle::simulate::holding_pressures;
use crate::sea::sea_and_vessel;
use crate::tip_compensation::{sensor_stream, world_vertical_velocity};
use engine::hydraulics::{flow_limited_pressure, ConstantPressureSupply};
use engine::mechanics::{apply_base_motion, statics, BaseState, Vec3, GRAVITY, GRAVITY_DOWN};
use engine::sim::{CycleOutput, ModelError, Recorder, RunOptions};
use engine::vessel::VesselMotion;
use engine::waves::SeaRealisation;
use std::f64::consts::PI;

/// Runs the crane for `cycle.duration` in the sea of `sea.*` with the
/// compensation of `ahc.mode`; with compensation on, also the same sea
/// with it off, for `compensation_ratio`.
pub fn simulate(prm: &AhcParams, opts: &RunOptions) -> Result<CycleOutput, ModelError> {
    validate(prm)?;
    let sea = sea_and_vessel(&prm.sea, &prm.vessel, prm.cycle.duration, opts);
    let sea = sea.as_ref().map(|(s, v)| (s, v));
    let mode = Mode::of(&prm.ahc);
    let (summary, recording) = run(prm, mode, sea, opts)?;
    let reference = if mode == Mode::Off {
        None
    } else {
        let quiet = RunOptions {
            record_interval: None,
            ..opts.clone()
        };
        Some(run(prm, Mode::Off, sea, &quiet)?.0)
    };
    let metrics = collect(&summary, reference.as_ref());
    Ok(CycleOutput {
        violations: super::guard::physics_guard(prm).check(&metrics),
        metrics,
        recording,
        undefined: Vec::new(),
    })
}

/// The supply line a sub-system's pump holds under its valve's
/// `demand(supply)` [m^3/s]: the setting while the demand stays within the
/// pump's [`PUMP_MAX_FLOW`], else the lower pressure where it equals it
/// (`engine::hydraulics::saturation`); whether it saturated; and the
/// flow the valve then draws [m^3/s]. The demand at the setting, the
/// common case, is evaluated once.
fn held_supply(
    supply: &ConstantPressureSupply,
    demand: impl Fn(&ConstantPressureSupply) -> f64,
) -> (ConstantPressureSupply, bool, f64) {
    let q = demand(supply);
    if q <= PUMP_MAX_FLOW {
        return (supply.clone(), false, q);
    }
    let at = |p: f64| ConstantPressureSupply {
        pressure: p,
        tank_pressure: supply.tank_pressure,
    };
    let (p, saturated) = flow_limited_pressure(supply.pressure, supply.tank_pressure, PUMP_MAX_FLOW, |p| {
        demand(&at(p))
    });
    let held = at(p);
    let q = demand(&held);
    (held, saturated, q)
}

/// The crane at rest (`at_rest`).
pub struct AtRest {
    /// The multibody in its starting pose.
    pub crane: AhcMechanism,
    /// Boom and jib cylinder forces [N], positive pushing apart.
    pub cylinder_forces: [f64; 2],
    /// The rope's static tension [N].
    pub rope_tension: f64,
    /// Torque the slew motor holds [N m] (positive to port): the apparent
    /// gravity's moment about the slew axis on a tilted deck.
    pub slew_torque: f64,
}

/// The crane at rest in the pose of `pose.*` under the apparent gravity
/// `gravity` [m/s^2, base frame], the rope hanging along it.
pub fn at_rest(prm: &AhcParams, gravity: Vec3) -> Result<AtRest, ModelError> {
    let mut am = build(prm);
    am.mech.set_gravity(gravity);
    let g = gravity.length();
    let l0 = prm.rope.initial_length;
    let t0 = prm.payload.mass * g;
    am.set_pose(
        [prm.pose.slew_angle, prm.pose.boom_angle, prm.pose.jib_angle],
        gravity / g,
        l0 + t0 / stiffness(&prm.rope, l0),
    );
    let lengths = am.cylinders.map(|c| c.kinematics(&am.mech).length);
    let f = statics::settle(&mut am.mech, &am.cylinders, &lengths, &am.derrick_joints)
        .map_err(|e| ModelError::Invalid(format!("ahc crane at pose.*: {e}")))?;
    // Cylinders and rope act within the slewing chain (their lengths do
    // not change with the slew), so the motor holds gravity's moment only.
    let slew_torque = -statics::gravity_forces(&am.mech)[am.slew_joint.0];
    // The decay test's start: the pendulum swung out along the boom and
    // across the crane's plane.
    for (k, s) in [prm.cycle.initial_sway, prm.cycle.initial_sway_across]
        .into_iter()
        .enumerate()
    {
        if s > 0.0 {
            let j = am.sway_joints[k];
            let angle = am.mech.joint_angle(j) + (s / l0).min(1.0).asin();
            am.mech.set_joint_angles(&[(j, angle)]);
        }
    }
    Ok(AtRest {
        crane: am,
        cylinder_forces: [f[0], f[1]],
        rope_tension: t0,
        slew_torque,
    })
}

/// One run with compensation `mode`; `sea` the realised sea and the
/// vessel's motion (`None`: calm water, a fixed base).
pub fn run(
    prm: &AhcParams,
    mode: Mode,
    sea: Option<(&SeaRealisation, &VesselMotion)>,
    opts: &RunOptions,
) -> Result<(RunSummary, engine::sim::Recording), ModelError> {
    let dt = prm.numerics.dt;
    let substeps = prm.numerics.substeps.round().max(1.0) as usize;
    let h = dt / substeps as f64;
    let g_world = GRAVITY_DOWN;
    let vessel = sea.map(|(_, v)| v);
    let g0 = vessel.map_or(g_world, |v| {
        let s = v.base_state(0.0);
        s.to_base(g_world - s.acceleration)
    });
    let AtRest {
        crane: mut am,
        cylinder_forces: forces,
        rope_tension: t0,
        slew_torque,
    } = at_rest(prm, g0)?;
    let cyls = [&prm.boom.cylinder, &prm.jib.cylinder];
    let l_min = [prm.boom.mounting.min_length, prm.jib.mounting.min_length];
    let pp = [0, 1].map(|i| holding_pressures(cyls[i], forces[i]));
    let mut axes = [0, 1].map(|i| {
        let spool = if i == 0 {
            &prm.boom.dcv.spool
        } else {
            &prm.jib.dcv.spool
        };
        Axis::new([0.0, pp[i].0, pp[i].1, 0.0], spool, h, substeps)
    });
    let circuits = [&prm.boom, &prm.jib].map(|sub| PcCircuit {
        sub,
        supply: &prm.supply,
        fluid: &prm.fluid,
    });
    let slew_c = SlewCircuit {
        slew: &prm.slew,
        supply: &prm.supply,
        fluid: &prm.fluid,
    };
    let slew_p = slew::holding_pressures(&prm.slew, slew_torque);
    let mut slew_axis = Axis::new([0.0, slew_p.0, slew_p.1, 0.0], &prm.slew.dcv.spool, h, substeps);
    // The bearing's and gear's viscous friction, implicit in the joint.
    am.mech
        .set_joint_damping(am.slew_joint, prm.slew.viscous_friction);
    let mut slew_angle = am.mech.joint_angle(am.slew_joint);
    let winch = &prm.winch;
    let winch_c = WinchCircuit {
        winch,
        supply: &prm.supply,
        fluid: &prm.fluid,
    };
    let p_hoist = t0 * Drum::rope_per_radian(winch) / winch_c.per_radian();
    // The winch runs when it compensates or lowers onto a landing site.
    let landing = prm.landing.depth > 0.0;
    let winch_compensates = matches!(mode, Mode::PrimaryWinch | Mode::SecondaryWinch);
    let winch_braked = !(winch_compensates || landing);
    let mut drive = if mode == Mode::SecondaryWinch {
        WinchDrive::Secondary(SecondaryWinch::new(
            winch,
            &prm.secondary,
            &prm.supply,
            prm.rope.initial_length,
            t0,
            h,
            substeps,
        ))
    } else {
        WinchDrive::Valve(WinchAxis::new(
            winch,
            [0.0, p_hoist, 0.0, 0.0],
            prm.rope.initial_length,
            h,
            substeps,
        ))
    };
    let mut sensor = MotionSensor::new(prm.ahc.sensor_noise, prm.ahc.sensor_lag, sensor_stream(opts));
    let mut controller = WinchController::default();
    let (pt, pv) = (prm.supply.tank_pressure, prm.fluid.vapour_pressure);

    let steps = (prm.cycle.duration / dt).round() as usize;
    let mut rec = Recorder::new(
        channel_infos(),
        opts.record_interval.unwrap_or(1.0),
        opts.record_interval.is_some(),
    );
    let world = |b: &Option<BaseState>, p: Vec3| b.as_ref().map_or(p, |b| b.point_to_world(p));
    let base0 = vessel.map(|v| v.base_state(0.0));
    let (tip0, payload0) = (
        world(&base0, am.mech.point(am.tip.0, am.tip.1)),
        world(&base0, am.mech.point(am.payload, Vec3::ZERO)),
    );
    let mut site = landing.then(|| {
        LandingSite::new(
            &mut am.mech,
            am.payload,
            &prm.landing,
            payload0,
            base0.as_ref(),
            prm.rope.initial_length,
        )
    });
    let mut samples = Samples::new(
        prm.cycle.settle_time,
        prm.cycle.initial_sway.hypot(prm.cycle.initial_sway_across),
        (GRAVITY / prm.rope.initial_length).sqrt(),
    );
    let mut kin = am.cylinders.map(|c| c.kinematics(&am.mech));
    let tip_home = am.mech.point(am.tip.0, am.tip.1);
    let mut ledger = LedgerSamples::new(
        &am.mech,
        winch,
        &prm.rope,
        &RopeState {
            distance: am.rope.kinematics(&am.mech).length,
            distance_rate: 0.0,
            drum: *drive.drum(),
        },
    );
    let tip_controller = TipController {
        home: [tip_home.x.hypot(tip_home.z), tip_home.y],
        home_slew: slew_angle,
    };
    // The step loop, so that a failure keeps the channels recorded up to
    // it (ModelError::with_trace; issue 36 item 3).
    let stepped = (|| -> Result<(), ModelError> {
        for n in 0..steps {
            let t = n as f64 * dt;
            opts.check_progress(n, t, rec.values(), Ch::Count as usize)?;
            let base = vessel.map(|v| v.base_state(t));
            let tip = am.mech.point(am.tip.0, am.tip.1);
            let payload = am.mech.point(am.payload, Vec3::ZERO);
            let (tip_w, payload_w) = (world(&base, tip), world(&base, payload));
            // What the motion reference unit gives: the vessel's motion carried
            // to the tip sheave's current position as a point of the hull (the
            // crane's own elastic motion under the rope is not the sea's, and
            // feeding it back through the winch would close a loop over the
            // crane's compliance).
            let tip_rate = base
                .as_ref()
                .map_or(0.0, |b| world_vertical_velocity(b, tip, Vec3::ZERO));
            let measured = sensor.sample(tip_rate, dt);
            let drum = *drive.drum();
            let rope_kin = am.rope.kinematics(&am.mech);
            let rope_t = tension(
                &prm.rope,
                prm.payload.mass,
                rope_kin.length,
                rope_kin.rate,
                drum.payout,
                drum.payout_rate(winch),
            );
            // The winch's rope-speed set point: the heave feedforward when it
            // compensates, plus the lowering onto a landing site.
            let lowering = match &site {
                Some(s) if t >= prm.cycle.settle_time && drum.payout < s.final_payout => {
                    prm.landing.lowering_speed
                }
                _ => 0.0,
            };
            let payout_ref = if winch_compensates { measured } else { 0.0 } + lowering;
            let u_winch = match &drive {
                _ if winch_braked => 0.0,
                WinchDrive::Secondary(sw) => {
                    let speed = controller.set_point(&prm.ahc, payout_ref, drum.payout_rate(winch), dt);
                    sw.command(winch, &prm.secondary, &prm.supply, speed, rope_t)
                }
                WinchDrive::Valve(_) => controller.command(&prm.ahc, payout_ref, drum.payout_rate(winch), dt),
            };
            let pad_force = match &mut site {
                Some(s) => {
                    s.place(&mut am.mech, base.as_ref());
                    s.force(&am.mech, &prm.landing, payload_w.y)
                }
                None => Vec3::ZERO,
            };
            let rope_state = RopeState {
                distance: rope_kin.length,
                distance_rate: rope_kin.rate,
                drum,
            };
            ledger.add_forces(&prm.rope, prm.payload.mass, &rope_state, winch, site.as_ref(), dt);
            // The crane's plane: outward (radial) and across it (the slew's
            // tangential direction), base frame.
            let (s1, c1) = slew_angle.sin_cos();
            let (radial, across) = (Vec3::new(c1, 0.0, -s1), Vec3::new(-s1, 0.0, -c1));
            let hanging = payload - tip;
            let state = TipState {
                heave_rate: measured,
                rise: tip_w.y - tip0.y,
                lift: tip.y - tip_controller.home[1],
                sway: hanging.dot(radial),
                sway_across: hanging.dot(across),
                reach: tip.dot(radial),
                slew_angle,
            };
            let u_derrick = if mode == Mode::CraneKinematic || prm.ahc.anti_sway > 0.0 {
                let theta = am.derrick_joints.map(|j| am.mech.joint_angle(j));
                tip_controller.commands(
                    &prm.ahc,
                    &prm.geometry,
                    [&prm.boom, &prm.jib],
                    &state,
                    mode == Mode::CraneKinematic,
                    theta,
                )
            } else {
                [0.0; 2]
            };
            let u_slew = if prm.ahc.anti_sway > 0.0 {
                tip_controller.slew_command(&prm.ahc, &prm.geometry, &prm.slew, &state)
            } else {
                0.0
            };
            let lengths = kin.map(|k| k.length);
            // The sway: the payload's horizontal distance from the plumb line
            // through the sheave (world frame).
            let offset = {
                let d = payload_w - tip_w;
                [d.x, d.z]
            };
            let sway = offset[0].hypot(offset[1]);
            let winch_p = drive.pressures(&prm.supply);
            let slew_rate = am.mech.joint_rate(am.slew_joint);
            // Each sub-system's supply flow: its own pump's delivery (seed
            // 001 §3.5-3.7 gives the slew, the main and the elbow derrick a
            // pressure-compensated pump each), the line's pressure where the
            // pump holds it: the setting, or lower where the valve would draw
            // more than the pump gives (`held_supply`), at this step's start.
            let derrick_q = |i: usize, s: &ConstantPressureSupply| {
                let x = lengths[i] - l_min[i];
                let c = PcCircuit {
                    supply: s,
                    ..circuits[i]
                };
                c.flows(&axes[i].p, axes[i].spool.position, x, kin[i].rate)
                    .dcv
                    .q_p
            };
            let slew_q = |s: &ConstantPressureSupply| {
                let c = SlewCircuit { supply: s, ..slew_c };
                c.flows(&slew_axis.p, slew_axis.spool.position, slew_angle, slew_rate)
                    .dcv
                    .q_p
            };
            let winch_q =
                |s: &ConstantPressureSupply| drive.supply_flow(&WinchCircuit { supply: s, ..winch_c });
            let held = [
                held_supply(&prm.supply, |s| derrick_q(0, s)),
                held_supply(&prm.supply, |s| derrick_q(1, s)),
                held_supply(&prm.supply, slew_q),
                held_supply(&prm.supply, winch_q),
            ];
            let pump_q = held.each_ref().map(|h| h.2);
            let winch_q = pump_q[3];
            let secondary_cut = matches!(&drive, WinchDrive::Secondary(sw) if sw.saturated);
            let pump_saturated = held.iter().any(|h| h.1) || secondary_cut;
            if rec.due(t) {
                let mut row = [0.0; Ch::Count as usize];
                if let Some((s, v)) = sea {
                    row[Ch::WAVE_ELEVATION as usize] = s.elevation(t);
                    row[Ch::VESSEL_HEAVE as usize] = v.motion(t).position[0];
                }
                row[Ch::TIP_Z as usize] = tip_w.y - tip0.y;
                row[Ch::PAYLOAD_Z as usize] = payload_w.y - payload0.y;
                row[Ch::PAYLOAD_SWAY as usize] = sway;
                row[Ch::ROPE_TENSION as usize] = rope_t;
                row[Ch::PAYOUT as usize] = drum.payout;
                row[Ch::PAYOUT_RATE as usize] = drum.payout_rate(winch);
                row[Ch::TIP_RATE_MEASURED as usize] = measured;
                row[Ch::U_WINCH as usize] = u_winch;
                for (k, ch) in [Ch::P1_WINCH, Ch::P2_WINCH, Ch::P3_WINCH, Ch::P4_WINCH]
                    .into_iter()
                    .enumerate()
                {
                    row[ch as usize] = winch_p[k];
                }
                row[Ch::Q_WINCH as usize] = winch_q;
                row[Ch::P2_BOOM as usize] = axes[0].p[1];
                row[Ch::P3_BOOM as usize] = axes[0].p[2];
                row[Ch::P2_JIB as usize] = axes[1].p[1];
                row[Ch::P3_JIB as usize] = axes[1].p[2];
                row[Ch::X_BOOM as usize] = lengths[0];
                row[Ch::X_JIB as usize] = lengths[1];
                row[Ch::CONTACT_FORCE as usize] = pad_force.length();
                row[Ch::SLEW_ANGLE as usize] = slew_angle;
                row[Ch::U_SLEW as usize] = u_slew;
                row[Ch::P2_SLEW as usize] = slew_axis.p[1];
                row[Ch::P3_SLEW as usize] = slew_axis.p[2];
                row[Ch::PAYLOAD_SWAY_ACROSS as usize] = state.sway_across;
                rec.push(t, &row);
            }
            samples.sample(
                t,
                super::metrics::Sample {
                    tip_z: tip_w.y,
                    payload_z: payload_w.y,
                    sway,
                    sway_offset: offset,
                    tension: rope_t,
                    winch_flow: winch_q,
                    pump_flow: pump_q.iter().sum(),
                    // A pump delivers; flow the secondary unit pumps back (q < 0)
                    // the line takes, as the thesis's constant-pressure source
                    // does (an accumulator the seed does not give).
                    pump_load: pump_q.iter().fold(0.0_f64, |a, &q| a.max(q)) / PUMP_MAX_FLOW,
                    winch_pressure: winch_p[1].max(winch_p[2]),
                    pump_saturated,
                },
                dt,
            );

            // Mechanics over [t, t + dt] with the forces at t.
            am.mech.clear_forces();
            for i in 0..2 {
                apply_cylinder(
                    &mut am.mech,
                    (&am.cylinders[i], &kin[i]),
                    cyls[i],
                    axes[i].chambers(),
                    lengths[i] - l_min[i],
                    am.derrick_joints[i],
                    prm.fluid.bulk_modulus,
                );
            }
            let (p2s, p3s) = slew_axis.chambers();
            am.mech
                .add_torque(am.slew, Vec3::Y * slew::torque(&prm.slew, p2s, p3s));
            am.rope.apply(&mut am.mech, &rope_kin, -rope_t);
            if site.is_some() {
                am.mech.add_force_at(am.payload, Vec3::ZERO, pad_force);
            }
            let base_loads = base.as_ref().map(|b| {
                (
                    apply_base_motion(&mut am.mech, b, g_world),
                    am.mech.body_motions(),
                )
            });
            am.mech.step();
            ledger.add_step(&am.mech, base_loads.as_ref().map(|(l, m)| (&l[..], &m[..])), dt);
            let next = am.cylinders.map(|c| c.kinematics(&am.mech));
            let payload_speed = am.mech.body_motion(am.payload).velocity.length();
            if !payload_speed.is_finite() || payload_speed > prm.numerics.max_velocity {
                return Err(ModelError::Diverged {
                    time: t + dt,
                    reason: format!(
                        "payload speed {payload_speed:.4e} m/s beyond numerics.max_velocity = {} m/s",
                        prm.numerics.max_velocity
                    ),
                });
            }

            // The hydraulics along the motion just taken; the winch with the
            // payload's distance frozen at its new value.
            let mut ok = true;
            for i in 0..2 {
                let dx = next[i].length - lengths[i];
                let c = PcCircuit {
                    supply: &held[i].0,
                    ..circuits[i]
                };
                ok &= axes[i].step(
                    &c,
                    u_derrick[i],
                    lengths[i] - l_min[i],
                    dx / dt,
                    pv,
                    held[i].0.pressure,
                    pt,
                );
            }
            let slew_next = am.mech.joint_angle(am.slew_joint);
            let turned = (slew_next - slew_angle + PI).rem_euclid(2.0 * PI) - PI;
            let c = SlewCircuit {
                supply: &held[2].0,
                ..slew_c
            };
            ok &= slew_axis.step(&c, u_slew, slew_angle, turned / dt, pv, held[2].0.pressure, pt);
            slew_angle = slew_next;
            let rope_next = am.rope.kinematics(&am.mech);
            let rope_next = RopePath::between(rope_kin.length, rope_next.length, dt);
            match &mut drive {
                WinchDrive::Valve(a) => {
                    ok &= a.step(
                        &WinchCircuit {
                            supply: &held[3].0,
                            ..winch_c
                        },
                        u_winch,
                        rope_next,
                        &prm.rope,
                        prm.payload.mass,
                        pv,
                        winch_braked,
                    );
                }
                WinchDrive::Secondary(sw) => sw.step(
                    winch,
                    &prm.secondary,
                    &prm.supply,
                    u_winch,
                    rope_next,
                    &prm.rope,
                    prm.payload.mass,
                    PUMP_MAX_FLOW,
                ),
            }
            if !ok {
                return Err(ModelError::Diverged {
                    time: t,
                    reason: "singular hydraulic Jacobian".into(),
                });
            }
            crate::check_pressures(
                &[
                    ("boom", &axes[0].p[..]),
                    ("jib", &axes[1].p[..]),
                    ("slew", &slew_axis.p[..]),
                    ("winch", &drive.pressures(&prm.supply)[..]),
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
    let winch_energy = drive.energy();
    let axes_energy = [&axes[0].energy, &axes[1].energy, &slew_axis.energy];
    let hydraulics = [
        axes_energy[0],
        axes_energy[1],
        axes_energy[2],
        &winch_energy.hydraulics,
    ];
    let energy = hydraulics.iter().map(|e| e.supply).sum();
    let relief = hydraulics.iter().map(|e| e.relief_loss).sum();
    let relief_time = hydraulics.iter().map(|e| e.relief_time).sum();
    let makeup_volume = hydraulics.iter().map(|e| e.makeup_volume).sum();
    let cavitation_time = axes[0].cavitation_time()
        + axes[1].cavitation_time()
        + slew_axis.cavitation_time()
        + drive.cavitation_time();
    let mut summary = samples.finish(energy, winch_energy.shaft_work, relief);
    let rope_end = am.rope.kinematics(&am.mech);
    let led = ledger.finish(
        &am.mech,
        (winch, &prm.rope),
        &RopeState {
            distance: rope_end.length,
            distance_rate: rope_end.rate,
            drum: *drive.drum(),
        },
        axes_energy,
        &winch_energy,
    );
    summary.energy_balance_error = ledger.balance_error(&led, axes_energy, &winch_energy);
    summary.base_work = ledger.base_work().unwrap_or(f64::NAN);
    summary.relief_time = relief_time;
    summary.makeup_volume = makeup_volume;
    summary.cavitation_time = cavitation_time;
    summary.landing = site.map(|s| super::metrics::LandingSummary {
        velocity: s.landing_velocity,
        peak_force: s.peak_force,
        relifts: s.relifts,
    });
    Ok((summary, rec.finish()))
}
