//! Pressure compensated proportional 4/3 directional control valve (DCV):
//! spool edge openings (paper II eq. (2)-(5), Table 1), edge flows (paper II
//! eq. (6) = paper III eq. (4)), load sensing (paper II eq. (8) / paper III
//! eq. (19)), ideal compensator (paper III eq. (18)) and full compensator
//! (paper II eq. (9)-(13)); all seed 000.
//!
//! # Port mapping and sign conventions (DESIGN choice)
//! The edge names and opening functions are exactly those of paper II:
//! the metering edge **P-B and the return edge A-T open for positive spool**,
//! P-A and B-T for negative spool. In the crane circuit of paper III positive
//! command lifts the load and pressurises the piston side (paper III eq. (19):
//! `p_LS = p2` for `u > 0`). Hence:
//! - valve port **B -> line p1 -> CBV -> piston side** (p2);
//! - valve port **A -> rod side** (p3);
//! - `u_spool > 0`: P->B (piston side fed), A->T (rod side drained): lifting / extending;
//! - `u_spool < 0`: P->A (rod side fed), B->T (piston side drained through the CBV): lowering.
//!
//! Flows `q_a`, `q_b` are positive OUT of the valve into the ports, `q_p`
//! positive from the supply into the valve, `q_t` positive from the valve to
//! the tank. Pressures are gauge, Pa.

use super::orifice::orifice_flow;
use super::spool::SpoolDynamics;

crate::parameters! {
    /// Pressure compensated 4/3 DCV (Sauer-Danfoss PVG32 type).
    pub struct DirectionalValve {
        /// Flow coefficient of the fully open P-A metering edge.
        cv_pa: "m^3/(s*Pa^0.5)" = 2.0e-6, [1.0e-8, 1.0e-4],
            "seed 000 paper III Table 2 (C_v = 2e-6; reproduces K_v1 = 7.4, K_v2 = 4.3 of eq. 29)";
        /// Flow coefficient of the fully open P-B metering edge.
        cv_pb: "m^3/(s*Pa^0.5)" = 2.0e-6, [1.0e-8, 1.0e-4], "seed 000 paper III Table 2";
        /// Flow coefficient of the fully open A-T return edge. (Paper III's
        /// design variable "C_v,AT" is the return edge of the piston side:
        /// in the boom, port B feeds the piston side, so that is `cv_bt`.)
        cv_at: "m^3/(s*Pa^0.5)" = 2.0e-6, [1.0e-8, 1.0e-4],
            "seed 000 paper III Table 2; design range [0.5e-6, 2e-6] in paper III §5.2";
        /// Flow coefficient of the fully open B-T return edge: in the boom the
        /// piston side's return edge when lowering, paper III §5.2's design
        /// variable C_v,AT (its A is the piston side).
        cv_bt: "m^3/(s*Pa^0.5)" = 2.0e-6, [1.0e-8, 1.0e-4],
            "seed 000 paper III Table 2; design range [0.5e-6, 2e-6] in paper III §5.2";
        /// Overlap OL_PB of the P-B metering edge (normalised spool position, > 0).
        ol_pb: "-" = 0.1, [0.0, 0.5], "seed 000 paper II Table 1 (paper III Table 2: overlap 10 %)";
        /// Underlap UL_AT of the A-T return edge (normalised spool position, <= 0).
        ul_at: "-" = -0.05, [-0.5, 0.0], "seed 000 paper II Table 1";
        /// Overlap OL_PA of the P-A metering edge (normalised spool position, signed, <= 0).
        ol_pa: "-" = -0.1, [-0.5, 0.0], "seed 000 paper II Table 1";
        /// Underlap UL_BT of the B-T return edge (normalised spool position, >= 0).
        ul_bt: "-" = 0.05, [0.0, 0.5], "seed 000 paper II Table 1";
        /// Nominal pressure drop p0 across the metering edge kept by the
        /// compensator (= pre-compression of the compensator spring).
        p0: "Pa" = 7.0e5, [1.0e5, 3.0e6], "seed 000 paper III Table 2 and §2; paper II §3";
        /// Half width of the regularised region of every edge orifice.
        dp_laminar: "Pa" = 1.0e4, [1.0, 1.0e6],
            "assumption: 1.4 % of p0, so it only alters edge flows below 0.1 bar drop while keeping the orifice slope finite (max 1.25 C_v/sqrt(dp_laminar))";
        /// Dead band of the electro-hydraulic actuation on the command (fraction of full command).
        command_deadband: "-" = 0.0, [0.0, 0.5],
            "assumption: none beyond the spool overlaps of paper II Table 1; a cause in the diagnosis library";
        /// Compensator model: 0 = ideal algebraic compensator (paper III eq. 18),
        /// 1 = full compensator with its own pressure state (paper II eq. 9-13).
        compensator_model: "-" = 0.0, [0.0, 1.0],
            "seed 000 (papers III/IV use the ideal model, avoiding the stiff compensator volume)";
        /// Width of spool stroke (normalised) over which every edge's
        /// opening is rounded: the clamped law averaged over that window
        /// (`smoothed_edge_openings`); 0 = the clamped law of paper II eq. 2-5.
        opening_smoothing: "-" = 0.0, [0.0, 0.2],
            "seed 000 paper II eq. 2-5 (clamped, piecewise linear); > 0 is the smooth formulation of a real spool's rounded edges and clearances (issue 11's formulation-variant plant), not a cause of the diagnosis library";
        /// Full compensator: normalised spring stiffness K_c (paper II eq. 9-10).
        k_c: "Pa" = 1.0e5, [1.0e3, 1.0e7], "seed 000 paper II §3 (K_c = 1e5 Pa/-)";
        /// Full compensator: flow coefficient C_c of the compensator orifice (paper II eq. 12).
        cv_c: "m^3/(s*Pa^0.5)" = 1.9e-6, [1.0e-8, 1.0e-4],
            "seed 000 paper II §3 (C_c = 1.9e-6, identical to the spool edge values there)";
        /// Full compensator: volume V_c between compensator and main spool (paper II eq. 13).
        v_c: "m^3" = 1.0e-5, [1.0e-7, 1.0e-3],
            "assumption: ~10 cm^3 of channel in a PVG32-size valve; paper II gives no value and seed 000 calls it a very small, stiff volume";
        groups {
            /// Main spool dynamics (paper II eq. 1 / paper III eq. 17).
            spool: SpoolDynamics;
        }
    }
}

