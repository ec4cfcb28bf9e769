//! `cranesim diagnose --model MODEL --measured FILE [--map FILE] [--json] [--report DIR]
//! [--tolerance PATH=VALUE] [--write-set FILE]` and `cranesim causes MODEL`.

use engine::identify::cause::Tolerance;
use scenarios::diagnose::{diagnose, CauseResult, DiagnoseOptions, Diagnosis};
use scenarios::measured::{load_measured, read_channel_map, ModelChannels};
use std::path::PathBuf;

/// Arguments of `cranesim diagnose`.
///
/// Gains, in the text and the JSON alike: `heldout_gain` is the share of
/// the excess held-out misfit a cause removes, (J0 - J) / (J0 - N), with J
/// the held-out sum of squared residuals over the sensor noise and N its
/// samples (1 = the cause explains everything above the noise);
/// `gain_over_noise` is (J0 - J) / N, in noise variances per sample.
/// Verdicts (`verdict_kind`): `agrees`, `explained` (named causes, each
/// outside its tolerance), `unexplained` (with the residual's signature).
#[derive(clap::Args)]
#[command(
    after_help = "Gains: heldout_gain = share of the excess held-out misfit removed, (J0 - J) / (J0 - N) \
(J: held-out sum of squared residuals over the sensor noise, N: samples); gain_over_noise = (J0 - J) / N \
[noise variances per sample]. verdict_kind: agrees | explained | unexplained."
)]
pub struct DiagnoseArgs {
    /// Model name.
    #[arg(long)]
    pub model: String,
    /// Measured data (Parquet or CSV).
    #[arg(long)]
    pub measured: PathBuf,
    /// Channel map (TOML); default: columns named like the model's channels, SI units.
    #[arg(long)]
    pub map: Option<PathBuf>,
    /// Print the result as one JSON object.
    #[arg(long)]
    pub json: bool,
    /// Write plots and a Parquet of residuals into this directory.
    #[arg(long)]
    pub report: Option<PathBuf>,
    /// Held-out experiment name (repeatable; default: the last experiment).
    #[arg(long)]
    pub holdout: Vec<String>,
    /// loo: leave one experiment out (each held out in turn, causes ranked by
    /// the gain summed over the folds); auto (default): loo for two or three
    /// experiments without --holdout, else one split; off: one split.
    #[arg(
        long = "cross-validation",
        value_name = "auto|off|loo",
        default_value = "auto"
    )]
    pub cross_validation: String,
    /// Fit only these causes (repeatable; default: all).
    #[arg(long = "cause")]
    pub causes: Vec<String>,
    /// Known settings of the test rig applied to every experiment (`--set path=value`).
    #[arg(long = "set", value_name = "PATH=VALUE")]
    pub set: Vec<String>,
    /// A cause parameter's engineering tolerance, in its unit or as `5%`;
    /// `offset.CHANNEL=VALUE` a sensor's accuracy [SI] (repeatable; `cranesim causes MODEL` lists the defaults).
    #[arg(long = "tolerance", value_name = "PATH=VALUE")]
    pub tolerance: Vec<String>,
    /// Write the named causes' fitted values as a `[set]` TOML for `simulate --set-file`, `run` and scenario files.
    #[arg(long, value_name = "FILE")]
    pub write_set: Option<PathBuf>,
    /// Overwrite an existing --write-set file.
    #[arg(long)]
    pub force: bool,
    /// Leave the model's own step error out of the intervals (by default one
    /// step-halving replay per fit estimates it): only for data made by the
    /// model at its own step, e.g. `cranesim measure` without --plant-dt.
    #[arg(long = "no-step-error")]
    pub no_step_error: bool,
    /// No progress lines on stderr (warnings and errors still go there).
    #[arg(long)]
    pub quiet: bool,
}

/// `--tolerance PATH=VALUE` parsed (the paths are checked by the diagnosis).
fn parse_tolerances(items: &[String]) -> Result<Vec<(String, Tolerance)>, String> {
    items
        .iter()
        .map(|t| {
            let (path, value) = t.split_once('=').ok_or_else(|| {
                format!("--tolerance `{t}`: give PATH=VALUE, e.g. fluid.bulk_modulus=5% or offset.p2=1e5")
            })?;
            let tol = Tolerance::parse(value).map_err(|e| format!("--tolerance {}: {e}", path.trim()))?;
            Ok((path.trim().to_string(), tol))
        })
        .collect()
}

