//! Tracking error of a position against its reference: rms, max and final.

/// Accumulates e = reference - actual over a cycle.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct TrackingError {
    sum_sq: f64,
    duration: f64,
    /// Largest |e| seen [m].
    pub max_abs: f64,
    /// Last e [m].
    pub last: f64,
}

impl TrackingError {
    /// Adds one sample of error `e` [m] held for `dt` [s].
    #[inline]
    pub fn add(&mut self, e: f64, dt: f64) {
        self.sum_sq += e * e * dt;
        self.duration += dt;
        self.max_abs = self.max_abs.max(e.abs());
        self.last = e;
    }

    /// Root mean square error [m].
    pub fn rms(&self) -> f64 {
        if self.duration > 0.0 {
            (self.sum_sq / self.duration).sqrt()
        } else {
            0.0
        }
    }
}
