//! Ponsse C2 sliding-boom crane (seed 002 §2.2.1): parameters and planar
//! kinematics. The rapier mechanism, hydraulics and `Model` come later
//! (issue 8 items 1, 5-8).

pub mod geometry;
pub mod params;

pub use geometry::{C2Inertia, C2Pins, C2Pose, C2Redundancy, C2Strokes};
pub use params::C2Params;
