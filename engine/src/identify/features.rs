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

use super::spectrum::{
    cross_sums, gaussian_analytic, highpass_detrend, parabolic_vertex, tukey, windowed_amplitude_spectrum,
};
use std::f64::consts::PI;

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

/// A dominant oscillation of a signal.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Oscillation {
    /// Damped natural frequency f_d of the spectral peak [Hz]
    /// (undamped f_n = f_d / √(1 - ζ²)).
    pub frequency_hz: f64,
    /// Damping ratio ζ [-], ≥ 0 (NaN if it could not be estimated).
    pub damping_ratio: f64,
    /// Peak envelope of the band component at f_d [unit of y] (a stationary
    /// sine of amplitude A reads A; a decay starting at the record start
    /// reads its amplitude after the band filter's edge zone of 3/(2π·s),
    /// s = 0.2–0.35 f0, i.e. 1.4–2.4 periods).
    pub amplitude: f64,
}

/// How [`dominant_oscillation_with_method`] obtained the damping ratio.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DampingMethod {
    /// Exponential fit to the envelope decay (log decrement).
    EnvelopeDecay,
    /// Half-power (-3 dB) bandwidth of the Hann spectrum peak.
    HalfPowerBandwidth,
}

/// Range of the relative standard deviation s/f0 of the Gaussian band
/// filter used for the envelope [-].
const BAND_REL_MIN: f64 = 0.2;
const BAND_REL_MAX: f64 = 0.35;
/// Minimum length of the envelope fit segment [periods].
const MIN_FIT_PERIODS: f64 = 0.75;
/// Taper fraction of the Tukey window of the detection spectrum (5 % at
/// each end): a Hann window would hide decays near the record ends.
const TUKEY_ALPHA: f64 = 0.1;
/// -3 dB full width of that window's main lobe × record length [-]
/// (rectangular 0.886, slightly widened by the taper).
const WINDOW_HALF_POWER_WIDTH: f64 = 0.92;
/// The envelope fit uses samples whose envelope exceeds this multiple of the
/// noise envelope rms.
const ENVELOPE_NOISE_FACTOR: f64 = 4.0;

/// [`dominant_oscillation`] plus the damping method that was used.
pub fn dominant_oscillation_with_method(
    y: &[f64],
    dt: f64,
    f_min_hz: f64,
    f_max_hz: f64,
) -> Option<(Oscillation, DampingMethod)> {
    let n = y.len();
    if n < 16 || dt.is_nan() || dt <= 0.0 {
        return None;
    }
    let f_max = f_max_hz.min(0.45 / dt);
    let f_min = f_min_hz.max(0.0);
    if f_max.is_nan() || f_min.is_nan() || f_max <= f_min {
        return None;
    }
    // 1. Trend removal: triangular moving average over 2/f_min, so the
    //    high-pass gain is within [0.95, 1] from f_min/2 upwards (the lower
    //    flank of a peak near f_min is not attenuated).
    let window = if f_min > 0.0 {
        ((2.0 / (f_min * dt)).round() as usize).max(1)
    } else {
        0
    };
    let x = highpass_detrend(y, window);

    // 2. Tukey-windowed spectrum, zero padded ×4, peak search among local
    //    maxima.
    let sp = windowed_amplitude_spectrum(&x, &tukey(n, TUKEY_ALPHA), dt, 4);
    let a = &sp.amplitude;
    let pow = |k: usize| a[k] * a[k];
    let k_lo = ((f_min / sp.df).ceil() as usize).max(1);
    let k_hi = ((f_max / sp.df).floor() as usize).min(a.len() - 2);
    if k_hi <= k_lo {
        return None;
    }
    // Flank medians, sampled every 4th bin (the un-padded resolution); the
    // lower flank stops at f_min/2, the upper at the end of the spectrum.
    let k_floor = ((0.5 * f_min / sp.df).ceil() as usize).max(1);
    let flank = |lo: f64, hi: f64| {
        let lo = (lo.ceil() as usize).max(k_floor);
        let hi = (hi.floor() as usize).min(a.len() - 1);
        if hi < lo + 8 {
            return None; // fewer than 3 independent bins
        }
        Some(median((lo..=hi).step_by(4).map(pow).collect()))
    };
    let significant = |k: usize| {
        let kf = k as f64;
        match (flank(kf / 3.0, kf / 1.3), flank(1.3 * kf, 3.0 * kf)) {
            (Some(l), Some(r)) => {
                let p = pow(k);
                p >= MIN_PEAK_TO_BACKGROUND * l.min(r) && p >= MIN_PEAK_PROMINENCE * l.max(r)
            }
            _ => false,
        }
    };
    let mut best: Option<usize> = None;
    for k in k_lo..=k_hi {
        if a[k] > a[k - 1] && a[k] >= a[k + 1] && a[k] > 0.0 {
            if best.is_some_and(|b| pow(b) >= pow(k)) {
                continue;
            }
            if significant(k) {
                best = Some(k);
            }
        }
    }
    let k = best?;
    let l = |i: usize| a[i].max(f64::MIN_POSITIVE).ln();
    let (d, lv) = parabolic_vertex(l(k - 1), l(k), l(k + 1));
    let f0 = (k as f64 + d) * sp.df;
    let spectral_amp = lv.exp();

    let zeta_hp = half_power_damping(a, sp.df, k, f0, n as f64 * dt);

    // 3. Envelope of the Gaussian band component around f0; the band
    //    (s = 0.2–0.35 f0) follows the half-power estimate, and is retried
    //    at its widest if the decay was lost in the filter's settling time.
    let rel = if zeta_hp.is_finite() {
        (2.0 * zeta_hp).clamp(BAND_REL_MIN, BAND_REL_MAX)
    } else {
        BAND_REL_MIN
    };
    let noise_var = noise_std(y).powi(2);
    let mut fit = envelope_fit(&x, dt, f0, rel, noise_var);
    if fit.decay.is_none() && rel < BAND_REL_MAX {
        let wide = envelope_fit(&x, dt, f0, BAND_REL_MAX, noise_var);
        if wide.decay.is_some() {
            fit = wide;
        }
    }
    let amplitude = fit.amplitude.unwrap_or(spectral_amp);
    let (osc, method) = match fit.decay {
        Some((sigma, omega_d)) => (
            Oscillation {
                frequency_hz: omega_d / (2.0 * PI),
                damping_ratio: sigma / sigma.hypot(omega_d),
                amplitude,
            },
            DampingMethod::EnvelopeDecay,
        ),
        None => (
            Oscillation {
                frequency_hz: f0,
                damping_ratio: zeta_hp,
                amplitude,
            },
            DampingMethod::HalfPowerBandwidth,
        ),
    };
    Some((osc, method))
}

