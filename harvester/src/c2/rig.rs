//! The C2 as a rapier multibody with its hydraulic ports (issue 8 item 1):
//! ground —(P1, tilt, limits)— pillar —(P2, lift, limits)— main boom
//! —(prismatic, limits)— extension 1, and main boom —(prismatic, limits)—
//! extension 2 (it slides inside extension 1 along the same axis; as a
//! child of the main boom its coordinate is its travel relative to the
//! boom, and it carries no force of extension 1 along the axis), the 2:1
//! chain as an elastic element (`rig::Chain`), the tilt, lift and
//! extension cylinders as two-point force elements. End stops are rapier
//! joint limits at the joint ranges the strokes sweep.

use super::geometry::{C2Pose, C2Redundancy};
use super::model::C2ModelParams;
use crate::common::{dist, Point};
use crate::rig::{cylinder_masses, member, v3, Chain, Port, Rig, RigCylinder, RigValve};
use crate::trajectory::{pose_off_stops, TipKinematics};
use engine::mechanics::{BodyId, JointSpec, MechanismBuilder, Vec3, GRAVITY_DOWN};

/// Clearance of extension 2's own stops beyond the chain's travel [m]
/// (the chain, not the stop, sets extension 2's position in use).
const EXT2_STOP_CLEARANCE: f64 = 0.02;

/// Builds the C2 at joint coordinates `q` = (tilt, lift, extension), at rest.
pub fn build(prm: &C2ModelParams, q: [f64; 3]) -> Rig {
    let c = &prm.crane;
    let common = &prm.common;
    let mut b = MechanismBuilder::new(GRAVITY_DOWN, common.numerics.dt);
    let (p1, p2) = (c.p1(), c.p2_ref());
    let (tilt, lift, ext) = (c.tilt.spec(), c.lift.spec(), c.extension.spec());
    // The tilt barrels sit on the fixed base: their mass does not move.
    let (_, tilt_rod) = cylinder_masses(&tilt);
    let (lift_tube, lift_rod) = cylinder_masses(&lift);
    let (ext_tube, ext_rod) = cylinder_masses(&ext);
    let pillar_len = dist(p1, p2);
    let up = [(p2[0] - p1[0]) / pillar_len, (p2[1] - p1[1]) / pillar_len];
    let pillar = b.body(member(
        "pillar",
        c.pillar.mass,
        [p1[0] + up[0] * c.pillar.cog, p1[1] + up[1] * c.pillar.cog],
        pillar_len,
        &[tilt_rod, lift_tube],
    ));
    let along = |d: f64| -> Point { [p2[0] + d, p2[1]] };
    let boom = b.body(member(
        "main boom",
        c.main_boom.mass,
        along(c.main_boom.cog),
        c.main_boom.length,
        &[lift_rod, ext_tube],
    ));
    let ext1 = b.body(member(
        "extension 1",
        c.ext1.mass,
        along(c.ext1.front_retracted - c.ext1.cog),
        c.ext1.length,
        &[ext_rod],
    ));
    let tip = along(c.ext2.front_retracted);
    let ext2 = b.body(member(
        "extension 2",
        c.ext2.mass,
        along(c.ext2.front_retracted - c.ext2.cog),
        c.ext2.length,
        &[(c.head.mass + common.payload.mass, tip)],
    ));
    let (t_lo, t_hi) = c.tilt_range();
    let (l_lo, l_hi) = c.lift_range();
    let r = c.ext2.chain_ratio;
    let j_tilt =
        b.joint(JointSpec::hinge(BodyId::GROUND, pillar, v3(p1), v3(p1), Vec3::Z).with_limits(t_lo, t_hi));
    let j_lift = b.joint(JointSpec::hinge(pillar, boom, v3(p2), v3(p2), Vec3::Z).with_limits(l_lo, l_hi));
    let j_ext1 =
        b.joint(JointSpec::slider(boom, ext1, v3(p2), v3(p2), Vec3::X).with_limits(0.0, c.extension.stroke));
    let j_ext2 = b.joint(
        JointSpec::slider(boom, ext2, v3(p2), v3(p2), Vec3::X)
            .with_limits(-EXT2_STOP_CLEARANCE, r * c.extension.stroke + EXT2_STOP_CLEARANCE),
    );
    let mut mech = b.build();
    mech.set_joint_positions(&[(j_tilt, q[0]), (j_lift, q[1]), (j_ext1, q[2]), (j_ext2, r * q[2])]);
    let cyl = |names: &crate::rig::ValveNames, spec, bodies, joint, ports| {
        RigCylinder::from_spec((names.function, names.work), spec, bodies, joint, ports, common)
    };
    let cylinders = vec![
        cyl(
            &C2_VALVE_NAMES[0],
            &tilt,
            (BodyId::GROUND, pillar),
            j_tilt,
            (Port::Node(1), Port::Node(2)),
        ),
        cyl(
            &C2_VALVE_NAMES[1],
            &lift,
            (pillar, boom),
            j_lift,
            (Port::Node(3), Port::Node(4)),
        ),
        cyl(
            &C2_VALVE_NAMES[2],
            &ext,
            (boom, ext1),
            j_ext1,
            (Port::Node(5), Port::Node(6)),
        ),
    ];
    let valves = vec![
        RigValve::new(0, 1, 2, &C2_VALVE_NAMES[0]),
        RigValve::new(1, 3, 4, &C2_VALVE_NAMES[1]),
        RigValve::new(2, 5, 6, &C2_VALVE_NAMES[2]),
    ];
    let chain = Chain {
        ext1_joint: j_ext1,
        ext2_joint: j_ext2,
        boom,
        ext1,
        ext2,
        ratio: c.ext2.chain_ratio,
        stiffness: prm.chain.stiffness,
        damping: prm.chain_damping(),
        loads_cylinder: prm.chain.loads_cylinder >= 0.5,
        // The extension cylinder's stroke is extension 1's travel (A9: its
        // eye is l_min ahead of its base in the reference pose).
        reference_valve: 2,
        point: v3(p2),
        axis: Vec3::X,
    };
    Rig {
        mech,
        cylinders,
        valves,
        tip: (ext2, v3(tip)),
        chain: Some(chain),
        joints: [j_tilt, j_lift, j_ext1],
        node_channels: &C2_NODE_CHANNELS,
    }
}

