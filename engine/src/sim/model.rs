//! The interface every crane model implements, so the CLI, the batch runner
//! and the measured-data workflow treat all cranes alike.

use crate::params::{ParamEntry, ParamError};
use crate::sim::recorder::Recording;
use std::fmt;

/// One scalar result of a cycle.
#[derive(Clone, Debug, PartialEq)]
pub struct Metric {
    /// Name, e.g. `supply_energy`.
    pub name: &'static str,
    /// Value in SI units.
    pub value: f64,
    /// Unit, e.g. `J`.
    pub unit: &'static str,
    /// One-line description.
    pub doc: &'static str,
}

/// What one simulated cycle produced.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct CycleOutput {
    /// Scalar metrics.
    pub metrics: Vec<Metric>,
    /// Recorded channels (empty if recording was off).
    pub recording: Recording,
    /// The physical bounds the cycle broke ([`super::guard`]); a cycle
    /// with any is recorded `invalid`, its metrics kept.
    pub violations: Vec<super::guard::Violation>,
    /// Declared metrics the cycle gives no value (left out of `metrics` or
    /// NaN there) and why, e.g. (`tracking_error_rms`, "open loop ...").
    /// The batch writes them null with the reason in `undefined_metrics`;
    /// one left out without a reason here gets a generic one.
    pub undefined: Vec<(&'static str, String)>,
}

impl CycleOutput {
    /// The value of metric `name`.
    pub fn metric(&self, name: &str) -> Option<f64> {
        self.metrics.iter().find(|m| m.name == name).map(|m| m.value)
    }

    /// Why metric `name` has no value, if the model said.
    pub fn undefined_reason(&self, name: &str) -> Option<&str> {
        self.undefined
            .iter()
            .find(|(n, _)| *n == name)
            .map(|(_, r)| r.as_str())
    }

    /// Why metric `name` has no value: the model's reason, else
    /// [`NO_VALUE_REASON`].
    pub fn why_no_value(&self, name: &str) -> &str {
        self.undefined_reason(name).unwrap_or(NO_VALUE_REASON)
    }
}

/// The reason given for a metric without a value the model gave no reason
/// for.
pub const NO_VALUE_REASON: &str = "the model gives no value for this cycle (not applicable)";

/// The `undefined_metrics` text of a row: `name: reason; name: reason`
/// (None when empty).
pub fn describe_undefined<'a>(items: impl IntoIterator<Item = (&'a str, &'a str)>) -> Option<String> {
    let parts: Vec<String> = items.into_iter().map(|(n, r)| format!("{n}: {r}")).collect();
    (!parts.is_empty()).then(|| parts.join("; "))
}

/// How to run a cycle.
#[derive(Clone, Debug, PartialEq)]
pub struct RunOptions {
    /// Record channels at this interval [s]; `None`: record nothing.
    pub record_interval: Option<f64>,
    /// Give up (with [`ModelError::TimedOut`]) after this wall-clock instant.
    pub deadline: Option<std::time::Instant>,
    /// Most recorded values (samples x channels) before the cycle fails
    /// with [`ModelError::Invalid`]: bounds the memory of a recording.
    pub max_recorded_values: usize,
    /// (seed, cycle) of the cycle's own random stream for the model's
    /// stochastic inputs, e.g. a sea state ([`super::ModelStream`]); the
    /// batch sets it, `None` (a single simulation) means (0, 0).
    pub random_stream: Option<(u64, u64)>,
    /// Tabulated RAOs of the vessel (`cranesim run/simulate --rao-table`, a
    /// scenario's `rao_table`), replacing the parametric RAOs of a model's
    /// `vessel.*` (whose crane position on deck still applies); `None`:
    /// the parametric ones.
    pub vessel_rao: Option<std::sync::Arc<crate::vessel::RaoTable>>,
}

/// Default of [`RunOptions::max_recorded_values`]: 5e7 values, 400 MB.
pub const DEFAULT_MAX_RECORDED_VALUES: usize = 50_000_000;

impl Default for RunOptions {
    fn default() -> Self {
        Self {
            record_interval: Some(0.01),
            deadline: None,
            max_recorded_values: DEFAULT_MAX_RECORDED_VALUES,
            random_stream: None,
            vessel_rao: None,
        }
    }
}

impl RunOptions {
    /// Options that record at `interval` (or not at all) with no deadline.
    pub fn recording(interval: Option<f64>) -> Self {
        Self {
            record_interval: interval,
            deadline: None,
            max_recorded_values: DEFAULT_MAX_RECORDED_VALUES,
            random_stream: None,
            vessel_rao: None,
        }
    }

    /// The error of a recording that outgrew [`Self::max_recorded_values`].
    pub fn recording_too_large(&self, channels: usize) -> ModelError {
        ModelError::Invalid(format!(
            "the recording would exceed {} values ({} samples of {channels} channels); raise the recording interval, keep fewer channels or shorten the cycle",
            self.max_recorded_values,
            self.max_recorded_values / channels.max(1)
        ))
    }

