//! Residual features for comparing a measured with a simulated channel.
//!
//! Channels are uniformly sampled at spacing `dt` [s] (stroke x [m],
//! pressures p [Pa], command u_ref [-], ...). The residual is
//! r = measured - simulated, in the channel's unit. All functions are pure;
//! they allocate freely (not hot code). Empty or degenerate inputs give NaN
//! (documented per function) rather than panicking; slices that must be
//! sample-aligned panic on a length mismatch (a programming error).
//!
//! Damping of the dominant oscillation ([`dominant_oscillation`]) comes from
//! the decay of the envelope of a Gaussian band-pass analytic signal
//! (log-decrement by weighted least squares), with the half-power bandwidth
//! of the Hann spectrum only as a fallback; see that function for accuracy.

use super::spectrum::{cross_sums, parabolic_vertex};

mod oscillation;
mod whiteness;

/// Oscillation search band lower edge used by [`channel_features`] [Hz].
pub const DEFAULT_F_MIN_HZ: f64 = 0.3;
/// Oscillation search band upper edge used by [`channel_features`] [Hz].
pub const DEFAULT_F_MAX_HZ: f64 = 15.0;
/// Maximum lag of the lag search and the residual–input correlation [s].
pub const DEFAULT_MAX_LAG_S: f64 = 1.0;
/// Number of equal-count bins in [`channel_features`].
pub const DEFAULT_BINS: usize = 5;
/// Ljung–Box lags in [`channel_features`].
pub const DEFAULT_LJUNG_BOX_LAGS: usize = 20;
/// Velocity threshold separating holding from moving [m/s] (2 mm/s).
pub const DEFAULT_V_THRESHOLD: f64 = 0.002;
/// Noise rejection: a spectral peak at f0 counts only if its power exceeds
/// this multiple of the median power of the lower of its two flanks,
/// [f0/3, f0/1.3] and [1.3 f0, 3 f0] (≈ 14 dB). For white noise a peak bin
/// this high has probability ≈ e^{-17} (exponential power, median 0.69 ×
/// mean), so false peaks are ≈ M·4e-8 for M independent bins in the band.
pub const MIN_PEAK_TO_BACKGROUND: f64 = 25.0;
/// Slope rejection: the peak power must also exceed this multiple of the
/// median of the higher flank, so a fluctuation on the falling leakage
/// slope of a trend (or of coloured noise) is not taken as an oscillation.
/// A Lorentzian resonance passes for ζ ≲ 0.2.
pub const MIN_PEAK_PROMINENCE: f64 = 3.0;

fn mean(x: &[f64]) -> f64 {
    if x.is_empty() {
        return f64::NAN;
    }
    x.iter().sum::<f64>() / x.len() as f64
}

fn median(mut x: Vec<f64>) -> f64 {
    if x.is_empty() {
        return f64::NAN;
    }
    let m = x.len() / 2;
    let (_, v, _) = x.select_nth_unstable_by(m, |a, b| a.total_cmp(b));
    *v
}

/// Root mean square of the residual [unit of r]. NaN for an empty slice.
pub fn rmse(r: &[f64]) -> f64 {
    mean(&r.iter().map(|v| v * v).collect::<Vec<_>>()).sqrt()
}

/// NRMSE fit 1 - ‖y - ŷ‖ / ‖y - mean(y)‖ [-] (as MATLAB's `compare`):
/// 1 is perfect, 0 is no better than the constant mean(y), negative is
/// worse. NaN if empty; -inf (or NaN for a perfect match) if y is constant.
///
/// # Panics
/// If the slices differ in length.
pub fn normalized_fit(measured: &[f64], simulated: &[f64]) -> f64 {
    assert_eq!(measured.len(), simulated.len(), "normalized_fit: lengths");
    let m = mean(measured);
    let e: f64 = measured.iter().zip(simulated).map(|(y, s)| (y - s).powi(2)).sum();
    let d: f64 = measured.iter().map(|y| (y - m).powi(2)).sum();
    1.0 - (e / d).sqrt()
}

