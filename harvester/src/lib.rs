//! Ponsse C2 (sliding boom) and C22 (parallel) harvester cranes of seed 002.

#[macro_use]
pub mod common;
pub mod c2;
pub mod c22;
pub mod derive;
pub mod published;
