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
//!   max(1/3, 1 − (2ρ − 1)³)`, reject: `λ ·= ν, ν ·= 2`). On rejection only
//!   the single trial point is evaluated; the Jacobian is not recomputed.
//! * **Failed evaluations** (`None`, non-finite entries, or a residual vector
//!   of a different length) count as infinite cost: the trial is rejected.
//! * **Stopping.** (a) `max_evaluations` reached (never exceeded; counts every
//!   parameter vector handed to the caller), (b) an accepted step decreased
//!   the cost by less than `tolerance` (relative), (c) the undamped
//!   Gauss–Newton model predicts a relative decrease below `tolerance`
//!   (checked before spending an evaluation), (d) the step is below `1e-9`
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
//!
//! [`golden_section`] is a derivative-free alternative for 1-parameter fits.

use nalgebra::{DMatrix, DVector};

/// How a parameter is represented inside the optimiser.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Scale {
    /// Work in `p` (normalised by the bound range).
    Linear,
    /// Work in `ln p` (normalised by `ln(hi/lo)`); requires `lo > 0`.
    Log,
}

/// Box bound of one parameter (finite, `lo < hi`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bound {
    pub lo: f64,
    pub hi: f64,
    pub scale: Scale,
}

impl Bound {
    pub fn linear(lo: f64, hi: f64) -> Self {
        Bound {
            lo,
            hi,
            scale: Scale::Linear,
        }
    }

    pub fn log(lo: f64, hi: f64) -> Self {
        Bound {
            lo,
            hi,
            scale: Scale::Log,
        }
    }

    /// Checks that the bound is usable: finite, `lo < hi`, `lo > 0` for `Log`.
    pub fn validate(&self) -> Result<(), String> {
        if !(self.lo.is_finite() && self.hi.is_finite()) {
            return Err(format!("bound [{}, {}] is not finite", self.lo, self.hi));
        }
        if self.lo >= self.hi {
            return Err(format!("bound [{}, {}] needs lo < hi", self.lo, self.hi));
        }
        if self.scale == Scale::Log && self.lo <= 0.0 {
            return Err(format!(
                "log-scaled bound [{}, {}] needs lo > 0",
                self.lo, self.hi
            ));
        }
        Ok(())
    }

    pub fn clamp(&self, p: f64) -> f64 {
        p.clamp(self.lo, self.hi)
    }

    fn log_range(&self) -> f64 {
        self.hi.ln() - self.lo.ln()
    }

    /// Parameter → normalised coordinate in `[0, 1]` (clamped).
    pub fn to_unit(&self, p: f64) -> f64 {
        let p = self.clamp(p);
        let u = match self.scale {
            Scale::Linear => (p - self.lo) / (self.hi - self.lo),
            Scale::Log => (p.ln() - self.lo.ln()) / self.log_range(),
        };
        u.clamp(0.0, 1.0)
    }

    /// Normalised coordinate → parameter; `u ≤ 0` gives exactly `lo`,
    /// `u ≥ 1` exactly `hi`.
    pub fn from_unit(&self, u: f64) -> f64 {
        if u <= 0.0 {
            return self.lo;
        }
        if u >= 1.0 {
            return self.hi;
        }
        let p = match self.scale {
            Scale::Linear => self.lo + u * (self.hi - self.lo),
            Scale::Log => (self.lo.ln() + u * self.log_range()).exp(),
        };
        self.clamp(p)
    }

    /// `dp/du` at the normalised coordinate `u`.
    pub fn dp_du(&self, u: f64) -> f64 {
        match self.scale {
            Scale::Linear => self.hi - self.lo,
            Scale::Log => self.from_unit(u) * self.log_range(),
        }
    }
}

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
    /// Number of parameter vectors evaluated (sum of batch sizes).
    pub evaluations: usize,
    pub converged: bool,
    pub message: String,
    /// The bounds used (for [`confidence_interval`]).
    pub bounds: Vec<Bound>,
    /// Whether each parameter ended exactly on one of its bounds.
    pub at_bound: Vec<bool>,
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

/// The batch residual callback: `&dyn Fn(&[Vec<f64>]) -> Vec<Option<Vec<f64>>>`.
pub type BatchFn<'a> = &'a dyn Fn(&[Vec<f64>]) -> Vec<Option<Vec<f64>>>;

struct Evaluator<'a> {
    f: BatchFn<'a>,
    bounds: &'a [Bound],
    count: usize,
    m: Option<usize>,
}