/// Dead-band (overlap) compensation, seed 000 paper V §4: the command [-]
/// that opens a metering edge of overlap `overlap` [-] (> 0) to `opening`
/// [-] (signed), inverting `edge_openings`' u = OL + (1 - OL) o, the
/// overlap reached over the first 0.5 % of opening so the command stays
/// continuous through zero. With zero overlap it is `opening` itself.
#[inline]
pub fn overlap_compensated_command(opening: f64, overlap: f64) -> f64 {
    let o = opening.abs();
    opening.signum() * (overlap * (o / 0.005).min(1.0) + (1.0 - overlap) * o)
}

/// Command after the actuation dead band `d` (-): zero for |u| <= d, then
/// rising linearly to +-1 at |u| = 1, so full command still opens fully.
#[inline]
pub fn apply_command_deadband(u: f64, d: f64) -> f64 {
    if d <= 0.0 {
        return u;
    }
    let m = (u.abs() - d).max(0.0) / (1.0 - d);
    m.copysign(u)
}

/// Relative openings (-) of the four spool edges, each in [0, 1].
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct EdgeOpenings {
    /// Metering edge P-A (opens for negative spool).
    pub pa: f64,
    /// Metering edge P-B (opens for positive spool).
    pub pb: f64,
    /// Return edge A-T (open at centre, opens further for positive spool).
    pub at: f64,
    /// Return edge B-T (open at centre, opens further for negative spool).
    pub bt: f64,
}

/// Flows (m^3/s), pressures (Pa) and losses (W) of the DCV at one instant.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct DcvFlows {
    /// Flow out of the valve into port A (rod side), negative when returning.
    pub q_a: f64,
    /// Flow out of the valve into port B (piston side via the CBV), negative when returning.
    pub q_b: f64,
    /// Flow from the supply into the valve (through the compensator), >= 0.
    pub q_p: f64,
    /// Flow from the valve to the tank (both return edges).
    pub q_t: f64,
    /// Flow from the compensated gallery through the metering edges, >= 0.
    /// Equal to `q_p` for the ideal compensator; for the full compensator
    /// `q_p - q_meter` charges the gallery volume (paper II eq. 13).
    pub q_meter: f64,
    /// Compensated (gallery) pressure p_comp upstream of the metering edges.
    pub p_comp: f64,
    /// Load sensing pressure p_LS.
    pub p_ls: f64,
    /// Throttling loss of the compensator, `(p_supply - p_comp) q_p`, W.
    pub loss_compensator: f64,
    /// Throttling loss of the metering edges, W.
    pub loss_meter: f64,
    /// Throttling loss of the return edges, W.
    pub loss_return: f64,
    /// Edge openings used.
    pub openings: EdgeOpenings,
}

