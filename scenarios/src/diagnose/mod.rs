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
pub mod fitting;
pub mod offsets;
pub mod sanity;

use crate::measured::{ChannelSpec, Experiment};
use engine::identify::cause::Cause;
use engine::identify::fit::{Bound, Scale};
use engine::sim::Model;
use evaluate::Evaluator;
use fitting::{fit, sum_sq};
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
    /// Standard uncertainty of the initial stroke [m]: a stroke sensor's
    /// calibration offset cannot be told from another initial state, so its
    /// effect on the fitted parameters is added to their intervals.
    /// Assumption: 0.1 mm, the absolute accuracy of a cylinder position sensor.
    pub initial_uncertainty: f64,
    /// The measured channels as declared in the channel map (column and
    /// unit), for the unit checks' messages; empty: the model's channel
    /// names in SI units.
    pub channels: Vec<ChannelSpec>,
}

impl Default for DiagnoseOptions {
    fn default() -> Self {
        Self {
            holdout: None,
            max_evaluations: 40,
            noise_floor: 0.1,
            ambiguity: 0.05,
            only: None,
            initial_uncertainty: 1e-4,
            channels: Vec::new(),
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
    /// What the user should know about the data or the validation, e.g.
    /// that a single experiment was judged on its own estimation data.
    pub warnings: Vec<String>,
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
    if settings.len() != experiments.len() {
        return Err(format!(
            "{} settings for {} experiments; give one (possibly empty) list per experiment",
            settings.len(),
            experiments.len()
        ));
    }
    let ev = Evaluator::new(model, experiments, settings.clone());
    if ev.channels.is_empty() {
        return Err(format!(
            "the measured data has none of the outputs model `{}` can be compared on",
            model.name()
        ));
    }
    let mut warnings = Vec::new();
    let (est, held) = split_holdout(experiments, opts.holdout.as_deref(), &mut warnings)?;
    // The nominal model must replay every experiment; its own error (an
    // unknown parameter path, a value out of range) is the message.
    let replay_nominal = |i: usize| {
        ev.replay_checked(i, &[]).map_err(|e| {
            format!(
                "the nominal model fails to replay experiment `{}`: {e}",
                ev.name(i)
            )
        })
    };
    let nominal = est
        .iter()
        .map(|&i| replay_nominal(i))
        .collect::<Result<Vec<_>, _>>()?;
    for &i in &held {
        replay_nominal(i)?;
    }
    sanity::check_scales(&ev, model, &est, &nominal, &opts.channels, &mut warnings)?;
    // Baseline: the nominal model, sensor offsets estimated on the estimation
    // experiments (nuisance parameters of every model) and kept for held-out.
    let (base_est, offsets0) = ev
        .residuals(&est, &[], None)
        .ok_or("the nominal model fails to replay the estimation experiments")?;
    let (base_held, _) = ev
        .residuals(&held, &[], Some(&offsets0))
        .ok_or("the nominal model fails to replay the held-out experiments")?;
    sanity::check_offsets(&ev, model, &offsets0, &settings[est[0]], &opts.channels)?;
    for (what, r, which) in [("estimation", &base_est, &est), ("held-out", &base_held, &held)] {
        if r.is_empty() {
            let names: Vec<&str> = which.iter().map(|&i| ev.name(i)).collect();
            return Err(format!(
                "the {what} experiments ({}) have no unmasked samples to compare; every sample is masked (gaps, outliers)",
                names.join(", ")
            ));
        }
    }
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
    let evaluate = |name: String,
                    desc: &str,
                    sig: &str,
                    cause_params: Vec<(&Cause, usize)>,
                    start: Vec<f64>,
                    scan_from: usize| {
        let paths: Vec<&str> = cause_params.iter().map(|(c, i)| c.params[*i].path).collect();
        let bounds: Vec<Bound> = cause_params.iter().map(|(c, i)| bounds_of(c)[*i]).collect();
        let f = fit(&ev, &est, &paths, &bounds, &start, scan_from, opts);
        let overrides: Vec<(String, f64)> = paths
            .iter()
            .map(|p| p.to_string())
            .zip(f.values.iter().copied())
            .collect();
        let j_held = sum_sq(&ev.residuals(&held, &overrides, Some(&f.offsets)).map(|(r, _)| r));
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
        let significant = gain_over_noise >= opts.noise_floor && params.iter().any(|p| !p.covers_no_effect);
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
            evaluate(c.name.to_string(), c.description, c.signature, pairs, start, 0)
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
        // Every other model cause, not only those significant alone: a
        // second effect can hide behind the first until that is fitted.
        let others: Vec<&CauseResult> = results
            .iter()
            .filter(|r| r.name != best.name && causes.iter().any(|c| c.name == r.name))
            .collect();
        let pairs: Vec<CauseResult> = others
            .par_iter()
            .map(|other| {
                let c2 = cause_of(&other.name);
                let mut cp: Vec<(&Cause, usize)> = (0..c1.params.len()).map(|i| (c1, i)).collect();
                cp.extend((0..c2.params.len()).map(|i| (c2, i)));
                let start: Vec<f64> = best
                    .params
                    .iter()
                    .map(|p| p.value)
                    .chain(c2.params.iter().map(|p| p.start))
                    .collect();
                let name = format!("{}+{}", c1.name, c2.name);
                evaluate(name, c2.description, c2.signature, cp, start, c1.params.len())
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
    // Sensor offsets of the final model, a finding of their own.
    if let Some(f) = offsets::offset_finding(&ev, &est, &held, &final_overrides, opts) {
        if f.significant {
            named.push(f.name.clone());
        }
        results.push(f);
        results.sort_by(|a, b| {
            b.significant
                .cmp(&a.significant)
                .then(a.score.total_cmp(&b.score))
        });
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
        ([one], None) => {
            let desc = results.iter().find(|r| &r.name == one).map(|r| r.description.clone()).unwrap_or_default();
            format!("{one}: {desc}")
        }
        (many, _) => format!("{}: {} effects, each significant on held-out data", many.join(" and "), many.len()),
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
        warnings,
    })
}

/// The estimation and held-out experiment indices for `holdout` (default:
/// the last experiment held out). Refused: an index out of range, the same
/// experiment twice, every experiment held out (nothing left to fit), any
/// holdout of a single experiment. A single experiment without `holdout`
/// is both estimation and held-out data, with a warning.
pub fn split_holdout(
    experiments: &[Experiment],
    holdout: Option<&[usize]>,
    warnings: &mut Vec<String>,
) -> Result<(Vec<usize>, Vec<usize>), String> {
    let n = experiments.len();
    let names = || {
        experiments
            .iter()
            .map(|e| format!("`{}`", e.name))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let held: Vec<usize> = match holdout {
        Some(h) if !h.is_empty() => {
            if let Some(bad) = h.iter().find(|&&i| i >= n) {
                return Err(format!(
                    "held-out experiment index {bad} out of range (the data has {n}: {})",
                    names()
                ));
            }
            if let Some((k, &i)) = h.iter().enumerate().find(|(k, i)| h[..*k].contains(i)) {
                return Err(format!(
                    "held-out experiment `{}` is named twice (positions {} and {k}); name each held-out experiment once",
                    experiments[i].name,
                    h.iter().position(|&j| j == i).unwrap_or(0)
                ));
            }
            if n == 1 {
                return Err(format!(
                    "the data has only one experiment ({}); holding it out leaves none to fit — record at least two experiments, or give no holdout to fit and judge on the same one (no independent check)",
                    names()
                ));
            }
            if h.len() == n {
                return Err(format!(
                    "every experiment is held out ({}), which leaves zero estimation samples; hold out at most {} of the {n}",
                    names(),
                    n - 1
                ));
            }
            h.to_vec()
        }
        _ if n >= 2 => vec![n - 1],
        _ => {
            warnings.push(format!(
                "only one experiment ({}): it is both estimation and held-out data, so the held-out gains and significance are optimistic (no independent check); record at least two experiments",
                names()
            ));
            return Ok((vec![0], vec![0]));
        }
    };
    let est = (0..n).filter(|i| !held.contains(i)).collect();
    Ok((est, held))
}
