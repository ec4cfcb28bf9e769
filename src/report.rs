//! Before/after comparison of a diagnosis on the held-out experiments: RMSE
//! and dominant oscillation frequency per channel, and the `--report`
//! directory (plots and a Parquet of residuals).

use engine::identify::features::{channel_features, dominant_oscillation, ChannelFeatures};
use engine::sim::Model;
use scenarios::diagnose::evaluate::Evaluator;
use scenarios::diagnose::Diagnosis;
use scenarios::measured::Experiment;
use std::path::Path;

/// Text and JSON of the per-channel comparison.
pub struct ChannelReport {
    pub text: String,
    pub json: serde_json::Value,
}

fn rmse(a: &[f64], b: &[f64]) -> f64 {
    (a.iter().zip(b).map(|(x, y)| (x - y).powi(2)).sum::<f64>() / a.len().max(1) as f64).sqrt()
}

/// Residual features as JSON: lag, whiteness, bias per motion phase,
/// residual-input correlation, residual binned against velocity and stroke.
fn features_json(f: &ChannelFeatures) -> serde_json::Value {
    let bins = |b: &[engine::identify::features::Bin]| {
        b.iter().map(|b| serde_json::json!({"lo": b.lo, "hi": b.hi, "mean": b.mean, "rms": b.rms, "count": b.count})).collect::<Vec<_>>()
    };
    serde_json::json!({
        "rmse": f.rmse, "fit": f.fit, "lag_s": f.lag_s, "ljung_box_p": f.ljung_box_p,
        "bias_by_phase": f.bias.iter().map(|(p, m, n)| serde_json::json!({"phase": format!("{p:?}"), "mean": m, "count": n})).collect::<Vec<_>>(),
        "max_input_xcorr": {"lag_samples": f.max_input_xcorr.0, "value": f.max_input_xcorr.1},
        "by_velocity": bins(&f.by_velocity), "by_level": bins(&f.by_level), "by_stroke": bins(&f.by_stroke),
        "oscillation_measured": f.oscillation_measured.as_ref().map(|o| serde_json::json!({"frequency_hz": o.frequency_hz, "damping_ratio": o.damping_ratio})),
        "oscillation_simulated": f.oscillation_simulated.as_ref().map(|o| serde_json::json!({"frequency_hz": o.frequency_hz, "damping_ratio": o.damping_ratio})),
    })
}

fn freq(y: &[f64], dt: f64) -> Option<f64> {
    dominant_oscillation(y, dt, 0.3, 15.0).map(|o| o.frequency_hz)
}

/// RMSE and frequency per output channel on the held-out experiments,
/// nominal model ("before") and with the named causes fitted ("after").
pub fn channel_report(
    model: &dyn Model,
    experiments: &[Experiment],
    settings: &[Vec<(String, f64)>],
    d: &Diagnosis,
) -> ChannelReport {
    let ev = Evaluator::new(model, experiments, settings.to_vec());
    let mut text = String::from("held-out comparison (before -> after):\n");
    let mut rows = Vec::new();
    for (i, e) in experiments.iter().enumerate() {
        if !d.heldout.contains(&e.name) {
            continue;
        }
        let (Some(before), Some(after)) = (ev.replay(i, &[]), ev.replay(i, &d.final_overrides)) else {
            continue;
        };
        for (c, (name, _)) in ev.channels.iter().enumerate() {
            let y = ev.measured(i, c);
            let (rb, ra) = (rmse(y, &before.outputs[c]), rmse(y, &after.outputs[c]));
            let dt = e.dt();
            let (fm, fb, fa) = (
                freq(y, dt),
                freq(&before.outputs[c], dt),
                freq(&after.outputs[c], dt),
            );
            let f = |x: Option<f64>| x.map(|v| format!("{v:.2} Hz")).unwrap_or_else(|| "-".into());
            text.push_str(&format!(
                "  {}/{name}: RMSE {rb:.4e} -> {ra:.4e}; frequency measured {}, simulated {} -> {}\n",
                e.name,
                f(fm),
                f(fb),
                f(fa)
            ));
            // Features need the input, the stroke and its rate (from the measured stroke).
            let input = e
                .inputs
                .first()
                .map(|(_, u)| u.clone())
                .unwrap_or_else(|| vec![0.0; y.len()]);
            let stroke = e
                .output("x")
                .map(|x| x.to_vec())
                .unwrap_or_else(|| vec![0.0; y.len()]);
            let velocity: Vec<f64> = (0..stroke.len())
                .map(|k| {
                    let (a, b) = (k.saturating_sub(1), (k + 1).min(stroke.len() - 1));
                    (stroke[b] - stroke[a]) / (dt * (b - a).max(1) as f64)
                })
                .collect();
            let fb_ = channel_features(y, &before.outputs[c], &input, &velocity, &stroke, dt);
            let fa_ = channel_features(y, &after.outputs[c], &input, &velocity, &stroke, dt);
            text.push_str(&format!(
                "    lag {:.3} -> {:.3} s; residual whiteness (Ljung-Box p) {:.2e} -> {:.2e}; bias holding/extending/retracting {:.3e}/{:.3e}/{:.3e} -> {:.3e}/{:.3e}/{:.3e}\n",
                fb_.lag_s, fa_.lag_s, fb_.ljung_box_p, fa_.ljung_box_p,
                fb_.bias[0].1, fb_.bias[1].1, fb_.bias[2].1, fa_.bias[0].1, fa_.bias[1].1, fa_.bias[2].1
            ));
            rows.push(serde_json::json!({
                "experiment": e.name, "channel": name, "rmse_before": rb, "rmse_after": ra,
                "frequency_measured": fm, "frequency_before": fb, "frequency_after": fa,
                "features_before": features_json(&fb_), "features_after": features_json(&fa_),
            }));
        }
    }
    ChannelReport {
        text,
        json: serde_json::Value::Array(rows),
    }
}

/// Writes `DIR/residuals.parquet` and one SVG per held-out experiment and channel.
pub fn write_report(
    dir: &Path,
    model: &dyn Model,
    experiments: &[Experiment],
    settings: &[Vec<(String, f64)>],
    d: &Diagnosis,
) -> Result<(), String> {
    crate::plots::write(dir, model, experiments, settings, d)
}
