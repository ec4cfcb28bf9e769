//! What drives the valve: the duty cycle of DESIGN.md (trapezoidal reference,
//! feedforward of paper III eq. 28–29, optional PI), or a recorded command
//! replayed from measured data (issue 4).

use super::params::BoomParams;
use engine::control::{Feedforward, Move, PiController, TrapezoidalProfile};

/// The source of the valve command.
#[derive(Clone, Debug)]
pub enum Drive<'a> {
    /// The parameterised duty cycle.
    DutyCycle,
    /// A measured command `u_ref` sampled every `dt` seconds from t = 0, starting at stroke `x0`.
    Replay {
        /// Sample spacing of `u_ref` [s].
        dt: f64,
        /// Valve command [-].
        u_ref: &'a [f64],
        /// Initial stroke [m].
        x0: f64,
    },
}

/// The duty cycle's position reference (DESIGN.md default cycle).
pub fn reference_profile(prm: &BoomParams) -> TrapezoidalProfile {
    let c = &prm.cycle;
    let lift = Move {
        start: c.start_time,
        distance: c.stroke_high - c.stroke_low,
        duration: c.move_time,
        ramp: c.ramp_time,
    };
    let lower = Move {
        start: lift.end() + c.hold_time,
        distance: -lift.distance,
        ..lift
    };
    TrapezoidalProfile {
        initial: c.stroke_low,
        moves: vec![lift, lower],
    }
}

/// Total simulated time of the duty cycle [s].
pub fn cycle_duration(prm: &BoomParams) -> f64 {
    let c = &prm.cycle;
    c.start_time + 2.0 * c.move_time + c.hold_time + c.rest_time
}

/// The command generator of one run.
pub struct Commander<'a> {
    drive: Drive<'a>,
    profile: TrapezoidalProfile,
    feedforward: Feedforward,
    pi: PiController,
    /// The PI's output of the latest [`Commander::command`] [-], held until the next.
    feedback: f64,
}

/// Reference and command at one instant.
#[derive(Clone, Copy, Debug)]
pub struct Command {
    /// Stroke reference [m] (NaN when replaying).
    pub x_ref: f64,
    /// Stroke velocity reference [m/s] (NaN when replaying).
    pub v_ref: f64,
    /// Valve command [-].
    pub u_ref: f64,
}

impl<'a> Commander<'a> {
    /// A commander for `drive` with the feedforward gains `feedforward`.
    pub fn new(prm: &BoomParams, drive: Drive<'a>, feedforward: Feedforward) -> Self {
        let pi = PiController {
            kp: prm.feedback.kp,
            ki: prm.feedback.ki,
            integral: 0.0,
        };
        Self {
            drive,
            profile: reference_profile(prm),
            feedforward,
            pi,
            feedback: 0.0,
        }
    }

    /// Initial stroke [m].
    pub fn initial_stroke(&self, prm: &BoomParams) -> f64 {
        match self.drive {
            Drive::DutyCycle => prm.cycle.stroke_low,
            Drive::Replay { x0, .. } => x0,
        }
    }

    /// Simulated duration [s].
    pub fn duration(&self, prm: &BoomParams) -> f64 {
        match self.drive {
            Drive::DutyCycle => cycle_duration(prm),
            Drive::Replay { dt, u_ref, .. } => dt * (u_ref.len().max(1) - 1) as f64,
        }
    }

    /// The command at time `t` [s] with the stroke `x` [m]; advances the PI by `dt`.
    pub fn command(&mut self, t: f64, x: f64, dt: f64) -> Command {
        match self.drive {
            Drive::DutyCycle => {
                let x_ref = self.profile.position(t);
                let v_ref = self.profile.velocity(t);
                self.feedback = self.pi.update(x_ref - x, dt);
                let u = self.feedforward.command(v_ref) + self.feedback;
                Command {
                    x_ref,
                    v_ref,
                    u_ref: u.clamp(-1.0, 1.0),
                }
            }
            Drive::Replay { .. } => Command {
                x_ref: f64::NAN,
                v_ref: f64::NAN,
                u_ref: self.valve_command(t),
            },
        }
    }

    /// The valve command [-] at time `t` [s] within the current step: the
    /// feedforward of the reference velocity at `t` with the PI's output of
    /// the latest [`Commander::command`] held, or the recorded command
    /// interpolated linearly at `t`. The hydraulic substeps evaluate it at
    /// their midpoints, so the sampled command is second order in the step
    /// (a command held from the step's start lags by half a step).
    pub fn valve_command(&self, t: f64) -> f64 {
        let u = match self.drive {
            Drive::DutyCycle => self.feedforward.command(self.profile.velocity(t)) + self.feedback,
            Drive::Replay { dt: ts, u_ref, .. } => {
                let s = (t / ts).max(0.0);
                let k = (s.floor() as usize).min(u_ref.len() - 1);
                let k1 = (k + 1).min(u_ref.len() - 1);
                let w = (s - k as f64).clamp(0.0, 1.0);
                u_ref[k] * (1.0 - w) + u_ref[k1] * w
            }
        };
        u.clamp(-1.0, 1.0)
    }
}
