//! Fitting one candidate: a coarse start scan, bounded Levenberg–Marquardt,
//! and parameter intervals that include autocorrelated residuals and the
//! uncertainty of the initial state.

use super::evaluate::{without_offsets, Evaluator};
use super::DiagnoseOptions;
use engine::identify::fit::{
    confidence_interval, hac_covariance, levenberg_marquardt, Bound, FitOptions, FitResult, ResidualLayout,
    Scale,
};
use rayon::prelude::*;
use std::sync::atomic::{AtomicU64, Ordering};

/// A fitted candidate.
pub struct Fitted {
    /// Fitted values.
    pub values: Vec<f64>,
    /// Sensor offsets (normalised) estimated with the fit.
    pub offsets: Vec<f64>,
    /// 95 % intervals (statistical, initial state and step error).
    pub intervals: Vec<(f64, f64)>,
    /// The model's own step error in each value [its units]: the bias
    /// estimated by step halving, part of `intervals`.
    pub step_error: Vec<f64>,
    /// Estimation cost sum(r^2).
    pub cost_estimation: f64,
    /// Replays spent.
    pub evaluations: usize,
}

/// Sum of squares, infinite for a failed replay.
pub fn sum_sq(r: &Option<Vec<f64>>) -> f64 {
    r.as_ref()
        .map(|r| r.iter().map(|x| x * x).sum())
        .unwrap_or(f64::INFINITY)
}

fn overrides(paths: &[&str], x: &[f64]) -> Vec<(String, f64)> {
    paths
        .iter()
        .map(|p| p.to_string())
        .zip(x.iter().copied())
        .collect()
}

/// Integrated autocorrelation factor 1 + 2 sum rho_k of residuals (k up to
/// the first non-positive rho, at most 200): the variance inflation of a
/// mean over correlated samples, applied to the fitted parameters' covariance.
pub fn correlation_inflation(r: &[f64]) -> f64 {
    let n = r.len();
    if n < 10 {
        return 1.0;
    }
    let m = r.iter().sum::<f64>() / n as f64;
    let var: f64 = r.iter().map(|x| (x - m).powi(2)).sum::<f64>();
    if var <= 0.0 {
        return 1.0;
    }
    let mut f = 1.0;
    for k in 1..200.min(n / 2) {
        let c: f64 = (0..n - k).map(|i| (r[i] - m) * (r[i + k] - m)).sum::<f64>() / var;
        if c <= 0.0 {
            break;
        }
        f += 2.0 * c;
    }
    f
}

/// The fit's standard errors made to hold for the residuals it leaves,
/// which through a rig are never white: what the model cannot reproduce
/// (model-form error, a limit cycle's phase drift) stays as a slow,
/// coherent misfit. Each standard error becomes the larger of the
/// classical `s² (JᵀJ)⁻¹` one and the HAC sandwich's over the scores of
/// all channels at each sample ([`hac_covariance`]: Newey–West with
/// Andrews' bandwidth, lags within each experiment). Before, the whole
/// covariance was scaled by the residuals' integrated autocorrelation
/// ([`correlation_inflation`]), which stops at the first negative lag: an
/// oscillating misfit gave a factor near 1 whatever its coherence, and the
/// channels' common misfit counted once per channel.
fn widen_for_correlated_residuals(res: &mut FitResult, ev: &Evaluator, est: &[usize]) {
    let lengths = ev.record_lengths(est);
    let layout = ResidualLayout {
        channels: ev.channels.len(),
        segments: &lengths,
    };
    // No HAC covariance means no Jacobian or a singular JᵀJ, and then no
    // classical one either: nothing to widen.
    let Some(hac) = hac_covariance(res, layout) else {
        return;
    };
    for (i, se) in res.std_errors.iter_mut().enumerate() {
        let ratio = (hac.std_errors[i] / *se).max(1.0);
        if ratio.is_finite() {
            *se *= ratio;
            if let Some(c) = res.covariance.as_mut() {
                c[i].iter_mut().for_each(|v| *v *= ratio);
                c.iter_mut().for_each(|row| row[i] *= ratio);
            }
        }
    }
}