/// Names of the C2's functions and their channels and metrics.
pub const C2_VALVE_NAMES: [crate::rig::ValveNames; 3] = [
    crate::rig::ValveNames::new(
        "tilt",
        "s_tilt",
        "s_ref_tilt",
        "u_tilt",
        "work_tilt",
        "throttling_tilt",
    ),
    crate::rig::ValveNames::new(
        "lift",
        "s_lift",
        "s_ref_lift",
        "u_lift",
        "work_lift",
        "throttling_lift",
    ),
    crate::rig::ValveNames::new(
        "extension",
        "s_extension",
        "s_ref_extension",
        "u_extension",
        "work_extension",
        "throttling_extension",
    ),
];

/// Channel names of the C2's hydraulic nodes.
pub const C2_NODE_CHANNELS: [&str; crate::circuit::NODES] = [
    "p_pump",
    "p_tilt_cap",
    "p_tilt_rod",
    "p_lift_cap",
    "p_lift_rod",
    "p_extension_cap",
    "p_extension_rod",
];

impl TipKinematics for super::C2Params {
    fn joints_for_tip(&self, target: Point) -> Option<[f64; 3]> {
        // ExtensionFirst, keeping the tilt and lift cylinders off their end
        // stops where the target allows; the plain rule otherwise (the
        // Table 9 start (3, 0) lies on the back tilt stop by D4).
        let clear = |p: &C2Pose| {
            let s = self.strokes(p);
            crate::trajectory::clear_of_stops(s.tilt, self.tilt.stroke)
                && crate::trajectory::clear_of_stops(s.lift, self.lift.stroke)
        };
        let p = pose_off_stops(self.tilt_range(), |q| self.pose_with_tilt(target, q), clear, true)
            .or_else(|| self.pose_for_tip(target, C2Redundancy::ExtensionFirst))?;
        Some([p.tilt, p.lift, p.extension])
    }

    fn redundant(&self, q: &[f64; 3]) -> f64 {
        q[0]
    }

    fn joints_with_redundant(&self, target: Point, r: f64) -> Option<[f64; 3]> {
        let p = self.pose_with_tilt(target, r)?;
        Some([p.tilt, p.lift, p.extension])
    }

    fn valve_strokes(&self, q: &[f64; 3]) -> [f64; 3] {
        let s = self.strokes(&pose(q));
        [s.tilt, s.lift, s.extension]
    }
}

/// The pose of joint coordinates (tilt, lift, extension).
pub fn pose(q: &[f64; 3]) -> C2Pose {
    C2Pose {
        tilt: q[0],
        lift: q[1],
        extension: q[2],
    }
}
