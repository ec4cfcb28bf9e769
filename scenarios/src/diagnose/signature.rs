//! Where a model's held-out residual lies (issue 11): per channel its share
//! of the excess misfit, its bias, the motion phase that carries most of
//! it, the residual's dominant frequency and the lag of the measurement
//! behind the simulation. It tells the user of an *unexplained* misfit
//! where to extend the model.

use super::evaluate::Evaluator;
use engine::identify::features::lag_by_cross_correlation;
use engine::identify::spectrum::{detrend_linear, hann_amplitude_spectrum};

/// Most spectral peaks reported per channel.
pub const MAX_PEAKS: usize = 3;
/// Peaks closer than this [Hz] count as one (about four bins of a 17 s
/// record after 4x zero padding).
pub const PEAK_SEPARATION_HZ: f64 = 0.25;

/// Command magnitude [-] below which the crane counts as holding.
/// Assumption: 2 % of full command, inside every valve's overlap.
pub const HOLD_COMMAND: f64 = 0.02;
/// Largest lag searched [s]. Assumption: 0.5 s, longer than any sensor
/// filter or valve delay of a crane and shorter than a move.
pub const MAX_LAG_S: f64 = 0.5;
/// Frequency band searched for the residual's oscillation [Hz]: 0.3 Hz (a
/// slow crane mode) to 15 Hz (below the 50 Hz Nyquist frequency of 0.01 s
/// data, above the boom's 3.4 Hz oil column).
pub const RESIDUAL_BAND_HZ: (f64, f64) = (0.3, 15.0);

/// The residual of one output channel.
#[derive(Clone, Debug, PartialEq)]
pub struct ChannelSignature {
    /// Model output channel.
    pub channel: String,
    /// Share of the excess misfit (sum of r^2 above one per sample) this
    /// channel carries, over the channels with any excess.
    pub excess_share: f64,
    /// Mean normalised residual [noise standard deviations].
    pub bias_sigma: f64,
    /// Mean residual [SI unit of the channel].
    pub bias: f64,
    /// Excess share per phase: holding, command > 0, command < 0.
    pub phase_share: [f64; 3],
    /// Dominant frequency of the residual [Hz] (its highest spectral peak
    /// in [`RESIDUAL_BAND_HZ`]), if it has one.
    pub frequency_hz: Option<f64>,
    /// Up to [`MAX_PEAKS`] spectral peaks of the residual, highest first:
    /// (frequency [Hz], amplitude [SI unit of the channel]). Two effects
    /// at two frequencies (a limit cycle while lowering, a swinging load
    /// throughout) show as two peaks.
    pub peaks: Vec<(f64, f64)>,
    /// Lag of the measurement behind the simulation [s] (held-out
    /// experiment of most samples).
    pub lag_s: f64,
    /// Dominant frequency [Hz] of the measured signal itself (not the
    /// residual) over the longest run of the phase that carries most of
    /// this channel's excess, in the held-out experiment of most samples;
    /// None without a peak in [`RESIDUAL_BAND_HZ`].
    pub measured_hz: Option<f64>,
    /// The same for the model's signal: beside `measured_hz` it says
    /// whether an oscillation of the data runs faster or slower than the
    /// model's (stiffer or lighter, softer or heavier), which the
    /// residual's own peaks cannot.
    pub model_hz: Option<f64>,
}

/// The residual signature of a model on the held-out experiments.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct ResidualSignature {
    /// Channels, largest excess share first.
    pub channels: Vec<ChannelSignature>,
    /// The excess misfit [noise variances per sample] it describes.
    pub excess: f64,
    /// Name of the input whose sign sets the phases.
    pub input: String,
}

/// Phase names in [`ChannelSignature::phase_share`] order.
pub fn phase_names(input: &str) -> [String; 3] {
    ["holding".into(), format!("{input} > 0"), format!("{input} < 0")]
}

