//! The model's own step as a source of misfit (issue 11, model-form error):
//! a model integrated with a 5 ms mechanical step misses a 1 ms plant by
//! 15 noise variances per sample with nothing planted (the lowering's limit
//! cycle drifts in phase), 2.0 at 2.5 ms (`diagnose_model_form`, README).
//! That misfit is the numerics, not the physics: before a diagnosis calls
//! it *unexplained*, the best candidate within its tolerances is refitted
//! with the step halved. The error of a convergent scheme falls with the
//! step, so the misfit left at half the step bounds from above what the
//! physics leaves (for any order of convergence, where a Richardson
//! extrapolation of the cost would have to assume one).

use super::evaluate::Evaluator;
use super::fitting::{fit, sum_sq};
use super::folds::Fold;
use super::{bound_of, cause_param, CauseResult, DiagnoseOptions};
use engine::identify::cause::{Cause, CauseParam};
use engine::identify::fit::Bound;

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
