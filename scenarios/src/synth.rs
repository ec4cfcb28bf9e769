//! Synthetic "measured" data (issue 4, `cranesim measure`): the model runs
//! its duty cycle with planted effects, finer than the diagnosis steps (the
//! plant), and its sensors add white noise and offsets. Each experiment is a
//! duty cycle of its own (strokes, speeds); the command `u_ref` is recorded
//! as the input, the outputs as the measurement.

use crate::measured::Experiment;
use crate::rng::cycle_stream;
use engine::sim::{Model, RunOptions};
use rand_distr::{Distribution, Normal};

/// One experiment of a synthetic data set.
#[derive(Clone, Debug)]
pub struct ExperimentSpec {
    /// Name (the `experiment` column).
    pub name: String,
    /// Duty-cycle settings (dotted paths).
    pub settings: Vec<(String, f64)>,
}

/// What to synthesise.
#[derive(Clone, Debug)]
pub struct PlantSpec {
    /// Planted effects as parameter overrides.
    pub effects: Vec<(String, f64)>,
    /// Sensor noise standard deviation per output channel (SI).
    pub noise: Vec<(String, f64)>,
    /// Sensor offsets per output channel (SI).
    pub offsets: Vec<(String, f64)>,
    /// Seed of the noise.
    pub seed: u64,
    /// Sample spacing of the data [s].
    pub sample_dt: f64,
    /// Mechanical step of the plant [s].
    pub plant_dt: f64,
    /// The experiments.
    pub experiments: Vec<ExperimentSpec>,
}

/// Realistic sensor noise (standard deviations, SI) of the boom's outputs:
/// 0.1 mm on the stroke, 0.25 bar on each pressure (assumption: about 0.1 %
/// of a 250 bar pressure transducer's range; a magnetostrictive position
/// sensor's resolution).
pub fn realistic_noise() -> Vec<(String, f64)> {
    vec![
        ("x".into(), 1e-4),
        ("p1".into(), 2.5e4),
        ("p2".into(), 2.5e4),
        ("p3".into(), 2.5e4),
    ]
}

/// The default three experiments of the boom (about 52 s): the full stroke
/// of DESIGN.md's duty cycle, then short moves low and high in the stroke
/// (so stroke-dependent effects, the oil column's frequency above all, show).
pub fn default_experiments() -> Vec<ExperimentSpec> {
    let s = |v: &[(&str, f64)]| v.iter().map(|(k, x)| (k.to_string(), *x)).collect();
    vec![
        ExperimentSpec {
            name: "full-stroke".into(),
            settings: vec![],
        },
        ExperimentSpec {
            name: "low-stroke".into(),
            settings: s(&[
                ("cycle.stroke_low", 0.1),
                ("cycle.stroke_high", 0.45),
                ("cycle.move_time", 5.0),
                ("cycle.hold_time", 2.0),
            ]),
        },
        ExperimentSpec {
            name: "high-stroke".into(),
            settings: s(&[
                ("cycle.stroke_low", 0.55),
                ("cycle.stroke_high", 0.9),
                ("cycle.move_time", 5.0),
                ("cycle.hold_time", 2.0),
            ]),
        },
    ]
}

/// Runs the plant and samples its sensors.
pub fn synthesize(model: &dyn Model, spec: &PlantSpec) -> Result<Vec<Experiment>, String> {
    let channels = model.replay_channels();
    if channels.inputs.is_empty() {
        return Err(format!(
            "model `{}` cannot produce measured data (no replay channels)",
            model.name()
        ));
    }
    let mut out = Vec::new();
    for (i, e) in spec.experiments.iter().enumerate() {
        let mut o = e.settings.clone();
        o.push(("numerics.dt".into(), spec.plant_dt));
        o.extend(spec.effects.iter().cloned());
        let run = model
            .simulate(&o, &RunOptions::recording(Some(spec.sample_dt)))
            .map_err(|err| format!("experiment `{}`: the plant failed: {err}", e.name))?;
        let rec = run.recording;
        let mut rng = cycle_stream(spec.seed, i as u64);
        let pick = |name: &str| {
            rec.channel(name)
                .map(|c| c.to_vec())
                .ok_or_else(|| format!("no channel `{name}`"))
        };
        let inputs = channels
            .inputs
            .iter()
            .map(|c| Ok((c.name.to_string(), pick(c.name)?)))
            .collect::<Result<_, String>>()?;
        let mut outputs = Vec::new();
        for c in &channels.outputs {
            let mut y = pick(c.name)?;
            let sd = spec
                .noise
                .iter()
                .find(|(n, _)| n == c.name)
                .map(|x| x.1)
                .unwrap_or(0.0);
            let off = spec
                .offsets
                .iter()
                .find(|(n, _)| n == c.name)
                .map(|x| x.1)
                .unwrap_or(0.0);
            if sd > 0.0 {
                let d = Normal::new(0.0, sd).map_err(|e| format!("noise of `{}`: {e}", c.name))?;
                for v in &mut y {
                    *v += d.sample(&mut rng);
                }
            }
            for v in &mut y {
                *v += off;
            }
            outputs.push((c.name.to_string(), y));
        }
        let n = rec.time.len();
        out.push(Experiment {
            name: e.name.clone(),
            time: rec.time.clone(),
            inputs,
            outputs,
            mask: vec![true; n],
            settings: Vec::new(),
        });
    }
    Ok(out)
}

