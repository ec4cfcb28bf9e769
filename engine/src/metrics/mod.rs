//! Cycle metrics: energy ledger, oscillation level, tracking error.

pub mod energy;
pub mod oscillation;
pub mod tracking;

pub use energy::EnergyLedger;
pub use oscillation::{oscillation_level, zero_phase_lowpass};
pub use tracking::TrackingError;
