//! The knuckle crane's physics guard (`engine::sim::guard`): its ledger
//! closes within `numerics.energy_tolerance`, and no volume exceeds what
//! the chambers' shock valves allow (`circuit`: set 275 bar, 10 % above
//! the CBVs, which "also serve as both shock- and relief valves", seed 000
//! paper I §4.1) fully open, plus the allowance for larger flows.

use super::params::KnuckleParams;
use engine::hydraulics::ShockValve;
use engine::sim::guard::shock_bound;
use engine::sim::PhysicsGuard;

/// The bounds of a knuckle-crane cycle with parameters `prm`.
pub fn physics_guard(prm: &KnuckleParams) -> PhysicsGuard {
    let shocks = [
        &prm.inner.ports.shock,
        &prm.intermediate.ports.shock,
        &prm.outer.ports.shock,
    ];
    let bound = shock_bound(shocks);
    PhysicsGuard::default()
        .energy("energy_balance_error", prm.numerics.energy_tolerance)
        .pressure(
            "peak_pressure",
            bound,
            "the chambers' shock valves (*.ports.shock) fully open, + 10 % for larger flows",
        )
}

/// A one-line error when a shock valve is set at or below the supply
/// pressure: it would dump the work flow of a chamber the DCV feeds.
pub fn check_settings(prm: &KnuckleParams) -> Result<(), String> {
    ShockValve::check_all_above(
        [
            ("inner.ports.shock", &prm.inner.ports.shock),
            ("intermediate.ports.shock", &prm.intermediate.ports.shock),
            ("outer.ports.shock", &prm.outer.ports.shock),
        ],
        prm.supply.pressure,
        "supply.pressure",
    )
}
