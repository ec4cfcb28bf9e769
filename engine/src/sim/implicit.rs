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

/// Verwer et al.'s two-stage Rosenbrock method ROS2 (Verwer, Spee, Blom,
/// Hundsdorfer 1999, SIAM J. Sci. Comput. 20(4) 1456-1480, eq. 2.2 with
/// gamma = 1 + 1/sqrt(2)) for small stiff systems with an input that moves
/// within the step:
///
/// (I - gamma h J) k1 = f(t_n, x_n) + gamma h f_t,
/// (I - gamma h J) k2 = f(t_n + h, x_n + h k1) - 2 k1 - gamma h f_t,
/// x_{n+1} = x_n + h (3 k1 + k2) / 2,
///
/// J = df/dx and f_t = df/dt by forward differences. Second order for any
/// J (a W-method, so the difference Jacobian keeps the order) and L-stable,
/// like [`LinearlyImplicitEuler`] at its stiff limit; one Jacobian, one
/// factorisation used twice and N + 3 rate evaluations per step (N + 1 for
/// the Euler).
#[derive(Clone, Copy, Debug)]
pub struct Rosenbrock2<const N: usize> {
    /// Per-state scale for the finite-difference perturbation (e.g. 1e5 Pa for pressures).
    pub scale: [f64; N],
}

/// gamma = 1 + 1/sqrt(2) of ROS2 (its L-stable choice).
const ROS2_GAMMA: f64 = 1.0 + std::f64::consts::FRAC_1_SQRT_2;

impl<const N: usize> Rosenbrock2<N> {
    /// Advances `x` by `h`. `f(s, x)` is the rate at the fraction `s` in
    /// [0, 1] of the step (0: its start, 1: its end; the inputs at that time).
    /// Returns `false` if the linear system was singular (the state is then
    /// left unchanged).
    #[inline]
    #[allow(clippy::needless_range_loop)] // index form mirrors the stage formulas
    pub fn step(&self, x: &mut [f64; N], h: f64, mut f: impl FnMut(f64, &[f64; N]) -> [f64; N]) -> bool {
        let f0 = f(0.0, x);
        let f_end = f(1.0, x);
        let gh = ROS2_GAMMA * h;
        let mut a = [[0.0; N]; N];
        for j in 0..N {
            let delta = 1e-7 * x[j].abs().max(self.scale[j]);
            let mut xp = *x;
            xp[j] += delta;
            let fj = f(0.0, &xp);
            for i in 0..N {
                a[i][j] = -gh * (fj[i] - f0[i]) / delta;
            }
            a[j][j] += 1.0;
        }
        let Some(lu) = Lu::factor(a) else {
            return false;
        };
        // h f_t = f(t_n + h, x_n) - f(t_n, x_n). (With J = 0 the second-order
        // condition on the inputs' rate, 3/2 gamma + (1 - 2 gamma + c gamma)/2
        // = 1/2, asks for c = -1 in k2's f_t term.)
        let mut k1 = [0.0; N];
        for i in 0..N {
            k1[i] = f0[i] + ROS2_GAMMA * (f_end[i] - f0[i]);
        }
        lu.solve(&mut k1);
        let mut x1 = *x;
        for i in 0..N {
            x1[i] += h * k1[i];
        }
        let f1 = f(1.0, &x1);
        let mut k2 = [0.0; N];
        for i in 0..N {
            k2[i] = f1[i] - 2.0 * k1[i] - ROS2_GAMMA * (f_end[i] - f0[i]);
        }
        lu.solve(&mut k2);
        if !k2.iter().all(|k| k.is_finite()) {
            return false;
        }
        for i in 0..N {
            x[i] += 0.5 * h * (3.0 * k1[i] + k2[i]);
        }
        true
    }
}

/// The hydraulic integrator of a model, chosen by its order.
#[derive(Clone, Copy, Debug)]
pub enum StiffScheme<const N: usize> {
    /// [`LinearlyImplicitEuler`], the inputs taken at the step's end.
    Euler(LinearlyImplicitEuler<N>),
    /// [`Rosenbrock2`], the inputs moving within the step.
    Rosenbrock2(Rosenbrock2<N>),
}

impl<const N: usize> StiffScheme<N> {
    /// Order 1 ([`LinearlyImplicitEuler`]) or 2 ([`Rosenbrock2`]), with the
    /// finite-difference scales `scale`.
    pub fn of_order(order: usize, scale: [f64; N]) -> Self {
        if order >= 2 {
            Self::Rosenbrock2(Rosenbrock2 { scale })
        } else {
            Self::Euler(LinearlyImplicitEuler { scale })
        }
    }

    /// The scheme's order of accuracy (1 or 2).
    pub fn order(&self) -> usize {
        match self {
            Self::Euler(_) => 1,
            Self::Rosenbrock2(_) => 2,
        }
    }

    /// Advances `x` by `h`; `f(s, x)` is the rate with the inputs at the
    /// fraction `s` in [0, 1] of the step. Returns `false` if the linear
    /// system was singular (the state is then left unchanged).
    #[inline]
    pub fn step(&self, x: &mut [f64; N], h: f64, mut f: impl FnMut(f64, &[f64; N]) -> [f64; N]) -> bool {
        match self {
            Self::Euler(e) => e.step(x, h, |x| f(1.0, x)),
            Self::Rosenbrock2(r) => r.step(x, h, f),
        }
    }
}

/// An LU factorisation with partial pivoting of a small dense matrix.
struct Lu<const N: usize> {
    a: [[f64; N]; N],
    perm: [usize; N],
}

