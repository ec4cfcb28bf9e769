//! Ponsse C22+ 100 parallel crane (seed 002 §2.2.2): parameters, planar
//! kinematics and the parallel function. The rapier mechanism, hydraulics and
//! `Model` come later (issue 8 items 2, 5-8).

pub mod geometry;
pub mod params;

pub use geometry::{C22Inertia, C22Pins, C22Pose, C22Redundancy, C22Strokes};
pub use params::C22Params;
