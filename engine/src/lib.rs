//! cranesim engine: hydraulic components, rapier multibody mechanics, the
//! coupled stepping, recording and metrics. Nothing crane-specific lives here.

pub mod control;
pub mod hydraulics;
pub mod identify;
pub mod mechanics;
pub mod metrics;
pub mod optimize;
pub mod output;
pub mod params;
pub mod sensitivity;
pub mod sim;
pub mod vessel;
pub mod waves;
