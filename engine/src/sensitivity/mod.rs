//! Global sensitivity (issue 13): variance-based Sobol' indices of a
//! model's metrics to its uncertain parameters. [`sobol_sequence`] makes
//! the scrambled low-discrepancy points, [`saltelli`] the sampling design
//! and the first-order and total estimators with bootstrap intervals,
//! [`morris`] the cheaper screening by elementary effects.

pub mod morris;
pub mod saltelli;
pub mod sobol_sequence;

pub use saltelli::{design, rows_per_sample, sobol_indices, Estimate, SobolIndices};
pub use sobol_sequence::SobolSequence;
