//! The valves on an actuator port (a cylinder chamber, a motor line): a
//! shock (port relief) valve to the return line and an anti-cavitation
//! make-up check valve from it, the pair a real crane valve section or
//! cylinder valve block carries on each working port (seed 000, paper I
//! §4.1: "both shock- and relief valves"; §1 of the dissertation: "shock and
//! anti-cavitation valves" sized with the HPU).
//!
//! - Shock valve: the direct-operated relief of [`super::relief`] (static
//!   characteristic of seed 001 §3.4), port -> return.
//! - Make-up valve: a check valve (opening of paper III eq. (12), orifice
//!   eq. (4), seed 000), return -> port, opening when the port falls below
//!   the return line's pressure by its cracking pressure. It refills a
//!   chamber the motion empties, so the chamber does not sit at the vapour
//!   pressure (the cavitation floor of [`super::volume`] then acts only
//!   where a real circuit would cavitate too).
//!
//! Energy: the shock valve dumps `q (p_port - p_return)` [W] (a real loss
//! of the circuit, `relief_energy`); the make-up valve throttles
//! `q (p_return - p_port)`; the make-up oil enters with the return line's
//! pressure `p_return` (its flow work `p_return q` is supplied by the return
//! line, a ledger term of its own).

use super::counterbalance::check_valve_opening;
use super::orifice::orifice_flow;
use super::relief::{relief_flow, ReliefValve};

crate::parameters! {
    /// Anti-cavitation make-up check valve (return line -> port).
    pub struct MakeupValve {
        /// Cracking pressure of the check (return over port).
        p_crack: "Pa" = 0.3e5, [0.0, 5.0e5],
            "assumption: 0.3 bar, a soft-spring anti-cavitation check (vendors' make-up valves crack at 0.2-0.5 bar); it must stay below the return line's height above the vapour pressure (~1 bar) to refill from an atmospheric tank";
        /// Pressure rise above cracking to full opening.
        k_spring: "Pa" = 0.5e5, [1.0e3, 1.0e6],
            "assumption: 0.5 bar, as the check valves of seed 000 paper IV Table 5 (1 bar) but softer";
        /// Flow coefficient of the fully open check.
        cv: "m^3/(s*Pa^0.5)" = 63.2e-3 / 60.0 / 316.227_766_016_837_9, [1.0e-8, 1.0e-3],
            "assumption: the size of the CBV check valve of seed 000 paper IV Table 5 (63.2 l/(min*bar^0.5)), 63 l/min at 1 bar";
        /// Half width of the regularised orifice region.
        dp_laminar: "Pa" = 1.0e3, [1.0, 1.0e5],
            "assumption: 0.01 bar, below the make-up's own 0.3 bar cracking so the check closes sharply";
    }
}

crate::parameters! {
    /// Shock (port relief) valve: the direct-operated relief of seed 001
    /// §3.4 (Fig. 3.4.3: set 250 bar, static pressure behaviour
    /// 0.01 bar/(l/min), throttle range 100 bar at 120 l/min).
    pub struct ShockValve {
        /// Set (cracking) pressure, port over return.
        p_crack: "Pa" = 250.0e5, [1.0e6, 6.0e7], "seed 001 §3.4, Fig. 3.4.3 (set pressure 250 bar)";
        /// Override: pressure rise from cracking to full opening.
        k_spring: "Pa" = 1.897e5, [1.0e3, 1.0e7],
            "seed 001 Fig. 3.4.3: 0.01 bar/(l/min) static pressure behaviour, i.e. override gradient 1.667e-8 m^3/(s Pa) = cv sqrt(250 bar) / k_spring";
        /// Flow coefficient of the fully open valve.
        cv: "m^3/(s*Pa^0.5)" = 2.0e-3 / 3_162.277_660_168_379_5, [1.0e-8, 1.0e-4],
            "seed 001 Fig. 3.4.3: throttle range 120 l/min at 100 bar";
        /// Half width of the regularised orifice region.
        dp_laminar: "Pa" = 1.0e4, [1.0, 1.0e6], "assumption: as the DCV and CBV orifices";
    }
}

impl ShockValve {
    /// A one-line error for the first of the `named` shock valves (their
    /// parameter groups' dotted paths) set at or below the working pressure
    /// `p_working` [Pa], which `what` names (e.g. `supply.pressure`): it
    /// would dump the work flow of a port the DCV feeds.
    pub fn check_all_above<'a>(
        named: impl IntoIterator<Item = (&'a str, &'a ShockValve)>,
        p_working: f64,
        what: &str,
    ) -> Result<(), String> {
        for (name, shock) in named {
            shock.valve().check_above(name, p_working, what)?;
        }
        Ok(())
    }

    /// The engine's relief valve with these settings.
    pub fn valve(&self) -> ReliefValve {
        ReliefValve {
            p_crack: self.p_crack,
            k_spring: self.k_spring,
            cv: self.cv,
            dp_laminar: self.dp_laminar,
        }
    }
}

crate::parameters! {
    /// The shock and make-up valves of one actuator port.
    pub struct PortValves {
        groups {
            /// Shock (port relief) valve, port -> return line.
            shock: ShockValve;
            /// Anti-cavitation make-up check valve, return line -> port.
            makeup: MakeupValve;
        }
    }
}

