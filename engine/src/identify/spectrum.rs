//! Spectral primitives for residual analysis: an FFT (rustfft), detrending,
//! Hann amplitude spectra, parabolic peak refinement, a Gaussian band-pass
//! analytic signal (envelope) and FFT-based lagged cross sums.
//!
//! Everything works on uniformly sampled slices (spacing `dt` [s]); outputs
//! are in the units of the input unless stated. Cost is O(n log n).

use std::f64::consts::PI;

/// In-place complex FFT of (`re`, `im`), any length (rustfft: mixed radix,
/// Bluestein for large primes; issue 11 item 8 replaced our radix-2 code).
///
/// Forward: X_k = Σ_t x_t e^{-2πi kt/N}; inverse (`inverse = true`) uses
/// e^{+2πi kt/N} and divides by N, so forward then inverse is the identity.
/// Plans are cached per thread and length, so repeated calls of one length
/// (a diagnosis's residual spectra) plan once.
///
/// # Panics
/// If the slices differ in length.
pub fn fft(re: &mut [f64], im: &mut [f64], inverse: bool) {
    use rustfft::num_complex::Complex;
    let n = re.len();
    assert_eq!(n, im.len(), "fft: re and im differ in length");
    if n <= 1 {
        return;
    }
    thread_local! {
        static PLANNER: std::cell::RefCell<rustfft::FftPlanner<f64>> =
            std::cell::RefCell::new(rustfft::FftPlanner::new());
    }
    let plan = PLANNER.with(|p| {
        let mut p = p.borrow_mut();
        if inverse {
            p.plan_fft_inverse(n)
        } else {
            p.plan_fft_forward(n)
        }
    });
    let mut buf: Vec<Complex<f64>> = re
        .iter()
        .zip(im.iter())
        .map(|(&a, &b)| Complex::new(a, b))
        .collect();
    plan.process(&mut buf);
    let s = if inverse { 1.0 / n as f64 } else { 1.0 };
    for ((r, i), z) in re.iter_mut().zip(im.iter_mut()).zip(&buf) {
        *r = z.re * s;
        *i = z.im * s;
    }
}

/// `y` minus its least-squares straight line (in sample index) [units of y].
pub fn detrend_linear(y: &[f64]) -> Vec<f64> {
    let n = y.len();
    if n < 2 {
        return vec![0.0; n];
    }
    let nf = n as f64;
    let tm = 0.5 * (nf - 1.0);
    let ym = y.iter().sum::<f64>() / nf;
    let (mut sty, mut stt) = (0.0, 0.0);
    for (i, &v) in y.iter().enumerate() {
        let t = i as f64 - tm;
        sty += t * (v - ym);
        stt += t * t;
    }
    let slope = sty / stt;
    y.iter()
        .enumerate()
        .map(|(i, &v)| v - ym - slope * (i as f64 - tm))
        .collect()
}

/// Centred moving average of odd length `2h+1` of the odd-reflection padded
/// signal `x` (pad `h` on each side already included), returning `len - 2h`
/// samples.
fn centred_mean(x: &[f64], h: usize) -> Vec<f64> {
    let w = 2 * h + 1;
    let mut out = Vec::with_capacity(x.len() + 1 - w);
    let mut s: f64 = x[..w].iter().sum();
    out.push(s / w as f64);
    for i in w..x.len() {
        s += x[i] - x[i - w];
        out.push(s / w as f64);
    }
    out
}

/// High-pass detrend: `y` minus a centred triangular moving average (two
/// passes of a box of `window` samples, made odd), with odd reflection at
/// the ends so a straight line is removed exactly (no end transients).
///
/// Frequency response of the removal: 1 - sinc²(f·window·dt), i.e. 0 at DC,
/// exactly 1 at f = 1/(window·dt) and within [0, 1] everywhere (no
/// overshoot, unlike a single box which peaks at 1.22 near 1.43/(window·dt)).
/// A linear detrend is applied first. If the record is shorter than
/// `2·window` only the linear detrend is applied.
pub fn highpass_detrend(y: &[f64], window: usize) -> Vec<f64> {
    let lin = detrend_linear(y);
    let n = lin.len();
    let h = window / 2;
    if h == 0 || n < 2 * (2 * h + 1) {
        return lin;
    }
    let pad = 2 * h; // two passes each consume h per side
    let mut x = Vec::with_capacity(n + 2 * pad);
    x.extend((1..=pad).rev().map(|k| 2.0 * lin[0] - lin[k]));
    x.extend_from_slice(&lin);
    x.extend((1..=pad).map(|k| 2.0 * lin[n - 1] - lin[n - 1 - k]));
    let m1 = centred_mean(&x, h);
    let m2 = centred_mean(&m1, h);
    lin.iter().zip(&m2).map(|(a, b)| a - b).collect()
}

