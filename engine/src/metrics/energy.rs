//! Energy ledger: supply = dissipation + change of stored energies + residual.
//!
//! Every term is accumulated by the model as it steps; the residual measures
//! how well the coupled integration conserves energy (issue 2: within 1 % of
//! the supply energy).

/// Named energy terms [J] of one cycle.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct EnergyLedger {
    /// Energy delivered by the supply [J].
    pub supply: f64,
    /// Dissipated energies (throttling per valve, friction, end stops) [J].
    pub dissipated: Vec<(&'static str, f64)>,
    /// Changes of stored energies (potential, kinetic, compression, elastic) [J].
    pub stored: Vec<(&'static str, f64)>,
}

impl EnergyLedger {
    /// The dissipated term `name` [J]; NaN if the ledger has none.
    pub fn dissipated_term(&self, name: &str) -> f64 {
        self.dissipated
            .iter()
            .find(|(n, _)| *n == name)
            .map_or(f64::NAN, |(_, v)| *v)
    }

    /// Total dissipation [J].
    pub fn total_dissipated(&self) -> f64 {
        self.dissipated.iter().map(|(_, e)| e).sum()
    }

    /// Total change of stored energy [J].
    pub fn total_stored(&self) -> f64 {
        self.stored.iter().map(|(_, e)| e).sum()
    }

    /// supply - dissipated - stored [J]; zero for exact conservation.
    pub fn residual(&self) -> f64 {
        self.supply - self.total_dissipated() - self.total_stored()
    }

    /// |residual| / supply (0 if nothing was supplied).
    pub fn relative_residual(&self) -> f64 {
        if self.supply.abs() > 0.0 {
            self.residual().abs() / self.supply.abs()
        } else {
            0.0
        }
    }
}
