//! Static equilibrium of a multibody held by two-point force elements
//! (cylinders) and joint springs (finite segments): the pose and the element
//! forces at which a crane rests, so a run can start without a start-up
//! transient.
//!
//! Principle of virtual work in joint coordinates q: at rest
//! `Q_g(q) + J(q)^T F - K (q - q_rest) = 0`, with `Q_g` the generalised
//! gravity forces, `J = dl/dq` the elements' length Jacobian, `F` their
//! forces (positive pushing apart) and `K` the joint springs. The elements'
//! lengths are prescribed, `l(q) = l_target`, and each element holds one
//! actuated joint (a joint without a spring). Solved by a fixed-point
//! iteration that is exact for the actuated joints (Newton on the lengths,
//! then the forces from the actuated rows) and a spring update for the
//! rest; it converges in a few sweeps when the springs are stiff against the
//! loads (the flexible cranes deflect by milliradians).

use super::mechanism::{BodyId, JointId, Mechanism};
use super::two_point::TwoPointElement;
use rapier3d_f64::na;

/// Generalised gravity forces [N m or N] on every joint at the current pose.
pub fn gravity_forces(mech: &Mechanism) -> Vec<f64> {
    let g = mech.gravity();
    let mut q = vec![0.0; mech.num_joints()];
    for b in 1..mech.num_bodies() {
        let body = BodyId(b);
        let spec = mech.body_spec(body);
        let f = g * spec.mass;
        for j in mech.supporting_joints(body) {
            q[j.0] += f.dot(mech.joint_lever(j, body, spec.com));
        }
    }
    q
}

/// Length Jacobian `dl/dq_j` [m/rad or m/m] of a two-point element for every
/// joint at the current pose.
pub fn element_jacobian(mech: &Mechanism, e: &TwoPointElement) -> Vec<f64> {
    let kin = e.kinematics(mech);
    let mut jac = vec![0.0; mech.num_joints()];
    for j in mech.supporting_joints(e.body_b) {
        jac[j.0] += kin.direction.dot(mech.joint_lever(j, e.body_b, e.local_b));
    }
    for j in mech.supporting_joints(e.body_a) {
        jac[j.0] -= kin.direction.dot(mech.joint_lever(j, e.body_a, e.local_a));
    }
    jac
}

/// Puts `mech` at rest in static equilibrium with element `i` at length
/// `lengths[i]` [m], holding joint `actuated[i]`; returns the element forces
/// [N] (positive pushing apart). Joints neither actuated nor sprung keep
/// their coordinate. Errors (one line) when the lengths cannot be reached or
/// the iteration does not settle.
pub fn settle(
    mech: &mut Mechanism,
    elements: &[TwoPointElement],
    lengths: &[f64],
    actuated: &[JointId],
) -> Result<Vec<f64>, String> {
    let n = elements.len();
    assert!(
        lengths.len() == n && actuated.len() == n,
        "one length and one joint per element"
    );
    let nj = mech.num_joints();
    let mut q: Vec<f64> = (0..nj).map(|j| mech.joint_angle(JointId(j))).collect();
    let mut forces = vec![0.0; n];
    for _sweep in 0..50 {
        // Lengths: Newton on the actuated joints (the lengths' Jacobian in
        // those joints is square).
        for _ in 0..20 {
            let mut a = vec![vec![0.0; n]; n];
            let mut r = vec![0.0; n];
            for (i, e) in elements.iter().enumerate() {
                let jac = element_jacobian(mech, e);
                for (k, aj) in actuated.iter().enumerate() {
                    a[i][k] = jac[aj.0];
                }
                r[i] = lengths[i] - e.kinematics(mech).length;
            }
            if r.iter().all(|x| x.abs() < 1e-12) {
                break;
            }
            if !solve_dynamic(&mut a, &mut r) {
                return Err(
                    "the element lengths do not determine the actuated joints (singular Jacobian)".into(),
                );
            }
            for (k, aj) in actuated.iter().enumerate() {
                q[aj.0] += r[k];
            }
            set_all(mech, &q);
        }
        let unreached = elements
            .iter()
            .zip(lengths)
            .map(|(e, l)| (e.kinematics(mech).length - l).abs())
            .fold(0.0, f64::max);
        if unreached.is_nan() || unreached >= 1e-9 {
            return Err(format!(
                "an element length cannot be reached (off by {unreached:.3e} m): outside the mechanism's reach"
            ));
        }
        // Forces: the actuated rows of the equilibrium, J_a^T F = -Q_a.
        let qg = gravity_forces(mech);
        let jacs: Vec<Vec<f64>> = elements.iter().map(|e| element_jacobian(mech, e)).collect();
        let mut a = vec![vec![0.0; n]; n];
        let mut b = vec![0.0; n];
        for (k, aj) in actuated.iter().enumerate() {
            for i in 0..n {
                a[k][i] = jacs[i][aj.0];
            }
            b[k] = -qg[aj.0];
        }
        if !solve_dynamic(&mut a, &mut b) {
            return Err("the elements cannot hold the actuated joints (singular Jacobian)".into());
        }
        forces.copy_from_slice(&b);
        // Springs: k (q - rest) = Q_g + J^T F on every sprung joint.
        let mut change: f64 = 0.0;
        for j in 0..nj {
            let (k, rest) = mech.joint_spring(JointId(j));
            if k <= 0.0 || actuated.iter().any(|a| a.0 == j) {
                continue;
            }
            let load = qg[j] + (0..n).map(|i| jacs[i][j] * forces[i]).sum::<f64>();
            let new = rest + load / k;
            change = change.max((new - q[j]).abs());
            q[j] = new;
        }
        set_all(mech, &q);
        if change < 1e-13 {
            return Ok(forces);
        }
    }
    Err("the static equilibrium did not settle in 50 sweeps (springs too soft for the loads)".into())
}

