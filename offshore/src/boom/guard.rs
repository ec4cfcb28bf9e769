//! The boom's physics guard (`engine::sim::guard`): its ledger closes
//! within `numerics.energy_tolerance`, and no volume exceeds what its
//! pressure-limiting valves allow. The CBV is the piston chamber's relief
//! (paper III eq. 12-13, seed 000: without pilot it opens at `p_crack`,
//! fully at `p_crack + k_spring`, 235 + 300 bar with Table 2's identified
//! spring); the supply holds the lines at 210 bar, taken with the 10 %
//! override allowance of `engine::sim::guard`.

use super::params::BoomParams;
use engine::sim::{PhysicsGuard, OVERRIDE_ALLOWANCE};

/// The bounds of a boom cycle with parameters `prm`.
pub fn physics_guard(prm: &BoomParams) -> PhysicsGuard {
    let cbv_open = prm.cbv.p_crack + prm.cbv.k_spring;
    let bound = cbv_open.max(prm.supply.pressure * (1.0 + OVERRIDE_ALLOWANCE));
    PhysicsGuard::default()
        .energy("energy_residual_relative", prm.numerics.energy_tolerance)
        .pressure(
            "p_max",
            bound,
            "the CBV fully open without pilot (cbv.p_crack + cbv.k_spring, paper III eq. 12) or the supply + 10 %",
        )
}
