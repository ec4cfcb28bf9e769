//! Box bounds and the map of each parameter to the unit interval.

/// How a parameter is represented inside the optimiser.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Scale {
    /// Work in `p` (normalised by the bound range).
    Linear,
    /// Work in `ln p` (normalised by `ln(hi/lo)`); requires `lo > 0`.
    Log,
}

/// Box bound of one parameter (finite, `lo < hi`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bound {
    pub lo: f64,
    pub hi: f64,
    pub scale: Scale,
}

impl Bound {
    pub fn linear(lo: f64, hi: f64) -> Self {
        Bound {
            lo,
            hi,
            scale: Scale::Linear,
        }
    }

    pub fn log(lo: f64, hi: f64) -> Self {
        Bound {
            lo,
            hi,
            scale: Scale::Log,
        }
    }

    /// Checks that the bound is usable: finite, `lo < hi`, `lo > 0` for `Log`.
    pub fn validate(&self) -> Result<(), String> {
        if !(self.lo.is_finite() && self.hi.is_finite()) {
            return Err(format!("bound [{}, {}] is not finite", self.lo, self.hi));
        }
        if self.lo >= self.hi {
            return Err(format!("bound [{}, {}] needs lo < hi", self.lo, self.hi));
        }
        if self.scale == Scale::Log && self.lo <= 0.0 {
            return Err(format!(
                "log-scaled bound [{}, {}] needs lo > 0",
                self.lo, self.hi
            ));
        }
        Ok(())
    }

    pub fn clamp(&self, p: f64) -> f64 {
        p.clamp(self.lo, self.hi)
    }

    fn log_range(&self) -> f64 {
        self.hi.ln() - self.lo.ln()
    }

    /// Parameter → normalised coordinate in `[0, 1]` (clamped).
    pub fn to_unit(&self, p: f64) -> f64 {
        let p = self.clamp(p);
        let u = match self.scale {
            Scale::Linear => (p - self.lo) / (self.hi - self.lo),
            Scale::Log => (p.ln() - self.lo.ln()) / self.log_range(),
        };
        u.clamp(0.0, 1.0)
    }

    /// Normalised coordinate → parameter; `u ≤ 0` gives exactly `lo`,
    /// `u ≥ 1` exactly `hi`.
    pub fn from_unit(&self, u: f64) -> f64 {
        if u <= 0.0 {
            return self.lo;
        }
        if u >= 1.0 {
            return self.hi;
        }
        let p = match self.scale {
            Scale::Linear => self.lo + u * (self.hi - self.lo),
            Scale::Log => (self.lo.ln() + u * self.log_range()).exp(),
        };
        self.clamp(p)
    }

    /// `dp/du` at the normalised coordinate `u`.
    pub fn dp_du(&self, u: f64) -> f64 {
        match self.scale {
            Scale::Linear => self.hi - self.lo,
            Scale::Log => self.from_unit(u) * self.log_range(),
        }
    }
}
