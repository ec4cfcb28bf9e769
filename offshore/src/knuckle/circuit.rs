//! The three motion-control sub-systems of paper IV §2 and §4 (seed 000),
//! hydraulically independent behind the 210 bar constant-pressure supply.
//!
//! * Inner jib (Fig. 2): servo DCV without compensator, externally vented
//!   CBV with check valve on the piston side, piloted by the rod side.
//!   States p1 (line from DCV port B to the CBV), p2 (piston chamber),
//!   p3 (rod chamber with its line from port A).
//! * Intermediate and outer jibs (Fig. 3): pressure-compensated PVG32-type
//!   DCV (paper IV eq. 10-11, the ideal compensator) and a non-vented CBV on
//!   each line, each piloted by the other line (black-box model, paper IV
//!   §4.2; the pilot orifices' effect is in the identified C1, C2, so the
//!   pilot pressure is the other line's pressure, as paper IV §5.2 takes it).
//!   States p1 (port B to CBV1), p2 (piston chamber), p3 (rod chamber),
//!   p4 (port A to CBV2), the numbering of paper IV Table 1 and eq. 30-33.
//!
//! Every actuator chamber (p2, p3) also carries a shock valve to the return
//! line and an anti-cavitation make-up check from it
//! (`engine::hydraulics::port_valves`; issue 32): the CBV relieves a
//! chamber into its line (paper I §4.1: it "also serves as both shock- and
//! relief valves"), which the DCV closes in neutral, so only the port's own
//! shock valve bounds it then; and only the make-up valve refills a chamber
//! the motion empties behind a closed CBV.
//!
//! Ports as in `engine::hydraulics::dcv`: positive spool feeds port B, i.e.
//! the piston side: positive command extends the cylinder.

use super::params::{InnerSubsystem, PcSubsystem};
use engine::hydraulics::{
    blackbox_cbv_flow, cbv_flow, dcv_flows, port_flow, uncompensated_dcv_flows, BlackBoxCbv, CbvFlow,
    ConstantPressureSupply, DcvFlows, DirectionalValve, Fluid, PortFlow, PortValves,
};

/// Index of the piston chamber pressure p2 in every sub-system's state.
pub const P2: usize = 1;
/// Index of the rod chamber pressure p3 in every sub-system's state.
pub const P3: usize = 2;

/// Everything that flows in a sub-system at one instant.
#[derive(Clone, Copy, Debug)]
pub struct Flows<const N: usize> {
    /// State derivatives [Pa/s].
    pub rates: [f64; N],
    /// Capacitance V/beta of each volume [m^3/Pa].
    pub capacitance: [f64; N],
    /// DCV flows and losses.
    pub dcv: DcvFlows,
    /// CBV on the piston line, and (PC sub-systems) on the rod line.
    pub cbv: [CbvFlow; 2],
    /// Internal leakage piston -> rod [m^3/s].
    pub q_leak: f64,
    /// Shock and make-up valves of the piston-side (p2) and the rod-side
    /// (p3) chamber.
    pub ports: [PortFlow; 2],
}

impl<const N: usize> Flows<N> {
    /// Throttling loss of the DCV, the CBVs and the make-up checks [W].
    pub fn valve_loss(&self) -> f64 {
        self.dcv.loss_compensator
            + self.dcv.loss_meter
            + self.dcv.loss_return
            + self.cbv[0].loss
            + self.cbv[1].loss
            + self.ports[0].makeup_loss
            + self.ports[1].makeup_loss
    }

    /// Power dumped over the chambers' shock valves [W].
    pub fn relief_loss(&self) -> f64 {
        self.ports[0].relief_loss + self.ports[1].relief_loss
    }

    /// Make-up flow into the chambers from the return line [m^3/s].
    pub fn makeup_flow(&self) -> f64 {
        self.ports[0].q_makeup + self.ports[1].q_makeup
    }

    /// Net flow from the return line into the chambers (make-up less
    /// relief) [m^3/s]: with the return line's pressure, the flow work the
    /// return line adds to the ledger.
    pub fn return_inflow(&self) -> f64 {
        self.ports[0].net_inflow() + self.ports[1].net_inflow()
    }

    /// Whether a shock valve passes flow.
    pub fn relieving(&self) -> bool {
        self.ports[0].q_relief > 0.0 || self.ports[1].q_relief > 0.0
    }
}

/// The port valves of the chambers at `p2`, `p3` [Pa] against the return
/// line at `pt` [Pa].
#[inline]
fn chamber_ports(p2: f64, p3: f64, pt: f64, ports: &PortValves) -> [PortFlow; 2] {
    [port_flow(p2, pt, ports), port_flow(p3, pt, ports)]
}

/// A hydraulic sub-system: its states and their rates.
pub trait Subsystem<const N: usize> {
    /// Volume displaced per unit of the actuator's coordinate from the
    /// piston-side (p2) and the rod-side (p3) chamber: the piston and rod-side
    /// areas of a cylinder [m^2], D / 2 pi twice for a motor [m^3/rad].
    fn areas(&self) -> (f64, f64);
    /// Flows at pressures `p` [Pa], spool position `u` [-], stroke `x` [m]
    /// and stroke rate `v` [m/s].
    fn flows(&self, p: &[f64; N], u: f64, x: f64, v: f64) -> Flows<N>;
}

/// The inner jib's circuit with its supply and fluid.
pub struct InnerCircuit<'a> {
    /// Sub-system parameters.
    pub sub: &'a InnerSubsystem,
    /// Supply.
    pub supply: &'a ConstantPressureSupply,
    /// Fluid.
    pub fluid: &'a Fluid,
}

