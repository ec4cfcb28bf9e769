//! Crane-kinematic heave compensation (seed 001 §4.3, `ahc.mode = 3`): the
//! boom and jib cylinders move the tip sheave against the vessel's heave,
//! so the sheave, and the payload under it, stay still in the world. The
//! joint rates come from the D-H Jacobian of §4.3, computed in the model at
//! the crane's measured joint angles every step (the seed computed it
//! outside its model in MATLAB and used a constant matrix, §6), inverted as
//! theta_dot = J^-1 V (§4.3) with damped least squares near the singular
//! stretched or folded jib; the cylinder rates follow from the cylinder
//! triangles of [`super::geometry`] and the valve commands from the
//! pressure-compensated DCVs' rated flows (the compensator holds the
//! metering edge at p0, so flow is proportional to the command).
//!
//! In the slewing platform's frame the boom and jib move in the D-H x-z
//! plane (`geometry`): the planar Jacobian is the x and z rows and the
//! theta2, theta3 columns of the seed's 0J(theta) at theta1 = 0. The slew
//! column, reach (-s1, c1, 0), is orthogonal to that plane, so the 3 x 3
//! inverse splits exactly into the planar 2 x 2 and theta1_dot =
//! v_across / reach ([`slew_rate`]): anti-sway in both horizontal
//! directions (seed 001 §8, "extend the control from 1 DOF to 2 DOF").

use super::geometry::{
    dh_jacobian, BOOM_CYLINDER_BASE, BOOM_CYLINDER_EYE, JIB_CYLINDER_BASE, JIB_CYLINDER_EYE,
};
use super::params::{Compensation, Geometry, Slew};
use crate::knuckle::params::PcSubsystem;
use crate::tip_compensation::{damped_rates, scaled_together, valve_command};

/// Joint rates [rad/s] (theta2, theta3) that move the tip at `v` =
/// (outward, up) [m/s] in the crane's plane: theta_dot = J^-1 V (seed 001
/// §4.3) with the planar D-H Jacobian, whose determinant is
/// L2 L3 sin(theta3): singular with the jib stretched along or folded onto
/// the boom, and damped within |sin theta3| < `sine_limit`
/// ([`damped_rates`]).
pub fn joint_rates(g: &Geometry, theta2: f64, theta3: f64, v: [f64; 2], sine_limit: f64) -> [f64; 2] {
    let j = dh_jacobian(g, [0.0, theta2, theta3]);
    let a = [[j[0][1], j[0][2]], [j[2][1], j[2][2]]];
    damped_rates(a, g.boom_length, g.jib_length, v, sine_limit)
}

/// Slew rate [rad/s] that moves the tip at `v_across` [m/s] across the
/// crane's plane at `reach` [m] from the slew axis: the slew column of the
/// D-H Jacobian of §4.3 has length `reach`, so theta1_dot = v / reach; the
/// tip over the axis (reach -> 0) cannot move across, and the inverse is
/// damped there as v r / (r^2 + eps^2) with eps = `damping_reach` [m].
pub fn slew_rate(v_across: f64, reach: f64, damping_reach: f64) -> f64 {
    v_across * reach / (reach * reach + damping_reach * damping_reach)
}

/// d(length)/d(angle) [m/rad] of the boom cylinder at `theta2` and of the
/// jib cylinder at `theta3`: the derivatives of
/// [`super::geometry::boom_cylinder_length`] (L = |e(theta) - b|, dL =
/// (e - b).e' / L) and [`super::geometry::jib_cylinder_length`] (law of
/// cosines, dL = a b sin(gamma) / L).
pub fn cylinder_levers(theta2: f64, theta3: f64) -> [f64; 2] {
    let [bx, by] = BOOM_CYLINDER_BASE;
    let (s, c) = theta2.sin_cos();
    let (ex, ey) = (BOOM_CYLINDER_EYE * c - bx, BOOM_CYLINDER_EYE * s - by);
    let boom = (ex * (-BOOM_CYLINDER_EYE * s) + ey * (BOOM_CYLINDER_EYE * c)) / ex.hypot(ey);
    let (a, b) = (JIB_CYLINDER_BASE, JIB_CYLINDER_EYE);
    let gamma = std::f64::consts::PI + theta3;
    let jib = a * b * gamma.sin() / (a * a + b * b - 2.0 * a * b * gamma.cos()).sqrt();
    [boom, jib]
}

/// The tip controller of crane-kinematic compensation and anti-sway: the
/// tip's velocity set point (base frame, in the crane's plane) is, for
/// heave compensation, the measured vessel heave rate at the sheave
/// reversed plus a return of the sheave to its starting height
/// (`ahc.tip_gain`; without heave compensation the base-frame height is
/// returned instead; for roll and pitch of a few degrees the base's vertical
/// is the world's within cos 5 deg = 0.996); for anti-sway (seed 001 §5),
/// an outward rate `ahc.anti_sway` times the payload's in-plane offset from
/// the sheave: with the pivot moving at x_p' = k L theta the pendulum's
/// equation L theta'' = -g theta - x_p'' becomes L theta'' + k L theta' +
/// g theta = 0, damped with zeta = k / (2 sqrt(g / L)); and a slow return
/// to the starting reach (`ahc.reach_gain`). Across the plane the same law
/// turns the slew toward the payload's offset across it, and the same slow
/// return brings the slew back to its starting angle.
#[derive(Clone, Copy, Debug)]
pub struct TipController {
    /// Sheave's starting reach (from the slew axis) and height in the base frame [m].
    pub home: [f64; 2],
    /// Starting slew angle [rad].
    pub home_slew: f64,
}

