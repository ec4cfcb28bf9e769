//! A cause is not named over a better one the data cannot pin down.
//!
//! Naming asks for an interval wholly outside the tolerance band. A cause
//! the model resolves poorly (stick-slip at a coarse step: a wide step
//! error) may explain the held-out data best and still fail that test,
//! while a worse explanation with a narrow interval passes it. Naming the
//! worse one would be a wrong cause told with confidence. Measured with
//! `numerics.scheme=2` through plant (iii), static friction planted at
//! 3464 N: friction_static explained 71 % of the excess held-out misfit,
//! 4143 N [642, 7643] against its band [290, 870]; the Stribeck hump
//! explained 63 %, 8005 N [5651, 10359] outside its band, and was named.
//!
//! Rule: a relevant cause is demoted (not named) while a significant cause
//! that is not relevant leaves less held-out misfit by more than
//! `ambiguity` noise variances per sample. Nothing is then named, the
//! verdict reads *unexplained* at the model's step, and the halved-step
//! rerun may resolve the better cause.

use super::{CauseResult, DiagnoseOptions};

/// Demotes every relevant cause that a significant, not relevant one
/// out-explains on held-out data (`n_held` samples); returns one warning
/// per demotion, naming both.
pub fn demote_outexplained(
    results: &mut [CauseResult],
    n_held: usize,
    opts: &DiagnoseOptions,
) -> Vec<String> {
    let per = |cost: f64| cost / n_held.max(1) as f64;
    let rival_of = |r: &CauseResult, all: &[CauseResult]| {
        all.iter()
            .filter(|q| q.significant && !q.relevant && q.name != r.name)
            .filter(|q| per(r.cost_heldout) - per(q.cost_heldout) > opts.ambiguity)
            .min_by(|a, b| a.cost_heldout.total_cmp(&b.cost_heldout))
            .map(|q| (q.name.clone(), q.heldout_gain))
    };
    let demoted: Vec<(usize, String, f64)> = results
        .iter()
        .enumerate()
        .filter(|(_, r)| r.relevant)
        .filter_map(|(i, r)| rival_of(r, results).map(|(name, gain)| (i, name, gain)))
        .collect();
    demoted
        .into_iter()
        .map(|(i, rival, rival_gain)| {
            let r = &mut results[i];
            r.relevant = false;
            format!(
                "{} is not named: {rival} explains more of the excess held-out misfit ({:.0} % against {:.0} %) but its interval reaches its tolerance band, so these data cannot pin it down; a finer numerics.dt or more experiments may",
                r.name,
                100.0 * rival_gain,
                100.0 * r.heldout_gain
            )
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cause(name: &str, cost: f64, significant: bool, relevant: bool) -> CauseResult {
        CauseResult {
            name: name.into(),
            description: String::new(),
            signature: String::new(),
            params: Vec::new(),
            cost_estimation: cost,
            cost_heldout: cost,
            heldout_gain: (2000.0 - cost) / 1900.0,
            gain_over_noise: 0.0,
            score: cost,
            significant,
            relevant,
            cost_allowed: 2000.0,
            evaluations: 0,
        }
    }

    /// 100 held-out samples, ambiguity 0.05 per sample (5 in cost).
    #[test]
    fn a_worse_named_cause_gives_way_to_a_better_unpinned_one() {
        let opts = DiagnoseOptions::default();
        let mut rs = vec![
            cause("worse", 700.0, true, true),
            cause("better", 500.0, true, false),
            cause("noise", 650.0, false, false),
        ];
        let w = demote_outexplained(&mut rs, 100, &opts);
        assert!(!rs[0].relevant, "demoted");
        assert_eq!(w.len(), 1);
        assert!(w[0].contains("worse is not named: better"), "{}", w[0]);
    }

    /// A rival within `ambiguity`, an insignificant one, or a relevant one
    /// (the ranking handles those) demotes nothing.
    #[test]
    fn close_insignificant_or_relevant_rivals_demote_nothing() {
        let opts = DiagnoseOptions::default();
        let mut rs = vec![
            cause("named", 700.0, true, true),
            cause("close", 697.0, true, false),
            cause("insignificant", 100.0, false, false),
            cause("also_relevant", 600.0, true, true),
        ];
        assert!(demote_outexplained(&mut rs, 100, &opts).is_empty());
        assert!(rs[0].relevant && rs[3].relevant);
    }
}
