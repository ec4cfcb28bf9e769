//! Spearman's rank correlation of a metric with each sampled parameter: the
//! sensitivity ranking of `cranesim report`.
//!
//! ρ_s is Pearson's correlation of the ranks (ties take the mean of the
//! ranks they span, so ρ_s is exactly 1 for any strictly increasing
//! relation and stays defined for choice parameters with few values). It
//! measures monotone influence without assuming linearity; what it misses
//! (non-monotone effects, interactions) the Sobol indices of the
//! sensitivity study give.
//!
//! Its 95 % interval uses Fisher's z = atanh(ρ_s) with the standard error
//! √(1.06 / (n − 3)) that Fieller, Hartley & Pearson (1957, Biometrika 44,
//! 470–481, Table 1) found for rank correlations of bivariate normal
//! samples (the 1.06 corrects Pearson's 1/(n − 3) for ranking).

use serde::Serialize;

/// z of the two-sided 95 % normal interval.
const Z95: f64 = 1.959_963_984_540_054;

/// Fewest complete pairs for which a correlation is reported (the z
/// transform needs n > 3).
pub const MIN_PAIRS: usize = 4;

/// The ranks of `v` (1-based; ties share the mean of their ranks). `v`
/// must be finite.
pub fn ranks(v: &[f64]) -> Vec<f64> {
    let mut order: Vec<usize> = (0..v.len()).collect();
    order.sort_by(|&a, &b| v[a].total_cmp(&v[b]));
    let mut r = vec![0.0; v.len()];
    let mut i = 0;
    while i < order.len() {
        let mut j = i;
        while j + 1 < order.len() && v[order[j + 1]] == v[order[i]] {
            j += 1;
        }
        // Ranks i+1 ..= j+1 share their mean.
        let shared = (i + j) as f64 / 2.0 + 1.0;
        for &k in &order[i..=j] {
            r[k] = shared;
        }
        i = j + 1;
    }
    r
}

/// Pearson's correlation of `x` and `y` (equal lengths); None when either
/// has no spread.
fn pearson(x: &[f64], y: &[f64]) -> Option<f64> {
    let n = x.len() as f64;
    let (mx, my) = (x.iter().sum::<f64>() / n, y.iter().sum::<f64>() / n);
    let (mut sxy, mut sxx, mut syy) = (0.0, 0.0, 0.0);
    for (a, b) in x.iter().zip(y) {
        sxy += (a - mx) * (b - my);
        sxx += (a - mx) * (a - mx);
        syy += (b - my) * (b - my);
    }
    (sxx > 0.0 && syy > 0.0).then(|| (sxy / (sxx * syy).sqrt()).clamp(-1.0, 1.0))
}

/// Spearman's ρ with its interval.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Spearman {
    /// Rank correlation, −1 ..= 1.
    pub rho: f64,
    /// Lower end of the 95 % interval.
    pub low: f64,
    /// Upper end of the 95 % interval.
    pub high: f64,
    /// Complete pairs used.
    pub n: usize,
}

impl Spearman {
    /// ρ_s of the pairs (x_i, y_i) where both are finite; None with fewer
    /// than [`MIN_PAIRS`] such pairs or when either side is constant.
    pub fn of(x: &[f64], y: &[f64]) -> Option<Spearman> {
        let (xs, ys): (Vec<f64>, Vec<f64>) = x
            .iter()
            .zip(y)
            .filter(|(a, b)| a.is_finite() && b.is_finite())
            .map(|(a, b)| (*a, *b))
            .unzip();
        let n = xs.len();
        if n < MIN_PAIRS {
            return None;
        }
        let rho = pearson(&ranks(&xs), &ranks(&ys))?;
        let se = (1.06 / (n as f64 - 3.0)).sqrt();
        let z = rho.clamp(-0.999_999_999, 0.999_999_999).atanh();
        Some(Spearman {
            rho,
            low: (z - Z95 * se).tanh(),
            high: (z + Z95 * se).tanh(),
            n,
        })
    }
}

/// One parameter's influence on one metric.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Influence {
    /// Parameter path.
    pub parameter: String,
    /// Its rank correlation with the metric (None: too few pairs or no spread).
    pub spearman: Option<Spearman>,
}

