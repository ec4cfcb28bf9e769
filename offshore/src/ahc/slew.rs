//! The slew ring on its hydraulic motor (seed 001 §3.5, Fig. 3.5.1): the
//! pressure-compensated pump's 300 bar line, a 30 bar compensator, a
//! 120 l/min DCV, a 630 cm^3 motor on a 190:1 gear (the seed's sizing:
//! n = 60 s/rev / (0.63 l / 120 l/min) = 190, one turn a minute). A
//! black-box CBV on each motor line (the winch's circuit, `winch::Motor`)
//! holds the platform against the vessel's roll and pitch: the seed's
//! simplified circuit shows none, a slew drive on a moving deck needs them
//! (assumption).
//!
//! The platform is a rapier body on the slew joint; the motor's torque
//! i D / 2 pi (p2 - p3) (seed 001 §3.4, T = D dp / 2 pi, through the gear)
//! acts on it and the hydraulics follow the joint's motion, staggered as
//! the derrick cylinders are (`engine::sim`): the platform's oil spring,
//! (i D / 2 pi)^2 beta / V per chamber, against the crane's ~3.5e5 kg m^2
//! about the slew axis rings at ~30 rad/s, omega dt ~ 0.07 at the 2.5 ms
//! step.

use super::params::Slew;
use super::winch::Motor;
use crate::knuckle::circuit::{Flows, PcValves, Subsystem};
use engine::hydraulics::{overlap_compensated_command, ConstantPressureSupply, Fluid};
use std::f64::consts::PI;

/// Oil displaced per radian of the slew ring [m^3/rad]: i D / 2 pi.
pub fn per_radian(s: &Slew) -> f64 {
    s.gear_ratio * s.motor_displacement / (2.0 * PI)
}

/// Torque on the slew ring [N m] (positive turning to port) at the motor
/// chamber pressures `p2` (port side) and `p3` [Pa].
pub fn torque(s: &Slew, p2: f64, p3: f64) -> f64 {
    per_radian(s) * (p2 - p3)
}

/// Chamber pressures (p2, p3) [Pa] that hold `torque` [N m] with the
/// other chamber at tank pressure (0).
pub fn holding_pressures(s: &Slew, torque: f64) -> (f64, f64) {
    let p = torque / per_radian(s);
    if p >= 0.0 {
        (p, 0.0)
    } else {
        (0.0, -p)
    }
}

/// Slew rate at full command [rad/s]: the DCV's rated flow C_v sqrt(p0)
/// (the compensator holds the metering edge at p0) over i D / 2 pi.
pub fn rated_speed(s: &Slew) -> f64 {
    s.dcv.cv_pb * s.dcv.p0.sqrt() / per_radian(s)
}

/// DCV command [-] (not limited) that turns the ring at `rate` [rad/s],
/// through P-B when positive and P-A when negative (the edge law inverted
/// as `tip_compensation::valve_command` does for the cylinders).
pub fn valve_command(s: &Slew, rate: f64) -> f64 {
    let v = &s.dcv;
    let q = rate * per_radian(s);
    let (opening, overlap) = if rate >= 0.0 {
        (q / (v.cv_pb * v.p0.sqrt()), v.ol_pb)
    } else {
        (q / (v.cv_pa * v.p0.sqrt()), -v.ol_pa)
    };
    overlap_compensated_command(opening, overlap)
}

/// The slew's circuit with its supply and fluid; its coordinate is the
/// slew angle [rad] and its rate the slew rate [rad/s].
pub struct SlewCircuit<'a> {
    /// Slew parameters.
    pub slew: &'a Slew,
    /// Supply.
    pub supply: &'a ConstantPressureSupply,
    /// Fluid.
    pub fluid: &'a Fluid,
}

impl Subsystem<4> for SlewCircuit<'_> {
    fn areas(&self) -> (f64, f64) {
        (per_radian(self.slew), per_radian(self.slew))
    }

    #[inline]
    fn flows(&self, p: &[f64; 4], u: f64, _angle: f64, rate: f64) -> Flows<4> {
        let s = self.slew;
        let motor = Motor {
            displacement: s.motor_displacement,
            line_volume: s.line_volume,
            leakage: s.leakage,
        };
        let valves = PcValves {
            dcv: &s.dcv,
            cbv: &s.cbv,
            ports: &s.ports,
            supply: self.supply,
        };
        motor.flows(valves, self.fluid, p, u, rate * per_radian(s))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Seed 001 §3.5's sizing: full command passes the DCV's 120 l/min
    /// (to 1e-9: its edge is sized so at the 30 bar compensator), which
    /// turns the 630 cm^3 motor on its 190:1 gear once a minute (within
    /// 0.3 %: the seed rounds the gear from 60 / (0.63 / 2) = 190.5).
    #[test]
    fn full_command_turns_the_ring_once_a_minute() {
        let s = Slew::default();
        let w = rated_speed(&s);
        let from_flow = 120.0e-3 / 60.0 / (s.motor_displacement * s.gear_ratio) * 2.0 * PI;
        assert!(
            (w / from_flow - 1.0).abs() < 1e-9,
            "{w} rad/s against {from_flow}"
        );
        assert!((w / (2.0 * PI / 60.0) - 1.0).abs() < 3e-3, "{w} rad/s");
        assert!((valve_command(&s, w) - 1.0).abs() < 1e-12);
        assert!((valve_command(&s, -0.5 * w) + 0.5).abs() < 1e-12);
    }

    /// The holding pressures give the torque back.
    #[test]
    fn the_holding_pressures_hold_the_torque() {
        let s = Slew::default();
        for t in [2.0e5, -7.0e4, 0.0] {
            let (p2, p3) = holding_pressures(&s, t);
            assert!((torque(&s, p2, p3) - t).abs() < 1e-9 * t.abs().max(1.0));
            assert!(p2 >= 0.0 && p3 >= 0.0);
        }
    }
}
