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
