//! The boom's physics guard (`engine::sim::guard`): its ledger closes
//! within `numerics.energy_tolerance`, and no volume exceeds the highest
//! setting of its pressure-limiting valves, the CBV (paper III Table 2,
//! 235 bar, seed 000) and the 210 bar supply, plus their override.

use super::params::BoomParams;
use engine::sim::{PhysicsGuard, OVERRIDE_ALLOWANCE};

/// The bounds of a boom cycle with parameters `prm`.
pub fn physics_guard(prm: &BoomParams) -> PhysicsGuard {
    let setting = prm.cbv.p_crack.max(prm.supply.pressure);
    PhysicsGuard::default()
        .energy("energy_residual_relative", prm.numerics.energy_tolerance)
        .pressure(
            "p_max",
            setting * (1.0 + OVERRIDE_ALLOWANCE),
            format!(
                "the highest valve setting, {setting:.4e} Pa (cbv.p_crack, supply.pressure), + {:.0} % override",
                100.0 * OVERRIDE_ALLOWANCE
            ),
        )
}
