//! Bounded nonlinear least squares for parameter identification.
//!
//! Every residual evaluation is a full simulation (tens of milliseconds), so
//! the fitter is built to use as few evaluations as possible and to hand the
//! caller *batches* of parameter vectors that it can run in parallel.
//!
//! # Method
//!
//! * **Transform.** Each parameter `p_i` with bound `[lo, hi]` is mapped to a
//!   normalised coordinate `u_i ∈ [0, 1]`:
//!   `Scale::Linear`: `u = (p - lo) / (hi - lo)`;
//!   `Scale::Log` (requires `lo > 0`): `u = ln(p / lo) / ln(hi / lo)`.
//!   All parameters are therefore O(1) and equally scaled, whatever decades
//!   they span, and the finite-difference step `fd_step` is a fraction of the
//!   (log-)range: `Linear` → `fd_step·(hi-lo)`, `Log` → a relative step of
//!   `fd_step·ln(hi/lo)`.
//! * **Bounds: projected Levenberg–Marquardt with an active set.** The box
//!   `[0, 1]^n` is handled by projection: a parameter sitting on a bound whose
//!   gradient points out of the box is frozen for that step, the damped
//!   normal equations are solved for the free parameters only, and the trial
//!   point is clamped onto the box. The gain ratio uses the reduction
//!   predicted for the *projected* step, so a step spoilt by the projection
//!   is rejected like any other bad step. A solution on a bound is returned
//!   exactly on it (no NaN, no clipping artefacts).
//! * **Jacobian.** Forward differences; the `n` perturbed points are sent in
//!   ONE batch (the very first batch also carries the starting point, so it
//!   has `n + 1` entries). Near the upper bound the perturbation goes
//!   downward. If a perturbed evaluation fails, the opposite direction is
//!   tried (second batch, failed columns only); a column that fails both ways
//!   is set to zero (that parameter is frozen at this iterate).
//! * **Damping.** `(JᵀJ + λ·D) δ = −Jᵀr` with Moré's scaling `D = diag(JᵀJ)`
//!   (running maximum over the iterations), starting at
//!   `λ = initial_lambda`, updated with Nielsen's rule (accept: `λ ·=
//!   max(1/3, 1 − (2ρ − 1)³)`, reject: `λ ·= ν, ν ·= 2`, repeated without
//!   an evaluation until the trial step is at most half the rejected one).
//!   On rejection only the single trial point is evaluated; the Jacobian is
//!   not recomputed.
//! * **Failed evaluations** (`None`, non-finite entries, or a residual vector
//!   of a different length) count as infinite cost: the trial is rejected.
//! * **Stopping.** (a) `max_evaluations` reached (never exceeded; counts every
//!   parameter vector handed to the caller), (b) an accepted step decreased
//!   the cost by less than `tolerance` (relative), (c) the undamped
//!   Gauss–Newton model predicts a relative decrease below `tolerance`
//!   (checked before spending an evaluation; after a rejected trial, the
//!   same for the damped step), (d) the step is below `1e-9`
//!   of the bound range, (e) the cost is zero to machine precision, (f) every
//!   parameter sits on a bound with the gradient pointing outward.
//!   (b)–(f) report `converged = true`.
//!
//!   Note: a relative cost tolerance `tol` leaves a parameter error of roughly
//!   `sqrt(tol · m)` standard errors for `m` residuals; for long records
//!   (m ≳ 10⁴) use a smaller tolerance.
//! * **Covariance.** `s² (JᵀJ)⁻¹`, `s² = 2·cost/(m − n)`, computed from the
//!   most recent Jacobian in `u`, mapped to parameter units by the chain rule
//!   `C_p = T C_u T`, `T = diag(dp/du)`. `None` if `m ≤ n` or `JᵀJ` is
//!   singular (std errors are then NaN). With a parameter on an active bound
//!   the covariance is the local linearisation and should be read with care.
//!   For residuals correlated in time (model-form error), [`hac_covariance`]
//!   gives the sandwich estimate (`robust`).
//!
//! [`golden_section`] is a derivative-free alternative for 1-parameter fits.

use evaluator::{cost_of, jacobian, Evaluator};
use nalgebra::{DMatrix, DVector};
use normal_equations::{covariance, solve_free};

mod bounds;
mod evaluator;
mod golden;
mod normal_equations;
mod robust;
pub use bounds::{Bound, Scale};
pub use golden::golden_section;
pub use robust::{hac_covariance, ResidualLayout, RobustCovariance};

#[derive(Clone, Debug)]
pub struct FitOptions {
    /// Maximum number of residual evaluations (parameter vectors), default 60.
    pub max_evaluations: usize,
    /// Relative cost decrease below which the fit is converged, default 1e-4.
    pub tolerance: f64,
    /// Initial LM damping (relative to diag(JᵀJ)), default 1e-2.
    pub initial_lambda: f64,
    /// Forward-difference step in the normalised space (fraction of the
    /// range, or of the log-range for `Log`), default 1e-3.
    pub fd_step: f64,
}

