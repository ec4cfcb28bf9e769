//! What the crane-kinematic heave compensation of both cranes on the vessel
//! shares (issue 10 items 4c and 7; seed 001 §4.3): a two-joint planar
//! Jacobian inverted with damping near its singularity, the
//! pressure-compensated valve commands of the joint rates, the vessel's
//! vertical velocity carried to a point of the hull, and the motion
//! sensor's own random stream. The seed's crane (`ahc`) builds its
//! Jacobian from the D-H model (`ahc::kinematic`); the knuckle crane from
//! the multibody's pose (`knuckle::compensation`).

use crate::knuckle::params::PcSubsystem;
use engine::hydraulics::overlap_compensated_command;
use engine::mechanics::{BaseState, Vec3};
use engine::sim::{ModelStream, RunOptions};

/// Key mixed into the scenario seed for the motion sensor's noise, so the
/// noise is a stream of its own beside the sea state's ("SENSOR" in ASCII).
const SENSOR_STREAM_KEY: u64 = 0x5345_4e53_4f52;

/// The motion sensor's random stream of the cycle of `opts` ((0, 0) outside
/// a batch): independent of the sea's, the same for any `--jobs` or
/// `--shard`.
pub fn sensor_stream(opts: &RunOptions) -> ModelStream {
    let (seed, cycle) = opts.random_stream.unwrap_or((0, 0));
    ModelStream::new(seed ^ SENSOR_STREAM_KEY, cycle)
}

/// The world vertical velocity [m/s] of the base point `p` [m, base frame]
/// moving at `v` [m/s] relative to the base: v_base + w x R p + R v.
pub fn world_vertical_velocity(b: &BaseState, p: Vec3, v: Vec3) -> f64 {
    (b.velocity + b.angular_velocity.cross(b.rotation.mul_vec3(p)) + b.rotation.mul_vec3(v)).y
}

/// Joint rates [rad/s] that move the tip at `v` = (outward, up) [m/s] for
/// the planar Jacobian `a` (rows x and y of the tip's velocity, columns
/// the two joints, [m/rad]): theta_dot = J^-1 V (seed 001 §4.3).
///
/// With the second joint at distance `reach` [m] from the tip and `link`
/// [m] between the joints, det J = link reach sin(phi), phi the angle
/// between the link and the member beyond the second joint: singular with
/// that member stretched along or folded onto the link. Where |sin phi|
/// falls below `sine_limit`, the inverse becomes the damped least-squares
/// J^T (J J^T + lambda^2 I)^-1 with lambda^2 growing to
/// (reach sine_limit)^2 at the singularity (Nakamura & Hanafusa's scheme),
/// so the rates stay bounded and the tip follows V as closely as the
/// posture allows.
pub fn damped_rates(a: [[f64; 2]; 2], link: f64, reach: f64, v: [f64; 2], sine_limit: f64) -> [f64; 2] {
    let det_j = a[0][0] * a[1][1] - a[0][1] * a[1][0];
    let s = (det_j / (link * reach).max(1e-300)).abs();
    let lambda2 = if s < sine_limit {
        let scale = reach * sine_limit;
        scale * scale * (1.0 - (s / sine_limit).powi(2))
    } else {
        0.0
    };
    // (J J^T + lambda^2 I) w = v, theta_dot = J^T w.
    let m = [
        [
            a[0][0] * a[0][0] + a[0][1] * a[0][1] + lambda2,
            a[0][0] * a[1][0] + a[0][1] * a[1][1],
        ],
        [
            a[1][0] * a[0][0] + a[1][1] * a[0][1],
            a[1][0] * a[1][0] + a[1][1] * a[1][1] + lambda2,
        ],
    ];
    let det = m[0][0] * m[1][1] - m[0][1] * m[1][0];
    if det.abs() < 1e-300 {
        return [0.0, 0.0];
    }
    let w = [
        (m[1][1] * v[0] - m[0][1] * v[1]) / det,
        (m[0][0] * v[1] - m[1][0] * v[0]) / det,
    ];
    [a[0][0] * w[0] + a[1][0] * w[1], a[0][1] * w[0] + a[1][1] * w[1]]
}

