//! Sensor offsets as a finding: they are estimated with every fit (nuisance
//! parameters, the channel means of the residuals), so they are no model
//! cause; they are reported when removing them gains on held-out data.

use super::evaluate::Evaluator;
use super::fitting::correlation_inflation;
use super::folds::{estimation_union, heldout_union, Fold};
use super::{CauseResult, DiagnoseOptions, FittedParam};
use engine::sim::Model;

/// The declared accuracy [SI] of the sensor of `channel`: `offset.CHANNEL`
/// of `--tolerance`, else the model's ([`Model::sensor_accuracy`]), else 0.
pub fn accuracy(model: &dyn Model, channel: &str, opts: &DiagnoseOptions) -> f64 {
    let key = format!("offset.{channel}");
    opts.tolerances
        .iter()
        .find(|(p, _)| *p == key)
        .map(|(_, t)| t.half_width(0.0))
        .or_else(|| model.sensor_accuracy(channel))
        .unwrap_or(0.0)
}

/// The channels of `finding` whose offset interval lies wholly outside the
/// sensor's declared accuracy, one line each.
pub fn beyond_accuracy(finding: &CauseResult, model: &dyn Model, opts: &DiagnoseOptions) -> Vec<String> {
    if !finding.significant {
        return Vec::new();
    }
    finding
        .params
        .iter()
        .filter(|p| p.outside_tolerance)
        .map(|p| {
            let channel = p.path.trim_start_matches("sensor offset ");
            format!(
                "{channel}: offset {:+.3e} [{:.3e}, {:.3e}] (SI), outside the declared accuracy ±{:.3e}",
                p.value,
                p.interval.0,
                p.interval.1,
                accuracy(model, channel, opts)
            )
        })
        .collect()
}

/// The offsets of the model with `overrides` (the named causes): per fold
/// estimated on its estimation experiments and judged on its held-out ones
/// (held-out cost without offsets against with them, summed over the
/// folds); the values reported are those of every estimation experiment
/// together. Intervals: ±1.96 sigma sqrt(inflation / N) per channel, SI units.
pub fn offset_finding(
    model: &dyn Model,
    ev: &Evaluator,
    folds: &[Fold],
    overrides: &[(String, f64)],
    opts: &DiagnoseOptions,
) -> Option<CauseResult> {
    // One replay per experiment: the offsets are channel means of the
    // estimation residuals, and the held-out costs come from the same
    // raw residuals.
    let est = estimation_union(folds);
    let mut used: Vec<usize> = est.iter().chain(&heldout_union(folds)).copied().collect();
    used.sort_unstable();
    used.dedup();
    let per_experiment: Vec<(usize, Vec<Vec<f64>>)> = used
        .iter()
        .map(|&i| ev.raw_residuals(&[i], overrides).map(|r| (i, r)))
        .collect::<Option<_>>()?;
    let of = |i: usize| {
        &per_experiment
            .iter()
            .find(|(j, _)| *j == i)
            .expect("replayed above")
            .1
    };
    let nc = ev.channels.len();
    let means = |which: &[usize]| -> Vec<f64> {
        (0..nc)
            .map(|c| {
                let (s, n) = which.iter().fold((0.0, 0usize), |(s, n), &i| {
                    (s + of(i)[c].iter().sum::<f64>(), n + of(i)[c].len())
                });
                if n == 0 {
                    0.0
                } else {
                    s / n as f64
                }
            })
            .collect()
    };
    let raw: Vec<Vec<f64>> = (0..nc)
        .map(|c| est.iter().flat_map(|&i| of(i)[c].iter().copied()).collect())
        .collect();
    let offsets = means(&est);
    let (mut with, mut without, mut n_held) = (0.0, 0.0, 0usize);
    for f in folds {
        let o = means(&f.est);
        for &i in &f.held {
            for (r, oc) in of(i).iter().zip(&o) {
                with += r.iter().map(|v| (v - oc).powi(2)).sum::<f64>();
                without += r.iter().map(|v| v * v).sum::<f64>();
                n_held += r.len();
            }
        }
    }
    let n_held = n_held.max(1);
    let params: Vec<FittedParam> = ev
        .channels
        .iter()
        .zip(&offsets)
        .zip(&raw)
        .map(|(((name, sigma), o), r)| {
            let se = (correlation_inflation(r) / r.len().max(1) as f64).sqrt();
            let interval = ((o - 1.96 * se) * sigma, (o + 1.96 * se) * sigma);
            let a = accuracy(model, name, opts);
            FittedParam {
                path: format!("sensor offset {name}"),
                value: o * sigma,
                interval,
                no_effect: 0.0,
                covers_no_effect: interval.0 <= 0.0 && interval.1 >= 0.0,
                tolerance: (-a, a),
                outside_tolerance: interval.0 > a || interval.1 < -a,
                deviation: None,
            }
        })
        .collect();
    let gain_over_noise = (without - with) / n_held as f64;
    let significant = gain_over_noise >= opts.noise_floor && params.iter().any(|p| !p.covers_no_effect);
    let excess = (without - n_held as f64).max(opts.noise_floor.max(1e-3) * n_held as f64);
    Some(CauseResult {
        name: "sensor_offset".into(),
        description: "sensor offsets (calibration), estimated for every channel with every fit".into(),
        signature: "constant residual in a channel, the same in every phase and experiment".into(),
        significant,
        relevant: significant && params.iter().any(|p| p.outside_tolerance),
        cost_allowed: with,
        cost_estimation: f64::NAN,
        cost_heldout: with,
        // The share of the excess misfit without offsets that they remove
        // (the diagnosis's one gain unit).
        heldout_gain: (without - with) / excess,
        gain_over_noise,
        score: with + params.len() as f64 * (n_held as f64).ln(),
        evaluations: 0,
        params,
    })
}
