//! `cranesim`: command-line front end.
//!
//! * `cranesim list` — models and scenarios;
//! * `cranesim params MODEL` — every dotted parameter path with unit, default, bounds, source;
//! * `cranesim simulate MODEL [--set path=value]... [--out ts.parquet] [--json]` — one cycle.

mod models;
mod simulate;

use clap::{Parser, Subcommand};
use std::path::PathBuf;
use std::process::ExitCode;

/// Simulation engine for hydraulically actuated cranes.
#[derive(Parser)]
#[command(name = "cranesim", version, about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// List the models (and built-in scenarios).
    List,
    /// List every parameter of a model: dotted path, unit, default, bounds, source.
    Params {
        /// Model name (see `cranesim list`).
        model: String,
        /// Print as JSON.
        #[arg(long)]
        json: bool,
    },
    /// Run one cycle of a model, print its metrics, optionally write the channels to Parquet.
    Simulate {
        /// Model name (see `cranesim list`).
        model: String,
        /// Override a parameter: `--set cbv.psi=1` (repeatable).
        #[arg(long = "set", value_name = "PATH=VALUE")]
        set: Vec<String>,
        /// Write the recorded channels to this Parquet file.
        #[arg(long)]
        out: Option<PathBuf>,
        /// Recording interval for --out [s].
        #[arg(long, default_value_t = 0.01)]
        record_interval: f64,
        /// Print the metrics as one JSON object.
        #[arg(long)]
        json: bool,
    },
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::List => {
            models::print_list();
            Ok(())
        }
        Command::Params { model, json } => {
            models::find(&model).map(|m| models::print_params(m, json))
        }
        Command::Simulate {
            model,
            set,
            out,
            record_interval,
            json,
        } => simulate::run(&model, &set, out.as_deref(), record_interval, json),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(msg) => {
            eprintln!("error: {msg}");
            ExitCode::FAILURE
        }
    }
}
