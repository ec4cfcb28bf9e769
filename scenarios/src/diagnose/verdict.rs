//! The three verdicts of a diagnosis (issue 11), never confused: the model
//! *agrees* with the data, the misfit is *explained* by named causes, or it
//! is *unexplained* by the library — the most important thing a user can
//! be told.

use super::signature::ResidualSignature;
use super::{CauseResult, DiagnoseOptions};

/// Which verdict.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum VerdictKind {
    /// The nominal model's held-out misfit is within what the noise and the
    /// parameters' tolerances allow.
    Agrees,
    /// Named causes, each outside its tolerance, explain the misfit.
    Explained,
    /// The model misses and no cause (or pair) of the library explains it.
    Unexplained,
}

impl VerdictKind {
    /// The JSON value of `verdict_kind`.
    pub fn as_str(&self) -> &'static str {
        match self {
            VerdictKind::Agrees => "agrees",
            VerdictKind::Explained => "explained",
            VerdictKind::Unexplained => "unexplained",
        }
    }
}

/// Excess held-out misfit [noise variances per sample, 0 = noise only].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Excess {
    /// Of the nominal model.
    pub nominal: f64,
    /// Of the final model (the named causes fitted; the nominal without).
    pub remaining: f64,
    /// The least reached with any cause's (or the best pair's) parameters
    /// moved only within their tolerances.
    pub allowed: f64,
    /// The same with the model's mechanical step halved and that candidate
    /// refitted: an upper bound of the misfit the tolerances allow without
    /// the model's own discretisation error (which falls with the step).
    /// Computed only when `allowed` does not agree and nothing is named.
    pub allowed_half_step: Option<f64>,
}

impl Excess {
    /// The least excess the tolerances allow, at the model's step or half of it.
    pub fn least_allowed(&self) -> f64 {
        self.allowed_half_step
            .map_or(self.allowed, |h| h.min(self.allowed))
    }
}

/// The verdict: *explained* when a cause is named, else *agrees* when the
/// tolerances allow a misfit within `agree_excess` (at the model's step or
/// half of it: the model's own discretisation is no discrepancy of the
/// physics), else *unexplained*.
pub fn kind(named: bool, excess: &Excess, agree_excess: f64) -> VerdictKind {
    if named {
        VerdictKind::Explained
    } else if excess.least_allowed() <= agree_excess {
        VerdictKind::Agrees
    } else {
        VerdictKind::Unexplained
    }
}

/// `value` against `no_effect` in words: `-40.0 % from 1e9` or `+3.2e-13 from 0`.
fn change(value: f64, no_effect: f64) -> String {
    if no_effect != 0.0 {
        format!("{:+.1} % from {no_effect:.4e}", 100.0 * (value / no_effect - 1.0))
    } else {
        format!("{value:+.3e} from 0")
    }
}

/// A fitted cause's parameters in words, with their tolerances.
fn fitted(r: &CauseResult, from: usize) -> String {
    r.params[from..]
        .iter()
        .map(|p| {
            format!(
                "{}{} = {:.4e} ({}; 95 % [{:.4e}, {:.4e}], tolerance [{:.4e}, {:.4e}])",
                p.path,
                p.deviation
                    .map(|d| format!(" ({d} of each experiment's known value)"))
                    .unwrap_or_default(),
                p.value,
                change(p.value, p.no_effect),
                p.interval.0,
                p.interval.1,
                p.tolerance.0,
                p.tolerance.1
            )
        })
        .collect::<Vec<_>>()
        .join(", ")
}

