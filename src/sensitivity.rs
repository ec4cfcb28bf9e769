//! `cranesim sensitivity [SCENARIO] [--base-samples N] [--out FILE]
//! [--evaluations FILE] [--channel NAME]... [--interval S] [--channel-out FILE]
//! [--timeseries FILE] [--seed S] [--jobs J] [--resamples R] [--force]
//! [--quiet]`: first-order and total Sobol' indices of every metric to the
//! scenario's varied parameters (see `scenarios::sensitivity`).

use crate::outputs::{check_outputs, check_overwrite, check_parquet_name};
use crate::run::{load_scenario, run_metadata, scenario_input};
use crate::text_table::{num, render, strings};
use scenarios::analysis::results_file::ResultsFile;
use scenarios::runner::{run_batch, RunConfig};
use scenarios::scenario::{parse, Plan};
use scenarios::sensitivity::{indices, use_saltelli_design, write_indices, IndexRow};
use std::path::{Path, PathBuf};
use std::sync::atomic::AtomicUsize;
use std::sync::Arc;

/// Arguments of `cranesim sensitivity`.
#[derive(clap::Args)]
pub struct SensitivityArgs {
    /// Built-in scenario name or scenario file: its [vary] parameters are the inputs (default: the first built-in).
    pub scenario: Option<String>,
    /// Base samples N of the Saltelli design (N (k + 2) evaluations for k inputs; a power of two keeps the Sobol' points balanced).
    #[arg(long, default_value_t = 512, allow_negative_numbers = true)]
    pub base_samples: u64,
    /// The indices file (default: <scenario name>.sobol.parquet).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// The evaluations (a results file of the design's rows; default: <scenario name>.sobol-evaluations.parquet).
    #[arg(long)]
    pub evaluations: Option<PathBuf>,
    /// Seed of the design's scrambling and of the bootstrap (overrides the scenario's).
    #[arg(long, allow_negative_numbers = true)]
    pub seed: Option<u64>,
    /// Worker threads (default: all cores).
    #[arg(long, allow_negative_numbers = true)]
    pub jobs: Option<usize>,
    /// Also time-resolved indices of this channel (repeatable; e.g. p2): at every recorded time.
    #[arg(long = "channel", value_name = "NAME")]
    pub channels: Vec<String>,
    /// Recording interval of --channel [s].
    #[arg(long, default_value_t = 0.05, allow_negative_numbers = true)]
    pub interval: f64,
    /// The time-resolved indices (default: <scenario name>.sobol-channels.parquet).
    #[arg(long, value_name = "FILE")]
    pub channel_out: Option<PathBuf>,
    /// The design's recorded channels (default: <scenario name>.sobol-timeseries.parquet).
    #[arg(long, value_name = "FILE")]
    pub timeseries: Option<PathBuf>,
    /// `sobol` (first-order and total indices, Saltelli design) or `morris` (screening by elementary effects: r (k + 1) runs).
    #[arg(long, default_value = "sobol", value_parser = ["sobol", "morris"])]
    pub method: String,
    /// Morris: trajectories r.
    #[arg(long, default_value_t = 20, allow_negative_numbers = true)]
    pub trajectories: u64,
    /// Morris: grid levels p (even).
    #[arg(long, default_value_t = 4, allow_negative_numbers = true)]
    pub levels: usize,
    /// Bootstrap resamples for the 95 % intervals.
    #[arg(long, default_value_t = 1000, allow_negative_numbers = true)]
    pub resamples: usize,
    /// Overwrite existing outputs.
    #[arg(long)]
    pub force: bool,
    /// No progress output.
    #[arg(long)]
    pub quiet: bool,
}

