//! Distributions of varied parameters, as written in scenario files:
//! `dist = "fixed" | "uniform" | "normal" | "lognormal" | "triangular" | "choice" | "grid"`.
//!
//! Normal and lognormal are truncated to `[min, max]` when given and always
//! to the parameter's declared range (by rejection, so the density inside is
//! the untruncated one renormalised).

use crate::limits::MAX_GRID_STEPS;
use rand::Rng;
use rand_distr::{Distribution as _, LogNormal, Normal};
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
    /// Full-factorial axis: `values`, or `steps` equally spaced points on
    /// [min, max]. Grids that name the same `axis` are one axis: they step
    /// together (equal lengths), e.g. the end point and load of each run
    /// of a table, instead of multiplying.
    Grid {
        values: Option<Vec<f64>>,
        min: Option<f64>,
        max: Option<f64>,
        steps: Option<usize>,
        #[serde(default)]
        axis: Option<String>,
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
                    if w.iter().any(|x| !x.is_finite() || *x < 0.0) || !w.iter().any(|x| *x > 0.0) {
                        return Err(
                            "`weights` must be non-negative finite numbers with a positive sum".into(),
                        );
                    }
                }
                Ok(())
            }
            Distribution::Grid { .. } => {
                let pts = self.grid_points()?;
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
    pub fn grid_points(&self) -> Result<Vec<f64>, Invalid> {
        match self {
            Distribution::Grid {
                values: Some(v),
                min: None,
                max: None,
                steps: None,
                ..
            } => {
                if v.is_empty() {
                    Err("`values` must not be empty".into())
                } else {
                    Ok(v.clone())
                }
            }
            Distribution::Grid {
                values: None,
                min: Some(a),
                max: Some(b),
                steps: Some(n),
                ..
            } => {
                if *n < 1 {
                    return Err("`steps` must be at least 1".into());
                }
                if *n as u64 > MAX_GRID_STEPS {
                    return Err(format!(
                        "`steps` = {n} exceeds the maximum of {MAX_GRID_STEPS} points per grid axis"
                    ));
                }
                if !(a.is_finite() && b.is_finite()) {
                    return Err(format!("`min` and `max` must be finite numbers, got {a} and {b}"));
                }
                if a > b {
                    return Err("`min` is greater than `max`".into());
                }
                if *n == 1 {
                    return Ok(vec![*a]);
                }
                // a (1 - f) + b f: exact at both ends and finite for any finite a, b
                // (a + (b - a) f overflows when b - a exceeds f64::MAX).
                Ok((0..*n)
                    .map(|i| {
                        let f = i as f64 / (*n - 1) as f64;
                        a * (1.0 - f) + b * f
                    })
                    .collect())
            }
            Distribution::Grid { .. } => {
                Err("a grid needs either `values` or all of `min`, `max`, `steps`".into())
            }
            _ => Err("not a grid".into()),
        }
    }

    /// Whether this is a grid axis (enumerated, not sampled).
    pub fn is_grid(&self) -> bool {
        matches!(self, Distribution::Grid { .. })
    }

    /// The linked-axis name of a grid, if it gives one.
    pub fn grid_axis(&self) -> Option<&str> {
        match self {
            Distribution::Grid { axis, .. } => axis.as_deref(),
            _ => None,
        }
    }

    /// Draws one value (not for grids), truncated to [lo, hi].
    pub fn sample(&self, rng: &mut impl Rng, lo: f64, hi: f64) -> f64 {
        match self {
            Distribution::Fixed { value } => *value,
            Distribution::Uniform { min, max } => {
                // min (1 - u) + max u, u uniform on [0, 1): finite for any
                // finite bounds (rand's range sampler panics when max - min
                // overflows), and never outside [min, max].
                let u = rng.random::<f64>();
                (min * (1.0 - u) + max * u).clamp(*min, *max)
            }
            Distribution::Triangular { min, mode, max } => {
                triangular_inverse(rng.random::<f64>(), *min, *mode, *max)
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
                let i = match weights {
                    None => rng.random_range(0..values.len()),
                    Some(w) => weighted_index(w, rng.random::<f64>()),
                };
                values[i]
            }
            Distribution::Grid { .. } => panic!("grid axes are enumerated, not sampled"),
        }
    }
}

