//! The model's own step as a source of misfit (issue 11, model-form error):
//! a model integrated with a 5 ms mechanical step misses a 1 ms plant by
//! 15 noise variances per sample with nothing planted (the lowering's limit
//! cycle drifts in phase), 2.0 at 2.5 ms (`diagnose_model_form`, docs/diagnosis.md).
//! That misfit is the numerics, not the physics: before a diagnosis calls
//! it *unexplained*, the best candidate within its tolerances is refitted
//! with the step halved. The error of a convergent scheme falls with the
//! step, so the misfit left at half the step bounds from above what the
//! physics leaves (for any order of convergence, where a Richardson
//! extrapolation of the cost would have to assume one).

use super::evaluate::{model_step, Evaluator, STEP_PATH};
use super::fitting::{fit, sum_sq};
use super::folds::Fold;
use super::{
    bound_of, cause_param, diagnose_at_step, stages, CauseResult, DiagnoseOptions, Diagnosis, StepRun,
    VerdictKind, Wanted,
};
use crate::measured::Experiment;
use engine::identify::cause::{Cause, CauseParam};
use engine::identify::fit::Bound;
use engine::sim::Model;

/// `first`, the diagnosis at the model's own step, or, when it reads
/// *unexplained* (and the step error is part of the judgement,
/// `opts.step_error`), the whole diagnosis again with the model's step
/// halved if that names a cause: the single causes are then ranked, and
/// judged against the tolerances, on a model whose discretisation error
/// is about half as large. Through the independent plant a 3 % load error
/// reads *unexplained* at 5 ms (a centre of gravity moved within its
/// tolerance absorbs the limit cycle's step-induced frequency error
/// better than the load itself) and is named alone at 2.5 ms (docs/diagnosis.md).
/// The halved verdict carries a note, a warning and `numerics.dt` among
/// the final overrides.
///
/// The halved run starts each single cause from its fit at the model's
/// own step instead of scanning its range again (as
/// [`allowed_at_half_step`] does): halving the step moves an optimum by
/// the discretisation error, which is what the rejudge is about, not to
/// another basin of the cost, and the own-step scan has already searched
/// the range. It stops once no single cause is relevant
/// ([`Wanted::OnlyIfNamed`]), since only a named cause replaces `first`.
pub fn rejudge_at_half_step(
    model: &dyn Model,
    experiments: &[Experiment],
    settings: Vec<Vec<(String, f64)>>,
    opts: &DiagnoseOptions,
    first: Diagnosis,
) -> Result<Diagnosis, String> {
    if first.verdict_kind != VerdictKind::Unexplained || !opts.step_error {
        return Ok(first);
    }
    let own_step = settings
        .first()
        .and_then(|s| s.iter().rev().find(|(p, _)| p == STEP_PATH).map(|(_, v)| *v))
        .or_else(|| model_step(model));
    let Some(own_step) = own_step else {
        return Ok(first);
    };
    stages::Stages::new(opts.progress).stage(&format!(
        "unexplained at the model's step ({own_step} s): the diagnosis again with the step halved"
    ));
    // Only a named cause replaces the verdict. A halved run that merely
    // agrees is not trusted: through a plant integrated at the model's own
    // step (plant ii) a 4.9 kN Stribeck hump, whose stick-slip that step
    // does not resolve, "agreed" at half the step (fitted 139 N [0, 3e4]).
    let run = StepRun {
        step_fraction: 0.5,
        wanted: Wanted::OnlyIfNamed,
        warm: &first.causes,
    };
    let halved = diagnose_at_step(model, experiments, settings, opts, run)?;
    let Some(mut halved) = halved.filter(|h| h.verdict_kind == VerdictKind::Explained) else {
        return Ok(first);
    };
    let dt = 0.5 * own_step;
    halved.verdict = format!(
        "{} [with the model's step halved, {}: {dt} s; at its own step, {own_step} s, the verdict was unexplained by {:.2} noise variances per sample]",
        halved.verdict,
        STEP_PATH,
        first.excess.remaining
    );
    halved.warnings.push(format!(
        "judged with {} = {dt} s, half the model's step: at {own_step} s the step's own error hid the verdict; run the extended model at {dt} s",
        STEP_PATH
    ));
    halved.final_overrides.push((STEP_PATH.to_string(), dt));
    Ok(halved)
}

/// Held-out cost sum(r^2), summed over `folds`, of `best` refitted on each
/// fold's estimation data with the model's step halved (started at its
/// fitted values, no scan) and then clamped into its tolerances; None when
/// the model has no step parameter or a replay fails.
pub fn allowed_at_half_step(
    ev: &Evaluator,
    folds: &[Fold],
    causes: &[Cause],
    best: &CauseResult,
    opts: &DiagnoseOptions,
) -> Option<f64> {
    let half = ev.with_step_fraction(0.5)?;
    let params: Vec<&CauseParam> = best
        .params
        .iter()
        .map(|p| cause_param(causes, &p.path))
        .collect::<Option<_>>()?;
    let paths: Vec<&str> = params.iter().map(|p| p.path).collect();
    let bounds: Vec<Bound> = params.iter().map(|p| bound_of(p)).collect();
    let start: Vec<f64> = best.params.iter().map(|p| p.value).collect();
    // Only the values and offsets are needed: no interval terms.
    let quick = DiagnoseOptions {
        initial_uncertainty: 0.0,
        step_error: false,
        ..opts.clone()
    };
    let mut total = 0.0;
    for f in folds {
        let fitted = fit(&half, &f.est, &paths, &bounds, &start, paths.len(), &quick);
        let clamped: Vec<(String, f64)> = params
            .iter()
            .zip(&fitted.values)
            .map(|(p, v)| (p.path.to_string(), p.clamp_to_tolerance(*v)))
            .collect();
        let r = half
            .residuals(&f.held, &clamped, Some(&fitted.offsets))
            .map(|(r, _)| r);
        total += sum_sq(&r);
    }
    total.is_finite().then_some(total)
}