/// Runs the design, writes the evaluations and the indices, prints the
/// ranking by total index; returns the exit code: 0, or
/// [`crate::run::TOO_MANY_FAILED_EXIT`] when every evaluation failed (the
/// evaluations are written, the indices are not: they would be undefined).
pub fn run(args: SensitivityArgs) -> Result<u8, String> {
    let (text, origin) = load_scenario(args.scenario.as_deref())?;
    let mut scenario = parse(&text, &origin)?;
    let names = scenario.model_names().map_err(|e| format!("{origin}: {e}"))?;
    let models = scenarios::models::find_all(&names)
        .map_err(|e| format!("{origin}: `{}`: {e}", scenario.models_key()))?;
    if let Some(s) = args.seed {
        scenario.seed = s;
    }
    if !args.channels.is_empty() {
        scenario.timeseries = Some(scenarios::scenario::TimeseriesSpec {
            channels: Some(args.channels.clone()),
            interval: args.interval,
            cycles: None,
        });
    }
    if args.resamples < 2 {
        return Err(format!(
            "--resamples {}: at least 2 (default 1000)",
            args.resamples
        ));
    }
    let mut plan = Plan::new(scenario, text.clone(), &models).map_err(|e| format!("{origin}: {e}"))?;
    let morris = args.method == "morris";
    if morris && !args.channels.is_empty() {
        return Err("--channel: time-resolved indices are Sobol' indices; drop --method morris".into());
    }
    let tag = if morris { "morris" } else { "sobol" };
    let name = plan.scenario.name.clone();
    let out = args
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from(format!("{name}.{tag}.parquet")));
    let evals = args
        .evaluations
        .clone()
        .unwrap_or_else(|| PathBuf::from(format!("{name}.{tag}-evaluations.parquet")));
    let timed = !args.channels.is_empty();
    let series = args
        .timeseries
        .clone()
        .unwrap_or_else(|| PathBuf::from(format!("{name}.sobol-timeseries.parquet")));
    let channel_out = args
        .channel_out
        .clone()
        .unwrap_or_else(|| PathBuf::from(format!("{name}.sobol-channels.parquet")));
    let mut outputs = vec![(&out, "--out"), (&evals, "--evaluations")];
    if timed {
        outputs.extend([(&series, "--timeseries"), (&channel_out, "--channel-out")]);
    }
    let outputs: Vec<(&Path, &str)> = outputs.iter().map(|(p, f)| (p.as_path(), *f)).collect();
    let scenario_file = scenario_input(&origin);
    let inputs: Vec<(&Path, &str)> = scenario_file
        .as_deref()
        .map(|p| (p, "the scenario file"))
        .into_iter()
        .collect();
    check_outputs(&outputs, &inputs)?;
    for (p, flag) in &outputs {
        check_parquet_name(p, flag)?;
        check_overwrite(p, flag, args.force)?;
    }
    // The design after the outputs are known to be writable: it is the
    // first work, and the largest allocation.
    let morris_unit = if morris {
        Some(scenarios::sensitivity::use_morris_design(
            &mut plan,
            args.trajectories,
            args.levels,
        )?)
    } else {
        use_saltelli_design(&mut plan, args.base_samples)?;
        None
    };
    if !morris && !args.base_samples.is_power_of_two() {
        eprintln!(
            "warning: --base-samples {} is not a power of two; the Sobol' points are balanced only at powers of two",
            args.base_samples
        );
    }
    let jobs = match args.jobs {
        Some(j) => scenarios::limits::check_jobs(j)?,
        None => scenarios::limits::cores(),
    };
    let mut metadata = run_metadata(&plan, &text, &origin, &names, (0, plan.cycles));
    let design = if morris { "morris" } else { "saltelli" };
    let size = if morris {
        args.trajectories
    } else {
        args.base_samples
    };
    metadata.push(("cranesim.design".into(), design.into()));
    metadata.push((
        if morris {
            "cranesim.trajectories"
        } else {
            "cranesim.base_samples"
        }
        .into(),
        size.to_string(),
    ));
    let identity = [
        ("design", serde_json::json!(design)),
        ("size", serde_json::json!(size)),
        ("seed", serde_json::json!(plan.scenario.seed)),
        (
            "scenario_sha256",
            serde_json::json!(scenarios::parts::sha256_hex(text.as_bytes())),
        ),
    ]
    .into_iter()
    .map(|(k, v)| (k.to_string(), v))
    .collect();
    let stop = Arc::new(AtomicUsize::new(0));
    crate::signals::install(&stop)?;
    let cfg = RunConfig {
        jobs,
        out: evals.clone(),
        timeseries: timed.then(|| series.clone()),
        range: (0, plan.cycles),
        resume: false,
        sample_only: false,
        quiet: args.quiet,
        metadata: metadata.clone(),
        identity,
        checkpoint: std::time::Duration::from_secs_f64(scenarios::runner::CHECKPOINT_SECONDS),
        stop: Some(stop),
    };
    let k = plan.varied.len();
    if !args.quiet {
        let what = if morris {
            format!(
                "Morris screening of {k} parameters, {} trajectories",
                args.trajectories
            )
        } else {
            format!(
                "Sobol' indices of {k} parameters, {} base samples",
                args.base_samples
            )
        };
        eprintln!(
            "{name}: {what} -> {} evaluations on {jobs} thread{}",
            plan.cycles,
            if jobs == 1 { "" } else { "s" }
        );
    }
    let summary = run_batch(&plan, &models, &cfg)?;
    if let Some(code) = summary.interrupted {
        return Err(format!(
            "interrupted (exit {code}): the finished evaluations are in {}; the indices need them all, so run again",
            scenarios::parts::partial_dir(&evals).display()
        ));
    }
    let code = crate::run::too_many_failed(&evals, 1.0)?;
    if code != 0 {
        return Ok(code);
    }
    let file = ResultsFile::read(&evals)?;
    metadata.push(("cranesim.evaluations".into(), evals.display().to_string()));
    metadata.push(("cranesim.resamples".into(), args.resamples.to_string()));
    if let Some(unit) = &morris_unit {
        let rows = scenarios::sensitivity::morris_rows(&file, unit, args.resamples, plan.scenario.seed);
        scenarios::sensitivity::write_morris(&out, &rows, unit, &metadata)?;
        print_screening(&rows);
        println!(
            "{} evaluations in {:.1} s; Morris measures written to {}, evaluations to {}",
            summary.simulated,
            summary.wall,
            out.display(),
            evals.display()
        );
        return Ok(0);
    }
    let rows = indices(&file, args.resamples, plan.scenario.seed);
    write_indices(&out, &rows, &metadata)?;
    print_ranking(&rows);
    if timed {
        let parameters: Vec<String> = plan.varied.iter().map(|v| v.0.clone()).collect();
        let mut all = Vec::new();
        for model in &names {
            for ch in &args.channels {
                let m = scenarios::analysis::timeseries_file::read_channel(&series, ch, model)?;
                all.push(scenarios::sensitivity::channel_indices(
                    model,
                    ch,
                    &m,
                    &parameters,
                    plan.cycles,
                    args.resamples,
                    plan.scenario.seed,
                )?);
            }
        }
        scenarios::sensitivity::write_channel_indices(&channel_out, &all, &metadata)?;
        println!(
            "time-resolved indices of {} written to {}",
            args.channels.join(", "),
            channel_out.display()
        );
    }
    println!(
        "{} evaluations in {:.1} s ({:.1}/s); indices written to {}, evaluations to {} (`cranesim report {} --sobol {}` plots them)",
        summary.simulated,
        summary.wall,
        summary.simulated as f64 / summary.wall.max(1e-9),
        out.display(),
        evals.display(),
        evals.display(),
        out.display()
    );
    Ok(0)
}