/// Points per parameter of the start scan (fewer for more parameters, so a
/// scan costs at most ~40 replays). One parameter: 25, a step of 13 % in
/// the payload mass's 1000-20000 kg; with 13 (28 %) the mass planted at
/// 3969 kg in the 1 ms plant stalled at 4775 kg, worse than the nominal on
/// held-out data, and the centre of gravity took its place (issue 11
/// item 5; 25 points find 3991 kg [3960, 4022]).
fn scan_points(n: usize) -> usize {
    match n {
        1 => 25,
        2 => 6,
        _ => 1,
    }
}

/// The start point and a full-factorial grid over the bounds of the
/// parameters `from..` (log-spaced for log scales), the others held at their
/// start values.
fn scan_grid(bounds: &[Bound], start: &[f64], from: usize) -> Vec<Vec<f64>> {
    let scanned = &bounds[from..];
    let k = scan_points(scanned.len());
    let mut grid = vec![start.to_vec()];
    if k < 2 {
        return grid;
    }
    let axes: Vec<Vec<f64>> = scanned
        .iter()
        .map(|b| {
            (0..k)
                .map(|i| {
                    let u = i as f64 / (k - 1) as f64;
                    match b.scale {
                        Scale::Log => b.lo * (b.hi / b.lo).powf(u),
                        Scale::Linear => b.lo + (b.hi - b.lo) * u,
                    }
                })
                .collect()
        })
        .collect();
    for idx in 0..k.pow(scanned.len() as u32) {
        let mut rest = idx;
        let mut p = start.to_vec();
        for (j, a) in axes.iter().enumerate() {
            p[from + j] = a[rest % k];
            rest /= k;
        }
        grid.push(p);
    }
    grid
}

/// The coarse start scan of [`fit`] alone: the best of `start` and the grid
/// over the parameters `scan_from..` on the experiments `est`, as (point,
/// estimation cost sum(r^2), replays spent).
pub fn scan(
    ev: &Evaluator,
    est: &[usize],
    paths: &[&str],
    bounds: &[Bound],
    start: &[f64],
    scan_from: usize,
) -> (Vec<f64>, f64, usize) {
    let grid = scan_grid(bounds, start, scan_from);
    // The least full cost found so far (bits of a non-negative f64, whose
    // order is the numbers' order).
    let best_so_far = AtomicU64::new(f64::INFINITY.to_bits());
    let costs: Vec<f64> = grid
        .par_iter()
        .map(|x| {
            let cost = cost_unless_above(
                ev,
                est,
                &overrides(paths, x),
                f64::from_bits(best_so_far.load(Ordering::Relaxed)),
            );
            best_so_far.fetch_min(cost.to_bits(), Ordering::Relaxed);
            cost
        })
        .collect();
    let best = costs
        .iter()
        .enumerate()
        .min_by(|a, b| a.1.total_cmp(b.1))
        .map(|(k, _)| k)
        .unwrap_or(0);
    (grid[best].clone(), costs[best], grid.len())
}

/// The estimation cost sum(r^2) of `overrides` on the experiments `est`
/// (offsets estimated, as [`Evaluator::residuals`]), or infinity as soon as
/// the experiments replayed so far prove it above `bound`: the cost of a
/// subset of the experiments, its offsets fitted to that subset alone, is
/// at most its share of the whole (the channel mean minimises a sum of
/// squares), which is at most the whole. A scan point that cannot win is
/// not replayed to the end; the winner, and its cost, are those of full
/// replays of every point.
fn cost_unless_above(ev: &Evaluator, est: &[usize], overrides: &[(String, f64)], bound: f64) -> f64 {
    let mut raw = vec![Vec::new(); ev.channels.len()];
    for (k, &i) in est.iter().enumerate() {
        if ev.append_raw_residuals(i, overrides, &mut raw).is_none() {
            return f64::INFINITY;
        }
        if k + 1 < est.len() && sum_sq(&Some(without_offsets(raw.clone(), None).0)) > bound {
            return f64::INFINITY;
        }
    }
    sum_sq(&Some(without_offsets(raw, None).0))
}

