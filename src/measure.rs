//! `cranesim measure MODEL --plant-effect NAME=VALUE ... --noise ... --out FILE`:
//! synthetic measured data with a planted effect (issue 4), as Parquet
//! (`FILE.parquet`) or CSV (`FILE.csv`).

use scenarios::synth::{default_experiments, synthesize, write_measured, write_measured_csv, PlantSpec};
use std::path::{Path, PathBuf};

/// Arguments of `cranesim measure`.
#[derive(clap::Args)]
pub struct MeasureArgs {
    /// Model name.
    pub model: String,
    /// A planted effect: a cause name or parameter path, `=` its value (repeatable).
    #[arg(long = "plant-effect", value_name = "NAME=VALUE")]
    pub effects: Vec<String>,
    /// Sensor noise std per channel, e.g. `p=2.5e4,x=1e-4` (SI; `none` for none; default `x=1e-4,p=2.5e4`).
    #[arg(long)]
    pub noise: Vec<String>,
    /// Sensor offsets per channel, e.g. `p2=5e4` (SI).
    #[arg(long = "offset")]
    pub offsets: Vec<String>,
    /// Seed of the noise.
    #[arg(long, default_value_t = 1, allow_negative_numbers = true)]
    pub seed: u64,
    /// Sample spacing of the data [s].
    #[arg(long, default_value_t = 0.01, allow_negative_numbers = true)]
    pub sample_dt: f64,
    /// Mechanical step of the plant [s] (default: the model's own `numerics.dt`).
    #[arg(long, allow_negative_numbers = true)]
    pub plant_dt: Option<f64>,
    /// Output file: `.parquet` or `.csv` (by extension).
    #[arg(long)]
    pub out: PathBuf,
    /// Overwrite an existing --out file.
    #[arg(long)]
    pub force: bool,
}

/// Resolves `NAME=VALUE`: NAME a cause of the model (its first parameter) or a parameter path.
fn effect(model: &dyn engine::sim::Model, text: &str) -> Result<(String, f64), String> {
    let (name, value) = crate::simulate::parse_overrides(&[text.to_string()])?.remove(0);
    let path = model
        .causes()
        .iter()
        .find(|c| c.name == name)
        .map(|c| c.params[0].path.to_string())
        .unwrap_or(name.clone());
    let entry = model
        .parameters()
        .into_iter()
        .find(|e| e.path == path)
        .ok_or_else(|| {
            let causes: Vec<&str> = model.causes().iter().map(|c| c.name).collect();
            format!(
                "--plant-effect `{name}`: neither a cause ({}) nor a parameter of `{}`",
                causes.join(", "),
                model.name()
            )
        })?;
    if !(value.is_finite() && value >= entry.info.min && value <= entry.info.max) {
        return Err(format!(
            "--plant-effect {path} = {value} is outside its allowed range [{}, {}]{}",
            entry.info.min,
            entry.info.max,
            engine::params::unit_suffix(entry.info.unit)
        ));
    }
    Ok((path, value))
}

/// `CH=VALUE` pairs; `p` stands for every pressure channel (`p1`, `p2`, `p3`).
fn per_channel(flag: &str, texts: &[String], outputs: &[String]) -> Result<Vec<(String, f64)>, String> {
    let mut out = Vec::new();
    for t in texts.iter().flat_map(|t| t.split(',')) {
        let (ch, v) = t
            .split_once('=')
            .ok_or_else(|| format!("{flag} `{t}`: expected CHANNEL=VALUE, e.g. {flag} p=2.5e4,x=1e-4"))?;
        let v: f64 = v
            .trim()
            .parse()
            .map_err(|_| format!("{flag} `{t}`: `{v}` is not a number"))?;
        let ch = ch.trim();
        let targets: Vec<&String> = if ch == "p" {
            outputs.iter().filter(|o| o.starts_with('p')).collect()
        } else {
            outputs.iter().filter(|o| *o == ch).collect()
        };
        if targets.is_empty() {
            return Err(format!(
                "{flag} `{ch}`: unknown channel; outputs are {} (or `p` for all pressures)",
                outputs.join(", ")
            ));
        }
        if flag == "--noise" && (v < 0.0 || !v.is_finite()) {
            return Err(format!("--noise {ch} = {v}: a standard deviation must be >= 0"));
        }
        for c in targets {
            out.retain(|(n, _): &(String, f64)| n != c);
            out.push((c.clone(), v));
        }
    }
    Ok(out)
}

/// The output formats of `--out`, by file extension.
#[derive(Clone, Copy, PartialEq)]
enum Format {
    Parquet,
    Csv,
}

