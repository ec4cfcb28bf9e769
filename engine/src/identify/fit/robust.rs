//! The covariance of fitted parameters when the residuals are correlated in
//! time: heteroscedasticity and autocorrelation consistent (HAC), Newey and
//! West (1987, "A simple, positive semi-definite, heteroskedasticity and
//! autocorrelation consistent covariance matrix", Econometrica 55:703), with
//! Andrews' (1991, "Heteroskedasticity and autocorrelation consistent
//! covariance matrix estimation", Econometrica 59:817) automatic bandwidth.
//!
//! `s² (JᵀJ)⁻¹` holds when the residuals at the solution are white noise.
//! A fit against a rig never leaves white noise: what the model cannot
//! reproduce (model-form error) stays in the residual as a slow, coherent
//! signal, and it moves the fitted parameters as much as the noise would
//! if the noise were that signal. The sandwich
//!
//! `C_u = (JᵀJ)⁻¹ S (JᵀJ)⁻¹ · m / (m − n)`,
//! `S = Σ_{|l| ≤ L} w_l Σ_t g_t g_{t+l}ᵀ`, `w_l = 1 − |l| / (L + 1)` (Bartlett),
//!
//! over the scores `g_t = Σ_c J_{c,t}ᵀ r_{c,t}` (every channel `c` at sample
//! time `t`, so channels sharing one misfit count as one), is the variance
//! of the estimate under residuals with the residual's own autocovariance.
//! With white residuals `S → s² JᵀJ` and it equals the classical one.

use super::normal_equations::in_parameter_units;
use super::FitResult;
use nalgebra::DMatrix;

/// How the residual vector is laid out: `channels` blocks one after the
/// other, each the concatenation of the same `segments` (records, e.g.
/// experiments), each segment contiguous in time at one sample per entry.
#[derive(Clone, Copy, Debug)]
pub struct ResidualLayout<'a> {
    /// Number of channel blocks.
    pub channels: usize,
    /// Samples of each record, in order; lags never cross a record.
    pub segments: &'a [usize],
}

/// A HAC covariance (parameter units) and the bandwidth it used.
#[derive(Clone, Debug)]
pub struct RobustCovariance {
    /// Covariance in parameter units.
    pub covariance: Vec<Vec<f64>>,
    /// `sqrt(diag(covariance))`.
    pub std_errors: Vec<f64>,
    /// Bartlett truncation lag `L`, in samples.
    pub bandwidth: usize,
}

/// Largest |ρ| of the AR(1) fits of the bandwidth rule; a score closer to a
/// random walk gives the cap below instead.
const MAX_AR1: f64 = 0.99;
/// The bandwidth is at most this fraction of the shortest record: the
/// estimate of `S` needs a few independent stretches of each record. An
/// assumption; Andrews' rule (AR(1) plug-in) gives more for a score as
/// slow as a limit cycle's phase drift.
const MAX_BANDWIDTH_SHARE: f64 = 0.25;

/// The HAC covariance of `res` (see the module documentation), `None` if
/// the fit has no Jacobian, the layout does not match its residuals, or
/// `JᵀJ` is singular.
pub fn hac_covariance(res: &FitResult, layout: ResidualLayout) -> Option<RobustCovariance> {
    let jac = res.jacobian.as_ref()?;
    let (m, n) = jac.shape();
    let samples: usize = layout.segments.iter().sum();
    if n == 0 || samples == 0 || m != layout.channels * samples || res.residuals.len() != m || m <= n {
        return None;
    }
    let scores = scores(jac, &res.residuals, layout.channels, samples);
    let bandwidth = andrews_bandwidth(&scores, layout.segments);
    let s = long_run_covariance(&scores, layout.segments, bandwidth);
    let a_inv = jac.tr_mul(jac).cholesky()?.inverse();
    let c_u = &a_inv * s * &a_inv * (m as f64 / (m - n) as f64);
    let covariance = in_parameter_units(&c_u, &res.unit_scales())?;
    let std_errors = (0..n).map(|i| covariance[i][i].sqrt()).collect();
    Some(RobustCovariance {
        covariance,
        std_errors,
        bandwidth,
    })
}