/// Edge openings as functions of the normalised spool position `u_spool`
/// (-), paper II eq. (2)-(5), seed 000, with the signed overlaps/underlaps of
/// paper II Table 1 (`ol_pb > 0`, `ul_at < 0`, `ol_pa < 0`, `ul_bt > 0`):
///
/// - (2) `u_PB = (u - OL_PB)/(1 - OL_PB)` for `u >= OL_PB`, else 0;
/// - (3) `u_AT = 0` for `u < UL_AT`;
///   `(u - UL_AT) OL_PB / ((1 - OL_PB)(2 OL_PB - UL_AT))` for `UL_AT <= u < 2 OL_PB`;
///   `(u - OL_PB)/(1 - OL_PB)` for `u >= 2 OL_PB`;
/// - (4) `u_PA = -(u - OL_PA)/(1 + OL_PA)` for `u <= OL_PA`, else 0;
/// - (5) `u_BT = 0` for `u > UL_BT`;
///   `(u - UL_BT) OL_PA / ((1 + OL_PA)(UL_BT - 2 OL_PA))` for `2 OL_PA < u <= UL_BT`;
///   `-(u - OL_PA)/(1 + OL_PA)` for `u <= 2 OL_PA`.
///
/// OCR reconstruction: the denominators of (4)-(5) are `1 + OL_PA` (OL_PA is
/// negative), the only choice that gives `u_PA(-1) = 1` and makes (5)
/// continuous at `2 OL_PA`. Results are clamped to [0, 1].
#[inline]
pub fn edge_openings(u_spool: f64, v: &DirectionalValve) -> EdgeOpenings {
    let u = u_spool;
    let (olb, ula, ola, ulb) = (v.ol_pb, v.ul_at, v.ol_pa, v.ul_bt);
    // (2)
    let pb = if u < olb { 0.0 } else { (u - olb) / (1.0 - olb) };
    // (3)
    let at = if u < ula {
        0.0
    } else if u < 2.0 * olb {
        (u - ula) * olb / ((1.0 - olb) * (2.0 * olb - ula))
    } else {
        (u - olb) / (1.0 - olb)
    };
    // (4)
    let pa = if u > ola { 0.0 } else { -(u - ola) / (1.0 + ola) };
    // (5)
    let bt = if u > ulb {
        0.0
    } else if u > 2.0 * ola {
        (u - ulb) * ola / ((1.0 + ola) * (ulb - 2.0 * ola))
    } else {
        -(u - ola) / (1.0 + ola)
    };
    EdgeOpenings {
        pa: pa.clamp(0.0, 1.0),
        pb: pb.clamp(0.0, 1.0),
        at: at.clamp(0.0, 1.0),
        bt: bt.clamp(0.0, 1.0),
    }
}

/// Load sensing pressure, Pa (paper II eq. (8), paper III eq. (19), seed 000):
/// `p_A` for `u < 0`, `p_B` for `u > 0`, 0 at `u = 0`. `p_a`, `p_b` are the
/// valve port pressures (Pa). With the port mapping of this module, `p_b` is
/// the pressure of line p1 to the CBV; paper III eq. (19) writes the cylinder
/// pressure p2, which differs from p1 by the check-valve drop while lifting.
#[inline]
pub fn load_sensing_pressure(u_spool: f64, p_a: f64, p_b: f64) -> f64 {
    if u_spool > 0.0 {
        p_b
    } else if u_spool < 0.0 {
        p_a
    } else {
        0.0
    }
}

/// Compensated pressure of the ideal compensator, Pa (paper III eq. (18), seed 000):
/// `p_LS + p0` if `p0 < p_s - p_LS` (normal operation), `p_s` if
/// `0 <= p_s - p_LS <= p0` (saturation), `p_LS` if `p_s - p_LS < 0` (built-in
/// check valve: no reverse flow into the supply).
#[inline]
pub fn compensated_pressure(p_supply: f64, p_ls: f64, p0: f64) -> f64 {
    let margin = p_supply - p_ls;
    if margin > p0 {
        p_ls + p0
    } else if margin >= 0.0 {
        p_supply
    } else {
        p_ls
    }
}