/// Result of [`envelope_fit`].
struct EnvelopeFit {
    /// Largest envelope outside the edge zones [unit of y].
    amplitude: Option<f64>,
    /// (decay rate σ [1/s] ≥ 0, damped angular frequency ω_d [rad/s]).
    decay: Option<(f64, f64)>,
}

/// Exponential fit to the envelope of the Gaussian band component (s =
/// `rel`·`f0`) of the detrended `x`; `noise_var` is the white-noise
/// variance of the raw signal [unit²]. See [`dominant_oscillation`].
fn envelope_fit(x: &[f64], dt: f64, f0: f64, rel: f64, noise_var: f64) -> EnvelopeFit {
    let n = x.len();
    let s = rel * f0;
    let sigma_t = 1.0 / (2.0 * PI * s);
    let (zr, zi, noise_gain) = gaussian_analytic(x, dt, f0, s);
    let env: Vec<f64> = zr.iter().zip(&zi).map(|(r, i)| r.hypot(*i)).collect();
    let noise_ms = noise_var * noise_gain; // E|z|² of the noise
    let edge = (3.0 * sigma_t / dt).ceil() as usize;
    let settle = (2.0 * sigma_t / dt).ceil() as usize;
    let lead = (sigma_t / dt).ceil() as usize;
    let omega_spec = 2.0 * PI * f0;
    if n <= 2 * edge + 1 {
        return EnvelopeFit {
            amplitude: None,
            decay: None,
        };
    }
    let (imax, &emax) = env[edge..n - edge]
        .iter()
        .enumerate()
        .max_by(|p, q| p.1.total_cmp(q.1))
        .expect("non-empty");
    let mut out = EnvelopeFit {
        amplitude: Some(emax),
        decay: None,
    };
    // An envelope maximum inside the record marks an onset: let the filter
    // settle. At the left edge the onset lies ≥ 3σ_t back already; one more
    // σ_t covers the shift of the kernel's weight by the decay.
    let start = edge + imax + if imax > 0 { settle } else { lead };
    let thr = ENVELOPE_NOISE_FACTOR * noise_ms.sqrt();
    let mut end = start;
    let mut run_min = f64::INFINITY;
    while end < n - edge {
        let e = env[end];
        if e < thr || e > 1.5 * run_min {
            break;
        }
        run_min = run_min.min(e);
        end += 1;
    }
    let m = end.saturating_sub(start);
    if m < 8 || (m as f64) * dt < MIN_FIT_PERIODS / f0 {
        return out;
    }
    // Weighted LS of ln S = ½ ln(env² - E|noise|²) and of the unwrapped
    // phase on t, weights S²: slopes -σ and ω_d.
    let (mut sw, mut st, mut stt) = (0.0, 0.0, 0.0);
    let (mut sy, mut sty, mut sp, mut stp) = (0.0, 0.0, 0.0, 0.0);
    let (mut prev, mut turns) = (0.0, 0.0);
    for (j, i) in (start..end).enumerate() {
        let s2 = (env[i] * env[i] - noise_ms).max(f64::MIN_POSITIVE);
        let t = j as f64 * dt;
        let yv = 0.5 * s2.ln();
        let ph = zi[i].atan2(zr[i]);
        if j > 0 {
            let d = ph - prev;
            if d > PI {
                turns -= 2.0 * PI;
            } else if d < -PI {
                turns += 2.0 * PI;
            }
        }
        prev = ph;
        let phu = ph + turns;
        sw += s2;
        st += s2 * t;
        stt += s2 * t * t;
        sy += s2 * yv;
        sty += s2 * t * yv;
        sp += s2 * phu;
        stp += s2 * t * phu;
    }
    let den = sw * stt - st * st;
    if den > 0.0 {
        let sigma = (-(sw * sty - st * sy) / den).max(0.0);
        let w_fit = (sw * stp - st * sp) / den;
        let omega_d = if w_fit > 0.0 && (w_fit / omega_spec - 1.0).abs() < rel {
            w_fit
        } else {
            omega_spec
        };
        out.decay = Some((sigma, omega_d));
    }
    out
}