/// Prints the causes of `model` with their tolerances (`cranesim causes`).
pub fn print_causes(model: &dyn engine::sim::Model, json: bool) {
    let causes = model.causes();
    let outputs = model.replay_channels().outputs;
    if json {
        let c: Vec<serde_json::Value> = causes
            .iter()
            .map(|c| {
                serde_json::json!({
                    "name": c.name, "description": c.description, "signature": c.signature,
                    "params": c.params.iter().map(|p| serde_json::json!({
                        "path": p.path, "no_effect": p.no_effect, "lo": p.lo, "hi": p.hi, "log": p.log,
                        "tolerance": p.tolerance.describe(), "tolerance_band": [p.tolerance_band().0, p.tolerance_band().1],
                    })).collect::<Vec<_>>(),
                })
            })
            .collect();
        let sensors: serde_json::Map<String, serde_json::Value> = outputs
            .iter()
            .map(|o| {
                (
                    o.name.to_string(),
                    serde_json::json!(model.sensor_accuracy(o.name)),
                )
            })
            .collect();
        println!(
            "{}",
            serde_json::json!({"model": model.name(), "causes": c, "sensor_accuracy": sensors})
        );
        return;
    }
    println!(
        "{:<20} {:<34} {:>11} {:>11} {:>11} {:>10}  what it is",
        "cause", "parameter", "no effect", "fit lo", "fit hi", "tolerance"
    );
    for c in &causes {
        for (k, p) in c.params.iter().enumerate() {
            println!(
                "{:<20} {:<34} {:>11.4e} {:>11.4e} {:>11.4e} {:>10}  {}",
                if k == 0 { c.name } else { "" },
                p.path,
                p.no_effect,
                p.lo,
                p.hi,
                format!("±{}", p.tolerance.describe()),
                if k == 0 { c.description } else { "" }
            );
        }
    }
    println!(
        "\nsensor accuracy (a fitted offset inside it is no finding; `--tolerance offset.CHANNEL=VALUE`):"
    );
    for o in &outputs {
        match model.sensor_accuracy(o.name) {
            Some(a) => println!("  {:<16} ±{a:.3e} {}", o.name, o.unit),
            None => println!(
                "  {:<16} not declared (only statistical significance counts)",
                o.name
            ),
        }
    }
}

/// Writes the named causes' fitted values as a `[set]` TOML.
fn write_set_file(path: &std::path::Path, d: &Diagnosis, model: &str, force: bool) -> Result<(), String> {
    if path.exists() && !force {
        return Err(format!(
            "--write-set {}: exists; pass --force to overwrite",
            path.display()
        ));
    }
    let mut text = format!(
        "# The extended model of `cranesim diagnose --model {model}`: the named causes' fitted values.\n# Verdict: {}\n# Use: cranesim simulate {model} --set-file THIS, or a scenario's [set].\n[set]\n",
        scenarios::measured::one_line(d.verdict.replace('\n', " "))
    );
    let deviation = |path: &str| {
        d.causes
            .iter()
            .chain(d.combined.as_ref())
            .flat_map(|c| &c.params)
            .find(|p| p.path == path)
            .and_then(|p| p.deviation)
    };
    for (p, v) in &d.final_overrides {
        match deviation(p) {
            // Known per experiment: the fitted deviation applies to each
            // experiment's own value, which a [set] cannot hold.
            Some(kind) => text.push_str(&format!(
                "# \"{p}\": fitted {kind} {v:e} on each experiment's known value (apply it to your own settings)\n"
            )),
            None => text.push_str(&format!("\"{p}\" = {v:e}\n")),
        }
    }
    let tmp = path.with_extension("toml.partial");
    std::fs::write(&tmp, text)
        .and_then(|_| std::fs::rename(&tmp, path))
        .map_err(|e| format!("--write-set {}: {e}", path.display()))
}

