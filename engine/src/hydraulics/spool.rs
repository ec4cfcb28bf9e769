//! Main spool dynamics of the DCV: second order system from the spool
//! position reference to the normalised spool position, followed by the
//! spool limiter [-1, 1] (paper II eq. (1) and limiter; paper III eq. (17),
//! seed 000):
//!
//! `u_spool/u_ref = 1/(s^2/wn^2 + 2 zeta s/wn + 1)`.
//!
//! Integration: exact discretisation of the linear ODE for an input held
//! constant over the step (zero-order hold), stable and exact for any dt.

crate::parameters! {
    /// Second order spool dynamics (overall dynamics from control signal to
    /// controlled flow, identified for a Sauer-Danfoss PVG32).
    pub struct SpoolDynamics {
        /// Natural frequency w_n.
        natural_frequency: "rad/s" = 30.0, [1.0, 1000.0],
            "seed 000 paper II §5 / paper III Table 2 (5 Hz bandwidth)";
        /// Damping ratio zeta.
        damping_ratio: "-" = 0.8, [0.05, 5.0], "seed 000 paper II §5 / paper III Table 2";
    }
}

/// State of the main spool: normalised position (-) in [-1, 1] and its rate (1/s).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SpoolState {
    /// Normalised spool position u_spool, -, 0 = centre.
    pub position: f64,
    /// Rate of the normalised spool position, 1/s.
    pub velocity: f64,
}

/// Precomputed transition coefficients for one step size: the state error
/// `e = (position - u_ref, velocity)` maps as `e_new = Phi(dt) e` with
/// `Phi = exp(-sigma dt) (c I + s A')`, `A' = [[sigma, 1], [-wn^2, -sigma]]`,
/// `sigma = zeta wn` (the 2x2 matrix exponential in closed form).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SpoolStepCoefficients {
    /// Phi[0][0], -.
    pub a11: f64,
    /// Phi[0][1], s.
    pub a12: f64,
    /// Phi[1][0], 1/s.
    pub a21: f64,
    /// Phi[1][1], -.
    pub a22: f64,
}

impl SpoolStepCoefficients {
    /// Transition coefficients for step `dt` (s) and dynamics `p`.
    pub fn new(dt: f64, p: &SpoolDynamics) -> Self {
        let wn = p.natural_frequency;
        let sigma = p.damping_ratio * wn;
        // A'^2 = (sigma^2 - wn^2) I = q I.
        let q = sigma * sigma - wn * wn;
        let (c, s) = if q.abs() <= 1e-12 * wn * wn {
            (1.0, dt)
        } else if q > 0.0 {
            let r = q.sqrt();
            ((r * dt).cosh(), (r * dt).sinh() / r)
        } else {
            let wd = (-q).sqrt();
            ((wd * dt).cos(), (wd * dt).sin() / wd)
        };
        let e = (-sigma * dt).exp();
        Self {
            a11: e * (c + s * sigma),
            a12: e * s,
            a21: -e * s * wn * wn,
            a22: e * (c - s * sigma),
        }
    }
}

impl SpoolState {
    /// Advances the spool by `dt` (s) with the reference `u_ref` (-) held
    /// constant, then applies the limiter (see [`SpoolState::step_with`]).
    /// Computes the transition coefficients (one exp and one sin/cos); for a
    /// fixed step, precompute them once with [`SpoolStepCoefficients::new`].
    #[inline]
    pub fn step(&mut self, u_ref: f64, dt: f64, p: &SpoolDynamics) {
        self.step_with(u_ref, &SpoolStepCoefficients::new(dt, p));
    }

