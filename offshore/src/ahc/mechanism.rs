//! The rapier side of the seed 001 crane: the slewing platform on a
//! revolute joint about the deck's vertical (theta1 of the D-H model,
//! §4.3, driven by the slew motor of `super::slew`), main boom and jib on
//! revolute joints (theta2, theta3), the two derrick cylinders as two-point
//! force elements whose masses sit half on each body they join, and the payload
//! on the rope: a Cardan pair of hinges at the tip sheave (sway in and
//! across the crane's plane) and a slider along the rope, so the payload is
//! a point mass with all three translations, in reduced coordinates. The
//! rope itself is a two-point element between sheave and payload that only
//! pulls ([`super::rope`]).

use super::geometry::{BOOM_CYLINDER_BASE, BOOM_CYLINDER_EYE, JIB_CYLINDER_BASE, JIB_CYLINDER_EYE};
use super::params::AhcParams;
use engine::mechanics::{
    BodyId, BodySpec, JointId, JointSpec, Mechanism, MechanismBuilder, TwoPointElement, Vec3, GRAVITY_DOWN,
};

/// Mass of each Cardan body at the tip sheave [kg]: numerical only (the
/// hinges need a body each); 1 kg beside the 3 t payload.
const GIMBAL_MASS: f64 = 1.0;

/// Radius of gyration of the payload about its centre of gravity [m]
/// (assumption: a compact load; 0.1 m keeps it close to the point-mass
/// pendulum of the seed's anti-sway model, §5).
const PAYLOAD_GYRATION: f64 = 0.1;

/// The crane's multibody with the handles a run needs.
pub struct AhcMechanism {
    /// The multibody.
    pub mech: Mechanism,
    /// The slew joint (theta1, about the base frame's y).
    pub slew_joint: JointId,
    /// The slewing platform.
    pub slew: BodyId,
    /// Boom (theta2) and jib (theta3) joints.
    pub derrick_joints: [JointId; 2],
    /// Boom and jib cylinders, base to rod eye.
    pub cylinders: [TwoPointElement; 2],
    /// Sway of the rope in the crane's plane (about z) and across it (about x).
    pub sway_joints: [JointId; 2],
    /// The slider along the rope (coordinate: sheave to payload [m]).
    pub rope_joint: JointId,
    /// The rope, sheave to payload.
    pub rope: TwoPointElement,
    /// The jib, and the tip sheave on it.
    pub tip: (BodyId, Vec3),
    /// The payload body (its centre of gravity at its origin).
    pub payload: BodyId,
}

/// A body of point masses `(m, x)` along its x axis plus a uniform member
/// of mass `m` and length `l` from the origin.
fn member(name: &str, m: f64, l: f64, points: &[(f64, f64)]) -> BodySpec {
    let mut mass = m;
    let mut first = m * l / 2.0;
    let mut second = m * l * l / 3.0;
    for &(mi, xi) in points {
        mass += mi;
        first += mi * xi;
        second += mi * xi * xi;
    }
    let c = first / mass;
    let i = (second - mass * c * c).max(1e-3);
    BodySpec {
        name: name.into(),
        mass,
        com: Vec3::new(c, 0.0, 0.0),
        // Slender members: the inertia about the member's own axis is small
        // (a tenth, assumption), the two bending axes equal.
        inertia: Vec3::new(0.1 * i, i, i),
    }
}

