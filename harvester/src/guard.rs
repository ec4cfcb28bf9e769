//! The harvester cranes' physics guard (`engine::sim::guard`): the ledger
//! closes within `numerics.energy_tolerance`; no node exceeds the pump-line
//! relief's pressure at the pump's largest flow (seed 002 Appendix B: set
//! 23.5 MPa, regulation range 2.5 MPa) or the port shock valves' bound
//! (`engine::sim::shock_bound`), whichever is higher; the pump never
//! delivers more than displacement x speed (Appendix B, 1.45e-4 m^3/rev at
//! 1600 rpm).

use crate::setup::CommonParams;
use engine::hydraulics::ShockValve;
use engine::sim::guard::shock_bound;
use engine::sim::PhysicsGuard;

/// A one-line error when the port shock valves are set at or below the
/// pump line's highest working pressure (the pump's cut-off or the relief's
/// cracking pressure): they would dump the work flow of a chamber the
/// valve feeds.
pub fn check_settings(common: &CommonParams) -> Result<(), String> {
    let working = common.pump.cut_off().max(common.relief.p_crack);
    ShockValve::check_all_above(
        [("ports.shock", &common.ports.shock)],
        working,
        "the pump line's highest working pressure (pump.setting_pressure + pump.regulation_range, or relief.p_crack)",
    )
}

/// The bounds of a harvester cycle with the shared parameters `common`.
pub fn physics_guard(common: &CommonParams) -> PhysicsGuard {
    let q_max = common.pump.max_geometric_flow();
    let relief = common.relief.valve();
    let pump_line = relief
        .pressure_at_flow(q_max)
        .max(relief.p_crack + relief.k_spring);
    let ports = shock_bound([&common.ports.shock]);
    PhysicsGuard::default()
        .energy("energy_balance_error", common.numerics.energy_tolerance)
        .pressure(
            "max_pressure",
            pump_line.max(ports),
            format!(
                "the pump-line relief fully open or at the pump's full flow ({pump_line:.4e} Pa, seed 002 Appendix B), or the port shock valves fully open with the override allowance ({ports:.4e} Pa)"
            ),
        )
        .pump(
            "pump_peak_flow",
            q_max * (1.0 + 1e-9),
            "the pump's displacement x speed, seed 002 Appendix B",
        )
}
