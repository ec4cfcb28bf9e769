//! Identification against measured data: residual features, bounded least
//! squares, and the diagnosis workflow (issue 4).

pub mod cause;
pub mod features;
pub mod fit;
pub mod spectrum;
