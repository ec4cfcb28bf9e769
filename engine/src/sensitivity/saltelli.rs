//! Variance-based sensitivity: the Saltelli sampling design and the
//! first-order and total Sobol' indices with bootstrap intervals.
//!
//! Design (Saltelli 2002; Saltelli et al. 2010, "Variance based sensitivity
//! analysis of model output", Comput. Phys. Commun. 181, 259–270, §3):
//! from a 2k-dimensional Sobol' sequence, base sample j gives rows A_j
//! (first k coordinates) and B_j (last k); AB_j^(i) is A_j with coordinate
//! i taken from B_j. Rows are stored per base sample as A, AB^(1) .. AB^(k),
//! B: N (k + 2) evaluations, the layout of SALib's `saltelli`/`sobol`
//! samplers without second order, so its `sobol.analyze` reads our outputs.
//!
//! Estimators, with V = Var[f(A), f(B)] over both matrices:
//! - first order (Saltelli et al. 2010, Table 2 (b)):
//!   S_i = mean_j f(B_j) (f(AB_j^(i)) − f(A_j)) / V;
//! - total (Jansen 1999, Table 2 (f)):
//!   S_Ti = mean_j (f(A_j) − f(AB_j^(i)))² / (2 V).
//!
//! Outputs are first centred and scaled by their mean and standard
//! deviation over all rows (as SALib does: the estimators are not invariant
//! to a shift in finite samples, and the centred form has the smaller
//! error). A base sample with any non-finite output (a failed cycle) is
//! left out of every index. Intervals: `resamples` bootstrap resamples of
//! the base samples, the estimate ± z_0.975 × their standard deviation
//! (SALib's interval; Archer, Saltelli & Sobol' 1997).

use rand_chacha::rand_core::{RngCore, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::sobol_sequence::SobolSequence;

/// z of the two-sided 95 % normal interval.
const Z95: f64 = 1.959_963_984_540_054;

/// Least V of the standardised outputs (whose variance over all rows is
/// 1). A, B and the mixed rows all sample the same distribution, so V is
/// near 1 for any output the design resolves; far below it (here under
/// 5 %), the variance sits in a few mixed rows, e.g. an output that is
/// constant but for rare threshold crossings, and the estimators divide by
/// almost nothing (a channel at the instant motion starts gave 1e32).
const MIN_VARIANCE_SHARE: f64 = 0.05;

/// Rows per base sample for `k` inputs: A, k mixed rows, B.
pub fn rows_per_sample(k: usize) -> usize {
    k + 2
}

/// The N (k + 2) points of the design in the unit hypercube (each
/// coordinate in (0, 1)), rows in the order of the module doc, from a
/// Sobol' sequence scrambled with `seed`.
pub fn design(k: usize, n: usize, seed: u64) -> Vec<Vec<f64>> {
    let mut seq = SobolSequence::scrambled(2 * k, seed);
    let mut rows = Vec::with_capacity(n * rows_per_sample(k));
    for _ in 0..n {
        let p = seq.next_point();
        let (a, b) = p.split_at(k);
        rows.push(a.to_vec());
        for i in 0..k {
            let mut ab = a.to_vec();
            ab[i] = b[i];
            rows.push(ab);
        }
        rows.push(b.to_vec());
    }
    rows
}

/// An index with its 95 % interval.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Estimate {
    /// The estimate.
    pub value: f64,
    /// Half-width of the 95 % bootstrap interval.
    pub half_width: f64,
}

impl Estimate {
    /// Lower end of the interval.
    pub fn low(&self) -> f64 {
        self.value - self.half_width
    }

    /// Upper end of the interval.
    pub fn high(&self) -> f64 {
        self.value + self.half_width
    }
}

/// The indices of one output.
#[derive(Clone, Debug, PartialEq)]
pub struct SobolIndices {
    /// First-order index per input.
    pub first: Vec<Estimate>,
    /// Total index per input.
    pub total: Vec<Estimate>,
    /// Base samples used (all of whose rows were finite).
    pub used: usize,
}

/// Point estimates over base samples `js` of the standardised outputs.
struct Blocks<'a> {
    y: &'a [f64],
    k: usize,
}

