//! The hydraulic circuit of both harvester cranes (seed 002 §3.1, Appendix
//! A-B): variable pump -> pump line (node 0, with the relief valve) -> one
//! 4/3 DCV per function -> cylinder chambers, each port line with a shock
//! valve to tank and an anti-cavitation make-up check from tank
//! (`engine::hydraulics::port_valves`; tank at 0 Pa gauge). The C22's pump cylinder has
//! its rod side on the lift cylinder's cap node (the parallel function,
//! §2.2.2, assumption A6) and its cap side on a breather line to tank.
//!
//! Pressure build-up in every node (seed 000 paper III eq. 7, 10, 11; seed
//! 002 §3.1.4): dp/dt = (sum of inflows - sum of chamber growth rates) /
//! C, C = (chamber volumes + line volumes) / beta.

use crate::rig::{Port, Rig};
use crate::setup::CommonParams;
use engine::hydraulics::{
    dcv_flows, port_flow, relief_flow, uncompensated_dcv_flows, DcvFlows, DirectionalValve, PortFlow,
    PortValves, PumpState, ReliefValve,
};

/// Hydraulic nodes of each crane: the pump line and two chambers per valve.
pub const NODES: usize = 7;
/// Index of the pump line.
pub const PUMP_LINE: usize = 0;
/// Most valves of a crane.
pub const MAX_VALVES: usize = 3;

/// Everything that flows at one instant.
#[derive(Clone, Copy, Debug, Default)]
pub struct Flows {
    /// Per valve.
    pub valves: [DcvFlows; MAX_VALVES],
    /// Pump.
    pub pump: PumpState,
    /// Relief flow to tank [m^3/s].
    pub relief: f64,
    /// Port valves' flows per node (zero on the pump line) [m^3/s].
    pub ports: [PortFlow; NODES],
    /// Node capacitances [m^3/Pa].
    pub capacitance: [f64; NODES],
    /// Node pressure rates [Pa/s].
    pub rates: [f64; NODES],
}

/// Precomputed per-run constants of the circuit.
#[derive(Clone, Debug)]
pub struct CircuitSetup {
    /// Line volume added to every node [m^3] (node 0: the pump line's).
    pub line_volume: [f64; NODES],
    /// Bulk modulus [Pa].
    pub beta: f64,
    /// Compensated valves (else plain 4/3).
    pub compensated: bool,
    /// The valve of every function.
    pub valve: DirectionalValve,
    /// The pump-line relief valve.
    pub relief: ReliefValve,
    /// The shock and make-up valves of every chamber node.
    pub ports: PortValves,
}

impl CircuitSetup {
    /// From the shared parameters.
    pub fn new(prm: &CommonParams) -> Self {
        let mut line_volume = [prm.circuit.line_volume; NODES];
        line_volume[PUMP_LINE] = prm.circuit.pump_line_volume;
        let valve = prm.valve.dcv();
        Self {
            line_volume,
            beta: prm.fluid.bulk_modulus,
            compensated: prm.circuit.compensated >= 0.5,
            valve,
            relief: prm.relief.valve(),
            ports: prm.ports.clone(),
        }
    }
}

/// Flows and pressure rates at node pressures `p` [Pa], valve spool
/// positions `u` [-], cylinder strokes `x` [m] and stroke rates `v` [m/s].
#[inline]
pub fn flows(
    rig: &Rig,
    prm: &CommonParams,
    setup: &CircuitSetup,
    p: &[f64; NODES],
    u: &[f64; MAX_VALVES],
    x: &[f64],
    v: &[f64],
) -> Flows {
    let ps = p[PUMP_LINE];
    let mut out = Flows::default();
    let mut inflow = [0.0; NODES];
    let mut volume = setup.line_volume;
    let mut load: f64 = 0.0;
    for (k, valve) in rig.valves.iter().enumerate() {
        // Engine convention: port B feeds the cap side (positive spool extends), port A the rod side.
        let (pa, pb) = (p[valve.rod_node], p[valve.cap_node]);
        let f = if setup.compensated {
            dcv_flows(u[k], ps, 0.0, pa, pb, &setup.valve)
        } else {
            uncompensated_dcv_flows(u[k], ps, 0.0, pa, pb, &setup.valve)
        };
        inflow[PUMP_LINE] -= f.q_p;
        inflow[valve.cap_node] += f.q_b;
        inflow[valve.rod_node] += f.q_a;
        if u[k] != 0.0 {
            load = load.max(f.p_ls);
        }
        out.valves[k] = f;
        for n in [valve.cap_node, valve.rod_node] {
            let port = port_flow(p[n], 0.0, &setup.ports);
            inflow[n] += port.net_inflow();
            out.ports[n] = port;
        }
    }
    for (i, c) in rig.cylinders.iter().enumerate() {
        let (vc, vr) = c.volumes(x[i]);
        if let Port::Node(n) = c.cap {
            inflow[n] -= c.area_a * v[i];
            volume[n] += vc;
        }
        if let Port::Node(n) = c.rod {
            inflow[n] += c.area_b * v[i];
            volume[n] += vr;
        }
    }
    out.pump = prm.pump.state(ps, load);
    out.relief = relief_flow(ps, 0.0, &setup.relief);
    inflow[PUMP_LINE] += out.pump.flow - out.relief;
    for n in 0..NODES {
        out.capacitance[n] = volume[n] / setup.beta;
        out.rates[n] = inflow[n] / out.capacitance[n];
    }
    out
}
