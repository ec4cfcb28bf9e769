//! `cranesim run [NAME|FILE] [--cycles N] [--seed S] [--jobs J] [--out FILE]
//! [--timeseries FILE] [--shard K/N] [--resume] [--preset NAME]
//! [--set path=value]... [--force] [--max-failed F] [--checkpoint-interval S]`
//! and `cranesim show NAME`.

use crate::outputs::{check_finished_run, check_outputs, check_overwrite, check_parquet_name};
use crate::simulate::parse_overrides;
use scenarios::builtin::{builtin, default_name, BUILTIN};
use scenarios::limits;
use scenarios::parts::sha256_hex;
use scenarios::runner::{run_batch, RunConfig};
use scenarios::scenario::{parse, Plan};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::atomic::AtomicUsize;
use std::sync::Arc;

/// Arguments of `cranesim run`.
#[derive(clap::Args)]
pub struct RunArgs {
    /// Built-in scenario name or scenario file (default: the first built-in, see `cranesim list`).
    pub scenario: Option<String>,
    /// Number of cycles (overrides the scenario).
    #[arg(long, allow_negative_numbers = true)]
    pub cycles: Option<u64>,
    /// Seed of the per-cycle random streams (overrides the scenario).
    #[arg(long, allow_negative_numbers = true)]
    pub seed: Option<u64>,
    /// Worker threads (default: all cores).
    #[arg(long, allow_negative_numbers = true)]
    pub jobs: Option<usize>,
    /// Results file (default: <scenario name>.parquet).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Also write the kept channels of the cycles to this Parquet file.
    #[arg(long)]
    pub timeseries: Option<PathBuf>,
    /// Run only the K-th of N disjoint slices of the cycles, e.g. 2/4; `auto`: K and N of the Slurm
    /// job array task (SLURM_ARRAY_TASK_ID/_MIN/_COUNT), the output named OUT.shard-K-of-N.parquet.
    #[arg(long, value_name = "K/N", allow_hyphen_values = true)]
    pub shard: Option<String>,
    /// Continue an interrupted run with the same arguments.
    #[arg(long)]
    pub resume: bool,
    /// Apply a preset of the model(s) (`cranesim params MODEL` lists them; replaces the scenario's `preset`).
    #[arg(long, value_name = "NAME")]
    pub preset: Option<String>,
    /// Fix a parameter for all cycles: `--set cbv.psi=1` (repeatable; replaces a [vary] entry).
    #[arg(long = "set", value_name = "PATH=VALUE")]
    pub set: Vec<String>,
    /// Fix the parameters of a TOML file's `[set]` table for all cycles (`diagnose --write-set`, `optimize --best`); `--set` wins.
    #[arg(long, value_name = "FILE")]
    pub set_file: Option<PathBuf>,
    /// The vessel's RAOs from a CSV table (omega, heading, amplitude and phase of heave, roll and pitch;
    /// `cranesim params knuckle` under vessel.*), replacing the parametric RAOs and the scenario's `rao_table`.
    #[arg(long, value_name = "FILE")]
    pub rao_table: Option<PathBuf>,
    /// Overwrite existing results and time-series files.
    #[arg(long)]
    pub force: bool,
    /// Exit non-zero (3, after writing the file) when more than this fraction of the rows failed
    /// (diverged, error, timeout); a batch in which every row failed always does.
    #[arg(long, value_name = "FRACTION", default_value_t = DEFAULT_MAX_FAILED, allow_negative_numbers = true)]
    pub max_failed: f64,
    /// Save the finished cycles of a chunk at least this often [s] (besides every 256 cycles).
    #[arg(long, value_name = "SECONDS", default_value_t = scenarios::runner::CHECKPOINT_SECONDS, allow_negative_numbers = true)]
    pub checkpoint_interval: f64,
    /// Draw the parameters only, without simulating (to inspect a design of experiments).
    #[arg(long)]
    pub sample_only: bool,
    /// No progress output.
    #[arg(long)]
    pub quiet: bool,
    /// Run inside a host process (the Python package): no SIGINT/SIGTERM
    /// handlers of our own (they would take Ctrl-C from the interpreter) and
    /// no summary line on stdout. Not a flag of the command line.
    #[arg(skip)]
    pub in_process: bool,
}

/// Default of `--max-failed`: more than half of the rows failed.
pub const DEFAULT_MAX_FAILED: f64 = 0.5;

/// Exit code of a batch that finished and wrote its file, but with more
/// failed rows than `--max-failed` allows.
pub const TOO_MANY_FAILED_EXIT: u8 = 3;

