//! The second cause (module doc of `diagnose`, step 4): the best cause
//! combined with each other one, not only those relevant alone (a second
//! effect can hide behind the first until that is fitted). Every other
//! cause's coarse scan with the first held at its fit screens them on the
//! first fold's estimation data; only the [`PAIR_CANDIDATES`] that lower
//! that cost most are fitted in full.

use super::cause_fit::CauseFitter;
use super::stages::Stages;
use super::{bound_of, fitting, CauseResult, PAIR_CANDIDATES};
use engine::identify::cause::Cause;
use engine::identify::fit::Bound;
use rayon::prelude::*;

/// The best-scoring pair of `best` with another of `results`, fitted and
/// not yet judged; `None` when there is no other cause.
pub(crate) fn best_pair(
    fitter: &CauseFitter,
    causes: &[Cause],
    results: &[CauseResult],
    best: &CauseResult,
    stages: &Stages,
) -> Option<CauseResult> {
    let cause_of = |name: &str| {
        causes
            .iter()
            .find(|c| c.name == name)
            .expect("fitted causes come from the list")
    };
    let c1 = cause_of(&best.name);
    let others: Vec<&CauseResult> = results.iter().filter(|r| r.name != best.name).collect();
    // The first cause's parameters at its fit, then the second's at their starts.
    let pair_of = |other: &CauseResult| {
        let c2 = cause_of(&other.name);
        let mut cp: Vec<(&Cause, usize)> = (0..c1.params.len()).map(|i| (c1, i)).collect();
        cp.extend((0..c2.params.len()).map(|i| (c2, i)));
        let start: Vec<f64> = best
            .params
            .iter()
            .map(|p| p.value)
            .chain(c2.params.iter().map(|p| p.start))
            .collect();
        (c2, cp, start)
    };
    stages.stage(&format!(
        "screening {} second causes beside {}",
        others.len(),
        best.name
    ));
    let mut screened: Vec<(f64, &CauseResult, Vec<f64>)> = others
        .par_iter()
        .map(|other| {
            let (_, cp, start) = pair_of(other);
            let paths: Vec<&str> = cp.iter().map(|(c, i)| c.params[*i].path).collect();
            let bounds: Vec<Bound> = cp.iter().map(|(c, i)| bound_of(&c.params[*i])).collect();
            let (point, cost, _) = fitting::scan(
                fitter.ev,
                &fitter.folds[0].est,
                &paths,
                &bounds,
                &start,
                c1.params.len(),
            );
            (cost, *other, point)
        })
        .collect();
    screened.sort_by(|a, b| a.0.total_cmp(&b.0));
    screened.truncate(PAIR_CANDIDATES);
    stages.stage(&format!("fitting the {} best pairs", screened.len()));
    let pairs: Vec<CauseResult> = screened
        .par_iter()
        .map(|(_, other, point)| {
            let (c2, cp, _) = pair_of(other);
            let name = format!("{}+{}", c1.name, c2.name);
            let n = cp.len();
            let r = fitter.fit(name.clone(), c2.description, c2.signature, cp, point.clone(), n);
            stages.item(&name, screened.len());
            r
        })
        .collect();
    pairs.into_iter().min_by(|a, b| a.score.total_cmp(&b.score))
}