/// `rows` (model, metric, parameter rows in file order) as a table: per
/// model and metric block, the rows by `key` descending, the block's label
/// on its first line, the other cells from `cells`.
fn ranked_table<R>(
    rows: &[R],
    label: impl Fn(&R) -> (&str, &str),
    key: impl Fn(&R) -> f64,
    cells: impl Fn(&R) -> Vec<String>,
) -> Vec<Vec<String>> {
    let mut table = Vec::new();
    let mut i = 0;
    while i < rows.len() {
        let j = (i..rows.len())
            .find(|&j| label(&rows[j]) != label(&rows[i]))
            .unwrap_or(rows.len());
        let mut block: Vec<&R> = rows[i..j].iter().collect();
        block.sort_by(|a, b| key(b).total_cmp(&key(a)));
        for (n, r) in block.iter().enumerate() {
            let (model, metric) = label(r);
            let mut line = vec![if n == 0 {
                format!("{metric} ({model})")
            } else {
                String::new()
            }];
            line.extend(cells(r));
            table.push(line);
        }
        i = j;
    }
    table
}

/// Per model and metric, the parameters by total index, with intervals.
fn print_ranking(rows: &[IndexRow]) {
    let header = strings(&["metric", "parameter", "S1", "S1 95 %", "ST", "ST 95 %", "ST - S1"]);
    let f = |v: f64| format!("{v:.3}");
    let table = ranked_table(
        rows,
        |r| (r.model.as_str(), r.metric.as_str()),
        |r| r.st.0,
        |r| {
            vec![
                r.parameter.clone(),
                f(r.s1.0),
                format!("[{}, {}]", f(r.s1.1), f(r.s1.2)),
                f(r.st.0),
                format!("[{}, {}]", f(r.st.1), f(r.st.2)),
                f(r.st.0 - r.s1.0),
            ]
        },
    );
    print!("{}", render(&header, &table, 0));
}

/// Per model and metric, the parameters by μ*, with μ and σ.
fn print_screening(rows: &[scenarios::sensitivity::MorrisRow]) {
    let header = strings(&["metric", "parameter", "mu*", "mu* 95 %", "mu", "sigma"]);
    let table = ranked_table(
        rows,
        |r| (r.model.as_str(), r.metric.as_str()),
        |r| r.measures.mu_star,
        |r| {
            let m = &r.measures;
            vec![
                r.parameter.clone(),
                num(m.mu_star),
                format!(
                    "[{}, {}]",
                    num(m.mu_star - m.mu_star_half_width),
                    num(m.mu_star + m.mu_star_half_width)
                ),
                num(m.mu),
                num(m.sigma),
            ]
        },
    );
    print!("{}", render(&header, &table, 0));
}