/// The scenario text and where it came from.
pub fn load_scenario(arg: Option<&str>) -> Result<(String, String), String> {
    let name = arg.unwrap_or(default_name());
    if let Some(text) = builtin(name) {
        return Ok((text.to_string(), format!("built-in:{name}")));
    }
    let path = Path::new(name);
    if path.is_file() {
        let text =
            std::fs::read_to_string(path).map_err(|e| format!("cannot read {}: {e}", path.display()))?;
        return Ok((text, path.display().to_string()));
    }
    let names: Vec<String> = BUILTIN.iter().map(|(n, _)| n.to_string()).collect();
    let hint = engine::params::nearest(name, &names)
        .map(|n| format!(" (did you mean `{n}`?)"))
        .unwrap_or_default();
    Err(format!(
        "no built-in scenario or file named `{name}`{hint}; built-in scenarios: {}",
        names.join(", ")
    ))
}

/// The study file behind a [`load_scenario`] (or `optimize`) origin (none for a
/// built-in): an input no output of the command may overwrite.
pub fn scenario_input(origin: &str) -> Option<PathBuf> {
    (!origin.starts_with("built-in:")).then(|| PathBuf::from(origin))
}

/// Parses `--shard K/N` into the cycle range [start, end) of the K-th (1-based) of N slices.
pub fn shard_range(spec: Option<&str>, cycles: u64) -> Result<(u64, u64), String> {
    let Some(spec) = spec else { return Ok((0, cycles)) };
    let bad = || format!("--shard `{spec}`: expected K/N with 1 <= K <= N, e.g. --shard 2/4");
    let (k, n) = spec.split_once('/').ok_or_else(bad)?;
    let (k, n): (u64, u64) = (
        k.trim().parse().map_err(|_| bad())?,
        n.trim().parse().map_err(|_| bad())?,
    );
    if n == 0 || k == 0 || k > n {
        return Err(bad());
    }
    if n > cycles {
        return Err(format!(
            "--shard {spec}: {n} shards for {cycles} cycles leaves empty shards; use at most {cycles}"
        ));
    }
    Ok(limits::shard_bounds(k, n, cycles))
}

/// `cranesim show NAME`.
pub fn show(name: &str) -> Result<(), String> {
    let text = builtin(name)
        .or_else(|| scenarios::builtin::builtin_optimization(name))
        .ok_or_else(|| {
            let names: Vec<&str> = BUILTIN.iter().map(|(n, _)| *n).collect();
            let opt: Vec<&str> = scenarios::builtin::BUILTIN_OPTIMIZATIONS
                .iter()
                .map(|(n, _)| *n)
                .collect();
            format!(
                "no built-in scenario `{name}`; built-in scenarios: {}; built-in optimisations: {}",
                names.join(", "),
                opt.join(", ")
            )
        })?;
    print!("{text}");
    Ok(())
}

/// The shard `K/N` of a Slurm job array task, from the variables Slurm sets
/// in each task (`SLURM_ARRAY_TASK_ID`, `_MIN`, `_COUNT`, and `_STEP` for
/// `--array=a-b:s`); `env` reads one (e.g. `std::env::var`).
pub fn slurm_shard(env: impl Fn(&str) -> Option<String>) -> Result<(u64, u64), String> {
    let names = [
        "SLURM_ARRAY_TASK_ID",
        "SLURM_ARRAY_TASK_MIN",
        "SLURM_ARRAY_TASK_COUNT",
    ];
    let missing: Vec<&str> = names.iter().copied().filter(|n| env(n).is_none()).collect();
    if !missing.is_empty() {
        return Err(format!(
            "--shard auto: {} not set: not inside a Slurm job array (sbatch --array=...); give --shard K/N instead",
            missing.join(", ")
        ));
    }
    let num = |n: &str| -> Result<u64, String> {
        let v = env(n).unwrap_or_default();
        v.trim()
            .parse()
            .map_err(|_| format!("--shard auto: {n} = `{v}` is not a non-negative integer"))
    };
    let (id, min, count) = (num(names[0])?, num(names[1])?, num(names[2])?);
    let step = match env("SLURM_ARRAY_TASK_STEP") {
        Some(_) => num("SLURM_ARRAY_TASK_STEP")?.max(1),
        None => 1,
    };
    if id < min || (id - min) % step != 0 {
        return Err(format!(
            "--shard auto: SLURM_ARRAY_TASK_ID = {id} is not on the array's grid (min {min}, step {step})"
        ));
    }
    let k = (id - min) / step + 1;
    if count == 0 || k > count {
        return Err(format!(
            "--shard auto: task {k} of SLURM_ARRAY_TASK_COUNT = {count}: an array with gaps (e.g. --array=0,3) is not a K/N split; use --array=a-b"
        ));
    }
    Ok((k, count))
}

