//! One candidate (a cause alone, or a pair) fitted on every fold's
//! estimation data and judged on its held-out data (module doc of
//! `diagnose`, steps 2-3): the fold fits combined into values and
//! intervals, the held-out cost and gain, and whether the candidate may be
//! named.

use super::evaluate::Evaluator;
use super::fitting::{fit, sum_sq};
use super::folds::{self, Fold};
use super::{bounds_of, CauseResult, DiagnoseOptions, FittedParam};
use engine::identify::cause::Cause;
use engine::identify::fit::Bound;

/// What every candidate of one diagnosis is fitted and judged against.
pub(crate) struct CauseFitter<'a> {
    /// The measured experiments and the model that replays them.
    pub ev: &'a Evaluator<'a>,
    /// The splits into estimation and held-out experiments.
    pub folds: &'a [Fold],
    /// The diagnosis's options (fit budget, significance and relevance rules).
    pub opts: &'a DiagnoseOptions,
    /// Held-out cost of the nominal model, summed over the folds.
    pub j0_held: f64,
    /// Held-out samples, summed over the folds.
    pub n_held: usize,
    /// The nominal model's excess held-out misfit above the noise (floored).
    pub excess0: f64,
    /// The smallest excess that counts, `noise_floor` per held-out sample.
    pub excess_floor: f64,
}

impl CauseFitter<'_> {
    /// Held-out cost of fold `k`'s fit (its overrides and sensor offsets).
    fn held_cost(&self, k: usize, overrides: &[(String, f64)], offsets: &[f64]) -> f64 {
        sum_sq(
            &self
                .ev
                .residuals(&self.folds[k].held, overrides, Some(offsets))
                .map(|(r, _)| r),
        )
    }

    /// Fits the parameters `cause_params` (a cause and the index of each of
    /// its parameters) from `start`, scanning the parameters from
    /// `scan_from` on for a start on the first fold; the other folds start
    /// from its solution (their data overlap, the optimum moves little).
    /// `relevant` is left false: [`CauseFitter::judge`] decides it.
    pub fn fit(
        &self,
        name: String,
        desc: &str,
        sig: &str,
        cause_params: Vec<(&Cause, usize)>,
        start: Vec<f64>,
        scan_from: usize,
    ) -> CauseResult {
        let (ev, opts) = (self.ev, self.opts);
        let paths: Vec<&str> = cause_params.iter().map(|(c, i)| c.params[*i].path).collect();
        let bounds: Vec<Bound> = cause_params.iter().map(|(c, i)| bounds_of(c)[*i]).collect();
        let first = fit(ev, &self.folds[0].est, &paths, &bounds, &start, scan_from, opts);
        let mut fits = vec![first];
        for f in &self.folds[1..] {
            let from = fits[0].values.clone();
            fits.push(fit(ev, &f.est, &paths, &bounds, &from, paths.len(), opts));
        }
        let fold_overrides = |values: &[f64]| -> Vec<(String, f64)> {
            paths
                .iter()
                .map(|p| p.to_string())
                .zip(values.iter().copied())
                .collect()
        };
        let j_held: f64 = fits
            .iter()
            .enumerate()
            .map(|(k, f)| self.held_cost(k, &fold_overrides(&f.values), &f.offsets))
            .sum();
        let (values, intervals) = folds::combine_folds(&fits, &bounds);
        let params: Vec<FittedParam> = cause_params
            .iter()
            .enumerate()
            .map(|(k, (c, i))| {
                let cp = &c.params[*i];
                FittedParam {
                    path: cp.path.to_string(),
                    value: values[k],
                    interval: intervals[k],
                    no_effect: cp.no_effect,
                    covers_no_effect: c.covers_no_effect(*i, intervals[k]),
                    tolerance: cp.tolerance_band(),
                    outside_tolerance: cp.outside_tolerance(intervals[k]),
                    deviation: ev.deviation(cp.path).map(|d| d.as_str()),
                }
            })
            .collect();
        // Each fold's fit moved only as far as the tolerances allow.
        let clamp = |values: &[f64]| -> Vec<(String, f64)> {
            cause_params
                .iter()
                .zip(fold_overrides(values))
                .map(|((c, i), (p, v))| (p, c.params[*i].clamp_to_tolerance(v)))
                .collect()
        };
        let unclamped = fits.iter().all(|f| clamp(&f.values) == fold_overrides(&f.values));
        let cost_allowed = if unclamped {
            j_held
        } else {
            fits.iter()
                .enumerate()
                .map(|(k, f)| self.held_cost(k, &clamp(&f.values), &f.offsets))
                .sum()
        };
        let n_held = self.n_held as f64;
        let gain_over_noise = (self.j0_held - j_held) / n_held;
        let heldout_gain = (self.j0_held - j_held) / self.excess0;
        let significant = gain_over_noise >= opts.noise_floor && params.iter().any(|p| !p.covers_no_effect);
        CauseResult {
            name,
            description: desc.to_string(),
            signature: sig.to_string(),
            params,
            cost_estimation: fits.iter().map(|f| f.cost_estimation).sum(),
            cost_heldout: j_held,
            heldout_gain,
            gain_over_noise,
            score: j_held + paths.len() as f64 * n_held.ln(),
            significant,
            relevant: false,
            cost_allowed,
            evaluations: fits.iter().map(|f| f.evaluations).sum(),
        }
    }

    /// Whether `r` may be named: significant, a parameter from `from` on
    /// shown outside its tolerance, and it beats `allowed` (the held-out
    /// cost the tolerances allow without naming it) by `min_share` of what
    /// that leaves above the noise (a model-form error that a 0.6 %
    /// bulk-modulus shift absorbs better than a 6 kN friction hump names no
    /// friction hump).
    pub fn judge(&self, r: &mut CauseResult, allowed: f64, from: usize) {
        let beyond = (allowed - self.n_held as f64).max(self.excess_floor);
        let min_share = self.opts.min_share;
        r.relevant = r.significant
            && r.params[from..]
                .iter()
                .any(|p| p.outside_tolerance && !p.covers_no_effect)
            && r.heldout_gain >= min_share
            && (allowed - r.cost_heldout) / beyond >= min_share;
    }
}
