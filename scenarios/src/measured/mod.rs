//! Measured-data import: a Parquet or CSV file of time series, a channel map
//! saying which column is which model input/output in which unit, and the
//! validation that turns the file into uniformly sampled experiments in SI.
//!
//! A file holds a time column, optionally an experiment column (text or
//! integer; the rows of one experiment contiguous) and one column per
//! channel. Without a channel map the columns must be named like the model
//! channels and be in SI units with time `t` in s (what `cranesim measure`
//! writes), see [`default_channel_map`].
//!
//! Every error is one line naming the file, the column/channel, the
//! experiment and the row or time where it applies, and what is allowed.

mod channel_map;
mod read;
pub mod sanity;
mod settings;
mod units;
mod validate;

#[cfg(test)]
mod proptests;
#[cfg(test)]
mod tests;

pub use channel_map::{
    check_channel_map, complete_from_columns, default_channel_map, edit_distance, nearest, parse_channel_map,
    DEFAULT_EXPERIMENT_COLUMN, DEFAULT_MIN_DURATION, DEFAULT_TIME_COLUMN,
};
pub use settings::{ParamInfo, SettingSpec};
pub use units::{conversion, supported_units, to_si, units_for, Conversion};
pub use validate::{MAX_GAP_SECONDS, MAX_GAP_STEPS, MAX_RESAMPLE_GROWTH};

use engine::sim::{Model, PlausibleRange};

use std::path::Path;

/// One mapped column.
#[derive(Clone, Debug, PartialEq)]
pub struct ChannelSpec {
    /// Model channel name (`time` for the time column).
    pub name: String,
    /// Column name in the file.
    pub column: String,
    /// Unit of the column's values, e.g. `bar`.
    pub unit: String,
}

/// Which file column is which model channel.
#[derive(Clone, Debug, PartialEq)]
pub struct ChannelMap {
    pub time: ChannelSpec,
    /// Experiment column; `None`: the file is one experiment.
    pub experiment: Option<String>,
    pub inputs: Vec<ChannelSpec>,
    pub outputs: Vec<ChannelSpec>,
    pub gaps: GapPolicy,
    /// What to do with isolated spikes and implausible samples.
    pub outliers: OutlierPolicy,
    /// Shortest accepted experiment, s.
    pub min_duration: f64,
    /// Known settings read from columns, constant within each experiment.
    pub settings: Vec<SettingSpec>,
    /// Known settings per experiment name: (parameter path, value in the parameter's unit).
    pub experiment_settings: Vec<(String, Vec<(String, f64)>)>,
}

impl ChannelMap {
    /// The mapped channels, inputs then outputs.
    pub fn channels(&self) -> impl Iterator<Item = &ChannelSpec> {
        self.inputs.iter().chain(&self.outputs)
    }
}

/// What to do with outliers: isolated spikes ([`sanity::spikes`]) and a few
/// values outside the channel's plausible range (at most
/// [`sanity::max_isolated`] of an experiment).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum OutlierPolicy {
    /// Refuse the file, naming channel, experiment, rows and values (default).
    #[default]
    Error,
    /// Exclude them from the residuals (values interpolated from their
    /// neighbours so that replay and noise estimate stay sound); listed in
    /// the warnings.
    Mask,
}

/// What to do with missing samples (NaN/empty cells) and time gaps.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum GapPolicy {
    /// Reject the file (default).
    #[default]
    Error,
    /// Interpolate linearly over NaN runs and resample across time gaps.
    Interpolate,
    /// Exclude the affected samples from the residuals (values are
    /// interpolated so that the series stay finite).
    Mask,
}

/// One experiment, uniformly sampled, in SI units.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Experiment {
    /// The experiment column's value, or the file stem for a file with one experiment.
    pub name: String,
    /// Time, s, starting where the file starts (not shifted to zero).
    pub time: Vec<f64>,
    /// (model input name, values in SI), in the model's channel order.
    pub inputs: Vec<(String, Vec<f64>)>,
    /// (model output name, values in SI), in the model's channel order.
    pub outputs: Vec<(String, Vec<f64>)>,
    /// `false`: sample excluded from residuals (Mask policy); same length as `time`.
    pub mask: Vec<bool>,
    /// Known settings of this experiment (parameter path, SI value), from
    /// the channel map's `[settings]` and `[experiments."NAME"]`.
    pub settings: Vec<(String, f64)>,
}