/// The one-sentence verdict.
#[allow(clippy::too_many_arguments)] // the verdict reads every part of the diagnosis
pub fn sentence(
    kind: VerdictKind,
    named: &[String],
    ambiguous_with: Option<&str>,
    results: &[CauseResult],
    combined: Option<&CauseResult>,
    excess: &Excess,
    signature: &ResidualSignature,
    opts: &DiagnoseOptions,
) -> String {
    let find = |n: &str| results.iter().find(|r| r.name == n);
    match kind {
        VerdictKind::Explained => {
            let share = 1.0 - excess.remaining.max(0.0) / excess.nominal.max(opts.noise_floor.max(1e-3));
            let tail = format!(
                "explains {:.0} % of the excess held-out misfit ({:.2} -> {:.2} noise variances per sample above the noise)",
                100.0 * share,
                excess.nominal,
                excess.remaining
            );
            match (named, ambiguous_with) {
                ([one], Some(other)) => format!(
                    "{one} or {other}: both explain the discrepancy equally well; these experiments cannot tell them apart"
                ),
                ([one], None) => {
                    let r = find(one);
                    format!(
                        "{one}: {}; {} {tail}",
                        r.map(|r| r.description.as_str()).unwrap_or_default(),
                        r.map(|r| fitted(r, 0)).unwrap_or_default()
                    )
                }
                (many, _) => {
                    let pair = combined.map(|c| fitted(c, 0)).unwrap_or_default();
                    format!(
                        "{}: {} effects, each outside its tolerance; {pair} {tail}",
                        many.join(" and "),
                        many.len()
                    )
                }
            }
        }
        VerdictKind::Agrees => {
            let within = results
                .iter()
                .chain(combined)
                .filter(|r| r.significant && !r.relevant)
                .min_by(|a, b| a.cost_allowed.total_cmp(&b.cost_allowed))
                .map(|r| {
                    format!(
                        "; the best fit, {}, stays within tolerance or explains little: {}",
                        r.name,
                        fitted(r, 0)
                    )
                })
                .unwrap_or_default();
            let step = match excess.allowed_half_step {
                Some(h) if excess.allowed > opts.agree_excess => format!(
                    " at the model's step, {h:.2} with the step halved and refitted: the rest is the model's own discretisation (a finer numerics.dt removes it)"
                ),
                _ => String::new(),
            };
            format!(
                "agrees: the nominal model misses the held-out data by {:.2} noise variances per sample above the noise, {:.2} with the parameters moved within their tolerances{step} (at most {:.2} agrees){within}",
                excess.nominal, excess.allowed, opts.agree_excess
            )
        }
        VerdictKind::Unexplained => {
            let best = results
                .iter()
                .max_by(|a, b| a.heldout_gain.total_cmp(&b.heldout_gain));
            let best = best
                .map(|r| {
                    format!(
                        "the best, {}, explains {:.0} %{}",
                        r.name,
                        100.0 * r.heldout_gain,
                        if r.significant && !r.params.iter().any(|p| p.outside_tolerance) {
                            " within its tolerance"
                        } else {
                            ""
                        }
                    )
                })
                .unwrap_or_default();
            let pair = combined
                .map(|c| format!(", the best pair, {}, {:.0} %", c.name, 100.0 * c.heldout_gain))
                .unwrap_or_default();
            format!(
                "unexplained: the model misses the held-out data by {:.1} noise variances per sample above the noise and no cause of the library explains {:.0} % of it outside its tolerance ({best}{pair}); residual: {}",
                excess.nominal,
                100.0 * opts.min_share,
                signature.summary()
            )
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_three_verdicts_follow_the_excess() {
        let e = |nominal, remaining, allowed| Excess {
            nominal,
            remaining,
            allowed,
            allowed_half_step: None,
        };
        // A cause named: explained, whatever remains.
        assert_eq!(kind(true, &e(50.0, 0.1, 40.0), 1.0), VerdictKind::Explained);
        assert_eq!(kind(true, &e(50.0, 20.0, 40.0), 1.0), VerdictKind::Explained);
        // Nothing named, a large misfit the tolerances cannot remove.
        assert_eq!(
            kind(false, &e(1064.0, 1064.0, 900.0), 1.0),
            VerdictKind::Unexplained
        );
        // Nothing named, a 0.6 % bulk-modulus shift (inside ±5 %) brings it to the noise.
        assert_eq!(kind(false, &e(19.4, 19.4, 0.35), 1.0), VerdictKind::Agrees);
        assert_eq!(kind(false, &e(0.05, 0.05, 0.05), 1.0), VerdictKind::Agrees);
        // The misfit the tolerances leave is the model's step: it agrees
        // once the halved step leaves less than the limit, not before.
        let step = |half| Excess {
            allowed_half_step: Some(half),
            ..e(15.0, 15.0, 1.09)
        };
        assert_eq!(kind(false, &step(0.3), 1.0), VerdictKind::Agrees);
        assert_eq!(kind(false, &step(1.05), 1.0), VerdictKind::Unexplained);
        assert_eq!(VerdictKind::Unexplained.as_str(), "unexplained");
    }
}
