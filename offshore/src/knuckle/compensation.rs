//! Crane-kinematic heave compensation of the knuckle crane's gripping yoke
//! (issue 10 item 7: seed 001 §4.3's scheme applied to the crane of seed
//! 000, `ahc.mode = 3`): while the crane holds a pipe on the moving
//! vessel, the intermediate (C) and outer (D) jibs move the yoke against
//! the vessel's motion so it stays still in the world.
//!
//! The Jacobian is the multibody's own at its current (deflected) pose,
//! every step: the columns are the yoke's velocity per unit rate of joints C
//! and D, z x (p_yoke - anchor) (`Mechanism::joint_lever`), so no separate
//! kinematic model can drift from the one simulated. Its determinant is
//! |CD| |D yoke| sin(phi), phi the angle between the intermediate and outer
//! jibs; it is inverted with the damping of
//! [`crate::tip_compensation::damped_rates`] near phi = 0 or pi. The
//! cylinder rates follow from each cylinder's length Jacobian at its joint
//! (`statics::element_jacobian`), the valve commands from the PVG valves'
//! compensated flow. The inner jib holds (its servo valve is not
//! pressure-compensated, and two joints suffice for the yoke's two
//! in-plane coordinates).
//!
//! The yoke's velocity set point (base frame, which is the world's vertical
//! within cos 5 deg = 0.996 for roll and pitch of a few degrees): the
//! measured vertical velocity of the hull at the yoke reversed, plus a
//! return to the yoke's starting world height (`ahc.tip_gain`) and to its
//! starting reach (`ahc.reach_gain`).

use super::mechanism::KnuckleMechanism;
use super::params::{KnuckleParams, YokeCompensation};
use crate::ahc::control::MotionSensor;
use crate::tip_compensation::{damped_rates, scaled_together, valve_command, world_vertical_velocity};
use engine::mechanics::{statics, BaseState, Vec3};
use engine::sim::ModelStream;

/// Largest return speed [m/s] to the yoke's starting height or reach
/// (assumption: a tenth of the ~1 m/s that the two PVG32 valves give the
/// yoke at full command, so a return never saturates them on its own).
const RETURN_LIMIT: f64 = 0.1;

/// Whether `ahc.mode` asks for crane-kinematic compensation (3); 0 is off.
/// `super::simulate::validate` refuses the winch modes 1 and 2 and fractions.
pub fn enabled(c: &YokeCompensation) -> bool {
    c.mode >= 2.5
}

/// The yoke compensation of one run.
pub struct YokeCompensator {
    sensor: MotionSensor,
    /// The yoke's starting reach [m, base frame].
    home_reach: f64,
    /// The yoke's starting world height [m].
    home_height: f64,
}

impl YokeCompensator {
    /// A compensator holding the yoke where it is in `km` on the base in
    /// state `base`, its sensor's noise drawn from `stream`.
    pub fn new(c: &YokeCompensation, km: &KnuckleMechanism, base: &BaseState, stream: ModelStream) -> Self {
        let tip = km.mech.point(km.yoke.0, km.yoke.1);
        Self {
            sensor: MotionSensor::new(c.sensor_noise, c.sensor_lag, stream),
            home_reach: tip.x,
            home_height: base.point_to_world(tip).y,
        }
    }

    /// Valve commands [-1, 1] of the intermediate and outer jibs for the
    /// crane `km` on the base in state `base`, over a step `dt` [s].
    pub fn commands(
        &mut self,
        prm: &KnuckleParams,
        km: &KnuckleMechanism,
        base: &BaseState,
        dt: f64,
    ) -> [f64; 2] {
        let c = &prm.ahc;
        let tip = km.mech.point(km.yoke.0, km.yoke.1);
        let measured = self
            .sensor
            .sample(world_vertical_velocity(base, tip, Vec3::ZERO), dt);
        let rise = base.point_to_world(tip).y - self.home_height;
        // The returns are limited to RETURN_LIMIT: while the valves saturate
        // in a steep sea the errors grow, and an unlimited return would keep
        // the valves saturated after the sea has calmed (measured: Hs 2 m,
        // Tp 6 s drove the yoke to 3.5 m rms, three times the uncompensated
        // heave, with the returns unlimited).
        let back = |gain: f64, error: f64| (gain * error).clamp(-RETURN_LIMIT, RETURN_LIMIT);
        let v = [
            -back(c.reach_gain, tip.x - self.home_reach),
            -measured - back(c.tip_gain, rise),
        ];
        let joints = [km.jib_joints[1], km.jib_joints[2]];
        let cols = joints.map(|j| km.mech.joint_lever(j, km.yoke.0, km.yoke.1));
        let a = [[cols[0].x, cols[1].x], [cols[0].y, cols[1].y]];
        // |z x (p - C) - z x (p - D)| = |CD|; |z x (p - D)| = |D yoke|.
        let link = (cols[0] - cols[1]).length();
        let reach = cols[1].length();
        let w = damped_rates(a, link, reach, v, c.singular_sine);
        let subs = [&prm.intermediate, &prm.outer];
        let u = [0, 1].map(|i| {
            let lever = statics::element_jacobian(&km.mech, &km.cylinders[i + 1])[joints[i].0];
            valve_command(subs[i], lever * w[i])
        });
        scaled_together(u)
    }
}