/// Opening of the full compensator, - in [0, 1] (paper II eq. (10), seed 000):
/// `u_c = (p_LS + p0 + K_c - p_c)/K_c`, from the spool equilibrium
/// `p_c = p_LS + p0 + (1 - u_c) K_c` (eq. 9). Pressures in Pa.
#[inline]
pub fn compensator_opening(p_ls: f64, p_c: f64, v: &DirectionalValve) -> f64 {
    ((p_ls + v.p0 + v.k_c - p_c) / v.k_c).clamp(0.0, 1.0)
}

/// Flow through the full compensator from the supply into the gallery,
/// m^3/s (paper II eq. (12), seed 000): `Q_c = u_c C_c sqrt(p_s - p_c)`.
/// Assumption: never negative, because the compensator of the PVG32 has a
/// built-in check valve function (paper III, comment on eq. 18).
#[inline]
pub fn compensator_flow(p_supply: f64, p_c: f64, p_ls: f64, v: &DirectionalValve) -> f64 {
    let uc = compensator_opening(p_ls, p_c, v);
    orifice_flow(uc, v.cv_c, p_supply - p_c, v.dp_laminar).max(0.0)
}

/// Rate of the gallery pressure p_c of the full compensator, Pa/s (paper II
/// eq. (13), seed 000): `dp_c/dt = beta/V_c (Q_c - Q_PB/PA)` with `Q_c` from
/// [`compensator_flow`] and `q_meter` (m^3/s) the metering edge flow
/// ([`DcvFlows::q_meter`]). `bulk_modulus` in Pa.
#[inline]
pub fn full_compensator_rate(
    p_supply: f64,
    p_c: f64,
    p_ls: f64,
    q_meter: f64,
    bulk_modulus: f64,
    v: &DirectionalValve,
) -> f64 {
    bulk_modulus / v.v_c * (compensator_flow(p_supply, p_c, p_ls, v) - q_meter)
}

/// Edge flows for a given gallery pressure `p_comp` (Pa) upstream of the
/// metering edges; `q_p` is left equal to the metering flow and the
/// compensator loss to zero (filled in by the callers below).
#[inline]
fn edge_flows(
    o: EdgeOpenings,
    p_comp: f64,
    p_tank: f64,
    p_a: f64,
    p_b: f64,
    v: &DirectionalValve,
) -> DcvFlows {
    let dpl = v.dp_laminar;
    // Metering edges (paper II eq. 6). No flow back from a port into the
    // gallery: assumption, the check-valve function of paper III eq. (18)
    // third case (for the active edge p_comp >= p_LS already guarantees it).
    let q_pa = orifice_flow(o.pa, v.cv_pa, p_comp - p_a, dpl).max(0.0);
    let q_pb = orifice_flow(o.pb, v.cv_pb, p_comp - p_b, dpl).max(0.0);
    // Return edges (paper II eq. 6), positive from port to tank.
    let q_at = orifice_flow(o.at, v.cv_at, p_a - p_tank, dpl);
    let q_bt = orifice_flow(o.bt, v.cv_bt, p_b - p_tank, dpl);
    let q_meter = q_pa + q_pb;
    DcvFlows {
        q_a: q_pa - q_at,
        q_b: q_pb - q_bt,
        q_p: q_meter,
        q_t: q_at + q_bt,
        q_meter,
        p_comp,
        p_ls: 0.0,
        loss_compensator: 0.0,
        loss_meter: q_pa * (p_comp - p_a) + q_pb * (p_comp - p_b),
        loss_return: q_at * (p_a - p_tank) + q_bt * (p_b - p_tank),
        openings: o,
    }
}

/// Number of Gauss-Legendre points of [`smoothed_edge_openings`].
const SMOOTHING_POINTS: usize = 5;

/// Five-point Gauss-Legendre nodes on [-1, 1] and their weights (exact for
/// polynomials to degree 9; Abramowitz & Stegun Table 25.4).
const GAUSS_5: [(f64, f64); SMOOTHING_POINTS] = [
    (0.0, 0.568_888_888_888_888_9),
    (-0.538_469_310_105_683_1, 0.478_628_670_499_366_5),
    (0.538_469_310_105_683_1, 0.478_628_670_499_366_5),
    (-0.906_179_845_938_664, 0.236_926_885_056_189_1),
    (0.906_179_845_938_664, 0.236_926_885_056_189_1),
];

