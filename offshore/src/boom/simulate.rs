//! One duty cycle of the single-boom crane: rapier boom + hydraulic circuit,
//! stepped by the scheme of `engine::sim` (hydraulics sub-stepped with the
//! linearly implicit Euler inside each rapier step).

use super::channels::{channel_infos, Ch};
use super::circuit::{circuit_flows, P1, P2, P3, PC, STATES};
use super::metrics::{collect_metrics, Accumulators, Windows};
use super::params::BoomParams;
use engine::control::{Feedforward, Move, PiController, TrapezoidalProfile};
use engine::hydraulics::{Cavitation, SpoolState, SpoolStepCoefficients};
use engine::mechanics::{
    BodyId, BodySpec, JointId, Mechanism, MechanismBuilder, RevoluteSpec, TwoPointElement, Vec3,
};
use engine::sim::{CycleOutput, LinearlyImplicitEuler, ModelError, Recorder, RunOptions};

/// Standard gravity [m/s^2] (ISO 80000-3).
pub const GRAVITY: f64 = 9.80665;

/// The rapier side of the boom: one body on a revolute joint, the cylinder
/// as a two-point force element from base B (ground) to rod eye C (boom).
pub struct BoomMechanism {
    /// The multibody.
    pub mech: Mechanism,
    /// The boom joint at A.
    pub joint: JointId,
    /// The cylinder's attachment points.
    pub cylinder: TwoPointElement,
}

/// Builds the boom at stroke `x0` [m], at rest.
pub fn build_mechanism(prm: &BoomParams, x0: f64) -> BoomMechanism {
    let g = &prm.geometry;
    let mut b = MechanismBuilder::new(Vec3::new(0.0, -GRAVITY, 0.0), prm.numerics.dt);
    let boom = b.body(BodySpec {
        name: "boom".into(),
        mass: g.mass,
        com: Vec3::new(g.cog_distance, 0.0, 0.0),
        // Rapier needs a positive inertia; only the z axis matters for the hinge.
        inertia: Vec3::splat(g.inertia_cog.max(1e-6)),
    });
    let joint = b.revolute(RevoluteSpec::hinge(
        BodyId::GROUND,
        boom,
        Vec3::ZERO,
        Vec3::ZERO,
        Vec3::Z,
    ));
    let mut mech = b.build();
    mech.set_joint_angles(&[(joint, g.angle_at_stroke(x0))]);
    let cylinder = TwoPointElement {
        body_a: BodyId::GROUND,
        local_a: Vec3::new(0.0, -g.base_below_pivot, 0.0),
        body_b: boom,
        local_b: Vec3::new(g.rod_eye_distance, 0.0, 0.0),
    };
    BoomMechanism {
        mech,
        joint,
        cylinder,
    }
}

/// The duty cycle's position reference (DESIGN.md default cycle).
pub fn reference_profile(prm: &BoomParams) -> TrapezoidalProfile {
    let c = &prm.cycle;
    let lift = Move {
        start: c.start_time,
        distance: c.stroke_high - c.stroke_low,
        duration: c.move_time,
        ramp: c.ramp_time,
    };
    let lower = Move {
        start: lift.end() + c.hold_time,
        distance: -lift.distance,
        ..lift
    };
    TrapezoidalProfile {
        initial: c.stroke_low,
        moves: vec![lift, lower],
    }
}

/// Total simulated time of the cycle [s].
pub fn cycle_duration(prm: &BoomParams) -> f64 {
    let c = &prm.cycle;
    c.start_time + 2.0 * c.move_time + c.hold_time + c.rest_time
}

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

