//! The C22 as a rapier multibody with its hydraulic ports (issue 8 item 2):
//! ground (base and fixed pillar) —(P1, lift, limits)— lifting boom —(K,
//! luff, limits)— luffing boom —(prismatic, limits)— extension. The lift,
//! luffing, pump and extension cylinders are two-point force elements; the
//! pump cylinder's rod side shares the lift cylinder's cap node and its cap
//! side breathes to tank (the parallel function, §2.2.2, A6).

use super::geometry::{C22Pose, C22Redundancy};
use super::model::C22ModelParams;
use crate::common::Point;
use crate::rig::{cylinder_masses, member, v3, Port, Rig, RigCylinder, RigValve, ValveNames};
use crate::trajectory::{pose_off_stops, TipKinematics};
use engine::mechanics::{BodyId, JointSpec, MechanismBuilder, Vec3, GRAVITY_DOWN};

/// Names of the C22's functions and their channels and metrics.
pub const C22_VALVE_NAMES: [ValveNames; 3] = [
    ValveNames::new(
        "lift",
        "s_lift",
        "s_ref_lift",
        "u_lift",
        "work_lift",
        "throttling_lift",
    ),
    ValveNames::new(
        "luff",
        "s_luff",
        "s_ref_luff",
        "u_luff",
        "work_luff",
        "throttling_luff",
    ),
    ValveNames::new(
        "extension",
        "s_extension",
        "s_ref_extension",
        "u_extension",
        "work_extension",
        "throttling_extension",
    ),
];

/// Channel names of the C22's hydraulic nodes.
pub const C22_NODE_CHANNELS: [&str; crate::circuit::NODES] = [
    "p_pump",
    "p_lift_cap",
    "p_lift_rod",
    "p_luff_cap",
    "p_luff_rod",
    "p_extension_cap",
    "p_extension_rod",
];

/// Builds the C22 at joint coordinates `q` = (lift, luff, extension), at rest.
pub fn build(prm: &C22ModelParams, q: [f64; 3]) -> Rig {
    let c = &prm.crane;
    let common = &prm.common;
    let mut b = MechanismBuilder::new(GRAVITY_DOWN, common.numerics.dt);
    let (p1, k) = (c.p1(), c.knuckle_ref());
    let (lift, luff, pump, ext) = (c.lift.spec(), c.luff.spec(), c.pump.spec(), c.extension.spec());
    // The lift barrel sits on the fixed pillar: its mass does not move.
    let (_, lift_rod) = cylinder_masses(&lift);
    let (luff_tube, luff_rod) = cylinder_masses(&luff);
    let (pump_tube, pump_rod) = cylinder_masses(&pump);
    let (ext_tube, ext_rod) = cylinder_masses(&ext);
    let lifting = b.body(member(
        "lifting boom",
        c.lifting_boom.mass,
        [p1[0] + c.lifting_boom.cog, p1[1]],
        c.lifting_boom.length,
        &[lift_rod, luff_tube, pump_tube],
    ));
    let along = |d: f64| -> Point { [k[0] + d, k[1]] };
    let luffing = b.body(member(
        "luffing boom",
        c.luffing_boom.mass,
        along(c.luffing_boom.cog),
        c.luffing_boom.length,
        &[luff_rod, pump_rod, ext_tube],
    ));
    let tip = along(c.extension_boom.front_retracted);
    let extension = b.body(member(
        "extension",
        c.extension_boom.mass,
        along(c.extension_boom.front_retracted - c.extension_boom.cog),
        c.extension_boom.length,
        &[ext_rod, (c.head.mass + common.payload.mass, tip)],
    ));
    let (l_lo, l_hi) = c.lift_range();
    let (f_lo, f_hi) = c.luff_range();
    let j_lift =
        b.joint(JointSpec::hinge(BodyId::GROUND, lifting, v3(p1), v3(p1), Vec3::Z).with_limits(l_lo, l_hi));
    let j_luff = b.joint(JointSpec::hinge(lifting, luffing, v3(k), v3(k), Vec3::Z).with_limits(f_lo, f_hi));
    let j_ext = b.joint(
        JointSpec::slider(luffing, extension, v3(k), v3(k), Vec3::X).with_limits(0.0, c.extension.stroke),
    );
    let mut mech = b.build();
    mech.set_joint_positions(&[(j_lift, q[0]), (j_luff, q[1]), (j_ext, q[2])]);
    let cyl =
        |names, spec, bodies, joint, ports| RigCylinder::from_spec(names, spec, bodies, joint, ports, common);
    let cylinders = vec![
        cyl(
            ("lift", "work_lift"),
            &lift,
            (BodyId::GROUND, lifting),
            j_lift,
            (Port::Node(1), Port::Node(2)),
        ),
        cyl(
            ("luff", "work_luff"),
            &luff,
            (lifting, luffing),
            j_luff,
            (Port::Node(3), Port::Node(4)),
        ),
        RigCylinder {
            follows: Some(1),
            ..cyl(
                ("pump", "work_pump"),
                &pump,
                (lifting, luffing),
                j_luff,
                (Port::Tank, Port::Node(1)),
            )
        },
        cyl(
            ("extension", "work_extension"),
            &ext,
            (luffing, extension),
            j_ext,
            (Port::Node(5), Port::Node(6)),
        ),
    ];
    let valves = vec![
        RigValve::new(0, 1, 2, &C22_VALVE_NAMES[0]),
        RigValve::new(1, 3, 4, &C22_VALVE_NAMES[1]),
        RigValve::new(3, 5, 6, &C22_VALVE_NAMES[2]),
    ];
    Rig {
        mech,
        cylinders,
        valves,
        tip: (extension, v3(tip)),
        chain: None,
        joints: [j_lift, j_luff, j_ext],
        node_channels: &C22_NODE_CHANNELS,
    }
}

impl TipKinematics for super::C22Params {
    fn joints_for_tip(&self, target: Point) -> Option<[f64; 3]> {
        // MinExtension, keeping the lift and luffing cylinders off their end
        // stops where the target allows; the plain rule otherwise.
        let clear = |p: &C22Pose| {
            let s = self.strokes(p);
            crate::trajectory::clear_of_stops(s.lift, self.lift.stroke)
                && crate::trajectory::clear_of_stops(s.luff, self.luff.stroke)
        };
        let p = pose_off_stops(
            self.extension_range(),
            |e| self.pose_with_extension(target, e),
            clear,
            false,
        )
        .or_else(|| self.pose_for_tip(target, C22Redundancy::MinExtension))?;
        Some([p.lift, p.luff, p.extension])
    }

    fn redundant(&self, q: &[f64; 3]) -> f64 {
        q[2]
    }

    fn joints_with_redundant(&self, target: Point, r: f64) -> Option<[f64; 3]> {
        let p = self.pose_with_extension(target, r)?;
        Some([p.lift, p.luff, p.extension])
    }

    fn valve_strokes(&self, q: &[f64; 3]) -> [f64; 3] {
        let s = self.strokes(&pose(q));
        [s.lift, s.luff, s.extension]
    }
}

/// The pose of joint coordinates (lift, luff, extension).
pub fn pose(q: &[f64; 3]) -> C22Pose {
    C22Pose {
        lift: q[0],
        luff: q[1],
        extension: q[2],
    }
}