/// White sensor-noise standard deviation estimated from the data alone
/// [unit of y].
///
/// Second differences d_i = y_{i+1} - 2y_i + y_{i-1} remove a smooth signal
/// (a sine of frequency f is scaled by (2 sin(πf dt))², tiny well below
/// Nyquist) and turn white noise of std σ into a Gaussian of std σ√6. The
/// scale is estimated robustly as 1.4826 × the median absolute deviation,
/// so steps and spikes (a few percent of samples) barely matter:
/// σ̂ = 1.4826 · MAD(d) / √6. Statistical error ≈ 1.6/√n relative (MAD
/// efficiency 37 %, neighbours of d correlated). NaN for fewer than 3 samples.
pub fn noise_std(y: &[f64]) -> f64 {
    if y.len() < 3 {
        return f64::NAN;
    }
    let d: Vec<f64> = y.windows(3).map(|w| w[2] - 2.0 * w[1] + w[0]).collect();
    let med = median(d.clone());
    let mad = median(d.iter().map(|v| (v - med).abs()).collect());
    1.4826 * mad / 6f64.sqrt()
}

/// Motion phase of a cylinder.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Phase {
    /// |v| ≤ threshold.
    Holding,
    /// v > threshold (stroke increasing).
    Extending,
    /// v < -threshold.
    Retracting,
}

/// Phase of velocity `v` [m/s] with dead band `v_threshold` [m/s] (≥ 0).
pub fn phase_of(v: f64, v_threshold: f64) -> Phase {
    if v > v_threshold {
        Phase::Extending
    } else if v < -v_threshold {
        Phase::Retracting
    } else {
        Phase::Holding
    }
}

/// Mean residual [unit of r] and sample count per phase of velocity `v`
/// [m/s], always in the order Holding, Extending, Retracting. The mean is
/// NaN for a phase with no samples. Samples with NaN velocity are Holding.
///
/// # Panics
/// If the slices differ in length.
pub fn bias_by_phase(r: &[f64], v: &[f64], v_threshold: f64) -> [(Phase, f64, usize); 3] {
    assert_eq!(r.len(), v.len(), "bias_by_phase: lengths");
    let phases = [Phase::Holding, Phase::Extending, Phase::Retracting];
    let mut sum = [0.0; 3];
    let mut cnt = [0usize; 3];
    for (&ri, &vi) in r.iter().zip(v) {
        let k = match phase_of(vi, v_threshold) {
            Phase::Holding => 0,
            Phase::Extending => 1,
            Phase::Retracting => 2,
        };
        sum[k] += ri;
        cnt[k] += 1;
    }
    std::array::from_fn(|k| {
        let m = if cnt[k] > 0 {
            sum[k] / cnt[k] as f64
        } else {
            f64::NAN
        };
        (phases[k], m, cnt[k])
    })
}

pub use oscillation::*;
pub use whiteness::*;

/// Normalized cross-correlation of de-meaned `a` and `b` at lags -K..=K
/// where each lag is normalized by the energies of its overlapping parts
/// (so no triangular bias pulls the peak towards zero lag).
fn overlap_normalized_xcorr(a: &[f64], b: &[f64], k_max: usize) -> Vec<f64> {
    let n = a.len();
    let ma = mean(a);
    let mb = mean(b);
    let a: Vec<f64> = a.iter().map(|v| v - ma).collect();
    let b: Vec<f64> = b.iter().map(|v| v - mb).collect();
    let s = cross_sums(&a, &b, k_max);
    let prefix = |x: &[f64]| {
        let mut p = vec![0.0; x.len() + 1];
        for (i, v) in x.iter().enumerate() {
            p[i + 1] = p[i] + v * v;
        }
        p
    };
    let pa = prefix(&a);
    let pb = prefix(&b);
    (0..=2 * k_max)
        .map(|j| {
            let k = j as isize - k_max as isize;
            // pairs a[i+k], b[i]
            let (ea, eb) = if k >= 0 {
                let k = k as usize;
                (pa[n] - pa[k], pb[n - k])
            } else {
                let k = (-k) as usize;
                (pa[n - k], pb[n] - pb[k])
            };
            let d = (ea * eb).sqrt();
            if d > 0.0 {
                s[j] / d
            } else {
                0.0
            }
        })
        .collect()
}

