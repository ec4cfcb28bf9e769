//! Distributions of varied parameters, as written in scenario files:
//! `dist = "fixed" | "uniform" | "normal" | "lognormal" | "triangular" | "choice" | "grid"`.
//!
//! Normal and lognormal are truncated to `[min, max]` when given and always
//! to the parameter's declared range (by rejection, so the density inside is
//! the untruncated one renormalised).

use rand::Rng;
use rand_distr::{Distribution as _, LogNormal, Normal, Triangular};
use serde::{Deserialize, Serialize};

/// A parameter distribution.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "dist", rename_all = "lowercase", deny_unknown_fields)]
pub enum Distribution {
    /// Always `value`.
    Fixed { value: f64 },
    /// Uniform on [min, max].
    Uniform { min: f64, max: f64 },
    /// Normal with `mean` and standard deviation `sd`, optionally truncated.
    Normal {
        mean: f64,
        sd: f64,
        min: Option<f64>,
        max: Option<f64>,
    },
    /// Lognormal: ln X is normal with median `median` (= exp(mu)) and log-sd `sigma`, optionally truncated.
    Lognormal {
        median: f64,
        sigma: f64,
        min: Option<f64>,
        max: Option<f64>,
    },
    /// Triangular on [min, max] with mode `mode`.
    Triangular { min: f64, mode: f64, max: f64 },
    /// One of `values`, with optional `weights` (default equal).
    Choice {
        values: Vec<f64>,
        weights: Option<Vec<f64>>,
    },
    /// Full-factorial axis: `values`, or `steps` equally spaced points on [min, max].
    Grid {
        values: Option<Vec<f64>>,
        min: Option<f64>,
        max: Option<f64>,
        steps: Option<usize>,
    },
}

/// Why a distribution is invalid (names the field; the caller prefixes the parameter path).
pub type Invalid = String;

/// Maximum rejection attempts for truncated distributions.
const MAX_TRIES: usize = 100_000;

impl Distribution {
    /// Checks the numbers against each other and against the parameter range [lo, hi].
    pub fn validate(&self, lo: f64, hi: f64) -> Result<(), Invalid> {
        let finite = |name: &str, v: f64| {
            if v.is_finite() {
                Ok(())
            } else {
                Err(format!("`{name}` must be a finite number, got {v}"))
            }
        };
        let inside = |name: &str, v: f64| {
            finite(name, v)?;
            if v < lo || v > hi {
                Err(format!(
                    "`{name}` = {v} lies outside the parameter's allowed range [{lo}, {hi}]"
                ))
            } else {
                Ok(())
            }
        };
        let ordered = |a: f64, b: f64| {
            if a > b {
                Err(format!("`min` = {a} is greater than `max` = {b}"))
            } else {
                Ok(())
            }
        };
        match self {
            Distribution::Fixed { value } => inside("value", *value),
            Distribution::Uniform { min, max } | Distribution::Triangular { min, max, .. } => {
                inside("min", *min)?;
                inside("max", *max)?;
                ordered(*min, *max)?;
                if let Distribution::Triangular { mode, .. } = self {
                    finite("mode", *mode)?;
                    if mode < min || mode > max {
                        return Err(format!(
                            "`mode` = {mode} must lie within [min, max] = [{min}, {max}]"
                        ));
                    }
                }
                Ok(())
            }
            Distribution::Normal { mean, sd, min, max } => {
                finite("mean", *mean)?;
                finite("sd", *sd)?;
                if *sd < 0.0 {
                    return Err(format!("`sd` = {sd} must not be negative"));
                }
                self.check_truncation(*min, *max, lo, hi)
            }
            Distribution::Lognormal {
                median,
                sigma,
                min,
                max,
            } => {
                finite("median", *median)?;
                finite("sigma", *sigma)?;
                if *median <= 0.0 {
                    return Err(format!("`median` = {median} must be positive"));
                }
                if *sigma < 0.0 {
                    return Err(format!("`sigma` = {sigma} must not be negative"));
                }
                self.check_truncation(*min, *max, lo, hi)
            }
            Distribution::Choice { values, weights } => {
                if values.is_empty() {
                    return Err("`values` must not be empty".into());
                }
                for v in values {
                    inside("values", *v)?;
                }
                if let Some(w) = weights {
                    if w.len() != values.len() {
                        return Err(format!(
                            "`weights` has {} entries but `values` has {}",
                            w.len(),
                            values.len()
                        ));
                    }
                    if w.iter().any(|x| !x.is_finite() || *x < 0.0) || w.iter().sum::<f64>() <= 0.0 {
                        return Err(
                            "`weights` must be non-negative finite numbers with a positive sum".into(),
                        );
                    }
                }
                Ok(())
            }
            Distribution::Grid { .. } => {
                let pts = self.grid_points().map_err(|e| e.to_string())?;
                for v in pts {
                    inside("values", v)?;
                }
                Ok(())
            }
        }
    }

    fn check_truncation(&self, min: Option<f64>, max: Option<f64>, lo: f64, hi: f64) -> Result<(), Invalid> {
        let (a, b) = (min.unwrap_or(lo).max(lo), max.unwrap_or(hi).min(hi));
        for (n, v) in [("min", min), ("max", max)] {
            if let Some(v) = v {
                if !v.is_finite() {
                    return Err(format!("`{n}` must be a finite number, got {v}"));
                }
            }
        }
        if a > b {
            return Err(format!("truncation interval [{a}, {b}] is empty (`min` > `max`, or outside the parameter's range [{lo}, {hi}])"));
        }
        // The truncation must keep a usable share of the probability.
        let mass = self.mass_between(a, b);
        if mass < 1e-4 {
            return Err(format!(
                "truncation to [{a}, {b}] keeps only {mass:.1e} of the probability; widen `min`/`max` or move the centre"
            ));
        }
        Ok(())
    }

