//! `cranesim diagnose --model MODEL --measured FILE [--map FILE] [--json] [--report DIR]`.

use scenarios::diagnose::{diagnose, CauseResult, DiagnoseOptions, Diagnosis};
use scenarios::measured::{load_measured, read_channel_map, ModelChannels};
use std::path::PathBuf;

/// Arguments of `cranesim diagnose`.
#[derive(clap::Args)]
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
    /// Fit only these causes (repeatable; default: all).
    #[arg(long = "cause")]
    pub causes: Vec<String>,
    /// Known settings of the test rig applied to every experiment (`--set path=value`).
    #[arg(long = "set", value_name = "PATH=VALUE")]
    pub set: Vec<String>,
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
    serde_json::json!({
        "name": c.name, "description": c.description, "signature": c.signature,
        "params": params, "intervals": intervals, "no_effect": no_effect,
        "heldout_gain": c.heldout_gain, "gain_over_noise": c.gain_over_noise,
        "cost_estimation": c.cost_estimation, "cost_heldout": c.cost_heldout, "score": c.score,
        "significant": c.significant, "evaluations": c.evaluations,
    })
}

/// The diagnosis as one JSON object.
pub fn to_json(d: &Diagnosis, channels: &serde_json::Value) -> serde_json::Value {
    serde_json::json!({
        "verdict": d.verdict,
        "named": d.named,
        "ambiguous_with": d.ambiguous_with,
        "causes": d.causes.iter().map(cause_json).collect::<Vec<_>>(),
        "combined": d.combined.as_ref().map(cause_json),
        "estimation": d.estimation, "heldout": d.heldout,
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
        only: (!a.causes.is_empty()).then(|| a.causes.clone()),
        channels: data.channels.clone(),
        ..DiagnoseOptions::default()
    };
    let settings = vec![fixed.clone(); data.experiments.len()];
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
    if a.json {
        println!("{}", to_json(&d, &report.json));
        return Ok(());
    }
    println!(
        "{} experiments ({} estimation, held out: {}); noise: {}",
        data.experiments.len(),
        d.estimation.len(),
        d.heldout.join(", "),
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
        "{:<3} {:<20} {:>5} {:>12} {:>12}  parameters (95 % interval)",
        "", "cause", "sig", "heldout_gain", "gain/noise"
    );
    for (i, c) in d.causes.iter().enumerate() {
        let ps: Vec<String> = c
            .params
            .iter()
            .map(|p| {
                format!(
                    "{} = {:.4e} [{:.3e}, {:.3e}]",
                    p.path, p.value, p.interval.0, p.interval.1
                )
            })
            .collect();
        println!(
            "{:<3} {:<20} {:>5} {:>12.4} {:>12.3}  {}",
            i + 1,
            c.name,
            if c.significant { "yes" } else { "no" },
            c.heldout_gain,
            c.gain_over_noise,
            ps.join("; ")
        );
    }
    if let Some(c) = &d.combined {
        println!("best pair {}: held-out gain {:.4}", c.name, c.heldout_gain);
    }
    println!("{}", report.text);
    println!("verdict: {}", d.verdict);
    println!("({wall:.1} s)");
    Ok(())
}
