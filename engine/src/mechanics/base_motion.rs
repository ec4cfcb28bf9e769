//! A moving foundation (a crane on a vessel): the multibody is simulated in
//! the frame of its base, which moves through the world with a prescribed
//! 6-DOF motion, and the motion enters as the inertial (d'Alembert) loads of
//! that non-inertial frame.
//!
//! Why not a kinematic root body in rapier: rapier 0.36 roots a multibody on
//! a kinematic body by its velocity only. `Multibody::update_acceleration`
//! starts the root link's acceleration at zero, so the base's linear and
//! angular acceleration never reach the links as forces; the joint
//! velocities are relative to the root, so a change of root velocity moves
//! the whole crane with it without a force. The inertial loads would be
//! missing.
//!
//! Newton-Euler in a frame with origin acceleration `a0`, angular velocity
//! `w` and angular acceleration `al` (all in base coordinates) adds to every
//! body of mass m, centre of gravity r and velocity v (relative to the base):
//! * gravity `R^T g` (the world's gravity seen from the tilted base);
//! * force `-m (a0 + al x r + w x (w x r) + 2 w x v)` at the centre of gravity
//!   (translation, Euler, centrifugal and Coriolis terms);
//! * torque `-(I al + I (w x wr) + w x I w + w x I wr + wr x I w)` with
//!   `I` the body's inertia tensor and `wr` its angular velocity relative to
//!   the base: the difference between the Euler equations of the absolute
//!   angular velocity `w + wr` and those rapier integrates for `wr`.
//!
//! Exact for rigid bodies (no small-motion assumption). With the base at rest
//! every term is an exact zero and the gravity is the world's, so the run is
//! bit for bit that of a fixed base.

use super::mechanism::{BodyId, Mechanism, Vec3};
use rapier3d_f64::math::Rotation;

/// The state of the base frame at one instant: its pose in the world and its
/// rates, world coordinates.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BaseState {
    /// Position of the base origin [m] (the crane's loads do not depend on
    /// it; kept for output, e.g. the payload's world position).
    pub position: Vec3,
    /// Orientation, base frame to world.
    pub rotation: Rotation,
    /// Velocity of the base origin [m/s].
    pub velocity: Vec3,
    /// Angular velocity [rad/s].
    pub angular_velocity: Vec3,
    /// Acceleration of the base origin [m/s^2].
    pub acceleration: Vec3,
    /// Angular acceleration [rad/s^2].
    pub angular_acceleration: Vec3,
}

impl BaseState {
    /// A base at rest at the world origin.
    pub const AT_REST: BaseState = BaseState {
        position: Vec3::ZERO,
        rotation: Rotation::IDENTITY,
        velocity: Vec3::ZERO,
        angular_velocity: Vec3::ZERO,
        acceleration: Vec3::ZERO,
        angular_acceleration: Vec3::ZERO,
    };

    /// A world vector in base coordinates.
    pub fn to_base(&self, v: Vec3) -> Vec3 {
        self.rotation.inverse().mul_vec3(v)
    }

    /// A base point [m] in world coordinates.
    pub fn point_to_world(&self, p: Vec3) -> Vec3 {
        self.position + self.rotation.mul_vec3(p)
    }
}

/// A prescribed motion of the base, sampled once per mechanical step.
pub trait BaseMotion: Sync {
    /// The base's state at time `t` [s].
    fn state(&self, t: f64) -> BaseState;
}

/// The loads the base motion puts on one body for a step, base frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BaseLoad {
    /// Inertial force at the centre of gravity, gravity included [N].
    pub force: Vec3,
    /// Inertial torque [N m].
    pub torque: Vec3,
}

/// Work [J] done by `loads` (from [`apply_base_motion`], body 1 first) over
/// a step from the body motions `before` to `after` (index 0 the ground):
/// force times the centre of gravity's displacement plus torque times the
/// mean angular velocity times `dt`. The energy a moving base feeds into
/// (or takes out of) the crane, for its energy ledger.
pub fn base_work(
    loads: &[BaseLoad],
    before: &[super::BodyMotion],
    after: &[super::BodyMotion],
    dt: f64,
) -> f64 {
    loads
        .iter()
        .enumerate()
        .map(|(i, l)| {
            let (a, b) = (&before[i + 1], &after[i + 1]);
            l.force.dot(b.com - a.com) + l.torque.dot(0.5 * (a.angular_velocity + b.angular_velocity)) * dt
        })
        .sum()
}