impl TipController {
    /// Valve commands (boom, jib) for the sheave's state `tip` and the
    /// joint angles `theta` [rad]; `heave` false leaves the height alone
    /// (anti-sway only).
    pub fn commands(
        &self,
        c: &Compensation,
        g: &Geometry,
        subs: [&PcSubsystem; 2],
        tip: &TipState,
        heave: bool,
        theta: [f64; 2],
    ) -> [f64; 2] {
        let up = if heave {
            -tip.heave_rate - c.tip_gain * tip.rise
        } else {
            -c.tip_gain * tip.lift
        };
        let v = [
            c.anti_sway * tip.sway - c.reach_gain * (tip.reach - self.home[0]),
            up,
        ];
        let w = joint_rates(g, theta[0], theta[1], v, c.singular_sine);
        let lever = cylinder_levers(theta[0], theta[1]);
        scaled_together([0, 1].map(|i| valve_command(subs[i], lever[i] * w[i])))
    }

    /// Slew valve command [-1, 1] for anti-sway across the crane's plane:
    /// the tip's tangential set point `ahc.anti_sway` times the payload's
    /// offset across the plane, less the return `ahc.reach_gain` of the
    /// slew angle's arc; through [`slew_rate`] (damped within
    /// `ahc.singular_sine` x L3 of the axis) and the slew DCV's rated flow.
    pub fn slew_command(&self, c: &Compensation, g: &Geometry, slew: &Slew, tip: &TipState) -> f64 {
        let arc = (tip.slew_angle - self.home_slew) * tip.reach;
        let v = c.anti_sway * tip.sway_across - c.reach_gain * arc;
        let rate = slew_rate(v, tip.reach, c.singular_sine * g.jib_length);
        super::slew::valve_command(slew, rate).clamp(-1.0, 1.0)
    }
}

/// What the tip controller measures.
#[derive(Clone, Copy, Debug)]
pub struct TipState {
    /// The motion sensor's vessel heave rate at the sheave [m/s].
    pub heave_rate: f64,
    /// The sheave's world height above its start [m].
    pub rise: f64,
    /// The sheave's base-frame height above its start [m] (held with
    /// anti-sway alone).
    pub lift: f64,
    /// The payload's offset from the sheave along the crane's plane's
    /// horizontal, outward positive [m].
    pub sway: f64,
    /// The payload's offset from the sheave across the crane's plane, in
    /// the slew's positive (tangential) direction [m].
    pub sway_across: f64,
    /// The sheave's horizontal distance from the slew axis [m].
    pub reach: f64,
    /// The slew angle theta1 [rad].
    pub slew_angle: f64,
}

#[cfg(test)]
mod tests {
    use super::super::geometry::{boom_cylinder_length, dh_tip, jib_cylinder_length};
    use super::*;

    /// Away from the singularity the joint rates reproduce the demanded tip
    /// velocity through the Jacobian (the inverse is exact: 1e-12 relative).
    #[test]
    fn the_joint_rates_move_the_tip_as_demanded() {
        let g = Geometry::default();
        for (t2, t3) in [(0.7, -1.2), (0.2, -2.0), (1.3, -0.9)] {
            let v = [0.1, -0.4];
            let w = joint_rates(&g, t2, t3, v, 0.1);
            let h = 1e-6;
            let a = dh_tip(&g, [0.0, t2 + w[0] * h, t3 + w[1] * h]);
            let b = dh_tip(&g, [0.0, t2 - w[0] * h, t3 - w[1] * h]);
            for (k, i) in [(0, 0), (1, 2)] {
                let moved = (a[i] - b[i]) / (2.0 * h);
                assert!((moved - v[k]).abs() < 1e-6, "{t2} {t3}: {moved} against {}", v[k]);
            }
        }
    }

    /// At the singular stretched jib (theta3 = 0) the rates stay bounded and
    /// still move the tip up where it can move (the tangential direction).
    #[test]
    fn the_singular_posture_gives_bounded_rates() {
        let g = Geometry::default();
        let w = joint_rates(&g, 0.0, 0.0, [1.0, 1.0], 0.1);
        assert!(w.iter().all(|x| x.is_finite() && x.abs() < 1.0), "{w:?}");
        // The stretched arm along x can only move the tip vertically.
        let j = dh_jacobian(&g, [0.0, 0.0, 0.0]);
        let up = j[2][1] * w[0] + j[2][2] * w[1];
        assert!(up > 0.5, "tip rises at {up} m/s for 1 m/s demanded");
    }

    /// The levers are the derivatives of the cylinder lengths (central
    /// differences, O(h^2) ~ 1e-10).
    #[test]
    fn the_levers_are_the_derivatives_of_the_cylinder_lengths() {
        for (t2, t3) in [(0.7, -1.22), (0.0, -2.0), (1.4, -0.9)] {
            let h = 1e-5;
            let lever = cylinder_levers(t2, t3);
            let boom = (boom_cylinder_length(t2 + h) - boom_cylinder_length(t2 - h)) / (2.0 * h);
            let jib = (jib_cylinder_length(t3 + h) - jib_cylinder_length(t3 - h)) / (2.0 * h);
            assert!(
                (lever[0] - boom).abs() < 1e-8 && (lever[1] - jib).abs() < 1e-8,
                "{lever:?} {boom} {jib}"
            );
        }
    }
}