/// `g_t = Σ_c J_{c,t}ᵀ r_{c,t}`: one n-vector per sample time.
fn scores(jac: &DMatrix<f64>, r: &[f64], channels: usize, samples: usize) -> Vec<Vec<f64>> {
    let n = jac.ncols();
    (0..samples)
        .map(|t| {
            (0..n)
                .map(|a| {
                    (0..channels)
                        .map(|c| jac[(c * samples + t, a)] * r[c * samples + t])
                        .sum()
                })
                .collect()
        })
        .collect()
}

/// The records' index ranges in the score series.
fn records(segments: &[usize]) -> impl Iterator<Item = std::ops::Range<usize>> + '_ {
    segments.iter().scan(0, |start, &len| {
        let range = *start..*start + len;
        *start += len;
        Some(range)
    })
}

/// Andrews (1991) eq. 6.4 with the AR(1) plug-in of his section 6 for the
/// Bartlett kernel: `S_T = 1.1447 (α̂(1) T)^{1/3}`,
/// `α̂(1) = Σ_a 4ρ_a²σ_a⁴ / ((1−ρ_a)⁶(1+ρ_a)²) / Σ_a σ_a⁴ / (1−ρ_a)⁴`,
/// each score component an AR(1) with coefficient `ρ_a` and innovation
/// variance `σ_a²`, fitted within the records; capped (see
/// [`MAX_BANDWIDTH_SHARE`]).
#[allow(clippy::needless_range_loop)] // component a of every score, as in the formula
fn andrews_bandwidth(g: &[Vec<f64>], segments: &[usize]) -> usize {
    let n = g.first().map_or(0, Vec::len);
    let (mut num, mut den) = (0.0, 0.0);
    for a in 0..n {
        let (mut lagged, mut cross) = (0.0, 0.0);
        for range in records(segments) {
            for t in range.start + 1..range.end {
                lagged += g[t - 1][a] * g[t - 1][a];
                cross += g[t][a] * g[t - 1][a];
            }
        }
        if lagged <= 0.0 {
            continue;
        }
        let rho = (cross / lagged).clamp(-MAX_AR1, MAX_AR1);
        let mut innovation = 0.0;
        let mut count = 0usize;
        for range in records(segments) {
            for t in range.start + 1..range.end {
                innovation += (g[t][a] - rho * g[t - 1][a]).powi(2);
                count += 1;
            }
        }
        let s4 = (innovation / count.max(1) as f64).powi(2);
        num += 4.0 * rho * rho * s4 / ((1.0 - rho).powi(6) * (1.0 + rho).powi(2));
        den += s4 / (1.0 - rho).powi(4);
    }
    let total: usize = segments.iter().sum();
    let shortest = segments.iter().copied().filter(|&l| l > 0).min().unwrap_or(0);
    let cap = (MAX_BANDWIDTH_SHARE * shortest as f64).floor();
    let rule = if den > 0.0 {
        1.1447 * (num / den * total as f64).cbrt()
    } else {
        0.0
    };
    rule.min(cap).max(0.0).floor() as usize
}

/// `S = Σ_records Σ_{|l| ≤ L} (1 − |l|/(L+1)) Σ_t g_t g_{t+l}ᵀ`.
fn long_run_covariance(g: &[Vec<f64>], segments: &[usize], bandwidth: usize) -> DMatrix<f64> {
    let n = g.first().map_or(0, Vec::len);
    let mut s = DMatrix::zeros(n, n);
    for range in records(segments) {
        for lag in 0..=bandwidth.min(range.len().saturating_sub(1)) {
            let w = 1.0 - lag as f64 / (bandwidth + 1) as f64;
            let mut gamma = DMatrix::zeros(n, n);
            for t in range.start..range.end - lag {
                for a in 0..n {
                    for b in 0..n {
                        gamma[(a, b)] += g[t + lag][a] * g[t][b];
                    }
                }
            }
            if lag == 0 {
                s += gamma;
            } else {
                s += (&gamma + gamma.transpose()) * w;
            }
        }
    }
    s
}
