//! The Complex-RF method for bounded minimisation without derivatives.
//!
//! A "complex" of k points (default 2n for n variables, paper III §5.2, at
//! least [`MIN_POINTS`])
//! starts uniformly at random inside the bounds. Each iteration:
//! 1. forgetting: every stored objective value rises by Kf (f_max - f_min),
//!    Kf = 1 - (alpha/2)^(gamma/k), so old points age and a noisy or drifting
//!    objective cannot keep a lucky point forever (gamma = 0: plain Box);
//! 2. the worst point is reflected through the centroid of the others,
//!    x_new = c + alpha (c - x_worst), alpha = 1.3 (Box), plus a random
//!    factor rfak (hi - lo) d (r - 1/2), d the complex's largest normalised
//!    spread, r uniform, so the complex does not collapse onto a line;
//!    clamped to the bounds;
//! 3. while the new point is still the worst, it moves halfway towards a
//!    blend of the centroid and the best point, x = (c (1 - a) + x_best a +
//!    x)/2 + the random factor, a = 1 - exp(-m/5) after m retries (the blend
//!    shifts to the best point the longer it fails); while no point of the
//!    complex is feasible (every value non-finite, or at or above the
//!    [`ComplexRf::penalty`] level) it is drawn afresh.
//!
//! It stops when the objective's spread (max - min, relative to max |f|,
//! with an absolute floor) or the complex's normalised spread falls below
//! its tolerance, or after `max_evaluations`. A complex with no feasible
//! point is never taken as converged (its flat values say nothing). Deterministic for a given
//! uniform stream. The initial complex is evaluated as one batch (the place
//! to run it in parallel, [`minimize`]'s `evaluate_batch`); the method is
//! sequential after that.
//!
//! Written from the method's description (and the structure of Hopsan's
//! implementation, its retraction rule and forgetting factor), not copied.

/// Fewest points of the default complex: with 2 points (n = 1) a
/// retraction towards the best point collapses the complex onto it
/// (measured: a 1-D quadratic stopped at 0.26 instead of 0.4).
pub const MIN_POINTS: usize = 4;

/// Settings of the method.
#[derive(Clone, Debug, PartialEq)]
pub struct ComplexRf {
    /// Reflection coefficient alpha [-] (Box: 1.3).
    pub alpha: f64,
    /// Random factor rfak [-] (Krus and Andersson: ~0.3).
    pub random_factor: f64,
    /// Forgetting factor gamma [-] (0: none; ~0.3 for noisy objectives).
    pub forgetting: f64,
    /// Points in the complex; `None`: 2 n, at least [`MIN_POINTS`] (never below n + 1).
    pub points: Option<usize>,
    /// Most objective evaluations.
    pub max_evaluations: usize,
    /// Convergence: relative spread of the objective values.
    pub tol_f: f64,
    /// Convergence: normalised spread of the points.
    pub tol_x: f64,
    /// The objective value of a design that violates a constraint, when the
    /// caller penalises by a fixed value (paper III §5.2.1: error 1);
    /// values at or above it count as infeasible. `None`: only non-finite
    /// values do. Without it, a complex drawn wholly in the infeasible
    /// region is flat at the penalty and "converges" at once (measured: 4
    /// evaluations on paper III's DCV concept with a CBV-opening limit).
    pub penalty: Option<f64>,
}

impl Default for ComplexRf {
    fn default() -> Self {
        Self {
            alpha: 1.3,
            random_factor: 0.3,
            forgetting: 0.3,
            points: None,
            max_evaluations: 1000,
            tol_f: 1e-6,
            tol_x: 1e-5,
            penalty: None,
        }
    }
}

/// One evaluated design.
#[derive(Clone, Debug, PartialEq)]
pub struct Evaluation {
    /// Iteration it was made in (0: the initial complex).
    pub iteration: usize,
    /// The design variables.
    pub x: Vec<f64>,
    /// Its objective value.
    pub f: f64,
}