/// Lag [s] of `measured` behind `simulated` (positive when the measurement
/// lags, i.e. measured(t) ≈ simulated(t - lag)) maximizing the normalized
/// cross-correlation of the de-meaned signals over |lag| ≤ `max_lag_s`
/// (capped at half the record), refined to sub-sample by a parabola
/// through the peak and its neighbours. Each lag is normalized by the
/// energies of the overlapping parts. Cost O(n log n). NaN if fewer than
/// 4 samples.
///
/// # Panics
/// If the slices differ in length.
pub fn lag_by_cross_correlation(measured: &[f64], simulated: &[f64], dt: f64, max_lag_s: f64) -> f64 {
    assert_eq!(measured.len(), simulated.len(), "lag: lengths");
    let n = measured.len();
    if n < 4 {
        return f64::NAN;
    }
    let k_max = ((max_lag_s / dt).floor().max(0.0) as usize).min(n / 2);
    let c = overlap_normalized_xcorr(measured, simulated, k_max);
    let j = (0..c.len())
        .max_by(|&p, &q| c[p].total_cmp(&c[q]))
        .expect("non-empty");
    let d = if j > 0 && j + 1 < c.len() {
        parabolic_vertex(c[j - 1], c[j], c[j + 1]).0
    } else {
        0.0
    };
    (j as f64 - k_max as f64 + d) * dt
}

/// One equal-count bin of a residual against a variable.
#[derive(Clone, Debug, PartialEq)]
pub struct Bin {
    /// Smallest value of the binning variable in the bin [its unit].
    pub lo: f64,
    /// Largest value of the binning variable in the bin [its unit].
    pub hi: f64,
    /// Mean residual in the bin [unit of r].
    pub mean: f64,
    /// Root mean square residual in the bin (about zero, not the mean)
    /// [unit of r].
    pub rms: f64,
    /// Samples in the bin.
    pub count: usize,
}

/// Residual `r` in up to `bins` equal-count (quantile) bins of `by`
/// (velocity [m/s], pressure level [Pa], stroke [m], ...), ascending.
/// Pairs with a non-finite value are skipped. Equal `by` values are never
/// split across bins (a boundary moves up past a tie), so with heavy ties
/// (e.g. many samples at exactly v = 0) counts differ and fewer bins may be
/// returned. Bins are contiguous in `by`: bin i's hi ≤ bin i+1's lo.
///
/// # Panics
/// If the slices differ in length.
pub fn binned(r: &[f64], by: &[f64], bins: usize) -> Vec<Bin> {
    assert_eq!(r.len(), by.len(), "binned: lengths");
    let mut pairs: Vec<(f64, f64)> = by
        .iter()
        .zip(r)
        .filter(|(b, v)| b.is_finite() && v.is_finite())
        .map(|(&b, &v)| (b, v))
        .collect();
    let n = pairs.len();
    if n == 0 || bins == 0 {
        return Vec::new();
    }
    pairs.sort_by(|p, q| p.0.total_cmp(&q.0));
    let bins = bins.min(n);
    let mut out = Vec::with_capacity(bins);
    let mut start = 0;
    for j in 1..=bins {
        let mut end = (j * n / bins).max(start);
        while end > start && end < n && pairs[end].0 == pairs[end - 1].0 {
            end += 1;
        }
        if end > start {
            let seg = &pairs[start..end];
            let c = seg.len() as f64;
            out.push(Bin {
                lo: seg[0].0,
                hi: seg[seg.len() - 1].0,
                mean: seg.iter().map(|p| p.1).sum::<f64>() / c,
                rms: (seg.iter().map(|p| p.1 * p.1).sum::<f64>() / c).sqrt(),
                count: seg.len(),
            });
            start = end;
        }
    }
    out
}

