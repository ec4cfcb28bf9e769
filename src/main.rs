//! `cranesim`: command-line front end.
//!
//! * `cranesim list [--json]` — models and scenarios;
//! * `cranesim params MODEL` — every dotted parameter path with unit, default, bounds, source;
//! * `cranesim metrics MODEL` — every metric with unit and meaning;
//! * `cranesim channels MODEL` — every recorded channel (the `simulate --out` and `--timeseries` columns);
//! * `cranesim simulate MODEL [--preset NAME] [--set path=value]... [--out ts.parquet] [--json]` — one cycle;
//! * `cranesim run [NAME|FILE] ...` — a Monte-Carlo batch to Parquet; `cranesim show NAME`;
//! * `cranesim summarize FILE [--json]` — a results file at a glance;
//! * `cranesim report FILE [--out F] [--by COLUMN] [--timeseries TS]` — one self-contained HTML report;
//! * `cranesim compare A B [--json]` — two results files of the same model side by side;
//! * `cranesim merge OUT SHARD... [--force]` — the shards of one run joined into one table;
//! * `cranesim optimize FILE` — a design optimised with the Complex-RF method;
//! * `cranesim sensitivity [SCENARIO] [--base-samples N]` — Sobol' indices of every metric.

use clap::{Parser, Subcommand};
use cranesim::*;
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
    List {
        /// Print as JSON: `models` and `scenarios`, each a list of `{name, description}`.
        #[arg(long)]
        json: bool,
    },
    /// Run a scenario's batch of cycles in parallel, writing one Parquet row per cycle.
    Run(cranesim::run::RunArgs),
    /// Compare a model with measured data, name the cause of the discrepancy, measure the gain.
    Diagnose(cranesim::diagnose::DiagnoseArgs),
    /// Synthesise measured data from a model with planted effects, sensor noise and offsets.
    Measure(cranesim::measure::MeasureArgs),
    /// Summarise a results file: rows per status, per metric count, mean, sd, 5/50/95 % quantiles.
    Summarize {
        /// Results file of `cranesim run`.
        file: PathBuf,
        /// Print as JSON.
        #[arg(long)]
        json: bool,
    },
    /// Write one self-contained HTML report of a results file: provenance, outcomes, distributions, sensitivity, time series.
    Report(cranesim::batch_report::ReportArgs),
    /// Compare two results files of the same model: distributions and differences of means with 95 % intervals.
    Compare {
        /// Results file A (the reference).
        a: PathBuf,
        /// Results file B (differences are B - A).
        b: PathBuf,
        /// Print as JSON.
        #[arg(long)]
        json: bool,
    },
    /// Join the shard files of one run (`run --shard K/N`) into the table the unsharded run writes.
    Merge {
        /// The merged results file.
        out: PathBuf,
        /// The shard files, or directories holding them (`*.parquet`).
        #[arg(required = true)]
        shards: Vec<PathBuf>,
        /// Overwrite an existing OUT.
        #[arg(long)]
        force: bool,
    },
    /// The operability map of a sea-state study: the share of cycles within a metric's limit over two columns (default Hs and Tp), as SVG and a table
    Operability(cranesim::operability::OperabilityArgs),
    /// Optimise a design with the Complex-RF method (paper III §5.2): an optimisation file (TOML) or a built-in (paper3-dcv, paper3-cbv-dcv).
    Optimize {
        /// The optimisation file.
        file: PathBuf,
        /// Every evaluation as Parquet (default: <name>.evaluations.parquet).
        #[arg(long)]
        out: Option<PathBuf>,
        /// The best design as a [set] TOML (default: <name>.best.toml).
        #[arg(long)]
        best: Option<PathBuf>,
        /// The convergence plot, SVG (default: <name>.convergence.svg).
        #[arg(long)]
        plot: Option<PathBuf>,
        /// Overwrite existing outputs.
        #[arg(long)]
        force: bool,
        /// Worker threads (default: every core); the result does not depend on it.
        #[arg(long, allow_negative_numbers = true)]
        jobs: Option<usize>,
    },
    /// First-order and total Sobol' indices of every metric to the scenario's varied parameters (Saltelli design).
    Sensitivity(cranesim::sensitivity::SensitivityArgs),
    /// Print a built-in scenario (a starting point for your own file).
    Show {
        /// Built-in scenario name.
        name: String,
    },
    /// List every parameter of a model (dotted path, unit, default, bounds, source) and its presets.
    Params {
        /// Model name (see `cranesim list`).
        model: String,
        /// Print as JSON.
        #[arg(long)]
        json: bool,
    },
    /// List a model's diagnosis causes: each freed parameter, its no-effect value, fit bounds and engineering tolerance, and the sensors' declared accuracy.
    Causes {
        /// Model name (see `cranesim list`).
        model: String,
        /// Print as JSON.
        #[arg(long)]
        json: bool,
    },
    /// List the metrics of a model (name, unit, meaning): the metric columns of `cranesim run`.
    Metrics {
        /// Model name (see `cranesim list`).
        model: String,
        /// Print as JSON.
        #[arg(long)]
        json: bool,
    },
    /// List the channels a model records (name, unit, meaning): the columns of `simulate --out` and `run --timeseries`.
    Channels {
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
        /// Start from a preset of the model (`cranesim params MODEL` lists them); `--set` overrides it.
        #[arg(long, value_name = "NAME")]
        preset: Option<String>,
        /// Override parameters from a TOML file's `[set]` table (`diagnose --write-set`, `optimize --best`); after the preset, before `--set`.
        #[arg(long, value_name = "FILE")]
        set_file: Option<PathBuf>,
        /// Override a parameter: `--set cbv.psi=1` (repeatable).
        #[arg(long = "set", value_name = "PATH=VALUE")]
        set: Vec<String>,
        /// The vessel's RAOs from a CSV table (omega, heading, amplitude and phase of heave, roll and pitch),
        /// replacing the parametric RAOs of vessel.* (knuckle, ahc).
        #[arg(long, value_name = "FILE")]
        rao_table: Option<PathBuf>,
        /// Write the recorded channels to this Parquet file.
        #[arg(long)]
        out: Option<PathBuf>,
        /// Overwrite an existing --out file.
        #[arg(long)]
        force: bool,
        /// Recording interval for --out [s].
        #[arg(long, default_value_t = 0.01, allow_negative_numbers = true)]
        record_interval: f64,
        /// Print the metrics as one JSON object.
        #[arg(long)]
        json: bool,
    },
}

