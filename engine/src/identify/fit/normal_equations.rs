//! The damped normal equations on the free set and the covariance of the
//! fitted parameters (see the module documentation of `fit`).

use super::Bound;
use nalgebra::{DMatrix, DVector};

/// Solves `(A_FF + λ diag(d_F)) x = rhs_F` on the free set; returns the full
/// vector (zeros on fixed entries).
pub(super) fn solve_free(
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

/// `s² (JᵀJ)⁻¹` with `s² = 2 cost / (m − n)`, mapped to parameter units
/// (`C_p = T C_u T`, `T = diag(dp/du)`); `None` if `m ≤ n` or singular.
pub(super) fn covariance(
    jac: &DMatrix<f64>,
    cost: f64,
    bounds: &[Bound],
    u: &DVector<f64>,
) -> Option<Vec<Vec<f64>>> {
    let (m, n) = jac.shape();
    if m <= n || !cost.is_finite() {
        return None;
    }
    let s2 = 2.0 * cost / (m - n) as f64;
    let inv = jac.tr_mul(jac).cholesky()?.inverse();
    let t: Vec<f64> = (0..n).map(|i| bounds[i].dp_du(u[i])).collect();
    in_parameter_units(&(inv * s2), &t)
}

/// A covariance in the normalised coordinates mapped to parameter units,
/// `C_p = T C_u T` with `t = diag(T) = dp/du`; `None` if an entry is not
/// finite or a variance is negative.
pub(super) fn in_parameter_units(c_u: &DMatrix<f64>, t: &[f64]) -> Option<Vec<Vec<f64>>> {
    let n = t.len();
    let c: Vec<Vec<f64>> = (0..n)
        .map(|i| (0..n).map(|k| c_u[(i, k)] * t[i] * t[k]).collect())
        .collect();
    let valid = c.iter().flatten().all(|v| v.is_finite()) && (0..n).all(|i| c[i][i] >= 0.0);
    valid.then_some(c)
}
