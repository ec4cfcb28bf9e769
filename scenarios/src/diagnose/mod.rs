//! Diagnosis (issue 4): what the simulation gets wrong, the cause, and the
//! gain on data the fit did not see.
//!
//! 1. The nominal model replays every experiment (measured command in,
//!    outputs compared); residuals are normalised by the sensor noise of
//!    each channel, so a model that explains all but the noise has a cost
//!    of one per sample.
//! 2. Each candidate cause of the model's library is fitted on the
//!    estimation experiments (bounded Levenberg–Marquardt, the Jacobian
//!    columns and the causes in parallel) and evaluated on the held-out
//!    experiments.
//! 3. A cause is significant when it lowers the held-out cost by at least
//!    `noise_floor` per sample (it explains at least that share of the noise
//!    variance) and the 95 % interval of at least one of its parameters
//!    excludes the no-effect value. Causes are ranked by held-out cost plus
//!    a BIC penalty k ln(N) for their parameters.
//! 4. The best cause is then combined with each other significant one; a
//!    pair that gains another `noise_floor` on held-out data names both.
//!    A runner-up within `ambiguity` of the winner is reported as not
//!    separable with these experiments.

pub mod evaluate;

use crate::measured::Experiment;
use engine::identify::cause::Cause;
use engine::identify::fit::{confidence_interval, inflate, levenberg_marquardt, Bound, FitOptions, Scale};
use engine::sim::Model;
use evaluate::Evaluator;
use rayon::prelude::*;

/// Settings of a diagnosis.
#[derive(Clone, Debug)]
pub struct DiagnoseOptions {
    /// Indices of held-out experiments (default: the last one).
    pub holdout: Option<Vec<usize>>,
    /// Residual evaluations per fit.
    pub max_evaluations: usize,
    /// Smallest held-out gain per sample, in units of the noise variance, that counts.
    pub noise_floor: f64,
    /// Held-out cost difference per sample below which two causes are not told apart.
    pub ambiguity: f64,
    /// Only these causes (default: all of the model's).
    pub only: Option<Vec<String>>,
}

impl Default for DiagnoseOptions {
    fn default() -> Self {
        Self {
            holdout: None,
            max_evaluations: 40,
            noise_floor: 0.1,
            ambiguity: 0.05,
            only: None,
        }
    }
}

/// A fitted parameter.
#[derive(Clone, Debug)]
pub struct FittedParam {
    /// Dotted path.
    pub path: String,
    /// Fitted value.
    pub value: f64,
    /// 95 % interval.
    pub interval: (f64, f64),
    /// Value without the effect.
    pub no_effect: f64,
    /// Whether the interval covers the no-effect value.
    pub covers_no_effect: bool,
}

/// One fitted candidate (or combination).
#[derive(Clone, Debug)]
pub struct CauseResult {
    /// Cause name (`a+b` for a combination).
    pub name: String,
    /// What it is.
    pub description: String,
    /// The residual signature it explains.
    pub signature: String,
    /// Fitted parameters.
    pub params: Vec<FittedParam>,
    /// Estimation cost sum(r^2).
    pub cost_estimation: f64,
    /// Held-out cost sum(r^2).
    pub cost_heldout: f64,
    /// Held-out gain: 1 - cost_heldout / baseline held-out cost.
    pub heldout_gain: f64,
    /// Held-out cost reduction per sample, in noise-variance units.
    pub gain_over_noise: f64,
    /// Held-out cost + k ln N (ranking score).
    pub score: f64,
    /// Passes both significance tests.
    pub significant: bool,
    /// Residual evaluations spent.
    pub evaluations: usize,
}