impl ResidualSignature {
    /// One line: the channels carrying the misfit and how.
    pub fn summary(&self) -> String {
        if self.channels.is_empty() {
            return "no residual to describe".into();
        }
        let names = phase_names(&self.input);
        let parts: Vec<String> = self
            .channels
            .iter()
            .filter(|c| c.excess_share >= 0.1)
            .map(|c| {
                let k = main_phase(&c.phase_share);
                let share = c.phase_share[k];
                let freq = if c.peaks.is_empty() {
                    String::new()
                } else {
                    let f: Vec<String> = c.peaks.iter().map(|(f, _)| format!("{f:.2}")).collect();
                    format!(", spectral peaks at {} Hz", f.join(", "))
                };
                let own = match (c.measured_hz, c.model_hz) {
                    (Some(m), Some(s)) => format!(
                        ", the measured signal oscillating at {m:.2} Hz there, the model's at {s:.2} Hz"
                    ),
                    _ => String::new(),
                };
                format!(
                    "{} carries {:.0} % ({:.0} % of it while {}{freq}, bias {:+.2} sigma, lag {:+.3} s{own})",
                    c.channel,
                    100.0 * c.excess_share,
                    100.0 * share,
                    names[k],
                    c.bias_sigma,
                    c.lag_s
                )
            })
            .collect();
        parts.join("; ")
    }
}

/// The signature of the model with `overrides` on experiments `held`;
/// `excess` the excess misfit it describes. Empty when a replay fails.
pub fn residual_signature(
    ev: &Evaluator,
    held: &[usize],
    overrides: &[(String, f64)],
    excess: f64,
) -> ResidualSignature {
    let nc = ev.channels.len();
    let mut sum_sq = vec![[0.0f64; 3]; nc];
    let mut count = vec![[0usize; 3]; nc];
    let mut sum = vec![0.0; nc];
    let mut longest: Option<(usize, usize)> = None;
    let mut input = String::new();
    let mut replays = Vec::new();
    for &i in held {
        let Some(sim) = ev.replay(i, overrides) else {
            return ResidualSignature::default();
        };
        let e = ev.experiment(i);
        let u = e.inputs.first().map(|(n, u)| {
            input = n.clone();
            u.as_slice()
        });
        for (c, (_, sigma)) in ev.channels.iter().enumerate() {
            let y = ev.measured(i, c);
            for k in (0..y.len()).filter(|&k| e.mask[k]) {
                let r = (y[k] - sim.outputs[c][k]) / sigma;
                let phase = phase_of(u, k);
                sum_sq[c][phase] += r * r;
                count[c][phase] += 1;
                sum[c] += r;
            }
        }
        if longest.is_none_or(|(_, n)| e.time.len() > n) {
            longest = Some((replays.len(), e.time.len()));
        }
        replays.push((i, sim));
    }
    let over = |c: usize, p: usize| (sum_sq[c][p] - count[c][p] as f64).max(0.0);
    let channel_excess: Vec<f64> = (0..nc).map(|c| (0..3).map(|p| over(c, p)).sum()).collect();
    let total: f64 = channel_excess.iter().sum::<f64>().max(f64::MIN_POSITIVE);
    let mut channels: Vec<ChannelSignature> = ev
        .channels
        .iter()
        .enumerate()
        .map(|(c, (name, sigma))| {
            let n: usize = count[c].iter().sum();
            let mean = sum[c] / n.max(1) as f64;
            let ce = channel_excess[c].max(f64::MIN_POSITIVE);
            let phase_share = [over(c, 0) / ce, over(c, 1) / ce, over(c, 2) / ce];
            let main_phase = main_phase(&phase_share);
            let (peaks, lag_s, measured_hz, model_hz) = match longest {
                Some((j, _)) => {
                    let (i, sim) = &replays[j];
                    let e = ev.experiment(*i);
                    let y = ev.measured(*i, c);
                    let r: Vec<f64> = y.iter().zip(&sim.outputs[c]).map(|(a, b)| a - b).collect();
                    let dt = e.dt();
                    let u = e.inputs.first().map(|(_, u)| u.as_slice());
                    let run = longest_run(y.len(), |k| phase_of(u, k) == main_phase);
                    let dominant = |v: &[f64]| spectral_peaks(&v[run.clone()], dt).first().map(|p| p.0);
                    (
                        spectral_peaks(&r, dt),
                        lag_by_cross_correlation(y, &sim.outputs[c], dt, MAX_LAG_S),
                        dominant(y),
                        dominant(&sim.outputs[c]),
                    )
                }
                None => (Vec::new(), f64::NAN, None, None),
            };
            ChannelSignature {
                channel: name.clone(),
                excess_share: channel_excess[c] / total,
                bias_sigma: mean,
                bias: mean * sigma,
                phase_share,
                frequency_hz: peaks.first().map(|p| p.0),
                peaks,
                lag_s,
                measured_hz,
                model_hz,
            }
        })
        .collect();
    channels.sort_by(|a, b| b.excess_share.total_cmp(&a.excess_share));
    ResidualSignature {
        channels,
        excess,
        input,
    }
}