/// Fits `paths` (bounds, start values) on the estimation experiments `est`,
/// the sensor offsets estimated with every evaluation. The start scan covers
/// the parameters `scan_from..` (a second cause added to a fitted first one
/// is scanned with the first held at its fit).
pub fn fit(
    ev: &Evaluator,
    est: &[usize],
    paths: &[&str],
    bounds: &[Bound],
    start: &[f64],
    scan_from: usize,
    opts: &DiagnoseOptions,
) -> Fitted {
    let batch = |xs: &[Vec<f64>]| -> Vec<Option<Vec<f64>>> {
        xs.par_iter()
            .map(|x| ev.residuals(est, &overrides(paths, x), None).map(|(r, _)| r))
            .collect()
    };
    // Long records (~1e4 residuals): a tight relative tolerance, else the
    // fit stops ~sqrt(tol m) standard errors short (fit.rs note).
    let fo = FitOptions {
        max_evaluations: opts.max_evaluations,
        tolerance: 1e-6,
        ..FitOptions::default()
    };
    // Oscillating records make the cost multimodal in the parameters that
    // set a frequency (a phase error wraps): scan a coarse grid first and
    // start the local fit from its best point.
    // (Nothing to scan: the fit's first batch evaluates the start itself.)
    let (from_point, scanned) = if scan_from >= paths.len() {
        (start.to_vec(), 0)
    } else {
        let (point, _, spent) = scan(ev, est, paths, bounds, start, scan_from);
        (point, spent)
    };
    let mut res = levenberg_marquardt(&from_point, bounds, &batch, &fo);
    res.evaluations += scanned;
    widen_for_correlated_residuals(&mut res, ev, est);
    let at_solution = ev.residuals(est, &overrides(paths, &res.params), None);
    let offsets = at_solution
        .as_ref()
        .map(|(_, o)| o.clone())
        .unwrap_or_else(|| vec![0.0; ev.channels.len()]);
    let r0 = at_solution.map(|(r, _)| r);
    // What moves the fit besides the noise: the initial state (one
    // standard uncertainty) and the model's own step. The step error is
    // estimated by step halving (Richardson): a first-order scheme
    // (rapier's symplectic Euler, DESIGN.md Numerics) errs at step h by
    // about twice the change from h to h/2, so the bias of the fitted
    // parameters is 2 |dtheta(h -> h/2)|; for a higher order p the factor
    // 1/(2^p - 1) is smaller, so 2 is the conservative choice.
    let shifted = (opts.initial_uncertainty > 0.0).then(|| ev.with_initial_shift(opts.initial_uncertainty));
    let halved = opts.step_error.then(|| ev.with_step_fraction(0.5)).flatten();
    let (has_shift, has_step) = (shifted.is_some(), halved.is_some());
    let perturbed: Vec<Evaluator> = shifted.into_iter().chain(halved).collect();
    // One response per perturbation present, in that order.
    let columns = jacobian_columns(&res);
    let own_jacobian = columns.is_some();
    let mut moved = sensitivity(ev, est, paths, bounds, &res.params, r0, &perturbed, columns).into_iter();
    let mut response = |present: bool| {
        present
            .then(|| moved.next())
            .flatten()
            .unwrap_or_else(|| vec![0.0; paths.len()])
    };
    let sys = response(has_shift);
    let step_error: Vec<f64> = response(has_step).iter().map(|d| 2.0 * d).collect();
    let intervals = (0..paths.len())
        .map(|i| {
            let stat = confidence_interval(&res, i, 1.96);
            let half = 0.5 * (stat.1 - stat.0);
            // Random parts in quadrature; the step error is a bias common
            // to every experiment and fold, added linearly.
            let total = (half * half + (1.96 * sys[i]).powi(2)).sqrt() + step_error[i];
            let mid = res.params[i];
            (
                (mid - total).max(bounds[i].lo).min(stat.0),
                (mid + total).min(bounds[i].hi).max(stat.1),
            )
        })
        .collect();
    Fitted {
        values: res.params.clone(),
        offsets,
        intervals,
        step_error,
        cost_estimation: 2.0 * res.cost,
        evaluations: res.evaluations + if own_jacobian { 0 } else { paths.len() } + 2 + usize::from(has_step),
    }
}

