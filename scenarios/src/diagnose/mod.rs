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
//!    excludes the no-effect value. It is *relevant* (issue 11) when, on
//!    top, that interval lies wholly outside the parameter's engineering
//!    tolerance (an equivalence test) and the cause explains at least
//!    `min_share` of the excess held-out misfit (cost above the noise's
//!    one per sample). Only relevant causes are named. Causes are ranked
//!    relevant first, then by held-out cost plus a BIC penalty k ln(N).
//! 4. The best cause is then combined with each other one (a coarse scan of
//!    the second with the first at its fit screens them; the
//!    [`PAIR_CANDIDATES`] best are fitted in full; not sought when the
//!    first cause alone brings the model within `agree_excess`); a pair whose
//!    second cause is relevant and explains another `min_share` of what
//!    the first leaves names both. A relevant runner-up within `ambiguity`
//!    of the winner is reported as not separable with these experiments.
//!    A relevant cause is not named while a significant one that is not
//!    relevant (its interval reaches its band) explains the held-out data
//!    better by more than `ambiguity` ([`rival`]).
//! 5. The verdict ([`VerdictKind`]): *explained* when a cause is named;
//!    else *agrees* when the misfit, with every cause's parameters moved
//!    as far as their tolerances allow, is within `agree_excess` noise
//!    variances per sample of the noise; else *unexplained*, with the
//!    residual's signature ([`signature`]).
//!
//! One gain unit everywhere: `heldout_gain` (and `explained_share`) is
//! the share of the excess held-out misfit a cause removes, (J0 - J) /
//! (J0 - N), J the held-out sum of squared normalised residuals and N its
//! sample count; `gain_over_noise` is (J0 - J) / N, in noise variances per
//! sample.

mod cause_fit;
pub mod evaluate;
pub mod fitting;
pub mod folds;
mod library;
pub mod offsets;
mod pairs;
mod replay_cache;
mod rival;
pub mod sanity;
pub mod signature;
mod spread;
pub mod stages;
mod step;
pub mod verdict;

use crate::measured::{ChannelSpec, Experiment};
use engine::identify::cause::{Cause, Tolerance};
use engine::identify::fit::{Bound, Scale};
use engine::sim::Model;
use evaluate::Evaluator;
use fitting::sum_sq;
pub use folds::{split_holdout, CrossValidation};
pub use library::check_tolerance_paths;
use rayon::prelude::*;
pub use signature::ResidualSignature;
pub use verdict::VerdictKind;

/// Settings of a diagnosis.
#[derive(Clone, Debug)]
pub struct DiagnoseOptions {
    /// Indices of held-out experiments (default: the last one, or every
    /// one in turn under `cross_validation`).
    pub holdout: Option<Vec<usize>>,
    /// Leave-one-experiment-out cross-validation ([`CrossValidation`];
    /// default `Off`, the module doc of [`folds`] says why).
    pub cross_validation: CrossValidation,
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
    /// Whether the model's own step error (estimated by one step-halving
    /// replay per fit, Richardson) widens the intervals: a bias common to
    /// every experiment that no resampling of them can see.
    pub step_error: bool,
    /// The measured channels as declared in the channel map (column and
    /// unit), for the unit checks' messages; empty: the model's channel
    /// names in SI units.
    pub channels: Vec<ChannelSpec>,
    /// Engineering tolerances replacing the causes' own, by parameter path;
    /// `offset.CHANNEL` sets a sensor's declared accuracy [SI].
    pub tolerances: Vec<(String, Tolerance)>,
    /// Smallest share of the excess held-out misfit a named cause explains.
    /// Assumption: 0.25; a cause explaining less is no answer to the misfit.
    pub min_share: f64,
    /// Stage lines on stderr ([`stages::Stages`]); off by default (the
    /// command line turns it on).
    pub progress: bool,
    /// Largest excess misfit [noise variances per sample] of a model that
    /// agrees with the data. Assumption: 1, residuals of at most sqrt(2)
    /// times the noise, which no engineer would change a parameter for.
    pub agree_excess: f64,
}

