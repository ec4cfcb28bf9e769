//! The library behind the `cranesim` command line: each module is one
//! subcommand (or a piece several share). The binary (`src/main.rs`) only
//! parses arguments and dispatches; the Python package (`python/`) calls the
//! same functions, so both give the same numbers and the same messages.

pub mod batch_report;
pub mod compare;
pub mod diagnose;
pub mod fonts;
pub mod measure;
pub mod merge;
pub mod models;
pub mod operability;
pub mod optimize;
pub mod outputs;
pub mod plots;
pub mod report;
pub mod run;
pub mod sensitivity;
pub mod signals;
pub mod simulate;
pub mod summarize;
pub mod text_table;