/// Sets the tilted gravity and adds the inertial loads of the base motion
/// `base` to every body of `mech`, for the next step. `gravity` is the
/// world's gravity [m/s^2]. Call after [`Mechanism::clear_forces`]. Returns
/// each body's load (gravity included), body 1 first, for [`base_work`].
pub fn apply_base_motion(mech: &mut Mechanism, base: &BaseState, gravity: Vec3) -> Vec<BaseLoad> {
    let g = base.to_base(gravity);
    mech.set_gravity(g);
    let mut loads = Vec::with_capacity(mech.num_bodies().saturating_sub(1));
    let a0 = base.to_base(base.acceleration);
    let w = base.to_base(base.angular_velocity);
    let al = base.to_base(base.angular_acceleration);
    for b in 1..mech.num_bodies() {
        let id = BodyId(b);
        let spec = mech.body_spec(id);
        let (mass, com_local, principal) = (spec.mass, spec.com, spec.inertia);
        let m = mech.body_motion(id);
        let r = m.com;
        let force = -(a0 + al.cross(r) + w.cross(w.cross(r)) + 2.0 * w.cross(m.velocity)) * mass;
        // Inertia tensor in base coordinates applied to a vector.
        let inertia = |x: Vec3| m.rotation.mul_vec3(principal * m.rotation.inverse().mul_vec3(x));
        let wr = m.angular_velocity;
        let torque = -(inertia(al)
            + inertia(w.cross(wr))
            + w.cross(inertia(w))
            + w.cross(inertia(wr))
            + wr.cross(inertia(w)));
        mech.add_force_at(id, com_local, force);
        mech.add_torque(id, torque);
        loads.push(BaseLoad {
            force: force + g * mass,
            torque,
        });
    }
    loads
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mechanics::{BodySpec, JointSpec, MechanismBuilder};

    fn pendulum() -> Mechanism {
        let mut b = MechanismBuilder::new(Vec3::new(0.0, -9.81, 0.0), 1e-3);
        let bob = b.body(BodySpec {
            name: "bob".into(),
            mass: 10.0,
            com: Vec3::new(0.0, -1.0, 0.0),
            inertia: Vec3::splat(1e-4),
        });
        b.joint(JointSpec::hinge(
            BodyId::GROUND,
            bob,
            Vec3::ZERO,
            Vec3::ZERO,
            Vec3::Z,
        ));
        b.build()
    }

    /// A pendulum on a base accelerating along x at a settles at
    /// tan(theta) = -a/g (the bob trails), damped here by letting it swing
    /// and averaging: the mean angle over whole periods is the equilibrium.
    #[test]
    fn accelerating_base_tilts_a_pendulum() {
        let mut m = pendulum();
        let a = 2.0;
        let base = BaseState {
            acceleration: Vec3::new(a, 0.0, 0.0),
            ..BaseState::AT_REST
        };
        let g = Vec3::new(0.0, -9.81, 0.0);
        let (mut sum, mut n) = (0.0, 0);
        // Small-angle period 2 pi sqrt(L/g_eff) ~ 1.98 s; average over 20 s.
        for k in 0..20_000 {
            m.clear_forces();
            apply_base_motion(&mut m, &base, g);
            m.step();
            let _ = k;
            sum += m.joint_angle(crate::mechanics::JointId(0));
            n += 1;
        }
        let mean = sum / n as f64;
        let expected = -(a / 9.81f64).atan();
        // The swing about the equilibrium has amplitude |expected|; 20 s
        // hold ~10 periods, so the mean is within a few % of the amplitude.
        assert!(
            (mean - expected).abs() < 0.03 * expected.abs(),
            "{mean} vs {expected}"
        );
    }

    /// A base at rest gives the fixed base's run bit for bit.
    #[test]
    fn base_at_rest_is_bit_identical() {
        let run = |moving: bool| {
            let mut m = pendulum();
            m.set_joint_angles(&[(crate::mechanics::JointId(0), 0.3)]);
            let g = Vec3::new(0.0, -9.81, 0.0);
            for _ in 0..2000 {
                m.clear_forces();
                if moving {
                    apply_base_motion(&mut m, &BaseState::AT_REST, g);
                }
                m.step();
            }
            m.joint_angle(crate::mechanics::JointId(0))
        };
        assert_eq!(run(false).to_bits(), run(true).to_bits());
    }

    /// A base spinning about the vertical at w: the centrifugal load swings
    /// a damped pendulum out to cos(theta) = g / (w^2 L).
    #[test]
    fn spinning_base_swings_a_pendulum_out() {
        let mut m = pendulum();
        let j = crate::mechanics::JointId(0);
        m.set_joint_damping(j, 20.0);
        m.set_joint_angles(&[(j, 0.5)]);
        let w = 4.0;
        let base = BaseState {
            angular_velocity: Vec3::new(0.0, w, 0.0),
            ..BaseState::AT_REST
        };
        let g = Vec3::new(0.0, -9.81, 0.0);
        for _ in 0..30_000 {
            m.clear_forces();
            apply_base_motion(&mut m, &base, g);
            m.step();
        }
        let theta = m.joint_angle(j);
        let expected = (9.81 / (w * w * 1.0f64)).acos();
        assert!((theta - expected).abs() < 1e-3, "{theta} vs {expected}");
    }

    /// A base tilted by a constant roll about z: the pendulum hangs along
    /// the world's vertical, i.e. at minus the tilt in base coordinates.
    #[test]
    fn tilted_base_rotates_gravity() {
        let mut m = pendulum();
        let tilt = 0.2;
        let base = BaseState {
            rotation: Rotation::from_rotation_z(tilt),
            ..BaseState::AT_REST
        };
        let g = Vec3::new(0.0, -9.81, 0.0);
        m.set_joint_angles(&[(crate::mechanics::JointId(0), -tilt)]);
        for _ in 0..2000 {
            m.clear_forces();
            apply_base_motion(&mut m, &base, g);
            m.step();
        }
        let theta = m.joint_angle(crate::mechanics::JointId(0));
        assert!((theta + tilt).abs() < 1e-9, "{theta}");
    }
}