/// Solves the square system `a x = b` in place of `b`; false if singular.
fn solve_dynamic(a: &mut [Vec<f64>], b: &mut [f64]) -> bool {
    let n = b.len();
    if n == 0 {
        return true;
    }
    let m = na::DMatrix::from_fn(n, n, |i, k| a[i][k]);
    match m.lu().solve(&na::DVector::from_column_slice(b)) {
        Some(x) if x.iter().all(|v| v.is_finite()) => {
            b.copy_from_slice(x.as_slice());
            true
        }
        _ => false,
    }
}

fn set_all(mech: &mut Mechanism, q: &[f64]) {
    let all: Vec<(JointId, f64)> = q.iter().enumerate().map(|(j, &v)| (JointId(j), v)).collect();
    mech.set_joint_positions(&all);
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mechanics::{BodySpec, JointSpec, MechanismBuilder, Vec3};

    /// A 100 kg point mass at 2 m on a hinge, held by an element from
    /// (0, -1) to the boom at 1 m: the element force balances the moment.
    #[test]
    fn hinged_boom_held_by_an_element() {
        let mut b = MechanismBuilder::new(Vec3::new(0.0, -9.81, 0.0), 1e-3);
        let boom = b.body(BodySpec {
            name: "boom".into(),
            mass: 100.0,
            com: Vec3::new(2.0, 0.0, 0.0),
            inertia: Vec3::splat(1e-3),
        });
        let j = b.joint(JointSpec::hinge(
            BodyId::GROUND,
            boom,
            Vec3::ZERO,
            Vec3::ZERO,
            Vec3::Z,
        ));
        let mut m = b.build();
        let e = TwoPointElement {
            body_a: BodyId::GROUND,
            local_a: Vec3::new(0.0, -1.0, 0.0),
            body_b: boom,
            local_b: Vec3::new(1.0, 0.0, 0.0),
        };
        // Length sqrt(2) puts the boom horizontal.
        let f = settle(&mut m, &[e], &[2f64.sqrt()], &[j]).unwrap();
        assert!(m.joint_angle(j).abs() < 1e-9);
        // Moment balance: F sin(45 deg) * 1 m = m g 2 m.
        let expected = 100.0 * 9.81 * 2.0 / (0.5f64.sqrt());
        assert!(
            (f[0] - expected).abs() < 1e-6 * expected,
            "{} vs {expected}",
            f[0]
        );
    }

    /// A sprung joint deflects by torque / stiffness.
    #[test]
    fn sprung_cantilever_deflects_by_torque_over_stiffness() {
        let mut b = MechanismBuilder::new(Vec3::new(0.0, -9.81, 0.0), 1e-3);
        let arm = b.body(BodySpec {
            name: "arm".into(),
            mass: 50.0,
            com: Vec3::new(1.5, 0.0, 0.0),
            inertia: Vec3::splat(1e-3),
        });
        let mut spec = JointSpec::hinge(BodyId::GROUND, arm, Vec3::ZERO, Vec3::ZERO, Vec3::Z);
        spec.stiffness = 1e7;
        let j = b.joint(spec);
        let mut m = b.build();
        settle(&mut m, &[], &[], &[]).unwrap();
        let theta = m.joint_angle(j);
        // k theta = -m g L cos(theta) (gravity turns the arm down).
        let expected = -50.0 * 9.81 * 1.5 * theta.cos() / 1e7;
        assert!((theta - expected).abs() < 1e-12, "{theta} vs {expected}");
    }
}