impl<'a> Evaluator<'a> {
    fn params(&self, u: &DVector<f64>) -> Vec<f64> {
        self.bounds
            .iter()
            .zip(u.iter())
            .map(|(b, &ui)| b.from_unit(ui))
            .collect()
    }

    /// Evaluates a batch of normalised points; invalid results become `None`.
    fn eval(&mut self, us: &[DVector<f64>]) -> Vec<Option<DVector<f64>>> {
        if us.is_empty() {
            return Vec::new();
        }
        let ps: Vec<Vec<f64>> = us.iter().map(|u| self.params(u)).collect();
        self.count += ps.len();
        let mut out = (self.f)(&ps);
        out.resize(ps.len(), None);
        out.into_iter()
            .map(|r| {
                let r = r?;
                if r.is_empty() || r.iter().any(|v| !v.is_finite()) {
                    return None;
                }
                match self.m {
                    Some(m) if m != r.len() => return None,
                    None => self.m = Some(r.len()),
                    _ => {}
                }
                Some(DVector::from_vec(r))
            })
            .collect()
    }
}

fn cost_of(r: &DVector<f64>) -> f64 {
    0.5 * r.norm_squared()
}

/// Forward-difference Jacobian in the normalised space. If `base` is `None`
/// the base point is evaluated in the same batch. Returns the base residuals,
/// the Jacobian and the number of columns that could not be evaluated.
fn jacobian(
    ev: &mut Evaluator,
    u: &DVector<f64>,
    base: Option<&DVector<f64>>,
    h: f64,
    max_evals: usize,
) -> Result<(DVector<f64>, DMatrix<f64>, usize), String> {
    let n = u.len();
    let steps: Vec<f64> = (0..n).map(|j| if u[j] + h <= 1.0 { h } else { -h }).collect();
    let mut pts = Vec::with_capacity(n + 1);
    if base.is_none() {
        pts.push(u.clone());
    }
    for j in 0..n {
        let mut p = u.clone();
        p[j] = (p[j] + steps[j]).clamp(0.0, 1.0);
        pts.push(p);
    }
    let mut res = ev.eval(&pts);
    let r0 = match base {
        Some(r) => r.clone(),
        None => match res.remove(0) {
            Some(r) => r,
            None => {
                return Err("evaluation at the starting point failed \
                            (None, non-finite or empty residuals)"
                    .to_string())
            }
        },
    };
    let m = r0.len();
    let mut jac = DMatrix::zeros(m, n);
    let mut failed = Vec::new();
    for (j, r) in res.into_iter().enumerate() {
        match r {
            Some(r) => jac.set_column(j, &((r - &r0) / steps[j])),
            None => failed.push(j),
        }
    }
    let mut zeroed = 0;
    if !failed.is_empty() {
        if ev.count + failed.len() <= max_evals {
            let pts: Vec<DVector<f64>> = failed
                .iter()
                .map(|&j| {
                    let mut p = u.clone();
                    p[j] = (p[j] - steps[j]).clamp(0.0, 1.0);
                    p
                })
                .collect();
            let res = ev.eval(&pts);
            for (&j, r) in failed.iter().zip(res) {
                match r {
                    Some(r) => jac.set_column(j, &((r - &r0) / -steps[j])),
                    None => zeroed += 1,
                }
            }
        } else {
            zeroed = failed.len();
        }
    }
    Ok((r0, jac, zeroed))
}

/// Solves `(A_FF + λ diag(d_F)) x = rhs_F` on the free set; returns the full
/// vector (zeros on fixed entries).
fn solve_free(
    a: &DMatrix<f64>,
    rhs: &DVector<f64>,
    d: Option<(&DVector<f64>, f64)>,
    free: &[usize],
) -> Option<DVector<f64>> {
    let k = free.len();
    let mut mat = DMatrix::zeros(k, k);
    let mut b = DVector::zeros(k);
    for (i, &fi) in free.iter().enumerate() {
        b[i] = rhs[fi];
        for (j, &fj) in free.iter().enumerate() {
            mat[(i, j)] = a[(fi, fj)];
        }
        if let Some((d, lambda)) = d {
            mat[(i, i)] += lambda * d[fi];
        }
    }
    let x = match mat.clone().cholesky() {
        Some(c) => c.solve(&b),
        None => mat.lu().solve(&b)?,
    };
    if x.iter().any(|v| !v.is_finite()) {
        return None;
    }
    let mut full = DVector::zeros(a.nrows());
    for (i, &fi) in free.iter().enumerate() {
        full[fi] = x[i];
    }
    Some(full)
}

