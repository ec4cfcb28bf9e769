//! `cranesim compare A B`: two results files of the same model, each
//! metric's distribution side by side and the difference of the means
//! (B - A) with a 95 % confidence interval, per model.
//!
//! Pairing: when both files have the same seed and, per model, the same
//! cycle indices, cycle i of A and cycle i of B drew from the same random
//! stream, so the difference is taken cycle by cycle (paired t interval over
//! the cycles ok in both); otherwise the samples are independent and the
//! interval is Welch's (unequal variances, Welch–Satterthwaite degrees of
//! freedom). Which one was used is part of the result. Different models
//! are refused; different scenario texts, varied parameters, fixed values,
//! presets or versions are warnings (the comparison may still be what the
//! user wants, e.g. two settings of one parameter).

use super::results_file::ResultsFile;
use super::stats::{mean, variance, Describe};
use super::student_t::critical_value;
use serde::Serialize;
use std::collections::HashMap;

/// Confidence level of the intervals.
pub const LEVEL: f64 = 0.95;

/// How the difference of the means was estimated.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Method {
    /// Cycle by cycle (same seed and cycle indices).
    Paired,
    /// Independent samples, Welch's interval.
    Welch,
}

/// A difference of means with its interval.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Difference {
    /// mean(B) - mean(A) (paired: mean of the per-cycle differences).
    pub estimate: f64,
    /// Lower end of the 95 % interval.
    pub low: f64,
    /// Upper end of the 95 % interval.
    pub high: f64,
    /// Degrees of freedom of the t quantile.
    pub df: f64,
    /// Pairs used (paired), else values of A + values of B.
    pub n: usize,
}

/// One metric of one model in both files.
#[derive(Clone, Debug, Serialize)]
pub struct MetricComparison {
    /// Metric name.
    pub name: String,
    /// Unit.
    pub unit: String,
    /// Its distribution in A.
    pub a: Describe,
    /// Its distribution in B.
    pub b: Describe,
    /// B - A.
    pub difference: Difference,
}

/// The metrics of one model.
#[derive(Clone, Debug, Serialize)]
pub struct ModelComparison {
    /// Model name.
    pub model: String,
    /// Per metric present in both files.
    pub metrics: Vec<MetricComparison>,
}

/// The whole comparison.
#[derive(Clone, Debug, Serialize)]
pub struct Comparison {
    /// File A.
    pub a: String,
    /// File B.
    pub b: String,
    /// Model(s) of both.
    pub model: String,
    /// Paired or Welch.
    pub method: Method,
    /// Why that method (e.g. "same seed 7 and cycles").
    pub method_reason: String,
    /// Confidence level of the intervals.
    pub level: f64,
    /// Differences between the runs worth knowing (parameters, scenario,
    /// versions, metrics present in one file only).
    pub warnings: Vec<String>,
    /// Per model, in A's row order.
    pub models: Vec<ModelComparison>,
}

/// Paired interval of the differences `d` (finite values).
pub fn paired(d: &[f64]) -> Difference {
    let n = d.len();
    let df = n as f64 - 1.0;
    let half = critical_value(LEVEL, df) * (variance(d) / n as f64).sqrt();
    let m = mean(d);
    Difference {
        estimate: m,
        low: m - half,
        high: m + half,
        df,
        n,
    }
}

/// Welch interval of mean(b) - mean(a) (finite values).
pub fn welch(a: &[f64], b: &[f64]) -> Difference {
    let (na, nb) = (a.len() as f64, b.len() as f64);
    let (sa, sb) = (variance(a) / na, variance(b) / nb);
    let se = (sa + sb).sqrt();
    let df = (sa + sb).powi(2) / (sa * sa / (na - 1.0) + sb * sb / (nb - 1.0));
    // Two constant samples: no spread, the difference is exact.
    let half = if se == 0.0 {
        0.0
    } else {
        critical_value(LEVEL, df) * se
    };
    let m = mean(b) - mean(a);
    Difference {
        estimate: m,
        low: m - half,
        high: m + half,
        df,
        n: a.len() + b.len(),
    }
}

/// Sorted cycle indices of `rows`.
fn cycles_of(f: &ResultsFile, rows: &[usize]) -> Vec<u64> {
    let mut c: Vec<u64> = rows.iter().map(|&i| f.cycle[i]).collect();
    c.sort_unstable();
    c
}

/// Paired when the seeds are equal and every model has the same cycles in both.
fn pairing(a: &ResultsFile, b: &ResultsFile, models: &[String]) -> (Method, String) {
    let (sa, sb) = (a.meta("cranesim.seed"), b.meta("cranesim.seed"));
    if sa.is_none() || sa != sb {
        return (
            Method::Welch,
            format!(
                "the seeds differ ({} vs {}), so the cycles are independent draws",
                sa.unwrap_or("unknown"),
                sb.unwrap_or("unknown")
            ),
        );
    }
    for m in models {
        let (ca, cb) = (cycles_of(a, &a.rows_of(m)), cycles_of(b, &b.rows_of(m)));
        if ca != cb {
            return (
                Method::Welch,
                format!(
                    "same seed {} but other cycle indices ({} vs {} rows of model `{m}`)",
                    sa.unwrap_or_default(),
                    ca.len(),
                    cb.len()
                ),
            );
        }
    }
    (
        Method::Paired,
        format!(
            "same seed {} and cycle indices: cycle i of both drew from the same random stream",
            sa.unwrap_or_default()
        ),
    )
}