/// ζ from the half-power bandwidth of the amplitude spectrum `a` (bin
/// spacing `df` [Hz]) around bin `k`: ζ ≈ √(B² - B_w²) / (2 f0), B the -3 dB
/// width of the lightly smoothed power, B_w the width the window (record
/// length `t_rec` [s]) and the smoothing alone produce. One missing side is
/// mirrored; NaN if both are missing. Crude (see [`dominant_oscillation`]).
fn half_power_damping(a: &[f64], df: f64, k: usize, f0: f64, t_rec: f64) -> f64 {
    // Power smoothed over ±4 padded bins (≈ ±1 un-padded bin) so a noise
    // ripple on the peak is not taken for its edge.
    let p = |i: usize| {
        let lo = i.saturating_sub(4);
        let hi = (i + 4).min(a.len() - 1);
        a[lo..=hi].iter().map(|v| v * v).sum::<f64>() / (hi - lo + 1) as f64
    };
    let half = p(k) / 2.0;
    let mut left = None;
    let mut i = k;
    while i > 0 {
        if p(i - 1) < half {
            let frac = (p(i) - half) / (p(i) - p(i - 1));
            left = Some((i as f64 - frac) * df);
            break;
        }
        i -= 1;
    }
    let mut right = None;
    let mut i = k;
    while i + 1 < a.len() {
        if p(i + 1) < half {
            let frac = (p(i) - half) / (p(i) - p(i + 1));
            right = Some((i as f64 + frac) * df);
            break;
        }
        i += 1;
    }
    let fk = k as f64 * df;
    let bw = match (left, right) {
        (Some(l), Some(r)) => r - l,
        (Some(l), None) => 2.0 * (fk - l),
        (None, Some(r)) => 2.0 * (r - fk),
        (None, None) => return f64::NAN,
    };
    // Widths add roughly in quadrature: the window's main lobe and the
    // ±4-bin smoothing (≈ 8 bins wide).
    let bw_w2 = (WINDOW_HALF_POWER_WIDTH / t_rec).powi(2) + (8.0 * df).powi(2);
    (bw * bw - bw_w2).max(0.0).sqrt() / (2.0 * f0)
}

/// Dominant oscillation of `y` (sampled at `dt` [s]) with frequency in
/// [`f_min_hz`, `f_max_hz`] [Hz]; None if no significant spectral peak.
///
/// Method:
/// 1. Trend removal: linear detrend, then subtract a centred triangular
///    moving average over 2/f_min (high-pass gain 1 - sinc²(f/(f_min/2)),
///    within [0.95, 1] for f ≥ f_min/2; odd reflection at the ends).
/// 2. Detection: Tukey window (5 % cosine taper per end; a Hann window
///    would hide decays near the record ends), zero padding to ≥ 4n (power
///    of two), FFT: O(n log n). The peak is the largest local maximum in
///    the band whose power exceeds [`MIN_PEAK_TO_BACKGROUND`] × the median
///    of its lower flank and [`MIN_PEAK_PROMINENCE`] × that of its higher
///    flank (flanks [f0/3, f0/1.3] ∩ [f_min/2, ·) and [1.3 f0, 3 f0]), so
///    white or coloured noise and the leakage slope of a trend give None.
///    f0 by parabolic interpolation of the log amplitude. f_max is capped
///    at 0.45/dt.
/// 3. Damping and refined frequency from the envelope decay (log
///    decrement): the detrended signal is band-passed by a Gaussian
///    (s = 0.2–0.35 f0) into an analytic signal z. Convolution keeps an
///    exponential, so z of a free decay A e^{(-σ+iω_d)t} is exactly
///    C e^{(-σ+iω_d)t} away from the 3/(2πs) edge zones and 2/(2πs) after
///    an interior envelope maximum (onset). From the envelope maximum until
///    |z| falls below 4 × the noise envelope rms (noise from [`noise_std`])
///    or rises 50 % above its running minimum (new excitation), ½ ln(|z|² -
///    E|noise|²) and the unwrapped phase of z are fitted by least squares
///    weighted with |z|²: slopes -σ and ω_d. ζ = σ/√(σ² + ω_d²), clamped
///    ≥ 0; frequency_hz = ω_d/2π. If that segment is shorter than 0.75
///    periods (even with the widest band) the half-power bandwidth of the
///    spectral peak is used instead (crude: window-width corrected, ±50 %,
///    only for ζ ≳ 1/(f0 T)); see [`dominant_oscillation_with_method`].
///
/// Measured accuracy (tests): noise-free 3 Hz decays give f and ζ to
/// < 1e-5 relative. Free decays with an abrupt onset at 2 s in 20 s at
/// 1 kHz, white noise 5 % of the initial amplitude, f = 0.5, 3, 10 Hz,
/// ζ = 0.01–0.1: worst error f 0.64 %, ζ 3.9 % (noise-limited). The
/// brief's case (3 Hz, ζ = 0.05, decay from t = 0, 10 s): f < 0.5 %,
/// ζ < 10 %. Limits: peaks broader than ζ ≈ 0.15 (e.g. ζ = 0.2 at
/// 0.5–10 Hz) are not significant against their flanks and give None;
/// decays within the first/last 5 % of the record are attenuated by the
/// taper (detection only); `amplitude` of a decay is its envelope after
/// the filter's edge zone, so below the true initial amplitude.
pub fn dominant_oscillation(y: &[f64], dt: f64, f_min_hz: f64, f_max_hz: f64) -> Option<Oscillation> {
    dominant_oscillation_with_method(y, dt, f_min_hz, f_max_hz).map(|(o, _)| o)
}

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

