//! Replaying the experiments of a data set with parameter overrides and
//! turning the misfit into normalised residuals: r = (measured - simulated)
//! / sigma_channel, sigma the sensor noise estimated from the data, so a
//! model that explains everything but the noise has sum(r^2) ≈ N.

use super::replay_cache::{ReplayCache, ReplayKey};
use crate::measured::sanity::robust_span;
use crate::measured::Experiment;
use engine::sim::{Model, ReplayInput, RunOptions};
use rayon::prelude::*;
use std::sync::Arc;

pub use crate::measured::sanity::noise_std_oscillating;

/// The parameter path of a model's mechanical step [s].
pub const STEP_PATH: &str = "numerics.dt";

/// The model's default mechanical step [s]; None when it has no
/// [`STEP_PATH`].
pub fn model_step(model: &dyn Model) -> Option<f64> {
    model
        .parameters()
        .into_iter()
        .find(|e| e.path == STEP_PATH)
        .map(|e| e.value)
}

/// Measured data prepared for replay.
pub struct Evaluator<'a> {
    model: &'a dyn Model,
    experiments: &'a [Experiment],
    /// Fixed settings per experiment (e.g. its known load), by experiment index.
    settings: Vec<Vec<(String, f64)>>,
    /// Output channels compared, with their noise standard deviation (SI units).
    pub channels: Vec<(String, f64)>,
    /// Shift added to the initial value of the first output (the stroke of
    /// the boom) [SI]: to propagate the initial-state uncertainty.
    initial_shift: f64,
    /// Factor on the model's mechanical step `numerics.dt` (1: its own
    /// step; 0.5 for the step-halving replay that estimates the model's
    /// discretisation error, [`Self::with_step_fraction`]).
    step_fraction: f64,
    /// The model's default `numerics.dt` [s] (None: it has no such parameter).
    model_dt: Option<f64>,
    /// Cause parameters that are also known settings of every experiment
    /// (issue 11 item 3): an override of one is a deviation common to all
    /// experiments, applied to each experiment's known value.
    pub known: Vec<(String, Deviation)>,
    /// Replays already integrated, shared with every evaluator derived
    /// from this one ([`ReplayCache`]).
    cache: Arc<ReplayCache>,
}

/// How an override of a known setting applies to each experiment's value.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Deviation {
    /// The override is a factor on the known value (no effect: 1).
    Scale,
    /// The override is added to the known value (no effect: 0); for a
    /// known value of 0, which no factor can change.
    Offset,
}

impl Deviation {
    /// `scale` or `offset`.
    pub fn as_str(&self) -> &'static str {
        match self {
            Deviation::Scale => "scale",
            Deviation::Offset => "offset",
        }
    }
}

/// Simulated outputs of one experiment at the measured sample times.
#[derive(Clone, Debug)]
pub struct Replayed {
    /// Output series in `Evaluator::channels` order.
    pub outputs: Vec<Vec<f64>>,
}

impl<'a> Evaluator<'a> {
    /// Prepares `experiments`; `settings[i]` are overrides that always apply to experiment i.
    pub fn new(
        model: &'a dyn Model,
        experiments: &'a [Experiment],
        settings: Vec<Vec<(String, f64)>>,
    ) -> Self {
        let mut channels = Vec::new();
        for c in model.replay_channels().outputs {
            let series: Vec<&[f64]> = experiments.iter().filter_map(|e| e.output(c.name)).collect();
            if series.is_empty() {
                continue;
            }
            // Pooled noise estimate: median over experiments; floored at 1e-6
            // of the signal's robust span (1st to 99th percentile, so a
            // spike of 1e200 does not set it) so noiseless data still normalise.
            let mut s: Vec<f64> = series.iter().map(|y| noise_std_oscillating(y)).collect();
            s.sort_by(|a, b| a.total_cmp(b));
            let pooled: Vec<f64> = series.iter().flat_map(|y| y.iter().copied()).collect();
            let span = robust_span(&pooled);
            let floor = if span.is_finite() {
                1e-6 * span.max(1e-12)
            } else {
                1e-12
            };
            channels.push((c.name.to_string(), s[s.len() / 2].max(floor)));
        }
        // Known settings that a cause frees: fitted as a common deviation.
        let mut known = Vec::new();
        for c in model.causes() {
            for p in c.params {
                let values: Vec<f64> = settings
                    .iter()
                    .filter_map(|s| s.iter().rev().find(|(q, _)| q == p.path).map(|(_, v)| *v))
                    .collect();
                if !settings.is_empty()
                    && values.len() == settings.len()
                    && !known.iter().any(|(q, _)| q == p.path)
                {
                    let d = if p.no_effect != 0.0 && values.iter().all(|v| *v != 0.0) {
                        Deviation::Scale
                    } else {
                        Deviation::Offset
                    };
                    known.push((p.path.to_string(), d));
                }
            }
        }
        Self {
            model,
            experiments,
            settings,
            channels,
            initial_shift: 0.0,
            step_fraction: 1.0,
            model_dt: model_step(model),
            known,
            cache: Arc::default(),
        }
    }