/// Outcome of a diagnosis.
#[derive(Clone, Debug)]
pub struct Diagnosis {
    /// Experiments used for estimation and held out, by name.
    pub estimation: Vec<String>,
    /// Held-out experiment names.
    pub heldout: Vec<String>,
    /// Noise standard deviation per channel (SI).
    pub noise: Vec<(String, f64)>,
    /// Baseline estimation and held-out costs, and their sample counts.
    pub baseline: (f64, f64, usize, usize),
    /// Candidates, best first.
    pub causes: Vec<CauseResult>,
    /// The best combination of two causes, if it adds significantly.
    pub combined: Option<CauseResult>,
    /// Named causes (0, 1 or 2).
    pub named: Vec<String>,
    /// A cause that fits as well as the winner (not separable), if any.
    pub ambiguous_with: Option<String>,
    /// One-sentence verdict.
    pub verdict: String,
    /// Overrides of the final model (named causes fitted).
    pub final_overrides: Vec<(String, f64)>,
}

fn bounds_of(c: &Cause) -> Vec<Bound> {
    c.params
        .iter()
        .map(|p| Bound {
            lo: p.lo,
            hi: p.hi,
            scale: if p.log { Scale::Log } else { Scale::Linear },
        })
        .collect()
}

/// Integrated autocorrelation factor 1 + 2 sum rho_k of residuals (k up to
/// the first non-positive rho, at most 200): the variance inflation of a
/// mean over correlated samples, applied to the fitted parameters' covariance.
fn correlation_inflation(r: &[f64]) -> f64 {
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

struct Fitted {
    values: Vec<f64>,
    intervals: Vec<(f64, f64)>,
    cost_estimation: f64,
    evaluations: usize,
}

/// Fits the parameters `params` (with bounds and start values) on `est`.
fn fit(
    ev: &Evaluator,
    est: &[usize],
    paths: &[&str],
    bounds: &[Bound],
    start: &[f64],
    opts: &DiagnoseOptions,
) -> Fitted {
    let batch = |xs: &[Vec<f64>]| -> Vec<Option<Vec<f64>>> {
        xs.par_iter()
            .map(|x| {
                let o: Vec<(String, f64)> = paths
                    .iter()
                    .map(|p| p.to_string())
                    .zip(x.iter().copied())
                    .collect();
                ev.residuals(est, &o)
            })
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
    let grid = scan_grid(bounds, start);
    let costs: Vec<f64> = batch(&grid).iter().map(sum_sq).collect();
    let best = costs
        .iter()
        .enumerate()
        .min_by(|a, b| a.1.total_cmp(b.1))
        .map(|(k, _)| k)
        .unwrap_or(0);
    let mut res = levenberg_marquardt(&grid[best], bounds, &batch, &fo);
    res.evaluations += grid.len();
    let inflation = correlation_inflation(&res.residuals);
    inflate(&mut res, inflation);
    let intervals = (0..paths.len())
        .map(|i| confidence_interval(&res, i, 1.96))
        .collect();
    Fitted {
        values: res.params.clone(),
        intervals,
        cost_estimation: 2.0 * res.cost,
        evaluations: res.evaluations,
    }
}

/// Points per parameter of the start scan (fewer for more parameters, so a
/// scan costs at most ~40 replays).
fn scan_points(n: usize) -> usize {
    match n {
        1 => 13,
        2 => 6,
        _ => 1,
    }
}

/// The start point and a full-factorial grid over the bounds (log-spaced for log scales).
fn scan_grid(bounds: &[Bound], start: &[f64]) -> Vec<Vec<f64>> {
    let k = scan_points(bounds.len());
    let mut grid = vec![start.to_vec()];
    if k < 2 {
        return grid;
    }
    let axis = |b: &Bound| -> Vec<f64> {
        (0..k)
            .map(|i| {
                let u = i as f64 / (k - 1) as f64;
                match b.scale {
                    Scale::Log => b.lo * (b.hi / b.lo).powf(u),
                    Scale::Linear => b.lo + (b.hi - b.lo) * u,
                }
            })
            .collect()
    };
    let axes: Vec<Vec<f64>> = bounds.iter().map(axis).collect();
    let total = k.pow(bounds.len() as u32);
    for idx in 0..total {
        let mut rest = idx;
        let p: Vec<f64> = axes
            .iter()
            .map(|a| {
                let v = a[rest % k];
                rest /= k;
                v
            })
            .collect();
        grid.push(p);
    }
    grid
}

fn sum_sq(r: &Option<Vec<f64>>) -> f64 {
    r.as_ref()
        .map(|r| r.iter().map(|x| x * x).sum())
        .unwrap_or(f64::INFINITY)
}

/// Runs the diagnosis of `experiments` with the causes of `model`.
pub fn diagnose(
    model: &dyn Model,
    experiments: &[Experiment],
    settings: Vec<Vec<(String, f64)>>,
    opts: &DiagnoseOptions,
) -> Result<Diagnosis, String> {
    if experiments.is_empty() {
        return Err("no experiments to diagnose".into());
    }
    let ev = Evaluator::new(model, experiments, settings);
    if ev.channels.is_empty() {
        return Err(format!(
            "the measured data has none of the outputs model `{}` can be compared on",
            model.name()
        ));
    }
    let n_exp = experiments.len();
    let held: Vec<usize> = match &opts.holdout {
        Some(h) => {
            if let Some(bad) = h.iter().find(|&&i| i >= n_exp) {
                return Err(format!(
                    "held-out experiment index {bad} out of range (the data has {n_exp})"
                ));
            }
            h.clone()
        }
        None if n_exp >= 2 => vec![n_exp - 1],
        None => vec![0],
    };
    let est: Vec<usize> = (0..n_exp).filter(|i| !held.contains(i) || n_exp == 1).collect();
    let base_est = ev
        .residuals(&est, &[])
        .ok_or("the nominal model fails to replay the estimation experiments")?;
    let base_held = ev
        .residuals(&held, &[])
        .ok_or("the nominal model fails to replay the held-out experiments")?;
    let (n_est, n_held) = (base_est.len(), base_held.len());
    let (j0_est, j0_held) = (sum_sq(&Some(base_est)), sum_sq(&Some(base_held)));

    let causes: Vec<Cause> = model
        .causes()
        .into_iter()
        .filter(|c| opts.only.as_ref().is_none_or(|o| o.iter().any(|n| n == c.name)))
        .collect();
    if causes.is_empty() {
        return Err(format!(
            "model `{}` has no causes to fit (or none matched)",
            model.name()
        ));
    }
    let evaluate =
        |name: String, desc: &str, sig: &str, cause_params: Vec<(&Cause, usize)>, start: Vec<f64>| {
            let paths: Vec<&str> = cause_params.iter().map(|(c, i)| c.params[*i].path).collect();
            let bounds: Vec<Bound> = cause_params.iter().map(|(c, i)| bounds_of(c)[*i]).collect();
            let f = fit(&ev, &est, &paths, &bounds, &start, opts);
            let overrides: Vec<(String, f64)> = paths
                .iter()
                .map(|p| p.to_string())
                .zip(f.values.iter().copied())
                .collect();
            let j_held = sum_sq(&ev.residuals(&held, &overrides));
            let params: Vec<FittedParam> = cause_params
                .iter()
                .enumerate()
                .map(|(k, (c, i))| FittedParam {
                    path: c.params[*i].path.to_string(),
                    value: f.values[k],
                    interval: f.intervals[k],
                    no_effect: c.params[*i].no_effect,
                    covers_no_effect: c.covers_no_effect(*i, f.intervals[k]),
                })
                .collect();
            let gain_over_noise = (j0_held - j_held) / n_held as f64;
            let significant =
                gain_over_noise >= opts.noise_floor && params.iter().any(|p| !p.covers_no_effect);
            CauseResult {
                name,
                description: desc.to_string(),
                signature: sig.to_string(),
                params,
                cost_estimation: f.cost_estimation,
                cost_heldout: j_held,
                heldout_gain: 1.0 - j_held / j0_held,
                gain_over_noise,
                score: j_held + paths.len() as f64 * (n_held as f64).ln(),
                significant,
                evaluations: f.evaluations,
            }
        };
    let mut results: Vec<CauseResult> = causes
        .par_iter()
        .map(|c| {
            let pairs: Vec<(&Cause, usize)> = (0..c.params.len()).map(|i| (c, i)).collect();
            let start = c.params.iter().map(|p| p.start).collect();
            evaluate(c.name.to_string(), c.description, c.signature, pairs, start)
        })
        .collect();
    results.sort_by(|a, b| {
        b.significant
            .cmp(&a.significant)
            .then(a.score.total_cmp(&b.score))
    });

    let significant: Vec<&CauseResult> = results.iter().filter(|r| r.significant).collect();
    let mut named = Vec::new();
    let mut ambiguous_with = None;
    let mut combined = None;
    let mut final_overrides = Vec::new();
    if let Some(best) = significant.first() {
        named.push(best.name.clone());
        final_overrides = best.params.iter().map(|p| (p.path.clone(), p.value)).collect();
        if let Some(second) = significant.get(1) {
            if (second.cost_heldout - best.cost_heldout) / (n_held as f64) < opts.ambiguity {
                ambiguous_with = Some(second.name.clone());
            }
        }
        // Second effect: the best cause combined with each other significant one.
        let cause_of = |name: &str| {
            causes
                .iter()
                .find(|c| c.name == name)
                .expect("fitted causes come from the list")
        };
        let c1 = cause_of(&best.name);
        let pairs: Vec<CauseResult> = significant[1..]
            .par_iter()
            .map(|other| {
                let c2 = cause_of(&other.name);
                let mut cp: Vec<(&Cause, usize)> = (0..c1.params.len()).map(|i| (c1, i)).collect();
                cp.extend((0..c2.params.len()).map(|i| (c2, i)));
                let start: Vec<f64> = best
                    .params
                    .iter()
                    .map(|p| p.value)
                    .chain(other.params.iter().map(|p| p.value))
                    .collect();
                let name = format!("{}+{}", c1.name, c2.name);
                evaluate(name, c2.description, c2.signature, cp, start)
            })
            .collect();
        if let Some(pair) = pairs.into_iter().min_by(|a, b| a.score.total_cmp(&b.score)) {
            let extra = (best.cost_heldout - pair.cost_heldout) / n_held as f64;
            let second_real = pair.params[c1.params.len()..].iter().any(|p| !p.covers_no_effect);
            if extra >= opts.noise_floor && second_real {
                let second = pair.name.split('+').nth(1).unwrap_or_default().to_string();
                named.push(second);
                final_overrides = pair.params.iter().map(|p| (p.path.clone(), p.value)).collect();
                ambiguous_with = None;
            }
            combined = Some(pair);
        }
    }
    let verdict = match (named.as_slice(), &ambiguous_with) {
        ([], _) => format!(
            "no significant discrepancy: no cause gains {:.2} noise variances per held-out sample (baseline {:.2} per sample)",
            opts.noise_floor,
            j0_held / n_held as f64
        ),
        ([one], Some(other)) => format!(
            "{one} or {other}: both explain the discrepancy equally well; these experiments cannot tell them apart"
        ),
        ([one], None) => format!("{one}: {}", results[0].description),
        ([a, b], _) => format!("{a} and {b}: two effects, each significant on held-out data"),
        _ => unreachable!("at most two named causes"),
    };
    Ok(Diagnosis {
        estimation: est.iter().map(|&i| ev.name(i).to_string()).collect(),
        heldout: held.iter().map(|&i| ev.name(i).to_string()).collect(),
        noise: ev.channels.clone(),
        baseline: (j0_est, j0_held, n_est, n_held),
        causes: results,
        combined,
        named,
        ambiguous_with,
        verdict,
        final_overrides,
    })
}