/// Normalized sample autocorrelation ρ_k = Σ_{i} (r_{i+k} - r̄)(r_i - r̄) /
/// Σ (r_i - r̄)² for k = 0..=max_lag (biased estimator, as in the Ljung–Box
/// statistic and the ±1.96/√n band; ρ_0 = 1). `max_lag` is capped at n - 1.
/// All NaN if r is empty or constant.
pub fn autocorrelation(r: &[f64], max_lag: usize) -> Vec<f64> {
    let n = r.len();
    if n == 0 {
        return vec![f64::NAN; max_lag + 1];
    }
    let k = max_lag.min(n - 1);
    let m = mean(r);
    let x: Vec<f64> = r.iter().map(|v| v - m).collect();
    let s = cross_sums(&x, &x, k);
    let c0 = x.iter().map(|v| v * v).sum::<f64>();
    if c0 == 0.0 || c0.is_nan() {
        return vec![f64::NAN; k + 1];
    }
    s[k..].iter().map(|v| v / c0).collect()
}

/// Ljung–Box portmanteau test of whiteness: Q = n(n+2) Σ_{k=1}^{h}
/// ρ_k²/(n-k), h = `lags` (capped at n - 1), and its p-value
/// P(χ²_h > Q) (no fitted ARMA parameters subtracted from the degrees of
/// freedom). A small p (< 0.05) rejects "r is white". NaN for constant r
/// or h = 0.
pub fn ljung_box(r: &[f64], lags: usize) -> (f64, f64) {
    let n = r.len();
    if n < 2 || lags == 0 {
        return (f64::NAN, f64::NAN);
    }
    let rho = autocorrelation(r, lags);
    let h = rho.len() - 1;
    let nf = n as f64;
    let q = nf
        * (nf + 2.0)
        * rho
            .iter()
            .enumerate()
            .skip(1)
            .map(|(k, p)| p * p / (nf - k as f64))
            .sum::<f64>();
    (q, chi2_sf(q, h as f64))
}

/// ln Γ(x) for x > 0 (Lanczos, g = 7, 9 terms; relative error ≈ 1e-15).
pub fn ln_gamma(x: f64) -> f64 {
    const G: f64 = 7.0;
    const C: [f64; 9] = [
        0.999_999_999_999_809_9,
        676.520_368_121_885_1,
        -1_259.139_216_722_402_8,
        771.323_428_777_653_1,
        -176.615_029_162_140_6,
        12.507_343_278_686_905,
        -0.138_571_095_265_720_12,
        9.984_369_578_019_572e-6,
        1.505_632_735_149_311_6e-7,
    ];
    if x < 0.5 {
        // Reflection Γ(x)Γ(1-x) = π / sin(πx).
        return (PI / (PI * x).sin()).ln() - ln_gamma(1.0 - x);
    }
    let x = x - 1.0;
    let mut a = C[0];
    let t = x + G + 0.5;
    for (i, c) in C.iter().enumerate().skip(1) {
        a += c / (x + i as f64);
    }
    0.5 * (2.0 * PI).ln() + (x + 0.5) * t.ln() - t + a.ln()
}

/// Regularized upper incomplete gamma Q(a, x) = Γ(a, x)/Γ(a), a > 0, x ≥ 0:
/// series for P when x < a + 1, else Lentz continued fraction
/// (Numerical Recipes `gammq`), converged to 1e-15 relative.
pub fn gamma_q(a: f64, x: f64) -> f64 {
    if a.is_nan() || a <= 0.0 || x.is_nan() {
        return f64::NAN;
    }
    if x <= 0.0 {
        return 1.0;
    }
    if x.is_infinite() {
        return 0.0;
    }
    let ln_pre = a * x.ln() - x - ln_gamma(a);
    if x < a + 1.0 {
        // P(a,x) = e^{-x} x^a / Γ(a+1) Σ x^n / ((a+1)...(a+n))
        let mut ap = a;
        let mut del = 1.0 / a;
        let mut sum = del;
        for _ in 0..10_000 {
            ap += 1.0;
            del *= x / ap;
            sum += del;
            if del.abs() < sum.abs() * 1e-16 {
                break;
            }
        }
        1.0 - sum * ln_pre.exp()
    } else {
        // Continued fraction for Q (modified Lentz).
        const TINY: f64 = 1e-300;
        let mut b = x + 1.0 - a;
        let mut c = 1.0 / TINY;
        let mut d = 1.0 / b;
        let mut h = d;
        for i in 1..10_000 {
            let an = -(i as f64) * (i as f64 - a);
            b += 2.0;
            d = an * d + b;
            if d.abs() < TINY {
                d = TINY;
            }
            c = b + an / c;
            if c.abs() < TINY {
                c = TINY;
            }
            d = 1.0 / d;
            let del = d * c;
            h *= del;
            if (del - 1.0).abs() < 1e-16 {
                break;
            }
        }
        ln_pre.exp() * h
    }
}

/// Chi-square survival function P(χ²_k > x) = Q(k/2, x/2).
pub fn chi2_sf(x: f64, k: f64) -> f64 {
    gamma_q(0.5 * k, 0.5 * x)
}