/// The edges' openings with every corner of the clamped law rounded over
/// `v.opening_smoothing` (w) of spool stroke: the mean of
/// [`edge_openings`] over [u - w/2, u + w/2] (a box filter, as rounded
/// spool edges and their clearance spread the onset of flow over a band
/// of stroke), by five-point Gauss-Legendre; on the linear stretches away
/// from a corner the mean is the law itself. w = 0 is [`edge_openings`]
/// exactly.
#[inline]
pub fn smoothed_edge_openings(u_spool: f64, v: &DirectionalValve) -> EdgeOpenings {
    let w = v.opening_smoothing;
    if w <= 0.0 {
        return edge_openings(u_spool, v);
    }
    let mut o = EdgeOpenings::default();
    for (x, weight) in GAUSS_5 {
        let e = edge_openings(u_spool + 0.5 * w * x, v);
        let k = 0.5 * weight;
        o.pa += k * e.pa;
        o.pb += k * e.pb;
        o.at += k * e.at;
        o.bt += k * e.bt;
    }
    o
}

/// DCV flows with the IDEAL compensator (paper III eq. (18)-(19), seed 000),
/// whatever `v.compensator_model` says (the full compensator needs its
/// pressure state: use [`dcv_flows_with_gallery`]).
///
/// `u_spool` (-), `p_supply`, `p_tank`, `p_a` (port A = rod side), `p_b`
/// (port B = piston side line p1), all Pa. While not saturated the metering
/// edge sees exactly `p0`, so its flow is `u_edge C_v sqrt(p0)` independent
/// of the load (paper III eq. 26).
#[inline]
pub fn dcv_flows(
    u_spool: f64,
    p_supply: f64,
    p_tank: f64,
    p_a: f64,
    p_b: f64,
    v: &DirectionalValve,
) -> DcvFlows {
    let o = smoothed_edge_openings(u_spool, v);
    let p_ls = load_sensing_pressure(u_spool, p_a, p_b);
    let p_comp = compensated_pressure(p_supply, p_ls, v.p0);
    let mut f = edge_flows(o, p_comp, p_tank, p_a, p_b, v);
    f.p_ls = p_ls;
    f.loss_compensator = (p_supply - p_comp) * f.q_p;
    f
}

/// Flows of a plain (uncompensated) 4/3 DCV: the metering edges see the
/// supply pressure directly, so the flow depends on the load (seed 002
/// §3.1.3: the SimHydraulics 4-way valve "by maximum area and opening", its
/// area linear in the opening). Edges, ports and signs as in [`dcv_flows`];
/// `p_comp` is the supply pressure, `p_ls` the active port's pressure, no
/// compensator loss.
#[inline]
pub fn uncompensated_dcv_flows(
    u_spool: f64,
    p_supply: f64,
    p_tank: f64,
    p_a: f64,
    p_b: f64,
    v: &DirectionalValve,
) -> DcvFlows {
    let o = smoothed_edge_openings(u_spool, v);
    let mut f = edge_flows(o, p_supply, p_tank, p_a, p_b, v);
    f.p_ls = load_sensing_pressure(u_spool, p_a, p_b);
    f
}

/// DCV flows with the FULL compensator (paper II eq. (9)-(13), seed 000) at
/// the gallery pressure state `p_c` (Pa), integrated by the caller with
/// `dp_c/dt = beta/V_c (q_p - q_meter)` (= [`full_compensator_rate`]).
/// Arguments and sign conventions as in [`dcv_flows`]; `q_p` is the
/// compensator flow (eq. 12).
#[inline]
pub fn dcv_flows_with_gallery(
    u_spool: f64,
    p_supply: f64,
    p_tank: f64,
    p_a: f64,
    p_b: f64,
    p_c: f64,
    v: &DirectionalValve,
) -> DcvFlows {
    let o = smoothed_edge_openings(u_spool, v);
    let p_ls = load_sensing_pressure(u_spool, p_a, p_b);
    let mut f = edge_flows(o, p_c, p_tank, p_a, p_b, v);
    f.p_ls = p_ls;
    f.q_p = compensator_flow(p_supply, p_c, p_ls, v);
    f.loss_compensator = (p_supply - p_c) * f.q_p;
    f
}