/// Features of one channel's residual r = measured - simulated.
#[derive(Clone, Debug)]
pub struct ChannelFeatures {
    /// RMS residual [channel unit].
    pub rmse: f64,
    /// NRMSE fit [-] (1 perfect).
    pub fit: f64,
    /// Mean residual [channel unit] and count per phase (Holding,
    /// Extending, Retracting) of the velocity.
    pub bias: [(Phase, f64, usize); 3],
    /// Dominant oscillation of the measured channel in the default band.
    pub oscillation_measured: Option<Oscillation>,
    /// Dominant oscillation of the simulated channel in the default band.
    pub oscillation_simulated: Option<Oscillation>,
    /// Lag of measured behind simulated [s].
    pub lag_s: f64,
    /// Ljung–Box p-value of the residual (small: not white).
    pub ljung_box_p: f64,
    /// Largest |residual–input cross-correlation|: (lag [samples], value);
    /// positive lag = residual after input. Compare with [`white_band`].
    pub max_input_xcorr: (isize, f64),
    /// Residual binned by velocity [m/s].
    pub by_velocity: Vec<Bin>,
    /// Residual binned by the measured level of the channel [channel unit].
    pub by_level: Vec<Bin>,
    /// Residual binned by stroke [m].
    pub by_stroke: Vec<Bin>,
}

/// All features of one channel with the defaults: oscillation band
/// [`DEFAULT_F_MIN_HZ`]–[`DEFAULT_F_MAX_HZ`], lags up to
/// [`DEFAULT_MAX_LAG_S`], [`DEFAULT_BINS`] bins, [`DEFAULT_LJUNG_BOX_LAGS`]
/// Ljung–Box lags, phase threshold [`DEFAULT_V_THRESHOLD`]. `input` is the
/// command (u_ref [-]), `velocity` [m/s] and `stroke` [m] of the cylinder,
/// all sampled with the channel at `dt` [s].
///
/// # Panics
/// If the slices differ in length.
pub fn channel_features(
    measured: &[f64],
    simulated: &[f64],
    input: &[f64],
    velocity: &[f64],
    stroke: &[f64],
    dt: f64,
) -> ChannelFeatures {
    let n = measured.len();
    for (name, s) in [
        ("simulated", simulated),
        ("input", input),
        ("velocity", velocity),
        ("stroke", stroke),
    ] {
        assert_eq!(s.len(), n, "channel_features: {name} length");
    }
    let r: Vec<f64> = measured.iter().zip(simulated).map(|(m, s)| m - s).collect();
    let lag_samples = (DEFAULT_MAX_LAG_S / dt).round() as usize;
    ChannelFeatures {
        rmse: rmse(&r),
        fit: normalized_fit(measured, simulated),
        bias: bias_by_phase(&r, velocity, DEFAULT_V_THRESHOLD),
        oscillation_measured: dominant_oscillation(measured, dt, DEFAULT_F_MIN_HZ, DEFAULT_F_MAX_HZ),
        oscillation_simulated: dominant_oscillation(simulated, dt, DEFAULT_F_MIN_HZ, DEFAULT_F_MAX_HZ),
        lag_s: lag_by_cross_correlation(measured, simulated, dt, DEFAULT_MAX_LAG_S),
        ljung_box_p: ljung_box(&r, DEFAULT_LJUNG_BOX_LAGS).1,
        max_input_xcorr: max_abs_cross_correlation(&r, input, lag_samples),
        by_velocity: binned(&r, velocity, DEFAULT_BINS),
        by_level: binned(&r, measured, DEFAULT_BINS),
        by_stroke: binned(&r, stroke, DEFAULT_BINS),
    }
}

#[cfg(test)]
mod tests;