    /// The checks a model's step loop makes every 256 steps (`step` counts
    /// from 0, `t` [s] its time): the wall-time deadline and the size of
    /// the recording of `channels` channels holding `recorded` values.
    pub fn check_progress(
        &self,
        step: usize,
        t: f64,
        recorded: usize,
        channels: usize,
    ) -> Result<(), ModelError> {
        if !step.is_multiple_of(256) {
            return Ok(());
        }
        if self.expired() {
            return Err(ModelError::TimedOut { time: t });
        }
        if recorded > self.max_recorded_values {
            return Err(self.recording_too_large(channels));
        }
        Ok(())
    }

    /// Whether the deadline has passed (cheap enough to call every few hundred steps).
    pub fn expired(&self) -> bool {
        self.deadline.is_some_and(|d| std::time::Instant::now() >= d)
    }
}

/// Why a cycle could not be completed.
#[derive(Clone, Debug, PartialEq)]
pub enum ModelError {
    /// A parameter assignment was rejected.
    Param(ParamError),
    /// The parameters are individually valid but inconsistent together.
    Invalid(String),
    /// The simulation left its sanity bounds (NaN, pressure, velocity) at `time`.
    Diverged { time: f64, reason: String },
    /// The wall-time budget ran out at simulated `time`.
    TimedOut { time: f64 },
    /// `error`, with the channels recorded up to it (issue 36 item 3): the
    /// trace of a diverged or timed-out cycle, which `simulate --out` and
    /// `run --timeseries` write, flagged by the cycle's status.
    Traced {
        /// What ended the cycle.
        error: Box<ModelError>,
        /// The channels up to the failure.
        recording: Box<super::recorder::Recording>,
    },
}

impl ModelError {
    /// `self` carrying `recording`, the channels recorded up to it (an
    /// error already traced keeps its own).
    pub fn with_trace(self, recording: super::recorder::Recording) -> Self {
        match self {
            ModelError::Traced { .. } => self,
            error => ModelError::Traced {
                error: Box::new(error),
                recording: Box::new(recording),
            },
        }
    }

    /// What ended the cycle, without its trace.
    pub fn cause(&self) -> &ModelError {
        match self {
            ModelError::Traced { error, .. } => error.cause(),
            e => e,
        }
    }

    /// The channels recorded up to the failure, if kept.
    pub fn trace(&self) -> Option<&super::recorder::Recording> {
        match self {
            ModelError::Traced { recording, .. } => Some(recording),
            _ => None,
        }
    }
}

impl fmt::Display for ModelError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ModelError::Param(e) => write!(f, "{e}"),
            ModelError::Invalid(msg) => write!(f, "{msg}"),
            ModelError::Diverged { time, reason } => {
                write!(f, "diverged at t = {time:.4} s: {reason}")
            }
            ModelError::TimedOut { time } => {
                write!(f, "wall-time budget exhausted at simulated t = {time:.4} s")
            }
            ModelError::Traced { error, .. } => write!(f, "{error}"),
        }
    }
}

impl std::error::Error for ModelError {}

impl From<ParamError> for ModelError {
    fn from(e: ParamError) -> Self {
        ModelError::Param(e)
    }
}

/// Channels a model exchanges with measured data.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ReplayChannels {
    /// Inputs it can be driven by (e.g. `u_ref`).
    pub inputs: Vec<super::recorder::ChannelInfo>,
    /// Outputs it can be compared on (e.g. `x`, `p2`).
    pub outputs: Vec<super::recorder::ChannelInfo>,
}

/// The values a measured channel can plausibly hold [the channel's SI
/// unit], from the model's parameters: a reading outside it is a unit
/// error, a wrong column or a broken sensor, not a model discrepancy.
#[derive(Clone, Debug, PartialEq)]
pub struct PlausibleRange {
    /// Lowest plausible value [SI].
    pub lo: f64,
    /// Highest plausible value [SI].
    pub hi: f64,
    /// Where the bounds come from, for messages, e.g.
    /// `absolute vacuum to 4 x the highest set pressure`.
    pub basis: String,
}

impl PlausibleRange {
    /// Whether `value` [SI] lies in the range (NaN does not).
    pub fn contains(&self, value: f64) -> bool {
        value >= self.lo && value <= self.hi
    }

    /// Width of the range [SI].
    pub fn span(&self) -> f64 {
        self.hi - self.lo
    }
}

/// Measured inputs of one experiment, uniformly sampled from t = 0.
#[derive(Clone, Debug, PartialEq)]
pub struct ReplayInput<'a> {
    /// Sample spacing [s].
    pub dt: f64,
    /// Input series by channel name, SI units.
    pub inputs: &'a [(String, Vec<f64>)],
    /// Initial values of outputs (e.g. the stroke at t = 0), SI units.
    pub initial: &'a [(String, f64)],
}

