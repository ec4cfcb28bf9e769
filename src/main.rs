//! `cranesim`: command-line front end.
//!
//! * `cranesim list` — models and scenarios;
//! * `cranesim params MODEL` — every dotted parameter path with unit, default, bounds, source;
//! * `cranesim simulate MODEL [--set path=value]... [--out ts.parquet] [--json]` — one cycle;
//! * `cranesim run [NAME|FILE] ...` — a Monte-Carlo batch to Parquet; `cranesim show NAME`.

mod diagnose;
mod measure;
mod models;
mod plots;
mod report;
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
    /// Compare a model with measured data, name the cause of the discrepancy, measure the gain.
    Diagnose {
        /// Model name.
        #[arg(long)]
        model: String,
        /// Measured data (Parquet or CSV).
        #[arg(long)]
        measured: PathBuf,
        /// Channel map (TOML); default: columns named like the model's channels, SI units.
        #[arg(long)]
        map: Option<PathBuf>,
        /// Print the result as one JSON object.
        #[arg(long)]
        json: bool,
        /// Write plots and a Parquet of residuals into this directory.
        #[arg(long)]
        report: Option<PathBuf>,
        /// Held-out experiment name (repeatable; default: the last experiment).
        #[arg(long)]
        holdout: Vec<String>,
        /// Fit only these causes (repeatable; default: all).
        #[arg(long = "cause")]
        causes: Vec<String>,
        /// Known settings of the test rig applied to every experiment (`--set path=value`).
        #[arg(long = "set", value_name = "PATH=VALUE")]
        set: Vec<String>,
    },
    /// Synthesise measured data from a model with planted effects, sensor noise and offsets.
    Measure {
        /// Model name.
        model: String,
        /// A planted effect: a cause name or parameter path, `=` its value (repeatable).
        #[arg(long = "plant-effect", value_name = "NAME=VALUE")]
        effects: Vec<String>,
        /// Sensor noise std per channel, e.g. `p=2.5e4,x=1e-4` (SI; `none` for none; default `x=1e-4,p=2.5e4`).
        #[arg(long)]
        noise: Vec<String>,
        /// Sensor offsets per channel, e.g. `p2=5e4` (SI).
        #[arg(long)]
        offset: Vec<String>,
        /// Seed of the noise.
        #[arg(long, default_value_t = 1)]
        seed: u64,
        /// Sample spacing of the data [s].
        #[arg(long, default_value_t = 0.01)]
        sample_dt: f64,
        /// Mechanical step of the plant [s] (default: the model's own `numerics.dt`).
        #[arg(long)]
        plant_dt: Option<f64>,
        /// Output file (Parquet).
        #[arg(long)]
        out: PathBuf,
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
        Command::Diagnose {
            model,
            measured,
            map,
            json,
            report,
            holdout,
            causes,
            set,
        } => diagnose::run(diagnose::DiagnoseArgs {
            model,
            measured,
            map,
            json,
            report,
            holdout,
            causes,
            set,
        }),
        Command::Measure {
            model,
            effects,
            noise,
            offset,
            seed,
            sample_dt,
            plant_dt,
            out,
        } => measure::run(measure::MeasureArgs {
            model,
            effects,
            noise,
            offsets: offset,
            seed,
            sample_dt,
            plant_dt,
            out,
        }),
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