/// Normalized cross-correlation ρ_ab(k) = Σ_i (a_{i+k} - ā)(b_i - b̄) /
/// √(Σ(a-ā)² Σ(b-b̄)²) for k = -max_lag..=max_lag (index k + max_lag;
/// biased estimator, comparable with [`white_band`]). Positive k: `a`
/// follows `b` (e.g. a = residual, b = input: the residual responds to
/// the input k samples later). Lags beyond the record are 0; all NaN if
/// either signal is constant.
///
/// # Panics
/// If the slices differ in length.
pub fn cross_correlation(a: &[f64], b: &[f64], max_lag: usize) -> Vec<f64> {
    assert_eq!(a.len(), b.len(), "cross_correlation: lengths");
    let (ma, mb) = (mean(a), mean(b));
    let a: Vec<f64> = a.iter().map(|v| v - ma).collect();
    let b: Vec<f64> = b.iter().map(|v| v - mb).collect();
    let d = (a.iter().map(|v| v * v).sum::<f64>() * b.iter().map(|v| v * v).sum::<f64>()).sqrt();
    if d == 0.0 || d.is_nan() {
        return vec![f64::NAN; 2 * max_lag + 1];
    }
    cross_sums(&a, &b, max_lag).into_iter().map(|v| v / d).collect()
}

/// Lag [samples] and signed value of the largest |ρ_ab(k)| over
/// |k| ≤ `max_lag` (see [`cross_correlation`]); (0, NaN) if undefined.
pub fn max_abs_cross_correlation(a: &[f64], b: &[f64], max_lag: usize) -> (isize, f64) {
    let c = cross_correlation(a, b, max_lag);
    c.iter()
        .enumerate()
        .filter(|(_, v)| v.is_finite())
        .max_by(|p, q| p.1.abs().total_cmp(&q.1.abs()))
        .map(|(j, &v)| (j as isize - max_lag as isize, v))
        .unwrap_or((0, f64::NAN))
}