impl<const N: usize> Lu<N> {
    /// Factors `a`; `None` when it is singular.
    #[allow(clippy::needless_range_loop)]
    fn factor(mut a: [[f64; N]; N]) -> Option<Self> {
        let mut perm = [0; N];
        for k in 0..N {
            let mut p = k;
            for i in k + 1..N {
                if a[i][k].abs() > a[p][k].abs() {
                    p = i;
                }
            }
            if a[p][k] == 0.0 || !a[p][k].is_finite() {
                return None;
            }
            a.swap(k, p);
            perm[k] = p;
            for i in k + 1..N {
                let m = a[i][k] / a[k][k];
                a[i][k] = m;
                for j in k + 1..N {
                    a[i][j] -= m * a[k][j];
                }
            }
        }
        Some(Lu { a, perm })
    }

    /// Solves `A x = b` in place.
    #[allow(clippy::needless_range_loop)]
    fn solve(&self, b: &mut [f64; N]) {
        // P b, then L y = P b (the multipliers were swapped with their rows), then U x = y.
        for k in 0..N {
            b.swap(k, self.perm[k]);
        }
        for k in 0..N {
            for i in k + 1..N {
                b[i] -= self.a[i][k] * b[k];
            }
        }
        for k in (0..N).rev() {
            let mut s = b[k];
            for j in k + 1..N {
                s -= self.a[k][j] * b[j];
            }
            b[k] = s / self.a[k][k];
        }
    }
}

/// Solves `a x = b` in place (x returned in `b`) by Gaussian elimination with
/// partial pivoting. Returns `false` when `a` is singular (`a` is then
/// left as it was; else it holds the factors).
#[inline]
pub fn solve<const N: usize>(a: &mut [[f64; N]; N], b: &mut [f64; N]) -> bool {
    match Lu::factor(*a) {
        Some(lu) => {
            lu.solve(b);
            *a = lu.a;
            true
        }
        None => false,
    }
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

    /// ROS2 on the harmonic oscillator: second order (the error falls 4x
    /// per halving; the Euler's 2x), with the difference Jacobian.
    #[test]
    fn rosenbrock2_is_second_order() {
        let run = |scheme: StiffScheme<2>, h: f64| {
            let mut x = [1.0, 0.0];
            for _ in 0..(1.0 / h).round() as usize {
                assert!(scheme.step(&mut x, h, |_, x| [x[1], -x[0]]));
            }
            x[0] - 1f64.cos()
        };
        for order in [1, 2] {
            let scheme = StiffScheme::of_order(order, [1.0, 1.0]);
            let (e1, e2) = (run(scheme, 1e-2), run(scheme, 5e-3));
            let measured = (e1 / e2).abs().log2();
            assert!(
                (measured - order as f64).abs() < 0.1,
                "order {order}: measured {measured}"
            );
        }
    }

    /// A decay towards an input moving within the step, x' = lambda (x - sin t),
    /// x(0) = 0. Non-stiff (lambda = -1): ROS2 is second order through the
    /// input (its f_t terms and the input at the stage times); without the
    /// f_t terms it is first order (measured 0.99). Stiff (lambda = -50,
    /// h |lambda| = 1 and 0.5): ROS2's stage order 1 reduces the order
    /// (Hairer & Wanner II, IV.15; measured 1.33), the error stays below
    /// 1e-4 (measured 4.9e-5 at h = 0.01; 3.6e-3 without the f_t terms).
    /// And it damps the stiff mode at h |lambda| = 100, as
    /// an L-stable scheme must.
    #[test]
    fn rosenbrock2_follows_a_moving_input_and_is_l_stable() {
        let ros2 = Rosenbrock2 { scale: [1.0] };
        let error = |lambda: f64, h: f64| {
            let w2 = lambda * lambda + 1.0;
            let forced = |t: f64| lambda * (lambda * t.sin() + t.cos()) / w2;
            let exact = forced(1.0) - forced(0.0) * lambda.exp();
            let mut x = [0.0];
            for k in 0..(1.0 / h).round() as usize {
                let t0 = k as f64 * h;
                assert!(ros2.step(&mut x, h, |s, x| [lambda * (x[0] - (t0 + s * h).sin())]));
            }
            x[0] - exact
        };
        let (e1, e2) = (error(-1.0, 2e-2), error(-1.0, 1e-2));
        let measured = (e1 / e2).abs().log2();
        assert!(
            (measured - 2.0).abs() < 0.1,
            "measured order {measured} ({e1:e}, {e2:e})"
        );
        let stiff = error(-50.0, 1e-2);
        assert!(stiff.abs() < 1e-4, "stiff error {stiff:e}");
        // Stiff limit: one step of h = 100/|lambda| from x = 1 with the input 0.
        let mut x = [1.0];
        assert!(ros2.step(&mut x, 2.0, |_, x| [-50.0 * x[0]]));
        assert!(x[0].abs() < 0.02, "stiff mode not damped: {}", x[0]);
    }

    #[test]
    fn lu_solves_like_gaussian_elimination() {
        let a = [[0.0, 2.0, 1.0], [1.0, -1.0, 4.0], [3.0, 0.5, -2.0]];
        let lu = Lu::factor(a).unwrap();
        let mut x = [1.0, 2.0, 3.0];
        lu.solve(&mut x);
        let (mut a2, mut b2) = (a, [1.0, 2.0, 3.0]);
        assert!(solve(&mut a2, &mut b2));
        for i in 0..3 {
            assert!((x[i] - b2[i]).abs() < 1e-12, "{x:?} against {b2:?}");
        }
        assert!(Lu::factor([[1.0, 2.0], [2.0, 4.0]]).is_none());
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
