//! Linearly implicit (Rosenbrock–)Euler for small stiff systems:
//! x_{n+1} = x_n + (I - h J)^{-1} h f(x_n), J = df/dx by forward differences.
//!
//! One Jacobian and one N×N solve per step; L-stable on linear problems, so
//! the stiff hydraulic modes are damped out instead of blowing up, and first
//! order accurate (the convergence tests halve the step).

/// Integrator for an N-state system.
#[derive(Clone, Copy, Debug)]
pub struct LinearlyImplicitEuler<const N: usize> {
    /// Per-state scale for the finite-difference perturbation (e.g. 1e5 Pa for pressures).
    pub scale: [f64; N],
}

impl<const N: usize> LinearlyImplicitEuler<N> {
    /// Advances `x` by `h` with the rate function `f`. Returns `false` if the
    /// linear system was singular (the state is then left unchanged).
    #[inline]
    pub fn step(&self, x: &mut [f64; N], h: f64, mut f: impl FnMut(&[f64; N]) -> [f64; N]) -> bool {
        let f0 = f(x);
        // a = I - h J, column by column.
        let mut a = [[0.0; N]; N];
        for j in 0..N {
            let delta = 1e-7 * x[j].abs().max(self.scale[j]);
            let mut xp = *x;
            xp[j] += delta;
            let fj = f(&xp);
            for i in 0..N {
                a[i][j] = -h * (fj[i] - f0[i]) / delta;
            }
            a[j][j] += 1.0;
        }
        let mut b = [0.0; N];
        for i in 0..N {
            b[i] = h * f0[i];
        }
        if !solve(&mut a, &mut b) {
            return false;
        }
        for i in 0..N {
            x[i] += b[i];
        }
        true
    }
}

/// Solves `a x = b` in place (x returned in `b`) by Gaussian elimination with
/// partial pivoting. Returns `false` when `a` is singular.
#[inline]
#[allow(clippy::needless_range_loop)] // index form mirrors the elimination formulas
pub fn solve<const N: usize>(a: &mut [[f64; N]; N], b: &mut [f64; N]) -> bool {
    for k in 0..N {
        let mut p = k;
        for i in k + 1..N {
            if a[i][k].abs() > a[p][k].abs() {
                p = i;
            }
        }
        if a[p][k] == 0.0 || !a[p][k].is_finite() {
            return false;
        }
        a.swap(k, p);
        b.swap(k, p);
        for i in k + 1..N {
            let m = a[i][k] / a[k][k];
            for j in k..N {
                a[i][j] -= m * a[k][j];
            }
            b[i] -= m * b[k];
        }
    }
    for k in (0..N).rev() {
        let mut s = b[k];
        for j in k + 1..N {
            s -= a[k][j] * b[j];
        }
        b[k] = s / a[k][k];
    }
    true
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Stiff linear test problem: stable at h far beyond the explicit limit
    /// and first-order convergent.
    #[test]
    fn stiff_decay_is_stable_and_first_order() {
        let lambda = -1e5;
        let integ = LinearlyImplicitEuler { scale: [1.0] };
        let run = |h: f64| {
            let mut x = [1.0];
            let n = (1e-3 / h).round() as usize;
            for _ in 0..n {
                assert!(integ.step(&mut x, h, |x| [lambda * (x[0] - 0.5)]));
            }
            x[0]
        };
        // h = 1e-4 is 5x the explicit stability limit 2/|lambda|.
        let x = run(1e-4);
        assert!((x - 0.5).abs() < 1e-6, "{x}");
        // Slow problem: error halves with h.
        let integ2 = LinearlyImplicitEuler { scale: [1.0, 1.0] };
        let run2 = |h: f64| {
            let mut x = [1.0, 0.0];
            for _ in 0..(1.0 / h).round() as usize {
                integ2.step(&mut x, h, |x| [x[1], -x[0]]);
            }
            x[0] - 1f64.cos()
        };
        let (e1, e2) = (run2(1e-2), run2(5e-3));
        let order = (e1 / e2).abs().log2();
        assert!((order - 1.0).abs() < 0.1, "order {order}");
    }

    #[test]
    fn solve_pivots() {
        let mut a = [[0.0, 1.0], [2.0, 0.0]];
        let mut b = [3.0, 4.0];
        assert!(solve(&mut a, &mut b));
        assert_eq!(b, [2.0, 3.0]);
        let mut s = [[1.0, 2.0], [2.0, 4.0]];
        assert!(!solve(&mut s, &mut [1.0, 1.0]));
    }
}
