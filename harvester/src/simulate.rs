//! One harvester cycle (both cranes): rapier multibody + hydraulic circuit,
//! stepped by the partitioned scheme of `engine::sim` (hydraulics
//! sub-stepped with the linearly implicit Euler inside each rapier step,
//! the stroke moving at the rate of the step the mechanics just took).

use crate::circuit::{flows, CircuitSetup, MAX_VALVES, NODES, PUMP_LINE};
use crate::command::{valve_command, PressureFeedback};
use crate::ledger::{Ledger, MAX_CYLINDERS};
use crate::rig::{Port, Rig};
use crate::setup::CommonParams;
use crate::trajectory::TipReference;
use engine::hydraulics::Cavitation;
use engine::mechanics::TwoPointKinematics;
use engine::sim::{ChannelInfo, LinearlyImplicitEuler, ModelError, Recorder, Recording, RunOptions};

/// Pressure [Pa] on the unloaded side of every cylinder at the start.
/// Assumption: 1 MPa pre-load (any value holds the crane statically; this
/// one keeps both chambers well above cavitation).
const PRELOAD: f64 = 1.0e6;

/// Finite-difference step of the static initialisation [rad or m].
const FD_STEP: f64 = 1e-6;

/// What a cycle produced before the metrics are named.
pub struct RawCycle {
    /// Energy sums.
    pub ledger: Ledger,
    /// Duration [s].
    pub duration: f64,
    /// Potential energy change [J].
    pub potential_change: f64,
    /// Kinetic energy change [J].
    pub kinetic_change: f64,
    /// Chain elastic energy change [J].
    pub chain_elastic_change: f64,
    /// Joint coordinates at the end (crane order).
    pub final_joints: [f64; 3],
    /// Mass of the moving bodies, payload included [kg].
    pub moving_mass: f64,
    /// Time the nodes sat at the vapour pressure, summed over nodes [s].
    pub cavitation_time: f64,
    /// Whether the crane has a chain (the C2's extension 2).
    pub has_chain: bool,
    /// The recording.
    pub recording: Recording,
}

/// Rates and strokes of every cylinder.
fn cylinder_states(
    rig: &Rig,
) -> (
    [TwoPointKinematics; MAX_CYLINDERS],
    [f64; MAX_CYLINDERS],
    [f64; MAX_CYLINDERS],
) {
    let mut kin = [TwoPointKinematics {
        length: 0.0,
        rate: 0.0,
        direction: engine::mechanics::Vec3::X,
    }; MAX_CYLINDERS];
    let mut x = [0.0; MAX_CYLINDERS];
    let mut v = [0.0; MAX_CYLINDERS];
    for (i, c) in rig.cylinders.iter().enumerate() {
        kin[i] = c.element.kinematics(&rig.mech);
        x[i] = kin[i].length - c.min_length;
        v[i] = kin[i].rate;
    }
    (kin, x, v)
}

/// Hydraulic force [N] of cylinder `i` at node pressures `p`.
#[inline]
pub fn hydraulic_force(rig: &Rig, i: usize, p: &[f64; NODES]) -> f64 {
    let c = &rig.cylinders[i];
    let at = |port: Port| match port {
        Port::Node(n) => p[n],
        Port::Tank => 0.0,
    };
    at(c.cap) * c.area_a - at(c.rod) * c.area_b
}

