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
    /// Engineering tolerance around `no_effect`: a fitted change inside it
    /// is no finding (issue 11: with 1e5 samples every change is
    /// statistically significant).
    pub tolerance: Tolerance,
}

/// Half-width of a parameter's engineering tolerance band around its
/// no-effect value.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Tolerance {
    /// A fraction of the no-effect value (0.05: ±5 %).
    Relative(f64),
    /// In the parameter's unit.
    Absolute(f64),
}

impl Tolerance {
    /// The half-width [the parameter's unit] around `no_effect`.
    pub fn half_width(&self, no_effect: f64) -> f64 {
        match *self {
            Tolerance::Relative(f) => (f * no_effect).abs(),
            Tolerance::Absolute(a) => a.abs(),
        }
    }

    /// As written on the command line and in listings: `5%` or `1e-13`.
    pub fn describe(&self) -> String {
        match *self {
            Tolerance::Relative(f) => format!("{}%", f * 100.0),
            Tolerance::Absolute(a) => format!("{a}"),
        }
    }

    /// Parses `5%` (relative) or a number (absolute, the parameter's unit);
    /// negative, zero-width is allowed (every change counts), non-finite is not.
    pub fn parse(text: &str) -> Result<Tolerance, String> {
        let t = text.trim();
        let (num, relative) = match t.strip_suffix('%') {
            Some(n) => (n.trim(), true),
            None => (t, false),
        };
        let v: f64 = num
            .parse()
            .map_err(|_| format!("`{text}` is not a tolerance; give a number in the parameter's unit or a percentage such as `5%`"))?;
        if !(v.is_finite() && v >= 0.0) {
            return Err(format!("tolerance `{text}` must be finite and >= 0"));
        }
        Ok(if relative {
            Tolerance::Relative(v / 100.0)
        } else {
            Tolerance::Absolute(v)
        })
    }
}

impl CauseParam {
    /// The tolerance band [lo, hi] around the no-effect value.
    pub fn tolerance_band(&self) -> (f64, f64) {
        let h = self.tolerance.half_width(self.no_effect);
        (self.no_effect - h, self.no_effect + h)
    }

    /// Whether a 95 % interval lies wholly outside the tolerance band (an
    /// equivalence test: the change is larger than the tolerance with 95 %
    /// confidence on that side).
    pub fn outside_tolerance(&self, interval: (f64, f64)) -> bool {
        let (lo, hi) = self.tolerance_band();
        interval.0 > hi || interval.1 < lo
    }

    /// `value` moved into the tolerance band (the nearest allowed value).
    pub fn clamp_to_tolerance(&self, value: f64) -> f64 {
        let (lo, hi) = self.tolerance_band();
        value.clamp(lo, hi)
    }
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

#[cfg(test)]
mod tests {
    use super::*;

    fn p(no_effect: f64, tolerance: Tolerance) -> CauseParam {
        CauseParam {
            path: "a",
            no_effect,
            lo: 0.0,
            hi: 10.0 * no_effect.max(1.0),
            log: false,
            start: no_effect,
            tolerance,
        }
    }

    #[test]
    fn tolerance_bands_and_the_equivalence_test() {
        let q = p(1e9, Tolerance::Relative(0.05));
        assert_eq!(q.tolerance_band(), (0.95e9, 1.05e9));
        // 0.6 % off, however narrow the interval: inside.
        assert!(!q.outside_tolerance((0.993e9, 0.995e9)));
        // Straddling the band's edge: not shown to be outside.
        assert!(!q.outside_tolerance((0.90e9, 0.96e9)));
        assert!(q.outside_tolerance((0.58e9, 0.62e9)));
        assert!(q.outside_tolerance((1.06e9, 1.2e9)));
        assert_eq!(q.clamp_to_tolerance(0.6e9), 0.95e9);
        let z = p(0.0, Tolerance::Absolute(1e-13));
        assert!(z.outside_tolerance((2e-13, 3e-13)) && !z.outside_tolerance((1e-14, 2e-13)));
        assert_eq!(Tolerance::parse("5%"), Ok(Tolerance::Relative(0.05)));
        assert_eq!(Tolerance::parse(" 1e-13 "), Ok(Tolerance::Absolute(1e-13)));
        assert!(
            Tolerance::parse("-1").is_err()
                && Tolerance::parse("x%").is_err()
                && Tolerance::parse("inf").is_err()
        );
    }
}
