//! Measurement model: what the sensors of x, p1, p2, p3 report — a common
//! first-order lag (time constant `sensors.lag`) and an offset per sensor.
//! With the defaults (no lag, no offsets) they report the true values.

use super::params::Sensors;

/// Lagged sensor states.
#[derive(Clone, Copy, Debug)]
pub struct SensorModel {
    state: [f64; 4],
    lag: f64,
}

impl SensorModel {
    /// Starts at the true values `y0` = [x, p1, p2, p3] (the sensor is settled).
    pub fn new(prm: &Sensors, y0: [f64; 4]) -> Self {
        Self {
            state: y0,
            lag: prm.lag,
        }
    }

    /// Advances the lag by `dt` [s] towards the true values `y` (exact for
    /// piecewise-constant input).
    #[inline]
    pub fn update(&mut self, y: [f64; 4], dt: f64) {
        if self.lag <= 0.0 {
            self.state = y;
            return;
        }
        let a = 1.0 - (-dt / self.lag).exp();
        for (s, v) in self.state.iter_mut().zip(y) {
            *s += a * (v - *s);
        }
    }

    /// The readings [x, p1, p2, p3] including the offsets.
    pub fn readings(&self, prm: &Sensors) -> [f64; 4] {
        let o = [prm.x_offset, prm.p1_offset, prm.p2_offset, prm.p3_offset];
        std::array::from_fn(|i| self.state[i] + o[i])
    }
}