impl Distribution {
    /// The inverse CDF at `u` in (0, 1), truncated to [lo, hi] as
    /// [`Distribution::sample`] truncates: what a quasi-random design (the
    /// Sobol' points of `cranesim sensitivity`) maps its uniform
    /// coordinates through. Normal and lognormal: x = μ + σ Φ⁻¹(Φ(α) + u
    /// (Φ(β) − Φ(α))) between the standardised bounds α, β (in log space
    /// for the lognormal); choice: the value whose cumulative weight first
    /// exceeds u; a grid: its points, equally likely.
    pub fn quantile(&self, u: f64, lo: f64, hi: f64) -> f64 {
        use statrs::distribution::{ContinuousCDF, Normal as StdNormal};
        let unit = StdNormal::standard();
        let u = u.clamp(f64::MIN_POSITIVE, 1.0 - f64::EPSILON);
        let normal_between = |mu: f64, sigma: f64, a: f64, b: f64| {
            let (pa, pb) = (unit.cdf((a - mu) / sigma), unit.cdf((b - mu) / sigma));
            let p = (pa + u * (pb - pa)).clamp(f64::MIN_POSITIVE, 1.0 - f64::EPSILON);
            mu + sigma * unit.inverse_cdf(p)
        };
        let pick = |n: usize| ((u * n as f64).floor() as usize).min(n - 1);
        match self {
            Distribution::Fixed { value } => *value,
            Distribution::Uniform { min, max } => (min * (1.0 - u) + max * u).clamp(*min, *max),
            Distribution::Triangular { min, mode, max } => triangular_inverse(u, *min, *mode, *max),
            Distribution::Normal { mean, sd, min, max } => {
                let (a, b) = (min.unwrap_or(lo).max(lo), max.unwrap_or(hi).min(hi));
                normal_between(*mean, *sd, a, b).clamp(a, b)
            }
            Distribution::Lognormal {
                median,
                sigma,
                min,
                max,
            } => {
                let (a, b) = (min.unwrap_or(lo).max(lo), max.unwrap_or(hi).min(hi));
                let la = if a > 0.0 { a.ln() } else { f64::NEG_INFINITY };
                normal_between(median.ln(), *sigma, la, b.ln()).exp().clamp(a, b)
            }
            Distribution::Choice { values, weights } => match weights {
                None => values[pick(values.len())],
                Some(w) => values[weighted_index(w, u)],
            },
            Distribution::Grid { .. } => {
                let points = self.grid_points().expect("validated");
                points[pick(points.len())]
            }
        }
    }
}

/// The triangular distribution's inverse CDF at `u` in [0, 1) on
/// [a, b] with mode c: a + sqrt(u (b-a)(c-a)) below the mode, b -
/// sqrt((1-u)(b-a)(b-c)) above. Written with square roots of each factor and
/// on halved values when b - a overflows, so it is finite for any finite
/// bounds (rand_distr's sampler drew -inf on [2e-308, 1.8e308]).
fn triangular_inverse(u: f64, a: f64, c: f64, b: f64) -> f64 {
    if a == b {
        return a;
    }
    if !(b - a).is_finite() {
        return (2.0 * triangular_inverse(u, a / 2.0, c / 2.0, b / 2.0)).clamp(a, b);
    }
    let span = b - a;
    let x = if u * span < c - a {
        a + u.sqrt() * span.sqrt() * (c - a).sqrt()
    } else {
        b - (1.0 - u).sqrt() * span.sqrt() * (b - c).sqrt()
    };
    x.clamp(a, b)
}

