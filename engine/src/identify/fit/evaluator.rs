//! The fitter's view of the caller's residuals: batches of points in the
//! normalised space, the validity checks of each result, and the
//! forward-difference Jacobian (see the module documentation of `fit`).

use super::{BatchFn, Bound};
use nalgebra::{DMatrix, DVector};

/// Counts and checks the caller's evaluations; maps normalised points to parameters.
pub(super) struct Evaluator<'a> {
    pub(super) f: BatchFn<'a>,
    pub(super) bounds: &'a [Bound],
    pub(super) count: usize,
    pub(super) m: Option<usize>,
}

impl<'a> Evaluator<'a> {
    pub(super) fn params(&self, u: &DVector<f64>) -> Vec<f64> {
        self.bounds
            .iter()
            .zip(u.iter())
            .map(|(b, &ui)| b.from_unit(ui))
            .collect()
    }

    /// Evaluates a batch of normalised points; invalid results become `None`.
    pub(super) fn eval(&mut self, us: &[DVector<f64>]) -> Vec<Option<DVector<f64>>> {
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

pub(super) fn cost_of(r: &DVector<f64>) -> f64 {
    0.5 * r.norm_squared()
}

/// Forward-difference Jacobian in the normalised space. If `base` is `None`
/// the base point is evaluated in the same batch. Returns the base residuals,
/// the Jacobian and the number of columns that could not be evaluated.
pub(super) fn jacobian(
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
