//! Geometry of the seed 001 crane: the D-H model of §4.3 (forward
//! kinematics and Jacobian of the three revolute joints slew theta1, boom
//! theta2, jib theta3) and the assumed cylinder attachment points.
//!
//! Frames: the model's base frame has x forward (along the vessel), y up and
//! z to starboard (`engine::vessel`); the D-H base frame of seed 001 has its
//! z up. With the slew at theta1 = 0 the D-H x-z plane is the model's x-y
//! plane. The crane's plane of motion at theta1 = 0 is therefore the
//! model's x-y plane, every hinge of boom and jib about the model's z.

use super::params::Geometry;

/// Boom cylinder base relative to the boom foot pin, model frame [m]
/// (assumption, seed 001 Appendix A lost): 0.6 m forward, 1.6 m below.
pub const BOOM_CYLINDER_BASE: [f64; 2] = [0.6, -1.6];
/// Boom cylinder rod eye along the boom from the foot pin [m] (assumption).
pub const BOOM_CYLINDER_EYE: f64 = 2.4;
/// Jib cylinder base on the boom, behind the jib pin along the boom [m] (assumption).
pub const JIB_CYLINDER_BASE: f64 = 2.5;
/// Jib cylinder rod eye along the jib from the jib pin [m] (assumption).
pub const JIB_CYLINDER_EYE: f64 = 1.8;

/// The crane tip (the centre of the tip sheave) in the D-H base frame for
/// joint angles `theta` [rad] and link lengths L1-L3 [m]: the last column
/// of 0_4T, seed 001 §4.3 ("kinematic equations"):
/// x = c1 (L3 c23 + L2 c2), y = s1 (L3 c23 + L2 c2), z = L3 s23 + L1 + L2 s2.
pub fn dh_tip(g: &Geometry, theta: [f64; 3]) -> [f64; 3] {
    let (l1, l2, l3) = (g.pedestal_height, g.boom_length, g.jib_length);
    let (s1, c1) = theta[0].sin_cos();
    let (s2, c2) = theta[1].sin_cos();
    let (s23, c23) = (theta[1] + theta[2]).sin_cos();
    let reach = l3 * c23 + l2 * c2;
    [c1 * reach, s1 * reach, l3 * s23 + l1 + l2 * s2]
}

/// The Jacobian d(tip)/d(theta) of [`dh_tip`], seed 001 §4.3 eq. "0J(theta)"
/// (rows x, y, z of the D-H base frame; columns theta1-3) [m/rad].
pub fn dh_jacobian(g: &Geometry, theta: [f64; 3]) -> [[f64; 3]; 3] {
    let (l2, l3) = (g.boom_length, g.jib_length);
    let (s1, c1) = theta[0].sin_cos();
    let (s2, c2) = theta[1].sin_cos();
    let (s23, c23) = (theta[1] + theta[2]).sin_cos();
    [
        [
            -l3 * s1 * c23 - l2 * s1 * c2,
            -l3 * c1 * s23 - l2 * c1 * s2,
            -l3 * c1 * s23,
        ],
        [
            l3 * c1 * c23 + l2 * c1 * c2,
            -l3 * s1 * s23 - l2 * s1 * s2,
            -l3 * s1 * s23,
        ],
        [0.0, l2 * c2 + l3 * c23, l3 * c23],
    ]
}

/// Length [m] of the boom cylinder at boom angle `theta2` [rad].
pub fn boom_cylinder_length(theta2: f64) -> f64 {
    let [bx, by] = BOOM_CYLINDER_BASE;
    let (s, c) = theta2.sin_cos();
    (BOOM_CYLINDER_EYE * c - bx).hypot(BOOM_CYLINDER_EYE * s - by)
}

/// Length [m] of the jib cylinder at the jib angle `theta3` [rad] relative
/// to the boom (the triangle's angle at the jib pin is pi + theta3).
pub fn jib_cylinder_length(theta3: f64) -> f64 {
    let (a, b) = (JIB_CYLINDER_BASE, JIB_CYLINDER_EYE);
    let gamma = std::f64::consts::PI + theta3;
    (a * a + b * b - 2.0 * a * b * gamma.cos()).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The Jacobian of the seed is the derivative of its kinematic
    /// equations (central differences, error O(h^2) ~ 1e-10 m/rad).
    #[test]
    fn the_jacobian_is_the_derivative_of_the_tip() {
        let g = Geometry::default();
        for theta in [[0.0, 0.7, -1.2], [0.8, 0.2, -0.9], [-2.0, 1.4, -2.0]] {
            let j = dh_jacobian(&g, theta);
            for k in 0..3 {
                let h = 1e-5;
                let (mut a, mut b) = (theta, theta);
                a[k] += h;
                b[k] -= h;
                let (ta, tb) = (dh_tip(&g, a), dh_tip(&g, b));
                for i in 0..3 {
                    let d = (ta[i] - tb[i]) / (2.0 * h);
                    assert!(
                        (d - j[i][k]).abs() < 1e-8,
                        "J[{i}][{k}] = {} against {d}",
                        j[i][k]
                    );
                }
            }
        }
    }

    /// The assumed triangles give the 1.71 m stroke of seed 001 §3.6 over
    /// the seed's base-boom range -3.33..87.44 deg (within 3 mm), and the
    /// jib cylinder the declared -120..-47.6 deg.
    #[test]
    fn the_cylinder_triangles_span_the_stroke() {
        let deg = std::f64::consts::PI / 180.0;
        let boom = boom_cylinder_length(87.44 * deg) - boom_cylinder_length(-3.33 * deg);
        assert!((boom - 1.71).abs() < 3e-3, "boom stroke {boom}");
        assert!((boom_cylinder_length(-3.33 * deg) - 2.315).abs() < 1e-3);
        let jib = jib_cylinder_length(-47.6 * deg) - jib_cylinder_length(-120.0 * deg);
        assert!((jib - 1.71).abs() < 3e-3, "jib stroke {jib}");
        assert!((jib_cylinder_length(-120.0 * deg) - 2.234).abs() < 1e-3);
    }
}
