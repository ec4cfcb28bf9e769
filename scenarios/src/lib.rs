//! Scenario files, sampling, the Monte-Carlo runner and its Parquet output
//! (issue 3), reading results back (summarize, compare; issue 12), and the
//! model registry.

pub mod analysis;
pub mod builtin;
pub mod diagnose;
pub mod distribution;
pub mod limits;
pub mod measured;
pub mod merge;
pub mod models;
pub mod optimize;
pub mod optimize_check;
pub mod parts;
pub mod progress;
pub mod rao_table;
pub mod rng;
pub mod runner;
pub mod scenario;
pub mod sensitivity;
pub mod set_file;
pub mod study_check;
pub mod synth;
pub mod table;