impl Default for DiagnoseOptions {
    fn default() -> Self {
        Self {
            holdout: None,
            cross_validation: CrossValidation::default(),
            max_evaluations: 40,
            noise_floor: 0.1,
            ambiguity: 0.05,
            only: None,
            initial_uncertainty: 1e-4,
            step_error: true,
            channels: Vec::new(),
            tolerances: Vec::new(),
            min_share: 0.25,
            agree_excess: 1.0,
            progress: false,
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
    /// The engineering tolerance band around the no-effect value.
    pub tolerance: (f64, f64),
    /// Whether the interval lies wholly outside that band.
    pub outside_tolerance: bool,
    /// For a known setting of every experiment: the value is a `scale` on
    /// (or an `offset` to) each experiment's known value.
    pub deviation: Option<&'static str>,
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
    /// Held-out gain: the share of the excess held-out misfit removed,
    /// (J0 - J) / (J0 - N) (the module doc).
    pub heldout_gain: f64,
    /// Held-out cost reduction per sample, in noise-variance units.
    pub gain_over_noise: f64,
    /// Held-out cost + k ln N (ranking score).
    pub score: f64,
    /// Passes both significance tests.
    pub significant: bool,
    /// Significant, outside its tolerance, and explains at least
    /// `min_share` of the excess misfit: a cause that may be named.
    pub relevant: bool,
    /// Held-out cost with the parameters moved only as far as their
    /// tolerances allow (the fit clamped into the bands).
    pub cost_allowed: f64,
    /// Residual evaluations spent.
    pub evaluations: usize,
}

/// Outcome of a diagnosis.
#[derive(Clone, Debug)]
pub struct Diagnosis {
    /// Experiments used for estimation (in any fold), by name.
    pub estimation: Vec<String>,
    /// Held-out experiment names (in any fold).
    pub heldout: Vec<String>,
    /// The splits: one, or one per experiment under cross-validation.
    /// Costs and gains are sums over the folds' held-out data; a cause's
    /// value is the mean of its fold fits.
    pub folds: Vec<FoldNames>,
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
    /// Which of the three verdicts.
    pub verdict_kind: VerdictKind,
    /// Excess misfit [noise variances per sample] on held-out data: of the
    /// nominal model, of the final (named causes fitted), and the least
    /// the tolerances allow without naming a cause.
    pub excess: verdict::Excess,
    /// Where the final model's held-out residual lies (channel, phase,
    /// frequency, lag, bias).
    pub signature: ResidualSignature,
    /// The sensor offsets, a finding about the sensors apart from the causes.
    pub sensors: Option<CauseResult>,
    /// Channels whose fitted offset lies outside the sensor's declared
    /// accuracy, e.g. `p2: +3.2e5 Pa [2.9e5, 3.5e5], accuracy ±1.25e5 Pa`.
    pub sensor_findings: Vec<String>,
    /// Overrides of the final model (named causes fitted).
    pub final_overrides: Vec<(String, f64)>,
    /// What the user should know about the data or the validation, e.g.
    /// that a single experiment was judged on its own estimation data.
    pub warnings: Vec<String>,
}

/// Second causes fitted in full beside the first, after the screening
/// scan (module doc, step 4). Assumption: 3; a second effect that no
/// scan point of its own brings among the three best is too weak to name.
pub const PAIR_CANDIDATES: usize = 3;

/// One split of a diagnosis, by experiment name.
#[derive(Clone, Debug)]
pub struct FoldNames {
    /// Fitted on these.
    pub estimation: Vec<String>,
    /// Judged on these.
    pub heldout: Vec<String>,
}

/// The parameter `path` as one of `causes` declares it.
fn cause_param<'c>(causes: &'c [Cause], path: &str) -> Option<&'c engine::identify::cause::CauseParam> {
    causes.iter().flat_map(|c| &c.params).find(|q| q.path == path)
}

/// The fit bound of one cause parameter.
fn bound_of(p: &engine::identify::cause::CauseParam) -> Bound {
    Bound {
        lo: p.lo,
        hi: p.hi,
        scale: if p.log { Scale::Log } else { Scale::Linear },
    }
}

fn bounds_of(c: &Cause) -> Vec<Bound> {
    c.params.iter().map(bound_of).collect()
}

/// Runs the diagnosis of `experiments` with the causes of `model`; an
/// *unexplained* verdict at the model's own step is judged once more with
/// the step halved ([`step::rejudge_at_half_step`]).
pub fn diagnose(
    model: &dyn Model,
    experiments: &[Experiment],
    settings: Vec<Vec<(String, f64)>>,
    opts: &DiagnoseOptions,
) -> Result<Diagnosis, String> {
    let first = diagnose_at_step(model, experiments, settings.clone(), opts, StepRun::OWN)?
        .expect("a whole diagnosis is always finished");
    step::rejudge_at_half_step(model, experiments, settings, opts, first)
}