/// Node pressures that hold the crane at rest in its initial pose
/// (virtual work, seed 000 paper III eq. 12-14 generalised): for joint j,
/// sum_i F_i dL_i/dq_j = dV/dq_j, solved joint by joint in crane order with
/// the valve's cylinder as the unknown (the C22's pump force follows from
/// the lift's cap pressure, known by then). The C2's chain carries
/// extension 2 (its tension sets the initial stretch of the chain, which
/// is applied to `rig`).
pub fn static_pressures(rig: &mut Rig, prm: &CommonParams) -> [f64; NODES] {
    let q0: Vec<f64> = rig.joints.iter().map(|&j| rig.mech.joint_position(j)).collect();
    let chain = rig.chain;
    let q2 = chain.map(|c| rig.mech.joint_position(c.ext2_joint));
    let lengths = |rig: &mut Rig, j: usize, dq: f64| -> (f64, Vec<f64>) {
        let mut set = vec![(rig.joints[j], q0[j] + dq)];
        if let (Some(c), Some(q2)) = (chain, q2) {
            if rig.joints[j] == c.ext1_joint {
                set.push((c.ext2_joint, q2));
            }
        }
        rig.mech.set_joint_positions(&set);
        let l = rig
            .cylinders
            .iter()
            .map(|c| c.element.kinematics(&rig.mech).length)
            .collect();
        (rig.mech.potential_energy(), l)
    };
    // Chain tension holding extension 2: T = dV/dq2.
    let mut tension = 0.0;
    if let (Some(c), Some(q2)) = (chain, q2) {
        let mut v = [0.0; 2];
        for (k, s) in [1.0, -1.0].into_iter().enumerate() {
            rig.mech.set_joint_positions(&[(c.ext2_joint, q2 + s * FD_STEP)]);
            v[k] = rig.mech.potential_energy();
        }
        rig.mech.set_joint_positions(&[(c.ext2_joint, q2)]);
        tension = (v[0] - v[1]) / (2.0 * FD_STEP);
    }
    let mut p = [PRELOAD; NODES];
    p[PUMP_LINE] = match prm.pump.mode < 0.5 {
        true => prm.pump.cut_off(),
        false => prm.pump.ls_margin,
    };
    for j in 0..3 {
        let (vp, lp) = lengths(rig, j, FD_STEP);
        let (vm, lm) = lengths(rig, j, -FD_STEP);
        let mut dv = (vp - vm) / (2.0 * FD_STEP);
        if let Some(c) = chain {
            if rig.joints[j] == c.ext1_joint {
                // The chain's generalized force on q1 (-ratio T or 0) is
                // held by the cylinder too.
                dv -= c.generalized_force_q1(tension);
            }
        }
        let lever: Vec<f64> = lp
            .iter()
            .zip(&lm)
            .map(|(a, b)| (a - b) / (2.0 * FD_STEP))
            .collect();
        let k = rig.valves[j].cylinder;
        let known: f64 = (0..rig.cylinders.len())
            .filter(|&i| i != k && rig.valves.iter().all(|v| v.cylinder != i))
            .map(|i| hydraulic_force(rig, i, &p) * lever[i])
            .sum();
        let force = (dv - known) / lever[k];
        let c = &rig.cylinders[k];
        let (cap, rod) = if force >= 0.0 {
            ((force + c.area_b * PRELOAD) / c.area_a, PRELOAD)
        } else {
            (PRELOAD, (c.area_a * PRELOAD - force) / c.area_b)
        };
        if let Port::Node(n) = c.cap {
            p[n] = cap;
        }
        if let Port::Node(n) = c.rod {
            p[n] = rod;
        }
    }
    let set: Vec<_> = rig.joints.iter().zip(&q0).map(|(&j, &q)| (j, q)).collect();
    rig.mech.set_joint_positions(&set);
    let stretch = chain.map_or(0.0, |c| tension / c.stiffness);
    if let (Some(c), Some(q2)) = (chain, q2) {
        rig.mech.set_joint_positions(&[(c.ext2_joint, q2 - stretch)]);
    }
    p
}