fn cause_json(c: &CauseResult) -> serde_json::Value {
    let params: serde_json::Map<String, serde_json::Value> = c
        .params
        .iter()
        .map(|p| (p.path.clone(), serde_json::json!(p.value)))
        .collect();
    let intervals: serde_json::Map<String, serde_json::Value> = c
        .params
        .iter()
        .map(|p| (p.path.clone(), serde_json::json!([p.interval.0, p.interval.1])))
        .collect();
    let no_effect: serde_json::Map<String, serde_json::Value> = c
        .params
        .iter()
        .map(|p| (p.path.clone(), serde_json::json!(p.no_effect)))
        .collect();
    let tolerances: serde_json::Map<String, serde_json::Value> = c
        .params
        .iter()
        .map(|p| (p.path.clone(), serde_json::json!([p.tolerance.0, p.tolerance.1])))
        .collect();
    let cost = |v: f64| {
        if v.is_finite() {
            serde_json::json!(v)
        } else {
            serde_json::Value::Null
        }
    };
    serde_json::json!({
        "name": c.name, "description": c.description, "signature": c.signature,
        "params": params, "intervals": intervals, "no_effect": no_effect, "tolerances": tolerances,
        "outside_tolerance": c.params.iter().any(|p| p.outside_tolerance),
        "heldout_gain": c.heldout_gain, "explained_share": c.heldout_gain, "gain_over_noise": c.gain_over_noise,
        "cost_estimation": cost(c.cost_estimation), "cost_heldout": c.cost_heldout, "cost_allowed": c.cost_allowed, "score": c.score,
        "significant": c.significant, "relevant": c.relevant, "evaluations": c.evaluations,
    })
}

/// The diagnosis as one JSON object.
pub fn to_json(d: &Diagnosis, channels: &serde_json::Value) -> serde_json::Value {
    let signature: Vec<serde_json::Value> = d
        .signature
        .channels
        .iter()
        .map(|c| {
            serde_json::json!({
                "channel": c.channel, "excess_share": c.excess_share, "bias_sigma": c.bias_sigma, "bias": c.bias,
                "phase_share": scenarios::diagnose::signature::phase_names(&d.signature.input).iter().zip(c.phase_share)
                    .map(|(n, v)| (n.clone(), serde_json::json!(v))).collect::<serde_json::Map<_, _>>(),
                "frequency_hz": c.frequency_hz,
                "peaks": c.peaks.iter().map(|(f, a)| serde_json::json!({"frequency_hz": f, "amplitude": a})).collect::<Vec<_>>(),
                "lag_s": if c.lag_s.is_finite() { serde_json::json!(c.lag_s) } else { serde_json::Value::Null },
                "measured_frequency_hz": c.measured_hz, "model_frequency_hz": c.model_hz,
            })
        })
        .collect();
    serde_json::json!({
        "verdict": d.verdict,
        "verdict_kind": d.verdict_kind.as_str(),
        "excess": {"nominal": d.excess.nominal, "remaining": d.excess.remaining, "allowed": d.excess.allowed, "allowed_half_step": d.excess.allowed_half_step},
        "signature": signature,
        "sensors": d.sensors.as_ref().map(cause_json),
        "sensor_findings": d.sensor_findings,
        "named": d.named,
        "ambiguous_with": d.ambiguous_with,
        "causes": d.causes.iter().map(cause_json).collect::<Vec<_>>(),
        "combined": d.combined.as_ref().map(cause_json),
        "estimation": d.estimation, "heldout": d.heldout,
        "cross_validation": if d.folds.len() > 1 { "leave-one-experiment-out" } else { "single split" },
        "folds": d.folds.iter().map(|f| serde_json::json!({"estimation": f.estimation, "heldout": f.heldout})).collect::<Vec<_>>(),
        "noise": d.noise.iter().map(|(c, s)| (c.clone(), serde_json::json!(s))).collect::<serde_json::Map<_, _>>(),
        "baseline": {"cost_estimation": d.baseline.0, "cost_heldout": d.baseline.1,
                     "samples_estimation": d.baseline.2, "samples_heldout": d.baseline.3},
        "channels": channels,
        "warnings": d.warnings,
        "final_overrides": d.final_overrides.iter().map(|(p, v)| (p.clone(), serde_json::json!(v))).collect::<serde_json::Map<_, _>>(),
    })
}

