//! Sea states (issue 10): wave spectra and their realisation as sums of
//! regular components.
//!
//! * [`spectrum`]: Pierson–Moskowitz, JONSWAP, cos-2s spreading;
//! * [`realisation`]: random phases, frequencies and directions from the
//!   caller's stream, elevation at a point.

pub mod realisation;
pub mod spectrum;

pub use realisation::{SeaRealisation, Spreading, WaveComponent};
pub use spectrum::{SpectrumKind, WaveSpectrum};