impl Subsystem<3> for InnerCircuit<'_> {
    fn areas(&self) -> (f64, f64) {
        let c = &self.sub.cylinder;
        (c.piston_area(), c.rod_side_area())
    }

    #[inline]
    fn flows(&self, p: &[f64; 3], u: f64, x: f64, v: f64) -> Flows<3> {
        let (ps, pt) = (self.supply.pressure, self.supply.tank_pressure);
        let s = self.sub;
        // Servo valve: the metering edges see the supply directly (paper IV §4.1).
        let dcv = uncompensated_dcv_flows(u, ps, pt, p[2], p[0], &s.dcv);
        // Externally vented CBV: cracking p2 + psi p_x = p_cr (paper IV eq. 13),
        // pilot from the rod side.
        let cbv = cbv_flow(p[0], p[1], p[2], &s.cbv);
        let cyl = &s.cylinder;
        let (v2, v3) = cyl.chamber_volumes(x);
        let beta = self.fluid.bulk_modulus;
        let line = s.mounting.line_volume;
        let c = [line / beta, v2 / beta, (v3 + line) / beta];
        let q_leak = cyl.leakage_flow(p[1], p[2]);
        let ports = chamber_ports(p[1], p[2], pt, &s.ports);
        // Paper IV eq. 24-25 for the chambers, eq. 7-type line volume; the
        // port valves' flows into the chambers.
        let rates = [
            (dcv.q_b - cbv.q) / c[0],
            (cbv.q - v * cyl.piston_area() - q_leak + ports[0].net_inflow()) / c[1],
            (dcv.q_a + v * cyl.rod_side_area() + q_leak + ports[1].net_inflow()) / c[2],
        ];
        Flows {
            rates,
            capacitance: c,
            dcv,
            cbv: [cbv, CbvFlow::default()],
            q_leak,
            ports,
        }
    }
}

/// An intermediate or outer jib circuit with its supply and fluid.
pub struct PcCircuit<'a> {
    /// Sub-system parameters.
    pub sub: &'a PcSubsystem,
    /// Supply.
    pub supply: &'a ConstantPressureSupply,
    /// Fluid.
    pub fluid: &'a Fluid,
}

impl Subsystem<4> for PcCircuit<'_> {
    fn areas(&self) -> (f64, f64) {
        let c = &self.sub.cylinder;
        (c.piston_area(), c.rod_side_area())
    }

    #[inline]
    fn flows(&self, p: &[f64; 4], u: f64, x: f64, v: f64) -> Flows<4> {
        let s = self.sub;
        let cyl = &s.cylinder;
        let (v2, v3) = cyl.chamber_volumes(x);
        let line = s.mounting.line_volume;
        let volumes = [line, v2, v3, line];
        let q_leak = cyl.leakage_flow(p[1], p[2]);
        pc_flows(
            PcValves {
                dcv: &s.dcv,
                cbv: &s.cbv,
                ports: &s.ports,
                supply: self.supply,
            },
            p,
            u,
            volumes.map(|v| v / self.fluid.bulk_modulus),
            (v * cyl.piston_area(), v * cyl.rod_side_area()),
            q_leak,
        )
    }
}

/// The valves of a pressure-compensated sub-system and its supply.
#[derive(Clone, Copy)]
pub struct PcValves<'a> {
    /// The DCV (port A feeds p4, port B p1).
    pub dcv: &'a DirectionalValve,
    /// The black-box CBVs of both lines.
    pub cbv: &'a BlackBoxCbv,
    /// The shock and make-up valves of each chamber.
    pub ports: &'a PortValves,
    /// The supply.
    pub supply: &'a ConstantPressureSupply,
}

/// The flows of a pressure-compensated sub-system (paper IV Fig. 3, eq.
/// 30-33) at pressures `p` [Pa] (p1 line B, p2 and p3 the actuator's
/// chambers, p4 line A), spool `u`, capacitances `c` [m^3/Pa], the volume
/// flows the actuator's motion draws from p2 and pushes into p3
/// `displaced` [m^3/s], and the internal leakage p2 -> p3 `q_leak` [m^3/s].
/// Shared by the jib cylinders and (model `ahc`) the winch motor.
#[inline]
pub fn pc_flows(
    valves: PcValves,
    p: &[f64; 4],
    u: f64,
    c: [f64; 4],
    displaced: (f64, f64),
    q_leak: f64,
) -> Flows<4> {
    let (ps, pt) = (valves.supply.pressure, valves.supply.tank_pressure);
    // Port A -> p4, port B -> p1; LS and compensator paper IV eq. 10-11.
    let dcv = dcv_flows(u, ps, pt, p[3], p[0], valves.dcv);
    // CBV1 holds the piston side, piloted by the rod line p4; CBV2 the
    // rod side, piloted by the piston line p1 (paper IV eq. 30-33).
    let cbv1 = blackbox_cbv_flow(p[0], p[1], p[3], valves.cbv);
    let cbv2 = blackbox_cbv_flow(p[3], p[2], p[0], valves.cbv);
    let ports = chamber_ports(p[1], p[2], pt, valves.ports);
    let rates = [
        (dcv.q_b - cbv1.q) / c[0],
        (cbv1.q - displaced.0 - q_leak + ports[0].net_inflow()) / c[1],
        (cbv2.q + displaced.1 + q_leak + ports[1].net_inflow()) / c[2],
        (dcv.q_a - cbv2.q) / c[3],
    ];
    Flows {
        rates,
        capacitance: c,
        dcv,
        cbv: [cbv1, cbv2],
        q_leak,
        ports,
    }
}