/// What a caller of [`diagnose_at_step`] needs.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Wanted {
    /// The whole diagnosis, whatever its verdict.
    Diagnosis,
    /// Only a diagnosis that names a cause (the halved-step rejudge keeps
    /// nothing else, [`step::rejudge_at_half_step`]): once the single
    /// causes are judged and none is relevant, no cause can be named (a
    /// pair names its second cause only beside a relevant first), so the
    /// pairs, sensor offsets, signature and step refit are not computed
    /// and the answer is `None`. The verdicts are those of the whole run.
    OnlyIfNamed,
}

/// How [`diagnose_at_step`] runs.
#[derive(Clone, Copy, Debug)]
pub(crate) struct StepRun<'a> {
    /// Factor on the model's mechanical step `numerics.dt` (1: its own).
    pub step_fraction: f64,
    /// What the caller keeps.
    pub wanted: Wanted,
    /// The same causes fitted to the same data at another step: each
    /// single cause found here starts from its fitted values, without the
    /// coarse scan ([`fitting::fit`]); empty: every cause scans from its
    /// declared start.
    pub warm: &'a [CauseResult],
}

impl StepRun<'_> {
    /// The model's own step, the whole diagnosis, every cause scanned.
    pub const OWN: StepRun<'static> = StepRun {
        step_fraction: 1.0,
        wanted: Wanted::Diagnosis,
        warm: &[],
    };
}