    /// Advances the spool with precomputed coefficients and applies the
    /// spool limiter of paper II (u_spool in [-1, 1], seed 000): at a limit
    /// the position is clamped and the velocity component pushing outward is
    /// zeroed.
    #[inline]
    pub fn step_with(&mut self, u_ref: f64, k: &SpoolStepCoefficients) {
        let e = self.position - u_ref;
        let v = self.velocity;
        self.position = u_ref + k.a11 * e + k.a12 * v;
        self.velocity = k.a21 * e + k.a22 * v;
        if self.position >= 1.0 {
            self.position = 1.0;
            self.velocity = self.velocity.min(0.0);
        } else if self.position <= -1.0 {
            self.position = -1.0;
            self.velocity = self.velocity.max(0.0);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn simulate(u_ref: f64, dt: f64, t_end: f64, p: &SpoolDynamics) -> (f64, f64, SpoolState) {
        let mut s = SpoolState::default();
        let k = SpoolStepCoefficients::new(dt, p);
        let n = (t_end / dt).round() as usize;
        let mut peak = 0.0f64;
        for _ in 0..n {
            s.step_with(u_ref, &k);
            peak = peak.max(s.position);
        }
        (peak, s.position, s)
    }

    #[test]
    fn step_response_settles_and_overshoot() {
        let p = SpoolDynamics::default();
        let (peak, end, s) = simulate(0.5, 1.0e-4, 2.0, &p);
        // Settling: envelope exp(-zeta wn t) = exp(-48) after 2 s.
        assert!((end - 0.5).abs() < 1e-12, "{end}");
        assert!(s.velocity.abs() < 1e-10);
        // Overshoot exp(-pi zeta/sqrt(1-zeta^2)) = 1.516 % for zeta = 0.8;
        // sampling at 1e-4 s near the flat peak costs < 1e-6 relative.
        let expect = (-std::f64::consts::PI * 0.8 / (1.0f64 - 0.8 * 0.8).sqrt()).exp();
        assert!((expect - 0.01516).abs() < 1e-5);
        let os = (peak - 0.5) / 0.5;
        assert!((os - expect).abs() < 1e-5, "overshoot {os} vs {expect}");
    }

    #[test]
    fn matches_analytic_step_response() {
        // Underdamped analytic response at t = 0.05 s (exact discretisation:
        // only rounding, 1e-12).
        let p = SpoolDynamics::default();
        let (wn, z) = (30.0f64, 0.8f64);
        let wd = wn * (1.0 - z * z).sqrt();
        let t = 0.05;
        let y = 1.0 - (-z * wn * t).exp() * ((wd * t).cos() + z * wn / wd * (wd * t).sin());
        let mut s = SpoolState::default();
        for _ in 0..50 {
            s.step(0.3, 1.0e-3, &p);
        }
        assert!((s.position - 0.3 * y).abs() < 1e-12, "{} {}", s.position, 0.3 * y);
    }

    #[test]
    fn dt_independence() {
        // Exact zero-order-hold discretisation: dt and dt/2 agree to rounding.
        let p = SpoolDynamics::default();
        let (_, a, sa) = simulate(0.7, 2.0e-3, 0.2, &p);
        let (_, b, sb) = simulate(0.7, 1.0e-3, 0.2, &p);
        assert!((a - b).abs() < 1e-12);
        assert!((sa.velocity - sb.velocity).abs() < 1e-10);
        // Even a huge step is stable and lands on the reference.
        let mut s = SpoolState::default();
        s.step(0.4, 10.0, &p);
        assert!((s.position - 0.4).abs() < 1e-12);
    }

    #[test]
    fn limiter_holds() {
        let p = SpoolDynamics {
            damping_ratio: 0.2,
            ..SpoolDynamics::default()
        };
        let mut s = SpoolState::default();
        let k = SpoolStepCoefficients::new(1.0e-3, &p);
        for _ in 0..3000 {
            s.step_with(1.0, &k);
            assert!(s.position.abs() <= 1.0);
        }
        assert_eq!(s.position, 1.0);
        for _ in 0..3000 {
            s.step_with(-3.0, &k);
            assert!(s.position.abs() <= 1.0);
        }
        assert_eq!(s.position, -1.0);
        assert_eq!(s.velocity, 0.0);
    }

    #[test]
    fn critically_and_over_damped_are_stable() {
        for &z in &[1.0, 2.0] {
            let p = SpoolDynamics {
                damping_ratio: z,
                ..SpoolDynamics::default()
            };
            let (peak, end, _) = simulate(0.5, 1.0e-3, 3.0, &p);
            // No overshoot for zeta >= 1 (1e-12 rounding).
            assert!(peak <= 0.5 + 1e-12);
            assert!((end - 0.5).abs() < 1e-6, "zeta {z}: {end}");
        }
    }
}
