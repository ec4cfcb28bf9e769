#![doc = include_str!("../README.md")]

#[macro_use]
pub mod common;
pub mod c2;
pub mod c22;
pub mod circuit;
pub mod command;
pub mod derive;
pub mod guard;
pub mod ledger;
pub mod metrics;
pub mod model;
pub mod presets;
pub mod published;
pub mod rig;
pub mod setup;
pub mod simulate;
pub mod trajectory;