/// Warnings for metadata that differ between the runs.
fn metadata_warnings(a: &ResultsFile, b: &ResultsFile) -> Vec<String> {
    let mut w = Vec::new();
    let checks = [
        ("cranesim.parameters", "varied parameters"),
        ("cranesim.set", "fixed values ([set] and --set)"),
        ("cranesim.preset", "presets"),
        ("cranesim.version", "cranesim versions"),
    ];
    for (key, what) in checks {
        let (x, y) = (a.meta(key).unwrap_or(""), b.meta(key).unwrap_or(""));
        if x != y {
            w.push(format!("{what} differ: A `{x}`, B `{y}`"));
        }
    }
    if a.meta("cranesim.scenario") != b.meta("cranesim.scenario") {
        w.push(format!(
            "the scenarios differ: A from {}, B from {} (texts not equal)",
            a.meta("cranesim.scenario_origin").unwrap_or("unknown"),
            b.meta("cranesim.scenario_origin").unwrap_or("unknown")
        ));
    }
    w
}

impl Comparison {
    /// Compares `a` and `b`; an error when their models differ.
    pub fn of(a: &ResultsFile, b: &ResultsFile) -> Result<Comparison, String> {
        let (ma, mb) = (a.model_label(), b.model_label());
        if ma != mb {
            return Err(format!(
                "{} is of model `{ma}` but {} of model `{mb}`; compare needs two results files of the same model",
                a.path.display(),
                b.path.display()
            ));
        }
        let models = a.models();
        let (method, method_reason) = pairing(a, b, &models);
        let mut warnings = metadata_warnings(a, b);
        for (x, y, label) in [(a, b, "A"), (b, a, "B")] {
            for c in x
                .metrics
                .iter()
                .filter(|c| !y.metrics.iter().any(|d| d.name == c.name))
            {
                warnings.push(format!("metric `{}` is only in {label}; not compared", c.name));
            }
        }
        let models = models
            .into_iter()
            .map(|m| {
                let (ra, rb) = (a.rows_of(&m), b.rows_of(&m));
                let metrics = a
                    .metrics
                    .iter()
                    .filter_map(|ca| {
                        let cb = b.metrics.iter().find(|c| c.name == ca.name)?;
                        let va: Vec<f64> = ra.iter().map(|&i| ca.values[i]).collect();
                        let vb: Vec<f64> = rb.iter().map(|&i| cb.values[i]).collect();
                        let difference = match method {
                            Method::Paired => {
                                let by_cycle: HashMap<u64, f64> =
                                    rb.iter().map(|&i| (b.cycle[i], cb.values[i])).collect();
                                let d: Vec<f64> = ra
                                    .iter()
                                    .filter_map(|&i| Some(by_cycle.get(&a.cycle[i])? - ca.values[i]))
                                    .filter(|d| d.is_finite())
                                    .collect();
                                paired(&d)
                            }
                            Method::Welch => {
                                let fin = |v: &[f64]| {
                                    v.iter().copied().filter(|x| x.is_finite()).collect::<Vec<_>>()
                                };
                                welch(&fin(&va), &fin(&vb))
                            }
                        };
                        Some(MetricComparison {
                            name: ca.name.clone(),
                            unit: ca.unit.clone(),
                            a: Describe::of(&va),
                            b: Describe::of(&vb),
                            difference,
                        })
                    })
                    .collect();
                ModelComparison { model: m, metrics }
            })
            .collect();
        Ok(Comparison {
            a: a.path.display().to_string(),
            b: b.path.display().to_string(),
            model: ma,
            method,
            method_reason,
            level: LEVEL,
            warnings,
            models,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn welch_and_paired_intervals_match_hand_computed_values() {
        // Welch: a = 1..5 (mean 3, var 2.5), b = 2,4,6,8,10 (mean 6, var 10):
        // se = sqrt(0.5 + 2) = 1.5811, df = 2.5^2 / (0.25/4 + 4/4) = 5.882.
        let a = [1.0, 2.0, 3.0, 4.0, 5.0];
        let b = [2.0, 4.0, 6.0, 8.0, 10.0];
        let w = welch(&a, &b);
        assert_eq!(w.estimate, 3.0);
        assert!((w.df - 5.882_352_9).abs() < 1e-6, "{}", w.df);
        let half = critical_value(0.95, w.df) * 2.5f64.sqrt();
        assert!((w.high - 3.0 - half).abs() < 1e-12);
        // t(5.88) lies between t(6) = 2.447 and t(5) = 2.571.
        assert!(
            half > 2.447 * 2.5f64.sqrt() && half < 2.571 * 2.5f64.sqrt(),
            "{half}"
        );
        // Paired: d = b - a = 1..5: mean 3, sd sqrt(2.5), t(4) = 2.776445.
        let d: Vec<f64> = a.iter().zip(&b).map(|(x, y)| y - x).collect();
        let p = paired(&d);
        assert!((p.high - 3.0 - 2.776_445 * (2.5f64 / 5.0).sqrt()).abs() < 1e-5);
        assert_eq!(p.n, 5);
        // Constant samples: an exact difference.
        let c = welch(&[1.0, 1.0], &[2.0, 2.0]);
        assert_eq!((c.low, c.high), (1.0, 1.0));
    }
}
