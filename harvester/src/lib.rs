#![doc = include_str!("../README.md")]

#[macro_use]
pub mod common;
pub mod c2;
pub mod c22;
pub mod derive;
pub mod published;