/// Symmetric Hann window of length `n`: w_i = 0.5 - 0.5 cos(2πi/(n-1)).
pub fn hann(n: usize) -> Vec<f64> {
    if n < 2 {
        return vec![1.0; n];
    }
    (0..n)
        .map(|i| 0.5 - 0.5 * (2.0 * PI * i as f64 / (n - 1) as f64).cos())
        .collect()
}

/// One-sided amplitude spectrum on the bins k·df, k = 0..=N/2.
#[derive(Clone, Debug)]
pub struct Spectrum {
    /// Bin spacing [Hz] (after zero padding).
    pub df: f64,
    /// Amplitude [units of y]: a stationary sine of amplitude A centred on a
    /// bin reads A (Hann coherent gain removed).
    pub amplitude: Vec<f64>,
}

/// Smallest power of two ≥ `n` (≥ 1).
pub fn next_pow2(n: usize) -> usize {
    n.max(1).next_power_of_two()
}

/// Hann-windowed amplitude spectrum of `y` sampled at `dt` [s], zero padded
/// to at least `pad_factor`·n points (power of two) for a fine frequency
/// grid. The caller detrends first. Cost O(N log N).
pub fn hann_amplitude_spectrum(y: &[f64], dt: f64, pad_factor: usize) -> Spectrum {
    windowed_amplitude_spectrum(y, &hann(y.len()), dt, pad_factor)
}

/// Tukey (tapered cosine) window of length `n`: flat 1 in the middle,
/// half-cosine tapers over `alpha`/2 of the length at each end (`alpha` = 0
/// rectangular, 1 Hann). Keeps transients near the record ends visible
/// while still suppressing the end discontinuity.
pub fn tukey(n: usize, alpha: f64) -> Vec<f64> {
    if n < 2 || alpha <= 0.0 {
        return vec![1.0; n];
    }
    let m = (n - 1) as f64;
    let taper = 0.5 * alpha.min(1.0) * m;
    (0..n)
        .map(|i| {
            let d = (i as f64).min(m - i as f64);
            if d >= taper {
                1.0
            } else {
                0.5 - 0.5 * (PI * d / taper).cos()
            }
        })
        .collect()
}

/// Amplitude spectrum of `y` (sampled at `dt` [s]) multiplied by window `w`
/// (same length), zero padded to ≥ `pad_factor`·n points (power of two).
/// Scaled by the coherent gain Σw, so a sine of amplitude A on a bin
/// reads A. Cost O(N log N).
///
/// # Panics
/// If `w` and `y` differ in length.
pub fn windowed_amplitude_spectrum(y: &[f64], w: &[f64], dt: f64, pad_factor: usize) -> Spectrum {
    let n = y.len();
    assert_eq!(n, w.len(), "window length");
    let nn = next_pow2((pad_factor.max(1) * n).max(16));
    let gain: f64 = w.iter().sum::<f64>().max(f64::MIN_POSITIVE);
    let mut re = vec![0.0; nn];
    let mut im = vec![0.0; nn];
    for ((r, &v), &wi) in re.iter_mut().zip(y).zip(w) {
        *r = v * wi;
    }
    fft(&mut re, &mut im, false);
    let amplitude = (0..=nn / 2)
        .map(|k| {
            let s = if k == 0 || k == nn / 2 { 1.0 } else { 2.0 };
            s * re[k].hypot(im[k]) / gain
        })
        .collect();
    Spectrum {
        df: 1.0 / (nn as f64 * dt),
        amplitude,
    }
}

/// Parabola through (-1, a), (0, b), (1, c): returns (offset δ of the
/// vertex in samples, clamped to [-0.5, 0.5], vertex value). Returns (0, b)
/// if the three points are not concave.
pub fn parabolic_vertex(a: f64, b: f64, c: f64) -> (f64, f64) {
    let den = a - 2.0 * b + c;
    if den.is_nan() || den >= 0.0 {
        return (0.0, b);
    }
    let d = (0.5 * (a - c) / den).clamp(-0.5, 0.5);
    (d, b - 0.25 * (a - c) * d)
}