/// The motion phase of sample `k` by the command `u`: 0 holding, 1
/// command > 0, 2 command < 0 ([`phase_names`]' order).
fn phase_of(u: Option<&[f64]>, k: usize) -> usize {
    match u.map(|u| u[k]) {
        Some(v) if v > HOLD_COMMAND => 1,
        Some(v) if v < -HOLD_COMMAND => 2,
        _ => 0,
    }
}

/// The phase carrying the largest share (index into [`phase_names`]).
fn main_phase(share: &[f64; 3]) -> usize {
    (0..3).max_by(|&a, &b| share[a].total_cmp(&share[b])).unwrap_or(0)
}

/// The longest run of consecutive indices in 0..n where `inside` holds
/// (empty when it never does).
fn longest_run(n: usize, inside: impl Fn(usize) -> bool) -> std::ops::Range<usize> {
    let (mut best, mut start) = (0..0, None);
    for k in 0..=n {
        match (k < n && inside(k), start) {
            (true, None) => start = Some(k),
            (false, Some(s)) => {
                if k - s > best.len() {
                    best = s..k;
                }
                start = None;
            }
            _ => {}
        }
    }
    best
}

/// The highest local maxima of the residual's amplitude spectrum in
/// [`RESIDUAL_BAND_HZ`], at least [`PEAK_SEPARATION_HZ`] apart, each above
/// a quarter of the highest (a smaller one is noise or leakage); highest
/// first, at most [`MAX_PEAKS`].
pub fn spectral_peaks(r: &[f64], dt: f64) -> Vec<(f64, f64)> {
    if r.len() < 16 || dt <= 0.0 {
        return Vec::new();
    }
    let s = hann_amplitude_spectrum(&detrend_linear(r), dt, 4);
    let a = &s.amplitude;
    let k0 = ((RESIDUAL_BAND_HZ.0 / s.df).ceil() as usize).max(1);
    let k1 = ((RESIDUAL_BAND_HZ.1 / s.df).floor() as usize).min(a.len().saturating_sub(2));
    let mut maxima: Vec<(f64, f64)> = (k0..=k1)
        .filter(|&k| a[k] > a[k - 1] && a[k] >= a[k + 1])
        .map(|k| (k as f64 * s.df, a[k]))
        .collect();
    maxima.sort_by(|x, y| y.1.total_cmp(&x.1));
    let mut out: Vec<(f64, f64)> = Vec::new();
    for m in maxima {
        if out.len() == MAX_PEAKS {
            break;
        }
        if out.first().is_some_and(|top| m.1 < 0.25 * top.1) {
            break;
        }
        if out.iter().all(|o| (o.0 - m.0).abs() >= PEAK_SEPARATION_HZ) {
            out.push(m);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The longest run: the second of three, at the end, none.
    #[test]
    fn longest_run_of_a_phase() {
        let v = [0, 1, 1, 0, 1, 1, 1, 0, 1];
        assert_eq!(longest_run(v.len(), |k| v[k] == 1), 4..7);
        assert_eq!(longest_run(3, |k| k >= 1), 1..3);
        assert_eq!(longest_run(3, |_| false), 0..0);
    }

    /// Two sines (3.3 Hz, 2 units; 0.6 Hz, 1 unit) over 17 s: both found,
    /// the larger first, each within a bin.
    #[test]
    fn two_oscillations_give_two_peaks() {
        let dt = 0.01;
        let r: Vec<f64> = (0..1700)
            .map(|k| {
                let t = k as f64 * dt;
                2.0 * (2.0 * std::f64::consts::PI * 3.3 * t).sin()
                    + (2.0 * std::f64::consts::PI * 0.6 * t).sin()
            })
            .collect();
        let p = spectral_peaks(&r, dt);
        assert_eq!(p.len(), 2, "{p:?}");
        assert!(
            (p[0].0 - 3.3).abs() < 0.05 && (p[1].0 - 0.6).abs() < 0.05,
            "{p:?}"
        );
        assert!((p[0].1 - 2.0).abs() < 0.2 && (p[1].1 - 1.0).abs() < 0.15, "{p:?}");
    }
}