    /// Probability of [a, b] under the untruncated normal / lognormal.
    fn mass_between(&self, a: f64, b: f64) -> f64 {
        let cdf = |z: f64| 0.5 * (1.0 + erf(z / std::f64::consts::SQRT_2));
        match self {
            Distribution::Normal { mean, sd, .. } => {
                if *sd == 0.0 {
                    return if *mean >= a && *mean <= b { 1.0 } else { 0.0 };
                }
                cdf((b - mean) / sd) - cdf((a - mean) / sd)
            }
            Distribution::Lognormal { median, sigma, .. } => {
                let z = |x: f64| {
                    if x <= 0.0 {
                        f64::NEG_INFINITY
                    } else {
                        (x / median).ln() / sigma
                    }
                };
                if *sigma == 0.0 {
                    return if *median >= a && *median <= b { 1.0 } else { 0.0 };
                }
                cdf(z(b)) - cdf(z(a))
            }
            _ => 1.0,
        }
    }

    /// The points of a grid axis.
    pub fn grid_points(&self) -> Result<Vec<f64>, &'static str> {
        match self {
            Distribution::Grid {
                values: Some(v),
                min: None,
                max: None,
                steps: None,
            } => {
                if v.is_empty() {
                    Err("`values` must not be empty")
                } else {
                    Ok(v.clone())
                }
            }
            Distribution::Grid {
                values: None,
                min: Some(a),
                max: Some(b),
                steps: Some(n),
            } => {
                if *n < 1 {
                    return Err("`steps` must be at least 1");
                }
                if a > b {
                    return Err("`min` is greater than `max`");
                }
                if *n == 1 {
                    return Ok(vec![*a]);
                }
                Ok((0..*n)
                    .map(|i| a + (b - a) * i as f64 / (*n - 1) as f64)
                    .collect())
            }
            Distribution::Grid { .. } => Err("a grid needs either `values` or all of `min`, `max`, `steps`"),
            _ => Err("not a grid"),
        }
    }

    /// Whether this is a grid axis (enumerated, not sampled).
    pub fn is_grid(&self) -> bool {
        matches!(self, Distribution::Grid { .. })
    }

    /// Draws one value (not for grids), truncated to [lo, hi].
    pub fn sample(&self, rng: &mut impl Rng, lo: f64, hi: f64) -> f64 {
        match self {
            Distribution::Fixed { value } => *value,
            Distribution::Uniform { min, max } => {
                if min == max {
                    *min
                } else {
                    rng.random_range(*min..=*max)
                }
            }
            Distribution::Triangular { min, mode, max } => {
                if min == max {
                    *min
                } else {
                    Triangular::new(*min, *max, *mode).expect("validated").sample(rng)
                }
            }
            Distribution::Normal { mean, sd, min, max } => {
                let d = Normal::new(*mean, *sd).expect("validated");
                truncated(
                    rng,
                    |r| d.sample(r),
                    min.unwrap_or(lo).max(lo),
                    max.unwrap_or(hi).min(hi),
                )
            }
            Distribution::Lognormal {
                median,
                sigma,
                min,
                max,
            } => {
                let d = LogNormal::new(median.ln(), *sigma).expect("validated");
                truncated(
                    rng,
                    |r| d.sample(r),
                    min.unwrap_or(lo).max(lo),
                    max.unwrap_or(hi).min(hi),
                )
            }
            Distribution::Choice { values, weights } => {
                let total: f64 = weights
                    .as_ref()
                    .map(|w| w.iter().sum())
                    .unwrap_or(values.len() as f64);
                let mut u = rng.random::<f64>() * total;
                for (i, v) in values.iter().enumerate() {
                    let w = weights.as_ref().map(|w| w[i]).unwrap_or(1.0);
                    if u < w {
                        return *v;
                    }
                    u -= w;
                }
                *values.last().expect("validated non-empty")
            }
            Distribution::Grid { .. } => panic!("grid axes are enumerated, not sampled"),
        }
    }
}

fn truncated<R: Rng>(rng: &mut R, mut draw: impl FnMut(&mut R) -> f64, a: f64, b: f64) -> f64 {
    for _ in 0..MAX_TRIES {
        let x = draw(rng);
        if x >= a && x <= b {
            return x;
        }
    }
    // Validation guarantees a mass >= 1e-4, so this is (1-1e-4)^1e5 ~ 5e-5 unlikely;
    // clamp rather than fail the cycle.
    draw(rng).clamp(a, b)
}

/// Error function (Abramowitz & Stegun 7.1.26, |error| < 1.5e-7): enough
/// to judge whether a truncation keeps a usable share of probability.
pub fn erf(x: f64) -> f64 {
    let t = 1.0 / (1.0 + 0.3275911 * x.abs());
    let y = 1.0
        - (((((1.061405429 * t - 1.453152027) * t) + 1.421413741) * t - 0.284496736) * t + 0.254829592)
            * t
            * (-x * x).exp();
    y.copysign(x)
}