/// The `--set` overrides, parsed and checked against the parameters of
/// `model`: an unknown path (with the nearest known one) or a value out of
/// its range is refused here, before any data is read.
fn fixed_settings(model: &dyn engine::sim::Model, set: &[String]) -> Result<Vec<(String, f64)>, String> {
    use engine::params::ParamError;
    let fixed = crate::simulate::parse_overrides(set).map_err(|e| format!("--set: {e}"))?;
    let entries = model.parameters();
    for (path, value) in &fixed {
        let error = match entries.iter().find(|e| &e.path == path) {
            None => {
                let known: Vec<String> = entries.iter().map(|e| e.path.clone()).collect();
                Some(ParamError::UnknownPath {
                    path: path.clone(),
                    nearest: engine::params::nearest(path, &known),
                })
            }
            Some(e) if !(value.is_finite() && *value >= e.info.min && *value <= e.info.max) => {
                Some(ParamError::OutOfRange {
                    path: path.clone(),
                    value: *value,
                    min: e.info.min,
                    max: e.info.max,
                    unit: e.info.unit,
                })
            }
            Some(_) => None,
        };
        if let Some(e) = error {
            return Err(format!("--set: {e} (model `{}`)", model.name()));
        }
    }
    Ok(fixed)
}

/// The indices of the `--holdout` experiments; an unknown name (with the
/// nearest one) or a name given twice is refused.
fn holdout_indices(holdout: &[String], names: &[&str], file: &str) -> Result<Option<Vec<usize>>, String> {
    if holdout.is_empty() {
        return Ok(None);
    }
    let mut out = Vec::new();
    for (k, h) in holdout.iter().enumerate() {
        if holdout[..k].contains(h) {
            return Err(format!(
                "--holdout `{h}` is given twice; name each held-out experiment of {file} once"
            ));
        }
        let i = names.iter().position(|n| n == h).ok_or_else(|| {
            let hint = scenarios::measured::nearest(h, names.iter().copied())
                .map(|n| format!(" (did you mean `{n}`?)"))
                .unwrap_or_default();
            format!(
                "--holdout `{h}`: no such experiment in {file}{hint}; it has {}",
                names.join(", ")
            )
        })?;
        out.push(i);
    }
    Ok(Some(out))
}

