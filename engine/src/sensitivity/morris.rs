//! Morris screening (Morris 1991, "Factorial sampling plans for
//! preliminary computational experiments", Technometrics 33, 161–174):
//! elementary effects along random one-at-a-time trajectories on a
//! p-level grid, summarised by μ* = mean |EE| (Campolongo, Cariboni &
//! Saltelli 2007, Environ. Model. Softw. 22, 1509–1518), μ and σ. The cheap
//! first step when there are many parameters: r (k + 1) runs, against
//! N (k + 2) for Sobol' indices.
//!
//! Trajectory: a base point on the grid {0, 1/(p−1), ..., 1}^k, then each
//! factor in a random order moved by Δ = p / (2 (p − 1)) up, or down where
//! up would leave [0, 1] (for even p every level has exactly one of the
//! two). Rows are stored per trajectory, k + 1 each: SALib's layout.

use rand_chacha::rand_core::{RngCore, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// The grid step Δ of a p-level design.
pub fn delta(levels: usize) -> f64 {
    levels as f64 / (2.0 * (levels as f64 - 1.0))
}

fn below(rng: &mut ChaCha8Rng, n: usize) -> usize {
    ((rng.next_u64() as u128 * n as u128) >> 64) as usize
}

/// `trajectories` trajectories of k + 1 points each for `k` factors on a
/// `levels`-level grid (even, at least 2), from `seed`.
pub fn morris_design(k: usize, trajectories: usize, levels: usize, seed: u64) -> Vec<Vec<f64>> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let d = delta(levels);
    let step = 1.0 / (levels as f64 - 1.0);
    let mut rows = Vec::with_capacity(trajectories * (k + 1));
    for _ in 0..trajectories {
        let mut x: Vec<f64> = (0..k).map(|_| below(&mut rng, levels) as f64 * step).collect();
        let mut order: Vec<usize> = (0..k).collect();
        for i in (1..k).rev() {
            order.swap(i, below(&mut rng, i + 1));
        }
        rows.push(x.clone());
        for &i in &order {
            x[i] = if x[i] + d <= 1.0 + 1e-12 {
                x[i] + d
            } else {
                x[i] - d
            };
            // Snap to the grid (Δ is a whole number of steps for even p).
            x[i] = (x[i] / step).round() * step;
            rows.push(x.clone());
        }
    }
    rows
}

/// A parameter's screening measures.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Screening {
    /// μ* = mean |EE|.
    pub mu_star: f64,
    /// Half-width of μ*'s 95 % bootstrap interval (over trajectories).
    pub mu_star_half_width: f64,
    /// μ = mean EE (signed: cancels for non-monotone effects).
    pub mu: f64,
    /// σ = sd of EE (n − 1): non-linearity or interactions.
    pub sigma: f64,
}

/// The elementary effects of every factor per usable trajectory.
fn effects(x: &[Vec<f64>], y: &[f64], k: usize) -> Vec<Vec<f64>> {
    let per = k + 1;
    (0..y.len() / per)
        .filter(|&t| y[t * per..(t + 1) * per].iter().all(|v| v.is_finite()))
        .map(|t| {
            let mut ee = vec![f64::NAN; k];
            for j in 0..k {
                let (a, b) = (&x[t * per + j], &x[t * per + j + 1]);
                let i = (0..k).find(|&i| a[i] != b[i]).expect("one factor moves per step");
                ee[i] = (y[t * per + j + 1] - y[t * per + j]) / (b[i] - a[i]);
            }
            ee
        })
        .collect()
}

/// The screening measures of the outputs `y` of a [`morris_design`] `x`
/// for `k` factors; trajectories with a non-finite output are left out.
/// None with fewer than 2 usable trajectories.
pub fn morris_measures(
    x: &[Vec<f64>],
    y: &[f64],
    k: usize,
    resamples: usize,
    seed: u64,
) -> Option<(Vec<Screening>, usize)> {
    let ee = effects(x, y, k);
    let n = ee.len();
    if n < 2 {
        return None;
    }
    let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len() as f64;
    let sd = |v: &[f64]| {
        let m = mean(v);
        (v.iter().map(|e| (e - m).powi(2)).sum::<f64>() / (v.len() as f64 - 1.0)).sqrt()
    };
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let picks: Vec<Vec<usize>> = (0..resamples)
        .map(|_| (0..n).map(|_| below(&mut rng, n)).collect())
        .collect();
    let out = (0..k)
        .map(|i| {
            let e: Vec<f64> = ee.iter().map(|t| t[i]).collect();
            let abs: Vec<f64> = e.iter().map(|v| v.abs()).collect();
            let boot: Vec<f64> = picks
                .iter()
                .map(|p| mean(&p.iter().map(|&j| abs[j]).collect::<Vec<_>>()))
                .collect();
            Screening {
                mu_star: mean(&abs),
                mu_star_half_width: if boot.len() > 1 {
                    1.959_963_984_540_054 * sd(&boot)
                } else {
                    f64::NAN
                },
                mu: mean(&e),
                sigma: sd(&e),
            }
        })
        .collect();
    Some((out, n))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every step moves one factor by exactly Δ and stays on the grid in
    /// [0, 1]; every factor moves once per trajectory.
    #[test]
    fn trajectories_move_one_factor_by_delta() {
        let (k, p) = (5, 4);
        let x = morris_design(k, 30, p, 3);
        assert_eq!(x.len(), 30 * (k + 1));
        for t in 0..30 {
            let mut moved = vec![0; k];
            for j in 0..k {
                let (a, b) = (&x[t * (k + 1) + j], &x[t * (k + 1) + j + 1]);
                let diff: Vec<usize> = (0..k).filter(|&i| a[i] != b[i]).collect();
                assert_eq!(diff.len(), 1);
                assert!(((b[diff[0]] - a[diff[0]]).abs() - delta(p)).abs() < 1e-12);
                moved[diff[0]] += 1;
            }
            assert!(moved.iter().all(|&m| m == 1));
            assert!(x[t * (k + 1)..(t + 1) * (k + 1)]
                .iter()
                .flatten()
                .all(|v| (0.0..=1.0).contains(v)));
        }
    }

    /// y = 3 x1 − 2 x2 + 0 x3: the elementary effects are the slopes
    /// exactly, so μ* = (3, 2, 0), μ = (3, −2, 0), σ = 0; y = x1 x2 adds
    /// spread (σ > 0) through the interaction.
    #[test]
    fn linear_slopes_and_interactions() {
        let x = morris_design(3, 20, 4, 1);
        let y: Vec<f64> = x.iter().map(|r| 3.0 * r[0] - 2.0 * r[1]).collect();
        let (m, n) = morris_measures(&x, &y, 3, 100, 1).unwrap();
        assert_eq!(n, 20);
        for (i, (ms, mu)) in [(3.0, 3.0), (2.0, -2.0), (0.0, 0.0)].iter().enumerate() {
            assert!((m[i].mu_star - ms).abs() < 1e-12 && (m[i].mu - mu).abs() < 1e-12 && m[i].sigma < 1e-12);
        }
        let y: Vec<f64> = x.iter().map(|r| r[0] * r[1]).collect();
        let (m, _) = morris_measures(&x, &y, 3, 100, 1).unwrap();
        assert!(m[0].sigma > 0.1 && m[1].sigma > 0.1 && m[2].mu_star == 0.0);
    }
}
