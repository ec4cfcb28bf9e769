//! The rapier side of the boom: the rigid boom of paper III §3.1 on a hinge
//! at A, or (geometry.bending_compliance > 0) a finite-segment boom whose
//! part beyond the rod eye bends (paper I, paper IV §3.2), the load at its
//! end. The cylinder is a two-point force element from base B (ground) to
//! rod eye C.

use super::params::BoomParams;
use engine::mechanics::{
    statics, BodyId, BodySpec, FlexibleMember, JointId, JointSpec, Mechanism, MechanismBuilder,
    TwoPointElement, Vec3, GRAVITY, GRAVITY_DOWN,
};

/// The boom multibody with its hinge and cylinder attachment.
pub struct BoomMechanism {
    /// The multibody.
    pub mech: Mechanism,
    /// The boom hinge at A.
    pub joint: JointId,
    /// The cylinder's attachment points.
    pub cylinder: TwoPointElement,
}

impl BoomMechanism {
    /// The cylinder force [N] (pushing) that holds the boom at rest at
    /// stroke `x0` [m]. Rigid: m g d l / (r b), the moment balance about A
    /// (paper III §3.1). Flexible: the segments are first settled into their
    /// exact static deflection under gravity (`statics::settle`, virtual
    /// work), which the small-deflection angles of `build_mechanism` only
    /// approximate; the sagging load's moment about A is 0.35 % below the
    /// rigid boom's at 1.55e-7 1/(N m^2), and starting from the rigid force
    /// left a 0.5 bar transient in p2 over the first second.
    pub fn holding_force(&mut self, prm: &BoomParams, x0: f64) -> f64 {
        let g = &prm.geometry;
        if g.bending_compliance <= 0.0 {
            return g.static_cylinder_force(x0, GRAVITY);
        }
        let length = g.cylinder_min_length + x0;
        match statics::settle(&mut self.mech, &[self.cylinder], &[length], &[self.joint]) {
            Ok(forces) => forces[0],
            // A boom too soft to settle keeps the small-deflection start.
            Err(_) => g.static_cylinder_force(x0, GRAVITY),
        }
    }
}

/// The largest `omega h` [-] at which the explicit coupling of the flexible
/// boom's root part to the oil column stays at rest (measured: at 300,
/// 1000, 3000 and 5000 kg the boundary lay between omega h = 0.61 and
/// 0.69 in [`root_oil_column_frequency`]'s estimate, by halving the step
/// until the pressure stayed within 1e-2 Pa over 0.95 s at rest); 10 %
/// margin.
pub const FLEXIBLE_STABLE_OMEGA_H: f64 = 0.55;

/// Natural frequency [rad/s] of the flexible boom's root part (the mass
/// share at the rod eye C) on the cylinder's oil column at stroke `x` [m]:
/// stiffness beta (A_p^2/V_2 + A_a^2/V_3) (paper III eq. 10-11) against the
/// root mass moved to the cylinder, m_r r^2 / (dl/dtheta)^2. This is the
/// fastest mode the staggered explicit coupling must resolve (~300 rad/s
/// at 5000 kg; the rigid boom's whole mass puts it at ~40 rad/s).
pub fn root_oil_column_frequency(prm: &BoomParams, x: f64) -> f64 {
    let (g, cyl) = (&prm.geometry, &prm.cylinder);
    let (v2, v3c) = cyl.chamber_volumes(x);
    let v3 = v3c + prm.hoses.rod_line_volume;
    let (ap, aa) = (cyl.piston_area(), cyl.rod_side_area());
    let beta = prm.fluid.bulk_modulus;
    let stiffness = ap * ap / (v2 / beta) + aa * aa / (v3 / beta + prm.hoses.compliance);
    let theta = g.angle_at_stroke(x);
    let dl_dtheta = g.rod_eye_distance * g.base_below_pivot * theta.cos() / (g.cylinder_min_length + x);
    let mass = ROOT_SHARE * g.mass * (g.rod_eye_distance / dl_dtheta).powi(2);
    (stiffness / mass).sqrt()
}

/// Shares of the mass [-] on the rigid root part (lumped at the rod eye C)
/// and on the bending segments of the flexible boom; the rest is the load at
/// the end. Assumption: paper III gives only the total mass and its centre
/// of gravity; the load's distance is chosen so the first moment (the
/// statics, m g d) is the rigid boom's exactly. The moment of inertia about
/// A then comes out 3.5 % above the point mass's (mass spread along a boom
/// always adds inertia). A root share well above zero keeps the oil-column
/// mode on the root part (effective mass ~1.3 t at C, ~300 rad/s at 5000
/// kg) resolvable by the explicit hydraulic-mechanical coupling: at rest it
/// stays still for a mechanical step up to 1.5 ms and grows from round-off
/// at 2 ms (measured), hence the flexible boom's own sub-steps
/// (numerics.flexible_substeps, [`root_oil_column_frequency`]).
const ROOT_SHARE: f64 = 0.1;
const SEGMENT_SHARE: f64 = 1e-3;

/// Builds the boom at stroke `x0` [m], at rest (and, if flexible, in its static deflection).
pub fn build_mechanism(prm: &BoomParams, x0: f64) -> BoomMechanism {
    let g = &prm.geometry;
    let mut b = MechanismBuilder::new(GRAVITY_DOWN, prm.numerics.dt);
    let theta0 = g.angle_at_stroke(x0);
    let flexible = g.bending_compliance > 0.0;
    let (root_mass, root_com) = if flexible {
        (ROOT_SHARE * g.mass, Vec3::new(g.rod_eye_distance, 0.0, 0.0))
    } else {
        (g.mass, Vec3::new(g.cog_distance, 0.0, 0.0))
    };
    let boom = b.body(BodySpec {
        name: "boom".into(),
        mass: root_mass,
        com: root_com,
        // Rapier needs a positive inertia; only the z axis matters for the hinge.
        inertia: Vec3::splat(g.inertia_cog.max(1e-6)),
    });
    let joint = b.joint(JointSpec::hinge(
        BodyId::GROUND,
        boom,
        Vec3::ZERO,
        Vec3::ZERO,
        Vec3::Z,
    ));
    let mut angles = vec![(joint, theta0)];
    if flexible {
        // Load distance d' from the first moment: m_r r + m_b (r + d')/2 + m_t d' = m d.
        let (m, r, d) = (g.mass, g.rod_eye_distance, g.cog_distance);
        let (m_b, m_t) = (SEGMENT_SHARE * m, (1.0 - ROOT_SHARE - SEGMENT_SHARE) * m);
        let d_load = (m * d - root_mass * r - 0.5 * m_b * r) / (m_t + 0.5 * m_b);
        let member = FlexibleMember {
            name: "boom-tip".into(),
            length: d_load - r,
            bending_stiffness: 1.0 / g.bending_compliance,
            mass: m_b,
            tip_mass: m_t,
            segments: g.flexible_segments.round().max(1.0) as usize,
            damping_multiplier: g.structural_damping,
            direction: Vec3::X,
            axis: Vec3::Z,
        };
        let seg = member.add_to(&mut b, boom, Vec3::new(g.rod_eye_distance, 0.0, 0.0));
        // Static sag under the load's weight component across the boom.
        let f_perp = -member.tip_mass * GRAVITY * theta0.cos();
        angles.extend(seg.joints.iter().copied().zip(member.static_angles(f_perp)));
    }
    let mut mech = b.build();
    mech.set_joint_angles(&angles);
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