/// Runs `cranesim diagnose`.
pub fn run(a: DiagnoseArgs) -> Result<(), String> {
    let model = scenarios::models::find(&a.model)?;
    if model.replay_channels().inputs.is_empty() {
        return Err(format!("model `{}` cannot replay measured data", model.name()));
    }
    // Everything that can be checked without the data first: settings,
    // causes, the report directory.
    let fixed = fixed_settings(model, &a.set)?;
    let known: Vec<&str> = model.causes().iter().map(|c| c.name).collect();
    for c in &a.causes {
        if !known.contains(&c.as_str()) {
            return Err(format!(
                "--cause `{c}`: unknown; the causes of `{}` are {}",
                model.name(),
                known.join(", ")
            ));
        }
    }
    if let Some(dir) = &a.report {
        engine::output::check_output_dir(dir, "--report")?;
    }
    let tolerances = parse_tolerances(&a.tolerance)?;
    scenarios::diagnose::check_tolerance_paths(model, &tolerances)?;
    let cross_validation = scenarios::diagnose::CrossValidation::parse(&a.cross_validation)?;
    if let Some(p) = &a.write_set {
        if p.extension().and_then(|e| e.to_str()) != Some("toml") {
            return Err(format!("--write-set {}: give a .toml file", p.display()));
        }
        let mut inputs = vec![(a.measured.as_path(), "the --measured data")];
        inputs.extend(a.map.as_deref().map(|m| (m, "the --map")));
        crate::outputs::check_outputs(&[(p, "--write-set")], &inputs)?;
        if p.exists() && !a.force {
            return Err(format!(
                "--write-set {}: exists; pass --force to overwrite",
                p.display()
            ));
        }
    }
    let mc = ModelChannels::of_model(model, &fixed);
    let map = a.map.as_deref().map(read_channel_map).transpose()?;
    let data = load_measured(&a.measured, map.as_ref(), &mc)?;
    for w in &data.warnings {
        eprintln!("warning: {w}");
    }
    let names: Vec<&str> = data.experiments.iter().map(|e| e.name.as_str()).collect();
    let file = a.measured.display().to_string();
    let holdout = holdout_indices(&a.holdout, &names, &file)?;
    let opts = DiagnoseOptions {
        holdout,
        cross_validation,
        progress: !a.quiet,
        step_error: !a.no_step_error,
        only: (!a.causes.is_empty()).then(|| a.causes.clone()),
        channels: data.channels.clone(),
        tolerances,
        ..DiagnoseOptions::default()
    };
    // Each experiment: the --set values, then its own known settings.
    let settings: Vec<Vec<(String, f64)>> = data
        .experiments
        .iter()
        .map(|e| fixed.iter().cloned().chain(e.settings.iter().cloned()).collect())
        .collect();
    let start = std::time::Instant::now();
    let d =
        diagnose(model, &data.experiments, settings.clone(), &opts).map_err(|e| format!("{file}: {e}"))?;
    let wall = start.elapsed().as_secs_f64();
    for w in &d.warnings {
        eprintln!("warning: {w}");
    }
    let report = crate::report::channel_report(model, &data.experiments, &settings, &d);
    if let Some(dir) = &a.report {
        crate::report::write_report(dir, model, &data.experiments, &settings, &d)?;
    }
    if let Some(p) = &a.write_set {
        write_set_file(p, &d, model.name(), a.force)?;
    }
    if a.json {
        println!("{}", to_json(&d, &report.json));
        return Ok(());
    }
    let split = if d.folds.len() > 1 {
        format!("leave one out: each held out in turn, {} folds", d.folds.len())
    } else {
        format!(
            "{} estimation, held out: {}",
            d.estimation.len(),
            d.heldout.join(", ")
        )
    };
    println!(
        "{} experiments ({split}); noise: {}",
        data.experiments.len(),
        d.noise
            .iter()
            .map(|(c, s)| format!("{c} {s:.3e}"))
            .collect::<Vec<_>>()
            .join(", ")
    );
    println!(
        "baseline cost per held-out sample {:.2} (1.0 = noise only)",
        d.baseline.1 / d.baseline.3 as f64
    );
    println!(
        "{:<3} {:<20} {:>5} {:>8} {:>12} {:>12}  parameters (95 % interval; tolerance)",
        "", "cause", "sig", "relevant", "heldout_gain", "gain/noise"
    );
    for (i, c) in d.causes.iter().chain(d.sensors.as_ref()).enumerate() {
        let ps: Vec<String> = c
            .params
            .iter()
            .map(|p| {
                format!(
                    "{} = {:.4e} [{:.3e}, {:.3e}; {:.3e}, {:.3e}]",
                    p.path, p.value, p.interval.0, p.interval.1, p.tolerance.0, p.tolerance.1
                )
            })
            .collect();
        println!(
            "{:<3} {:<20} {:>5} {:>8} {:>12.4} {:>12.3}  {}",
            i + 1,
            c.name,
            if c.significant { "yes" } else { "no" },
            if c.relevant { "yes" } else { "no" },
            c.heldout_gain,
            c.gain_over_noise,
            ps.join("; ")
        );
    }
    if let Some(c) = &d.combined {
        println!("best pair {}: held-out gain {:.4}", c.name, c.heldout_gain);
    }
    println!("{}", report.text);
    for f in &d.sensor_findings {
        println!("sensor finding: {f}");
    }
    println!(
        "excess misfit [noise variances per held-out sample]: nominal {:.2}, final {:.2}, least within tolerances {:.2}{}",
        d.excess.nominal,
        d.excess.remaining,
        d.excess.allowed,
        d.excess
            .allowed_half_step
            .map(|h| format!(" ({h:.2} with the model's step halved)"))
            .unwrap_or_default()
    );
    println!("residual: {}", d.signature.summary());
    println!("verdict_kind: {}", d.verdict_kind.as_str());
    println!("verdict: {}", d.verdict);
    println!("({wall:.1} s)");
    Ok(())
}