fn covariance(jac: &DMatrix<f64>, cost: f64, bounds: &[Bound], u: &DVector<f64>) -> Option<Vec<Vec<f64>>> {
    let (m, n) = jac.shape();
    if m <= n || !cost.is_finite() {
        return None;
    }
    let s2 = 2.0 * cost / (m - n) as f64;
    let inv = jac.tr_mul(jac).cholesky()?.inverse();
    let t: Vec<f64> = (0..n).map(|i| bounds[i].dp_du(u[i])).collect();
    let mut c = vec![vec![0.0; n]; n];
    for i in 0..n {
        for k in 0..n {
            c[i][k] = s2 * inv[(i, k)] * t[i] * t[k];
            if !c[i][k].is_finite() {
                return None;
            }
        }
        if c[i][i] < 0.0 {
            return None;
        }
    }
    Some(c)
}

fn failure(x0: &[f64], bounds: &[Bound], evaluations: usize, message: String) -> FitResult {
    FitResult {
        params: x0.to_vec(),
        cost: f64::INFINITY,
        residuals: Vec::new(),
        covariance: None,
        std_errors: vec![f64::NAN; x0.len()],
        evaluations,
        converged: false,
        message,
        bounds: bounds.to_vec(),
        at_bound: vec![false; x0.len()],
    }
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
        loop {
            let step = match solve_free(&a, &(-&g), Some((&d, lambda)), &free) {
                Some(s) => s,
                None => {
                    lambda *= nu;
                    nu *= 2.0;
                    free_rejections += 1;
                    if free_rejections > MAX_FREE_REJECTIONS {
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
            let predicted = -hstep.dot(&g) - 0.5 * hstep.dot(&(&a * &hstep));
            if predicted.is_nan() || predicted <= 0.0 {
                // The projection destroyed the descent: damp more, no evaluation.
                lambda *= nu;
                nu *= 2.0;
                free_rejections += 1;
                if free_rejections > MAX_FREE_REJECTIONS {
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
        evaluations: ev.count,
        converged,
        message: message + &notes,
        bounds: bounds.to_vec(),
        at_bound: (0..n).map(|i| u[i] <= 0.0 || u[i] >= 1.0).collect(),
    }
}

/// Golden-section search for a 1-parameter fit on `[lo, hi]`; derivative
/// free, so robust to non-smooth (but unimodal) costs. With `Scale::Log`
/// (used only if `lo > 0`, otherwise falls back to linear) the search runs in
/// `ln x` and `tol` is a relative tolerance; with `Scale::Linear` `tol` is
/// absolute in `x`. Stops when the bracket is narrower than `tol` or after
/// `max_evals` evaluations of `f`. NaN costs count as +∞. Returns the best
/// evaluated `(x, f(x))`.
pub fn golden_section(
    f: &dyn Fn(f64) -> f64,
    lo: f64,
    hi: f64,
    scale: Scale,
    tol: f64,
    max_evals: usize,
) -> (f64, f64) {
    let (lo, hi) = if lo <= hi { (lo, hi) } else { (hi, lo) };
    let log = scale == Scale::Log && lo > 0.0;
    let fwd = |x: f64| if log { x.ln() } else { x };
    let inv = |t: f64| {
        let x = if log { t.exp() } else { t };
        x.clamp(lo, hi)
    };
    let eval = |t: f64| {
        let v = f(inv(t));
        if v.is_nan() {
            f64::INFINITY
        } else {
            v
        }
    };
    let (mut a, mut b) = (fwd(lo), fwd(hi));
    if max_evals == 0 {
        return (inv(0.5 * (a + b)), f64::NAN);
    }
    if max_evals == 1 || b - a <= tol {
        let t = 0.5 * (a + b);
        return (inv(t), eval(t));
    }
    const INV_PHI: f64 = 0.618_033_988_749_894_9;
    let mut c = b - INV_PHI * (b - a);
    let mut d = a + INV_PHI * (b - a);
    let mut fc = eval(c);
    let mut fd = eval(d);
    let mut evals = 2;
    let mut best = if fc <= fd { (c, fc) } else { (d, fd) };
    while b - a > tol && evals < max_evals {
        if fc <= fd {
            b = d;
            d = c;
            fd = fc;
            c = b - INV_PHI * (b - a);
            fc = eval(c);
            if fc < best.1 {
                best = (c, fc);
            }
        } else {
            a = c;
            c = d;
            fc = fd;
            d = a + INV_PHI * (b - a);
            fd = eval(d);
            if fd < best.1 {
                best = (d, fd);
            }
        }
        evals += 1;
    }
    (inv(best.0), best.1)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::cell::{Cell, RefCell};

    /// Deterministic LCG (Knuth MMIX constants) with Box–Muller normals.
    struct Lcg(u64);
    impl Lcg {
        fn uniform(&mut self) -> f64 {
            self.0 = self
                .0
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((self.0 >> 11) as f64 + 0.5) / (1u64 << 53) as f64
        }
        fn normal(&mut self) -> f64 {
            let (u1, u2) = (self.uniform(), self.uniform());
            (-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos()
        }
    }

    fn times() -> Vec<f64> {
        (0..50).map(|i| 0.1 * i as f64).collect()
    }

    fn decay_data(a: f64, b: f64, sigma: f64, seed: u64) -> (Vec<f64>, Vec<f64>) {
        let t = times();
        let mut rng = Lcg(seed.wrapping_mul(0x9E3779B97F4A7C15).wrapping_add(12345));
        for _ in 0..5 {
            rng.uniform();
        }
        let y = t
            .iter()
            .map(|&ti| a * (-b * ti).exp() + sigma * rng.normal())
            .collect();
        (t, y)
    }

    fn decay_residuals(t: &[f64], y: &[f64], p: &[f64]) -> Vec<f64> {
        t.iter()
            .zip(y)
            .map(|(&ti, &yi)| p[0] * (-p[1] * ti).exp() - yi)
            .collect()
    }

    fn batch<F: Fn(&[f64]) -> Option<Vec<f64>>>(f: F) -> impl Fn(&[Vec<f64>]) -> Vec<Option<Vec<f64>>> {
        move |b: &[Vec<f64>]| b.iter().map(|p| f(p)).collect()
    }

    fn decay_bounds() -> Vec<Bound> {
        vec![Bound::linear(0.0, 10.0), Bound::log(1e-2, 10.0)]
    }

    #[test]
    fn exponential_decay_with_monte_carlo_std_errors() {
        let (a, b, sigma) = (2.0, 0.7, 0.05);
        let opts = FitOptions::default();
        let nseeds = 50;
        let mut est = Vec::new();
        let mut se = Vec::new();
        let mut evals = Vec::new();
        for seed in 0..nseeds {
            let (t, y) = decay_data(a, b, sigma, seed);
            let f = batch(|p: &[f64]| Some(decay_residuals(&t, &y, p)));
            let res = levenberg_marquardt(&[1.0, 0.2], &decay_bounds(), &f, &opts);
            assert!(res.converged, "seed {seed}: {}", res.message);
            assert!(res.evaluations <= opts.max_evaluations);
            if seed == 0 {
                println!(
                    "exp decay seed 0: {:?} se {:?} evals {} ({})",
                    res.params, res.std_errors, res.evaluations, res.message
                );
                assert!((res.params[0] - a).abs() < 3.0 * res.std_errors[0]);
                assert!((res.params[1] - b).abs() < 3.0 * res.std_errors[1]);
                let (l, h) = confidence_interval(&res, 1, 1.96);
                assert!(l < res.params[1] && res.params[1] < h);
            }
            est.push(res.params.clone());
            se.push(res.std_errors.clone());
            evals.push(res.evaluations);
        }
        let mut within3 = 0;
        for (e, s) in est.iter().zip(&se) {
            if (e[0] - a).abs() < 3.0 * s[0] && (e[1] - b).abs() < 3.0 * s[1] {
                within3 += 1;
            }
        }
        assert!(within3 >= nseeds - 2, "only {within3}/{nseeds} within 3 se");
        for k in 0..2 {
            let mean = est.iter().map(|e| e[k]).sum::<f64>() / nseeds as f64;
            let var = est.iter().map(|e| (e[k] - mean).powi(2)).sum::<f64>() / (nseeds - 1) as f64;
            let mc = var.sqrt();
            let rep = se.iter().map(|s| s[k]).sum::<f64>() / nseeds as f64;
            println!(
                "param {k}: MC spread {mc:.5}, reported se {rep:.5}, ratio {:.3}",
                rep / mc
            );
            assert!(rep / mc < 1.5 && mc / rep < 1.5, "param {k}: se {rep} vs MC {mc}");
        }
        let mean_evals = evals.iter().sum::<usize>() as f64 / nseeds as f64;
        println!(
            "exp decay evaluations: mean {mean_evals:.1}, min {}, max {}, within 3 se {within3}/{nseeds}",
            evals.iter().min().unwrap(),
            evals.iter().max().unwrap()
        );
    }

    #[test]
    fn rosenbrock_converges() {
        let f = batch(|p: &[f64]| Some(vec![10.0 * (p[1] - p[0] * p[0]), 1.0 - p[0]]));
        let bounds = vec![Bound::linear(-5.0, 5.0), Bound::linear(-5.0, 5.0)];
        let opts = FitOptions {
            max_evaluations: 199,
            ..Default::default()
        };
        let res = levenberg_marquardt(&[-1.2, 1.0], &bounds, &f, &opts);
        println!(
            "rosenbrock: {:?} cost {:e} evals {} ({})",
            res.params, res.cost, res.evaluations, res.message
        );
        assert!(res.converged, "{}", res.message);
        assert!((res.params[0] - 1.0).abs() < 1e-4);
        assert!((res.params[1] - 1.0).abs() < 1e-4);
        assert!(res.evaluations < 200);
        // Zero residuals at the solution: covariance not defined (m = n).
        assert!(res.covariance.is_none());
    }

    #[test]
    fn batches_have_expected_sizes() {
        let (t, y) = decay_data(2.0, 0.7, 0.05, 7);
        let sizes = RefCell::new(Vec::new());
        let f = |b: &[Vec<f64>]| {
            sizes.borrow_mut().push(b.len());
            b.iter().map(|p| Some(decay_residuals(&t, &y, p))).collect()
        };
        let res = levenberg_marquardt(&[1.0, 0.2], &decay_bounds(), &f, &FitOptions::default());
        let sizes = sizes.into_inner();
        assert_eq!(sizes[0], 3);
        assert!(sizes[1..].iter().all(|&s| s == 1 || s == 2));
        assert_eq!(sizes.iter().sum::<usize>(), res.evaluations);
    }

    #[test]
    fn active_bound_at_solution() {
        let (t, y) = decay_data(2.0, 0.7, 0.05, 3);
        let f = batch(|p: &[f64]| Some(decay_residuals(&t, &y, p)));
        // True b = 0.7 lies below the allowed range [1, 3].
        for scale in [Scale::Linear, Scale::Log] {
            let bounds = vec![
                Bound::linear(0.0, 10.0),
                Bound {
                    lo: 1.0,
                    hi: 3.0,
                    scale,
                },
            ];
            let res = levenberg_marquardt(&[1.0, 2.0], &bounds, &f, &FitOptions::default());
            println!(
                "active bound ({scale:?}): {:?} se {:?} evals {} ({})",
                res.params, res.std_errors, res.evaluations, res.message
            );
            assert!(res.converged, "{}", res.message);
            assert_eq!(res.params[1], 1.0);
            assert!(res.at_bound[1] && !res.at_bound[0]);
            assert!(res.params.iter().all(|v| v.is_finite()));
            assert!(res.cost.is_finite());
            assert!(res.residuals.iter().all(|v| v.is_finite()));
            assert!(res.std_errors.iter().all(|v| !v.is_nan()));
            let (l, _) = confidence_interval(&res, 1, 3.0);
            assert_eq!(l, 1.0);
        }
        // Both parameters pushed onto bounds.
        let bounds = vec![Bound::linear(0.0, 1.0), Bound::linear(1.0, 3.0)];
        let res = levenberg_marquardt(&[0.5, 2.0], &bounds, &f, &FitOptions::default());
        println!(
            "both on bounds: {:?} evals {} ({})",
            res.params, res.evaluations, res.message
        );
        assert_eq!(res.params, vec![1.0, 1.0]);
        assert!(res.converged && res.cost.is_finite());
    }

    #[test]
    fn log_scaled_parameters_over_decades() {
        // Leakage-like k in [1e-12, 1e-8] (4 decades) and bulk-modulus-like
        // beta in [1e8, 2e9]: y = beta/1e9 * exp(-k*1e9*t).
        let (k, beta) = (3.7e-10, 7.0e8);
        let t: Vec<f64> = (0..100).map(|i| 0.1 * i as f64).collect();
        let mut rng = Lcg(42);
        let y: Vec<f64> = t
            .iter()
            .map(|&ti| beta / 1e9 * (-k * 1e9 * ti).exp() + 1e-3 * rng.normal())
            .collect();
        let f = batch(|p: &[f64]| {
            Some(
                t.iter()
                    .zip(&y)
                    .map(|(&ti, &yi)| p[1] / 1e9 * (-p[0] * 1e9 * ti).exp() - yi)
                    .collect(),
            )
        });
        let bounds = vec![Bound::log(1e-12, 1e-8), Bound::log(1e8, 2e9)];
        let res = levenberg_marquardt(&[1e-11, 3e8], &bounds, &f, &FitOptions::default());
        println!(
            "log scale: {:?} se {:?} evals {} ({})",
            res.params, res.std_errors, res.evaluations, res.message
        );
        assert!(res.converged, "{}", res.message);
        assert!((res.params[0] / k - 1.0).abs() < 0.01);
        assert!((res.params[1] / beta - 1.0).abs() < 0.01);
        assert!(res.std_errors[0] > 0.0 && res.std_errors[0] < 0.01 * k);
    }

    #[test]
    fn failed_evaluations_are_handled() {
        let (t, y) = decay_data(2.0, 0.7, 0.05, 11);
        let nones = Cell::new(0usize);
        let f = batch(|p: &[f64]| {
            if p[1] > 0.9 {
                nones.set(nones.get() + 1);
                None
            } else {
                Some(decay_residuals(&t, &y, p))
            }
        });
        // Start just below the failure threshold: the forward perturbation of b
        // fails (retried backward), and a trial step may fail too.
        let res = levenberg_marquardt(&[0.5, 0.8995], &decay_bounds(), &f, &FitOptions::default());
        println!(
            "failures: {:?} evals {} nones {} ({})",
            res.params,
            res.evaluations,
            nones.get(),
            res.message
        );
        assert!(nones.get() > 0);
        assert!(res.converged, "{}", res.message);
        assert!((res.params[0] - 2.0).abs() < 0.1 && (res.params[1] - 0.7).abs() < 0.05);

        // Failing starting point: clean failure, no panic.
        let res = levenberg_marquardt(&[1.0, 2.0], &decay_bounds(), &f, &FitOptions::default());
        assert!(!res.converged && res.cost.is_infinite());
        println!("failing start: evals {} ({})", res.evaluations, res.message);

        // Everything but the start fails: terminates within the budget.
        let first = Cell::new(true);
        let g = batch(|p: &[f64]| {
            if first.replace(false) {
                Some(decay_residuals(&t, &y, p))
            } else {
                None
            }
        });
        let res = levenberg_marquardt(&[1.0, 0.5], &decay_bounds(), &g, &FitOptions::default());
        println!("all fail: evals {} ({})", res.evaluations, res.message);
        assert!(res.evaluations <= 60 && res.cost.is_finite() && !res.converged);
        assert!((res.params[0] - 1.0).abs() < 1e-12 && (res.params[1] - 0.5).abs() < 1e-12);

        // Wrong-length / short batch answers are treated as failures.
        let h = |b: &[Vec<f64>]| {
            let mut out: Vec<Option<Vec<f64>>> = b.iter().map(|p| Some(decay_residuals(&t, &y, p))).collect();
            if b.len() > 1 {
                out.pop();
            }
            out
        };
        let res = levenberg_marquardt(&[1.0, 0.5], &decay_bounds(), &h, &FitOptions::default());
        println!(
            "short batches: {:?} evals {} ({})",
            res.params, res.evaluations, res.message
        );
        assert!(res.params.iter().all(|v| v.is_finite()));
    }

    #[test]
    fn noisy_model_output() {
        // Simulation-like model: output carries a deterministic, non-smooth
        // jitter of 1e-4 that depends on the parameter values (solver noise).
        let (t, y) = decay_data(2.0, 0.7, 0.05, 21);
        let f = batch(|p: &[f64]| {
            let mut rng = Lcg((p[0].to_bits() ^ p[1].to_bits().rotate_left(17)) | 1);
            Some(
                decay_residuals(&t, &y, p)
                    .into_iter()
                    .map(|r| r + 1e-4 * (rng.uniform() - 0.5))
                    .collect(),
            )
        });
        let res = levenberg_marquardt(&[1.0, 0.2], &decay_bounds(), &f, &FitOptions::default());
        println!(
            "noisy model: {:?} se {:?} evals {} ({})",
            res.params, res.std_errors, res.evaluations, res.message
        );
        assert!(res.converged, "{}", res.message);
        assert!((res.params[0] - 2.0).abs() < 3.0 * res.std_errors[0]);
        assert!((res.params[1] - 0.7).abs() < 3.0 * res.std_errors[1]);
    }

    #[test]
    fn invalid_input_is_reported() {
        let f = batch(|p: &[f64]| Some(vec![p[0]]));
        let res = levenberg_marquardt(&[1.0], &[Bound::log(0.0, 1.0)], &f, &FitOptions::default());
        assert!(!res.converged && res.evaluations == 0);
        let res = levenberg_marquardt(&[1.0], &[Bound::linear(2.0, 1.0)], &f, &FitOptions::default());
        assert!(!res.converged && res.evaluations == 0);
    }

    #[test]
    fn transform_round_trip() {
        for b in [
            Bound::linear(-3.0, 5.0),
            Bound::log(1e-12, 1e-8),
            Bound::log(1e8, 2e9),
        ] {
            for u in [0.0, 0.1, 0.5, 0.9, 1.0] {
                let p = b.from_unit(u);
                assert!((b.to_unit(p) - u).abs() < 1e-12);
                let du = 1e-7;
                let num = (b.from_unit(u + du) - b.from_unit(u - du)) / (2.0 * du);
                if u > 0.0 && u < 1.0 {
                    assert!((num / b.dp_du(u) - 1.0).abs() < 1e-5);
                }
            }
            assert_eq!(b.from_unit(0.0), b.lo);
            assert_eq!(b.from_unit(1.0), b.hi);
        }
    }

    #[test]
    fn inflate_and_confidence_interval() {
        let (t, y) = decay_data(2.0, 0.7, 0.05, 5);
        let f = batch(|p: &[f64]| Some(decay_residuals(&t, &y, p)));
        let mut res = levenberg_marquardt(&[1.0, 0.2], &decay_bounds(), &f, &FitOptions::default());
        let se = res.std_errors.clone();
        let c00 = res.covariance.as_ref().unwrap()[0][0];
        assert!((c00.sqrt() - se[0]).abs() < 1e-15);
        inflate(&mut res, 4.0);
        assert!((res.std_errors[0] - 2.0 * se[0]).abs() < 1e-15);
        assert!((res.covariance.as_ref().unwrap()[0][0] - 4.0 * c00).abs() < 1e-15);
        let (l, h) = confidence_interval(&res, 0, 2.0);
        assert!((l - (res.params[0] - 4.0 * se[0])).abs() < 1e-12);
        assert!((h - (res.params[0] + 4.0 * se[0])).abs() < 1e-12);
        // Clipping to bounds.
        let (l, h) = confidence_interval(&res, 0, 1e6);
        assert_eq!((l, h), (0.0, 10.0));
    }

    #[test]
    fn golden_section_on_abs() {
        let n = Cell::new(0usize);
        let f = |x: f64| {
            n.set(n.get() + 1);
            (x - 0.3).abs()
        };
        let tol = 1e-6;
        let (x, fx) = golden_section(&f, 0.0, 1.0, Scale::Linear, tol, 200);
        println!("golden linear: x {x} f {fx:e} evals {}", n.get());
        assert!((x - 0.3).abs() < tol);
        assert_eq!(fx, (x - 0.3).abs());

        n.set(0);
        let g = |x: f64| {
            n.set(n.get() + 1);
            (x / 3e-10).ln().abs()
        };
        let (x, _) = golden_section(&g, 1e-12, 1e-8, Scale::Log, 1e-6, 200);
        println!("golden log: x {x:e} evals {}", n.get());
        assert!((x / 3e-10 - 1.0).abs() < 2e-6);

        // Minimum on the boundary, NaN region, and eval budget respected.
        n.set(0);
        let h = |x: f64| {
            n.set(n.get() + 1);
            if x > 0.8 {
                f64::NAN
            } else {
                -x
            }
        };
        let (x, _) = golden_section(&h, 0.0, 1.0, Scale::Linear, 1e-9, 25);
        assert!(n.get() <= 25);
        assert!(x <= 0.8 && x > 0.75);
    }
}