/// The fit's own Jacobian, column by column in parameter units
/// (`∂r/∂p_i = ∂r/∂u_i / (dp_i/du_i)`), or `None` without one.
fn jacobian_columns(res: &FitResult) -> Option<Vec<Vec<f64>>> {
    let jac = res.jacobian.as_ref()?;
    let cols: Vec<Vec<f64>> = res
        .unit_scales()
        .iter()
        .enumerate()
        .map(|(i, dp_du)| jac.column(i).iter().map(|v| v / dp_du).collect())
        .collect();
    cols.iter().flatten().all(|v| v.is_finite()).then_some(cols)
}

/// Change of the fitted parameters [their units] when the replay changes
/// from `ev` to each of `perturbed` (the initial state moved by one
/// standard uncertainty; the step halved): the Gauss–Newton response
/// (J^T J)^-1 J^T (r_perturbed - r0), `r0` the residuals at the solution
/// `theta`. J is the fit's own (`columns`, forward differences over
/// 1e-3 of each parameter's (log-)range, the scale the fit resolved the
/// cost on); without it, forward differences of 1e-4 relative at `theta`
/// (n replays). Then one replay per perturbation, in parallel; infinite
/// where a replay fails.
///
/// Why not the narrow local step: through stick-slip and the valve's dead
/// band the residuals are not smooth in the parameters at 1e-4, and a
/// local slope steeper than the secant shrinks the response. Scheme 2
/// through plant (iii), the dead band planted at 8.66e-2: the 5 ms fit
/// gave 8.778e-2 and the 2.5 ms fit 8.703e-2, a shift of 7.5e-4 that the
/// 1e-4 Jacobian's response put at about 3e-5.
#[allow(clippy::too_many_arguments)] // the fit's parts, each needed once
fn sensitivity(
    ev: &Evaluator,
    est: &[usize],
    paths: &[&str],
    bounds: &[Bound],
    theta: &[f64],
    r0: Option<Vec<f64>>,
    perturbed: &[Evaluator],
    columns: Option<Vec<Vec<f64>>>,
) -> Vec<Vec<f64>> {
    let n = theta.len();
    let unknown = vec![vec![f64::INFINITY; n]; perturbed.len()];
    if perturbed.is_empty() {
        return unknown;
    }
    let cols = match columns {
        Some(c) => Some(c),
        None => local_columns(ev, est, paths, bounds, theta, r0.as_deref()),
    };
    let moved: Vec<Option<Vec<f64>>> = perturbed
        .par_iter()
        .map(|p| p.residuals(est, &overrides(paths, theta), None).map(|(r, _)| r))
        .collect();
    let (Some(r0), Some(cols)) = (r0, cols) else {
        return unknown;
    };
    let dot = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(x, y)| x * y).sum::<f64>();
    let normal: Vec<Vec<f64>> = (0..n)
        .map(|i| (0..n).map(|j| dot(&cols[i], &cols[j])).collect())
        .collect();
    moved
        .into_iter()
        .map(|rs| {
            let Some(rs) = rs else {
                return vec![f64::INFINITY; n];
            };
            let d: Vec<f64> = rs.iter().zip(&r0).map(|(a, b)| a - b).collect();
            let mut a = normal.clone();
            let mut b: Vec<f64> = (0..n).map(|i| dot(&cols[i], &d)).collect();
            solve_small(&mut a, &mut b)
                .map(|x| x.iter().map(|v| v.abs()).collect())
                .unwrap_or_else(|| vec![f64::INFINITY; n])
        })
        .collect()
}

