//! Tests of the parent module.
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

/// After a rejected trial the next evaluated trial is at most half as long
/// (`SHRINK_AFTER_REJECTION`): no evaluation is spent on (almost) the point
/// just rejected. The cost has a ripple (a simulation's discrete events
/// make it so) that rejects steps, and λ starts tiny, as it is after a run
/// of accepted steps; Nielsen's raises alone (×2, ×4, ...) would then
/// retry the rejected point to ten digits.
#[test]
fn a_rejected_trial_is_not_repeated() {
    let points = RefCell::new(Vec::<f64>::new());
    let f = |b: &[Vec<f64>]| {
        points.borrow_mut().extend(b.iter().map(|p| p[0]));
        b.iter()
            .map(|p| Some(vec![10.0 * (p[0] - 1.0) + 2.0 * (5.0 * p[0]).sin(), 0.1 * p[0]]))
            .collect()
    };
    let bounds = vec![Bound::linear(-5.0, 5.0)];
    let opts = FitOptions {
        max_evaluations: 100,
        initial_lambda: 1e-12,
        ..Default::default()
    };
    let res = levenberg_marquardt(&[-4.0], &bounds, &f, &opts);
    let points = points.into_inner();
    let closest = points
        .windows(2)
        .map(|w| (w[0] - w[1]).abs())
        .fold(f64::INFINITY, f64::min);
    println!(
        "{} evaluations, closest consecutive {closest:.3e} ({})",
        points.len(),
        res.message
    );
    assert!(
        closest > 1e-6,
        "an evaluation {closest:.3e} from the one before: {points:?}"
    );
    assert!(res.converged, "{}", res.message);
}

/// A straight line `a + b s`, `s` in [0, 1] over `len` samples, plus AR(1)
/// noise of coefficient `rho` and unit marginal variance; fitted by
/// [`levenberg_marquardt`] with `channels` identical copies of the record.
fn line_through_ar1(rho: f64, len: usize, channels: usize, seed: u64) -> FitResult {
    let mut rng = Lcg(seed.wrapping_mul(0x9E3779B97F4A7C15).wrapping_add(777));
    let innovation = (1.0 - rho * rho).sqrt();
    let mut e = rng.normal();
    let y: Vec<f64> = (0..len)
        .map(|k| {
            if k > 0 {
                e = rho * e + innovation * rng.normal();
            }
            1.0 + 2.0 * (k as f64 / len as f64) + e
        })
        .collect();
    let f = batch(|p: &[f64]| {
        let one: Vec<f64> = (0..len)
            .map(|k| p[0] + p[1] * (k as f64 / len as f64) - y[k])
            .collect();
        Some(one.repeat(channels))
    });
    let bounds = [Bound::linear(-10.0, 10.0), Bound::linear(-10.0, 10.0)];
    let opts = FitOptions {
        tolerance: 1e-12,
        ..FitOptions::default()
    };
    levenberg_marquardt(&[0.0, 0.0], &bounds, &f, &opts)
}

/// Residuals correlated in time (an AR(1) with ρ = 0.9, as a slow
/// model-form misfit is): the classical `s² (JᵀJ)⁻¹` makes the slope's
/// standard error √((1+ρ)/(1−ρ)) ≈ 4.4 times too small, so its 95 %
/// interval covers the true slope about 35 % of the time; the HAC sandwich
/// must come near 95 %. Bartlett's kernel at Andrews' bandwidth (~65 lags
/// here) underestimates the long-run variance by about 2ρ/((1−ρ²)(L+1)) ≈
/// 15 %, so coverage ≈ 93 %; 300 replications give a binomial standard
/// deviation of 1.5 %, and 0.85 is five of them below.
#[test]
fn hac_intervals_cover_under_correlated_residuals() {
    let reps = 300;
    let (mut classical, mut robust) = (0, 0);
    for seed in 0..reps {
        let res = line_through_ar1(0.9, 2000, 1, seed);
        let hac = hac_covariance(
            &res,
            ResidualLayout {
                channels: 1,
                segments: &[2000],
            },
        )
        .expect("a HAC covariance");
        assert!(hac.bandwidth > 20 && hac.bandwidth <= 500, "{}", hac.bandwidth);
        let err = (res.params[1] - 2.0).abs();
        classical += usize::from(err < 1.96 * res.std_errors[1]);
        robust += usize::from(err < 1.96 * hac.std_errors[1]);
    }
    let (classical, robust) = (classical as f64 / reps as f64, robust as f64 / reps as f64);
    eprintln!("95 % interval coverage: classical {classical}, HAC {robust}");
    assert!(classical < 0.6, "classical coverage {classical}");
    assert!(robust > 0.85, "HAC coverage {robust} (classical {classical})");
}

/// White residuals: the sandwich estimates the same variance as `s² (JᵀJ)⁻¹`
/// (the mean ratio of the slope's standard errors within 10 %; Bartlett at
/// a small bandwidth adds a few per cent of sampling spread).
#[test]
fn hac_equals_the_classical_covariance_for_white_residuals() {
    let reps = 100;
    let mut ratio = 0.0;
    for seed in 0..reps {
        let res = line_through_ar1(0.0, 2000, 1, seed);
        let layout = ResidualLayout {
            channels: 1,
            segments: &[1000, 1000],
        };
        let hac = hac_covariance(&res, layout).expect("a HAC covariance");
        ratio += hac.std_errors[1] / res.std_errors[1] / reps as f64;
    }
    eprintln!("mean HAC / classical standard error {ratio}");
    assert!((ratio - 1.0).abs() < 0.1, "mean HAC / classical {ratio}");
}

/// Channels sharing one misfit at each sample are one piece of
/// information, not several: a record repeated in two channels leaves the
/// HAC standard errors as they are (up to m/(m−n), 1e-3 here), while the
/// classical ones shrink by √2.
#[test]
fn a_repeated_channel_adds_no_information_to_hac() {
    let one = line_through_ar1(0.5, 1000, 1, 3);
    let two = line_through_ar1(0.5, 1000, 2, 3);
    let hac = |res: &FitResult, channels| {
        hac_covariance(
            res,
            ResidualLayout {
                channels,
                segments: &[1000],
            },
        )
        .unwrap()
        .std_errors[1]
    };
    let (h1, h2) = (hac(&one, 1), hac(&two, 2));
    assert!((h2 / h1 - 1.0).abs() < 1e-3, "{h1} {h2}");
    let classical = one.std_errors[1] / two.std_errors[1];
    assert!((classical - 2f64.sqrt()).abs() < 0.01, "{classical}");
    // A layout that does not match the residuals gives no covariance.
    assert!(hac_covariance(
        &two,
        ResidualLayout {
            channels: 1,
            segments: &[1000]
        }
    )
    .is_none());
}
