//! The dominant oscillation of a signal: spectral peak, and damping from the
//! envelope decay (log decrement) or the half-power bandwidth.

use super::*;
use crate::identify::spectrum::{
    gaussian_analytic, highpass_detrend, parabolic_vertex, tukey, windowed_amplitude_spectrum,
};
use std::f64::consts::PI;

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