impl Blocks<'_> {
    fn a(&self, j: usize) -> f64 {
        self.y[j * (self.k + 2)]
    }
    fn ab(&self, j: usize, i: usize) -> f64 {
        self.y[j * (self.k + 2) + 1 + i]
    }
    fn b(&self, j: usize) -> f64 {
        self.y[j * (self.k + 2) + self.k + 1]
    }

    /// V: the variance of f(A) and f(B) together over the base samples `js`.
    fn variance(&self, js: &[usize]) -> f64 {
        let both: Vec<f64> = js.iter().flat_map(|&j| [self.a(j), self.b(j)]).collect();
        let m = both.iter().sum::<f64>() / both.len() as f64;
        both.iter().map(|x| (x - m).powi(2)).sum::<f64>() / both.len() as f64
    }

    /// (S_i, S_Ti) for every i over the base samples `js`; None without variance.
    fn indices(&self, js: &[usize]) -> Option<(Vec<f64>, Vec<f64>)> {
        let n = js.len() as f64;
        let v = self.variance(js);
        if v <= 0.0 || !v.is_finite() {
            return None;
        }
        let first = (0..self.k)
            .map(|i| {
                js.iter()
                    .map(|&j| self.b(j) * (self.ab(j, i) - self.a(j)))
                    .sum::<f64>()
                    / n
                    / v
            })
            .collect();
        let total = (0..self.k)
            .map(|i| {
                js.iter()
                    .map(|&j| (self.a(j) - self.ab(j, i)).powi(2))
                    .sum::<f64>()
                    / n
                    / (2.0 * v)
            })
            .collect();
        Some((first, total))
    }
}

/// Sample standard deviation (n − 1).
fn sd(v: &[f64]) -> f64 {
    let m = v.iter().sum::<f64>() / v.len() as f64;
    (v.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (v.len() as f64 - 1.0)).sqrt()
}

