//! The harvester cranes' physics guard (`engine::sim::guard`): the ledger
//! closes within `numerics.energy_tolerance`; no node exceeds the pump-line
//! relief's pressure at the pump's largest flow (seed 002 Appendix B: set
//! 23.5 MPa, regulation range 2.5 MPa); the pump never delivers more than
//! displacement x speed (Appendix B, 1.45e-4 m^3/rev at 1600 rpm).

use crate::setup::CommonParams;
use engine::sim::PhysicsGuard;

/// The bounds of a harvester cycle with the shared parameters `common`.
pub fn physics_guard(common: &CommonParams) -> PhysicsGuard {
    let q_max = common.pump.max_geometric_flow();
    let relief = common.relief.valve();
    let p_bound = relief
        .pressure_at_flow(q_max)
        .max(relief.p_crack + relief.k_spring);
    PhysicsGuard::default()
        .energy("energy_balance_error", common.numerics.energy_tolerance)
        .pressure(
            "max_pressure",
            p_bound,
            format!(
                "the pump-line relief fully open ({:.4e} Pa) or at the pump's full flow, seed 002 Appendix B",
                relief.p_crack + relief.k_spring
            ),
        )
        .pump(
            "pump_peak_flow",
            q_max * (1.0 + 1e-9),
            "the pump's displacement x speed, seed 002 Appendix B",
        )
}
