//! Hydraulic component library: pure functions and small state structs for
//! the fluid, orifices, volumes, the cylinder, the main spool dynamics, the
//! pressure compensated directional control valve (DCV), the counterbalance
//! valve (CBV), the supply, a relief valve and a variable-displacement pump
//! (pressure compensated or load sensing, seed 002) with its flow limit, a
//! constant-pressure line's fall when its pump saturates ([`saturation`]),
//! and the shock and anti-cavitation make-up valves of an actuator port
//! ([`port_valves`]).
//!
//! Two CBV models return the same [`CbvFlow`]: the semi-physical pressure
//! balance of paper III ([`counterbalance`], the engine's default, used by
//! the boom) and the black-box pressure-ratio model of paper IV §4.2
//! ([`cbv_blackbox`]: `mu_P = p_x/p_L`, `mu_L`, corrected cracking line
//! eq. 29, flow `A s^n` eq. 19-22, Table 8). [`CbvModel`] (parameter value
//! 0 = paper III, 1 = paper IV), [`cbv_flow_with`] and [`SelectableCbv`]
//! select between them. The paper IV equations were reconstructed from
//! OCR-damaged text; the readings (eq. 29's second term taken as
//! `C2 mu_P^2`, Table 8's A0, A1 in l/min) are stated in [`cbv_blackbox`].
//!
//! Conventions (all files): SI units, gauge pressures in Pa (tank = 0 Pa),
//! flows in m^3/s, forces in N, powers in W. Every equation cites the seed
//! document it comes from:
//! - seed 000, paper II: Bak & Hansen, "Analysis and modeling of a pressure
//!   compensated proportional directional control valve" (DCV model, eq. 1-13,
//!   Table 1).
//! - seed 000, paper III: Bak & Hansen, "Model Based Design Optimization of
//!   Operational Reliability in Offshore Boom Cranes" (eq. 4-19, Tables 1-2).
//! - seed 000, paper IV: Bak & Hansen, "Analysis of Offshore Knuckle Boom
//!   Crane — Part One" (black-box CBV, §4.2 and §5.2, eq. 12-22, 29-33,
//!   Tables 5 and 8).
//! - seed 002: Stribeck friction, eq. 2.7-2.10; pump, §3.1.5 and Appendix B;
//!   the plain 4/3 DCV, §3.1.3.
//!
//! Port mapping of the DCV (see [`dcv`]): the edge names follow paper II
//! (P-B opens for positive spool), and valve port **B feeds the piston side**
//! (through the CBV), port **A the rod side**. Positive spool = lifting.

pub mod cbv_blackbox;
pub mod counterbalance;
pub mod cylinder;
pub mod dcv;
pub mod fluid;
pub mod frequency_response;
pub mod orifice;
pub mod port_valves;
pub mod pump;
pub mod relief;
pub mod saturation;
pub mod spool;
pub mod supply;
pub mod volume;

pub use cbv_blackbox::{
    blackbox_cbv_flow, blackbox_point, cbv_flow_with, cracking_line, original_cracking_line, BlackBoxCbv,
    BlackBoxPoint, CbvModel, SelectableCbv,
};
pub use counterbalance::{
    cbv_flow, cbv_opening, check_opening, check_valve_opening, CbvFlow, CounterbalanceValve,
};
pub use cylinder::{Cylinder, CylinderFriction};
pub use dcv::{
    apply_command_deadband, compensated_pressure, compensator_flow, compensator_opening, dcv_flows,
    dcv_flows_with_gallery, edge_openings, full_compensator_rate, load_sensing_pressure,
    overlap_compensated_command, uncompensated_dcv_flows, DcvFlows, DirectionalValve, EdgeOpenings,
};
pub use fluid::Fluid;
pub use orifice::{flow_coefficient_from_nominal, orifice_flow, orifice_flow_derivative, orifice_power_loss};
pub use port_valves::{port_flow, MakeupValve, PortFlow, PortValves, ShockValve};
pub use pump::{PumpState, VariablePump};
pub use relief::{relief_flow, relief_opening, ReliefValve};
pub use saturation::flow_limited_pressure;
pub use spool::{SpoolDynamics, SpoolState, SpoolStepCoefficients};
pub use supply::ConstantPressureSupply;
pub use volume::{clamp_cavitation, compression_energy, pressure_rate, Cavitation};