/// Builds the crane at the zero configuration (slew 0, boom and jib along x).
pub fn build(prm: &AhcParams) -> AhcMechanism {
    let g = &prm.geometry;
    let (l1, l2, l3) = (g.pedestal_height, g.boom_length, g.jib_length);
    let half_boom_cyl = 0.5 * prm.boom.mounting.mass;
    let half_jib_cyl = 0.5 * prm.jib.mounting.mass;
    let mut b = MechanismBuilder::new(GRAVITY_DOWN, prm.numerics.dt);
    // The platform: its inertia about the slew axis as declared, about the
    // horizontal axes half of it (assumption; the joint takes those loads).
    let i_slew = prm.slew.inertia;
    let slew = b.body(BodySpec {
        name: "slewing platform".into(),
        mass: prm.slew.mass,
        com: Vec3::ZERO,
        inertia: Vec3::new(0.5 * i_slew, i_slew, 0.5 * i_slew),
    });
    let boom = b.body(member(
        "boom",
        g.boom_mass,
        l2,
        &[
            (half_boom_cyl, BOOM_CYLINDER_EYE),
            (half_jib_cyl, l2 - JIB_CYLINDER_BASE),
        ],
    ));
    let jib = b.body(member("jib", g.jib_mass, l3, &[(half_jib_cyl, JIB_CYLINDER_EYE)]));
    let small = |name: &str, m: f64, r: f64| BodySpec {
        name: name.into(),
        mass: m,
        com: Vec3::ZERO,
        inertia: Vec3::splat(m * r * r),
    };
    let sway_in = b.body(small("sway in plane", GIMBAL_MASS, 0.1));
    let sway_across = b.body(small("sway across", GIMBAL_MASS, 0.1));
    let payload = b.body(small("payload", prm.payload.mass, PAYLOAD_GYRATION));
    let z = Vec3::Z;
    // A right-handed turn about the deck's vertical y takes x to
    // (cos, 0, -sin): D-H theta1 with the D-H y the model's -z (`geometry`).
    let slew_j = b.joint(JointSpec::hinge(
        BodyId::GROUND,
        slew,
        Vec3::ZERO,
        Vec3::ZERO,
        Vec3::Y,
    ));
    let boom_j = b.joint(JointSpec::hinge(
        slew,
        boom,
        Vec3::new(0.0, l1, 0.0),
        Vec3::ZERO,
        z,
    ));
    let jib_j = b.joint(JointSpec::hinge(
        boom,
        jib,
        Vec3::new(l2, 0.0, 0.0),
        Vec3::ZERO,
        z,
    ));
    let tip = Vec3::new(l3, 0.0, 0.0);
    let sway_z = b.joint(JointSpec::hinge(jib, sway_in, tip, Vec3::ZERO, z));
    let sway_x = b.joint(JointSpec::hinge(
        sway_in,
        sway_across,
        Vec3::ZERO,
        Vec3::ZERO,
        Vec3::X,
    ));
    let rope_j = b.joint(JointSpec::slider(
        sway_across,
        payload,
        Vec3::ZERO,
        Vec3::ZERO,
        Vec3::new(0.0, -1.0, 0.0),
    ));
    let [bx, by] = BOOM_CYLINDER_BASE;
    let cylinders = [
        TwoPointElement {
            body_a: slew,
            local_a: Vec3::new(bx, l1 + by, 0.0),
            body_b: boom,
            local_b: Vec3::new(BOOM_CYLINDER_EYE, 0.0, 0.0),
        },
        TwoPointElement {
            body_a: boom,
            local_a: Vec3::new(l2 - JIB_CYLINDER_BASE, 0.0, 0.0),
            body_b: jib,
            local_b: Vec3::new(JIB_CYLINDER_EYE, 0.0, 0.0),
        },
    ];
    let rope = TwoPointElement {
        body_a: sway_across,
        local_a: Vec3::ZERO,
        body_b: payload,
        local_b: Vec3::ZERO,
    };
    AhcMechanism {
        mech: b.build(),
        slew_joint: slew_j,
        slew,
        derrick_joints: [boom_j, jib_j],
        cylinders,
        sway_joints: [sway_z, sway_x],
        rope_joint: rope_j,
        rope,
        tip: (jib, tip),
        payload,
    }
}

impl AhcMechanism {
    /// Puts the crane at slew `theta1`, boom angle `theta2` and jib angle
    /// `theta3` [rad] with the rope along `down` (a unit vector, base
    /// frame: the apparent gravity's direction for a payload at rest) and
    /// `length` [m] of rope between sheave and payload. In the slewing
    /// platform's frame (`down` turned by -theta1 about y) the Cardan
    /// angles follow from `down = Rz(phi) (0, -cos a, -sin a)` with
    /// phi = theta2 + theta3 + sway_in and a = sway_across.
    pub fn set_pose(&mut self, [theta1, theta2, theta3]: [f64; 3], down: Vec3, length: f64) {
        let (s1, c1) = theta1.sin_cos();
        // R_y(-theta1) down: x' = c x - s z, z' = s x + c z.
        let down = Vec3::new(c1 * down.x - s1 * down.z, down.y, s1 * down.x + c1 * down.z);
        let across = (-down.z).clamp(-1.0, 1.0).asin();
        let phi = down.x.atan2(-down.y);
        self.mech.set_joint_angles(&[
            (self.slew_joint, theta1),
            (self.derrick_joints[0], theta2),
            (self.derrick_joints[1], theta3),
            (self.sway_joints[0], phi - theta2 - theta3),
            (self.sway_joints[1], across),
        ]);
        self.mech.set_joint_positions(&[(self.rope_joint, length)]);
    }
}
