//! Replaying the experiments of a data set with parameter overrides and
//! turning the misfit into normalised residuals: r = (measured - simulated)
//! / sigma_channel, sigma the sensor noise estimated from the data, so a
//! model that explains everything but the noise has sum(r^2) ≈ N.

use crate::measured::Experiment;
use engine::sim::{Model, ReplayInput, RunOptions};

/// Sensor noise std of `y` [unit of y] from fourth differences
/// d = y[i-2] - 4y[i-1] + 6y[i] - 4y[i+1] + y[i+2] (white noise -> std
/// sigma sqrt(70)), scaled robustly by 1.4826 MAD. Fourth rather than second
/// differences (`engine::identify::features::noise_std`): an oil-column
/// oscillation of 3.4 Hz sampled at 100 Hz passes (2 sin(pi f dt))^2 = 4.6 %
/// into second differences, which overestimated the 0.25 bar noise of an
/// oscillating pressure by 60 %; fourth differences pass 0.2 %.
pub fn noise_std_oscillating(y: &[f64]) -> f64 {
    if y.len() < 5 {
        return f64::NAN;
    }
    let mut d: Vec<f64> = y
        .windows(5)
        .map(|w| w[0] - 4.0 * w[1] + 6.0 * w[2] - 4.0 * w[3] + w[4])
        .collect();
    let med = {
        let mut s = d.clone();
        s.sort_by(|a, b| a.total_cmp(b));
        s[s.len() / 2]
    };
    for v in d.iter_mut() {
        *v = (*v - med).abs();
    }
    d.sort_by(|a, b| a.total_cmp(b));
    1.4826 * d[d.len() / 2] / 70f64.sqrt()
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
}

/// Simulated outputs of one experiment at the measured sample times.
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
            // of the signal's spread so noiseless data still normalise.
            let mut s: Vec<f64> = series.iter().map(|y| noise_std_oscillating(y)).collect();
            s.sort_by(|a, b| a.total_cmp(b));
            let spread = series
                .iter()
                .flat_map(|y| y.iter())
                .fold((f64::MAX, f64::MIN), |(lo, hi), &v| (lo.min(v), hi.max(v)));
            let floor = 1e-6 * (spread.1 - spread.0).abs().max(1e-12);
            channels.push((c.name.to_string(), s[s.len() / 2].max(floor)));
        }
        Self {
            model,
            experiments,
            settings,
            channels,
            initial_shift: 0.0,
        }
    }

    /// The same data with the initial value of the first output shifted by `shift`.
    pub fn with_initial_shift(&self, shift: f64) -> Evaluator<'a> {
        Evaluator {
            model: self.model,
            experiments: self.experiments,
            settings: self.settings.clone(),
            channels: self.channels.clone(),
            initial_shift: shift,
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

    /// Replays experiment `i` with `overrides` (after its own settings).
    pub fn replay(&self, i: usize, overrides: &[(String, f64)]) -> Option<Replayed> {
        let e = &self.experiments[i];
        let dt = e.dt();
        let mut all = self.settings[i].clone();
        all.extend_from_slice(overrides);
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
        let input = ReplayInput {
            dt,
            inputs: &e.inputs,
            initial: &initial,
        };
        let out = self
            .model
            .replay(&all, &input, &RunOptions::recording(Some(dt)))
            .ok()?;
        let rec = &out.recording;
        let mut outputs = Vec::with_capacity(self.channels.len());
        for (name, _) in &self.channels {
            let col = rec.channel(name)?;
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
            if y.iter().any(|v| !v.is_finite()) {
                return None;
            }
            outputs.push(y);
        }
        Some(Replayed { outputs })
    }

    /// Normalised residuals of experiments `which` with `overrides`, one
    /// vector per channel (experiments concatenated); None if a replay failed.
    pub fn raw_residuals(&self, which: &[usize], overrides: &[(String, f64)]) -> Option<Vec<Vec<f64>>> {
        let mut r = vec![Vec::new(); self.channels.len()];
        for &i in which {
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
        }
        Some(r)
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
        Some((flat, o))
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
