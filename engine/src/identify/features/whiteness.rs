//! Whiteness and correlation of residuals: autocorrelation, Ljung–Box with
//! its chi-square tail, cross-correlation with an input.

use super::*;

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

/// ln Γ(x) for x > 0 (statrs).
pub use statrs::function::gamma::ln_gamma;

/// Chi-square survival function P(χ²_k > x) = Q(k/2, x/2), Q the
/// regularised upper incomplete gamma function (statrs); 1 for x <= 0, 0
/// for x = inf, NaN for NaN or k <= 0.
pub fn chi2_sf(x: f64, k: f64) -> f64 {
    if x.is_nan() || k.is_nan() || k <= 0.0 || k.is_infinite() {
        return f64::NAN;
    }
    if x <= 0.0 {
        return 1.0;
    }
    if x.is_infinite() {
        return 0.0;
    }
    statrs::function::gamma::checked_gamma_ur(0.5 * k, 0.5 * x).unwrap_or(f64::NAN)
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
