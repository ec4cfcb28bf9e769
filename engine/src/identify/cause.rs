//! Candidate causes of a model–measurement discrepancy: each is a model
//! extension (parameters freed from their nominal "no effect" values, and
//! settings it needs), with the residual signature it explains. Models list
//! their causes ([`crate::sim::Model::causes`]); the diagnosis fits them.

/// One free parameter of a cause.
#[derive(Clone, Debug, PartialEq)]
pub struct CauseParam {
    /// Dotted parameter path.
    pub path: &'static str,
    /// The value at which the cause has no effect (the nominal model).
    pub no_effect: f64,
    /// Lower fit bound.
    pub lo: f64,
    /// Upper fit bound.
    pub hi: f64,
    /// Fit in log scale (requires lo > 0).
    pub log: bool,
    /// Start value of the fit (inside [lo, hi]).
    pub start: f64,
}

/// A candidate model extension.
#[derive(Clone, Debug, PartialEq)]
pub struct Cause {
    /// Short name, e.g. `bulk_modulus`.
    pub name: &'static str,
    /// What the effect is.
    pub description: &'static str,
    /// The residual signature it explains.
    pub signature: &'static str,
    /// Free parameters.
    pub params: Vec<CauseParam>,
}

impl Cause {
    /// Whether a 95 % interval [lo, hi] of parameter `i` covers the no-effect value
    /// (for a no-effect value at or beyond a bound: whether the interval reaches that bound).
    pub fn covers_no_effect(&self, i: usize, interval: (f64, f64)) -> bool {
        let p = &self.params[i];
        let ne = p.no_effect.clamp(p.lo, p.hi);
        let tol = 1e-9 * (p.hi - p.lo).abs().max(f64::MIN_POSITIVE);
        interval.0 <= ne + tol && interval.1 >= ne - tol
    }
}