impl Experiment {
    /// The uniform sample step, s.
    pub fn dt(&self) -> f64 {
        if self.time.len() < 2 {
            return 0.0;
        }
        (self.time[self.time.len() - 1] - self.time[0]) / (self.time.len() - 1) as f64
    }

    /// The values of input `name`.
    pub fn input(&self, name: &str) -> Option<&[f64]> {
        self.inputs
            .iter()
            .find(|(n, _)| n == name)
            .map(|(_, v)| v.as_slice())
    }

    /// The values of output `name`.
    pub fn output(&self, name: &str) -> Option<&[f64]> {
        self.outputs
            .iter()
            .find(|(n, _)| n == name)
            .map(|(_, v)| v.as_slice())
    }
}

/// The experiments of one file.
#[derive(Clone, Debug, PartialEq)]
pub struct MeasuredSet {
    pub experiments: Vec<Experiment>,
    /// What was repaired or ignored, e.g. `experiment 2: 3 NaN samples in p2 interpolated ...`.
    pub warnings: Vec<String>,
    /// The file the set was read from.
    pub source: String,
    /// The mapped channels as declared (model name, file column, unit).
    pub channels: Vec<ChannelSpec>,
}

/// The channels a model accepts, with their SI units, e.g. inputs
/// `[("u_ref", "-")]`, outputs `[("x", "m"), ("p1", "Pa"), ("p2", "Pa"), ("p3", "Pa")]`,
/// and the plausible range of each channel the model knows one for.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct ModelChannels {
    pub inputs: Vec<(String, String)>,
    pub outputs: Vec<(String, String)>,
    /// (channel, plausible range [SI]); a channel without one accepts any finite value.
    pub ranges: Vec<(String, PlausibleRange)>,
    /// Longest accepted median sample step [s] (`Model::max_sample_step`); `None`: any.
    pub max_step: Option<f64>,
    /// The model's name, for messages (empty: unnamed).
    pub model: String,
    /// The model's parameters, to check known settings (empty: any path).
    pub parameters: Vec<ParamInfo>,
}

impl ModelChannels {
    /// From `(name, SI unit)` string pairs.
    pub fn new(inputs: &[(&str, &str)], outputs: &[(&str, &str)]) -> Self {
        let own = |v: &[(&str, &str)]| v.iter().map(|(n, u)| (n.to_string(), u.to_string())).collect();
        Self {
            inputs: own(inputs),
            outputs: own(outputs),
            ranges: Vec::new(),
            max_step: None,
            model: String::new(),
            parameters: Vec::new(),
        }
    }

    /// The replay channels of `model` with their plausible ranges under the
    /// parameter `overrides`.
    pub fn of_model(model: &dyn Model, overrides: &[(String, f64)]) -> Self {
        let rc = model.replay_channels();
        let own = |v: &[engine::sim::ChannelInfo]| {
            v.iter()
                .map(|c| (c.name.to_string(), c.unit.to_string()))
                .collect()
        };
        let ranges = rc
            .inputs
            .iter()
            .chain(&rc.outputs)
            .filter_map(|c| {
                model
                    .plausible_range(c.name, overrides)
                    .map(|r| (c.name.to_string(), r))
            })
            .collect();
        Self {
            inputs: own(&rc.inputs),
            outputs: own(&rc.outputs),
            ranges,
            max_step: model.max_sample_step(),
            model: model.name().to_string(),
            parameters: model
                .parameters()
                .into_iter()
                .map(|e| ParamInfo {
                    path: e.path,
                    unit: e.info.unit.to_string(),
                    min: e.info.min,
                    max: e.info.max,
                })
                .collect(),
        }
    }

    /// The plausible range of channel `name`, if the model states one.
    pub fn range(&self, name: &str) -> Option<&PlausibleRange> {
        self.ranges.iter().find(|(n, _)| n == name).map(|(_, r)| r)
    }
}

/// `text` on one line: line breaks (which names read from a file may hold)
/// written as `\n` and `\r`, so every message stays one line.
pub fn one_line(text: String) -> String {
    if text.contains(['\n', '\r']) {
        text.replace('\n', "\\n").replace('\r', "\\r")
    } else {
        text
    }
}

