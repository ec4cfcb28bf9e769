//! The wire rope between the tip sheave and the payload: an elastic rope
//! that only pulls. Its stretch is the sheave-to-payload distance less the
//! rope paid out below the sheave; the whole length from the winch drum
//! (the part along boom and jib included) stretches under the tension, so
//! the stiffness is EA over that whole length. Damping: a rope of damping
//! ratio zeta on the payload's bounce, c = 2 zeta sqrt(k m) (assumption,
//! params). Slack (stretch <= 0, or a tension the damping would drive
//! negative): no force; the payload then falls freely on its Cardan slider.

use super::params::Rope;

/// Rope tension [N] (>= 0) at the sheave-to-payload distance `distance`
/// [m] and its rate `distance_rate` [m/s], with `payout` [m] unstretched
/// rope below the sheave paid out at `payout_rate` [m/s], for a payload of
/// `mass` [kg].
pub fn tension(
    rope: &Rope,
    mass: f64,
    distance: f64,
    distance_rate: f64,
    payout: f64,
    payout_rate: f64,
) -> f64 {
    let stretch = distance - payout;
    if stretch <= 0.0 {
        return 0.0;
    }
    let k = stiffness(rope, payout);
    let c = 2.0 * rope.damping_ratio * (k * mass).sqrt();
    (k * stretch + c * (distance_rate - payout_rate)).max(0.0)
}

/// Axial stiffness [N/m] of the rope with `payout` [m] below the sheave:
/// EA over the whole length from the drum.
pub fn stiffness(rope: &Rope, payout: f64) -> f64 {
    rope.axial_stiffness / (payout + rope.fixed_length).max(1e-3)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_rope_only_pulls() {
        let r = Rope::default();
        assert_eq!(tension(&r, 3000.0, 14.9, 0.0, 15.0, 0.0), 0.0);
        // Taut but shortening fast: the damping cannot push.
        assert_eq!(tension(&r, 3000.0, 15.001, -10.0, 15.0, 0.0), 0.0);
        // Static: k x with k = EA / (15 + 17) m.
        let t = tension(&r, 3000.0, 15.01, 0.0, 15.0, 0.0);
        assert!((t - 1.9e7 / 32.0 * 0.01).abs() < 1e-6 * t);
    }
}