#[cfg(test)]
mod tests {
    use super::*;

    const PS: f64 = 210.0e5;

    /// The smoothed law: w = 0 is the clamped law bit for bit; more than
    /// w/2 from a corner it is the law (the mean of a linear stretch, to
    /// 1e-12); at the P-B edge's onset (10 % overlap) it opens before the
    /// overlap, stays shut below it by more than w/2, and at the corner
    /// itself is near the box mean s w / 8 of the ramp (within 6 %: five
    /// Gauss points on a kink); it is continuous across the corner.
    #[test]
    fn the_smoothed_opening_rounds_only_the_corners() {
        let clamped = DirectionalValve::default();
        for u in [-0.7, -0.1, -0.03, 0.0, 0.08, 0.1, 0.35] {
            assert_eq!(smoothed_edge_openings(u, &clamped), edge_openings(u, &clamped));
        }
        let w = 0.04;
        let v = DirectionalValve {
            opening_smoothing: w,
            ..DirectionalValve::default()
        };
        for u in [0.5, 0.9, -0.5] {
            let (a, b) = (smoothed_edge_openings(u, &v), edge_openings(u, &v));
            assert!((a.pb - b.pb).abs() < 1e-12 && (a.pa - b.pa).abs() < 1e-12, "{u}");
        }
        let olb = v.ol_pb;
        let slope = 1.0 / (1.0 - olb);
        assert_eq!(smoothed_edge_openings(olb - 0.6 * w, &v).pb, 0.0);
        assert!(smoothed_edge_openings(olb - 0.25 * w, &v).pb > 0.0);
        let corner = smoothed_edge_openings(olb, &v).pb;
        assert!((corner / (slope * w / 8.0) - 1.0).abs() < 0.06, "{corner}");
        let step = 1e-7;
        let jump =
            (smoothed_edge_openings(olb + step, &v).pb - smoothed_edge_openings(olb - step, &v).pb).abs();
        assert!(jump < 2.0 * slope * step, "{jump}");
    }

    fn close(a: f64, b: f64, tol: f64) -> bool {
        (a - b).abs() <= tol
    }

    #[test]
    fn openings_fig4_sample_points() {
        let v = DirectionalValve::default();
        // Exact rational values of eq. (2)-(5) with Table 1: rounding only (1e-12).
        let t = 1e-12;
        let o = edge_openings(0.0, &v);
        assert_eq!((o.pa, o.pb), (0.0, 0.0));
        // Return edges open at centre: 0.05*0.1/(0.9*0.25) = 1/45.
        assert!(close(o.at, 1.0 / 45.0, t) && close(o.bt, 1.0 / 45.0, t), "{o:?}");
        // Overlap region of P-B up to 0.1, of P-A down to -0.1.
        assert_eq!(edge_openings(0.1, &v).pb, 0.0);
        assert_eq!(edge_openings(0.09, &v).pb, 0.0);
        assert_eq!(edge_openings(-0.1, &v).pa, 0.0);
        assert_eq!(edge_openings(-0.09, &v).pa, 0.0);
        // Linear slope 1/(1-OL) = 1/0.9.
        assert!(close(edge_openings(0.55, &v).pb, 0.5, t));
        assert!(close(edge_openings(-0.55, &v).pa, 0.5, t));
        assert!(close(
            edge_openings(0.3, &v).pb - edge_openings(0.2, &v).pb,
            0.1 / 0.9,
            t
        ));
        // Fully open at the spool ends.
        let o = edge_openings(1.0, &v);
        assert!(close(o.pb, 1.0, t) && close(o.at, 1.0, t) && o.pa == 0.0 && o.bt == 0.0);
        let o = edge_openings(-1.0, &v);
        assert!(close(o.pa, 1.0, t) && close(o.bt, 1.0, t) && o.pb == 0.0 && o.at == 0.0);
        // A-T closes at the underlap -0.05, B-T at +0.05.
        assert_eq!(edge_openings(-0.05, &v).at, 0.0);
        assert!(edge_openings(-0.049, &v).at > 0.0);
        assert_eq!(edge_openings(0.051, &v).bt, 0.0);
        assert!(edge_openings(0.049, &v).bt > 0.0);
        // From 2 OL_PB the return edge opens along with the metering edge.
        let o = edge_openings(0.2, &v);
        assert!(close(o.at, 0.1 / 0.9, t) && close(o.pb, 0.1 / 0.9, t));
        let o = edge_openings(0.7, &v);
        assert!(close(o.at, o.pb, t));
    }