impl Default for FitOptions {
    fn default() -> Self {
        FitOptions {
            max_evaluations: 60,
            tolerance: 1e-4,
            initial_lambda: 1e-2,
            fd_step: 1e-3,
        }
    }
}

#[derive(Clone, Debug)]
pub struct FitResult {
    pub params: Vec<f64>,
    /// `0.5 · Σ r²` at `params` (infinite if no evaluation succeeded).
    pub cost: f64,
    pub residuals: Vec<f64>,
    /// Covariance in parameter units (`None` if not estimable).
    pub covariance: Option<Vec<Vec<f64>>>,
    /// `sqrt(diag(covariance))`, NaN when the covariance is `None`.
    pub std_errors: Vec<f64>,
    /// The most recent Jacobian `∂r/∂u` in the normalised coordinates `u`
    /// (the covariance's; `None` if none was computed), for
    /// [`hac_covariance`].
    pub jacobian: Option<DMatrix<f64>>,
    /// Number of parameter vectors evaluated (sum of batch sizes).
    pub evaluations: usize,
    pub converged: bool,
    pub message: String,
    /// The bounds used (for [`confidence_interval`]).
    pub bounds: Vec<Bound>,
    /// Whether each parameter ended exactly on one of its bounds.
    pub at_bound: Vec<bool>,
}

impl FitResult {
    /// `dp_i/du_i` at the fitted parameters: the factor from the
    /// normalised coordinates (those of [`FitResult::jacobian`]) to
    /// parameter units.
    pub fn unit_scales(&self) -> Vec<f64> {
        self.bounds
            .iter()
            .zip(&self.params)
            .map(|(b, &p)| b.dp_du(b.to_unit(p)))
            .collect()
    }
}

/// `param[i] ± z·se[i]`, clipped to the bounds. With no standard error
/// available the whole bound interval is returned.
pub fn confidence_interval(result: &FitResult, i: usize, z: f64) -> (f64, f64) {
    let p = result.params[i];
    let se = result.std_errors.get(i).copied().unwrap_or(f64::NAN);
    let (lo, hi) = match result.bounds.get(i) {
        Some(b) => (b.lo, b.hi),
        None => (f64::NEG_INFINITY, f64::INFINITY),
    };
    if !se.is_finite() || !p.is_finite() {
        return (lo, hi);
    }
    let d = z.abs() * se;
    ((p - d).clamp(lo, hi), (p + d).clamp(lo, hi))
}

/// Multiplies the covariance by `factor` and the standard errors by
/// `sqrt(factor)` (e.g. to account for autocorrelated residuals).
pub fn inflate(result: &mut FitResult, factor: f64) {
    if let Some(c) = result.covariance.as_mut() {
        for row in c.iter_mut() {
            for v in row.iter_mut() {
                *v *= factor;
            }
        }
    }
    let s = factor.sqrt();
    for se in result.std_errors.iter_mut() {
        *se *= s;
    }
}

/// Step tolerance in the normalised space (fraction of the bound range).
const STEP_TOL: f64 = 1e-9;
/// Consecutive rejections that cost no evaluation before giving up.
const MAX_FREE_REJECTIONS: usize = 60;
/// Largest ratio of a trial step's length to that of the trial rejected
/// before it. Nielsen's update raises λ by ν = 2, 4, 8, ... per rejection;
/// after a run of accepted steps λ may be 1e-9, and the first few raises
/// then leave the step unchanged to ten digits: evaluations of the same
/// point (the diagnosis saw 7 in a row). Halving the step per evaluation
/// is the trust-region rule (Moré 1978, "The Levenberg–Marquardt
/// algorithm: implementation and theory", the radius update).
const SHRINK_AFTER_REJECTION: f64 = 0.5;

/// The batch residual callback: `&dyn Fn(&[Vec<f64>]) -> Vec<Option<Vec<f64>>>`.
pub type BatchFn<'a> = &'a dyn Fn(&[Vec<f64>]) -> Vec<Option<Vec<f64>>>;

fn failure(x0: &[f64], bounds: &[Bound], evaluations: usize, message: String) -> FitResult {
    FitResult {
        params: x0.to_vec(),
        cost: f64::INFINITY,
        residuals: Vec::new(),
        covariance: None,
        std_errors: vec![f64::NAN; x0.len()],
        jacobian: None,
        evaluations,
        converged: false,
        message,
        bounds: bounds.to_vec(),
        at_bound: vec![false; x0.len()],
    }
}