/// A named `[set]` table a model ships (`--preset NAME`, scenario key
/// `preset`): values applied on top of the model's defaults and below a
/// scenario's `[set]`, `--set` and `[vary]`.
#[derive(Clone, Debug, PartialEq)]
pub struct Preset {
    /// Name used on the command line, e.g. `heavy-load`.
    pub name: &'static str,
    /// One-line description with its source.
    pub description: &'static str,
    /// `(dotted path, value [the parameter's SI unit])`, applied in order.
    pub values: Vec<(&'static str, f64)>,
}

/// The values of preset `name` of `model` as overrides, each checked
/// against the model's declarations (path known, value finite and in
/// range). Errors are one line: an unknown name lists the model's presets
/// (or says it has none); a rejected value names the preset and the path.
pub fn preset_overrides(model: &dyn Model, name: &str) -> Result<Vec<(String, f64)>, String> {
    let presets = model.presets();
    let Some(preset) = presets.iter().find(|p| p.name == name) else {
        let known: Vec<&str> = presets.iter().map(|p| p.name).collect();
        return Err(if known.is_empty() {
            format!("unknown preset `{name}`: model `{}` has no presets", model.name())
        } else {
            format!(
                "unknown preset `{name}` of model `{}`; its presets: {}",
                model.name(),
                known.join(", ")
            )
        });
    };
    let params = model.parameters();
    let known: Vec<String> = params.iter().map(|e| e.path.clone()).collect();
    let mut out: Vec<(String, f64)> = Vec::with_capacity(preset.values.len());
    for &(path, value) in &preset.values {
        let what = format!("preset `{name}` of model `{}`: `{path}`", model.name());
        let Some(e) = params.iter().find(|e| e.path == path) else {
            let hint = crate::params::nearest(path, &known)
                .map(|n| format!(" (did you mean `{n}`?)"))
                .unwrap_or_default();
            return Err(format!("{what} is not a parameter of the model{hint}"));
        };
        if !(value.is_finite() && value >= e.info.min && value <= e.info.max) {
            return Err(format!(
                "{what} = {value} is outside its allowed range [{}, {}]{}",
                e.info.min,
                e.info.max,
                crate::params::unit_suffix(e.info.unit)
            ));
        }
        if out.iter().any(|(p, _)| p == path) {
            return Err(format!("{what} is listed twice"));
        }
        out.push((path.to_string(), value));
    }
    Ok(out)
}

/// A simulation model addressed by name, its parameters by dotted path.
pub trait Model: Sync {
    /// Short name used on the command line, e.g. `boom`.
    fn name(&self) -> &'static str;
    /// One-line description with its seed reference.
    fn description(&self) -> &'static str;
    /// Every parameter with its default, unit, range and source.
    fn parameters(&self) -> Vec<ParamEntry>;
    /// The recorded channels.
    fn channels(&self) -> Vec<super::recorder::ChannelInfo>;
    /// The metrics a cycle reports, in order (values are NaN here). A run
    /// may leave out one that does not apply to it (e.g. a tracking error in
    /// open loop); the batch writes null there. A reported non-finite value
    /// marks the cycle as diverged.
    fn metrics(&self) -> Vec<Metric>;
    /// Model inputs and outputs that measured data can provide, for replay
    /// (issue 4); empty if the model cannot replay.
    fn replay_channels(&self) -> ReplayChannels {
        ReplayChannels::default()
    }
    /// The plausible range of replay channel `channel` (an input or output
    /// of [`Self::replay_channels`]) with the parameter `overrides` applied
    /// (invalid ones ignored); `None`: no range is known, any finite value
    /// is accepted.
    fn plausible_range(&self, _channel: &str, _overrides: &[(String, f64)]) -> Option<PlausibleRange> {
        None
    }
    /// The longest sample step [s] of measured data the model can be
    /// compared at (coarser data cannot resolve its dynamics, and a time
    /// column in the wrong unit shows here); `None`: no limit.
    fn max_sample_step(&self) -> Option<f64> {
        None
    }
    /// Runs the model driven by measured inputs, recording at `input.dt`.
    fn replay(
        &self,
        _overrides: &[(String, f64)],
        _input: &ReplayInput,
        _options: &RunOptions,
    ) -> Result<CycleOutput, ModelError> {
        Err(ModelError::Invalid(format!(
            "model `{}` cannot replay measured data",
            self.name()
        )))
    }
    /// The candidate causes the diagnosis can fit (issue 4).
    fn causes(&self) -> Vec<crate::identify::cause::Cause> {
        Vec::new()
    }
    /// Declared accuracy (±, SI) of the sensor of replay output `channel`:
    /// a fitted sensor offset inside it is no finding (issue 11). `None`:
    /// only its statistical significance counts.
    fn sensor_accuracy(&self, _channel: &str) -> Option<f64> {
        None
    }
    /// The experiments of synthetic measured data (`cranesim measure`):
    /// (name, settings applied on top of the overrides) each; empty: the
    /// tool's defaults (the boom's three stroke ranges).
    fn measurement_experiments(&self) -> Vec<(&'static str, Vec<(&'static str, f64)>)> {
        Vec::new()
    }
    /// The named `[set]` tables the model ships ([`Preset`]); none by default.
    fn presets(&self) -> Vec<Preset> {
        Vec::new()
    }
    /// Runs one cycle with the given `path = value` overrides on the defaults.
    fn simulate(&self, overrides: &[(String, f64)], options: &RunOptions) -> Result<CycleOutput, ModelError>;
}