/// `path` with `.shard-K-of-N` before its extension (`r.parquet` ->
/// `r.shard-2-of-8.parquet`): array tasks never write the same file.
pub fn shard_file_name(path: &std::path::Path, k: u64, n: u64) -> PathBuf {
    let stem = path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    let ext = path
        .extension()
        .map(|e| format!(".{}", e.to_string_lossy()))
        .unwrap_or_default();
    path.with_file_name(format!("{stem}.shard-{k}-of-{n}{ext}"))
}

/// Whether an earlier attempt at the run writing `out` left its parts or
/// its finished file: a re-queued or re-tried task then resumes.
pub fn earlier_attempt_exists(out: &Path) -> bool {
    scenarios::parts::partial_dir(out).exists() || out.exists()
}

/// `cranesim run`; returns the exit code (0, or 130/143 when interrupted).
pub fn run(mut args: RunArgs) -> Result<u8, String> {
    let auto_shard = match args.shard.as_deref() {
        Some("auto") => Some(slurm_shard(|v| std::env::var(v).ok())?),
        _ => None,
    };
    if let Some((k, n)) = auto_shard {
        args.shard = Some(format!("{k}/{n}"));
    }
    let (text, origin) = load_scenario(args.scenario.as_deref())?;
    let mut scenario = parse(&text, &origin)?;
    let names = scenario.model_names().map_err(|e| format!("{origin}: {e}"))?;
    let models = scenarios::models::find_all(&names)
        .map_err(|e| format!("{origin}: `{}`: {e}", scenario.models_key()))?;
    if let Some(p) = &args.preset {
        scenario.preset = Some(p.clone());
    }
    if let Some(c) = args.cycles {
        scenario.cycles = Some(limits::check_cycles(c, "--cycles")?);
    }
    if let Some(s) = args.seed {
        scenario.seed = s;
    }
    let mut cli_set = match &args.set_file {
        Some(f) => crate::simulate::read_set_file(f)?,
        None => Vec::new(),
    };
    cli_set.extend(parse_overrides(&args.set)?);
    for (path, value) in &cli_set {
        scenario.vary.remove(path);
        scenario.set.insert(path.clone(), *value);
    }
    let mut plan = Plan::new(scenario, text.clone(), &models).map_err(|e| format!("{origin}: {e}"))?;
    plan.vessel_rao = scenarios::rao_table::for_run(
        args.rao_table.as_deref(),
        plan.scenario.rao_table.as_deref(),
        &origin,
        &models,
    )
    .map_err(|e| format!("{origin}: {e}"))?;
    let joined = names.join(", ");
    let range = shard_range(args.shard.as_deref(), plan.cycles)?;
    limits::check_cycles_per_run(range.1 - range.0, plan.cycles)?;
    let jobs = match args.jobs {
        Some(j) => limits::check_jobs(j)?,
        None => limits::cores(),
    };
    let mut out = args
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from(format!("{}.parquet", plan.scenario.name)));
    if let Some((k, n)) = auto_shard {
        // Each array task writes its own file; a re-queued task (the same K)
        // finds its parts and resumes them (or, finished, leaves the file).
        out = shard_file_name(&out, k, n);
        args.timeseries = args.timeseries.as_ref().map(|t| shard_file_name(t, k, n));
        if earlier_attempt_exists(&out) {
            args.resume = true;
        }
    }
    let out_flag = if args.out.is_some() { "--out" } else { "output" };
    let mut outputs = vec![(out.as_path(), out_flag)];
    outputs.extend(args.timeseries.as_deref().map(|t| (t, "--timeseries")));
    let scenario_file = scenario_input(&origin);
    let mut inputs = vec![];
    inputs.extend(scenario_file.as_deref().map(|p| (p, "the scenario file")));
    inputs.extend(args.set_file.as_deref().map(|p| (p, "the --set-file")));
    inputs.extend(args.rao_table.as_deref().map(|p| (p, "the --rao-table")));
    check_outputs(&outputs, &inputs)?;
    for (path, flag) in &outputs {
        check_parquet_name(path, flag)?;
    }
    if !(0.0..=1.0).contains(&args.max_failed) {
        return Err(format!(
            "--max-failed {}: a fraction of the rows, from 0 to 1",
            args.max_failed
        ));
    }
    let checkpoint = std::time::Duration::try_from_secs_f64(args.checkpoint_interval)
        .ok()
        .filter(|d| !d.is_zero())
        .ok_or_else(|| {
            format!(
                "--checkpoint-interval {}: a positive number of seconds",
                args.checkpoint_interval
            )
        })?;
    for w in plan.warnings() {
        eprintln!("warning: {origin}: {w}");
    }
    let set_json = serde_json::to_string(&plan.scenario.set).expect("serialisable");
    let mut metadata = run_metadata(&plan, &text, &origin, &names, range);
    if args.sample_only {
        // Only a drawn-only file carries the key, so earlier files compare equal.
        metadata.push(("cranesim.sample_only".into(), "true".into()));
    }
    let unfinished =
        scenarios::parts::partial_dir(&out).exists() || scenarios::parts::manifest_path(&out).exists();
    if args.resume && !unfinished && out.exists() {
        check_finished_run(&out, &metadata)?;
        println!(
            "nothing to resume: {} is complete (the run finished; no {} left); results unchanged",
            out.display(),
            scenarios::parts::partial_dir(&out).display()
        );
        return Ok(0);
    }
    if !args.resume {
        check_overwrite(&out, out_flag, args.force)?;
        if let Some(ts) = &args.timeseries {
            check_overwrite(ts, "--timeseries", args.force)?;
        }
    }
    let absolute = |p: &Path| {
        std::path::absolute(p)
            .unwrap_or_else(|_| p.to_path_buf())
            .display()
            .to_string()
    };
    let identity: BTreeMap<String, serde_json::Value> = [
        ("scenario_sha256", serde_json::json!(sha256_hex(text.as_bytes()))),
        ("model", serde_json::json!(joined)),
        ("models", serde_json::json!(names)),
        ("preset", serde_json::json!(plan.scenario.preset)),
        ("seed", serde_json::json!(plan.scenario.seed)),
        ("cycles", serde_json::json!(plan.cycles)),
        ("range", serde_json::json!([range.0, range.1])),
        ("set", serde_json::json!(set_json)),
        (
            "rao_table",
            serde_json::json!(plan.vessel_rao.as_ref().map(|r| r.sha256.clone())),
        ),
        ("sample_only", serde_json::json!(args.sample_only)),
        ("results", serde_json::json!(absolute(&out))),
        (
            "timeseries",
            serde_json::json!(args.timeseries.as_deref().map(absolute)),
        ),
        ("version", serde_json::json!(env!("CARGO_PKG_VERSION"))),
    ]
    .into_iter()
    .map(|(k, v)| (k.to_string(), v))
    .collect();
    let stop = Arc::new(AtomicUsize::new(0));
    if !args.in_process {
        crate::signals::install(&stop)?;
    }
    let cfg = RunConfig {
        jobs,
        out: out.clone(),
        timeseries: args.timeseries.clone(),
        range,
        resume: args.resume,
        sample_only: args.sample_only,
        quiet: args.quiet,
        metadata,
        identity,
        checkpoint,
        stop: Some(stop),
    };
    if !args.quiet {
        let quoted: Vec<String> = names.iter().map(|n| format!("`{n}`")).collect();
        eprintln!(
            "{}: {} cycles {}..{} of model{} {}{} on {jobs} thread{} -> {}",
            plan.scenario.name,
            range.1 - range.0,
            range.0,
            range.1,
            if names.len() > 1 { "s" } else { "" },
            quoted.join(", "),
            plan.scenario
                .preset
                .as_ref()
                .map(|p| format!(" (preset `{p}`)"))
                .unwrap_or_default(),
            if jobs == 1 { "" } else { "s" },
            out.display()
        );
    }
    let summary = run_batch(&plan, &models, &cfg)?;
    if let Some(code) = summary.interrupted {
        let signal = if code == crate::signals::SIGINT_EXIT {
            "SIGINT"
        } else {
            "SIGTERM"
        };
        let mut resume: Vec<String> = std::env::args().collect();
        if !resume.iter().any(|a| a == "--resume") {
            resume.push("--resume".into());
        }
        eprintln!(
            "interrupted by {signal}: {} of {} cycles finished and saved ({} this run) in {}; continue with:\n  {}",
            summary.saved,
            range.1 - range.0,
            summary.simulated,
            scenarios::parts::partial_dir(&out).display(),
            resume.join(" ")
        );
        return Ok(code as u8);
    }
    if args.in_process {
        return too_many_failed(&out, args.max_failed);
    }
    let counts: Vec<String> = summary.counts.iter().map(|(s, n)| format!("{n} {s}")).collect();
    let resumed = (range.1 - range.0) - summary.simulated;
    println!(
        "done: {} cycles{} this run ({}){}; wall {:.2} s ({:.1} cycles/s); peak memory {}; results {}{}",
        summary.simulated,
        if names.len() > 1 {
            format!(" x {} models", names.len())
        } else {
            String::new()
        },
        if counts.is_empty() {
            "none".to_string()
        } else {
            counts.join(", ")
        },
        if resumed > 0 {
            format!(", {resumed} resumed from an earlier run")
        } else {
            String::new()
        },
        summary.wall,
        summary.simulated as f64 / summary.wall.max(1e-9),
        summary
            .peak_rss
            .map(|b| format!("{:.1} MB", b as f64 / 1e6))
            .unwrap_or_else(|| "n/a".into()),
        out.display(),
        args.timeseries
            .as_ref()
            .map(|p| format!(", time series {}", p.display()))
            .unwrap_or_default()
    );
    too_many_failed(&out, args.max_failed)
}

