//! Descriptive statistics of a sample: mean, standard deviation, quantiles.

use serde::Serialize;

/// The `q` quantile (0..=1) of `sorted` (ascending, finite), linearly
/// interpolated between order statistics (Hyndman–Fan type 7, the default
/// of numpy, polars and R); NaN for an empty slice.
pub fn quantile(sorted: &[f64], q: f64) -> f64 {
    match sorted.len() {
        0 => f64::NAN,
        1 => sorted[0],
        n => {
            let pos = q.clamp(0.0, 1.0) * (n - 1) as f64;
            let k = (pos.floor() as usize).min(n - 2);
            let w = pos - k as f64;
            sorted[k] + (sorted[k + 1] - sorted[k]) * w
        }
    }
}

/// The finite values of `v`, sorted ascending.
pub fn sorted_finite(v: &[f64]) -> Vec<f64> {
    let mut s: Vec<f64> = v.iter().copied().filter(|x| x.is_finite()).collect();
    s.sort_by(f64::total_cmp);
    s
}

/// Arithmetic mean; NaN for an empty slice.
pub fn mean(v: &[f64]) -> f64 {
    if v.is_empty() {
        return f64::NAN;
    }
    v.iter().sum::<f64>() / v.len() as f64
}

/// Sample variance (divisor n - 1, two-pass); NaN for fewer than two values.
pub fn variance(v: &[f64]) -> f64 {
    if v.len() < 2 {
        return f64::NAN;
    }
    let m = mean(v);
    v.iter().map(|x| (x - m) * (x - m)).sum::<f64>() / (v.len() - 1) as f64
}

/// The quantiles every description reports: 5 %, 50 % (median), 95 %.
pub const QUANTILES: [f64; 3] = [0.05, 0.5, 0.95];

/// What `summarize` reports of one column: count of finite values, mean,
/// sample standard deviation and the [`QUANTILES`] (NaN where undefined,
/// written as JSON null).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Describe {
    /// Number of finite values (nulls and non-ok rows are not counted).
    pub count: usize,
    /// Mean.
    pub mean: f64,
    /// Sample standard deviation (n - 1).
    pub sd: f64,
    /// 5 % quantile.
    pub q05: f64,
    /// Median.
    pub q50: f64,
    /// 95 % quantile.
    pub q95: f64,
}

impl Describe {
    /// Describes the finite values of `v` (others are ignored).
    pub fn of(v: &[f64]) -> Describe {
        let s = sorted_finite(v);
        Describe {
            count: s.len(),
            mean: mean(&s),
            sd: variance(&s).sqrt(),
            q05: quantile(&s, QUANTILES[0]),
            q50: quantile(&s, QUANTILES[1]),
            q95: quantile(&s, QUANTILES[2]),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn describe_matches_hand_computed_values() {
        let d = Describe::of(&[4.0, 1.0, f64::NAN, 3.0, 2.0, f64::INFINITY]);
        assert_eq!(d.count, 4);
        assert_eq!(d.mean, 2.5);
        assert!((d.sd - (5.0f64 / 3.0).sqrt()).abs() < 1e-15);
        assert!((d.q05 - 1.15).abs() < 1e-12, "{}", d.q05);
        assert_eq!(d.q50, 2.5);
        assert!((d.q95 - 3.85).abs() < 1e-12);
        let e = Describe::of(&[]);
        assert_eq!(e.count, 0);
        assert!(e.mean.is_nan() && e.sd.is_nan() && e.q50.is_nan());
        assert!(Describe::of(&[7.0]).sd.is_nan());
    }
}
