//! Which metrics are engineering results and which are solver diagnostics,
//! decided here once for every section.

/// Metrics that check the numerics rather than describe the crane, by
/// exact name: the energy ledger's residuals (`energy_residual`,
/// `energy_residual_relative`, `energy_balance_error`: supply minus losses
/// minus stored energy, ~0 when the integration is accurate), the explicit
/// hydraulic–multibody coupling's error (`mechanical_coupling_error`), and
/// the C2's `chain_external_work` (work the thesis simplification lets in
/// through the chain: ~0 on the physical path, a check of the model, not a
/// property of the design). An engineer reads them to trust the run, not
/// to compare designs, so they get their own section below the results.
const DIAGNOSTICS: [&str; 5] = [
    "energy_residual",
    "energy_residual_relative",
    "energy_balance_error",
    "mechanical_coupling_error",
    "chain_external_work",
];

/// Name fragments of diagnostics a model may add later: ledger residuals
/// and balance errors, coupling errors, step and iteration counts.
/// (`tracking_error_rms`, `tip_error_max`, `ramp_error_relative` are
/// engineering results: only these compound fragments count.)
const DIAGNOSTIC_FRAGMENTS: [&str; 7] = [
    "residual",
    "balance_error",
    "coupling_error",
    "step_count",
    "_steps",
    "substeps",
    "iterations",
];

/// What a metric is for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Role {
    /// A result of the crane: energy, pressure, motion, tracking, loads.
    Engineering,
    /// A check of the solver: residuals, coupling errors, step counts.
    Diagnostic,
}

/// The role of the metric `name`: [`Role::Diagnostic`] for the names of
/// [`DIAGNOSTICS`] and those containing a fragment of
/// [`DIAGNOSTIC_FRAGMENTS`], [`Role::Engineering`] otherwise.
pub fn role(name: &str) -> Role {
    if DIAGNOSTICS.contains(&name) || DIAGNOSTIC_FRAGMENTS.iter().any(|f| name.contains(f)) {
        Role::Diagnostic
    } else {
        Role::Engineering
    }
}

/// Whether `name` is an engineering metric.
pub fn is_engineering(name: &str) -> bool {
    role(name) == Role::Engineering
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ledger_and_coupling_terms_are_diagnostics_tracking_errors_are_not() {
        for d in [
            "energy_residual",
            "energy_residual_relative",
            "energy_balance_error",
            "mechanical_coupling_error",
            "chain_external_work",
            "solver_substeps",
        ] {
            assert_eq!(role(d), Role::Diagnostic, "{d}");
        }
        for e in [
            "supply_energy",
            "tracking_error_rms",
            "tip_error_max",
            "ramp_error_relative",
            "max_tracking_error",
            "kinetic_energy_change",
            "p_max",
        ] {
            assert_eq!(role(e), Role::Engineering, "{e}");
        }
    }
}