    #[test]
    fn openings_bounded_continuous_and_symmetric() {
        let v = DirectionalValve::default();
        let n = 20000;
        let mut prev = edge_openings(-1.2, &v);
        for i in 1..=n {
            let u = -1.2 + 2.4 * i as f64 / n as f64;
            let o = edge_openings(u, &v);
            for (a, b) in [(o.pa, prev.pa), (o.pb, prev.pb), (o.at, prev.at), (o.bt, prev.bt)] {
                assert!((0.0..=1.0).contains(&a));
                // Max slope 1/0.9 per unit spool; step 1.2e-4 -> jump < 2e-4.
                assert!((a - b).abs() < 2.0e-4, "discontinuity at u = {u}");
            }
            prev = o;
            // Table 1 is mirror symmetric: P-B(u) = P-A(-u), A-T(u) = B-T(-u).
            let m = edge_openings(-u, &v);
            assert!(close(o.pb, m.pa, 1e-12) && close(o.at, m.bt, 1e-12));
        }
    }

    #[test]
    fn load_sensing_and_compensated_pressure() {
        assert_eq!(load_sensing_pressure(0.5, 1.0, 2.0), 2.0);
        assert_eq!(load_sensing_pressure(-0.5, 1.0, 2.0), 1.0);
        assert_eq!(load_sensing_pressure(0.0, 1.0, 2.0), 0.0);
        assert_eq!(compensated_pressure(PS, 100.0e5, 7.0e5), 107.0e5);
        assert_eq!(compensated_pressure(PS, 205.0e5, 7.0e5), PS);
        assert_eq!(compensated_pressure(PS, 215.0e5, 7.0e5), 215.0e5);
    }

    #[test]
    fn metering_flow_independent_of_load() {
        let v = DirectionalValve::default();
        let u = 0.6;
        let expect = edge_openings(u, &v).pb * v.cv_pb * v.p0.sqrt();
        for &pb in &[0.0, 3.0e6, 1.0e7, 1.5e7, 2.0e7] {
            let f = dcv_flows(u, PS, 0.0, 1.0e6, pb, &v);
            assert!(
                (f.q_b - expect).abs() <= 1e-9 * expect,
                "p_b {pb}: {} {expect}",
                f.q_b
            );
            assert_eq!(f.q_p, f.q_b);
        }
        // Same for lowering through P-A (rod side fed).
        let expect = edge_openings(-u, &v).pa * v.cv_pa * v.p0.sqrt();
        for &pa in &[0.0, 5.0e6, 1.8e7] {
            let f = dcv_flows(-u, PS, 0.0, pa, 1.0e7, &v);
            assert!((f.q_a - expect).abs() <= 1e-9 * expect);
        }
    }

    #[test]
    fn feedforward_gains_reproduce_eq29() {
        // Paper III eq. (26)-(29): K_v = A/(C_v sqrt(p0)); Table 2 gives 7.4
        // and 4.3 (2 digits, so 1.5 % tolerance). This pins C_v = 2e-6.
        let v = DirectionalValve::default();
        let ap = std::f64::consts::PI / 4.0 * 0.125f64.powi(2);
        let phi = 1.0 - (0.08f64 / 0.125).powi(2);
        let qmax = v.cv_pb * v.p0.sqrt();
        assert!(((ap / qmax) - 7.4).abs() < 0.015 * 7.4, "{}", ap / qmax);
        assert!(
            ((phi * ap / qmax) - 4.3).abs() < 0.015 * 4.3,
            "{}",
            phi * ap / qmax
        );
    }

    #[test]
    fn saturation_and_no_reverse_flow() {
        let v = DirectionalValve::default();
        let u = 1.0;
        let nominal = v.cv_pb * v.p0.sqrt();
        // p_s - p_LS = 2 bar < p0: the flow drops to C_v sqrt(2e5).
        let f = dcv_flows(u, PS, 0.0, 0.0, PS - 2.0e5, &v);
        assert_eq!(f.p_comp, PS);
        assert!((f.q_b - v.cv_pb * 2.0e5f64.sqrt()).abs() < 1e-12 * nominal);
        assert!(f.q_b < nominal);
        assert_eq!(f.loss_compensator, 0.0);
        // Load above the supply: check valve function, no flow into the supply.
        for &pb in &[PS, PS + 1.0, PS + 5.0e6] {
            let f = dcv_flows(u, PS, 0.0, 0.0, pb, &v);
            assert!(f.q_p >= 0.0 && f.q_b >= 0.0, "{f:?}");
            assert_eq!(f.q_b, 0.0);
        }
    }