/// The index chosen by `u` in [0, 1) from non-negative finite `weights`
/// with a positive sum. The weights are divided by their maximum first, so
/// the running sum stays finite for weights up to f64::MAX (`[1e308, 1e308]`
/// summed to infinity and always gave the last value).
fn weighted_index(weights: &[f64], u: f64) -> usize {
    let max = weights.iter().cloned().fold(0.0, f64::max);
    let scaled: Vec<f64> = weights.iter().map(|w| w / max).collect();
    let total: f64 = scaled.iter().sum();
    let mut left = u * total;
    for (i, w) in scaled.iter().enumerate() {
        if left < *w {
            return i;
        }
        left -= w;
    }
    // Rounding at the top end: the last value with a positive weight.
    scaled
        .iter()
        .rposition(|w| *w > 0.0)
        .expect("validated positive sum")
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

/// Error function (statrs).
pub use statrs::function::erf::erf;

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::cycle_stream;

    /// Share of draws equal to `values[0]` over 20 000 cycles.
    fn share_of_first(d: &Distribution) -> f64 {
        let Distribution::Choice { values, .. } = d else {
            unreachable!()
        };
        let n = 20_000;
        let hits = (0..n)
            .filter(|&c| d.sample(&mut cycle_stream(3, c), 0.0, 10.0) == values[0])
            .count();
        hits as f64 / n as f64
    }

    /// The inverse CDFs against closed forms: the median of a normal is its
    /// mean, its 97.5 % point mean + 1.959964 sd; a lognormal's median is its
    /// median; truncation maps (0, 1) onto [min, max]; a choice with
    /// weights 1:3 gives the first value below u = 0.25.
    #[test]
    fn quantiles_match_closed_forms() {
        let n = Distribution::Normal {
            mean: 580.0,
            sd: 100.0,
            min: None,
            max: None,
        };
        assert!((n.quantile(0.5, -1e9, 1e9) - 580.0).abs() < 1e-9);
        assert!((n.quantile(0.975, -1e9, 1e9) - (580.0 + 195.9964)).abs() < 1e-3);
        let t = Distribution::Normal {
            mean: 580.0,
            sd: 100.0,
            min: Some(500.0),
            max: Some(600.0),
        };
        assert!((t.quantile(1e-12, -1e9, 1e9) - 500.0).abs() < 1e-6);
        assert!((t.quantile(1.0 - 1e-12, -1e9, 1e9) - 600.0).abs() < 1e-6);
        let l = Distribution::Lognormal {
            median: 8e8,
            sigma: 0.3,
            min: Some(3e8),
            max: Some(1.8e9),
        };
        // The truncation is nearly symmetric in log space: median ~ 8e8.
        assert!((l.quantile(0.5, 0.0, 1e12) / 8e8 - 1.0).abs() < 0.01);
        let c = Distribution::Choice {
            values: vec![1.0, 3.0],
            weights: Some(vec![1.0, 3.0]),
        };
        assert_eq!((c.quantile(0.2, 0.0, 5.0), c.quantile(0.3, 0.0, 5.0)), (1.0, 3.0));
        let u = Distribution::Uniform { min: 2.0, max: 4.0 };
        assert_eq!(u.quantile(0.25, 0.0, 5.0), 2.5);
    }

    #[test]
    fn extreme_weights_are_normalised_not_overflowed() {
        // [1e308, 1e308] summed to infinity and always gave the second value.
        let huge = Distribution::Choice {
            values: vec![1.0, 2.0],
            weights: Some(vec![1e308, 1e308]),
        };
        assert!(huge.validate(0.0, 10.0).is_ok());
        // Binomial sd of the share at n = 20 000: 0.0035; 5 sd.
        assert!(
            (share_of_first(&huge) - 0.5).abs() < 0.018,
            "{}",
            share_of_first(&huge)
        );
        let skewed = Distribution::Choice {
            values: vec![1.0, 2.0],
            weights: Some(vec![1e-300, 3e-300]),
        };
        assert!((share_of_first(&skewed) - 0.25).abs() < 0.016);
        let zero_first = Distribution::Choice {
            values: vec![1.0, 2.0],
            weights: Some(vec![0.0, f64::MAX]),
        };
        assert_eq!(share_of_first(&zero_first), 0.0, "a zero weight is never drawn");
        let none = Distribution::Choice {
            values: vec![1.0, 2.0],
            weights: Some(vec![0.0, 0.0]),
        };
        assert!(none.validate(0.0, 10.0).unwrap_err().contains("weights"));
    }

    #[test]
    fn triangular_inverse_cdf_matches_the_density() {
        // Mean (a + b + c) / 3 and the share below the mode (c - a) / (b - a).
        let (a, c, b) = (1.0, 2.0, 5.0);
        let n = 40_000;
        let xs: Vec<f64> = (0..n)
            .map(|i| triangular_inverse((i as f64 + 0.5) / n as f64, a, c, b))
            .collect();
        let mean = xs.iter().sum::<f64>() / n as f64;
        assert!((mean - (a + b + c) / 3.0).abs() < 1e-4, "{mean}");
        let below = xs.iter().filter(|x| **x < c).count() as f64 / n as f64;
        assert!((below - 0.25).abs() < 1e-4, "{below}");
        // The fuzzer's case: finite on the widest bounds.
        for u in [0.0, 1e-300, 0.5, 0.999999] {
            let x = triangular_inverse(u, 2.2e-308, 4e-296, f64::MAX);
            assert!(x.is_finite() && x >= 2.2e-308, "{x}");
        }
    }

    #[test]
    fn uniform_and_grid_stay_finite_for_the_widest_bounds() {
        let wide = Distribution::Uniform {
            min: -f64::MAX,
            max: f64::MAX,
        };
        for c in 0..1000 {
            let x = wide.sample(&mut cycle_stream(1, c), -f64::MAX, f64::MAX);
            assert!(x.is_finite());
        }
        let grid = Distribution::Grid {
            values: None,
            min: Some(-f64::MAX),
            max: Some(f64::MAX),
            steps: Some(5),
            axis: None,
        };
        let pts = grid.grid_points().unwrap();
        assert_eq!((pts[0], pts[2], pts[4]), (-f64::MAX, 0.0, f64::MAX));
        let too_many = Distribution::Grid {
            values: None,
            min: Some(0.0),
            max: Some(1.0),
            steps: Some(10_000_000_000),
            axis: None,
        };
        assert!(too_many.grid_points().unwrap_err().contains("maximum"));
    }
}
