//! A force element between attachment points on two bodies (a hydraulic
//! cylinder between its base and rod eye). Its length and rate come from the
//! body poses and velocities; its force acts along the line of the points.

use super::mechanism::{BodyId, Mechanism, Vec3};

/// Where a two-point element attaches.
#[derive(Clone, Copy, Debug)]
pub struct TwoPointElement {
    /// Body of the first point (cylinder base).
    pub body_a: BodyId,
    /// First point in the frame of `body_a` [m].
    pub local_a: Vec3,
    /// Body of the second point (rod eye).
    pub body_b: BodyId,
    /// Second point in the frame of `body_b` [m].
    pub local_b: Vec3,
}

/// Length, rate and direction of a [`TwoPointElement`] at one instant.
#[derive(Clone, Copy, Debug)]
pub struct TwoPointKinematics {
    /// Distance between the points [m].
    pub length: f64,
    /// Time derivative of the distance [m/s] (positive when extending).
    pub rate: f64,
    /// Unit vector from the first to the second point.
    pub direction: Vec3,
}

impl TwoPointElement {
    /// Current length, rate and direction.
    pub fn kinematics(&self, m: &Mechanism) -> TwoPointKinematics {
        let pa = m.point(self.body_a, self.local_a);
        let pb = m.point(self.body_b, self.local_b);
        let d = pb - pa;
        let length = d.length();
        let direction = d / length;
        let rate = (m.point_velocity(self.body_b, self.local_b)
            - m.point_velocity(self.body_a, self.local_a))
        .dot(direction);
        TwoPointKinematics {
            length,
            rate,
            direction,
        }
    }

    /// Applies `force` [N] along the element, positive pushing the points apart.
    pub fn apply(&self, m: &mut Mechanism, kin: &TwoPointKinematics, force: f64) {
        m.add_force_at(self.body_b, self.local_b, kin.direction * force);
        m.add_force_at(self.body_a, self.local_a, -kin.direction * force);
    }
}