/// Forward differences of the residuals at `theta`, 1e-4 relative (n
/// replays, in parallel), column by column; `None` if one fails.
fn local_columns(
    ev: &Evaluator,
    est: &[usize],
    paths: &[&str],
    bounds: &[Bound],
    theta: &[f64],
    r0: Option<&[f64]>,
) -> Option<Vec<Vec<f64>>> {
    let n = theta.len();
    let steps: Vec<f64> = (0..n)
        .map(|i| {
            let h = 1e-4
                * (bounds[i].hi - bounds[i].lo)
                    .abs()
                    .min(theta[i].abs().max(bounds[i].lo.abs()).max(1e-300));
            if theta[i] + h > bounds[i].hi {
                -h
            } else {
                h
            }
        })
        .collect();
    let mut points: Vec<Vec<f64>> = Vec::with_capacity(n);
    for i in 0..n {
        let mut x = theta.to_vec();
        x[i] += steps[i];
        points.push(x);
    }
    let runs: Vec<Option<Vec<f64>>> = points
        .par_iter()
        .map(|x| ev.residuals(est, &overrides(paths, x), None).map(|(r, _)| r))
        .collect();
    let r0 = r0?;
    runs.into_iter()
        .zip(&steps)
        .map(|(r, h)| r.map(|r| r.iter().zip(r0).map(|(a, b)| (a - b) / h).collect::<Vec<f64>>()))
        .collect()
}

/// Gaussian elimination with partial pivoting for a small dense system.
#[allow(clippy::needless_range_loop)] // index form mirrors the elimination formulas
fn solve_small(a: &mut [Vec<f64>], b: &mut [f64]) -> Option<Vec<f64>> {
    let n = b.len();
    for k in 0..n {
        let p = (k..n).max_by(|&i, &j| a[i][k].abs().total_cmp(&a[j][k].abs()))?;
        if a[p][k] == 0.0 || !a[p][k].is_finite() {
            return None;
        }
        a.swap(k, p);
        b.swap(k, p);
        for i in k + 1..n {
            let m = a[i][k] / a[k][k];
            for j in k..n {
                let akj = a[k][j];
                a[i][j] -= m * akj;
            }
            b[i] -= m * b[k];
        }
    }
    let mut x = vec![0.0; n];
    for k in (0..n).rev() {
        x[k] = (b[k] - (k + 1..n).map(|j| a[k][j] * x[j]).sum::<f64>()) / a[k][k];
    }
    Some(x)
}

/// Half-widths [the parameters' units] of the 95 % interval of the common
/// value from separate fits on each estimation experiment (started at
/// `values`, no scan): t_{k-1} s_b / sqrt(k), s_b the spread of the k
/// per-experiment estimates. Model-form error (an integrator, a
/// formulation the model lacks) biases each experiment's estimate its own
/// way; the statistical interval of the joint fit does not see it, the
/// spread does (issue 11). Zero for fewer than two experiments.
pub fn experiment_spread(
    ev: &Evaluator,
    est: &[usize],
    paths: &[&str],
    bounds: &[Bound],
    values: &[f64],
    opts: &DiagnoseOptions,
) -> Vec<f64> {
    use statrs::distribution::{ContinuousCDF, StudentsT};
    let k = est.len();
    if k < 2 {
        return vec![0.0; paths.len()];
    }
    let fits: Vec<Vec<f64>> = est
        .par_iter()
        .map(|&i| fit(ev, &[i], paths, bounds, values, paths.len(), opts).values)
        .collect();
    let t = StudentsT::new(0.0, 1.0, (k - 1) as f64)
        .map(|d| d.inverse_cdf(0.975))
        .unwrap_or(f64::INFINITY);
    (0..paths.len())
        .map(|j| {
            let mean = fits.iter().map(|f| f[j]).sum::<f64>() / k as f64;
            let var = fits.iter().map(|f| (f[j] - mean).powi(2)).sum::<f64>() / (k - 1) as f64;
            t * (var / k as f64).sqrt()
        })
        .collect()
}