/// The key-value metadata of a run's files: version, command, scenario
/// text and origin, models, preset, seed, cycles, shard, fixed values and
/// the parameter and metric column lists.
pub fn run_metadata(
    plan: &Plan,
    text: &str,
    origin: &str,
    names: &[String],
    range: (u64, u64),
) -> Vec<(String, String)> {
    let json_list = |v: Vec<&str>| serde_json::to_string(&v).expect("serialisable");
    vec![
        (
            "cranesim.version".to_string(),
            env!("CARGO_PKG_VERSION").to_string(),
        ),
        (
            "cranesim.command".to_string(),
            std::env::args().collect::<Vec<_>>().join(" "),
        ),
        ("cranesim.scenario".to_string(), text.to_string()),
        ("cranesim.scenario_origin".to_string(), origin.to_string()),
        ("cranesim.model".to_string(), names.join(", ")),
        (
            "cranesim.models".to_string(),
            json_list(names.iter().map(String::as_str).collect()),
        ),
        (
            "cranesim.preset".to_string(),
            plan.scenario.preset.clone().unwrap_or_default(),
        ),
        ("cranesim.seed".to_string(), plan.scenario.seed.to_string()),
        ("cranesim.cycles".to_string(), plan.cycles.to_string()),
        ("cranesim.shard".to_string(), format!("{}..{}", range.0, range.1)),
        (
            "cranesim.set".to_string(),
            serde_json::to_string(&plan.scenario.set).expect("serialisable"),
        ),
        (
            "cranesim.parameters".to_string(),
            json_list(plan.varied.iter().map(|v| v.0.as_str()).collect()),
        ),
        (
            "cranesim.fixed".to_string(),
            json_list(plan.fixed.iter().map(|v| v.0.as_str()).collect()),
        ),
        (
            "cranesim.metrics".to_string(),
            json_list(plan.metrics.iter().map(|m| m.0.as_str()).collect()),
        ),
    ]
    .into_iter()
    // Only a run with a table carries the key, so earlier files compare equal.
    .chain(
        plan.vessel_rao
            .as_ref()
            .map(|r| ("cranesim.rao_table".to_string(), r.id())),
    )
    .collect()
}