/// The channel names of the experiments (inputs then outputs of the first).
fn channel_names(experiments: &[Experiment]) -> Result<Vec<String>, String> {
    let first = experiments.first().ok_or("no experiments to write")?;
    Ok(first
        .inputs
        .iter()
        .chain(&first.outputs)
        .map(|(n, _)| n.clone())
        .collect())
}

/// The series `n` of experiment `e` (an input or an output).
fn series_of<'a>(e: &'a Experiment, n: &str) -> Result<&'a [f64], String> {
    e.input(n)
        .or_else(|| e.output(n))
        .ok_or_else(|| format!("experiment `{}` lacks `{n}`", e.name))
}

/// A CSV field, quoted if it holds a separator, a quote or a line break.
fn csv_field(s: &str) -> String {
    if s.contains([',', ';', '"', '\n', '\r']) || s.trim() != s {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

/// Writes experiments as one measured-data CSV file: `#` comment lines with
/// the metadata and the units, then a header `t,experiment,CHANNELS...` and
/// one row per sample (SI units, shortest exact decimals), the layout of
/// [`write_measured`] readable by `cranesim diagnose` without a channel
/// map. Written to a temporary name and renamed when complete; a write
/// error (e.g. disk full) names the file.
pub fn write_measured_csv(
    path: &std::path::Path,
    experiments: &[Experiment],
    units: &[(String, String)],
    metadata: &[(String, String)],
) -> Result<(), String> {
    use std::io::Write;
    let names = channel_names(experiments)?;
    let tmp = engine::output::temporary_path(path);
    let failed = |e: std::io::Error| {
        format!(
            "cannot write {} (temporary file {}): {e}",
            path.display(),
            tmp.display()
        )
    };
    let file = std::fs::File::create(&tmp).map_err(failed)?;
    let mut w = std::io::BufWriter::new(file);
    let mut text = String::new();
    for (k, v) in metadata {
        text.push_str(&format!("# {k}: {}\n", v.replace(['\n', '\r'], " ")));
    }
    let unit_of = |n: &str| {
        units
            .iter()
            .find(|(c, _)| c == n)
            .map_or("-", |(_, u)| u.as_str())
    };
    let listed: Vec<String> = names.iter().map(|n| format!("{n} [{}]", unit_of(n))).collect();
    text.push_str(&format!("# units: t [s], {}\n", listed.join(", ")));
    text.push_str(&format!("t,experiment,{}\n", names.join(",")));
    w.write_all(text.as_bytes()).map_err(failed)?;
    for e in experiments {
        let cols = names
            .iter()
            .map(|n| series_of(e, n))
            .collect::<Result<Vec<_>, _>>()?;
        let name = csv_field(&e.name);
        for (k, t) in e.time.iter().enumerate() {
            let mut row = format!("{t},{name}");
            for c in &cols {
                row.push_str(&format!(",{}", c[k]));
            }
            row.push('\n');
            w.write_all(row.as_bytes()).map_err(failed)?;
        }
    }
    let file = w.into_inner().map_err(|e| failed(e.into_error()))?;
    file.sync_all().map_err(failed)?;
    drop(file);
    std::fs::rename(&tmp, path).map_err(|e| format!("cannot rename to {}: {e}", path.display()))
}

/// Writes experiments as one measured-data Parquet file: `t` [s] (from 0
/// in each experiment), `experiment`, the inputs and outputs (SI, units in
/// the field metadata), `metadata` in the file metadata.
pub fn write_measured(
    path: &std::path::Path,
    experiments: &[Experiment],
    units: &[(String, String)],
    metadata: &[(String, String)],
) -> Result<(), String> {
    use arrow_array::{ArrayRef, Float64Array, RecordBatch, StringArray};
    use arrow_schema::{DataType, Field, Schema};
    use engine::output::{field_with_unit, ParquetFile};
    use std::sync::Arc;
    let names = channel_names(experiments)?;
    let unit_of = |n: &str| {
        units
            .iter()
            .find(|(c, _)| c == n)
            .map(|(_, u)| u.clone())
            .unwrap_or_else(|| "-".into())
    };
    let mut fields = vec![
        field_with_unit("t", "s", "time from the start of the experiment", false),
        Field::new("experiment", DataType::Utf8, false),
    ];
    fields.extend(
        names
            .iter()
            .map(|n| field_with_unit(n, &unit_of(n), "measured", false)),
    );
    let schema = Arc::new(Schema::new(fields));
    let mut file = ParquetFile::create(path, &schema, metadata)?;
    for e in experiments {
        let mut cols: Vec<ArrayRef> = vec![
            Arc::new(Float64Array::from(e.time.clone())),
            Arc::new(StringArray::from(vec![e.name.as_str(); e.time.len()])),
        ];
        for n in &names {
            cols.push(Arc::new(Float64Array::from(series_of(e, n)?.to_vec())));
        }
        let batch = RecordBatch::try_new(schema.clone(), cols).map_err(|e| e.to_string())?;
        file.write(&batch)?;
        file.flush()?;
    }
    file.finish()
}
