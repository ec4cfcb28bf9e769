//! What drives the three valves: the paper IV test sequence of the outer jib
//! (Fig. 12: extend, hold, retract) in open loop (joystick straight to the
//! DCV, paper IV §5) or closed loop (feedforward of paper V eq. 1-4 plus PI
//! position feedback, paper V Fig. 1), or a recorded outer-jib command
//! replayed from measured data. The inner and intermediate jibs hold: no
//! command in open loop, PI on their initial lengths in closed loop.

use super::params::KnuckleParams;
use engine::control::{Feedforward, Move, PiController, TrapezoidalProfile};
use engine::hydraulics::overlap_compensated_command;

/// The source of the valve commands.
#[derive(Clone, Debug)]
pub enum Drive<'a> {
    /// The parameterised test sequence.
    Sequence,
    /// The crane holds its starting pose for the sequence's duration: no
    /// joystick in open loop, the PI on the starting lengths in closed loop
    /// (the crane-kinematic compensation, `super::compensation`, drives the
    /// intermediate and outer jibs on top).
    Hold,
    /// A measured outer-jib command sampled every `dt` seconds from t = 0.
    Replay {
        /// Sample spacing [s].
        dt: f64,
        /// Outer-jib valve command [-].
        u_outer: &'a [f64],
    },
}

/// The three moves of the sequence as trapezoids of `amplitude` x
/// (duration - ramp) in area: the joystick (open loop) or the length
/// reference (closed loop).
fn sequence_profile(prm: &KnuckleParams, extend: f64, retract: f64) -> TrapezoidalProfile {
    let c = &prm.cycle;
    let out = Move {
        start: c.start_time,
        distance: extend,
        duration: c.extend_time,
        ramp: c.ramp_time,
    };
    let back = Move {
        start: out.end() + c.hold_time,
        distance: -retract,
        duration: c.retract_time,
        ramp: c.ramp_time,
    };
    TrapezoidalProfile {
        initial: 0.0,
        moves: vec![out, back],
    }
}

/// Duration of the sequence [s].
pub fn sequence_duration(prm: &KnuckleParams) -> f64 {
    let c = &prm.cycle;
    c.start_time + c.extend_time + c.hold_time + c.retract_time + c.rest_time
}

/// The valve commands and the outer jib's reference at one instant.
#[derive(Clone, Copy, Debug)]
pub struct Commands {
    /// Valve commands of cylinders 1-3 [-] in [-1, 1].
    pub u: [f64; 3],
    /// Outer cylinder length reference [m] (NaN in open loop and replay).
    pub x_ref_outer: f64,
}

/// The command generator of one run.
pub struct Commander<'a> {
    drive: Drive<'a>,
    closed_loop: bool,
    joystick: TrapezoidalProfile,
    reference: TrapezoidalProfile,
    feedforward: Feedforward,
    pi: [PiController; 3],
    hold: [f64; 3],
    overlap: Option<f64>,
}

impl<'a> Commander<'a> {
    /// A commander for `drive` starting at the cylinder lengths `lengths` [m].
    pub fn new(prm: &KnuckleParams, drive: Drive<'a>, lengths: [f64; 3]) -> Self {
        let c = &prm.cycle;
        let o = &prm.outer;
        // Paper V eq. 4: K_FF = A / Q_max, Q_max = C_v sqrt(p0) of the metering edge.
        let feedforward = Feedforward::from_valve(
            o.cylinder.piston_area(),
            o.cylinder.rod_side_area(),
            o.dcv.cv_pb.min(o.dcv.cv_pa),
            o.dcv.p0,
        );
        let pi = PiController {
            kp: prm.control.kp,
            ki: prm.control.ki,
            integral: 0.0,
        };
        Self {
            drive,
            closed_loop: prm.control.mode >= 0.5,
            joystick: sequence_profile(
                prm,
                c.extend_command * (c.extend_time - c.ramp_time),
                c.retract_command * (c.retract_time - c.ramp_time),
            ),
            reference: sequence_profile(prm, c.travel, c.travel),
            feedforward,
            pi: [pi; 3],
            hold: lengths,
            overlap: (prm.control.deadband_compensation >= 0.5).then_some(o.dcv.ol_pb),
        }
    }

    /// Simulated duration [s].
    pub fn duration(&self, prm: &KnuckleParams) -> f64 {
        match self.drive {
            Drive::Sequence | Drive::Hold => sequence_duration(prm),
            Drive::Replay { dt, u_outer } => dt * (u_outer.len().max(1) - 1) as f64,
        }
    }

    /// The commands at time `t` [s] with the cylinder lengths `lengths` [m];
    /// advances the PI controllers by `dt`.
    pub fn command(&mut self, t: f64, lengths: [f64; 3], dt: f64) -> Commands {
        match self.drive {
            Drive::Replay { dt: ts, u_outer } => {
                let s = (t / ts).max(0.0);
                let k = (s.floor() as usize).min(u_outer.len() - 1);
                let k1 = (k + 1).min(u_outer.len() - 1);
                let w = (s - k as f64).clamp(0.0, 1.0);
                Commands {
                    u: [
                        0.0,
                        0.0,
                        (u_outer[k] * (1.0 - w) + u_outer[k1] * w).clamp(-1.0, 1.0),
                    ],
                    x_ref_outer: f64::NAN,
                }
            }
            Drive::Hold if !self.closed_loop => Commands {
                u: [0.0; 3],
                x_ref_outer: f64::NAN,
            },
            Drive::Sequence if !self.closed_loop => Commands {
                u: [0.0, 0.0, self.joystick.velocity(t).clamp(-1.0, 1.0)],
                x_ref_outer: f64::NAN,
            },
            Drive::Sequence | Drive::Hold => {
                let moving = matches!(self.drive, Drive::Sequence);
                let (x_move, v_ref) = if moving {
                    (self.reference.position(t), self.reference.velocity(t))
                } else {
                    (0.0, 0.0)
                };
                let x_ref = self.hold[2] + x_move;
                let refs = [self.hold[0], self.hold[1], x_ref];
                let ff = [0.0, 0.0, self.feedforward.command(v_ref)];
                let mut u = [0.0; 3];
                for i in 0..3 {
                    let raw = ff[i] + self.pi[i].update(refs[i] - lengths[i], dt);
                    u[i] = self.compensate(raw).clamp(-1.0, 1.0);
                }
                Commands {
                    u,
                    x_ref_outer: x_ref,
                }
            }
        }
    }

    /// Dead-band (overlap) compensation, paper V §4: the command beyond a
    /// 0.5 % transition starts at the overlap, so flow follows the command
    /// from zero.
    fn compensate(&self, u: f64) -> f64 {
        match self.overlap {
            Some(ol) => overlap_compensated_command(u, ol),
            None => u,
        }
    }
}