/// Analytic band-pass signal of `y` around `f0` [Hz]: the spectrum is
/// multiplied by 2·exp(-(f-f0)²/(2 s²)) for f > 0 (s = `sigma_hz`) and zeroed
/// for f < 0; |z| is the envelope of the band component [units of y].
///
/// Time-domain kernel: a Gaussian of standard deviation 1/(2π s) [s]
/// modulated at f0, so the first and last ~3/(2π s) seconds feel the record
/// ends. Zero padding to ≥ n + 8/(2π s dt) samples makes the convolution
/// linear (no wrap-around). Returns (re, im, noise_gain) where noise_gain =
/// E|z|²/σ² for white input noise of variance σ² (interior samples).
pub fn gaussian_analytic(y: &[f64], dt: f64, f0: f64, sigma_hz: f64) -> (Vec<f64>, Vec<f64>, f64) {
    let n = y.len();
    let kernel = (8.0 / (2.0 * PI * sigma_hz * dt)).ceil() as usize;
    let nn = next_pow2((n + kernel).max(2 * n).max(16));
    let mut re = vec![0.0; nn];
    let mut im = vec![0.0; nn];
    re[..n].copy_from_slice(y);
    fft(&mut re, &mut im, false);
    let df = 1.0 / (nn as f64 * dt);
    let mut h2 = 0.0;
    for k in 0..nn {
        let h = if k == 0 || k > nn / 2 {
            0.0
        } else {
            let f = k as f64 * df;
            let g = (-(f - f0).powi(2) / (2.0 * sigma_hz * sigma_hz)).exp();
            if k == nn / 2 {
                g
            } else {
                2.0 * g
            }
        };
        re[k] *= h;
        im[k] *= h;
        h2 += h * h;
    }
    fft(&mut re, &mut im, true);
    re.truncate(n);
    im.truncate(n);
    (re, im, h2 / nn as f64)
}

