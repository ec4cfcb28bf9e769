//! Running energy sums of a harvester cycle (issue 8 item 8): what the pump
//! delivered, where it went (valves, relief, friction, chain), what is
//! stored (potential, kinetic, oil compression, chain), per cylinder and per
//! valve.

use crate::circuit::{Flows, MAX_VALVES, NODES, PUMP_LINE};

/// Most cylinders of a crane (the C22: lift, luff, pump, extension).
pub const MAX_CYLINDERS: usize = 4;

/// Energy sums [J] and extremes of one cycle.
#[derive(Clone, Debug, Default)]
pub struct Ledger {
    /// Hydraulic energy delivered by the pump, integral of p_pump Q_pump.
    pub pump: f64,
    /// Shaft energy of the pump.
    pub shaft: f64,
    /// Relief-valve loss.
    pub relief: f64,
    /// Loss over the port shock valves, integral of (p_port - p_tank) q.
    pub shock: f64,
    /// Throttling loss of the make-up checks, integral of (p_tank - p_port) q.
    pub makeup_loss: f64,
    /// Energy the end stops (rapier's joint limits, inelastic) took from
    /// the bodies [J], >= 0.
    pub end_stop_loss: f64,
    /// Time any port shock valve passed flow [s].
    pub relief_time: f64,
    /// Time the pump ran at full displacement [s]: the demand reached its
    /// capacity and the pump line's pressure fell below the regulator's band.
    pub pump_saturation_time: f64,
    /// Flow work of the volume the cavitation floor added at the vapour
    /// pressure, integral of p_vap dV [J] (<= 0: the chamber grows at a
    /// pressure below the tank's; seed 000 paper III eq. 7 with p = p_vap).
    pub vapour_fill: f64,
    /// Throttling loss per valve (compensator + metering + return edges).
    pub throttling: [f64; MAX_VALVES],
    /// Compression work stored in the oil, integral of p C dp.
    pub compression: f64,
    /// Hydraulic work on each cylinder, integral of F_h dx.
    pub work: [f64; MAX_CYLINDERS],
    /// Friction loss of all cylinders.
    pub friction: f64,
    /// Work the chain's forces did on the bodies.
    pub chain_on_bodies: f64,
    /// Chain damper loss.
    pub chain_damping: f64,
    /// Largest |chain tension| [N].
    pub chain_tension_max: f64,
    /// Oil the make-up checks drew from tank [m^3]: not delivered by the pump.
    pub makeup_volume: f64,
    /// Largest node pressure [Pa].
    pub p_max: f64,
    /// Largest pump flow [m^3/s].
    pub q_max: f64,
    /// Sum of squared tip errors times dt [m^2 s], and the largest error [m].
    pub tip_error_sq: f64,
    /// Largest tip error [m].
    pub tip_error_max: f64,
}

impl Ledger {
    /// Adds one hydraulic substep of `h` [s] from node pressures `before`
    /// to `after`, `f` the flows at `after`.
    #[inline]
    pub fn add_hydraulics(
        &mut self,
        f: &Flows,
        before: &[f64; NODES],
        after: &[f64; NODES],
        h: f64,
        valves: usize,
    ) {
        let ps = after[PUMP_LINE];
        self.pump += ps * f.pump.flow * h;
        self.shaft += f.pump.shaft_power * h;
        self.relief += ps * f.relief * h;
        let mut relieving = false;
        for port in &f.ports {
            self.shock += port.relief_loss * h;
            self.makeup_loss += port.makeup_loss * h;
            self.makeup_volume += port.q_makeup * h;
            relieving |= port.q_relief > 0.0;
        }
        if relieving {
            self.relief_time += h;
        }
        if f.pump.fraction >= 1.0 {
            self.pump_saturation_time += h;
        }
        for (k, v) in f.valves.iter().enumerate().take(valves) {
            self.throttling[k] += (v.loss_compensator + v.loss_meter + v.loss_return) * h;
        }
        // Compression work: p Q = p dV/dt + p C dp/dt, trapezoidal in p (seed 000 paper III eq. 7).
        for n in 0..NODES {
            self.compression += 0.5 * (before[n] + after[n]) * f.capacitance[n] * (after[n] - before[n]);
            self.p_max = self.p_max.max(after[n]);
        }
        self.q_max = self.q_max.max(f.pump.flow);
    }
}