/// The parameters of `parameters` (name, values) ordered by |ρ_s| with
/// `metric`, strongest first; those without a correlation last, in their
/// given order.
pub fn ranking(metric: &[f64], parameters: &[(&str, &[f64])]) -> Vec<Influence> {
    let mut v: Vec<Influence> = parameters
        .iter()
        .map(|(name, x)| Influence {
            parameter: name.to_string(),
            spearman: Spearman::of(x, metric),
        })
        .collect();
    let key = |i: &Influence| i.spearman.map_or(-1.0, |s| s.rho.abs());
    v.sort_by(|a, b| key(b).total_cmp(&key(a)));
    v
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};

    #[test]
    fn ties_share_the_mean_rank() {
        assert_eq!(ranks(&[3.0, 1.0, 2.0, 2.0]), vec![4.0, 1.0, 2.5, 2.5]);
        assert_eq!(ranks(&[5.0, 5.0, 5.0]), vec![2.0, 2.0, 2.0]);
    }

    #[test]
    fn a_strictly_monotone_relation_has_rho_one() {
        let x: Vec<f64> = (0..50).map(|i| i as f64 * 0.1).collect();
        let up: Vec<f64> = x.iter().map(|v| v.exp()).collect();
        let down: Vec<f64> = x.iter().map(|v| -v.powi(3)).collect();
        assert_eq!(Spearman::of(&x, &up).unwrap().rho, 1.0);
        assert_eq!(Spearman::of(&x, &down).unwrap().rho, -1.0);
    }

    #[test]
    fn hand_computed_value_with_ties() {
        // Ranks x: 1, 2.5, 2.5, 4, 5; y: 2, 1, 3, 5, 4. Pearson of the
        // ranks: sxy = 7, sxx = 9.5, syy = 10 -> 7 / sqrt(95).
        let s = Spearman::of(&[1.0, 2.0, 2.0, 3.0, 4.0], &[2.0, 1.0, 3.0, 5.0, 4.0]).unwrap();
        assert!((s.rho - 7.0 / 95f64.sqrt()).abs() < 1e-15, "{}", s.rho);
        assert!(s.low < s.rho && s.rho < s.high);
    }

    #[test]
    fn undefined_without_spread_or_pairs() {
        assert!(Spearman::of(&[1.0, 1.0, 1.0, 1.0], &[1.0, 2.0, 3.0, 4.0]).is_none());
        assert!(Spearman::of(&[1.0, 2.0, f64::NAN, 4.0], &[1.0, 2.0, 3.0, 4.0]).is_none());
    }

    /// For a bivariate normal with correlation r the population Spearman
    /// coefficient is (6/π) asin(r/2) (Pearson 1907); with r = 0.5 that is
    /// 0.4826. Over 200 samples of n = 300 the 95 % interval covers it in
    /// 95 % of them: the count must lie within 3 binomial sd of 190.
    #[test]
    fn the_interval_covers_the_population_value_at_its_level() {
        let r: f64 = 0.5;
        let truth = 6.0 / std::f64::consts::PI * (r / 2.0).asin();
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        let mut normal = move || {
            // Box–Muller from two uniforms on (0, 1].
            let (u, v): (f64, f64) = (1.0 - rng.random::<f64>(), rng.random());
            (-2.0 * u.ln()).sqrt() * (2.0 * std::f64::consts::PI * v).cos()
        };
        let trials = 200;
        let mut covered = 0;
        for _ in 0..trials {
            let (x, y): (Vec<f64>, Vec<f64>) = (0..300)
                .map(|_| {
                    let (a, b) = (normal(), normal());
                    (a, r * a + (1.0 - r * r).sqrt() * b)
                })
                .unzip();
            let s = Spearman::of(&x, &y).unwrap();
            covered += usize::from(s.low <= truth && truth <= s.high);
        }
        let sd = (trials as f64 * 0.95 * 0.05).sqrt();
        assert!(
            (covered as f64 - 0.95 * trials as f64).abs() < 3.0 * sd,
            "{covered} of {trials}"
        );
    }

    #[test]
    fn ranking_puts_the_strongest_first() {
        let m: Vec<f64> = (0..20).map(|i| i as f64).collect();
        let weak: Vec<f64> = (0..20).map(|i| ((i * 7) % 20) as f64).collect();
        let strong: Vec<f64> = m.iter().map(|v| -v).collect();
        let flat = vec![1.0; 20];
        let r = ranking(&m, &[("flat", &flat), ("weak", &weak), ("strong", &strong)]);
        let names: Vec<&str> = r.iter().map(|i| i.parameter.as_str()).collect();
        assert_eq!(names, ["strong", "weak", "flat"]);
        assert!(r[2].spearman.is_none());
    }
}