/// Lagged cross sums S(k) = Σ_i a[i+k]·b[i] over the overlap, for
/// k = -max_lag..=max_lag (index k + max_lag), via zero-padded FFT
/// (O(N log N), N ≥ len + max_lag so no wrap-around). `max_lag` is clamped
/// to len - 1 (the returned length is still 2·max_lag + 1; lags beyond the
/// record are 0). Slices of unequal length use the common prefix.
pub fn cross_sums(a: &[f64], b: &[f64], max_lag: usize) -> Vec<f64> {
    let n = a.len().min(b.len());
    let mut out = vec![0.0; 2 * max_lag + 1];
    if n == 0 {
        return out;
    }
    let kmax = max_lag.min(n - 1);
    let nn = next_pow2(n + kmax + 1);
    let mut ar = vec![0.0; nn];
    let mut ai = vec![0.0; nn];
    let mut br = vec![0.0; nn];
    let mut bi = vec![0.0; nn];
    ar[..n].copy_from_slice(&a[..n]);
    br[..n].copy_from_slice(&b[..n]);
    fft(&mut ar, &mut ai, false);
    fft(&mut br, &mut bi, false);
    // C = A · conj(B)
    for k in 0..nn {
        let (x, y) = (ar[k], ai[k]);
        let (u, v) = (br[k], -bi[k]);
        ar[k] = x * u - y * v;
        ai[k] = x * v + y * u;
    }
    fft(&mut ar, &mut ai, true);
    for k in 0..=kmax {
        out[max_lag + k] = ar[k];
        if k > 0 {
            out[max_lag - k] = ar[nn - k];
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn lcg(seed: &mut u64) -> f64 {
        *seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((*seed >> 11) as f64) / ((1u64 << 53) as f64) - 0.5
    }

    /// FFT against the O(n²) DFT definition, for a power of two, an even
    /// composite, a prime (Bluestein) and a record length of 1000; round-off
    /// only (1e-12 relative to the sum of |x|, which bounds each X_k).
    #[test]
    fn fft_matches_naive_dft_and_inverts_for_any_length() {
        let mut s = 7;
        for n in [64, 100, 97, 1000] {
            let x: Vec<f64> = (0..n).map(|_| lcg(&mut s)).collect();
            let y: Vec<f64> = (0..n).map(|_| lcg(&mut s)).collect();
            let scale: f64 = x.iter().chain(&y).map(|v| v.abs()).sum();
            let (mut re, mut im) = (x.clone(), y.clone());
            fft(&mut re, &mut im, false);
            for k in 0..n {
                let (mut sr, mut si) = (0.0, 0.0);
                for t in 0..n {
                    let a = -2.0 * PI * ((k * t) % n) as f64 / n as f64;
                    sr += x[t] * a.cos() - y[t] * a.sin();
                    si += x[t] * a.sin() + y[t] * a.cos();
                }
                assert!(
                    (re[k] - sr).abs() < 1e-12 * scale && (im[k] - si).abs() < 1e-12 * scale,
                    "n {n}, bin {k}: {} {} against {sr} {si}",
                    re[k],
                    im[k]
                );
            }
            fft(&mut re, &mut im, true);
            for t in 0..n {
                assert!(
                    (re[t] - x[t]).abs() < 1e-13 && (im[t] - y[t]).abs() < 1e-13,
                    "n {n}, sample {t}"
                );
            }
        }
    }

    /// A straight line is removed exactly (odd reflection keeps it linear);
    /// a sine at 1/(window dt) passes with gain 1 - sinc²(1) = 1 (within the
    /// 1 % ripple of an odd window length 101 ≈ 100).
    #[test]
    fn highpass_detrend_removes_line_keeps_band() {
        let line: Vec<f64> = (0..1000).map(|i| 3.0 + 0.01 * i as f64).collect();
        assert!(highpass_detrend(&line, 100).iter().all(|v| v.abs() < 1e-9));
        let dt = 0.01;
        let f = 1.0 / (101.0 * dt);
        let y: Vec<f64> = (0..5000).map(|i| (2.0 * PI * f * i as f64 * dt).sin()).collect();
        let hp = highpass_detrend(&y, 101);
        let amp = hp[1000..4000].iter().fold(0.0f64, |m, v| m.max(v.abs()));
        assert!((amp - 1.0).abs() < 0.01, "amp {amp}");
    }

    /// Sine of amplitude 2.5 at 7.3 Hz: parabolic refinement of the log
    /// spectrum gives frequency within 0.2 % and amplitude within 1 %.
    #[test]
    fn hann_spectrum_peak_amplitude() {
        let dt = 1e-3;
        let y: Vec<f64> = (0..4000)
            .map(|i| 2.5 * (2.0 * PI * 7.3 * i as f64 * dt + 0.3).sin())
            .collect();
        let sp = hann_amplitude_spectrum(&y, dt, 4);
        let k = (1..sp.amplitude.len() - 1)
            .max_by(|&a, &b| sp.amplitude[a].total_cmp(&sp.amplitude[b]))
            .unwrap();
        let l = |i: usize| sp.amplitude[i].ln();
        let (d, v) = parabolic_vertex(l(k - 1), l(k), l(k + 1));
        let f = (k as f64 + d) * sp.df;
        assert!((f - 7.3).abs() < 0.002 * 7.3, "f {f}");
        assert!((v.exp() - 2.5).abs() < 0.025, "A {}", v.exp());
    }

    /// Envelope of a stationary sine at the band centre equals its
    /// amplitude in the interior (gain exactly 1 at f0); noise gain equals
    /// 4·s·√π·dt (continuous-frequency integral of |2G|²) within 1 %.
    #[test]
    fn gaussian_envelope_of_sine() {
        let dt = 1e-3;
        let y: Vec<f64> = (0..6000)
            .map(|i| 1.7 * (2.0 * PI * 4.0 * i as f64 * dt).cos())
            .collect();
        let (re, im, g) = gaussian_analytic(&y, dt, 4.0, 0.8);
        for i in 1000..5000 {
            assert!((re[i].hypot(im[i]) - 1.7).abs() < 1e-3);
        }
        let expect = 4.0 * 0.8 * PI.sqrt() * dt;
        assert!((g / expect - 1.0).abs() < 0.01, "g {g} vs {expect}");
    }

    /// FFT cross sums equal the direct sums (round-off 1e-10).
    #[test]
    fn cross_sums_match_direct() {
        let mut s = 3;
        let a: Vec<f64> = (0..300).map(|_| lcg(&mut s)).collect();
        let b: Vec<f64> = (0..300).map(|_| lcg(&mut s)).collect();
        let c = cross_sums(&a, &b, 20);
        for k in -20isize..=20 {
            let mut d = 0.0;
            for i in 0..300isize {
                let j = i + k;
                if (0..300).contains(&j) {
                    d += a[j as usize] * b[i as usize];
                }
            }
            assert!((c[(k + 20) as usize] - d).abs() < 1e-10);
        }
    }
}