    /// Paths known in some but not all experiments that a cause frees: a
    /// deviation common to all cannot be fitted for them.
    pub fn partly_known(&self) -> Vec<String> {
        let mut out = Vec::new();
        for c in self.model.causes() {
            for p in c.params {
                let n = self
                    .settings
                    .iter()
                    .filter(|s| s.iter().any(|(q, _)| q == p.path))
                    .count();
                if n > 0 && n < self.settings.len() && !out.iter().any(|q: &String| q == p.path) {
                    out.push(p.path.to_string());
                }
            }
        }
        out
    }

    /// How an override of `path` applies, if it is a known setting.
    pub fn deviation(&self, path: &str) -> Option<Deviation> {
        self.known.iter().find(|(p, _)| p == path).map(|(_, d)| *d)
    }

    /// The same data with the initial value of the first output shifted by `shift`.
    pub fn with_initial_shift(&self, shift: f64) -> Evaluator<'a> {
        Evaluator {
            initial_shift: shift,
            ..self.clone_setup()
        }
    }

    /// The same data replayed with the model's mechanical step multiplied
    /// by `fraction`; None when the model has no `numerics.dt`.
    pub fn with_step_fraction(&self, fraction: f64) -> Option<Evaluator<'a>> {
        self.model_dt?;
        Some(Evaluator {
            step_fraction: self.step_fraction * fraction,
            ..self.clone_setup()
        })
    }

    fn clone_setup(&self) -> Evaluator<'a> {
        Evaluator {
            model: self.model,
            experiments: self.experiments,
            settings: self.settings.clone(),
            channels: self.channels.clone(),
            initial_shift: self.initial_shift,
            step_fraction: self.step_fraction,
            model_dt: self.model_dt,
            known: self.known.clone(),
            cache: self.cache.clone(),
        }
    }

    /// Number of experiments.
    pub fn len(&self) -> usize {
        self.experiments.len()
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.experiments.is_empty()
    }

    /// Name of experiment `i`.
    pub fn name(&self, i: usize) -> &str {
        &self.experiments[i].name
    }

    /// Replays experiment `i` with `overrides` (after its own settings);
    /// `None` if the replay fails (see [`Self::replay_checked`] for why).
    pub fn replay(&self, i: usize, overrides: &[(String, f64)]) -> Option<Replayed> {
        self.replay_checked(i, overrides).ok()
    }

    /// Replays experiment `i` with `overrides` (after its own settings), or
    /// why it fails: the model's error (an unknown parameter path, a value
    /// out of range, a divergence) or a channel it did not record.
    pub fn replay_checked(&self, i: usize, overrides: &[(String, f64)]) -> Result<Replayed, String> {
        let e = &self.experiments[i];
        let dt = e.dt();
        let mut all = self.settings[i].clone();
        for (path, v) in overrides {
            let value = match self.deviation(path) {
                None => *v,
                Some(d) => {
                    let known = all.iter().rev().find(|(p, _)| p == path).map_or(0.0, |(_, k)| *k);
                    match d {
                        Deviation::Scale => known * v,
                        Deviation::Offset => known + v,
                    }
                }
            };
            all.push((path.clone(), value));
        }
        if self.step_fraction != 1.0 {
            if let Some(own) = all
                .iter()
                .rev()
                .find(|(p, _)| p == STEP_PATH)
                .map(|(_, v)| *v)
                .or(self.model_dt)
            {
                all.push((STEP_PATH.to_string(), own * self.step_fraction));
            }
        }
        // Initial stroke reading: mean of the first 0.1 s (noise averaged).
        let initial: Vec<(String, f64)> = e
            .outputs
            .iter()
            .map(|(n, y)| {
                let k = ((0.1 / dt).round() as usize).clamp(1, y.len());
                (n.clone(), y[..k].iter().sum::<f64>() / k as f64)
            })
            .collect();
        let mut initial = initial;
        if let Some(first) = initial.first_mut() {
            first.1 += self.initial_shift;
        }
        let key = ReplayKey::new(i, &all, &initial);
        let replayed = self
            .cache
            .get_or_insert(key, || self.integrate(i, &all, &initial));
        (*replayed).clone()
    }

    /// Replays served from memory and replays integrated by this evaluator
    /// and those derived from it.
    pub fn replay_counts(&self) -> (usize, usize) {
        self.cache.counts()
    }

    /// Integrates experiment `i` with the overrides `all` from `initial`.
    fn integrate(
        &self,
        i: usize,
        all: &[(String, f64)],
        initial: &[(String, f64)],
    ) -> Result<Replayed, String> {
        let e = &self.experiments[i];
        let dt = e.dt();
        let input = ReplayInput {
            dt,
            inputs: &e.inputs,
            initial,
        };
        let out = self
            .model
            .replay(all, &input, &RunOptions::recording(Some(dt)))
            .map_err(|e| e.to_string())?;
        let rec = &out.recording;
        let mut outputs = Vec::with_capacity(self.channels.len());
        for (name, _) in &self.channels {
            let col = rec
                .channel(name)
                .ok_or_else(|| format!("the replay did not record channel `{name}`"))?;
            // Simulated samples at the measured times t_k = k dt (linear interpolation).
            let y: Vec<f64> = (0..e.time.len())
                .map(|k| {
                    let t = k as f64 * dt;
                    let j = rec.time.partition_point(|&s| s < t).min(rec.time.len() - 1);
                    if j == 0 || rec.time[j] <= t {
                        col[j]
                    } else {
                        let (t0, t1) = (rec.time[j - 1], rec.time[j]);
                        let w = ((t - t0) / (t1 - t0)).clamp(0.0, 1.0);
                        col[j - 1] * (1.0 - w) + col[j] * w
                    }
                })
                .collect();
            if let Some(k) = y.iter().position(|v| !v.is_finite()) {
                return Err(format!(
                    "the simulated {name} is not finite at t = {:.4} s",
                    k as f64 * dt
                ));
            }
            outputs.push(y);
        }
        Ok(Replayed { outputs })
    }

    /// Normalised residuals of experiments `which` with `overrides`, one
    /// vector per channel (experiments concatenated); None if a replay failed.
    /// The experiments replay in parallel (a one-parameter fit hands the
    /// fitter batches of one point, so this is where its second core
    /// works); they are concatenated in the order of `which`.
    pub fn raw_residuals(&self, which: &[usize], overrides: &[(String, f64)]) -> Option<Vec<Vec<f64>>> {
        let parts: Vec<Vec<Vec<f64>>> = which
            .par_iter()
            .map(|&i| {
                let mut r = vec![Vec::new(); self.channels.len()];
                self.append_raw_residuals(i, overrides, &mut r).map(|_| r)
            })
            .collect::<Option<_>>()?;
        let mut r = vec![Vec::new(); self.channels.len()];
        for part in parts {
            for (all, p) in r.iter_mut().zip(part) {
                all.extend(p);
            }
        }
        Some(r)
    }

    /// Appends the normalised residuals of experiment `i` to `r` (one
    /// vector per channel); None if the replay failed.
    pub fn append_raw_residuals(
        &self,
        i: usize,
        overrides: &[(String, f64)],
        r: &mut [Vec<f64>],
    ) -> Option<()> {
        let sim = self.replay(i, overrides)?;
        let e = &self.experiments[i];
        for (c, ((name, sigma), y_sim)) in self.channels.iter().zip(&sim.outputs).enumerate() {
            let y = e.output(name)?;
            r[c].extend(
                (0..y.len())
                    .filter(|&k| e.mask[k])
                    .map(|k| (y[k] - y_sim[k]) / sigma),
            );
        }
        Some(())
    }

    /// Residuals with per-channel sensor offsets removed: the offsets
    /// (normalised, one per channel) are estimated as the channel means when
    /// `offsets` is None (closed-form nuisance parameters: every fit carries
    /// them), else the given ones are subtracted. Returns the flattened
    /// residuals and the offsets used.
    pub fn residuals(
        &self,
        which: &[usize],
        overrides: &[(String, f64)],
        offsets: Option<&[f64]>,
    ) -> Option<(Vec<f64>, Vec<f64>)> {
        let raw = self.raw_residuals(which, overrides)?;
        Some(without_offsets(raw, offsets))
    }

    /// The samples each of the experiments `which` contributes per
    /// channel (its mask's), in the order [`Evaluator::residuals`] lays them
    /// out within each channel's block.
    pub fn record_lengths(&self, which: &[usize]) -> Vec<usize> {
        which
            .iter()
            .map(|&i| self.experiments[i].mask.iter().filter(|&&m| m).count())
            .collect()
    }

    /// The measured series of channel `c` of experiment `i`.
    pub fn measured(&self, i: usize, c: usize) -> &[f64] {
        self.experiments[i].output(&self.channels[c].0).unwrap_or(&[])
    }

    /// The experiment itself.
    pub fn experiment(&self, i: usize) -> &Experiment {
        &self.experiments[i]
    }
}

/// Residuals, flattened channel by channel, with per-channel offsets
/// removed: `offsets` if given, else each channel's mean (the closed-form
/// nuisance estimate); returns them and the offsets used.
pub fn without_offsets(raw: Vec<Vec<f64>>, offsets: Option<&[f64]>) -> (Vec<f64>, Vec<f64>) {
    let o: Vec<f64> = match offsets {
        Some(o) => o.to_vec(),
        None => raw
            .iter()
            .map(|r| {
                if r.is_empty() {
                    0.0
                } else {
                    r.iter().sum::<f64>() / r.len() as f64
                }
            })
            .collect(),
    };
    let flat = raw
        .iter()
        .zip(&o)
        .flat_map(|(r, oc)| r.iter().map(move |v| v - oc))
        .collect();
    (flat, o)
}
