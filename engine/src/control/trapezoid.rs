//! Trapezoidal velocity references (seed 000 paper III eq. 3).
//!
//! A move of stroke change `ds` over `duration` with ramps of `ramp` seconds
//! has the peak velocity v_max = ds / (duration - ramp) (paper III eq. 3);
//! the position reference is the integral of the velocity (paper III §3.3).

/// One move of the duty cycle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Move {
    /// Start time [s].
    pub start: f64,
    /// Stroke change [m] (negative: retracting).
    pub distance: f64,
    /// Duration including both ramps [s].
    pub duration: f64,
    /// Ramp time at each end [s] (<= duration / 2).
    pub ramp: f64,
}

impl Move {
    /// Peak velocity [m/s] (paper III eq. 3).
    pub fn peak_velocity(&self) -> f64 {
        self.distance / (self.duration - self.ramp)
    }

    /// End time [s].
    pub fn end(&self) -> f64 {
        self.start + self.duration
    }

    /// Velocity reference at time `t` [m/s].
    pub fn velocity(&self, t: f64) -> f64 {
        let tau = t - self.start;
        if tau <= 0.0 || tau >= self.duration {
            return 0.0;
        }
        let v = self.peak_velocity();
        if tau < self.ramp {
            v * tau / self.ramp
        } else if tau > self.duration - self.ramp {
            v * (self.duration - tau) / self.ramp
        } else {
            v
        }
    }

    /// Displacement since the start of the move at time `t` [m] (exact integral of [`Self::velocity`]).
    pub fn displacement(&self, t: f64) -> f64 {
        let tau = (t - self.start).clamp(0.0, self.duration);
        let (v, r, d) = (self.peak_velocity(), self.ramp, self.duration);
        if tau < r {
            0.5 * v * tau * tau / r
        } else if tau <= d - r {
            0.5 * v * r + v * (tau - r)
        } else {
            let rem = d - tau;
            self.distance - 0.5 * v * rem * rem / r
        }
    }
}

/// A sequence of moves from an initial position.
#[derive(Clone, Debug, PartialEq)]
pub struct TrapezoidalProfile {
    /// Position at t = 0 [m].
    pub initial: f64,
    /// Moves in time order, not overlapping.
    pub moves: Vec<Move>,
}

impl TrapezoidalProfile {
    /// Velocity reference [m/s].
    pub fn velocity(&self, t: f64) -> f64 {
        self.moves.iter().map(|m| m.velocity(t)).sum()
    }

    /// Position reference [m].
    pub fn position(&self, t: f64) -> f64 {
        self.initial + self.moves.iter().map(|m| m.displacement(t)).sum::<f64>()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn displacement_integrates_velocity() {
        let m = Move {
            start: 1.0,
            distance: 0.8,
            duration: 8.0,
            ramp: 1.0,
        };
        assert!((m.peak_velocity() - 0.8 / 7.0).abs() < 1e-15);
        let dt = 1e-4;
        let mut s = 0.0;
        let mut t = 0.0;
        while t < 10.0 {
            s += 0.5 * (m.velocity(t) + m.velocity(t + dt)) * dt;
            t += dt;
            assert!((s - m.displacement(t)).abs() < 1e-7, "t={t}");
        }
        assert!((m.displacement(20.0) - 0.8).abs() < 1e-15);
    }
}
