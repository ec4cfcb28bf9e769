//! PI position feedback (seed 000 paper III §3.3, Fig. 8): u_FB = Kp e + Ki ∫e dt.

/// A PI controller with its integrator state.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PiController {
    /// Proportional gain [1/m].
    pub kp: f64,
    /// Integral gain [1/(m s)].
    pub ki: f64,
    /// Integral of the error [m s].
    pub integral: f64,
}

impl PiController {
    /// Output for error `e` [m] after advancing the integrator by `dt` [s].
    pub fn update(&mut self, e: f64, dt: f64) -> f64 {
        self.integral += e * dt;
        self.kp * e + self.ki * self.integral
    }
}