/// [`diagnose`] at the step and with the starts of `run`; `None` only for
/// [`Wanted::OnlyIfNamed`] when nothing can be named.
pub(crate) fn diagnose_at_step(
    model: &dyn Model,
    experiments: &[Experiment],
    settings: Vec<Vec<(String, f64)>>,
    opts: &DiagnoseOptions,
    run: StepRun,
) -> Result<Option<Diagnosis>, String> {
    let StepRun {
        step_fraction,
        wanted,
        warm,
    } = run;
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
    let ev = if step_fraction == 1.0 {
        ev
    } else {
        ev.with_step_fraction(step_fraction)
            .ok_or_else(|| format!("model `{}` has no {}", model.name(), evaluate::STEP_PATH))?
    };
    if ev.channels.is_empty() {
        return Err(format!(
            "the measured data has none of the outputs model `{}` can be compared on",
            model.name()
        ));
    }
    // Stage lines start once the inputs are checked, so a refusal stays
    // one line.
    let stages = stages::Stages::new(opts.progress);
    let mut warnings = Vec::new();
    let folds = folds::folds(
        experiments,
        opts.holdout.as_deref(),
        opts.cross_validation,
        &mut warnings,
    )?;
    let est = folds::estimation_union(&folds);
    let held = folds::heldout_union(&folds);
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
    for &i in held.iter().filter(|i| !est.contains(i)) {
        replay_nominal(i)?;
    }
    sanity::check_scales(&ev, model, &est, &nominal, &opts.channels, &mut warnings)?;
    // Baseline: the nominal model, sensor offsets estimated on each fold's
    // estimation experiments (nuisance parameters of every model) and kept
    // for its held-out ones; costs summed over the folds.
    let (_, offsets0) = ev
        .residuals(&est, &[], None)
        .ok_or("the nominal model fails to replay the estimation experiments")?;
    sanity::check_offsets(&ev, model, &offsets0, &settings[est[0]], &opts.channels)?;
    let (mut j0_est, mut j0_held, mut n_est, mut n_held) = (0.0, 0.0, 0usize, 0usize);
    for f in &folds {
        let (base_est, offsets_f) = ev
            .residuals(&f.est, &[], None)
            .ok_or("the nominal model fails to replay the estimation experiments")?;
        let (base_held, _) = ev
            .residuals(&f.held, &[], Some(&offsets_f))
            .ok_or("the nominal model fails to replay the held-out experiments")?;
        for (what, r, which) in [
            ("estimation", &base_est, &f.est),
            ("held-out", &base_held, &f.held),
        ] {
            if r.is_empty() {
                let names: Vec<&str> = which.iter().map(|&i| ev.name(i)).collect();
                return Err(format!(
                    "the {what} experiments ({}) have no unmasked samples to compare; every sample is masked (gaps, outliers)",
                    names.join(", ")
                ));
            }
        }
        n_est += base_est.len();
        n_held += base_held.len();
        j0_est += sum_sq(&Some(base_est));
        j0_held += sum_sq(&Some(base_held));
    }

    let partly = ev.partly_known();
    if !partly.is_empty() {
        return Err(format!(
            "{} known for some experiments but not all; give each experiment its value (channel map [settings] or [experiments.\"NAME\"]) or none",
            partly.join(", ")
        ));
    }
    let causes = library::as_deviations(library::with_tolerances(model, opts)?, &ev);
    // The excess misfit the causes compete for: above the noise's 1 per sample.
    // Floored at the smallest gain that counts (`noise_floor` per sample),
    // so a model that already agrees gives shares near 0, not 1e300.
    let excess_floor = opts.noise_floor.max(1e-3) * n_held as f64;
    let excess0 = (j0_held - n_held as f64).max(excess_floor);
    let fitter = cause_fit::CauseFitter {
        ev: &ev,
        folds: &folds,
        opts,
        j0_held,
        n_held,
        excess0,
        excess_floor,
    };
    let split = if folds.len() > 1 {
        format!("{} folds, each experiment held out in turn", folds.len())
    } else {
        "one split".to_string()
    };
    stages.stage(&format!(
        "fitting {} causes on {} experiments ({split})",
        causes.len(),
        experiments.len()
    ));
    let mut results: Vec<CauseResult> = causes
        .par_iter()
        .map(|c| {
            let pairs: Vec<(&Cause, usize)> = (0..c.params.len()).map(|i| (c, i)).collect();
            let (start, scan_from) = match warm.iter().find(|w| w.name == c.name) {
                Some(w) => (w.params.iter().map(|p| p.value).collect(), c.params.len()),
                None => (c.params.iter().map(|p| p.start).collect(), 0),
            };
            let r = fitter.fit(
                c.name.to_string(),
                c.description,
                c.signature,
                pairs,
                start,
                scan_from,
            );
            stages.item(c.name, causes.len());
            r
        })
        .collect();
    // What the tolerances allow without naming anything: the least held-out
    // cost of any cause moved only within its band ([`CauseFitter::judge`]).
    let allowed_single = results.iter().map(|r| r.cost_allowed).fold(j0_held, f64::min);
    for r in results.iter_mut() {
        fitter.judge(r, allowed_single, 0);
    }
    warnings.extend(rival::demote_outexplained(&mut results, n_held, opts));
    if wanted == Wanted::OnlyIfNamed && !results.iter().any(|r| r.relevant) {
        stages.stage("no single cause relevant: none can be named");
        return Ok(None);
    }
    let rank = |a: &CauseResult, b: &CauseResult| {
        b.relevant
            .cmp(&a.relevant)
            .then(b.significant.cmp(&a.significant))
            .then(a.score.total_cmp(&b.score))
    };
    results.sort_by(rank);
    let mut named = Vec::new();
    let mut ambiguous_with = None;
    let mut combined = None;
    let mut final_overrides = Vec::new();
    let mut final_cost = j0_held;
    // Pairs are sought after a significant first cause, and also when none
    // is but the tolerances of single causes do not bring the model to
    // agreement: a pair within tolerance may.
    let single_agrees = (allowed_single - n_held as f64) / n_held as f64 <= opts.agree_excess;
    if let Some(best) = results.first().filter(|r| r.significant || !single_agrees) {
        if best.relevant {
            named.push(best.name.clone());
            final_overrides = best.params.iter().map(|p| (p.path.clone(), p.value)).collect();
            final_cost = best.cost_heldout;
            if let Some(second) = results.get(1).filter(|r| r.relevant) {
                if (second.cost_heldout - best.cost_heldout) / (n_held as f64) < opts.ambiguity {
                    ambiguous_with = Some(second.name.clone());
                }
            }
        }
        // A first cause that brings the model to agreement leaves no
        // second one to name (the rule below: a second cause is sought only
        // while the first leaves more than `agree_excess`), so its pairs
        // are not fitted.
        let first_leaves = (best.cost_heldout - n_held as f64) / n_held as f64;
        if best.relevant && first_leaves <= opts.agree_excess {
            stages.stage(&format!(
                "{} leaves {first_leaves:.2} noise variances per sample (at most {} agrees): no second cause sought",
                best.name, opts.agree_excess
            ));
        } else {
            // Second effect (`pairs`). Also when nothing is named yet: a
            // pair within tolerance may be what brings the model to the noise.
            let c1_params = best.params.len();
            if let Some(mut pair) = pairs::best_pair(&fitter, &causes, &results, best, &stages) {
                let extra = (best.cost_heldout - pair.cost_heldout) / n_held as f64;
                // The second cause against what the first leaves, or what the
                // tolerances allow if that is less.
                let before = best.cost_heldout.min(allowed_single.min(pair.cost_allowed));
                fitter.judge(&mut pair, before, c1_params);
                // Sought only while the first leaves more than an agreeing
                // model would: a model that agrees needs no second cause.
                let second_relevant =
                    pair.relevant && extra >= opts.noise_floor && first_leaves > opts.agree_excess;
                pair.relevant = best.relevant && second_relevant;
                if best.relevant && second_relevant {
                    named.push(pair.name.split('+').nth(1).unwrap_or_default().to_string());
                    final_overrides = pair.params.iter().map(|p| (p.path.clone(), p.value)).collect();
                    final_cost = pair.cost_heldout;
                    ambiguous_with = None;
                }
                combined = Some(pair);
            }
        }
    }
    // One split: the named causes' intervals widened by the spread of
    // per-experiment fits (model-form error).
    let demoted = !named.is_empty()
        && folds.len() == 1
        && spread::widen_by_experiment_spread(
            &ev,
            &folds[0],
            &causes,
            &mut named,
            &mut results,
            &mut combined,
            opts,
            &mut warnings,
        );
    if demoted {
        // The final model is what remains named: the single cause alone, or the nominal.
        match named.first().and_then(|n| results.iter().find(|r| &r.name == n)) {
            Some(b) => {
                final_overrides = b.params.iter().map(|p| (p.path.clone(), p.value)).collect();
                final_cost = b.cost_heldout;
            }
            None => {
                final_overrides.clear();
                final_cost = j0_held;
                ambiguous_with = None;
            }
        }
    }
    stages.stage("sensor offsets and the residual's signature");
    // Sensor offsets of the final model: a finding about the sensors.
    let sensors = offsets::offset_finding(model, &ev, &folds, &final_overrides, opts);
    let sensor_findings = sensors
        .as_ref()
        .map(|f| offsets::beyond_accuracy(f, model, opts))
        .unwrap_or_default();
    let allowed = results
        .iter()
        .chain(combined.as_ref())
        .map(|r| r.cost_allowed)
        .fold(j0_held, f64::min);
    let per = |j: f64| (j - n_held as f64) / n_held as f64;
    // When the tolerances do not bring the model to agreement and nothing
    // is named: the best candidate refitted with the step halved, to tell
    // the model's own discretisation from a discrepancy of the physics.
    let allowed_half_step = if named.is_empty() && per(allowed) > opts.agree_excess {
        results
            .iter()
            .chain(combined.as_ref())
            .filter(|r| r.cost_allowed < j0_held)
            .min_by(|a, b| a.cost_allowed.total_cmp(&b.cost_allowed))
            .and_then(|best| {
                stages.stage(&format!("refitting {} with the step halved", best.name));
                step::allowed_at_half_step(&ev, &folds, &causes, best, opts)
            })
            .map(per)
    } else {
        None
    };
    let excess = verdict::Excess {
        nominal: per(j0_held),
        remaining: per(final_cost),
        allowed: per(allowed),
        allowed_half_step,
    };
    let signature = signature::residual_signature(&ev, &held, &final_overrides, excess.remaining);
    let kind = verdict::kind(!named.is_empty(), &excess, opts.agree_excess);
    let verdict = verdict::sentence(
        kind,
        &named,
        ambiguous_with.as_deref(),
        &results,
        combined.as_ref(),
        &excess,
        &signature,
        opts,
    );
    let (remembered, integrated) = ev.replay_counts();
    stages.stage(&format!(
        "done: {integrated} replays integrated, {remembered} served from memory"
    ));
    Ok(Some(Diagnosis {
        estimation: est.iter().map(|&i| ev.name(i).to_string()).collect(),
        heldout: held.iter().map(|&i| ev.name(i).to_string()).collect(),
        folds: folds
            .iter()
            .map(|f| FoldNames {
                estimation: f.est.iter().map(|&i| ev.name(i).to_string()).collect(),
                heldout: f.held.iter().map(|&i| ev.name(i).to_string()).collect(),
            })
            .collect(),
        noise: ev.channels.clone(),
        baseline: (j0_est, j0_held, n_est, n_held),
        causes: results,
        combined,
        named,
        ambiguous_with,
        verdict,
        verdict_kind: kind,
        excess,
        signature,
        sensors,
        sensor_findings,
        final_overrides,
        warnings,
    }))
}