/// Why and where the method stopped.
#[derive(Clone, Debug, PartialEq)]
pub struct Outcome {
    /// Best design found.
    pub best: Vec<f64>,
    /// Its objective value (as evaluated, without forgetting).
    pub best_f: f64,
    /// Every evaluation, in order.
    pub history: Vec<Evaluation>,
    /// `true` if a tolerance was met, `false` if the evaluations ran out.
    pub converged: bool,
}

/// Minimises `f` over the box [`lo`, `hi`] (each lo < hi). `evaluate_batch`
/// evaluates the initial complex (may run in parallel; it must return one
/// value per point, in order); `f` evaluates single points afterwards;
/// `uniform` draws in [0, 1). Non-finite objective values count as +inf
/// (a failed design is the worst).
pub fn minimize(
    opts: &ComplexRf,
    lo: &[f64],
    hi: &[f64],
    mut evaluate_batch: impl FnMut(&[Vec<f64>]) -> Vec<f64>,
    mut f: impl FnMut(&[f64]) -> f64,
    mut uniform: impl FnMut() -> f64,
) -> Outcome {
    let n = lo.len();
    assert!(n > 0 && hi.len() == n, "one bound pair per variable");
    let k = opts.points.unwrap_or((2 * n).max(MIN_POINTS)).max(n + 1);
    let clean = |v: f64| if v.is_finite() { v } else { f64::INFINITY };
    let infeasible = |v: f64| !v.is_finite() || opts.penalty.is_some_and(|p| v >= p);
    let span: Vec<f64> = (0..n).map(|j| hi[j] - lo[j]).collect();
    let clamp = |x: &mut [f64]| {
        for j in 0..n {
            x[j] = x[j].clamp(lo[j], hi[j]);
        }
    };
    let mut xs: Vec<Vec<f64>> = (0..k)
        .map(|_| (0..n).map(|j| lo[j] + uniform() * span[j]).collect())
        .collect();
    let values = evaluate_batch(&xs);
    assert_eq!(values.len(), k, "one value per point");
    let mut fs: Vec<f64> = values.into_iter().map(clean).collect();
    let mut raw = fs.clone();
    let mut history: Vec<Evaluation> = xs
        .iter()
        .zip(&raw)
        .map(|(x, &v)| Evaluation {
            iteration: 0,
            x: x.clone(),
            f: v,
        })
        .collect();
    let kf = 1.0 - (opts.alpha / 2.0).powf(opts.forgetting / k as f64);
    let worst = |fs: &[f64]| (0..fs.len()).max_by(|&a, &b| fs[a].total_cmp(&fs[b])).unwrap();
    let best = |fs: &[f64]| (0..fs.len()).min_by(|&a, &b| fs[a].total_cmp(&fs[b])).unwrap();
    let spread = |xs: &[Vec<f64>]| -> f64 {
        (0..n)
            .map(|j| {
                let (a, b) = xs.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
                    (a.min(x[j]), b.max(x[j]))
                });
                (b - a) / span[j]
            })
            .fold(0.0, f64::max)
    };
    let mut converged = false;
    let mut iteration = 0;
    while history.len() < opts.max_evaluations {
        iteration += 1;
        let (fmax, fmin) = (raw[worst(&raw)], raw[best(&raw)]);
        let scale = fmax.abs().max(fmin.abs()).max(1e-300);
        let any_feasible = !raw.iter().all(|&v| infeasible(v));
        if any_feasible
            && ((fmax.is_finite() && (fmax - fmin) <= opts.tol_f * scale) || spread(&xs) <= opts.tol_x)
        {
            converged = true;
            break;
        }
        // 1. Forgetting.
        let (gmax, gmin) = (fs[worst(&fs)], fs[best(&fs)]);
        if gmax.is_finite() {
            for g in fs.iter_mut() {
                *g += kf * (gmax - gmin);
            }
        }
        // 2. Reflection of the worst through the centroid of the others.
        let w = worst(&fs);
        let centroid: Vec<f64> = (0..n)
            .map(|j| {
                xs.iter()
                    .enumerate()
                    .filter(|(i, _)| *i != w)
                    .map(|(_, x)| x[j])
                    .sum::<f64>()
                    / (k - 1) as f64
            })
            .collect();
        let d = spread(&xs);
        let mut x: Vec<f64> = (0..n)
            .map(|j| {
                centroid[j]
                    + opts.alpha * (centroid[j] - xs[w][j])
                    + opts.random_factor * span[j] * d * (uniform() - 0.5)
            })
            .collect();
        clamp(&mut x);
        let mut retries = 0usize;
        loop {
            let v = clean(f(&x));
            history.push(Evaluation {
                iteration,
                x: x.clone(),
                f: v,
            });
            xs[w] = x.clone();
            fs[w] = v;
            raw[w] = v;
            if worst(&fs) != w || history.len() >= opts.max_evaluations {
                break;
            }
            if raw.iter().all(|&g| infeasible(g)) {
                // Nothing feasible yet: no direction to move in, draw afresh.
                x = (0..n).map(|j| lo[j] + uniform() * span[j]).collect();
                continue;
            }
            // 3. Still the worst: towards the centroid, then the best point.
            retries += 1;
            let a = 1.0 - (-(retries as f64) / 5.0).exp();
            let b = best(&fs);
            let d = spread(&xs);
            x = (0..n)
                .map(|j| {
                    0.5 * (centroid[j] * (1.0 - a) + xs[b][j] * a + x[j])
                        + opts.random_factor * span[j] * d * (uniform() - 0.5)
                })
                .collect();
            clamp(&mut x);
        }
    }
    let b = best(&raw);
    Outcome {
        best: xs[b].clone(),
        best_f: raw[b],
        history,
        converged,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// splitmix64 uniforms for the tests.
    fn stream(seed: u64) -> impl FnMut() -> f64 {
        let mut s = seed;
        move || {
            s = s.wrapping_add(0x9E37_79B9_7F4A_7C15);
            let mut z = s;
            z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
            ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
        }
    }

    fn run(f: fn(&[f64]) -> f64, lo: &[f64], hi: &[f64], seed: u64, opts: &ComplexRf) -> Outcome {
        minimize(
            opts,
            lo,
            hi,
            |xs| xs.iter().map(|x| f(x)).collect(),
            f,
            stream(seed),
        )
    }

    fn rosenbrock(x: &[f64]) -> f64 {
        (1.0 - x[0]).powi(2) + 100.0 * (x[1] - x[0] * x[0]).powi(2)
    }

    /// Rosenbrock's valley in 2-D from 20 seeds: the best point within
    /// 0.05 of (1, 1) in 19 or more (a derivative-free method on the
    /// banana; Box's complex is known to stall in its valley sometimes).
    #[test]
    fn finds_the_rosenbrock_minimum() {
        let opts = ComplexRf {
            max_evaluations: 3000,
            tol_f: 1e-12,
            tol_x: 1e-8,
            ..ComplexRf::default()
        };
        let good = (0..20)
            .filter(|&s| {
                let o = run(rosenbrock, &[-2.0, -1.0], &[2.0, 3.0], s, &opts);
                o.history
                    .iter()
                    .all(|e| e.x[0] >= -2.0 && e.x[0] <= 2.0 && e.x[1] >= -1.0 && e.x[1] <= 3.0)
                    && (o.best[0] - 1.0).hypot(o.best[1] - 1.0) < 0.05
            })
            .count();
        assert!(good >= 19, "{good} of 20 seeds");
    }

    /// An implicitly constrained problem (Himmelblau's test problem style,
    /// solved by hand with the KKT conditions): minimise (x − 2)² + (y − 1)²
    /// subject to x² − y <= 0 and x + y <= 2 on [−3, 3]²; both constraints
    /// are active at the optimum (1, 1), f = 1 (multipliers 2/3 and 2/3 > 0).
    /// Constraints enter as a penalty 1e3 × violation², as the optimisation
    /// files' `penalty` mode does; the best point lies within 0.02 of
    /// (1, 1) for 19 of 20 seeds.
    #[test]
    fn finds_the_optimum_of_a_constrained_problem() {
        let f = |x: &[f64]| {
            let g1 = (x[0] * x[0] - x[1]).max(0.0);
            let g2 = (x[0] + x[1] - 2.0).max(0.0);
            (x[0] - 2.0).powi(2) + (x[1] - 1.0).powi(2) + 1e3 * (g1 * g1 + g2 * g2)
        };
        let opts = ComplexRf {
            max_evaluations: 3000,
            tol_f: 1e-12,
            tol_x: 1e-9,
            ..ComplexRf::default()
        };
        let good = (0..20)
            .filter(|&s| {
                let o = run(f, &[-3.0, -3.0], &[3.0, 3.0], s, &opts);
                (o.best[0] - 1.0).hypot(o.best[1] - 1.0) < 0.02
            })
            .count();
        assert!(good >= 19, "{good} of 20 seeds");
    }

    /// A minimum on a bound (x = 0 of [0, 1] x [0, 1]) is reached, and the
    /// same seed gives the same history.
    #[test]
    fn bounded_minimum_and_determinism() {
        let f = |x: &[f64]| x[0] + (x[1] - 0.3).powi(2);
        let opts = ComplexRf {
            max_evaluations: 400,
            ..ComplexRf::default()
        };
        let a = minimize(
            &opts,
            &[0.0, 0.0],
            &[1.0, 1.0],
            |xs| xs.iter().map(|x| f(x)).collect(),
            f,
            stream(3),
        );
        let b = minimize(
            &opts,
            &[0.0, 0.0],
            &[1.0, 1.0],
            |xs| xs.iter().map(|x| f(x)).collect(),
            f,
            stream(3),
        );
        assert_eq!(a, b);
        assert!(a.best[0] < 1e-3 && (a.best[1] - 0.3).abs() < 1e-2, "{:?}", a.best);
    }

    /// With a unit penalty (paper III §5.2.1) and a feasible region of 1 %
    /// of the box (x, y in [0.9, 1]), the initial complex is almost surely
    /// all at the penalty. Declared as `penalty`, the method keeps drawing
    /// until it finds the region (20 of 20 seeds) and then the minimum in it
    /// (at (0.9, 0.9), f = 0.45) for at least 15; undeclared, it stops at
    /// its initial complex (the flat values look converged).
    #[test]
    fn a_declared_penalty_level_is_not_convergence() {
        let f = |x: &[f64]| {
            if x[0] >= 0.9 && x[1] >= 0.9 {
                0.25 * (x[0] + x[1])
            } else {
                1.0
            }
        };
        let found = |penalty: Option<f64>| {
            let opts = ComplexRf {
                max_evaluations: 2000,
                penalty,
                ..ComplexRf::default()
            };
            (0..20)
                .map(|s| run(f, &[0.0, 0.0], &[1.0, 1.0], s, &opts).best_f)
                .collect::<Vec<_>>()
        };
        let (with, without) = (found(Some(1.0)), found(None));
        let feasible = with.iter().filter(|&&f| f < 1.0).count();
        let minimum = with.iter().filter(|&&f| f < 0.451).count();
        assert!(
            feasible == 20 && minimum >= 15,
            "{with:?} with the penalty declared"
        );
        // Measured: 16 of 20 at the minimum; the other 4 collapse onto the
        // corner (1, 1), f = 0.5, a bound the reflections clamp to.
        assert!(without.iter().all(|&f| f == 1.0), "{without:?} without");
    }

    /// A failed design (NaN) is treated as the worst and avoided.
    #[test]
    fn failed_designs_are_the_worst() {
        let f = |x: &[f64]| {
            if x[0] > 0.5 {
                f64::NAN
            } else {
                (x[0] - 0.4).powi(2)
            }
        };
        let opts = ComplexRf {
            max_evaluations: 300,
            ..ComplexRf::default()
        };
        let o = minimize(
            &opts,
            &[0.0],
            &[1.0],
            |xs| xs.iter().map(|x| f(x)).collect(),
            f,
            stream(9),
        );
        assert!((o.best[0] - 0.4).abs() < 1e-2 && o.best_f.is_finite(), "{o:?}");
    }
}
