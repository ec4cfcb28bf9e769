//! Sensor offsets as a finding: they are estimated with every fit (nuisance
//! parameters, the channel means of the residuals), so they are no model
//! cause; they are reported when removing them gains on held-out data.

use super::evaluate::Evaluator;
use super::fitting::correlation_inflation;
use super::{CauseResult, DiagnoseOptions, FittedParam};

/// The offsets of the model with `overrides` (the named causes), estimated
/// on `est`, judged on `held`: held-out cost without offsets against with
/// them. Intervals: ±1.96 sigma sqrt(inflation / N) per channel, SI units.
pub fn offset_finding(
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
            FittedParam {
                path: format!("sensor offset {name}"),
                value: o * sigma,
                interval,
                no_effect: 0.0,
                covers_no_effect: interval.0 <= 0.0 && interval.1 >= 0.0,
            }
        })
        .collect();
    let gain_over_noise = (without - with) / n_held as f64;
    Some(CauseResult {
        name: "sensor_offset".into(),
        description: "sensor offsets (calibration), estimated for every channel with every fit".into(),
        signature: "constant residual in a channel, the same in every phase and experiment".into(),
        significant: gain_over_noise >= opts.noise_floor && params.iter().any(|p| !p.covers_no_effect),
        cost_estimation: f64::NAN,
        cost_heldout: with,
        heldout_gain: 1.0 - with / without,
        gain_over_noise,
        score: with + params.len() as f64 * (n_held as f64).ln(),
        evaluations: 0,
        params,
    })
}
