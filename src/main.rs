//! `cranesim`: command-line front end.
//!
//! * `cranesim list` — models and scenarios;
//! * `cranesim params MODEL` — every dotted parameter path with unit, default, bounds, source;
//! * `cranesim simulate MODEL [--set path=value]... [--out ts.parquet] [--json]` — one cycle;
//! * `cranesim run [NAME|FILE] ...` — a Monte-Carlo batch to Parquet; `cranesim show NAME`.

mod models;
mod run;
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
    /// List the models and built-in scenarios.
    List,
    /// Run a scenario's batch of cycles in parallel, writing one Parquet row per cycle.
    Run {
        /// Built-in scenario name or scenario file (default: the first built-in, see `cranesim list`).
        scenario: Option<String>,
        /// Number of cycles (overrides the scenario).
        #[arg(long)]
        cycles: Option<u64>,
        /// Seed of the per-cycle random streams (overrides the scenario).
        #[arg(long)]
        seed: Option<u64>,
        /// Worker threads (default: all cores).
        #[arg(long)]
        jobs: Option<usize>,
        /// Results file (default: <scenario name>.parquet).
        #[arg(long)]
        out: Option<PathBuf>,
        /// Also write the kept channels of the cycles to this Parquet file.
        #[arg(long)]
        timeseries: Option<PathBuf>,
        /// Run only the K-th of N disjoint slices of the cycles, e.g. 2/4.
        #[arg(long, value_name = "K/N")]
        shard: Option<String>,
        /// Continue an interrupted run with the same arguments.
        #[arg(long)]
        resume: bool,
        /// Fix a parameter for all cycles: `--set cbv.psi=1` (repeatable; replaces a [vary] entry).
        #[arg(long = "set", value_name = "PATH=VALUE")]
        set: Vec<String>,
        /// Draw the parameters only, without simulating (to inspect a design of experiments).
        #[arg(long)]
        sample_only: bool,
        /// No progress output.
        #[arg(long)]
        quiet: bool,
    },
    /// Print a built-in scenario (a starting point for your own file).
    Show {
        /// Built-in scenario name.
        name: String,
    },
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
        Command::Params { model, json } => models::find(&model).map(|m| models::print_params(m, json)),
        Command::Run {
            scenario,
            cycles,
            seed,
            jobs,
            out,
            timeseries,
            shard,
            resume,
            set,
            sample_only,
            quiet,
        } => run::run(run::RunArgs {
            scenario,
            cycles,
            seed,
            jobs,
            out,
            timeseries,
            shard,
            resume,
            set,
            sample_only,
            quiet,
        }),
        Command::Show { name } => run::show(&name),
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