/// Runs one cycle.
pub fn simulate(prm: &BoomParams, opts: &RunOptions) -> Result<CycleOutput, ModelError> {
    validate(prm)?;
    let cyl = &prm.cylinder;
    let (ap, aa) = (cyl.piston_area(), cyl.rod_side_area());
    let dt = prm.numerics.dt;
    let substeps = prm.numerics.substeps.round().max(1.0) as usize;
    let h = dt / substeps as f64;
    let l_min = prm.geometry.cylinder_min_length;
    let profile = reference_profile(prm);
    let duration = cycle_duration(prm);
    let steps = (duration / dt).round() as usize;
    let ff = Feedforward::from_valve(ap, aa, prm.dcv.cv_pb.min(prm.dcv.cv_pa), prm.dcv.p0);
    let mut pi = PiController {
        kp: prm.feedback.kp,
        ki: prm.feedback.ki,
        integral: 0.0,
    };

    let x0 = prm.cycle.stroke_low;
    let mut boom = build_mechanism(prm, x0);
    let beta = prm.fluid.bulk_modulus;
    let pv = prm.fluid.vapour_pressure;
    let mut p = [0.0; STATES];
    p[P2] = prm.initial.piston_pressure_scale * prm.geometry.static_cylinder_force(x0, GRAVITY) / ap;
    // Full compensator at rest: closed, p_c = p_LS + p0 + K_c (paper II eq. 9 with u_c = 0).
    p[PC] = prm.dcv.p0 + prm.dcv.k_c;
    let mut spool = SpoolState::default();
    let spool_k = SpoolStepCoefficients::new(h, &prm.dcv.spool);
    let integrator = LinearlyImplicitEuler { scale: [1e5; STATES] };
    let mut cav = [Cavitation::default(); 3];
    let mut acc = Accumulators::new(&boom.mech);
    let windows = Windows::new(prm);
    let mut rec = Recorder::new(
        channel_infos(),
        opts.record_interval.unwrap_or(1.0),
        opts.record_interval.is_some(),
    );
    let full_comp = prm.dcv.compensator_model >= 0.5;

    let mut kin = boom.cylinder.kinematics(&boom.mech);
    for n in 0..steps {
        let t = n as f64 * dt;
        if n % 256 == 0 && opts.expired() {
            return Err(ModelError::TimedOut { time: t });
        }
        let (x, v) = (kin.length - l_min, kin.rate);
        let x_ref = profile.position(t);
        let v_ref = profile.velocity(t);
        let u_ref = (ff.command(v_ref) + pi.update(x_ref - x, dt)).clamp(-1.0, 1.0);

        if rec.due(t) {
            let f = circuit_flows(prm, &p, spool.position, x, v);
            let fh = cyl.hydraulic_force(p[P2], p[P3]);
            let mut row = [0.0; Ch::Count as usize];
            row[Ch::X as usize] = x;
            row[Ch::V as usize] = v;
            row[Ch::THETA as usize] = boom.mech.joint_angle(boom.joint);
            row[Ch::P1 as usize] = p[P1];
            row[Ch::P2 as usize] = p[P2];
            row[Ch::P3 as usize] = p[P3];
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
        windows.sample(&mut acc, t, &p);
        acc.tracking.add(x_ref - x, dt);

        // Mechanics over [t, t + dt] with the cylinder force of the pressures
        // at t (a kick with forces at integer times, as Stormer-Verlet).
        let fh = cyl.hydraulic_force(p[P2], p[P3]);
        let f_fric = cyl.friction_force(v, fh);
        let f_end = cyl.end_stop_force(x, v);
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
            let x_end = x + v_half * ((k + 1) as f64 * h);
            spool.step_with(u_ref, &spool_k);
            let u = spool.position;
            let before = p;
            if !integrator.step(&mut p, h, |s| circuit_flows(prm, s, u, x_end, v_half).rates) {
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
                v_half * (p[P2] * ap - p[P3] * aa),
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
    let final_stroke = kin.length - l_min;
    let metrics = collect_metrics(prm, &acc, &boom.mech, &cav, duration, final_stroke, &ff);
    Ok(CycleOutput {
        metrics,
        recording: rec.finish(),
    })
}