/// Half-width of the 95 % band of the autocorrelation / cross-correlation
/// of white noise of length n: 1.96/√n [-].
pub fn white_band(n: usize) -> f64 {
    1.96 / (n as f64).sqrt()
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
mod tests {
    use super::*;

    /// Deterministic Gaussian generator (splitmix64 + Box–Muller).
    struct Rng(u64);
    impl Rng {
        fn uniform(&mut self) -> f64 {
            self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
            let mut z = self.0;
            z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
            z ^= z >> 31;
            ((z >> 11) as f64 + 0.5) / (1u64 << 53) as f64
        }
        fn normal(&mut self) -> f64 {
            let (u, v) = (self.uniform(), self.uniform());
            (-2.0 * u.ln()).sqrt() * (2.0 * PI * v).cos()
        }
    }

    fn damped(n: usize, dt: f64, f: f64, zeta: f64, amp: f64) -> Vec<f64> {
        let wn = 2.0 * PI * f / (1.0 - zeta * zeta).sqrt(); // f is the damped frequency
        (0..n)
            .map(|i| {
                let t = i as f64 * dt;
                amp * (-zeta * wn * t).exp() * (2.0 * PI * f * t + 0.4).cos()
            })
            .collect()
    }

    #[test]
    fn rmse_and_fit_analytic() {
        // r = ±2 alternating: rmse exactly 2.
        let r: Vec<f64> = (0..100).map(|i| if i % 2 == 0 { 2.0 } else { -2.0 }).collect();
        assert!((rmse(&r) - 2.0).abs() < 1e-12);
        // y = sin over whole periods (‖y - ȳ‖² = n/2), ŷ = 0.9 y:
        // fit = 1 - 0.1 exactly.
        let y: Vec<f64> = (0..1000)
            .map(|i| (2.0 * PI * i as f64 / 100.0).sin() + 5.0)
            .collect();
        let s: Vec<f64> = y.iter().map(|v| 5.0 + 0.9 * (v - 5.0)).collect();
        assert!((normalized_fit(&y, &y) - 1.0).abs() < 1e-12);
        assert!((normalized_fit(&y, &s) - 0.9).abs() < 1e-12);
        // The constant mean gives 0.
        let m = vec![5.0; 1000];
        assert!(normalized_fit(&y, &m).abs() < 1e-9);
        assert!(rmse(&[]).is_nan());
    }

    /// Smooth signal (two sines and a ramp, amplitude 1e5 as a pressure
    /// would be) plus white noise σ = 300: estimate within 10 % (statistical
    /// error ≈ 1.6/√n = 1.6 % at n = 10⁴; the smooth part contributes
    /// second differences ≤ 1e5·(2π·2·1e-3)² ≈ 16, i.e. 5 % of σ√6 at most,
    /// which the median mostly rejects). Also with 2 % spikes and 3 steps.
    #[test]
    fn noise_std_recovers_white_noise() {
        let dt = 1e-3;
        let mut g = Rng(1);
        let sigma = 300.0;
        let mut y: Vec<f64> = (0..10_000)
            .map(|i| {
                let t = i as f64 * dt;
                1e7 + 1e6 * t
                    + 1e5 * (2.0 * PI * 0.7 * t).sin()
                    + 3e4 * (2.0 * PI * 2.0 * t).cos()
                    + sigma * g.normal()
            })
            .collect();
        let est = noise_std(&y);
        assert!((est / sigma - 1.0).abs() < 0.1, "est {est}");
        for i in (0..y.len()).step_by(50) {
            y[i] += 1e5; // spike
        }
        for i in [2000, 5000, 8000] {
            for v in &mut y[i..] {
                *v += 2e5; // step
            }
        }
        let est = noise_std(&y);
        assert!((est / sigma - 1.0).abs() < 0.1, "with outliers: est {est}");
        // A pure smooth signal has (nearly) no noise.
        let smooth: Vec<f64> = (0..10_000).map(|i| (i as f64 * 1e-3).sin()).collect();
        assert!(noise_std(&smooth) < 1e-6);
    }

    #[test]
    fn phases_and_bias() {
        assert_eq!(phase_of(0.003, 0.002), Phase::Extending);
        assert_eq!(phase_of(-0.003, 0.002), Phase::Retracting);
        assert_eq!(phase_of(0.002, 0.002), Phase::Holding);
        assert_eq!(phase_of(-0.001, 0.002), Phase::Holding);
        // v cycles +0.1, 0, -0.1; r = 1 + 10 v + 0.5·(i mod 2 ... ) pattern.
        let v: Vec<f64> = (0..300).map(|i| [0.1, 0.0, -0.1][i % 3]).collect();
        let r: Vec<f64> = v.iter().map(|&v| 0.5 + 10.0 * v).collect();
        let b = bias_by_phase(&r, &v, 0.002);
        assert_eq!(b[0].0, Phase::Holding);
        assert_eq!(b[1].0, Phase::Extending);
        assert_eq!(b[2].0, Phase::Retracting);
        assert!((b[0].1 - 0.5).abs() < 1e-12 && b[0].2 == 100);
        assert!((b[1].1 - 1.5).abs() < 1e-12 && b[1].2 == 100);
        assert!((b[2].1 + 0.5).abs() < 1e-12 && b[2].2 == 100);
        let b = bias_by_phase(&[1.0], &[0.0], 0.002);
        assert!(b[1].1.is_nan() && b[1].2 == 0);
    }

    /// The brief's case: 3 Hz, ζ = 0.05, amplitude 1, noise σ = 0.05, on a
    /// ramp, 10 s at 1 kHz. Frequency within 2 %, damping within 30 %
    /// (achieved: far better, asserted at 0.5 % and 10 %).
    #[test]
    fn damped_sine_frequency_and_damping() {
        let dt = 1e-3;
        let n = 10_000;
        let mut g = Rng(2);
        let y: Vec<f64> = damped(n, dt, 3.0, 0.05, 1.0)
            .iter()
            .enumerate()
            .map(|(i, v)| v + 2.0 + 0.3 * i as f64 * dt + 0.05 * g.normal())
            .collect();
        let (o, m) = dominant_oscillation_with_method(&y, dt, 0.3, 15.0).expect("peak");
        assert_eq!(m, DampingMethod::EnvelopeDecay);
        assert!((o.frequency_hz / 3.0 - 1.0).abs() < 0.005, "{o:?}");
        assert!((o.damping_ratio / 0.05 - 1.0).abs() < 0.1, "{o:?}");
        // Amplitude: envelope max after edge + never above the initial 1.
        assert!(o.amplitude < 1.05 && o.amplitude > 0.2, "{o:?}");
        assert!((o.damping_ratio / 0.05 - 1.0).abs() < 0.3);
    }

    /// Accuracy sweep behind the doc claim: decays starting abruptly at
    /// t = 2 s in a 20 s record at 1 kHz, f ∈ {0.5, 3, 10} Hz,
    /// ζ ∈ {0.01, 0.02, 0.05, 0.1}, white noise 5 % of the initial
    /// amplitude: frequency within 1 %, ζ within 10 % (envelope method).
    /// ζ = 0.2 is printed only (outside the documented range).
    #[test]
    fn damping_accuracy_sweep() {
        let dt = 1e-3;
        let n = 20_000;
        let onset = 2000;
        let mut worst_f: f64 = 0.0;
        let mut worst_z: f64 = 0.0;
        for (seed, &f) in [0.5, 3.0, 10.0].iter().enumerate() {
            for &z in &[0.01, 0.02, 0.05, 0.1, 0.2] {
                let mut g = Rng(10 + seed as u64);
                let d = damped(n - onset, dt, f, z, 1.0);
                let y: Vec<f64> = (0..n)
                    .map(|i| if i >= onset { d[i - onset] } else { 0.0 } + 0.05 * g.normal())
                    .collect();
                let r = dominant_oscillation_with_method(&y, dt, 0.3, 15.0);
                eprintln!("f {f} z {z}: {r:?}");
                if z > 0.15 {
                    continue;
                }
                let (o, m) = r.unwrap_or_else(|| panic!("no peak f {f} z {z}"));
                assert_eq!(m, DampingMethod::EnvelopeDecay, "f {f} z {z}");
                worst_f = worst_f.max((o.frequency_hz / f - 1.0).abs());
                worst_z = worst_z.max((o.damping_ratio / z - 1.0).abs());
            }
        }
        eprintln!("worst rel. error: f {worst_f:.2e}, zeta {worst_z:.3}");
        assert!(worst_f < 0.01 && worst_z < 0.1, "f {worst_f} z {worst_z}");
    }

    /// A stationary sine reads its amplitude and ζ ≈ 0; a sine of 1 % of the
    /// noise level is not found but a clear one on top of a big ramp is.
    #[test]
    fn stationary_sine_and_noise() {
        let dt = 2e-3;
        let n = 20_000;
        let mut g = Rng(3);
        let y: Vec<f64> = (0..n)
            .map(|i| {
                let t = i as f64 * dt;
                100.0 * t + 0.2 * (2.0 * PI * 5.5 * t).sin() + 0.02 * g.normal()
            })
            .collect();
        let o = dominant_oscillation(&y, dt, 0.3, 15.0).expect("sine");
        assert!((o.frequency_hz - 5.5).abs() < 0.005, "{o:?}");
        assert!((o.amplitude - 0.2).abs() < 0.01, "{o:?}");
        assert!(o.damping_ratio < 0.002, "{o:?}");
        // Pure white noise (σ = 1): no significant peak, over several seeds.
        for seed in 0..5 {
            let mut g = Rng(100 + seed);
            let w: Vec<f64> = (0..n).map(|_| g.normal()).collect();
            let o = dominant_oscillation(&w, dt, 0.3, 15.0);
            assert!(o.is_none(), "noise gave {o:?}");
        }
        // Ramp-hold-ramp trajectory (stroke-like, no oscillation): None.
        let x: Vec<f64> = (0..n)
            .map(|i| {
                let t = i as f64 * dt;
                0.1 * t.min(10.0) - 0.05 * (t - 25.0).max(0.0) + 1e-5 * g.normal()
            })
            .collect();
        assert!(dominant_oscillation(&x, dt, 0.3, 15.0).is_none());
    }

    /// Shifted smooth signal (sum of sines and a Gaussian bump) with a
    /// non-integer shift of 13.7 samples and -6.3 samples: within dt/5.
    #[test]
    fn lag_of_shifted_signal() {
        let dt = 0.01;
        let f = |t: f64| {
            (2.0 * PI * 0.3 * t).sin()
                + 0.5 * (2.0 * PI * 0.71 * t + 1.0).sin()
                + 2.0 * (-(t - 20.0).powi(2) / 2.0).exp()
        };
        for &tau in &[0.137, -0.063, 0.0] {
            let sim: Vec<f64> = (0..4000).map(|i| f(i as f64 * dt)).collect();
            let meas: Vec<f64> = (0..4000).map(|i| 3.0 + 1.5 * f(i as f64 * dt - tau)).collect();
            let lag = lag_by_cross_correlation(&meas, &sim, dt, 1.0);
            assert!((lag - tau).abs() < dt / 5.0, "tau {tau} lag {lag}");
        }
    }

    #[test]
    fn binned_equal_count_and_ties() {
        // by = 0..100 in scrambled order, r = 2 by: 5 bins of 20.
        let by: Vec<f64> = (0..100).map(|i| ((i * 37) % 100) as f64).collect();
        let r: Vec<f64> = by.iter().map(|b| 2.0 * b).collect();
        let b = binned(&r, &by, 5);
        assert_eq!(b.len(), 5);
        for (j, bin) in b.iter().enumerate() {
            assert_eq!(bin.count, 20);
            assert_eq!(bin.lo, 20.0 * j as f64);
            assert_eq!(bin.hi, 20.0 * j as f64 + 19.0);
            assert!((bin.mean - 2.0 * (20.0 * j as f64 + 9.5)).abs() < 1e-12);
            let ms: f64 = (0..20).map(|k| (2.0 * (20 * j + k) as f64).powi(2)).sum::<f64>() / 20.0;
            assert!((bin.rms - ms.sqrt()).abs() < 1e-9);
        }
        // 60 of 100 samples at v = 0 exactly: the tie is never split.
        let v: Vec<f64> = (0..100).map(|i| if i < 60 { 0.0 } else { i as f64 }).collect();
        let b = binned(&v, &v, 5);
        assert_eq!(b.iter().map(|b| b.count).sum::<usize>(), 100);
        assert_eq!(b[0].count, 60);
        assert!(b[0].lo == 0.0 && b[0].hi == 0.0);
        assert!(b.windows(2).all(|w| w[0].hi < w[1].lo));
        // Non-finite pairs skipped.
        let b = binned(&[1.0, f64::NAN, 3.0], &[0.0, 1.0, f64::INFINITY], 3);
        assert_eq!(b.len(), 1);
    }

    /// Known values: χ²₁ sf(3.841458820694124) = 0.05, χ²₁₀
    /// sf(18.307038053275146) = 0.05 (tables, asserted to 1e-9), and the
    /// closed forms sf_2(x) = e^{-x/2}, sf_1(1) = erfc(1/√2), across both
    /// the series and continued-fraction branches.
    #[test]
    fn chi_square_tail() {
        assert!((chi2_sf(3.841458820694124, 1.0) - 0.05).abs() < 1e-9);
        assert!((chi2_sf(18.307038053275146, 10.0) - 0.05).abs() < 1e-9);
        assert!((chi2_sf(1.0, 1.0) - 0.317_310_507_862_914_1).abs() < 1e-12);
        for &x in &[0.01, 0.5, 2.0, 3.0, 10.0, 50.0] {
            assert!((chi2_sf(x, 2.0) - (-x / 2.0).exp()).abs() < 1e-13, "x {x}");
        }
        // Mean of χ²_30 is 30; sf(30, 30) = 0.46565 (table value).
        assert!((chi2_sf(30.0, 30.0) - 0.465_654_7).abs() < 1e-6);
        assert!((ln_gamma(10.0) - (362_880f64).ln()).abs() < 1e-12);
        assert!((ln_gamma(0.5) - PI.sqrt().ln()).abs() < 1e-12);
    }

    #[test]
    fn autocorrelation_and_ljung_box() {
        // Alternating ±1 (n = 100, mean 0): ρ_k = (-1)^k (n-k)/n exactly.
        let r: Vec<f64> = (0..100).map(|i| if i % 2 == 0 { 1.0 } else { -1.0 }).collect();
        let rho = autocorrelation(&r, 3);
        let expect = [1.0, -0.99, 0.98, -0.97];
        for (a, b) in rho.iter().zip(expect) {
            assert!((a - b).abs() < 1e-12);
        }
        // Q by hand for h = 2: n(n+2)(ρ1²/(n-1) + ρ2²/(n-2)).
        let (q, p) = ljung_box(&r, 2);
        let qh = 100.0 * 102.0 * (0.99f64.powi(2) / 99.0 + 0.98f64.powi(2) / 98.0);
        assert!((q - qh).abs() < 1e-9 && p < 1e-10);

        // White noise: Q ~ χ²₁₀. Over 200 records of n = 2000 the mean Q is
        // 10 ± 0.32 (std √20/√200) — assert within 1.0 — and the fraction
        // with p < 0.05 is 5 % ± 1.5 % — assert in [1 %, 10 %].
        let mut g = Rng(4);
        let (mut qs, mut rej) = (0.0, 0);
        for _ in 0..200 {
            let w: Vec<f64> = (0..2000).map(|_| g.normal()).collect();
            let (q, p) = ljung_box(&w, 10);
            qs += q;
            rej += (p < 0.05) as usize;
        }
        assert!((qs / 200.0 - 10.0).abs() < 1.0, "mean Q {}", qs / 200.0);
        assert!((2..=20).contains(&rej), "rejections {rej}");
        // AR(1) with φ = 0.5 is clearly not white.
        let mut x = 0.0;
        let ar: Vec<f64> = (0..2000)
            .map(|_| {
                x = 0.5 * x + g.normal();
                x
            })
            .collect();
        assert!(ljung_box(&ar, 10).1 < 1e-10);
        // ρ_1 of AR(1) ≈ φ = 0.5 within 4/√n.
        assert!((autocorrelation(&ar, 1)[1] - 0.5).abs() < 4.0 / 2000f64.sqrt());
        assert!((white_band(10_000) - 0.0196).abs() < 1e-12);
    }

    /// r_i = 0.8 u_{i-5} + noise: the cross-correlation peaks at lag +5
    /// (residual after input) with ρ = 0.8/√(0.64 + 0.36) = 0.8 (± 3/√n),
    /// while at other lags it stays inside ~2× the white band.
    #[test]
    fn residual_input_cross_correlation() {
        let mut g = Rng(5);
        let n = 5000;
        let u: Vec<f64> = (0..n).map(|_| g.normal()).collect();
        let r: Vec<f64> = (0..n)
            .map(|i| 0.8 * if i >= 5 { u[i - 5] } else { 0.0 } + 0.6 * g.normal())
            .collect();
        let c = cross_correlation(&r, &u, 20);
        assert_eq!(c.len(), 41);
        let (lag, v) = max_abs_cross_correlation(&r, &u, 20);
        assert_eq!(lag, 5);
        assert!((v - 0.8).abs() < 3.0 / (n as f64).sqrt(), "v {v}");
        for (j, &cv) in c.iter().enumerate() {
            if j != 25 {
                assert!(cv.abs() < 2.5 * white_band(n), "lag {} {cv}", j as isize - 20);
            }
        }
        // Sign convention: swapping a and b mirrors the lag.
        assert_eq!(max_abs_cross_correlation(&u, &r, 20).0, -5);
    }

    /// End to end: a pressure with a 2.5 Hz, ζ = 0.08 ringing, measured
    /// = simulated delayed by 30 ms + 2e4 Pa bias while extending (a bias
    /// step much larger than the signal's own variation would pull the lag).
    #[test]
    fn channel_features_combine() {
        let dt = 1e-3;
        let n = 20_000;
        let mut g = Rng(6);
        let v: Vec<f64> = (0..n)
            .map(|i| {
                let t = i as f64 * dt;
                if (2.0..8.0).contains(&t) {
                    0.05
                } else {
                    0.0
                }
            })
            .collect();
        let mut x = vec![0.0; n];
        for i in 1..n {
            x[i] = x[i - 1] + v[i] * dt;
        }
        let ring = damped(n - 8000, dt, 2.5, 0.08, 3e5);
        let sim_at = |t: f64| {
            let i = (t / dt).round().max(0.0) as usize;
            let base = 1e7 + 5e5 * (2.0 * PI * 0.1 * t).sin();
            base + if i >= 8000 && i < n { ring[i - 8000] } else { 0.0 }
        };
        let sim: Vec<f64> = (0..n).map(|i| sim_at(i as f64 * dt)).collect();
        let meas: Vec<f64> = (0..n)
            .map(|i| {
                let t = i as f64 * dt;
                sim_at(t - 0.03) + if v[i] > 0.0 { 2e4 } else { 0.0 } + 1e3 * g.normal()
            })
            .collect();
        let u: Vec<f64> = v.iter().map(|v| v / 0.1).collect();
        let cf = channel_features(&meas, &sim, &u, &v, &x, dt);
        assert!((cf.lag_s - 0.03).abs() < 0.003, "{cf:?}");
        assert!(cf.bias[1].2 == 6000 && cf.bias[0].2 == 14_000);
        // The extending bias shows up (the delay adds ±1.5e4 of slope error).
        assert!((cf.bias[1].1 - 2e4).abs() < 1e4, "{:?}", cf.bias);
        let om = cf.oscillation_measured.expect("measured ringing");
        let os = cf.oscillation_simulated.expect("simulated ringing");
        assert!((om.frequency_hz - 2.5).abs() < 0.05 && (os.frequency_hz - 2.5).abs() < 0.05);
        assert!((os.damping_ratio / 0.08 - 1.0).abs() < 0.2, "{os:?}");
        assert!(cf.ljung_box_p < 1e-6);
        assert!(cf.fit < 1.0 && cf.fit > 0.0 && cf.rmse > 0.0);
        assert_eq!(cf.by_velocity.iter().map(|b| b.count).sum::<usize>(), n);
        assert_eq!(cf.by_level.len(), 5);
        assert_eq!(cf.by_stroke.iter().map(|b| b.count).sum::<usize>(), n);
        assert!(cf.max_input_xcorr.1.abs() > white_band(n));
    }
}
