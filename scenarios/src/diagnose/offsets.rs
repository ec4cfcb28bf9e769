//! Sensor offsets as a finding: they are estimated with every fit (nuisance
//! parameters, the channel means of the residuals), so they are no model
//! cause; they are reported when removing them gains on held-out data.

use super::evaluate::Evaluator;
use super::fitting::correlation_inflation;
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

/// The offsets of the model with `overrides` (the named causes), estimated
/// on `est`, judged on `held`: held-out cost without offsets against with
/// them. Intervals: ±1.96 sigma sqrt(inflation / N) per channel, SI units.
pub fn offset_finding(
    model: &dyn Model,
    ev: &Evaluator,
    est: &[usize],
    held: &[usize],
    overrides: &[(String, f64)],
    opts: &DiagnoseOptions,
) -> Option<CauseResult> {
    // Two replays: the offsets are the channel means of the estimation
    // residuals; the held-out cost with and without them comes from one set
    // of raw held-out residuals.
    let raw = ev.raw_residuals(est, overrides)?;
    let offsets: Vec<f64> = raw
        .iter()
        .map(|r| {
            if r.is_empty() {
                0.0
            } else {
                r.iter().sum::<f64>() / r.len() as f64
            }
        })
        .collect();
    let raw_held = ev.raw_residuals(held, overrides)?;
    let with: f64 = raw_held
        .iter()
        .zip(&offsets)
        .map(|(r, o)| r.iter().map(|v| (v - o).powi(2)).sum::<f64>())
        .sum();
    let without: f64 = raw_held
        .iter()
        .map(|r| r.iter().map(|v| v * v).sum::<f64>())
        .sum();
    let n_held = raw_held.iter().map(Vec::len).sum::<usize>().max(1);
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