/// The channels of `rig` in recording order.
pub fn channel_infos(
    rig_nodes: &[&'static str; NODES],
    valves: &[crate::rig::ValveNames],
) -> Vec<ChannelInfo> {
    let mut ch = vec![
        ChannelInfo {
            name: "tip_x",
            unit: "m",
            doc: "tip horizontal position from the slew axis",
        },
        ChannelInfo {
            name: "tip_y",
            unit: "m",
            doc: "tip height above the mount plane",
        },
        ChannelInfo {
            name: "tip_x_ref",
            unit: "m",
            doc: "tip reference, horizontal",
        },
        ChannelInfo {
            name: "tip_y_ref",
            unit: "m",
            doc: "tip reference, vertical",
        },
        ChannelInfo {
            name: "q_pump",
            unit: "m^3/s",
            doc: "pump delivery",
        },
        ChannelInfo {
            name: "pump_fraction",
            unit: "-",
            doc: "pump displacement fraction",
        },
        ChannelInfo {
            name: "chain_tension",
            unit: "N",
            doc: "C2 chain tension (0 for the C22)",
        },
    ];
    for n in rig_nodes {
        ch.push(ChannelInfo {
            name: n,
            unit: "Pa",
            doc: "node pressure (gauge)",
        });
    }
    for v in valves {
        ch.push(ChannelInfo {
            name: v.stroke,
            unit: "m",
            doc: "cylinder stroke",
        });
        ch.push(ChannelInfo {
            name: v.stroke_ref,
            unit: "m",
            doc: "stroke reference",
        });
        ch.push(ChannelInfo {
            name: v.command,
            unit: "-",
            doc: "valve spool command",
        });
    }
    ch
}

/// Distance [m or rad] from a joint limit within which rapier's limit
/// counts as in contact for the end stops' loss (`Mechanism::limit_work`):
/// assumption, 1 mm / 1 mrad, beyond the solver's penetration and far
/// below any stroke.
const LIMIT_CONTACT: f64 = 1.0e-3;

/// Runs one cycle of `rig` following `reference`.
pub fn run_cycle(
    mut rig: Rig,
    prm: &CommonParams,
    reference: &TipReference,
    opts: &RunOptions,
) -> Result<RawCycle, ModelError> {
    let c = &prm.cycle;
    let dt = prm.numerics.dt;
    let substeps = prm.numerics.substeps.round().max(1.0) as usize;
    let h = dt / substeps as f64;
    let duration = c.start_time + c.move_time + c.hold_time;
    let steps = (duration / dt).round() as usize;
    let setup = CircuitSetup::new(prm);
    let mut p = static_pressures(&mut rig, prm);
    // Only the `thesis` friction (Stribeck model) has a viscous part to
    // apply as joint damping; otherwise the joints stay undamped.
    let viscous = rig.cylinders.iter().any(|c| c.viscous > 0.0);
    let integrator = LinearlyImplicitEuler { scale: [1e5; NODES] };
    let mut cav = [Cavitation::default(); NODES];
    let valve_names: Vec<_> = rig.valves.iter().map(|v| *v.names).collect();
    let channels = channel_infos(rig.node_channels, &valve_names);
    let n_ch = channels.len();
    let mut rec = Recorder::new(
        channels,
        opts.record_interval.unwrap_or(1.0),
        opts.record_interval.is_some(),
    );
    let mut ledger = Ledger::default();
    let potential0 = rig.mech.potential_energy();
    let kinetic0 = rig.mech.kinetic_energy();
    let chain_e0 = rig.chain.map_or(0.0, |ch| ch.force(&rig.mech).elastic_energy);
    let lambda = prm.control.bandwidth;
    let nv = rig.valves.len();
    let nc = rig.cylinders.len();
    let (mut kin, mut x, mut v) = cylinder_states(&rig);
    let mut row = vec![0.0; n_ch];
    let mut chain_follow = (0.0, 0.0);
    let mut damping = PressureFeedback::new(prm.control.damping_time, prm.control.pressure_high_pass);

    // The step loop, so that a failure keeps the channels recorded up to
    // it (ModelError::with_trace; issue 36 item 3).
    let stepped = (|| -> Result<(), ModelError> {
        for n in 0..steps {
            let t = n as f64 * dt;
            opts.check_progress(n, t, rec.values(), n_ch)?;
            let r = reference.at(t);
            let mut u = [0.0; MAX_VALVES];
            let corrections = damping.corrections(&rig, &p, &x[..nc], setup.beta, dt);
            // Expected stroke rates: the valve-driven cylinders' references, the
            // followers' (C22 pump) those of the valve they follow.
            let mut expected = v;
            for (i, c) in rig.cylinders.iter().enumerate() {
                if let Some(k) = c.follows {
                    expected[i] = r.rate[k];
                }
            }
            for (k, valve) in rig.valves.iter().enumerate() {
                let i = valve.cylinder;
                let v_eff = r.rate[k] + lambda * (r.stroke[k] - x[i]) + corrections[k];
                u[k] = valve_command(&rig, k, v_eff, &p, &expected, &setup.valve, setup.compensated)
                    .clamp(-1.0, 1.0);
            }
            let tip = rig.mech.point(rig.tip.0, rig.tip.1);
            let err = ((tip.x - r.tip[0]).powi(2) + (tip.y - r.tip[1]).powi(2)).sqrt();
            ledger.tip_error_sq += err * err * dt;
            ledger.tip_error_max = ledger.tip_error_max.max(err);
            // The thesis's extension 2 is moved "the right movement" (§5.1.1):
            // ratio x extension 1's stroke reference, by the chain spring with
            // its reaction on the boom. Following extension 1's actual travel
            // instead closes a loop (the reaction shoves the pillar, extension
            // 1 lags on its oil spring) that grows within 0.3 s (measured).
            let chain_force = rig.chain.map(|ch| {
                if ch.loads_cylinder {
                    ch.force(&rig.mech)
                } else {
                    chain_follow = (r.stroke[ch.reference_valve], r.rate[ch.reference_valve]);
                    ch.force_following(&rig.mech, chain_follow.0, chain_follow.1)
                }
            });
            let chain_q = rig.chain.map_or([0.0; 2], |ch| {
                [
                    rig.mech.joint_position(ch.ext1_joint),
                    rig.mech.joint_position(ch.ext2_joint),
                ]
            });
            if rec.due(t) {
                let f = flows(&rig, prm, &setup, &p, &u, &x[..nc], &v[..nc]);
                row[0] = tip.x;
                row[1] = tip.y;
                row[2] = r.tip[0];
                row[3] = r.tip[1];
                row[4] = f.pump.flow;
                row[5] = f.pump.fraction;
                row[6] = chain_force.map_or(0.0, |cf| cf.tension);
                row[7..7 + NODES].copy_from_slice(&p);
                for (k, valve) in rig.valves.iter().enumerate() {
                    let base = 7 + NODES + 3 * k;
                    row[base] = x[valve.cylinder];
                    row[base + 1] = r.stroke[k];
                    row[base + 2] = u[k];
                }
                rec.push(t, &row);
            }

            // Mechanics over [t, t + dt] with the forces of the pressures at t.
            rig.mech.clear_forces();
            let mut fh = [0.0; MAX_CYLINDERS];
            let mut ff = [0.0; MAX_CYLINDERS];
            for i in 0..nc {
                fh[i] = hydraulic_force(&rig, i, &p);
                ff[i] = rig.cylinders[i].friction.friction_force(v[i], fh[i]);
                rig.cylinders[i]
                    .element
                    .apply(&mut rig.mech, &kin[i], fh[i] + ff[i]);
            }
            if let (Some(ch), Some(cf)) = (rig.chain, chain_force) {
                ch.apply(&mut rig.mech, cf.tension);
                ledger.chain_tension_max = ledger.chain_tension_max.max(cf.tension.abs());
            }
            if viscous {
                rig.update_viscous_damping();
            }
            rig.mech.step_measured();
            ledger.end_stop_loss -= rig.mech.limit_work(LIMIT_CONTACT);
            if viscous {
                // Implicit joint damping (the cylinders' viscous friction)
                // dissipates c q_dot^2 at the end-of-step rates (implicit Euler).
                ledger.friction += rig.mech.damping_power() * dt;
            }
            let x_before = x;
            (kin, x, v) = cylinder_states(&rig);
            let mut v_half = [0.0; MAX_CYLINDERS];
            for i in 0..nc {
                let dx = x[i] - x_before[i];
                v_half[i] = dx / dt;
                ledger.work[i] += fh[i] * dx;
                ledger.friction -= ff[i] * dx;
                if !v[i].is_finite() || v[i].abs() > prm.numerics.max_velocity {
                    return Err(ModelError::Diverged {
                        time: t + dt,
                        reason: format!(
                            "{} cylinder velocity {:.4e} m/s beyond numerics.max_velocity = {} m/s",
                            rig.cylinders[i].name, v[i], prm.numerics.max_velocity
                        ),
                    });
                }
            }
            if let (Some(ch), Some(cf)) = (rig.chain, chain_force) {
                // The chain force was held over the step: its work on the bodies
                // is the generalized forces times the joint displacements, its
                // damper's loss c e_dot x the change of stretch.
                let dq1 = rig.mech.joint_position(ch.ext1_joint) - chain_q[0];
                let dq2 = rig.mech.joint_position(ch.ext2_joint) - chain_q[1];
                ledger.chain_on_bodies += ch.generalized_force_q1(cf.tension) * dq1 + cf.tension * dq2;
                let de = if ch.loads_cylinder {
                    ch.ratio * dq1 - dq2
                } else {
                    ch.force_following(&rig.mech, chain_follow.0, 0.0).stretch - cf.stretch
                };
                ledger.chain_damping += (cf.tension - ch.stiffness * cf.stretch) * de;
            }

            // Hydraulics over [t, t + dt] along the strokes the mechanics just took.
            for k in 0..substeps {
                let mut xs = [0.0; MAX_CYLINDERS];
                for i in 0..nc {
                    xs[i] = x_before[i] + v_half[i] * ((k + 1) as f64 * h);
                }
                let before = p;
                if !integrator.step(&mut p, h, |s| {
                    flows(&rig, prm, &setup, s, &u, &xs[..nc], &v_half[..nc]).rates
                }) {
                    return Err(ModelError::Diverged {
                        time: t,
                        reason: "singular hydraulic Jacobian".into(),
                    });
                }
                let raw = p;
                for (i, cv) in cav.iter_mut().enumerate() {
                    p[i] = cv.clamp(p[i], prm.fluid.vapour_pressure, h);
                }
                let f = flows(&rig, prm, &setup, &p, &u, &xs[..nc], &v_half[..nc]);
                // Where the make-up check cannot keep up, the floor holds the
                // chamber at the vapour pressure while it grows: flow work
                // p_vap dV, with dV the volume the clamp added.
                let pv = prm.fluid.vapour_pressure;
                for (c, r) in f.capacitance.iter().zip(&raw) {
                    ledger.vapour_fill += pv * c * (pv - r).max(0.0);
                }
                ledger.add_hydraulics(&f, &before, &p, h, nv);
            }
            for (i, &pi) in p.iter().enumerate() {
                if !pi.is_finite() || pi.abs() > prm.numerics.max_pressure {
                    return Err(ModelError::Diverged {
                        time: t + dt,
                        reason: format!(
                            "{} = {pi:.4e} Pa beyond numerics.max_pressure = {:.3e} Pa",
                            rig.node_channels[i], prm.numerics.max_pressure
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
    let final_joints = [
        rig.mech.joint_position(rig.joints[0]),
        rig.mech.joint_position(rig.joints[1]),
        rig.mech.joint_position(rig.joints[2]),
    ];
    Ok(RawCycle {
        duration,
        potential_change: rig.mech.potential_energy() - potential0,
        kinetic_change: rig.mech.kinetic_energy() - kinetic0,
        chain_elastic_change: rig.chain.map_or(0.0, |ch| ch.force(&rig.mech).elastic_energy) - chain_e0,
        final_joints,
        moving_mass: (1..rig.mech.num_bodies())
            .map(|i| rig.mech.body_spec(engine::mechanics::BodyId(i)).mass)
            .sum(),
        cavitation_time: cav.iter().map(|c| c.time).sum(),
        has_chain: rig.chain.is_some(),
        ledger,
        recording: rec.finish(),
    })
}
