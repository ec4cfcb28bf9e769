//! cranesim engine: hydraulic components, rapier multibody mechanics, the
//! coupled stepping, recording and metrics. Nothing crane-specific lives here.

pub mod mechanics;
pub mod params;
