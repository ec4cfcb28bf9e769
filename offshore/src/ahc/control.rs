//! Heave compensation by primary winch control (seed 001 §4.1): the winch's
//! rope-speed set point is the joystick's (here zero) plus the measured
//! vertical velocity of the tip sheave, so the rope pays out as fast as the
//! sheave rises and the payload keeps its height; a PI on the rope-speed
//! error (seed 001 §4.1, u = Kp e + Ki int e) corrects what the valve's
//! feedforward misses. The rope speed comes from the drum's encoder; the
//! sheave's velocity from the motion reference unit, with white noise and a
//! first-order lag ([`MotionSensor`]).

use super::params::Compensation;
use engine::sim::ModelStream;

/// Selected compensation (`ahc.mode`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Mode {
    /// Winch braked: the payload rides the crane tip.
    Off,
    /// Primary winch control (seed 001 §4.1).
    PrimaryWinch,
    /// Secondary-side winch control (seed 001 §4.2, `super::secondary`).
    SecondaryWinch,
    /// Crane-kinematic compensation (seed 001 §4.3, `super::kinematic`),
    /// the winch braked.
    CraneKinematic,
}

impl Mode {
    /// The mode of `ahc.mode` (0 off, 1 primary winch, 2 secondary winch,
    /// 3 crane-kinematic; `super::validate` refuses fractions).
    pub fn of(c: &Compensation) -> Self {
        match c.mode.round() as i64 {
            i64::MIN..=0 => Mode::Off,
            1 => Mode::PrimaryWinch,
            2 => Mode::SecondaryWinch,
            _ => Mode::CraneKinematic,
        }
    }
}

/// The motion sensor: readings every [`SENSOR_INTERVAL`] of the true
/// vertical velocity plus white noise of standard deviation `noise`, held
/// between readings, through a first-order lag `lag` (backward Euler, the
/// reading itself at lag 0).
pub struct MotionSensor {
    noise: f64,
    lag: f64,
    stream: ModelStream,
    /// Time to the next reading [s].
    next_reading: f64,
    /// The last reading, held between readings [m/s].
    reading: f64,
    /// The sensor's output [m/s].
    pub output: f64,
}

/// Interval of the motion sensor's readings [s] (assumption: an MRU's
/// 100 Hz output). The noise is drawn once per reading and held, so its
/// effect does not depend on the simulation step.
pub const SENSOR_INTERVAL: f64 = 0.01;

impl MotionSensor {
    /// A sensor of white noise `noise` [m/s] (standard deviation per
    /// reading) and lag `lag` [s], drawing its noise from `stream`.
    pub fn new(noise: f64, lag: f64, stream: ModelStream) -> Self {
        Self {
            noise,
            lag,
            stream,
            next_reading: 0.0,
            reading: 0.0,
            output: 0.0,
        }
    }

    /// A standard normal number (Box-Muller from the stream's uniforms).
    fn normal(&mut self) -> f64 {
        let u1 = 1.0 - self.stream.uniform();
        let u2 = self.stream.uniform();
        (-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos()
    }

    /// Samples the true velocity `v` [m/s] over a step `dt` [s]; returns the output.
    pub fn sample(&mut self, v: f64, dt: f64) -> f64 {
        if self.next_reading <= 1e-12 {
            self.reading = if self.noise > 0.0 {
                v + self.noise * self.normal()
            } else {
                v
            };
            self.next_reading += SENSOR_INTERVAL;
        }
        self.next_reading -= dt;
        self.output += dt / (self.lag + dt) * (self.reading - self.output);
        self.output
    }
}

/// The PI rope-speed controller with the valve feedforward.
#[derive(Clone, Copy, Debug, Default)]
pub struct WinchController {
    integral: f64,
}

impl WinchController {
    /// Valve command [-1, 1] (positive hoists) for the set point `payout_ref`
    /// and the measured `payout_rate` [m/s, positive paying out].
    pub fn command(&mut self, c: &Compensation, payout_ref: f64, payout_rate: f64, dt: f64) -> f64 {
        let e = payout_ref - payout_rate;
        let u = -(payout_ref / c.full_speed + c.kp * e + c.ki * (self.integral + e * dt));
        // Anti-windup: integrate only while the valve is not saturated.
        if u.abs() < 1.0 {
            self.integral += e * dt;
        }
        u.clamp(-1.0, 1.0)
    }

    /// Rope-speed set point [m/s, positive paying out] for a speed-
    /// controlled drive (the secondary winch): the same PI correction as
    /// [`Self::command`], in speed, `payout_ref + full_speed (kp e + ki int
    /// e)`, so the gains of `ahc.*` mean the same loop for both drives.
    pub fn set_point(&mut self, c: &Compensation, payout_ref: f64, payout_rate: f64, dt: f64) -> f64 {
        let e = payout_ref - payout_rate;
        self.integral += e * dt;
        payout_ref + c.full_speed * (c.kp * e + c.ki * self.integral)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The lag passes a constant after a few time constants and the noise
    /// has the declared standard deviation at lag 0 (10^4 samples: the
    /// sample sd within 3 % is 4 standard errors).
    #[test]
    fn the_sensor_lags_and_is_as_noisy_as_declared() {
        let mut c = Compensation {
            sensor_noise: 0.0,
            sensor_lag: 0.1,
            ..Compensation::default()
        };
        let mut s = MotionSensor::new(c.sensor_noise, c.sensor_lag, ModelStream::new(1, 2));
        let mut out = 0.0;
        for _ in 0..400 {
            out = s.sample(1.0, 2.5e-3);
        }
        assert!((out - (1.0 - (-10.0f64).exp())).abs() < 2e-3, "{out}");
        c.sensor_noise = 0.01;
        c.sensor_lag = 0.0;
        let mut s = MotionSensor::new(c.sensor_noise, c.sensor_lag, ModelStream::new(1, 2));
        let x: Vec<f64> = (0..10_000).map(|_| s.sample(0.0, SENSOR_INTERVAL)).collect();
        let sd = (x.iter().map(|v| v * v).sum::<f64>() / x.len() as f64).sqrt();
        assert!((sd / 0.01 - 1.0).abs() < 0.03, "{sd}");
    }
}
