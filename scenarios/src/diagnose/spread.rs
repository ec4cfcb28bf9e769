//! One split's intervals widened by the spread of per-experiment fits
//! (module doc of `diagnose`): with a single estimation split the folds'
//! jackknife cannot show the model-form error, the fits to each estimation
//! experiment alone can. A named cause no longer shown outside its
//! tolerance is not named.

use super::evaluate::Evaluator;
use super::folds::Fold;
use super::{bound_of, cause_param, fitting, CauseResult, DiagnoseOptions};
use engine::identify::cause::{Cause, CauseParam};
use engine::identify::fit::Bound;

/// Widens the intervals of the named causes' result (the pair when two are
/// named) and drops the named causes no longer outside their tolerance,
/// with a warning; true if one was dropped.
#[allow(clippy::too_many_arguments)]
pub(crate) fn widen_by_experiment_spread(
    ev: &Evaluator,
    fold: &Fold,
    causes: &[Cause],
    named: &mut Vec<String>,
    results: &mut [CauseResult],
    combined: &mut Option<CauseResult>,
    opts: &DiagnoseOptions,
    warnings: &mut Vec<String>,
) -> bool {
    let final_result = if named.len() == 2 {
        combined.as_mut()
    } else {
        results.iter_mut().find(|r| r.name == named[0])
    };
    if let Some(r) = final_result {
        let cause_params: Vec<&CauseParam> = r
            .params
            .iter()
            .map(|p| cause_param(causes, &p.path).expect("fitted parameters come from the causes"))
            .collect();
        let paths: Vec<&str> = cause_params.iter().map(|p| p.path).collect();
        let bounds: Vec<Bound> = cause_params.iter().map(|p| bound_of(p)).collect();
        let values: Vec<f64> = r.params.iter().map(|p| p.value).collect();
        let spread = fitting::experiment_spread(ev, &fold.est, &paths, &bounds, &values, opts);
        for ((p, cp), h) in r.params.iter_mut().zip(&cause_params).zip(spread) {
            let stat = 0.5 * (p.interval.1 - p.interval.0);
            let half = (stat * stat + h * h).sqrt();
            p.interval = (
                (p.value - half).max(cp.lo).min(p.interval.0),
                (p.value + half).min(cp.hi).max(p.interval.1),
            );
            p.covers_no_effect = p.interval.0 <= p.no_effect && p.interval.1 >= p.no_effect;
            p.outside_tolerance = cp.outside_tolerance(p.interval);
        }
        // A second cause was judged only beside the first: once the
        // first is demoted, it is not named either (take_while).
        let still: Vec<String> = named
            .iter()
            .take_while(|n| {
                let c = causes
                    .iter()
                    .find(|c| c.name == n.as_str())
                    .expect("named causes are fitted");
                r.params
                    .iter()
                    .filter(|p| c.params.iter().any(|q| q.path == p.path))
                    .any(|p| p.outside_tolerance && !p.covers_no_effect)
            })
            .cloned()
            .collect();
        if still.len() < named.len() {
            warnings.push(format!(
                "{} no longer shown outside the tolerance once the spread of per-experiment fits (model-form error) widens the interval; not named",
                named.iter().filter(|n| !still.contains(n)).cloned().collect::<Vec<_>>().join(", ")
            ));
            *named = still;
            return true;
        }
    }
    false
}