/// What flows through a port's valves at one instant.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PortFlow {
    /// Shock valve flow, port -> return [m^3/s], >= 0.
    pub q_relief: f64,
    /// Make-up flow, return -> port [m^3/s], >= 0.
    pub q_makeup: f64,
    /// Power dumped over the shock valve [W], >= 0.
    pub relief_loss: f64,
    /// Power throttled in the make-up check [W], >= 0.
    pub makeup_loss: f64,
}

impl PortFlow {
    /// Net flow into the port's volume [m^3/s].
    #[inline]
    pub fn net_inflow(&self) -> f64 {
        self.q_makeup - self.q_relief
    }
}

/// Flows of the port valves `v` between a port at `p_port` and the return
/// line at `p_return` (gauge, Pa).
#[inline]
pub fn port_flow(p_port: f64, p_return: f64, v: &PortValves) -> PortFlow {
    // Between the make-up's and the shock valve's cracking points (most of
    // any cycle) both are shut: skip their characteristics.
    if p_port > p_return - v.makeup.p_crack && p_port < p_return + v.shock.p_crack {
        return PortFlow::default();
    }
    let q_relief = relief_flow(p_port, p_return, &v.shock.valve());
    let m = &v.makeup;
    let x = check_valve_opening(p_return, p_port, m.p_crack, m.k_spring);
    let q_makeup = orifice_flow(x, m.cv, p_return - p_port, m.dp_laminar).max(0.0);
    PortFlow {
        q_relief,
        q_makeup,
        relief_loss: q_relief * (p_port - p_return),
        makeup_loss: q_makeup * (p_return - p_port),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::hydraulics::clamp_cavitation;
    use crate::sim::LinearlyImplicitEuler;

    /// The shock valve's defaults are seed 001 Fig. 3.4.3: 120 l/min at
    /// 100 bar fully open, 0.01 bar per l/min just above the 250 bar set
    /// pressure.
    #[test]
    fn the_shock_valve_is_seed_001s_relief() {
        let r = ShockValve::default().valve();
        assert!((r.cv * 100.0e5f64.sqrt() - 2.0e-3).abs() < 1e-12);
        let bar_per_lpm = 1.0 / (r.override_gradient() * 60.0e3 * 1.0e5);
        assert!((bar_per_lpm - 0.01).abs() < 1e-5, "{bar_per_lpm}");
        assert_eq!(r.p_crack, 250.0e5);
    }

    #[test]
    fn shock_and_makeup_act_on_opposite_sides() {
        let v = PortValves::default();
        // Between make-up cracking and shock cracking nothing flows.
        for p in [-0.29e5, 0.0, 100e5, 249.99e5] {
            assert_eq!(port_flow(p, 0.0, &v), PortFlow::default(), "{p}");
        }
        let hi = port_flow(255e5, 0.0, &v);
        assert!(hi.q_relief > 0.0 && hi.q_makeup == 0.0);
        assert!((hi.relief_loss - hi.q_relief * 255e5).abs() < 1e-9);
        let lo = port_flow(-0.6e5, 0.0, &v);
        assert!(lo.q_makeup > 0.0 && lo.q_relief == 0.0 && lo.net_inflow() > 0.0);
        // The return line's back-pressure moves the make-up point.
        assert_eq!(port_flow(2.8e5, 3.0e5, &v).q_makeup, 0.0);
        assert!(port_flow(2.5e5, 3.0e5, &v).q_makeup > 0.0);
    }

    /// A 5 l chamber whose piston draws 1 l/s out of it (the motion of a
    /// cylinder pulled by its load with the supply side closed): without the
    /// make-up valve it sits at the vapour floor, with it the check holds it
    /// just below the return line, at the pressure where the check passes
    /// 1 l/s, and the chamber leaves the floor after its first entry.
    #[test]
    fn the_makeup_valve_refills_a_cavitating_chamber() {
        let v = PortValves::default();
        let (beta, vol, draw, pv) = (1.0e9, 5.0e-3, 1.0e-3, -0.97e5);
        let run = |with_makeup: bool| {
            let mut p = [10.0e5];
            let int = LinearlyImplicitEuler { scale: [1e5] };
            let mut floor_time = 0.0;
            for _ in 0..4000 {
                let h = 1.25e-3;
                assert!(int.step(&mut p, h, |s| {
                    let q = if with_makeup {
                        port_flow(s[0], 0.0, &v).net_inflow()
                    } else {
                        0.0
                    };
                    [beta / vol * (q - draw)]
                }));
                let (pf, clamped) = clamp_cavitation(p[0], pv);
                p[0] = pf;
                if clamped {
                    floor_time += h;
                }
            }
            (p[0], floor_time)
        };
        let (p_without, t_without) = run(false);
        assert_eq!(p_without, pv);
        assert!(t_without > 4.9, "{t_without}");
        let (p_with, t_with) = run(true);
        // At most the one substep of the first entry (the draw lowers the
        // 5 l by 2.5 bar per 1.25 ms step, more than the check's 0.3 bar
        // cracking to vapour margin), never again.
        assert!(t_with <= 1.25e-3 + 1e-12, "{t_with}");
        // The check's flow at the settled pressure equals the draw (to the
        // 1e-6 of the implicit step's residual at rest).
        let q = port_flow(p_with, 0.0, &v).q_makeup;
        assert!((q / draw - 1.0).abs() < 1e-6, "{q}");
        assert!(p_with < -v.makeup.p_crack && p_with > pv, "{p_with}");
    }
}