/// DCV command that moves the cylinder of `sub` at `rate` [m/s] (positive
/// extending), not yet limited to [-1, 1] ([`scaled_together`]): the
/// pressure-compensated edge passes o C_v sqrt(p0) at the opening o
/// (`engine::hydraulics::dcv_flows`), into the piston side through P-B when
/// extending and the rod side through P-A when retracting; the opening law
/// `edge_openings` (paper II eq. 2, 4) is inverted with paper V §4's
/// dead-band compensation (`overlap_compensated_command`, as
/// `knuckle::drive`'s). With zero overlaps (the `ahc` derrick valves)
/// u = o.
pub fn valve_command(sub: &PcSubsystem, rate: f64) -> f64 {
    let (c, v) = (&sub.cylinder, &sub.dcv);
    let (opening, overlap) = if rate >= 0.0 {
        (rate * c.piston_area() / (v.cv_pb * v.p0.sqrt()), v.ol_pb)
    } else {
        (rate * c.rod_side_area() / (v.cv_pa * v.p0.sqrt()), -v.ol_pa)
    };
    overlap_compensated_command(opening, overlap)
}

/// Both valve commands within [-1, 1]: a saturated valve would break the
/// ratio of the joint rates and move the tip off the demanded direction (a
/// luffing motion that lifts the tip), so both are scaled back together.
pub fn scaled_together(u: [f64; 2]) -> [f64; 2] {
    let largest = u[0].abs().max(u[1].abs());
    if largest > 1.0 {
        u.map(|x| x / largest)
    } else {
        u
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A two-link arm (link 3 m, reach 2 m) at a bend of 60 deg: the
    /// undamped inverse is exact (J theta_dot = V to 1e-12).
    #[test]
    fn away_from_the_singularity_the_inverse_is_exact() {
        let (l, r, phi) = (3.0f64, 2.0f64, 1.0f64);
        // Joint 1 at the origin with the link along x; joint 2 at (l, 0);
        // the tip at (l + r cos phi, r sin phi). Columns z x (tip - joint).
        let tip = [l + r * phi.cos(), r * phi.sin()];
        let a = [[-tip[1], -tip[1]], [tip[0], tip[0] - l]];
        let v = [0.3, -0.7];
        let w = damped_rates(a, l, r, v, 0.1);
        for k in 0..2 {
            let got = a[k][0] * w[0] + a[k][1] * w[1];
            assert!((got - v[k]).abs() < 1e-12, "{k}: {got} against {}", v[k]);
        }
    }

    /// The command inverts the opening law: the edge opened by it passes
    /// the demanded flow (to 1e-12), with the knuckle's 10 % overlaps and
    /// with none (u = o); and it passes through zero continuously.
    #[test]
    fn the_valve_command_inverts_the_opening_law() {
        use engine::hydraulics::dcv::edge_openings;
        for sub in [
            PcSubsystem::default(),
            crate::ahc::params::AhcParams::default().boom,
        ] {
            let (c, v) = (&sub.cylinder, &sub.dcv);
            for rate in [0.02, -0.015, 0.001] {
                let u = valve_command(&sub, rate);
                let o = edge_openings(u, v);
                let q = if rate > 0.0 {
                    o.pb * v.cv_pb * v.p0.sqrt() / c.piston_area()
                } else {
                    -o.pa * v.cv_pa * v.p0.sqrt() / c.rod_side_area()
                };
                assert!((q - rate).abs() < 1e-12 * rate.abs().max(1e-3), "{rate}: {q}");
            }
            assert!(valve_command(&sub, 1e-9).abs() < 1e-3);
        }
    }

    #[test]
    fn commands_beyond_the_valve_are_scaled_back_together() {
        assert_eq!(scaled_together([2.0, -1.0]), [1.0, -0.5]);
        assert_eq!(scaled_together([0.5, -0.25]), [0.5, -0.25]);
    }
}