/// Reads the channel-map file at `path` (see [`parse_channel_map`]).
pub fn read_channel_map(path: &Path) -> Result<ChannelMap, String> {
    let origin = path.display().to_string();
    if path.is_dir() {
        return Err(one_line(format!(
            "channel map {origin}: is a directory; give a .toml file"
        )));
    }
    let text = std::fs::read_to_string(path).map_err(|e| {
        one_line(match e.kind() {
            std::io::ErrorKind::NotFound => format!("channel map {origin}: file not found"),
            std::io::ErrorKind::InvalidData => {
                format!("channel map {origin}: not UTF-8 text; save it as UTF-8 TOML")
            }
            _ => format!("channel map {origin}: cannot read: {e}"),
        })
    })?;
    parse_channel_map(&text, &origin)
}

/// Reads and validates the measured file at `path`.
///
/// `map`: the channel map; `None` derives one from the column names
/// ([`default_channel_map`]). The result holds one uniformly sampled
/// experiment per value of the experiment column, in SI units; anything
/// repaired (interpolated, masked, resampled) is listed in `warnings`.
pub fn load_measured(
    path: &Path,
    map: Option<&ChannelMap>,
    model: &ModelChannels,
) -> Result<MeasuredSet, String> {
    let mut set = load(path, map, model).map_err(one_line)?;
    set.warnings = set.warnings.into_iter().map(one_line).collect();
    Ok(set)
}

/// [`load_measured`] before the messages are put on one line.
fn load(path: &Path, map: Option<&ChannelMap>, model: &ModelChannels) -> Result<MeasuredSet, String> {
    let file = path.display().to_string();
    let meta = std::fs::metadata(path).map_err(|e| match e.kind() {
        std::io::ErrorKind::NotFound => format!("{file}: measured data file not found"),
        _ => format!("{file}: cannot read measured data file: {e}"),
    })?;
    if meta.is_dir() {
        return Err(format!("{file}: is a directory; give a .parquet or .csv file"));
    }
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    let table = match ext.as_deref() {
        Some("parquet") => read::read_parquet(path, &file)?,
        Some("csv") => {
            let bytes = std::fs::read(path).map_err(|e| format!("{file}: cannot read: {e}"))?;
            let text = String::from_utf8(bytes).map_err(|e| {
                format!(
                    "{file}: CSV is not UTF-8 text (invalid byte at offset {}); save it as UTF-8",
                    e.utf8_error().valid_up_to()
                )
            })?;
            read::parse_csv(&text, &file)?
        }
        other => {
            return Err(format!(
                "{file}: unknown measured data format {}; supported: .parquet, .csv (by file extension)",
                other.map_or("(no extension)".to_string(), |e| format!("`.{e}`"))
            ))
        }
    };
    let mut warnings = Vec::new();
    let derived;
    let map = match map {
        Some(m) => {
            derived =
                complete_from_columns(m, &table.column_names(), model).map_err(|e| format!("{file}: {e}"))?;
            &derived
        }
        None => {
            derived =
                default_channel_map(&table.column_names(), model).map_err(|e| format!("{file}: {e}"))?;
            let used: Vec<&str> = std::iter::once(derived.time.column.as_str())
                .chain(derived.experiment.as_deref())
                .chain(
                    derived
                        .inputs
                        .iter()
                        .chain(&derived.outputs)
                        .map(|s| s.column.as_str()),
                )
                .collect();
            let ignored: Vec<String> = table
                .column_names()
                .into_iter()
                .filter(|c| !used.contains(&c.as_str()))
                .collect();
            if !ignored.is_empty() {
                warnings.push(format!(
                    "columns not named like a model channel, ignored: {} (give a channel map to use them)",
                    ignored.join(", ")
                ));
            }
            &derived
        }
    };
    check_channel_map(map, model).map_err(|e| format!("{file}: {e}"))?;
    let stem = path
        .file_stem()
        .and_then(|s| s.to_str())
        .unwrap_or("measured")
        .to_string();
    let experiments = validate::experiments(&table, map, model, &file, &stem, &mut warnings)?;
    Ok(MeasuredSet {
        experiments,
        warnings,
        source: file,
        channels: map.channels().cloned().collect(),
    })
}