/// Exit code after a finished batch: [`TOO_MANY_FAILED_EXIT`] (with a
/// one-line error) when every row, or more than `max_failed` of them,
/// failed (diverged, error, timeout), counted over the whole file.
pub fn too_many_failed(out: &Path, max_failed: f64) -> Result<u8, String> {
    let counts = scenarios::analysis::results_file::status_counts(out)?;
    let total: u64 = counts.values().sum();
    let failed: Vec<(&String, &u64)> = counts
        .iter()
        .filter(|(s, _)| !matches!(s.as_str(), "ok" | "sampled"))
        .collect();
    let n_failed: u64 = failed.iter().map(|(_, n)| **n).sum();
    if total == 0 || (n_failed < total && n_failed as f64 <= max_failed * total as f64) {
        return Ok(0);
    }
    let which: Vec<String> = failed.iter().map(|(s, n)| format!("{n} {s}")).collect();
    eprintln!(
        "error: {n_failed} of {total} rows failed ({}){}; the results are written to {} (`cranesim summarize {}` lists the reasons)",
        which.join(", "),
        if n_failed == total {
            " — every row".to_string()
        } else {
            format!(", more than --max-failed {max_failed}")
        },
        out.display(),
        out.display()
    );
    Ok(TOO_MANY_FAILED_EXIT)
}