/// The Sobol' indices of the outputs `y` of a [`design`] for `k` inputs
/// (rows in design order), with `resamples` bootstrap resamples drawn from
/// `seed`. None with fewer than 2 usable base samples or an output without
/// variance.
pub fn sobol_indices(y: &[f64], k: usize, resamples: usize, seed: u64) -> Option<SobolIndices> {
    let per = rows_per_sample(k);
    let n = y.len() / per;
    let usable: Vec<usize> = (0..n)
        .filter(|&j| y[j * per..(j + 1) * per].iter().all(|v| v.is_finite()))
        .collect();
    if usable.len() < 2 {
        return None;
    }
    let rows: Vec<f64> = usable
        .iter()
        .flat_map(|&j| y[j * per..(j + 1) * per].iter().copied())
        .collect();
    let mean = rows.iter().sum::<f64>() / rows.len() as f64;
    let scale = (rows.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / rows.len() as f64).sqrt();
    if scale <= 0.0 || !scale.is_finite() {
        return None;
    }
    let z: Vec<f64> = rows.iter().map(|v| (v - mean) / scale).collect();
    let blocks = Blocks { y: &z, k };
    let all: Vec<usize> = (0..usable.len()).collect();
    if blocks.variance(&all) < MIN_VARIANCE_SHARE {
        return None;
    }
    let (first, total) = blocks.indices(&all)?;
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut boot_first = vec![Vec::with_capacity(resamples); k];
    let mut boot_total = vec![Vec::with_capacity(resamples); k];
    let m = usable.len() as u64;
    for _ in 0..resamples {
        // Uniform index below m: the high half of a 64 × 64-bit product (Lemire).
        let pick: Vec<usize> = (0..usable.len())
            .map(|_| ((rng.next_u64() as u128 * m as u128) >> 64) as usize)
            .collect();
        if let Some((f, t)) = blocks.indices(&pick) {
            for i in 0..k {
                boot_first[i].push(f[i]);
                boot_total[i].push(t[i]);
            }
        }
    }
    let with_interval = |point: &[f64], boot: &[Vec<f64>]| -> Vec<Estimate> {
        point
            .iter()
            .zip(boot)
            .map(|(&value, b)| Estimate {
                value,
                half_width: if b.len() > 1 { Z95 * sd(b) } else { f64::NAN },
            })
            .collect()
    };
    Some(SobolIndices {
        first: with_interval(&first, &boot_first),
        total: with_interval(&total, &boot_total),
        used: usable.len(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    /// Ishigami & Homma (1990): f = sin x1 + a sin² x2 + b x3⁴ sin x1 on
    /// [−π, π]³, a = 7, b = 0.1. Analytic variances (Sobol' & Levitan 1999):
    /// V1 = 1/2 (1 + b π⁴/5)², V2 = a²/8, V13 = b² π⁸ (1/18 − 1/50),
    /// V = V1 + V2 + V13 + ... → S1 = 0.3139, S2 = 0.4424, S3 = 0,
    /// ST1 = 0.5576, ST2 = 0.4424, ST3 = 0.2437.
    fn ishigami(x: &[f64]) -> f64 {
        let (a, b) = (7.0, 0.1);
        let x: Vec<f64> = x.iter().map(|u| -PI + 2.0 * PI * u).collect();
        x[0].sin() + a * x[1].sin().powi(2) + b * x[2].powi(4) * x[0].sin()
    }

    fn analytic() -> ([f64; 3], [f64; 3]) {
        let (a, b) = (7.0f64, 0.1f64);
        let v1 = 0.5 * (1.0 + b * PI.powi(4) / 5.0).powi(2);
        let v2 = a * a / 8.0;
        let v13 = b * b * PI.powi(8) * (1.0 / 18.0 - 1.0 / 50.0);
        let v = v1 + v2 + v13;
        ([v1 / v, v2 / v, 0.0], [(v1 + v13) / v, v2 / v, v13 / v])
    }

    /// With N = 4096 base samples the estimates lie within their bootstrap
    /// intervals' reach of the analytic values (3 half-widths: the
    /// intervals are 95 % ones and there are six indices), and the
    /// intervals are tight (< 0.05).
    #[test]
    fn ishigami_indices_match_the_analytic_values() {
        let (s1, st) = analytic();
        assert!((s1[0] - 0.3139).abs() < 1e-4 && (st[2] - 0.2437).abs() < 1e-4);
        let x = design(3, 4096, 11);
        let y: Vec<f64> = x.iter().map(|r| ishigami(r)).collect();
        let r = sobol_indices(&y, 3, 500, 3).unwrap();
        assert_eq!(r.used, 4096);
        for i in 0..3 {
            for (e, truth, what) in [(r.first[i], s1[i], "S1"), (r.total[i], st[i], "ST")] {
                assert!(e.half_width < 0.05, "{what}{i} interval {}", e.half_width);
                assert!(
                    (e.value - truth).abs() < 3.0 * e.half_width.max(0.005),
                    "{what}{i} = {} ± {}, analytic {truth}",
                    e.value,
                    e.half_width
                );
            }
        }
    }

    /// An additive function y = Σ c_i x_i has S_i = S_Ti = c_i² / Σ c², and
    /// a failed base sample (NaN) is left out, not propagated.
    #[test]
    fn additive_function_and_failed_samples() {
        let c = [1.0, 2.0, 0.0];
        let x = design(3, 1024, 2);
        let mut y: Vec<f64> = x
            .iter()
            .map(|r| r.iter().zip(&c).map(|(a, b)| a * b).sum())
            .collect();
        y[5 * 5 + 2] = f64::NAN;
        let r = sobol_indices(&y, 3, 200, 1).unwrap();
        assert_eq!(r.used, 1023);
        for (i, ci) in c.iter().enumerate() {
            let truth = ci * ci / 5.0;
            assert!(
                (r.first[i].value - truth).abs() < 0.02,
                "S{i} {}",
                r.first[i].value
            );
            assert!(
                (r.total[i].value - truth).abs() < 0.02,
                "ST{i} {}",
                r.total[i].value
            );
        }
        assert!(
            sobol_indices(&vec![1.0; 5 * 10], 3, 10, 1).is_none(),
            "no variance"
        );
    }

    /// An output constant but for one mixed row has its variance outside
    /// A and B: no indices (they would divide by ~0), rather than garbage.
    #[test]
    fn variance_only_in_mixed_rows_gives_no_indices() {
        let mut y = vec![1.0; 5 * 64];
        y[3 * 5 + 2] = 2.0;
        assert!(sobol_indices(&y, 3, 10, 1).is_none());
    }

    #[test]
    fn design_rows_mix_one_column_each() {
        let x = design(2, 4, 9);
        assert_eq!(x.len(), 16);
        let (a, ab1, ab2, b) = (&x[4], &x[5], &x[6], &x[7]);
        assert_eq!((ab1[0], ab1[1]), (b[0], a[1]));
        assert_eq!((ab2[0], ab2[1]), (a[0], b[1]));
    }
}
