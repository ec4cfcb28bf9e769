//! The hydraulic circuit of paper III (seed 000, Fig. 2 and Fig. 7):
//! constant-pressure supply → pressure-compensated DCV → line p1 → CBV with
//! check valve (on the cylinder) → piston chamber p2; DCV port A → line and
//! rod chamber p3, which also pilots the CBV.
//!
//! Port mapping (engine::hydraulics::dcv): port B feeds the piston side
//! through the CBV, port A the rod side; positive spool lifts.
//!
//! States: p1, p2, p3 and the gallery pressure p_c of the full compensator
//! (paper II eq. 13; constant and unused with the ideal compensator of
//! paper III eq. 18).

use super::params::BoomParams;
use engine::hydraulics::{
    cbv_flow, dcv_flows, dcv_flows_with_gallery, full_compensator_rate, CbvFlow, DcvFlows,
};

/// Number of hydraulic states.
pub const STATES: usize = 4;
/// Index of p1 (line between DCV port B and the CBV).
pub const P1: usize = 0;
/// Index of p2 (piston chamber).
pub const P2: usize = 1;
/// Index of p3 (rod chamber and line to DCV port A).
pub const P3: usize = 2;
/// Index of p_c (gallery of the full compensator).
pub const PC: usize = 3;

/// Everything that flows at one instant.
#[derive(Clone, Copy, Debug)]
pub struct CircuitFlows {
    /// DCV flows and losses.
    pub dcv: DcvFlows,
    /// CBV / check valve flows and loss.
    pub cbv: CbvFlow,
    /// Hydraulic capacitances of the p1, p2, p3 volumes, V/beta (+ hose wall compliance) [m^3/Pa].
    pub capacitance: [f64; 3],
    /// Internal leakage from the piston to the rod chamber [m^3/s].
    pub q_leak: f64,
    /// State derivatives [Pa/s].
    pub rates: [f64; STATES],
}

/// Pressure rates and flows at state `p` with spool position `u_spool`,
/// stroke `x` [m] and stroke rate `v` [m/s].
#[inline]
pub fn circuit_flows(prm: &BoomParams, p: &[f64; STATES], u_spool: f64, x: f64, v: f64) -> CircuitFlows {
    let (ps, pt) = (prm.supply.pressure, prm.supply.tank_pressure);
    let full = prm.dcv.compensator_model >= 0.5;
    let dcv = if full {
        dcv_flows_with_gallery(u_spool, ps, pt, p[P3], p[P1], p[PC], &prm.dcv)
    } else {
        dcv_flows(u_spool, ps, pt, p[P3], p[P1], &prm.dcv)
    };
    let cbv = cbv_flow(p[P1], p[P2], p[P3], &prm.cbv);
    let cyl = &prm.cylinder;
    let (v2, v3c) = cyl.chamber_volumes(x);
    let v1 = prm.hoses.piston_line_volume;
    let v3 = v3c + prm.hoses.rod_line_volume;
    let beta = prm.fluid.bulk_modulus;
    let hose = prm.hoses.compliance;
    let c = [v1 / beta + hose, v2 / beta, v3 / beta + hose];
    let ap = cyl.piston_area();
    let aa = cyl.rod_side_area();
    let q_leak = cyl.leakage_flow(p[P2], p[P3]);
    // Paper III eq. (7): the line p1 between DCV and CBV (capacitance V/beta,
    // plus the hose wall compliance when one is set).
    let dp1 = (dcv.q_b - cbv.q) / c[0];
    // Paper III eq. (10): piston side, Q1 = CBV flow, dV/dt = v A_p; minus internal leakage.
    let dp2 = (cbv.q - v * ap - q_leak) / c[1];
    // Paper III eq. (11): rod side, inflow from port A, dV/dt = -v phi A_p; plus internal leakage.
    let dp3 = (dcv.q_a + v * aa + q_leak) / c[2];
    // Paper II eq. (13): gallery of the full compensator.
    let dpc = if full {
        full_compensator_rate(ps, p[PC], dcv.p_ls, dcv.q_meter, beta, &prm.dcv)
    } else {
        0.0
    };
    CircuitFlows {
        dcv,
        cbv,
        capacitance: c,
        q_leak,
        rates: [dp1, dp2, dp3, dpc],
    }
}