    #[test]
    fn return_flows_and_power_balance() {
        let v = DirectionalValve::default();
        for &(u, pa, pb, pt) in &[
            (0.6, 3.0e6, 1.2e7, 0.0),
            (-0.4, 5.0e6, 1.5e7, 2.0e5),
            (0.0, 1.0e6, 2.0e6, 0.0),
            (0.03, 4.0e3, 1.0e5, 0.0),
            (-1.0, 2.0e7, 2.2e7, 0.0),
        ] {
            let f = dcv_flows(u, PS, pt, pa, pb, &v);
            // Mass balance and power balance (1e-9 relative to the supplied power).
            assert!((f.q_p - f.q_t - f.q_a - f.q_b).abs() < 1e-15);
            let p_in = PS * f.q_p - pt * f.q_t;
            let p_out = pa * f.q_a + pb * f.q_b + f.loss_compensator + f.loss_meter + f.loss_return;
            assert!((p_in - p_out).abs() <= 1e-9 * (PS * f.q_p.abs() + 1.0), "{f:?}");
            assert!(f.loss_compensator >= 0.0 && f.loss_meter >= 0.0 && f.loss_return >= 0.0);
        }
        // Lowering: the piston side drains through B-T with the sqrt law.
        let f = dcv_flows(-0.55, PS, 0.0, 2.0e6, 9.0e6, &v);
        assert!((f.q_b + 0.5 * v.cv_bt * 9.0e6f64.sqrt()).abs() < 1e-12);
        // Centre: both cylinder ports leak to tank through the underlaps.
        let f = dcv_flows(0.0, PS, 0.0, 1.0e6, 1.0e6, &v);
        assert_eq!(f.q_p, 0.0);
        assert!(f.q_a < 0.0 && f.q_b < 0.0);
    }

    #[test]
    fn full_compensator_steady_state() {
        let v = DirectionalValve {
            compensator_model: 1.0,
            ..DirectionalValve::default()
        };
        let (u, pa, pb) = (0.6, 0.0, 1.0e7);
        // Steady state of eq. (13): q_p = q_meter. Bisection on p_c in [p_LS, p_s].
        let (mut lo, mut hi) = (pb, PS);
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            let f = dcv_flows_with_gallery(u, PS, 0.0, pa, pb, mid, &v);
            let rate = full_compensator_rate(PS, mid, f.p_ls, f.q_meter, 1.0e9, &v);
            if rate > 0.0 {
                lo = mid
            } else {
                hi = mid
            }
        }
        let pc = 0.5 * (lo + hi);
        let uc = compensator_opening(pb, pc, &v);
        // Eq. (9)/(11): p_c = p_LS + p0 + (1 - u_c) K_c, within [p_LS+p0, p_LS+p0+K_c].
        assert!((pc - (pb + v.p0 + (1.0 - uc) * v.k_c)).abs() < 1.0, "{pc} {uc}");
        assert!(pc >= pb + v.p0 && pc <= pb + v.p0 + v.k_c);
        // Flow within sqrt((p0+K_c)/p0) - 1 = 6.9 % of the ideal compensator's.
        let ideal = dcv_flows(u, PS, 0.0, pa, pb, &v).q_b;
        let full = dcv_flows_with_gallery(u, PS, 0.0, pa, pb, pc, &v).q_b;
        assert!(full >= ideal && full <= ideal * ((v.p0 + v.k_c) / v.p0).sqrt() + 1e-12);
        // Gallery above supply: no reverse flow through the compensator.
        assert_eq!(compensator_flow(PS, PS + 1.0e5, 0.0, &v), 0.0);
        // Opening: fully open when p_c <= p_LS + p0, closed at p_LS + p0 + K_c.
        assert_eq!(compensator_opening(1.0e7, 1.0e7, &v), 1.0);
        assert_eq!(compensator_opening(1.0e7, 1.0e7 + v.p0 + v.k_c, &v), 0.0);
        assert!((compensator_opening(1.0e7, 1.0e7 + v.p0 + 0.5 * v.k_c, &v) - 0.5).abs() < 1e-12);
    }
}
