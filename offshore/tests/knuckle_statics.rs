//! Statics of the knuckle crane: the starting pose, the cylinder forces and
//! the rigid against the flexible crane (paper I §4: the same steady state).

use engine::mechanics::Vec3;
use offshore::knuckle::mechanism::GRAVITY;
use offshore::knuckle::simulate::at_rest;
use offshore::knuckle::KnuckleParams;

#[test]
fn starting_pose_and_forces() {
    for flexible in [0.0, 1.0] {
        let mut prm = KnuckleParams::default();
        prm.structure.flexible = flexible;
        let strokes = offshore::knuckle::simulate::initial_strokes(&prm);
        let (km, f) = at_rest(&prm, strokes, Vec3::new(0.0, -GRAVITY, 0.0)).unwrap();
        let angles: Vec<f64> = km
            .jib_joints
            .iter()
            .map(|&j| km.mech.joint_angle(j).to_degrees())
            .collect();
        let tip = km.mech.point(km.yoke.0, km.yoke.1);
        println!("flexible {flexible}: jib angles (relative) {angles:?} deg, forces {f:?} N, yoke at ({:.3}, {:.3})", tip.x, tip.y);
    }
}