fn main() -> ExitCode {
    // Rust ignores SIGPIPE, so printing into a closed pipe would panic;
    // the default action ends the process quietly, as Unix tools do.
    // SAFETY: called first in main, before any thread exists.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
    let cli = Cli::parse();
    let result = match cli.command {
        Command::List { json } => {
            models::print_list(json);
            Ok(())
        }
        Command::Params { model, json } => models::find(&model).map(|m| models::print_params(m, json)),
        Command::Metrics { model, json } => models::find(&model).map(|m| models::print_metrics(m, json)),
        Command::Channels { model, json } => models::find(&model).map(|m| models::print_channels(m, json)),
        Command::Run(args) => return finish(run::run(args)),
        Command::Show { name } => run::show(&name),
        Command::Merge { out, shards, force } => merge::run(&out, &shards, force),
        Command::Optimize {
            file,
            out,
            best,
            plot,
            force,
            jobs,
        } => return finish(optimize::run(&file, out, best, plot, force, jobs)),
        Command::Summarize { file, json } => summarize::run(&file, json),
        Command::Operability(args) => operability::run(args),
        Command::Compare { a, b, json } => compare::run(&a, &b, json),
        Command::Report(args) => batch_report::run(args),
        Command::Sensitivity(args) => return finish(sensitivity::run(args)),
        Command::Diagnose(args) => diagnose::run(args),
        Command::Causes { model, json } => models::find(&model).map(|m| diagnose::print_causes(m, json)),
        Command::Measure(args) => measure::run(args),
        Command::Simulate {
            model,
            preset,
            set_file,
            set,
            rao_table,
            out,
            force,
            record_interval,
            json,
        } => {
            return finish(simulate::run(
                &model,
                preset.as_deref(),
                set_file.as_deref(),
                &set,
                rao_table.as_deref(),
                out.as_deref().map(|p| (p, force)),
                record_interval,
                json,
            ))
        }
    };
    finish(result.map(|()| 0))
}

/// The process's exit: `code` of a command that returned one, or the
/// error printed as one `error:` line and exit 1.
fn finish(result: Result<u8, String>) -> ExitCode {
    match result {
        Ok(code) => ExitCode::from(code),
        Err(msg) => {
            eprintln!("error: {msg}");
            ExitCode::FAILURE
        }
    }
}