/// A rejection that costs no evaluation: λ ·= ν, ν ·= 2 (Nielsen); true
/// once more than [`MAX_FREE_REJECTIONS`] such rejections ran in a row.
fn damp_more(lambda: &mut f64, nu: &mut f64, free_rejections: &mut usize) -> bool {
    *lambda *= *nu;
    *nu *= 2.0;
    *free_rejections += 1;
    *free_rejections > MAX_FREE_REJECTIONS
}

/// Bounded Levenberg–Marquardt (see the module documentation).
///
/// `residuals(batch)` evaluates a BATCH of parameter vectors and returns one
/// residual vector per entry (`None` if that evaluation failed, e.g. the
/// simulation diverged; treated as infinite cost). The caller parallelises
/// the batch. Batches have `n + 1` entries (first call: start point plus
/// Jacobian), `n` (Jacobian), fewer (Jacobian retries) or `1` (trial step).
pub fn levenberg_marquardt(x0: &[f64], bounds: &[Bound], residuals: BatchFn, opts: &FitOptions) -> FitResult {
    let n = x0.len();
    // ---- validation -------------------------------------------------------
    if n == 0 {
        return failure(x0, bounds, 0, "no parameters".into());
    }
    if bounds.len() != n {
        return failure(
            x0,
            bounds,
            0,
            format!("{} parameters but {} bounds", n, bounds.len()),
        );
    }
    for (i, b) in bounds.iter().enumerate() {
        if let Err(e) = b.validate() {
            return failure(x0, bounds, 0, format!("parameter {i}: {e}"));
        }
        if !x0[i].is_finite() {
            return failure(x0, bounds, 0, format!("parameter {i}: x0 not finite"));
        }
    }
    if !(opts.fd_step > 0.0 && opts.fd_step <= 0.5) {
        return failure(x0, bounds, 0, "fd_step must be in (0, 0.5]".into());
    }
    if !(opts.initial_lambda > 0.0 && opts.initial_lambda.is_finite()) {
        return failure(x0, bounds, 0, "initial_lambda must be > 0".into());
    }
    let tol = if opts.tolerance.is_finite() {
        opts.tolerance.max(0.0)
    } else {
        0.0
    };
    let max_evals = opts.max_evaluations;
    let h = opts.fd_step;

    let mut ev = Evaluator {
        f: residuals,
        bounds,
        count: 0,
        m: None,
    };
    let mut u = DVector::from_iterator(n, bounds.iter().zip(x0).map(|(b, &p)| b.to_unit(p)));

    // ---- start: base point + Jacobian in one batch ------------------------
    if max_evals < n + 1 {
        // Not enough budget for a Jacobian: just evaluate the start point.
        let x: Vec<f64> = ev.params(&u);
        if max_evals == 0 {
            return failure(&x, bounds, 0, "max_evaluations is 0".into());
        }
        let r = ev.eval(std::slice::from_ref(&u)).pop().flatten();
        return match r {
            Some(r) => FitResult {
                cost: cost_of(&r),
                residuals: r.iter().copied().collect(),
                params: x,
                covariance: None,
                std_errors: vec![f64::NAN; n],
                jacobian: None,
                evaluations: ev.count,
                converged: false,
                message: "max_evaluations too small for a Jacobian".into(),
                bounds: bounds.to_vec(),
                at_bound: (0..n).map(|i| u[i] <= 0.0 || u[i] >= 1.0).collect(),
            },
            None => failure(
                &x,
                bounds,
                ev.count,
                "evaluation at the starting point failed".into(),
            ),
        };
    }
    let (mut r, mut jac, mut zeroed) = match jacobian(&mut ev, &u, None, h, max_evals) {
        Ok(v) => v,
        Err(e) => {
            let x = ev.params(&u);
            return failure(&x, bounds, ev.count, e);
        }
    };
    let mut cost = cost_of(&r);
    let cost0 = cost;
    let mut lambda = opts.initial_lambda;
    let mut nu = 2.0;
    let mut d = DVector::<f64>::zeros(n);
    let mut converged = false;
    let message: String;
    let mut notes = String::new();

    'outer: loop {
        if zeroed == n {
            message = "no Jacobian column could be evaluated (all perturbed evaluations failed)".into();
            break;
        }
        if zeroed > 0 && !notes.contains("Jacobian column") {
            notes.push_str("; some Jacobian column(s) could not be evaluated and were zeroed");
        }
        if cost <= f64::EPSILON * f64::EPSILON * cost0 || cost == 0.0 {
            converged = true;
            message = "cost is zero to machine precision".into();
            break;
        }
        let a = jac.tr_mul(&jac);
        let g = jac.tr_mul(&r);
        let max_diag = (0..n).map(|i| a[(i, i)]).fold(0.0, f64::max);
        for i in 0..n {
            d[i] = d[i].max(a[(i, i)]).max(1e-12 * max_diag).max(1e-300);
        }
        // Active set: on a bound with the descent direction pointing outward.
        let free: Vec<usize> = (0..n)
            .filter(|&i| !((u[i] <= 0.0 && g[i] > 0.0) || (u[i] >= 1.0 && g[i] < 0.0)))
            .collect();
        if free.is_empty() {
            converged = true;
            message = "all parameters on bounds with the gradient pointing outward".into();
            break;
        }
        // Undamped Gauss–Newton prediction on the free set.
        if let Some(x) = solve_free(&a, &(-&g), None, &free) {
            let pred_gn = -g.dot(&x) - 0.5 * x.dot(&(&a * &x));
            if pred_gn >= 0.0 && pred_gn <= tol * cost {
                converged = true;
                message = "predicted relative cost decrease below tolerance".into();
                break;
            }
        }
        let mut free_rejections = 0;
        // Length of the last rejected trial step (normalised space): the
        // next evaluated trial is at most half as long.
        let mut rejected_len = f64::INFINITY;
        loop {
            let step = match solve_free(&a, &(-&g), Some((&d, lambda)), &free) {
                Some(s) => s,
                None => {
                    if damp_more(&mut lambda, &mut nu, &mut free_rejections) {
                        message = "damped system could not be solved".into();
                        break 'outer;
                    }
                    continue;
                }
            };
            let ut = (&u + &step).map(|v| v.clamp(0.0, 1.0));
            let hstep = &ut - &u;
            if hstep.norm() <= STEP_TOL {
                converged = true;
                message = "step below tolerance".into();
                break 'outer;
            }
            if hstep.norm() > SHRINK_AFTER_REJECTION * rejected_len {
                // Barely shorter than the step just rejected: damp more
                // before spending an evaluation on (almost) the same point.
                if damp_more(&mut lambda, &mut nu, &mut free_rejections) {
                    message = "no shorter step found".into();
                    break 'outer;
                }
                continue;
            }
            let predicted = -hstep.dot(&g) - 0.5 * hstep.dot(&(&a * &hstep));
            if rejected_len.is_finite() && predicted > 0.0 && predicted <= tol * cost {
                // After a rejection, a trial predicting less than the
                // tolerance would, accepted, stop the fit by (b); rejected,
                // the next one would predict less still.
                converged = true;
                message = "predicted relative cost decrease below tolerance".into();
                break 'outer;
            }
            if predicted.is_nan() || predicted <= 0.0 {
                // The projection destroyed the descent: damp more, no evaluation.
                if damp_more(&mut lambda, &mut nu, &mut free_rejections) {
                    message = "no descent step found".into();
                    break 'outer;
                }
                continue;
            }
            if ev.count + 1 > max_evals {
                message = "maximum number of evaluations reached".into();
                break 'outer;
            }
            let rt = ev.eval(std::slice::from_ref(&ut)).pop().flatten();
            let cost_t = rt.as_ref().map(cost_of).unwrap_or(f64::INFINITY);
            let rho = (cost - cost_t) / predicted;
            if rho > 0.0 {
                let old = cost;
                u = ut;
                r = rt.unwrap();
                cost = cost_t;
                lambda *= (1.0f64 / 3.0).max(1.0 - (2.0 * rho - 1.0).powi(3));
                nu = 2.0;
                if old - cost <= tol * old {
                    converged = true;
                    message = "relative cost decrease below tolerance".into();
                    break 'outer;
                }
                break;
            }
            if rt.is_none() && !notes.contains("trial evaluation") {
                notes.push_str("; a trial evaluation failed and was rejected");
            }
            lambda *= nu;
            nu *= 2.0;
            free_rejections = 0;
            rejected_len = hstep.norm();
        }
        // Accepted step: new Jacobian (base residuals already known).
        if ev.count + n > max_evals {
            message = "maximum number of evaluations reached".into();
            break;
        }
        match jacobian(&mut ev, &u, Some(&r), h, max_evals) {
            Ok((_, j, z)) => {
                jac = j;
                zeroed = z;
            }
            Err(e) => {
                message = e;
                break;
            }
        }
    }

    if zeroed > 0 {
        // A parameter whose derivative could not be evaluated was not optimised.
        converged = false;
    }
    let covariance = covariance(&jac, cost, bounds, &u);
    let std_errors = match &covariance {
        Some(c) => (0..n).map(|i| c[i][i].sqrt()).collect(),
        None => vec![f64::NAN; n],
    };
    FitResult {
        params: ev.params(&u),
        cost,
        residuals: r.iter().copied().collect(),
        covariance,
        std_errors,
        jacobian: Some(jac),
        evaluations: ev.count,
        converged,
        message: message + &notes,
        bounds: bounds.to_vec(),
        at_bound: (0..n).map(|i| u[i] <= 0.0 || u[i] >= 1.0).collect(),
    }
}

#[cfg(test)]
mod tests;
