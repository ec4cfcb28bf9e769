//! Before/after comparison of a diagnosis on the held-out experiments: RMSE
//! and dominant oscillation frequency per channel, and the `--report`
//! directory (plots and a Parquet of residuals).

use engine::identify::features::dominant_oscillation;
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
            rows.push(serde_json::json!({
                "experiment": e.name, "channel": name, "rmse_before": rb, "rmse_after": ra,
                "frequency_measured": fm, "frequency_before": fb, "frequency_after": fa,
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