/// The format of `--out` from its extension.
fn format_of(out: &Path) -> Result<Format, String> {
    let ext = out
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    match ext.as_deref() {
        Some("parquet") => Ok(Format::Parquet),
        Some("csv") => Ok(Format::Csv),
        other => Err(format!(
            "--out {}: unknown format {}; give a .parquet or .csv file name",
            out.display(),
            other.map_or("(no extension)".to_string(), |e| format!("`.{e}`"))
        )),
    }
}

/// Runs `cranesim measure`.
pub fn run(a: MeasureArgs) -> Result<(), String> {
    let model = scenarios::models::find(&a.model)?;
    crate::outputs::check_outputs(&[(&a.out, "--out")], &[])?;
    crate::outputs::check_overwrite(&a.out, "--out", a.force)?;
    let format = format_of(&a.out)?;
    let effects = a
        .effects
        .iter()
        .map(|e| effect(model, e))
        .collect::<Result<Vec<_>, _>>()?;
    let rc = model.replay_channels();
    let outputs: Vec<String> = rc.outputs.iter().map(|c| c.name.to_string()).collect();
    let noise_text = if a.noise.is_empty() {
        vec!["x=1e-4,p=2.5e4".to_string()]
    } else {
        a.noise.clone()
    };
    let noise = if noise_text.iter().any(|t| t == "none") {
        vec![]
    } else {
        per_channel("--noise", &noise_text, &outputs)?
    };
    let offsets = per_channel("--offset", &a.offsets, &outputs)?;
    if !(a.sample_dt.is_finite() && a.sample_dt > 0.0) {
        return Err(format!(
            "--sample-dt must be a positive number of seconds, got {}",
            a.sample_dt
        ));
    }
    // The plant integrates with the model's own step unless told otherwise:
    // a finer step alone shows as a large time-domain discrepancy while
    // lowering (p2: 15 bar rms at 1 ms against 5 ms: the limit cycle of two
    // throttling valves in series drifts in phase), which is the model's
    // discretisation, not a planted effect.
    let default_dt = model
        .parameters()
        .into_iter()
        .find(|e| e.path == "numerics.dt")
        .map(|e| e.value)
        .unwrap_or(5e-3);
    let plant_dt = a.plant_dt.unwrap_or(default_dt);
    // The data must be usable: no finer than the plant records, no coarser
    // than the model can be compared at (`Model::max_sample_step`).
    if a.sample_dt < plant_dt {
        return Err(format!(
            "--sample-dt {} s is finer than the plant step {plant_dt} s (--plant-dt or numerics.dt); the plant records at most one sample per step",
            a.sample_dt
        ));
    }
    if let Some(max) = model.max_sample_step() {
        if a.sample_dt > max {
            return Err(format!(
                "--sample-dt {} s is coarser than the {max} s model `{}` can be compared at",
                a.sample_dt,
                model.name()
            ));
        }
    }
    let spec = PlantSpec {
        effects: effects.clone(),
        noise: noise.clone(),
        offsets: offsets.clone(),
        seed: a.seed,
        sample_dt: a.sample_dt,
        plant_dt,
        experiments: {
            let own = model.measurement_experiments();
            if own.is_empty() {
                default_experiments()
            } else {
                own.into_iter()
                    .map(|(name, settings)| scenarios::synth::ExperimentSpec {
                        name: name.into(),
                        settings: settings.into_iter().map(|(k, v)| (k.to_string(), v)).collect(),
                    })
                    .collect()
            }
        },
    };
    let data = synthesize(model, &spec)?;
    let units: Vec<(String, String)> = rc
        .inputs
        .iter()
        .chain(&rc.outputs)
        .map(|c| (c.name.to_string(), c.unit.to_string()))
        .collect();
    let json = |v: &[(String, f64)]| {
        serde_json::to_string(&v.iter().cloned().collect::<std::collections::BTreeMap<_, _>>()).unwrap()
    };
    let meta = vec![
        (
            "cranesim.version".to_string(),
            env!("CARGO_PKG_VERSION").to_string(),
        ),
        (
            "cranesim.command".to_string(),
            std::env::args().collect::<Vec<_>>().join(" "),
        ),
        ("cranesim.model".to_string(), model.name().to_string()),
        ("cranesim.planted".to_string(), json(&effects)),
        ("cranesim.noise".to_string(), json(&noise)),
        ("cranesim.offsets".to_string(), json(&offsets)),
        ("cranesim.seed".to_string(), a.seed.to_string()),
    ];
    match format {
        Format::Parquet => write_measured(&a.out, &data, &units, &meta)?,
        Format::Csv => write_measured_csv(&a.out, &data, &units, &meta)?,
    }
    let total: f64 = data.iter().map(|e| e.time.last().copied().unwrap_or(0.0)).sum();
    println!(
        "{} experiments, {total:.1} s in all, planted {:?}, written to {}",
        data.len(),
        effects,
        Path::new(&a.out).display()
    );
    Ok(())
}
